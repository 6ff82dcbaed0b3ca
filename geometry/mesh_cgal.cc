// CGAL translation unit for shape construction: self-intersection, orientation, convex hulls and
// polygon triangulation, all with exact predicates (Epick).
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2_algorithms.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/convex_hull_3.h>

#include <algorithm>
#include <deque>
#include <iterator>
#include <limits>
#include <map>

#include "Eigen/Geometry"
#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "geometry/internal/cgal_mesh.h"
#include "geometry/internal/cgal_ops.h"

namespace qstrr::geometry::internal {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
namespace PMP = CGAL::Polygon_mesh_processing;

Point ToCgal(const Eigen::Vector3d& v) { return Point(v.x(), v.y(), v.z()); }

}  // namespace

std::optional<std::pair<std::uint32_t, std::uint32_t>> FindSelfIntersection(
    const TriangleMesh& mesh) {
  Mesh m = ToSurfaceMesh<Point>(mesh);
  if (!PMP::does_self_intersect(m)) return std::nullopt;
  std::vector<std::pair<Mesh::Face_index, Mesh::Face_index>> pairs;
  PMP::self_intersections(faces(m), m, std::back_inserter(pairs));
  if (pairs.empty()) return std::nullopt;
  std::pair<std::uint32_t, std::uint32_t> best(UINT32_MAX, UINT32_MAX);
  for (const auto& [f, g] : pairs) {
    const std::uint32_t a = std::uint32_t(f), b = std::uint32_t(g);
    best = std::min(best, std::make_pair(std::min(a, b), std::max(a, b)));
  }
  return best;
}

bool OrientToBoundVolume(TriangleMesh* mesh) {
  const std::size_t nv = mesh->vertices.size();
  const std::vector<std::vector<std::uint32_t>> component_faces = FacesByComponent(*mesh);
  // Each component as its own mesh, with only its own vertices (a vertex of another component
  // would mislead is_outward_oriented's search for the top vertex), and its bounding box: a
  // component can lie inside another only if its box lies in the other's.
  const std::size_t nc = component_faces.size();
  std::vector<Mesh> parts(nc);
  std::vector<Aabb> boxes(nc);
  std::vector<std::optional<CGAL::Side_of_triangle_mesh<Mesh, K>>> inside(nc);
  for (std::size_t c = 0; c < nc; ++c) {
    std::vector<std::int64_t> local(nv, -1);
    for (std::uint32_t f : component_faces[c]) {
      std::array<Mesh::Vertex_index, 3> t;
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t v = mesh->triangles[f][k];
        if (local[v] < 0) {
          local[v] = parts[c].add_vertex(ToCgal(mesh->vertices[v]));
          boxes[c].Extend(mesh->vertices[v]);
        }
        t[k] = Mesh::Vertex_index(static_cast<std::uint32_t>(local[v]));
      }
      parts[c].add_face(t[0], t[1], t[2]);
    }
  }
  auto box_inside = [](const Aabb& a, const Aabb& b) {
    return (a.min.array() >= b.min.array()).all() && (a.max.array() <= b.max.array()).all();
  };
  bool flipped = false;
  for (std::size_t c = 0; c < nc; ++c) {
    // Nesting depth: how many other components enclose this one (one vertex decides, as the
    // components do not intersect).
    int depth = 0;
    const Point p = ToCgal(mesh->vertices[mesh->triangles[component_faces[c][0]][0]]);
    for (std::size_t d = 0; d < nc; ++d) {
      if (d == c || !box_inside(boxes[c], boxes[d])) continue;
      if (!inside[d]) inside[d].emplace(parts[d]);
      if ((*inside[d])(p) == CGAL::ON_BOUNDED_SIDE) ++depth;
    }
    const bool outward = PMP::is_outward_oriented(parts[c]);
    if (outward == (depth % 2 == 1)) {
      for (std::uint32_t f : component_faces[c]) {
        std::swap(mesh->triangles[f][1], mesh->triangles[f][2]);
      }
      flipped = true;
    }
  }
  return flipped;
}

