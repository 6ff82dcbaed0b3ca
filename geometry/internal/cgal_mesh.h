// Our TriangleMesh as a CGAL Surface_mesh, for the CGAL translation units of geometry/ (this
// header includes CGAL, so it may only be included by them).
#ifndef QSTRR_GEOMETRY_INTERNAL_CGAL_MESH_H_
#define QSTRR_GEOMETRY_INTERNAL_CGAL_MESH_H_

#include <CGAL/Surface_mesh.h>

#include <array>
#include <cstdint>
#include <vector>

#include "geometry/mesh.h"

namespace qstrr::geometry::internal {

// Vertex i and face i of `mesh` are Vertex_index(i) and Face_index(i) of the result, in the
// point type of the kernel chosen (exact or not). \pre `mesh` is 2-manifold (else add_face
// drops the faces it cannot add).
template <typename Point>
CGAL::Surface_mesh<Point> ToSurfaceMesh(const TriangleMesh& mesh) {
  using Mesh = CGAL::Surface_mesh<Point>;
  Mesh out;
  out.reserve(mesh.vertices.size(), mesh.triangles.size() * 3 / 2, mesh.triangles.size());
  for (const auto& v : mesh.vertices) out.add_vertex(Point(v.x(), v.y(), v.z()));
  for (const auto& t : mesh.triangles) {
    out.add_face(typename Mesh::Vertex_index(t[0]), typename Mesh::Vertex_index(t[1]),
                 typename Mesh::Vertex_index(t[2]));
  }
  return out;
}

// Back to our mesh: vertices in the Surface_mesh's order less those removed (by collapses), each
// given by `to_double(point)`; faces in its order.
template <typename Point, typename ToDouble>
TriangleMesh FromSurfaceMesh(const CGAL::Surface_mesh<Point>& m, ToDouble to_double) {
  using Mesh = CGAL::Surface_mesh<Point>;
  TriangleMesh out;
  std::vector<std::uint32_t> index(m.number_of_vertices() + m.number_of_removed_vertices(), 0);
  for (typename Mesh::Vertex_index v : m.vertices()) {
    index[v] = static_cast<std::uint32_t>(out.vertices.size());
    const Point& p = m.point(v);
    out.vertices.emplace_back(to_double(p.x()), to_double(p.y()), to_double(p.z()));
  }
  for (typename Mesh::Face_index f : m.faces()) {
    std::array<std::uint32_t, 3> t;
    int k = 0;
    for (typename Mesh::Vertex_index v : CGAL::vertices_around_face(m.halfedge(f), m)) {
      t[k++] = index[v];
    }
    out.triangles.push_back(t);
  }
  return out;
}

}  // namespace qstrr::geometry::internal

#endif  // QSTRR_GEOMETRY_INTERNAL_CGAL_MESH_H_
