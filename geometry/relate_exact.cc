// CGAL translation unit: the exact general path of Relate with exact predicates (Epick).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2_algorithms.h>
#include <CGAL/Polygon_mesh_processing/intersection.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/box_intersection_d.h>

#include <exception>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "geometry/internal/cgal_mesh.h"
#include "geometry/internal/relate_internal.h"

namespace qstrr::geometry::internal {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 3, std::uint32_t>;

std::vector<Point> Points(const TriangleMesh& m) {
  std::vector<Point> out;
  out.reserve(m.vertices.size());
  for (const auto& v : m.vertices) out.emplace_back(v.x(), v.y(), v.z());
  return out;
}

// The boxes of the triangles that meet `region` (closed).
std::vector<Box> TriangleBoxes(const TriangleMesh& m, const Aabb& region) {
  std::vector<Box> boxes;
  for (std::uint32_t f = 0; f < m.triangles.size(); ++f) {
    Aabb b;
    for (std::uint32_t v : m.triangles[f]) b.Extend(m.vertices[v]);
    if (!b.Intersects(region)) continue;
    double lo[3] = {b.min.x(), b.min.y(), b.min.z()};
    double hi[3] = {b.max.x(), b.max.y(), b.max.z()};
    boxes.emplace_back(lo, hi, f);
  }
  return boxes;
}

// Whether segment pq crosses triangle abc at a point interior to both (p and q strictly on
// either side of the plane, the crossing strictly inside the triangle).
bool CrossesProperly(const Point& p, const Point& q, const Point& a, const Point& b,
                     const Point& c) {
  const CGAL::Orientation op = CGAL::orientation(a, b, c, p);
  if (op == CGAL::COPLANAR) return false;
  const CGAL::Orientation oq = CGAL::orientation(a, b, c, q);
  if (oq == CGAL::COPLANAR || oq == op) return false;
  const CGAL::Orientation s1 = CGAL::orientation(p, q, a, b);
  if (s1 == CGAL::COPLANAR) return false;
  return CGAL::orientation(p, q, b, c) == s1 && CGAL::orientation(p, q, c, a) == s1;
}

struct Triangle {
  const Point* v[3];
};

// Where the surfaces of A and B cross two triangles' interiors near an edge of one, the solids
// overlap and neither holds the other: a proper crossing decides PO.
bool EdgesCross(const Triangle& s, const Triangle& t) {
  for (int k = 0; k < 3; ++k) {
    if (CrossesProperly(*s.v[k], *s.v[(k + 1) % 3], *t.v[0], *t.v[1], *t.v[2])) return true;
  }
  return false;
}

enum class Contact { kNone, kTouch, kCross };

Contact SurfaceContact(const TriangleMesh& a, const std::vector<Point>& pa, const TriangleMesh& b,
                       const std::vector<Point>& pb, const Aabb& common) {
  std::vector<Box> boxes_a = TriangleBoxes(a, common);
  std::vector<Box> boxes_b = TriangleBoxes(b, common);
  if (boxes_a.empty() || boxes_b.empty()) return Contact::kNone;
  Contact contact = Contact::kNone;
  auto tri = [](const TriangleMesh& m, const std::vector<Point>& p, std::uint32_t f) {
    const auto& t = m.triangles[f];
    return Triangle{{&p[t[0]], &p[t[1]], &p[t[2]]}};
  };
  CGAL::box_intersection_d(boxes_a.begin(), boxes_a.end(), boxes_b.begin(), boxes_b.end(),
                           [&](const Box& x, const Box& y) {
                             if (contact == Contact::kCross) return;
                             const Triangle s = tri(a, pa, x.info());
                             const Triangle t = tri(b, pb, y.info());
                             if (EdgesCross(s, t) || EdgesCross(t, s)) {
                               contact = Contact::kCross;
                               return;
                             }
                             if (contact == Contact::kNone &&
                                 CGAL::do_intersect(K::Triangle_3(*s.v[0], *s.v[1], *s.v[2]),
                                                    K::Triangle_3(*t.v[0], *t.v[1], *t.v[2]))) {
                               contact = Contact::kTouch;
                             }
                           });
  return contact;
}

struct Sides {
  bool all_inside = true;
  bool all_outside = true;
};

// The relation of two regions whose boundaries do not meet, from where the components of each
// boundary lie relative to the other region (a boundary component is wholly inside or outside).
Rcc8 FromSides(const Sides& a, const Sides& b) {
  if (a.all_outside && b.all_outside) return Rcc8::kDC;
  if (a.all_inside && b.all_outside) return Rcc8::kNTPP;
  if (b.all_inside && a.all_outside) return Rcc8::kNTPPi;
  return Rcc8::kPO;
}

// Where each component of `s` lies relative to the solid bounded by `other` (which its surface
// does not meet).
Sides ComponentSides(const Surface& s, const std::vector<Point>& ps, const Surface& other) {
  Sides sides;
  std::optional<Mesh> mesh;
  std::optional<CGAL::Side_of_triangle_mesh<Mesh, K>> inside;
  for (std::uint32_t v : *s.component_vertices) {
    const Point& p = ps[v];
    bool in = false;
    if (other.bounds.Intersects(Aabb{s.mesh->vertices[v], s.mesh->vertices[v]})) {
      if (!inside) {
        mesh.emplace(ToSurfaceMesh<Point>(*other.mesh));
        inside.emplace(*mesh);
      }
      in = (*inside)(p) == CGAL::ON_BOUNDED_SIDE;
    }
    (in ? sides.all_outside : sides.all_inside) = false;
  }
  return sides;
}

using Point2 = K::Point_2;
using Box2 = CGAL::Box_intersection_d::Box_with_info_d<double, 2, std::uint32_t>;

struct Segment2 {
  Point2 p, q;
};

// Whether segments pq and rs cross at a point interior to both.
bool CrossProperly(const Segment2& s, const Segment2& t) {
  const CGAL::Orientation a = CGAL::orientation(s.p, s.q, t.p);
  const CGAL::Orientation b = CGAL::orientation(s.p, s.q, t.q);
  if (a == CGAL::COLLINEAR || b == CGAL::COLLINEAR || a == b) return false;
  const CGAL::Orientation c = CGAL::orientation(t.p, t.q, s.p);
  const CGAL::Orientation d = CGAL::orientation(t.p, t.q, s.q);
  return c != CGAL::COLLINEAR && d != CGAL::COLLINEAR && c != d;
}

struct Rings {
  std::vector<std::vector<Point2>> rings;  // outer rings and holes
  std::vector<std::size_t> polygon_of;     // polygon index of each ring
  std::vector<bool> is_hole;
  std::vector<Segment2> segments;
};

Rings ToRings(const std::vector<Polygon2>& polys) {
  Rings r;
  auto add = [&](const Ring2& ring, std::size_t p, bool hole) {
    std::vector<Point2> pts;
    for (const auto& q : ring) pts.emplace_back(q.x(), q.y());
    for (std::size_t i = 0; i < pts.size(); ++i) {
      r.segments.push_back({pts[i], pts[(i + 1) % pts.size()]});
    }
    r.rings.push_back(std::move(pts));
    r.polygon_of.push_back(p);
    r.is_hole.push_back(hole);
  };
  for (std::size_t p = 0; p < polys.size(); ++p) {
    add(polys[p].outer, p, false);
    for (const auto& h : polys[p].holes) add(h, p, true);
  }
  return r;
}

// Strictly inside the region (the point is on no ring of it).
bool InsideRegion(const Point2& p, const Rings& region) {
  for (std::size_t i = 0; i < region.rings.size(); ++i) {
    if (region.is_hole[i]) continue;
    const auto& outer = region.rings[i];
    if (CGAL::bounded_side_2(outer.begin(), outer.end(), p, K()) != CGAL::ON_BOUNDED_SIDE) continue;
    bool in_hole = false;
    for (std::size_t j = 0; j < region.rings.size() && !in_hole; ++j) {
      if (!region.is_hole[j] || region.polygon_of[j] != region.polygon_of[i]) continue;
      in_hole = CGAL::bounded_side_2(region.rings[j].begin(), region.rings[j].end(), p, K()) !=
                CGAL::ON_UNBOUNDED_SIDE;
    }
    if (!in_hole) return true;
  }
  return false;
}

std::vector<Box2> SegmentBoxes(const std::vector<Segment2>& segments) {
  std::vector<Box2> boxes;
  boxes.reserve(segments.size());
  for (std::uint32_t i = 0; i < segments.size(); ++i) {
    const Point2& p = segments[i].p;
    const Point2& q = segments[i].q;
    double lo[2] = {std::min(p.x(), q.x()), std::min(p.y(), q.y())};
    double hi[2] = {std::max(p.x(), q.x()), std::max(p.y(), q.y())};
    boxes.emplace_back(lo, hi, i);
  }
  return boxes;
}

}  // namespace

