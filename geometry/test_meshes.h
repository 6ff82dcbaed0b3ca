// Small mesh helpers for geometry/'s unit tests (header only, no CGAL).
#ifndef QSTRR_GEOMETRY_TEST_MESHES_H_
#define QSTRR_GEOMETRY_TEST_MESHES_H_

#include <cstdint>

#include "Eigen/Core"
#include "geometry/mesh.h"

namespace qstrr::geometry::testing {

// `m` moved by `d`.
inline TriangleMesh Translated(TriangleMesh m, const Eigen::Vector3d& d) {
  for (auto& v : m.vertices) v += d;
  return m;
}

// The vertices and triangles of `a`, then those of `b` (their indices shifted): one mesh, each
// its components.
inline TriangleMesh Merged(const TriangleMesh& a, const TriangleMesh& b) {
  TriangleMesh m = a;
  const std::uint32_t n = static_cast<std::uint32_t>(a.vertices.size());
  m.vertices.insert(m.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (auto t : b.triangles) m.triangles.push_back({t[0] + n, t[1] + n, t[2] + n});
  return m;
}

}  // namespace qstrr::geometry::testing

#endif  // QSTRR_GEOMETRY_TEST_MESHES_H_
