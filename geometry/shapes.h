// Every shape kind of qstrr reduced to a validated Solid (geometry/solid.h). Each function checks
// its input and returns INVALID_ARGUMENT naming the check that failed and where (vertex, face,
// edge, ring, point), so that a caller can prefix the field it came from.
#ifndef QSTRR_GEOMETRY_SHAPES_H_
#define QSTRR_GEOMETRY_SHAPES_H_

#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "geometry/mesh.h"
#include "geometry/pose.h"
#include "geometry/solid.h"

namespace qstrr::geometry {

// What validation did besides accepting the mesh.
struct MeshRepairs {
  bool reoriented = false;  // the mesh was inside out (or had inside-out components) and was flipped
  // The mesh was a prism whose footprint rings touch at points (not 2-manifold or touching
  // itself there): it was rebuilt from its footprint as an extruded polygon.
  bool rebuilt_as_prism = false;
};

// A closed triangle mesh, validated in this order: finite coordinates; indices in range; no
// face with a repeated or collinear vertex; every vertex used; closed (no border edge);
// 2-manifold (no edge with more than two faces, no vertex whose faces form several fans);
// consistently oriented (each edge traversed once in each direction); no self-intersection (of
// one component or between components, touching included); then reoriented to bound its volume
// with outward normals. `repairs` (optional) tells what was changed. A prism whose footprint rings
// touch at points fails the 2-manifold or self-intersection check but is accepted, rebuilt as the
// extruded polygon of its footprint (see docs/rcc8.md).
absl::StatusOr<Solid> SolidFromMesh(TriangleMesh mesh, MeshRepairs* repairs = nullptr);

// The axis-aligned box [min, max] (min < max on every axis).
absl::StatusOr<Solid> MakeBox(const Eigen::Vector3d& min, const Eigen::Vector3d& max);

// The box of half extents `half_extents` (> 0) centred at `center.translation`, its axes rotated
// by `center.rotation`.
absl::StatusOr<Solid> MakeOrientedBox(const Pose& center, const Eigen::Vector3d& half_extents);

// The convex hull of `points` (how a scanned object becomes a shape). Refused when there are
// fewer than 4 points or when they all lie in one plane (the hull would bound no volume).
absl::StatusOr<Solid> MakeConvexHull(const std::vector<Eigen::Vector3d>& points);

// Polygons with holes in the xy plane extruded from z_min to z_max (rooms from floor plans).
// Rings need 3 points, must be simple, holes must lie inside their outer ring and not touch each
// other, and the polygons' interiors must be disjoint (touching along edges or at vertices is
// allowed only between different polygons' rings when the result stays 2-manifold).
absl::StatusOr<Solid> MakeExtrudedPolygon(std::vector<Polygon2> polygons, double z_min,
                                          double z_max);

// A camera's range space: the frustum with its apex at `apex.translation`, looking along the
// apex frame's +x axis (y left, z up), of horizontal and vertical full field of view hfov and
// vfov (radians, in (0, pi)), between the distances near >= 0 and far > near along the axis.
// A frustum with near = 0 is a pyramid.
absl::StatusOr<Solid> MakeFrustum(const Pose& apex, double hfov, double vfov, double near,
                                  double far);

}  // namespace qstrr::geometry

#endif  // QSTRR_GEOMETRY_SHAPES_H_
