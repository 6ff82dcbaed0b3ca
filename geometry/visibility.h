// Visibility (issue 15): the part of a camera's range space that its optical centre sees past
// opaque occluders: the points of the range space joined to the centre by a straight segment
// that crosses the interior of no occluder. Each occluder casts a shadow from the centre: for a
// convex occluder, the convex hull of its vertices and of their projections from the centre far
// beyond the range space (the occluder and everything behind it); for another, the union of such
// hulls of its triangles that face the centre (a segment into its interior crosses one of
// them). The visible volume is the range space less every shadow, by booleans on exact
// constructions (CGAL's corefinement), rounded to doubles once and validated as a solid.
#ifndef QSTRR_GEOMETRY_VISIBILITY_H_
#define QSTRR_GEOMETRY_VISIBILITY_H_

#include <optional>
#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "geometry/solid.h"

namespace qstrr::geometry {

struct VisibilityStats {
  int occluders_near = 0;  // occluders whose boxes meet the range space's
  int shadows = 0;         // shadow volumes subtracted
};

// The visible part of `range_space` (a camera's frustum, in the frame of `center` and of the
// occluders) seen from `center`; nullopt when nothing of it is visible. Occluders whose boxes do
// not meet the range space's change nothing. \pre `center` is not inside an occluder.
// Errors: INVALID_ARGUMENT when the result is not a 2-manifold solid (a visible region that
// pinches to an edge or a vertex between two shadows), INTERNAL for a failure inside CGAL.
absl::StatusOr<std::optional<Solid>> VisibleVolume(const Solid& range_space,
                                                   const Eigen::Vector3d& center,
                                                   const std::vector<const Solid*>& occluders,
                                                   VisibilityStats* stats = nullptr);

}  // namespace qstrr::geometry

#endif  // QSTRR_GEOMETRY_VISIBILITY_H_
