// Triangle meshes: the one representation every shape kind reduces to. A `TriangleMesh` is plain
// data (what a file or the API holds); a `Solid` (geometry/solid.h) is a mesh that passed
// validation, with what is special about its kind kept for the fast paths of Relate.
#ifndef QSTRR_GEOMETRY_MESH_H_
#define QSTRR_GEOMETRY_MESH_H_

#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include "Eigen/Core"

namespace qstrr::geometry {

// Vertex positions (metres) and triangles as indices into `vertices`, counter-clockwise seen from
// outside when the mesh bounds a volume.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

// An axis-aligned box, closed: it contains its faces. Empty when min > max on some axis.
struct Aabb {
  Eigen::Vector3d min = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d max = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());

  void Extend(const Eigen::Vector3d& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  void Extend(const Aabb& b) {
    min = min.cwiseMin(b.min);
    max = max.cwiseMax(b.max);
  }
  bool Empty() const { return (min.array() > max.array()).any(); }
  // Whether the closed boxes share a point (touching counts).
  bool Intersects(const Aabb& b) const {
    return (min.array() <= b.max.array()).all() && (b.min.array() <= max.array()).all();
  }
  Aabb Inflated(double d) const { return Aabb{min.array() - d, max.array() + d}; }
};

// The bounding box of the mesh's vertices.
Aabb BoundingBox(const TriangleMesh& mesh);

// The triangles of each connected component (triangles joined by shared vertices), components in
// the order of their first triangle. \pre indices in range.
std::vector<std::vector<std::uint32_t>> FacesByComponent(const TriangleMesh& mesh);

}  // namespace qstrr::geometry

#endif  // QSTRR_GEOMETRY_MESH_H_
