// Floating-point distances between triangles and their parts, for the tolerance path of Relate.
// Not exact: errors are a few ulps of the coordinates, far below any tolerance in use.
#ifndef QSTRR_GEOMETRY_INTERNAL_TRIANGLE_DISTANCE_H_
#define QSTRR_GEOMETRY_INTERNAL_TRIANGLE_DISTANCE_H_

#include <optional>

#include "Eigen/Core"

namespace qstrr::geometry::internal {

struct Tri {
  Eigen::Vector3d a, b, c;
};

// Squared distance from p to the closed triangle t (which may be degenerate).
double PointTriangleDistanceSquared(const Eigen::Vector3d& p, const Tri& t);

// Squared distance between the closed segments pq and rs.
double SegmentSegmentDistanceSquared(const Eigen::Vector3d& p, const Eigen::Vector3d& q,
                                     const Eigen::Vector3d& r, const Eigen::Vector3d& s);

// Squared distance between two closed triangles (0 when they intersect).
double TriangleDistanceSquared(const Tri& s, const Tri& t);

// How deeply two triangles cross: for transversal triangles whose intersection is a segment,
// rho * sin(angle between their planes), where rho is the distance from the segment's midpoint
// to the nearer of the two triangles' borders. The width of the thinnest of the four wedges the
// crossing makes, at that midpoint; 0 when they do not cross.
double CrossingDepth(const Tri& s, const Tri& t);

}  // namespace qstrr::geometry::internal

#endif  // QSTRR_GEOMETRY_INTERNAL_TRIANGLE_DISTANCE_H_
