// The semantic-net relations between building parts that geometry decides: above, under, equal
// height, parallel, orthogonal. (RCC-8 is geometry/rcc8.h; the relation types themselves and what
// follows from them are the ontology's and the reasoner's.)
//
// Every part is a TriangleMesh already posed into one common frame: metres, right-handed, z up.
// Nothing here is exact: each relation takes its tolerance explicitly, a length in metres or an
// angle in radians, and the named defaults below are what posed, measured data needs.
// Above/Under/EqualHeight look at the axis-aligned bounding boxes of the parts' vertices;
// Parallel/Orthogonal at the dominant plane of each part (FitPlane), so only for planar parts.
#ifndef QSTRR_GEOMETRY_SEMANTIC_RELATIONS_H_
#define QSTRR_GEOMETRY_SEMANTIC_RELATIONS_H_

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "geometry/mesh.h"

namespace qstrr::geometry {

// 1 cm: the length tolerance for posed, measured parts.
inline constexpr double kDefaultLengthTolerance = 0.01;
// 1 degree, in radians: the angle tolerance for posed, measured parts.
inline constexpr double kDefaultAngleTolerance = 3.14159265358979323846 / 180;
// A part is planar when its thickness is at most this fraction of its extent (see FitPlane).
inline constexpr double kDefaultPlanarityRatio = 0.25;

// A part's dominant plane: the points x with normal . (x - centroid) == 0.
struct PlaneFit {
  Eigen::Vector3d centroid;  // of the surface (area-weighted), m
  // Unit. Its sign carries no meaning (the relations compare normals unsigned); it is chosen so
  // that the component of largest magnitude is positive, for reproducible output.
  Eigen::Vector3d normal;
  double thickness = 0;  // m: the span of the vertices along `normal`
  double extent = 0;     // m: the span along the in-plane axis of lesser spread (see FitPlane)
};

// The dominant plane of a planar part (a wall, a floor slab, a door leaf), from the area-weighted
// covariance C of its surface, C = 1/A * integral over the surface of (x - c)(x - c)^T dA, with A
// the area and c the centroid: the normal is C's eigenvector of the smallest eigenvalue. The
// thickness is the span of the vertices along the normal; the extent is their span along the
// eigenvector of the middle eigenvalue, i.e. the lesser of the part's two in-plane dimensions, so
// a beam or a column (one long axis only) has no dominant plane.
//
// INVALID_ARGUMENT when a triangle indexes past the vertices, a vertex is not finite, the surface
// has no area, or the part is not thin: "not planar: thickness X m is more than R of its extent
// Y m" when thickness > max_thickness_ratio * extent. \pre max_thickness_ratio >= 0.
absl::StatusOr<PlaneFit> FitPlane(const TriangleMesh& mesh,
                                  double max_thickness_ratio = kDefaultPlanarityRatio);

// The angle between the planes, in radians in [0, pi/2]: between the normals taken unsigned.
double AngleBetweenPlanes(const PlaneFit& a, const PlaneFit& b);

// A is above B iff min z of A >= max z of B - tol and the xy footprints of their bounding boxes
// overlap with positive area: by more than tol in x and more than tol in y. So A may sink up to
// tol into B (a slab resting on a wall, a measured object on a table), and boxes that only touch
// or nearly touch in plan are not above one another. False when a part has no vertices.
// \pre tol >= 0, in metres.
bool Above(const TriangleMesh& a, const TriangleMesh& b, double tol);

// A is under B iff B is above A: Under(a, b, tol) == Above(b, a, tol).
bool Under(const TriangleMesh& a, const TriangleMesh& b, double tol);

// Equal height iff the z extents agree within tol at both ends: |zmin_a - zmin_b| <= tol and
// |zmax_a - zmax_b| <= tol (two walls of one storey). Symmetric. False when a part has no
// vertices. \pre tol >= 0, in metres.
bool EqualHeight(const TriangleMesh& a, const TriangleMesh& b, double tol);

// Parallel iff AngleBetweenPlanes(FitPlane(a), FitPlane(b)) <= angle_tol. FitPlane's error (with
// the default planarity ratio) when a part is not planar. \pre angle_tol >= 0, in radians.
absl::StatusOr<bool> Parallel(const TriangleMesh& a, const TriangleMesh& b, double angle_tol);

// Orthogonal iff |pi/2 - AngleBetweenPlanes(FitPlane(a), FitPlane(b))| <= angle_tol. FitPlane's
// error (with the default planarity ratio) when a part is not planar.
// \pre angle_tol >= 0, in radians.
absl::StatusOr<bool> Orthogonal(const TriangleMesh& a, const TriangleMesh& b, double angle_tol);

}  // namespace qstrr::geometry

#endif  // QSTRR_GEOMETRY_SEMANTIC_RELATIONS_H_