bool AllCoplanar(const std::vector<Eigen::Vector3d>& points) {
  // Find three non-collinear points, then test every other point against their plane.
  if (points.size() < 4) return true;
  const Point a = ToCgal(points[0]);
  std::size_t j = 1;
  while (j < points.size() && ToCgal(points[j]) == a) ++j;
  if (j == points.size()) return true;
  const Point b = ToCgal(points[j]);
  std::size_t k = j + 1;
  while (k < points.size() && CGAL::collinear(a, b, ToCgal(points[k]))) ++k;
  if (k == points.size()) return true;
  const Point c = ToCgal(points[k]);
  for (const auto& p : points) {
    if (CGAL::orientation(a, b, c, ToCgal(p)) != CGAL::COPLANAR) return false;
  }
  return true;
}

namespace {

// The points less those strictly inside the hull of their extremes along 13 directions
// (Akl-Toussaint): none of those can be a vertex of the whole hull, and most of a dense cloud's
// points are. The points as they are when the extremes' hull is flat.
std::vector<Point> WithoutInterior(const std::vector<Point>& pts) {
  static constexpr int kDirections[13][3] = {{1, 0, 0},  {0, 1, 0},  {0, 0, 1},  {1, 1, 0},
                                             {1, -1, 0}, {1, 0, 1},  {1, 0, -1}, {0, 1, 1},
                                             {0, 1, -1}, {1, 1, 1},  {1, 1, -1}, {1, -1, 1},
                                             {1, -1, -1}};
  std::vector<std::size_t> extremes;
  for (const auto& d : kDirections) {
    std::size_t lo = 0, hi = 0;
    double lo_v = std::numeric_limits<double>::max(), hi_v = std::numeric_limits<double>::lowest();
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const double v = d[0] * pts[i].x() + d[1] * pts[i].y() + d[2] * pts[i].z();
      if (v < lo_v) lo_v = v, lo = i;
      if (v > hi_v) hi_v = v, hi = i;
    }
    extremes.push_back(lo);
    extremes.push_back(hi);
  }
  std::sort(extremes.begin(), extremes.end());
  extremes.erase(std::unique(extremes.begin(), extremes.end()), extremes.end());
  std::vector<Point> corner;
  for (std::size_t i : extremes) corner.push_back(pts[i]);
  Mesh inner;
  CGAL::convex_hull_3(corner.begin(), corner.end(), inner);
  if (inner.number_of_faces() < 4) return pts;
  double cx = 0, cy = 0, cz = 0;
  for (const Point& p : corner) cx += p.x(), cy += p.y(), cz += p.z();
  const Eigen::Vector3d centre(cx / corner.size(), cy / corner.size(), cz / corner.size());
  // Each face's plane in doubles, facing out, with a margin far above the rounding of the
  // products: only points inside by more than it are dropped, so no hull vertex can be.
  struct Plane {
    Eigen::Vector3d normal;
    double offset;
    double margin;
  };
  std::vector<Plane> planes;
  double scale = 0;
  for (const Point& p : corner) {
    scale = std::max({scale, std::abs(p.x()), std::abs(p.y()), std::abs(p.z())});
  }
  // Far from 1 the products below could overflow or underflow: no filter there.
  if (!(scale > 1e-100 && scale < 1e100)) return pts;
  for (Mesh::Face_index f : inner.faces()) {
    std::vector<Eigen::Vector3d> v;
    for (Mesh::Vertex_index x : CGAL::vertices_around_face(inner.halfedge(f), inner)) {
      const Point& q = inner.point(x);
      v.emplace_back(q.x(), q.y(), q.z());
    }
    const Eigen::Vector3d e1 = v[1] - v[0], e2 = v[2] - v[0];
    Eigen::Vector3d n = e1.cross(e2);
    double offset = n.dot(v[0]);
    // The rounding of n grows with |e1| |e2| (not with |n|, small for a sliver facet), that of
    // n . p with the coordinates' scale.
    const double margin = 1e-9 * e1.norm() * e2.norm() * (scale + 1);
    const double side = n.dot(centre) - offset;
    if (std::abs(side) <= margin) return pts;  // flat: no interior to speak of
    if (side > 0) {
      n = -n;
      offset = -offset;
    }
    planes.push_back({n, offset, margin});
  }
  std::vector<Point> out;
  for (const Point& p : pts) {
    const Eigen::Vector3d v(p.x(), p.y(), p.z());
    bool inside = true;
    for (const Plane& plane : planes) {
      if (plane.normal.dot(v) - plane.offset >= -plane.margin) {
        inside = false;
        break;
      }
    }
    if (!inside) out.push_back(p);
  }
  return out;
}

}  // namespace

