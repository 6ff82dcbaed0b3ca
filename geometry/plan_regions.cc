// CGAL translation unit: exact booleans and overlays of plan regions (plan_regions.h).
#include "geometry/plan_regions.h"

#include <CGAL/Arr_curve_data_traits_2.h>
#include <CGAL/Arr_segment_traits_2.h>
#include <CGAL/Arrangement_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_set_2.h>
#include <CGAL/Polygon_with_holes_2.h>

#include <algorithm>
#include <exception>
#include <iterator>
#include <optional>
#include <string>
#include <utility>

#include "absl/container/flat_hash_map.h"
#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "geometry/section.h"

namespace qstrr::geometry {
namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using Point = K::Point_2;
using Polygon = CGAL::Polygon_2<K>;
using PolygonWithHoles = CGAL::Polygon_with_holes_2<K>;
using PolygonSet = CGAL::Polygon_set_2<K>;

// A ring's points as CGAL points, without repeated points or vertices between two collinear
// edges (which rounding leaves, and which make a ring not simple where it doubles back).
std::vector<Point> CleanRing(const Ring2& ring) {
  std::vector<Point> pts;
  for (const auto& p : ring) {
    Point q(p.x(), p.y());
    if (pts.empty() || pts.back() != q) pts.push_back(q);
  }
  while (pts.size() > 1 && pts.front() == pts.back()) pts.pop_back();
  for (bool changed = true; changed && pts.size() >= 3;) {
    changed = false;
    for (std::size_t i = 0; i < pts.size() && pts.size() >= 3;) {
      const Point& a = pts[(i + pts.size() - 1) % pts.size()];
      const Point& c = pts[(i + 1) % pts.size()];
      if (CGAL::collinear(a, pts[i], c)) {
        pts.erase(pts.begin() + static_cast<std::ptrdiff_t>(i));
        changed = true;
      } else {
        ++i;
      }
    }
  }
  if (pts.size() < 3) pts.clear();
  return pts;
}

// A ring that touches itself at vertices (as the rings of a polygon set's results may, where a
// hole meets the outer boundary) split there into loops that do not: each a simple polygon
// unless the ring crosses itself.
std::vector<std::vector<Point>> SplitAtTouches(std::vector<Point> ring) {
  std::vector<std::vector<Point>> loops;
  std::vector<Point> path;
  for (const Point& p : ring) {
    auto again = std::find(path.begin(), path.end(), p);
    if (again != path.end()) {
      loops.emplace_back(again, path.end());
      path.erase(again + 1, path.end());
      continue;
    }
    path.push_back(p);
  }
  loops.push_back(std::move(path));
  return loops;
}

// The overlay's arrangement: each edge keeps the data of the curves that run along it, once per
// curve (two boundaries along one edge give it twice): region indices for Overlay, directions
// for WindingSet.
struct Concatenate {
  std::vector<int> operator()(const std::vector<int>& a, const std::vector<int>& b) const {
    std::vector<int> out = a;
    out.insert(out.end(), b.begin(), b.end());
    return out;
  }
};
using SegmentTraits = CGAL::Arr_segment_traits_2<K>;
using Traits = CGAL::Arr_curve_data_traits_2<SegmentTraits, std::vector<int>, Concatenate>;
using Arrangement = CGAL::Arrangement_2<Traits>;

// Visits every face of `arr` from the unbounded one, across each edge once per face:
// `cross(from, halfedge, to)` is called before `to` is first visited.
template <typename Cross>
void WalkFaces(const Arrangement& arr, Cross&& cross) {
  absl::flat_hash_map<const void*, bool> seen;
  std::vector<Arrangement::Face_const_handle> queue{arr.unbounded_face()};
  seen[&*arr.unbounded_face()] = true;
  auto visit = [&](Arrangement::Face_const_handle f, Arrangement::Halfedge_const_handle h) {
    auto g = h->twin()->face();
    if (seen.contains(&*g)) return;
    seen[&*g] = true;
    cross(f, h, g);
    queue.push_back(g);
  };
  for (std::size_t i = 0; i < queue.size(); ++i) {
    auto f = queue[i];
    if (!f->is_unbounded()) {
      auto h = f->outer_ccb();
      do visit(f, h);
      while (++h != f->outer_ccb());
    }
    for (auto hole = f->inner_ccbs_begin(); hole != f->inner_ccbs_end(); ++hole) {
      auto h = *hole;
      do visit(f, h);
      while (++h != *hole);
    }
  }
}

std::vector<Point> CcbPoints(Arrangement::Ccb_halfedge_const_circulator start) {
  std::vector<Point> pts;
  auto h = start;
  do pts.push_back(h->source()->point());
  while (++h != start);
  return pts;
}

// The rings of a polygon (outer rings counter-clockwise, holes clockwise) that are not simple
// (rounding can fold a ring over itself by a hair): the faces of the arrangement of their edges
// where the winding number is positive. Each face's boundary is weakly simple (it may touch
// itself at vertices, not cross), so its loops are simple.
PolygonSet WindingSet(const std::vector<std::vector<Point>>& rings) {
  std::vector<Traits::Curve_2> curves;
  for (const auto& ring : rings) {
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const Point& p = ring[i];
      const Point& q = ring[(i + 1) % ring.size()];
      if (p == q) continue;
      const int direction = CGAL::compare_xy(p, q) == CGAL::SMALLER ? 1 : -1;
      curves.emplace_back(SegmentTraits::Curve_2(p, q), std::vector<int>{direction});
    }
  }
  Arrangement arr;
  CGAL::insert(arr, curves.begin(), curves.end());
  absl::flat_hash_map<const void*, int> winding;
  winding[&*arr.unbounded_face()] = 0;
  // A face lies left of its halfedges; a ring turned counter-clockwise has its inside on its
  // left, so crossing a curve that runs the halfedge's way leaves it.
  WalkFaces(arr, [&](auto from, auto h, auto to) {
    int w = winding.at(&*from);
    for (int d : h->curve().data()) {
      w += (d > 0) == (h->direction() == CGAL::ARR_LEFT_TO_RIGHT) ? -1 : 1;
    }
    winding[&*to] = w;
  });
  PolygonSet out;
  for (auto f = arr.faces_begin(); f != arr.faces_end(); ++f) {
    if (f->is_unbounded() || winding.at(&*f) <= 0) continue;
    PolygonSet face;
    for (const auto& loop : SplitAtTouches(CcbPoints(f->outer_ccb()))) {
      if (loop.size() < 3) continue;
      Polygon poly(loop.begin(), loop.end());
      if (poly.area() == 0) continue;
      if (!poly.is_counterclockwise_oriented()) poly.reverse_orientation();
      face.join(poly);
    }
    for (auto hole = f->inner_ccbs_begin(); hole != f->inner_ccbs_end(); ++hole) {
      for (const auto& loop : SplitAtTouches(CcbPoints(*hole))) {
        if (loop.size() < 3) continue;
        Polygon poly(loop.begin(), loop.end());
        if (poly.area() == 0) continue;
        if (!poly.is_counterclockwise_oriented()) poly.reverse_orientation();
        face.difference(poly);
      }
    }
    out.join(face);
  }
  return out;
}

