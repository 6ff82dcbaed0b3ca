// Faces of mesh files into triangles, shared by the readers of geometry/mesh_io.h (mesh_io_text.cc
// for OFF and OBJ, mesh_io_ply.cc for PLY): index checks with the messages they name, and ear
// clipping of polygons with more than three vertices.
#ifndef QSTRR_GEOMETRY_INTERNAL_MESH_FACES_H_
#define QSTRR_GEOMETRY_INTERNAL_MESH_FACES_H_

#include <array>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "Eigen/Core"
#include "absl/status/status.h"
#include "geometry/mesh.h"

namespace qstrr::geometry::internal {

using Triangle = std::array<std::uint32_t, 3>;

// Indices are 32 bits wide, so a mesh has at most this many vertices.
inline constexpr std::int64_t kMaxVertices = std::int64_t{1} << 32;

inline bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

// Appends the n - 2 triangles of the polygon `face` (n > 3 distinct indices into `vertices`), by
// ear clipping in the plane of its Newell normal, in the polygon's own orientation.
void TriangulatePolygon(const std::vector<Eigen::Vector3d>& vertices,
                        std::span<const std::uint32_t> face, std::vector<Triangle>* triangles);

// Checks one face and appends its triangles. `written` holds the vertex indices as the file
// wrote them (for the messages), `resolved` the same counted from 0. Errors are bare reasons;
// the caller says where.
absl::Status AddFace(std::span<const std::int64_t> written, std::span<const std::int64_t> resolved,
                     const std::vector<Eigen::Vector3d>& vertices,
                     std::vector<Triangle>* triangles);

// Faces kept until every vertex has been read (OBJ and PLY may list faces first), with where
// each came from.
struct PendingFaces {
  std::vector<std::int64_t> written;   // all faces' indices in a row
  std::vector<std::int64_t> resolved;  // the same counted from 0; empty when equal to `written`
  std::vector<std::size_t> ends;       // one past each face's last index
  std::vector<int> lines;              // each face's line (text formats)

  // Checks and triangulates every face; `where(face, line)` is the prefix of its messages.
  absl::Status Triangulate(const std::function<std::string(std::size_t, int)>& where,
                           TriangleMesh* mesh) const;
};

}  // namespace qstrr::geometry::internal

#endif  // QSTRR_GEOMETRY_INTERNAL_MESH_FACES_H_