TriangleMesh CgalConvexHullMesh(const std::vector<Eigen::Vector3d>& points) {
  std::vector<Point> pts;
  pts.reserve(points.size());
  for (const auto& p : points) pts.push_back(ToCgal(p));
  if (pts.size() > 64) pts = WithoutInterior(pts);  // the same hull, for less
  Mesh hull;
  CGAL::convex_hull_3(pts.begin(), pts.end(), hull);
  TriangleMesh out;
  std::vector<std::uint32_t> index(hull.num_vertices() + hull.number_of_removed_vertices(), 0);
  for (Mesh::Vertex_index v : hull.vertices()) {
    index[v] = static_cast<std::uint32_t>(out.vertices.size());
    const Point& p = hull.point(v);
    out.vertices.emplace_back(p.x(), p.y(), p.z());
  }
  for (Mesh::Face_index f : hull.faces()) {
    std::array<std::uint32_t, 3> t;
    int i = 0;
    for (Mesh::Vertex_index v : CGAL::vertices_around_face(hull.halfedge(f), hull)) {
      if (i < 3) t[i] = index[v];
      ++i;
    }
    out.triangles.push_back(t);
  }
  return out;
}

namespace {

struct FaceInfo {
  int nesting = -1;
  bool inside() const { return nesting % 2 == 1; }
};
using Vb = CGAL::Triangulation_vertex_base_with_info_2<std::uint32_t, K>;
using Fbi = CGAL::Triangulation_face_base_with_info_2<FaceInfo, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K, Fbi>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;

// Marks faces by how many constraints separate them from the infinite face: odd is inside.
void MarkNesting(Cdt& cdt) {
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->info().nesting = -1;
  std::deque<std::pair<Cdt::Face_handle, int>> border{{cdt.infinite_face(), 0}};
  while (!border.empty()) {
    auto [start, level] = border.front();
    border.pop_front();
    if (start->info().nesting != -1) continue;
    std::deque<Cdt::Face_handle> queue{start};
    start->info().nesting = level;
    while (!queue.empty()) {
      Cdt::Face_handle f = queue.front();
      queue.pop_front();
      for (int i = 0; i < 3; ++i) {
        Cdt::Face_handle n = f->neighbor(i);
        if (n->info().nesting != -1) continue;
        if (cdt.is_constrained(Cdt::Edge(f, i))) {
          border.emplace_back(n, level + 1);
        } else {
          n->info().nesting = level;
          queue.push_back(n);
        }
      }
    }
  }
}

}  // namespace

