// Our TriangleMesh as a CGAL Surface_mesh, for the CGAL translation units of geometry/ (this
// header includes CGAL, so it may only be included by them).
#ifndef QSTRR_GEOMETRY_INTERNAL_CGAL_MESH_H_
#define QSTRR_GEOMETRY_INTERNAL_CGAL_MESH_H_

#include <CGAL/Surface_mesh.h>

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

}  // namespace qstrr::geometry::internal

#endif  // QSTRR_GEOMETRY_INTERNAL_CGAL_MESH_H_