// A region as a polygon set. Each polygon's rings are taken with their roles (the outer ring
// adds, holes take away), split where they touch themselves; the loops are applied largest
// first, so that a loop inside another comes after it. A polygon with a ring that crosses
// itself is taken by its winding numbers (WindingSet).
PolygonSet ToSet(const Region2& region) {
  std::vector<PolygonWithHoles> pieces;
  PolygonSet crossed;
  for (const Polygon2& polygon : region) {
    struct Loop {
      Polygon polygon;
      bool adds;
      double size;
    };
    std::vector<Loop> loops;
    std::vector<std::vector<Point>> rings;  // oriented: for WindingSet
    bool simple = true;
    auto add_ring = [&](const Ring2& ring, bool outer) {
      std::vector<Point> pts = CleanRing(ring);
      if (pts.empty()) return;
      // The ring's own orientation: counter-clockwise for an outer ring, clockwise for a hole.
      Polygon whole(pts.begin(), pts.end());
      if ((whole.area() > 0) != outer) std::reverse(pts.begin(), pts.end());
      rings.push_back(pts);
      for (const std::vector<Point>& loop : SplitAtTouches(std::move(pts))) {
        if (loop.size() < 3) continue;
        Polygon poly(loop.begin(), loop.end());
        if (!poly.is_simple()) {
          simple = false;
          continue;
        }
        const double area = CGAL::to_double(poly.area());
        if (area == 0) continue;
        // A loop turned the ring's way adds for an outer ring; one turned back takes away.
        const bool adds = (area > 0) == outer ? outer : !outer;
        if (!poly.is_counterclockwise_oriented()) poly.reverse_orientation();
        loops.push_back({std::move(poly), adds, std::abs(area)});
      }
    };
    add_ring(polygon.outer, true);
    for (const Ring2& hole : polygon.holes) add_ring(hole, false);
    if (!simple) {
      crossed.join(WindingSet(rings));
      continue;
    }
    std::stable_sort(loops.begin(), loops.end(),
                     [](const Loop& a, const Loop& b) { return a.size > b.size; });
    PolygonSet piece;
    for (const Loop& l : loops) {
      if (l.adds) {
        piece.join(l.polygon);
      } else {
        piece.difference(l.polygon);
      }
    }
    piece.polygons_with_holes(std::back_inserter(pieces));
  }
  crossed.polygons_with_holes(std::back_inserter(pieces));
  PolygonSet set;
  set.join(pieces.begin(), pieces.end());
  return set;
}