TriangleMesh ExtrudeFootprint(const std::vector<Polygon2>& polygons, double z_min, double z_max) {
  // One vertex per distinct location (rings may touch at points), the caps from a constrained
  // triangulation of all rings, the walls per ring edge split where other rings' points lie on
  // it (so that walls and caps share their edges).
  std::vector<K::Point_2> points;
  std::map<std::pair<double, double>, std::uint32_t> index_of;
  std::vector<std::vector<std::uint32_t>> rings;
  auto add_ring = [&](const Ring2& ring) {
    std::vector<std::uint32_t> ids;
    for (const auto& p : ring) {
      auto [it, added] =
          index_of.emplace(std::make_pair(p.x(), p.y()), static_cast<std::uint32_t>(points.size()));
      if (added) points.emplace_back(p.x(), p.y());
      ids.push_back(it->second);
    }
    rings.push_back(std::move(ids));
  };
  for (const auto& poly : polygons) {
    add_ring(poly.outer);
    for (const auto& hole : poly.holes) add_ring(hole);
  }
  Cdt cdt;
  std::vector<Cdt::Vertex_handle> handles(points.size());
  for (std::uint32_t i = 0; i < points.size(); ++i) {
    handles[i] = cdt.insert(points[i]);
    handles[i]->info() = i;
  }
  for (const auto& ring : rings) {
    for (std::size_t i = 0; i < ring.size(); ++i) {
      cdt.insert_constraint(handles[ring[i]], handles[ring[(i + 1) % ring.size()]]);
    }
  }
  MarkNesting(cdt);
  const std::uint32_t n = static_cast<std::uint32_t>(points.size());
  TriangleMesh m;
  for (const auto& p : points) m.vertices.emplace_back(p.x(), p.y(), z_min);
  for (const auto& p : points) m.vertices.emplace_back(p.x(), p.y(), z_max);
  for (auto f : cdt.finite_face_handles()) {
    if (!f->info().inside()) continue;
    const std::uint32_t a = f->vertex(0)->info(), b = f->vertex(1)->info(),
                        c = f->vertex(2)->info();
    m.triangles.push_back({a + n, b + n, c + n});  // top, facing up
    m.triangles.push_back({a, c, b});              // bottom, facing down
  }
  // Points lying on ring edges (where rings touch), found by box intersection of the points with
  // the edges: edge (ring r, index i) -> the points strictly inside it.
  using Box2 = CGAL::Box_intersection_d::Box_with_info_d<double, 2, std::size_t>;
  std::vector<Box2> point_boxes, edge_boxes;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edge_ends;
  for (std::uint32_t v = 0; v < n; ++v) {
    double p[2] = {points[v].x(), points[v].y()};
    point_boxes.emplace_back(p, p, v);
  }
  for (const auto& ring : rings) {
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const std::uint32_t a = ring[i], b = ring[(i + 1) % ring.size()];
      double lo[2] = {std::min(points[a].x(), points[b].x()),
                      std::min(points[a].y(), points[b].y())};
      double hi[2] = {std::max(points[a].x(), points[b].x()),
                      std::max(points[a].y(), points[b].y())};
      edge_boxes.emplace_back(lo, hi, edge_ends.size());
      edge_ends.emplace_back(a, b);
    }
  }
  std::vector<std::vector<std::uint32_t>> on(edge_ends.size());
  CGAL::box_intersection_d(
      point_boxes.begin(), point_boxes.end(), edge_boxes.begin(), edge_boxes.end(),
      [&](const Box2& p, const Box2& e) {
        const auto [a, b] = edge_ends[e.info()];
        const std::uint32_t v = static_cast<std::uint32_t>(p.info());
        if (v != a && v != b && K::Segment_2(points[a], points[b]).has_on(points[v])) {
          on[e.info()].push_back(v);
        }
      });
  for (std::size_t e = 0; e < edge_ends.size(); ++e) {
    const auto [a, b] = edge_ends[e];
    std::sort(on[e].begin(), on[e].end(), [&](std::uint32_t x, std::uint32_t y) {
      return CGAL::collinear_are_strictly_ordered_along_line(points[a], points[x], points[y]);
    });
    std::vector<std::uint32_t> chain{a};
    chain.insert(chain.end(), on[e].begin(), on[e].end());
    chain.push_back(b);
    for (std::size_t k = 0; k + 1 < chain.size(); ++k) {
      const std::uint32_t u = chain[k], w = chain[k + 1];
      m.triangles.push_back({u, w, w + n});
      m.triangles.push_back({u, w + n, u + n});
    }
  }
  return m;
}

