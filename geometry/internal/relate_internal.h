// The paths of Relate (geometry/relate.h), each in its own translation unit: relate_exact.cc
// (CGAL, exact predicates), relate_corefine.cc (CGAL, exact constructions), relate_convex.cc and
// relate_tolerance.cc. All take meshes already in one common frame.
#ifndef QSTRR_GEOMETRY_INTERNAL_RELATE_INTERNAL_H_
#define QSTRR_GEOMETRY_INTERNAL_RELATE_INTERNAL_H_

#include <cstdint>
#include <optional>
#include <vector>

#include "absl/status/statusor.h"
#include "geometry/mesh.h"
#include "geometry/rcc8.h"
#include "geometry/relate.h"
#include "geometry/solid.h"

namespace qstrr::geometry::internal {

// A solid's surface in the common frame, with one vertex per connected component.
struct Surface {
  const TriangleMesh* mesh;
  const std::vector<std::uint32_t>* component_vertices;
  Aabb bounds;
};

// The exact general path: crossing triangles, inside tests, or the corefinement.
absl::StatusOr<Rcc8> RelateGeneral(const Surface& a, const Surface& b, RelatePath* path);

// The benchmark's baseline: the plain pipeline without fast paths, CGAL's surface intersection
// test and, when the surfaces meet, one corefinement (RelateByCorefinement); inside tests
// otherwise.
absl::StatusOr<Rcc8> RelateBaseline(const Surface& a, const Surface& b);

// The exact relation of two surfaces that touch but do not cross properly, by one corefinement
// with exact constructions and the classification of its patches.
absl::StatusOr<Rcc8> RelateByCorefinement(const TriangleMesh& a, const TriangleMesh& b);

// With tolerance eps > 0 (docs/rcc8.md): crossings deeper than eps, distances between the
// surfaces, and samples of each surface classified within eps against the other solid.
absl::StatusOr<Rcc8> RelateWithTolerance(const Surface& a, const Surface& b, double eps);

// The exact 2D relation of two footprints (polygons with holes in one frame) when their
// boundaries cross properly (PO) or do not meet (inside tests per ring); nullopt when they touch,
// with `touch` set (their relation is then one of EC, PO, EQ, TPP, TPPi: not DC).
std::optional<Rcc8> RelateFootprints(const std::vector<Polygon2>& a, const std::vector<Polygon2>& b,
                                     bool* touch);

// The exact 2D relation of footprints whose boundaries touch (RelateFootprints returned nullopt):
// one of EC, PO, EQ, TPP, TPPi, by regularized booleans with exact constructions.
absl::StatusOr<Rcc8> RelateTouchingFootprints(const std::vector<Polygon2>& a,
                                              const std::vector<Polygon2>& b);

// A convex solid in the common frame.
struct ConvexView {
  const std::vector<Eigen::Vector3d>* vertices;
  const ConvexFeatures* features;
};

// Two convex solids, exact predicates replaced by floating point with a margin far above its
// rounding error: decides DC, PO, NTPP and NTPPi when the configuration is clear by more than the
// margin, and returns nullopt otherwise (contact, or too close to call), for the exact path.
std::optional<Rcc8> RelateConvex(const ConvexView& a, const ConvexView& b);

// The product rule of ../shared/conformance/README.md: the relation of A x I to B x J from the
// relation of A to B and that of the interval I to J (I, J given as RCC-8 in one dimension).
Rcc8 ProductRelation(Rcc8 first, Rcc8 second);

// The one-dimensional RCC-8 relation of [a0, a1] to [b0, b1] (a0 < a1, b0 < b1), exact.
Rcc8 IntervalRelation(double a0, double a1, double b0, double b1, double tolerance = 0);

}  // namespace qstrr::geometry::internal

#endif  // QSTRR_GEOMETRY_INTERNAL_RELATE_INTERNAL_H_
