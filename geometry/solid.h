// A Solid is a shape that passed validation: a closed, 2-manifold, consistently and outward
// oriented, non-self-intersecting triangle mesh (one or more components) in its local frame,
// together with what is special about its kind, which Relate uses for its fast paths:
//   - an axis-aligned box (the mesh is its 12 triangles),
//   - convex (boxes, oriented boxes, convex hulls, frusta),
//   - a prism: polygons with holes in the xy plane extruded between two heights.
// Solids are made by the functions of geometry/shapes.h. They are immutable and may be shared
// between threads for reading.
#ifndef QSTRR_GEOMETRY_SOLID_H_
#define QSTRR_GEOMETRY_SOLID_H_

#include <optional>
#include <vector>

#include "Eigen/Core"
#include "geometry/mesh.h"

namespace qstrr::geometry {

// A closed polygon ring in the xy plane; the first point is not repeated at the end.
using Ring2 = std::vector<Eigen::Vector2d>;

// An outer ring and the holes inside it (any orientation on input; normalized to a
// counter-clockwise outer ring and clockwise holes).
struct Polygon2 {
  Ring2 outer;
  std::vector<Ring2> holes;
};

// Polygons with pairwise disjoint interiors extruded from z_min to z_max (z_min < z_max).
struct Prism {
  std::vector<Polygon2> footprint;
  double z_min = 0;
  double z_max = 0;
};

// The faces and crease-edge directions of a convex solid in its local frame, for the separating
// axis tests of Relate. Each face's plane is n . x = offset with n a unit outward normal and the
// offset the largest n . v over the vertices, so that the solid lies in every halfspace.
struct ConvexFeatures {
  std::vector<Eigen::Vector3d> normals;
  std::vector<double> offsets;
  std::vector<Eigen::Vector3d> edge_directions;  // unit; one per direction
  // The worst face normal's conditioning: area / longest edge^2 of the triangle it comes from
  // (its direction is good to about epsilon / conditioning).
  double conditioning = 1;
};

class Solid {
 public:
  enum class Kind { kMesh, kBox, kConvex, kPrism };

  // `pinched`: the mesh touches itself along edges or at vertices where a prism's rings touch
  // (its vertices there are duplicated so that it is 2-manifold combinatorially).
  Solid(Kind kind, TriangleMesh mesh, std::optional<Prism> prism = std::nullopt,
        bool pinched = false);

  Kind kind() const { return kind_; }
  const TriangleMesh& mesh() const { return mesh_; }
  const Aabb& bounds() const { return bounds_; }
  // Boxes and convex solids.
  bool convex() const { return kind_ == Kind::kBox || kind_ == Kind::kConvex; }
  // Set for prisms only.
  const std::optional<Prism>& prism() const { return prism_; }
  // One vertex index per connected component of the surface (for inside tests when the
  // boundaries of two solids do not meet).
  const std::vector<std::uint32_t>& component_vertices() const { return component_vertices_; }
  bool pinched() const { return pinched_; }
  // Set for boxes and convex solids (but huge convex hulls, for which the general path is
  // cheaper).
  const std::optional<ConvexFeatures>& convex_features() const { return convex_features_; }

 private:
  Kind kind_;
  TriangleMesh mesh_;
  Aabb bounds_;
  std::optional<Prism> prism_;
  std::vector<std::uint32_t> component_vertices_;
  std::optional<ConvexFeatures> convex_features_;
  bool pinched_ = false;
};

}  // namespace qstrr::geometry

#endif  // QSTRR_GEOMETRY_SOLID_H_