bool ResolvePinches(TriangleMesh* mesh) {
  std::vector<Point> points;
  for (const auto& v : mesh->vertices) points.push_back(ToCgal(v));
  std::vector<std::vector<std::size_t>> polygons;
  for (const auto& t : mesh->triangles) polygons.push_back({t[0], t[1], t[2]});
  const std::size_t before = points.size();
  PMP::orient_polygon_soup(points, polygons);
  if (points.size() == before) return false;
  mesh->vertices.clear();
  for (const Point& p : points) mesh->vertices.emplace_back(p.x(), p.y(), p.z());
  mesh->triangles.clear();
  for (const auto& p : polygons) {
    mesh->triangles.push_back({std::uint32_t(p[0]), std::uint32_t(p[1]), std::uint32_t(p[2])});
  }
  return true;
}

std::optional<std::uint32_t> FindCollinearFace(const TriangleMesh& mesh) {
  for (std::uint32_t f = 0; f < mesh.triangles.size(); ++f) {
    const auto& t = mesh.triangles[f];
    if (CGAL::collinear(ToCgal(mesh.vertices[t[0]]), ToCgal(mesh.vertices[t[1]]),
                        ToCgal(mesh.vertices[t[2]]))) {
      return f;
    }
  }
  return std::nullopt;
}

namespace {

using Point2 = K::Point_2;
using Segment2 = K::Segment_2;

Point2 ToCgal2(const Eigen::Vector2d& p) { return Point2(p.x(), p.y()); }

std::vector<Point2> ToCgal2(const Ring2& ring) {
  std::vector<Point2> out;
  out.reserve(ring.size());
  for (const auto& p : ring) out.push_back(ToCgal2(p));
  return out;
}

struct RingRef {
  std::size_t polygon;
  std::size_t ring;  // 0: outer, i: hole i - 1
  std::vector<Point2> points;
};

std::string RingName(const RingRef& r) {
  return r.ring == 0 ? absl::StrCat("polygon ", r.polygon, " outer ring")
                     : absl::StrCat("polygon ", r.polygon, " hole ", r.ring - 1);
}

// Inside (strictly) the region of polygon `rings` (outer first, then holes).
bool InsidePolygon(const Point2& p, const std::vector<const RingRef*>& rings) {
  auto side = [&](const RingRef* r) {
    return CGAL::bounded_side_2(r->points.begin(), r->points.end(), p, K());
  };
  if (side(rings[0]) != CGAL::ON_BOUNDED_SIDE) return false;
  for (std::size_t i = 1; i < rings.size(); ++i) {
    if (side(rings[i]) != CGAL::ON_UNBOUNDED_SIDE) return false;
  }
  return true;
}

}  // namespace

bool AllCollinear2(const std::vector<Eigen::Vector2d>& points) {
  for (std::size_t i = 2; i < points.size(); ++i) {
    if (!CGAL::collinear(ToCgal2(points[0]), ToCgal2(points[1]), ToCgal2(points[i]))) return false;
  }
  return true;
}

std::optional<std::size_t> SmallestRingHolding(const std::vector<Polygon2>& polygons,
                                               const Ring2& ring) {
  std::optional<std::size_t> best;
  double best_area = 0;
  for (std::size_t p = 0; p < polygons.size(); ++p) {
    const std::vector<Point2> outer = ToCgal2(polygons[p].outer);
    bool holds = false;
    for (const auto& q : ring) {
      const CGAL::Bounded_side side =
          CGAL::bounded_side_2(outer.begin(), outer.end(), ToCgal2(q), K());
      if (side == CGAL::ON_BOUNDARY) continue;
      holds = side == CGAL::ON_BOUNDED_SIDE;
      break;
    }
    if (!holds) continue;
    const double area =
        std::abs(CGAL::to_double(CGAL::polygon_area_2(outer.begin(), outer.end(), K())));
    if (!best || area < best_area) {
      best = p;
      best_area = area;
    }
  }
  return best;
}

bool IsCounterClockwise(const Ring2& ring) {
  std::vector<Point2> pts = ToCgal2(ring);
  return CGAL::orientation_2(pts.begin(), pts.end(), K()) == CGAL::COUNTERCLOCKWISE;
}

