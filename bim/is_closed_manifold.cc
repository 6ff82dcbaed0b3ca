// IsClosedManifold (declared in bim/internal/ifc_geometry.h): kept out of the IFC++ translation
// unit so that it compiles and is tested in seconds.
#include <cstdint>
#include <utility>

#include "absl/container/flat_hash_map.h"
#include "bim/internal/ifc_geometry.h"

namespace qstrr::bim::internal {

bool IsClosedManifold(const geometry::TriangleMesh& mesh) {
  if (mesh.triangles.empty()) return false;
  // Each directed edge once, and its reverse once.
  absl::flat_hash_map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = t[k], b = t[(k + 1) % 3];
      if (a == b) return false;
      if (++directed[{a, b}] > 1) return false;
    }
  }
  for (const auto& [edge, count] : directed) {
    if (!directed.contains({edge.second, edge.first})) return false;
  }
  return true;
}

}  // namespace qstrr::bim::internal
