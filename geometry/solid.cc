#include "geometry/solid.h"

#include <numeric>

namespace qstrr::geometry {
namespace {

// Union-find over vertices joined by the triangles' edges.
std::vector<std::uint32_t> OneVertexPerComponent(const TriangleMesh& mesh) {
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
  std::vector<std::uint32_t> roots;
  std::vector<bool> seen(mesh.vertices.size(), false);
  for (const auto& t : mesh.triangles) {
    std::uint32_t r = find(t[0]);
    if (!seen[r]) {
      seen[r] = true;
      roots.push_back(t[0]);
    }
  }
  return roots;
}

}  // namespace

Solid::Solid(Kind kind, TriangleMesh mesh, std::optional<Prism> prism)
    : kind_(kind), mesh_(std::move(mesh)), prism_(std::move(prism)) {
  bounds_ = BoundingBox(mesh_);
  component_vertices_ = OneVertexPerComponent(mesh_);
}

}  // namespace qstrr::geometry