absl::Status ValidateFootprint(const std::vector<Polygon2>& polygons) {
  if (polygons.empty()) return absl::InvalidArgumentError("no polygon");
  std::vector<RingRef> rings;
  for (std::size_t p = 0; p < polygons.size(); ++p) {
    rings.push_back({p, 0, ToCgal2(polygons[p].outer)});
    for (std::size_t h = 0; h < polygons[p].holes.size(); ++h) {
      rings.push_back({p, h + 1, ToCgal2(polygons[p].holes[h])});
    }
  }
  for (const RingRef& r : rings) {
    if (r.points.size() < 3) {
      return absl::InvalidArgumentError(
          absl::StrCat(RingName(r), " has ", r.points.size(), " points (3 or more needed)"));
    }
  }
  // Every pair of edges, within a ring and across rings (quadratic: floor plans are small).
  struct Edge {
    std::size_t ring, index;
    Segment2 s;
  };
  std::vector<Edge> edges;
  for (std::size_t r = 0; r < rings.size(); ++r) {
    const auto& pts = rings[r].points;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const Point2& a = pts[i];
      const Point2& b = pts[(i + 1) % pts.size()];
      if (a == b) {
        return absl::InvalidArgumentError(absl::StrCat(RingName(rings[r]), ": points ", i, " and ",
                                                       (i + 1) % pts.size(), " are equal"));
      }
      edges.push_back({r, i, Segment2(a, b)});
    }
  }
  // Candidate pairs by their boxes (n log n), judged in index order so that the message names
  // the first offending pair whatever order the boxes come in.
  using Box2 = CGAL::Box_intersection_d::Box_with_info_d<double, 2, std::size_t>;
  std::vector<Box2> boxes;
  boxes.reserve(edges.size());
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const Segment2& seg = edges[i].s;
    double lo[2] = {std::min(seg.source().x(), seg.target().x()),
                    std::min(seg.source().y(), seg.target().y())};
    double hi[2] = {std::max(seg.source().x(), seg.target().x()),
                    std::max(seg.source().y(), seg.target().y())};
    boxes.emplace_back(lo, hi, i);
  }
  std::vector<std::pair<std::size_t, std::size_t>> candidates;
  CGAL::box_self_intersection_d(boxes.begin(), boxes.end(), [&](const Box2& x, const Box2& y) {
    candidates.emplace_back(std::min(x.info(), y.info()), std::max(x.info(), y.info()));
  });
  std::sort(candidates.begin(), candidates.end());
  for (const auto& [i, j] : candidates) {
    const Edge& e = edges[i];
    const Edge& f = edges[j];
    if (!CGAL::do_intersect(e.s, f.s)) continue;
    if (e.ring == f.ring) {
      const std::size_t n = rings[e.ring].points.size();
      const bool next = (e.index + 1) % n == f.index;
      const bool prev = (f.index + 1) % n == e.index;
      if (next || prev) {
        // Adjacent edges share one end; they may not fold back onto each other.
        const Segment2& first = next ? e.s : f.s;
        const Segment2& second = next ? f.s : e.s;
        if (!CGAL::collinear(first.source(), first.target(), second.target()) ||
            CGAL::collinear_are_ordered_along_line(first.source(), first.target(),
                                                   second.target())) {
          continue;
        }
        return absl::InvalidArgumentError(absl::StrCat(RingName(rings[e.ring]), ": edges ", e.index,
                                                       " and ", f.index, " overlap"));
      }
      return absl::InvalidArgumentError(absl::StrCat(RingName(rings[e.ring]),
                                                     " is not simple: edges ", e.index, " and ",
                                                     f.index, " intersect"));
    }
    // Different rings may touch at points (a hole touching its shell, polygons meeting at a
    // corner), not cross or run along each other.
    if (CGAL::collinear(e.s.source(), e.s.target(), f.s.source()) &&
        CGAL::collinear(e.s.source(), e.s.target(), f.s.target())) {
      auto inside = [](const Segment2& s, const Point2& p) {
        return s.has_on(p) && p != s.source() && p != s.target();
      };
      if (inside(e.s, f.s.source()) || inside(e.s, f.s.target()) || inside(f.s, e.s.source()) ||
          inside(f.s, e.s.target()) ||
          (e.s.source() == f.s.target() && e.s.target() == f.s.source()) || e.s == f.s) {
        return absl::InvalidArgumentError(absl::StrCat(
            RingName(rings[e.ring]), " edge ", e.index, " and ", RingName(rings[f.ring]), " edge ",
            f.index, " overlap (rings may touch at points only)"));
      }
      continue;
    }
    const CGAL::Orientation o1 = CGAL::orientation(e.s.source(), e.s.target(), f.s.source());
    const CGAL::Orientation o2 = CGAL::orientation(e.s.source(), e.s.target(), f.s.target());
    const CGAL::Orientation o3 = CGAL::orientation(f.s.source(), f.s.target(), e.s.source());
    const CGAL::Orientation o4 = CGAL::orientation(f.s.source(), f.s.target(), e.s.target());
    if (o1 != CGAL::COLLINEAR && o2 != CGAL::COLLINEAR && o1 != o2 && o3 != CGAL::COLLINEAR &&
        o4 != CGAL::COLLINEAR && o3 != o4) {
      return absl::InvalidArgumentError(
          absl::StrCat(RingName(rings[e.ring]), " edge ", e.index, " and ", RingName(rings[f.ring]),
                       " edge ", f.index, " cross (rings may touch at points only)"));
    }
  }
  for (const RingRef& r : rings) {
    if (CGAL::orientation_2(r.points.begin(), r.points.end(), K()) == CGAL::COLLINEAR) {
      return absl::InvalidArgumentError(absl::StrCat(RingName(r), " has zero area"));
    }
  }
  // Nesting, judged at every vertex not on the other ring (rings may touch at points): holes
  // inside their outer ring and outside each other, no polygon inside another's region.
  std::vector<std::vector<const RingRef*>> by_polygon(polygons.size());
  for (const RingRef& r : rings) by_polygon[r.polygon].push_back(&r);
  auto side_of = [](const RingRef& ring, const Point2& p) {
    return CGAL::bounded_side_2(ring.points.begin(), ring.points.end(), p, K());
  };
  for (const RingRef& r : rings) {
    if (r.ring == 0) continue;
    const RingRef& outer = *by_polygon[r.polygon][0];
    for (std::size_t i = 0; i < r.points.size(); ++i) {
      if (side_of(outer, r.points[i]) == CGAL::ON_UNBOUNDED_SIDE) {
        return absl::InvalidArgumentError(
            absl::StrCat(RingName(r), " point ", i, " is not inside its outer ring"));
      }
    }
    for (const RingRef& other : rings) {
      if (&other == &r || other.polygon != r.polygon || other.ring == 0) continue;
      for (std::size_t i = 0; i < r.points.size(); ++i) {
        if (side_of(other, r.points[i]) == CGAL::ON_BOUNDED_SIDE) {
          return absl::InvalidArgumentError(
              absl::StrCat(RingName(r), " point ", i, " lies inside ", RingName(other)));
        }
      }
    }
  }
  for (std::size_t p = 0; p < polygons.size(); ++p) {
    for (std::size_t q = 0; q < polygons.size(); ++q) {
      if (p == q) continue;
      const auto& pts = by_polygon[p][0]->points;
      for (std::size_t i = 0; i < pts.size(); ++i) {
        if (InsidePolygon(pts[i], by_polygon[q])) {
          return absl::InvalidArgumentError(absl::StrCat("polygon ", p, " point ", i,
                                                         " lies inside polygon ", q,
                                                         " (polygons may not overlap)"));
        }
      }
    }
  }
  return CheckFootprintRegions(polygons);
}

}  // namespace qstrr::geometry::internal
