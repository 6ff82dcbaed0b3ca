// CGAL translation unit for shape construction: self-intersection, orientation, convex hulls and
// polygon triangulation, all with exact predicates (Epick).
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2_algorithms.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/convex_hull_3.h>

#include <deque>
#include <iterator>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "geometry/internal/cgal_ops.h"

namespace qstrr::geometry::internal {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
namespace PMP = CGAL::Polygon_mesh_processing;

Point ToCgal(const Eigen::Vector3d& v) { return Point(v.x(), v.y(), v.z()); }

// Faces are added in order, so face i of `mesh` is Mesh::Face_index(i).
Mesh ToSurfaceMesh(const TriangleMesh& mesh) {
  Mesh m;
  m.reserve(mesh.vertices.size(), mesh.triangles.size() * 3 / 2, mesh.triangles.size());
  for (const auto& v : mesh.vertices) m.add_vertex(ToCgal(v));
  for (const auto& t : mesh.triangles) {
    m.add_face(Mesh::Vertex_index(t[0]), Mesh::Vertex_index(t[1]), Mesh::Vertex_index(t[2]));
  }
  return m;
}

}  // namespace

std::optional<std::pair<std::uint32_t, std::uint32_t>> FindSelfIntersection(
    const TriangleMesh& mesh) {
  Mesh m = ToSurfaceMesh(mesh);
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
  // Components by union-find over the triangles' vertices.
  const std::size_t nv = mesh->vertices.size();
  std::vector<std::uint32_t> parent(nv);
  for (std::uint32_t i = 0; i < nv; ++i) parent[i] = i;
  auto find = [&](std::uint32_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (const auto& t : mesh->triangles) {
    parent[find(t[1])] = find(t[0]);
    parent[find(t[2])] = find(t[0]);
  }
  std::vector<int> component_of_root(nv, -1);
  std::vector<std::vector<std::uint32_t>> component_faces;
  for (std::uint32_t f = 0; f < mesh->triangles.size(); ++f) {
    std::uint32_t r = find(mesh->triangles[f][0]);
    if (component_of_root[r] < 0) {
      component_of_root[r] = static_cast<int>(component_faces.size());
      component_faces.emplace_back();
    }
    component_faces[component_of_root[r]].push_back(f);
  }
  const std::size_t nc = component_faces.size();
  std::vector<Mesh> parts(nc);
  for (std::size_t c = 0; c < nc; ++c) {
    TriangleMesh part;
    part.vertices = mesh->vertices;  // unused vertices are harmless for the tests below
    for (std::uint32_t f : component_faces[c]) part.triangles.push_back(mesh->triangles[f]);
    parts[c] = ToSurfaceMesh(part);
    parts[c].collect_garbage();
  }
  bool flipped = false;
  for (std::size_t c = 0; c < nc; ++c) {
    // Nesting depth: how many other components enclose this one (one vertex decides, as the
    // components do not intersect).
    int depth = 0;
    const Point p = ToCgal(mesh->vertices[mesh->triangles[component_faces[c][0]][0]]);
    for (std::size_t d = 0; d < nc && nc > 1; ++d) {
      if (d == c) continue;
      CGAL::Side_of_triangle_mesh<Mesh, K> inside(parts[d]);
      if (inside(p) == CGAL::ON_BOUNDED_SIDE) ++depth;
    }
    const bool outward = PMP::is_outward_oriented(parts[c]);
    if (outward == (depth % 2 == 1)) {
      for (std::uint32_t f : component_faces[c])
        std::swap(mesh->triangles[f][1], mesh->triangles[f][2]);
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

TriangleMesh ConvexHullMesh(const std::vector<Eigen::Vector3d>& points) {
  std::vector<Point> pts;
  pts.reserve(points.size());
  for (const auto& p : points) pts.push_back(ToCgal(p));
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

std::vector<std::array<std::uint32_t, 3>> TriangulatePolygons(
    const std::vector<Polygon2>& polygons) {
  Cdt cdt;
  std::uint32_t next = 0;
  auto insert_ring = [&](const Ring2& ring) {
    std::vector<Cdt::Vertex_handle> vs;
    for (const auto& p : ring) {
      Cdt::Vertex_handle v = cdt.insert(K::Point_2(p.x(), p.y()));
      v->info() = next++;
      vs.push_back(v);
    }
    for (std::size_t i = 0; i < vs.size(); ++i)
      cdt.insert_constraint(vs[i], vs[(i + 1) % vs.size()]);
  };
  for (const auto& poly : polygons) {
    insert_ring(poly.outer);
    for (const auto& hole : poly.holes) insert_ring(hole);
  }
  MarkNesting(cdt);
  std::vector<std::array<std::uint32_t, 3>> out;
  for (auto f : cdt.finite_face_handles()) {
    if (!f->info().inside()) continue;
    out.push_back({f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()});
  }
  return out;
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
  for (std::size_t i = 0; i < edges.size(); ++i) {
    for (std::size_t j = i + 1; j < edges.size(); ++j) {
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
          return absl::InvalidArgumentError(absl::StrCat(RingName(rings[e.ring]), ": edges ",
                                                         e.index, " and ", f.index, " overlap"));
        }
        return absl::InvalidArgumentError(absl::StrCat(RingName(rings[e.ring]),
                                                       " is not simple: edges ", e.index, " and ",
                                                       f.index, " intersect"));
      }
      return absl::InvalidArgumentError(absl::StrCat(RingName(rings[e.ring]), " edge ", e.index,
                                                     " and ", RingName(rings[f.ring]), " edge ",
                                                     f.index, " intersect (rings may not touch)"));
    }
  }
  for (const RingRef& r : rings) {
    if (CGAL::orientation_2(r.points.begin(), r.points.end(), K()) == CGAL::COLLINEAR) {
      return absl::InvalidArgumentError(absl::StrCat(RingName(r), " has zero area"));
    }
  }
  // Nesting: holes inside their outer ring, no polygon inside another's region.
  std::vector<std::vector<const RingRef*>> by_polygon(polygons.size());
  for (const RingRef& r : rings) by_polygon[r.polygon].push_back(&r);
  for (const RingRef& r : rings) {
    if (r.ring == 0) continue;
    if (CGAL::bounded_side_2(by_polygon[r.polygon][0]->points.begin(),
                             by_polygon[r.polygon][0]->points.end(), r.points[0],
                             K()) != CGAL::ON_BOUNDED_SIDE) {
      return absl::InvalidArgumentError(absl::StrCat(RingName(r), " is not inside its outer ring"));
    }
    for (const RingRef& other : rings) {
      if (&other == &r || other.polygon != r.polygon || other.ring == 0) continue;
      if (CGAL::bounded_side_2(other.points.begin(), other.points.end(), r.points[0], K()) ==
          CGAL::ON_BOUNDED_SIDE) {
        return absl::InvalidArgumentError(
            absl::StrCat(RingName(r), " lies inside ", RingName(other)));
      }
    }
  }
  for (std::size_t p = 0; p < polygons.size(); ++p) {
    for (std::size_t q = 0; q < polygons.size(); ++q) {
      if (p == q) continue;
      if (InsidePolygon(by_polygon[p][0]->points[0], by_polygon[q])) {
        return absl::InvalidArgumentError(
            absl::StrCat("polygon ", p, " lies inside polygon ", q, " (polygons may not overlap)"));
      }
    }
  }
  return absl::OkStatus();
}

}  // namespace qstrr::geometry::internal
