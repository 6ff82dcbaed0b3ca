// The CGAL-backed steps of shape construction, behind plain types so that no CGAL header leaks
// out of the few translation units that include it (mesh_cgal.cc).
#ifndef QSTRR_GEOMETRY_INTERNAL_CGAL_OPS_H_
#define QSTRR_GEOMETRY_INTERNAL_CGAL_OPS_H_

#include <array>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "geometry/mesh.h"
#include "geometry/solid.h"

namespace qstrr::geometry::internal {

// The first pair of faces (by index) that intersect other than along the edge or vertex they
// share, or nullopt. \pre the mesh is closed and 2-manifold.
std::optional<std::pair<std::uint32_t, std::uint32_t>> FindSelfIntersection(
    const TriangleMesh& mesh);

// Flips the components whose orientation does not bound the volume (a component nested inside an
// odd number of others must face inwards). Returns whether anything was flipped.
// \pre closed, 2-manifold, consistently oriented, not self-intersecting.
bool OrientToBoundVolume(TriangleMesh* mesh);

// The convex hull of points that do not all lie in one plane, as an outward triangle mesh over
// points of the cloud: all its extreme points and, where many lie in one plane, perhaps some
// from the middle of a face or an edge. Quickhull, with CGAL's convex_hull_3 should it ever find
// its faces inconsistent (quickhull.cc).
TriangleMesh ConvexHullMesh(const std::vector<Eigen::Vector3d>& points);

// The two ways ConvexHullMesh has: Quickhull over flat arrays, nullopt when the points span no
// volume or its faces do not close into a sphere (which exact predicates should rule out), and
// CGAL's convex_hull_3 (mesh_cgal.cc).
std::optional<TriangleMesh> QuickhullMesh(const std::vector<Eigen::Vector3d>& points);
TriangleMesh CgalConvexHullMesh(const std::vector<Eigen::Vector3d>& points);

// Whether all points lie in one plane (exactly, for the coordinates as given).
bool AllCoplanar(const std::vector<Eigen::Vector3d>& points);

// The first face whose three vertices are collinear (exactly), or nullopt.
std::optional<std::uint32_t> FindCollinearFace(const TriangleMesh& mesh);

// Checks that every ring has 3 or more points and is simple (no repeated point, no two edges
// meeting other than adjacent ones at their shared end), that no two rings share a point, that
// each hole lies inside its outer ring, and that no polygon lies in another's interior. The
// message names polygon, ring (0 is the outer one) and point or edge indices.
absl::Status ValidateFootprint(const std::vector<Polygon2>& polygons);

// Whether the points lie on one line (exactly).
bool AllCollinear2(const std::vector<Eigen::Vector2d>& points);

// The polygon of smallest outer ring that holds a point of `ring` strictly inside its outer ring,
// or nullopt.
std::optional<std::size_t> SmallestRingHolding(const std::vector<Polygon2>& polygons,
                                               const Ring2& ring);

// The region checks of ValidateFootprint, exact (regularized booleans with exact constructions,
// relate_footprint.cc): each hole inside its outer ring, holes and polygons with disjoint
// interiors. Catches rings that cross at a shared vertex, which the edge tests let pass.
absl::Status CheckFootprintRegions(const std::vector<Polygon2>& polygons);

// Whether the ring turns counter-clockwise (positive area; exact sign).
bool IsCounterClockwise(const Ring2& ring);

// The closed mesh of the polygons extruded from z_min to z_max: one vertex per distinct location
// (rings that touch share it), caps by constrained Delaunay triangulation, walls split where
// another ring's point lies on an edge. Where rings touch, the mesh is pinched (not 2-manifold)
// until ResolvePinches. \pre ValidateFootprint passed; outer rings counter-clockwise, holes
// clockwise.
TriangleMesh ExtrudeFootprint(const std::vector<Polygon2>& polygons, double z_min, double z_max);

// Duplicates the vertices of non-manifold edges and vertices (CGAL's orient_polygon_soup) so
// that the mesh is 2-manifold combinatorially (it still touches itself there geometrically).
// Returns whether anything was duplicated.
bool ResolvePinches(TriangleMesh* mesh);

// The bodies of a mesh (its components, in FacesByComponent's order) with those whose bounding
// boxes meet united (mesh_union.cc: corefinement with exact constructions, one body after
// another, each union's slivers up to `sliver_height` removed and the union rounded to doubles
// before the next); bodies apart from all others are kept as they are.
struct UnitedBodies {
  TriangleMesh mesh;
  int bodies = 0;        // bodies that went into a union (0: nothing to unite)
  int bodies_after = 0;  // the components those unions make
};
// Errors: INVALID_ARGUMENT naming the body (its index) that is open or self-intersecting, or
// that could not be united with the bodies it meets (the union is not 2-manifold: they touch
// along an edge or at a vertex only; or the union before it self-intersects, once rounded, where
// the body meets it). The result is not tested for self-intersections as a whole.
// \pre each body is 2-manifold and consistently oriented.
absl::StatusOr<UnitedBodies> UniteTouchingBodies(const TriangleMesh& mesh, double sliver_height);

}  // namespace qstrr::geometry::internal

#endif  // QSTRR_GEOMETRY_INTERNAL_CGAL_OPS_H_
