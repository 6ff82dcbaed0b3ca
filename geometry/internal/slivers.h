// The sliver removal of RepairMesh (geometry/mesh_repair.h) on a CGAL Surface_mesh of either
// kernel: mesh_repair.cc removes the slivers of the input (Epick), mesh_union.cc those a union
// leaves before it is rounded (Epeck). Includes CGAL: only for those translation units.
#ifndef QSTRR_GEOMETRY_INTERNAL_SLIVERS_H_
#define QSTRR_GEOMETRY_INTERNAL_SLIVERS_H_

#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Polygon_mesh_processing/shape_predicates.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "Eigen/Geometry"

namespace qstrr::geometry::internal {

// A cap has an angle over 160 degrees (CGAL's own default for caps).
inline double CapCosine() { return std::cos(160.0 * 3.14159265358979323846 / 180.0); }

// Whether face `f` is a sliver: it has an edge no longer than `height` (a needle), or it is a cap
// whose apex lies within `height` of its longest edge's line. Decided exactly, after a test in
// doubles that clears the faces far from either bound (most of them; with Epeck the exact test
// costs constructions).
template <typename Kernel>
bool IsSliver(typename CGAL::Surface_mesh<typename Kernel::Point_3>::Face_index f,
              const CGAL::Surface_mesh<typename Kernel::Point_3>& mesh, double height) {
  namespace PMP = CGAL::Polygon_mesh_processing;
  const auto h0 = mesh.halfedge(f);
  const typename Kernel::Point_3* p[3] = {&mesh.point(mesh.source(h0)),
                                          &mesh.point(mesh.target(h0)),
                                          &mesh.point(mesh.target(mesh.next(h0)))};
  {
    Eigen::Vector3d q[3];
    for (int k = 0; k < 3; ++k) {
      q[k] = {CGAL::to_double(p[k]->x()), CGAL::to_double(p[k]->y()), CGAL::to_double(p[k]->z())};
    }
    double longest = 0, shortest = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k) {
      const double l = (q[(k + 1) % 3] - q[k]).norm();
      longest = std::max(longest, l);
      shortest = std::min(shortest, l);
    }
    const double doubled_area = (q[1] - q[0]).cross(q[2] - q[0]).norm();
    // Twice the bounds: far above the errors of doubles (coordinates of metres, bounds of
    // micrometres).
    if (shortest > 2 * height && doubled_area > 2 * height * longest) return false;
  }
  for (int k = 0; k < 3; ++k) {
    if (typename Kernel::Compare_squared_distance_3()(*p[k], *p[(k + 1) % 3], height * height) !=
        CGAL::LARGER) {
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
std::vector<typename CGAL::Surface_mesh<typename Kernel::Point_3>::Face_index> Slivers(
    const CGAL::Surface_mesh<typename Kernel::Point_3>& mesh, double height) {
  std::vector<typename CGAL::Surface_mesh<typename Kernel::Point_3>::Face_index> out;
  for (auto f : mesh.faces()) {
    if (IsSliver<Kernel>(f, mesh, height)) out.push_back(f);
  }
  return out;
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
  const auto slivers = Slivers<Kernel>(mesh, height);
  if (slivers.empty()) return 0;
  // Given the slivers only, CGAL looks at them and at the faces its changes make.
  CGAL::Polygon_mesh_processing::experimental::remove_almost_degenerate_faces(
      slivers, mesh, CapCosine(), 1.0, height,
      CGAL::parameters::flip_triangle_height_threshold(height));
  return static_cast<int>(slivers.size() - Slivers<Kernel>(mesh, height).size());
}

}  // namespace qstrr::geometry::internal

#endif  // QSTRR_GEOMETRY_INTERNAL_SLIVERS_H_