Ring2 ToRing(const Polygon& poly) {
  Ring2 ring;
  for (auto v = poly.vertices_begin(); v != poly.vertices_end(); ++v) {
    const Eigen::Vector2d p(CGAL::to_double(v->x()), CGAL::to_double(v->y()));
    if (ring.empty() || ring.back() != p) ring.push_back(p);
  }
  while (ring.size() > 1 && ring.front() == ring.back()) ring.pop_back();
  return ring;
}

Region2 FromSet(const PolygonSet& set) {
  std::vector<PolygonWithHoles> pieces;
  set.polygons_with_holes(std::back_inserter(pieces));
  Region2 out;
  for (const PolygonWithHoles& p : pieces) {
    if (p.is_unbounded()) continue;  // not from bounded inputs
    Polygon2 poly{ToRing(p.outer_boundary()), {}};
    for (auto h = p.holes_begin(); h != p.holes_end(); ++h) {
      Ring2 ring = ToRing(*h);
      if (ring.size() >= 3) poly.holes.push_back(std::move(ring));
    }
    if (poly.outer.size() >= 3) out.push_back(std::move(poly));
  }
  return out;
}

// Runs a CGAL computation, turning its exceptions into INTERNAL.
template <typename F>
auto Guarded(const char* what, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const std::exception& e) {
    return absl::InternalError(absl::StrCat(what, ": CGAL failed: ", e.what()));
  }
}

}  // namespace

double Area(const Region2& region) {
  double a = 0;
  for (const Polygon2& p : region) {
    a += std::abs(SignedArea(p.outer));
    for (const Ring2& h : p.holes) a -= std::abs(SignedArea(h));
  }
  return a;
}

absl::StatusOr<Region2> Subtract(const Region2& base, const std::vector<Ring2>& cuts) {
  Region2 all;
  for (const Ring2& c : cuts) all.push_back({c, {}});
  return Difference(base, all);
}

