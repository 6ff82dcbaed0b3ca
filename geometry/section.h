// Horizontal sections (issue 15, floor coverage): what a solid is at one height, and what an
// occluder hides of that height from a camera's optical centre. Plain doubles, no CGAL: the
// exact booleans on the polygons are plan_regions.h's.
#ifndef QSTRR_GEOMETRY_SECTION_H_
#define QSTRR_GEOMETRY_SECTION_H_

#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "geometry/mesh.h"
#include "geometry/solid.h"

namespace qstrr::geometry {

// The section of `solid` (in its own frame) by the plane z = `z`: polygons with holes
// (counter-clockwise outer rings, clockwise holes, no ring repeated), empty when the plane
// misses the solid's interior or only touches its boundary. A prism between its heights is its
// footprint; another solid's triangles are cut where they cross the plane (a vertex on the plane
// counts as above it, so that faces lying in the plane give nothing). Errors: INTERNAL when the
// cuts do not close into rings (a mesh that is not closed).
absl::StatusOr<std::vector<Polygon2>> Section(const Solid& solid, double z);
absl::StatusOr<std::vector<Polygon2>> SectionOfMesh(const TriangleMesh& mesh, double z);

// The section by the plane z = `z` of the convex hull of `points`: a convex ring
// (counter-clockwise), empty when the plane misses it or the section has no area.
Ring2 ConvexSection(const std::vector<Eigen::Vector3d>& points, double z);

// What the convex hull of `points` hides from `center` on the plane z = `z`: the points x of
// the plane whose segment to `center` meets the hull, as a convex ring (counter-clockwise;
// empty when it hides nothing there). The shadow goes off to infinity where the hull reaches the
// height of the centre; it is cut where its points lie `reach` times farther from the centre
// than the hull's, far beyond the camera's view when `reach` is large (1e4).
// \pre `center` is outside the hull.
Ring2 ShadowOnPlane(const Eigen::Vector3d& center, const std::vector<Eigen::Vector3d>& points,
                    double z, double reach = 1e4);

// The convex hull of `points` in the plane, counter-clockwise, without collinear points; fewer
// than 3 points when they span no area.
Ring2 ConvexHull2(std::vector<Eigen::Vector2d> points);

// The signed area of a ring (positive when counter-clockwise).
double SignedArea(const Ring2& ring);

}  // namespace qstrr::geometry

#endif  // QSTRR_GEOMETRY_SECTION_H_
