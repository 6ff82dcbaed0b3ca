#include "geometry/solid.h"

#include <algorithm>
#include <limits>
#include <tuple>

#include "Eigen/Geometry"
#include "absl/container/flat_hash_map.h"

namespace qstrr::geometry {
namespace {

// Faces are groups of triangles with the same normal (to 1e-12: a convex hull's coplanar
// triangles), crease edges those between different groups.
std::optional<ConvexFeatures> FindConvexFeatures(const TriangleMesh& mesh) {
  ConvexFeatures f;
  std::vector<std::size_t> group(mesh.triangles.size());
  std::vector<double> best_area;  // per group: the area of the triangle its normal comes from
  absl::flat_hash_map<std::tuple<std::int64_t, std::int64_t, std::int64_t>, std::size_t> by_key;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    const Eigen::Vector3d& a = mesh.vertices[tri[0]];
    const Eigen::Vector3d e1 = mesh.vertices[tri[1]] - a, e2 = mesh.vertices[tri[2]] - a;
    const Eigen::Vector3d cross = e1.cross(e2);
    const double area = cross.norm() / 2;
    const Eigen::Vector3d n = cross / (2 * area);
    // Conditioning of the normal: its direction error is about epsilon / (area / longest^2).
    const double longest2 = std::max({e1.squaredNorm(), e2.squaredNorm(), (e2 - e1).squaredNorm()});
    const double conditioning = area / longest2;
    auto key = std::make_tuple(std::llround(n.x() * 1e9), std::llround(n.y() * 1e9),
                               std::llround(n.z() * 1e9));
    auto [it, added] = by_key.emplace(key, f.normals.size());
    if (added) {
      f.normals.push_back(n);
      best_area.push_back(area);
      f.conditioning = std::min(f.conditioning, conditioning);
    } else if (area > best_area[it->second]) {
      // The largest triangle of a face gives its best-conditioned normal.
      f.normals[it->second] = n;
      best_area[it->second] = area;
    }
    group[t] = it->second;
  }
  // The work below is vertices x faces; huge hulls go to the general path instead.
  if (static_cast<double>(mesh.vertices.size()) * static_cast<double>(f.normals.size()) > 4e6) {
    return std::nullopt;
  }
  f.offsets.assign(f.normals.size(), -std::numeric_limits<double>::infinity());
  for (std::size_t g = 0; g < f.normals.size(); ++g) {
    for (const auto& v : mesh.vertices) f.offsets[g] = std::max(f.offsets[g], f.normals[g].dot(v));
  }
  // Directed edge (a, b) -> its triangle's group; a crease where (b, a) is in another group.
  std::vector<std::pair<std::uint64_t, std::size_t>> edges;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const std::uint64_t a = mesh.triangles[t][k], b = mesh.triangles[t][(k + 1) % 3];
      edges.emplace_back((a << 32) | b, group[t]);
    }
  }
  std::sort(edges.begin(), edges.end());
  for (const auto& [key, g] : edges) {
    const std::uint64_t a = key >> 32, b = key & 0xffffffffu;
    if (a > b) continue;
    auto it =
        std::lower_bound(edges.begin(), edges.end(), std::make_pair((b << 32) | a, std::size_t{0}));
    if (it == edges.end() || it->first != ((b << 32) | a) || it->second == g) continue;
    const Eigen::Vector3d d = (mesh.vertices[b] - mesh.vertices[a]).normalized();
    bool known = false;
    for (const auto& e : f.edge_directions) known = known || e.cross(d).norm() <= 1e-12;
    if (!known) f.edge_directions.push_back(d);
  }
  return f;
}

}  // namespace

Solid::Solid(Kind kind, TriangleMesh mesh, std::optional<Prism> prism, bool pinched)
    : kind_(kind), mesh_(std::move(mesh)), prism_(std::move(prism)), pinched_(pinched) {
  bounds_ = BoundingBox(mesh_);
  for (const auto& faces : FacesByComponent(mesh_)) {
    component_vertices_.push_back(mesh_.triangles[faces[0]][0]);
  }
  if (convex()) convex_features_ = FindConvexFeatures(mesh_);
}

}  // namespace qstrr::geometry
