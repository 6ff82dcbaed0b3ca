#include "geometry/mesh.h"

namespace qstrr::geometry {

Aabb BoundingBox(const TriangleMesh& mesh) {
  Aabb box;
  for (const Eigen::Vector3d& v : mesh.vertices) box.Extend(v);
  return box;
}

}  // namespace qstrr::geometry