absl::StatusOr<Region2> Difference(const Region2& base, const Region2& cuts) {
  return Guarded("Difference", [&]() -> absl::StatusOr<Region2> {
    PolygonSet set = ToSet(base);
    if (set.is_empty() || cuts.empty()) return FromSet(set);
    set.difference(ToSet(cuts));
    return FromSet(set);
  });
}

absl::StatusOr<Region2> Intersect(const Region2& a, const Region2& b) {
  return Guarded("Intersect", [&]() -> absl::StatusOr<Region2> {
    PolygonSet x = ToSet(a);
    x.intersection(ToSet(b));
    return FromSet(x);
  });
}

absl::StatusOr<Region2> Unite(const std::vector<Region2>& parts) {
  return Guarded("Unite", [&]() -> absl::StatusOr<Region2> {
    std::vector<PolygonWithHoles> pieces;
    for (const Region2& part : parts) ToSet(part).polygons_with_holes(std::back_inserter(pieces));
    PolygonSet set;
    set.join(pieces.begin(), pieces.end());
    return FromSet(set);
  });
}

absl::StatusOr<std::vector<OverlayFace>> Overlay(const std::vector<Region2>& regions) {
  return Guarded("Overlay", [&]() -> absl::StatusOr<std::vector<OverlayFace>> {
    std::vector<Traits::Curve_2> curves;
    for (std::size_t r = 0; r < regions.size(); ++r) {
      const int index = static_cast<int>(r);
      auto add_ring = [&](const Ring2& ring) {
        for (std::size_t i = 0; i < ring.size(); ++i) {
          const auto& p = ring[i];
          const auto& q = ring[(i + 1) % ring.size()];
          if (p == q) continue;
          curves.emplace_back(SegmentTraits::Curve_2(Point(p.x(), p.y()), Point(q.x(), q.y())),
                              std::vector<int>{index});
        }
      };
      for (const Polygon2& poly : regions[r]) {
        add_ring(poly.outer);
        for (const Ring2& h : poly.holes) add_ring(h);
      }
    }
    Arrangement arr;
    CGAL::insert(arr, curves.begin(), curves.end());
    // Each face's regions, from the unbounded face (in none) across the edges: crossing a
    // region's boundary goes into it or out of it.
    using Labels = std::vector<bool>;
    absl::flat_hash_map<const void*, Labels> label;
    label[&*arr.unbounded_face()] = Labels(regions.size(), false);
    WalkFaces(arr, [&](auto from, auto h, auto to) {
      Labels next = label.at(&*from);
      for (int r : h->curve().data()) next[r] = !next[r];
      label[&*to] = std::move(next);
    });
    auto ring_of = [](Arrangement::Ccb_halfedge_const_circulator start) {
      Ring2 ring;
      auto h = start;
      do {
        const Point& p = h->source()->point();
        ring.emplace_back(CGAL::to_double(p.x()), CGAL::to_double(p.y()));
      } while (++h != start);
      return ring;
    };
    std::vector<OverlayFace> out;
    for (auto f = arr.faces_begin(); f != arr.faces_end(); ++f) {
      if (f->is_unbounded()) continue;
      const Labels& in = label.at(&*f);
      OverlayFace face;
      for (std::size_t r = 0; r < in.size(); ++r) {
        if (in[r]) face.regions.push_back(static_cast<int>(r));
      }
      if (face.regions.empty()) continue;
      face.polygon.outer = ring_of(f->outer_ccb());
      face.area = std::abs(SignedArea(face.polygon.outer));
      for (auto hole = f->inner_ccbs_begin(); hole != f->inner_ccbs_end(); ++hole) {
        face.polygon.holes.push_back(ring_of(*hole));
        face.area -= std::abs(SignedArea(face.polygon.holes.back()));
      }
      out.push_back(std::move(face));
    }
    return out;
  });
}

}  // namespace qstrr::geometry
