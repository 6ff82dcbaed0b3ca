// The sliver removal of RepairMesh (geometry/mesh_repair.h) on a CGAL Surface_mesh of either
// kernel: mesh_repair.cc removes the slivers of the input (Epick), mesh_union.cc those a union
// leaves before it is rounded (Epeck). Includes CGAL: only for those translation units.
#ifndef QSTRR_GEOMETRY_INTERNAL_SLIVERS_H_
#define QSTRR_GEOMETRY_INTERNAL_SLIVERS_H_

#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Polygon_mesh_processing/shape_predicates.h>
#include <CGAL/Surface_mesh.h>

#include <cmath>

namespace qstrr::geometry::internal {

// A cap has an angle over 160 degrees (CGAL's own default for caps).
inline double CapCosine() { return std::cos(160.0 * 3.14159265358979323846 / 180.0); }

// Whether face `f` is a sliver: it has an edge no longer than `height` (a needle), or it is a cap
// whose apex lies within `height` of its longest edge's line.
template <typename Kernel>
bool IsSliver(typename CGAL::Surface_mesh<typename Kernel::Point_3>::Face_index f,
              const CGAL::Surface_mesh<typename Kernel::Point_3>& mesh, double height) {
  namespace PMP = CGAL::Polygon_mesh_processing;
  for (auto e : CGAL::halfedges_around_face(mesh.halfedge(f), mesh)) {
    if (typename Kernel::Compare_squared_distance_3()(mesh.point(mesh.source(e)),
                                                      mesh.point(mesh.target(e)),
                                                      height * height) != CGAL::LARGER) {
      return true;
    }
  }
  const auto h = PMP::is_cap_triangle_face(f, mesh, CapCosine());
  if (h == mesh.null_halfedge()) return false;
  const typename Kernel::Line_3 base(mesh.point(mesh.source(h)), mesh.point(mesh.target(h)));
  return typename Kernel::Compare_squared_distance_3()(mesh.point(mesh.target(mesh.next(h))), base,
                                                       height * height) != CGAL::LARGER;
}

template <typename Kernel>
int CountSlivers(const CGAL::Surface_mesh<typename Kernel::Point_3>& mesh, double height) {
  int n = 0;
  for (auto f : mesh.faces()) n += IsSliver<Kernel>(f, mesh, height);
  return n;
}

// Removes the slivers of `mesh` (closed, 2-manifold, triangles) with CGAL's
// remove_almost_degenerate_faces (in namespace experimental in CGAL 5.5; documented from 6.0 on,
// its thresholds as named parameters): a needle by collapsing its short edge (keeping the end that
// changes the volume least), a cap by flipping its longest edge, each where CGAL finds the
// change valid, until none is left or none can be changed. A vertex moves by at most `height`:
// needles are only the triangles with an edge no longer than it (the ratio bound of 1, the
// least CGAL takes, leaves the decision to the length bound), caps only those whose apex is as
// close to the long edge.
// Returns how many slivers are gone.
template <typename Kernel>
int RemoveSlivers(CGAL::Surface_mesh<typename Kernel::Point_3>& mesh, double height) {
  const int before = CountSlivers<Kernel>(mesh, height);
  if (before == 0) return 0;
  CGAL::Polygon_mesh_processing::experimental::remove_almost_degenerate_faces(
      mesh, CapCosine(), 1.0, height, CGAL::parameters::flip_triangle_height_threshold(height));
  return before - CountSlivers<Kernel>(mesh, height);
}

}  // namespace qstrr::geometry::internal

#endif  // QSTRR_GEOMETRY_INTERNAL_SLIVERS_H_
