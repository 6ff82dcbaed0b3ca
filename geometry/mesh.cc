#include "geometry/mesh.h"

#include <numeric>

namespace qstrr::geometry {

Aabb BoundingBox(const TriangleMesh& mesh) {
  Aabb box;
  for (const Eigen::Vector3d& v : mesh.vertices) box.Extend(v);
  return box;
}

std::vector<std::vector<std::uint32_t>> FacesByComponent(const TriangleMesh& mesh) {
  // Union-find over the vertices joined by the triangles.
  std::vector<std::uint32_t> parent(mesh.vertices.size());
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](std::uint32_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (const auto& t : mesh.triangles) {
    parent[find(t[1])] = find(t[0]);
    parent[find(t[2])] = find(t[0]);
  }
  std::vector<std::int64_t> component_of_root(mesh.vertices.size(), -1);
  std::vector<std::vector<std::uint32_t>> components;
  for (std::uint32_t f = 0; f < mesh.triangles.size(); ++f) {
    const std::uint32_t r = find(mesh.triangles[f][0]);
    if (component_of_root[r] < 0) {
      component_of_root[r] = static_cast<std::int64_t>(components.size());
      components.emplace_back();
    }
    components[component_of_root[r]].push_back(f);
  }
  return components;
}

}  // namespace qstrr::geometry