std::optional<Rcc8> RelateFootprints(const std::vector<Polygon2>& a, const std::vector<Polygon2>& b,
                                     bool* touch) {
  const Rings ra = ToRings(a), rb = ToRings(b);
  std::vector<Box2> ba = SegmentBoxes(ra.segments), bb = SegmentBoxes(rb.segments);
  bool cross = false;
  *touch = false;
  CGAL::box_intersection_d(
      ba.begin(), ba.end(), bb.begin(), bb.end(), [&](const Box2& x, const Box2& y) {
        if (cross) return;
        const Segment2& s = ra.segments[x.info()];
        const Segment2& t = rb.segments[y.info()];
        if (CrossProperly(s, t)) {
          cross = true;
        } else if (!*touch && CGAL::do_intersect(K::Segment_2(s.p, s.q), K::Segment_2(t.p, t.q))) {
          *touch = true;
        }
      });
  if (cross) return Rcc8::kPO;
  if (*touch) return std::nullopt;
  auto sides = [](const Rings& r, const Rings& other) {
    Sides s;
    for (const auto& ring : r.rings)
      (InsideRegion(ring[0], other) ? s.all_outside : s.all_inside) = false;
    return s;
  };
  return FromSides(sides(ra, rb), sides(rb, ra));
}

absl::StatusOr<Rcc8> RelateBaseline(const Surface& a, const Surface& b) {
  try {
    const std::vector<Point> pa = Points(*a.mesh);
    const std::vector<Point> pb = Points(*b.mesh);
    const Mesh ma = ToSurfaceMesh<Point>(*a.mesh), mb = ToSurfaceMesh<Point>(*b.mesh);
    if (CGAL::Polygon_mesh_processing::do_intersect(ma, mb)) {
      return RelateByCorefinement(*a.mesh, *b.mesh);
    }
    return FromSides(ComponentSides(a, pa, b), ComponentSides(b, pb, a));
  } catch (const std::exception& e) {
    return absl::InternalError(absl::StrCat("relate: CGAL failed: ", e.what()));
  }
}

absl::StatusOr<Rcc8> RelateGeneral(const Surface& a, const Surface& b, RelatePath* path) {
  try {
    const std::vector<Point> pa = Points(*a.mesh);
    const std::vector<Point> pb = Points(*b.mesh);
    Aabb common{a.bounds.min.cwiseMax(b.bounds.min), a.bounds.max.cwiseMin(b.bounds.max)};
    const Contact contact = SurfaceContact(*a.mesh, pa, *b.mesh, pb, common);
    if (contact == Contact::kCross) {
      *path = RelatePath::kCrossing;
      return Rcc8::kPO;
    }
    if (contact == Contact::kNone) {
      *path = RelatePath::kInsideTest;
      return FromSides(ComponentSides(a, pa, b), ComponentSides(b, pb, a));
    }
  } catch (const std::exception& e) {
    return absl::InternalError(absl::StrCat("relate: CGAL failed: ", e.what()));
  }
  *path = RelatePath::kCorefinement;
  return RelateByCorefinement(*a.mesh, *b.mesh);
}

}  // namespace qstrr::geometry::internal
