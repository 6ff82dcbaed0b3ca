#include "geometry/mesh_io.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "Eigen/Core"
#include "Eigen/Geometry"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/strip.h"
#include "geometry/internal/mesh_faces.h"

namespace qstrr::geometry {

using internal::Triangle;

// ---------------------------------------------------------------------------------------------
// Files and writers.

absl::StatusOr<TriangleMesh> ReadMeshFile(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  const std::size_t dot = path.find_last_of('.');
  const std::string extension =
      dot != std::string::npos && (slash == std::string::npos || dot > slash)
          ? absl::AsciiStrToLower(path.substr(dot))
          : "";
  absl::StatusOr<TriangleMesh> (*parse)(absl::string_view, absl::string_view) = nullptr;
  if (extension == ".off") {
    parse = &ParseOff;
  } else if (extension == ".ply") {
    parse = &ParsePly;
  } else if (extension == ".obj") {
    parse = &ParseObj;
  } else {
    return absl::InvalidArgumentError(
        absl::StrCat(path, ": unknown mesh format (the extension is '", extension,
                     "'); accepted formats: .off, .ply, .obj, in any case"));
  }
  auto io_error = [&](int error_number) {
    const std::string reason = std::error_code(error_number, std::generic_category()).message();
    const std::string message = absl::StrCat(path, ": cannot read the file: ", reason);
    return error_number == ENOENT || error_number == ENOTDIR ? absl::NotFoundError(message)
                                                             : absl::InvalidArgumentError(message);
  };
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) return io_error(errno);
  std::string bytes;
  char buffer[1 << 16];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof(buffer), file)) > 0) bytes.append(buffer, n);
  const int read_error = std::ferror(file) ? errno : 0;
  std::fclose(file);
  if (read_error != 0) return io_error(read_error);
  return parse(bytes, path);
}

std::string WriteOff(const TriangleMesh& mesh) {
  std::string out = absl::StrCat("OFF\n", mesh.vertices.size(), " ", mesh.triangles.size(), " 0\n");
  for (const Eigen::Vector3d& v : mesh.vertices) {
    absl::StrAppendFormat(&out, "%.17g %.17g %.17g\n", v.x(), v.y(), v.z());
  }
  for (const Triangle& t : mesh.triangles)
    absl::StrAppend(&out, "3 ", t[0], " ", t[1], " ", t[2], "\n");
  return out;
}

std::string WriteObj(const TriangleMesh& mesh) {
  std::string out;
  for (const Eigen::Vector3d& v : mesh.vertices) {
    absl::StrAppendFormat(&out, "v %.17g %.17g %.17g\n", v.x(), v.y(), v.z());
  }
  for (const Triangle& t : mesh.triangles) {
    absl::StrAppend(&out, "f ", t[0] + std::uint64_t{1}, " ", t[1] + std::uint64_t{1}, " ",
                    t[2] + std::uint64_t{1}, "\n");
  }
  return out;
}

namespace {

template <typename T>
void AppendLittleEndian(T value, std::string* out) {
  char b[sizeof(T)];
  std::memcpy(b, &value, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) std::reverse(b, b + sizeof(T));
  out->append(b, sizeof(T));
}

}  // namespace

std::string WritePly(const TriangleMesh& mesh, bool binary) {
  std::string out = absl::StrCat("ply\nformat ", binary ? "binary_little_endian" : "ascii",
                                 " 1.0\nelement vertex ", mesh.vertices.size(),
                                 "\nproperty double x\nproperty double y\nproperty double z\n",
                                 "element face ", mesh.triangles.size(),
                                 "\nproperty list uchar uint vertex_indices\n", "end_header\n");
  for (const Eigen::Vector3d& v : mesh.vertices) {
    if (!binary) {
      absl::StrAppendFormat(&out, "%.17g %.17g %.17g\n", v.x(), v.y(), v.z());
      continue;
    }
    for (int i = 0; i < 3; ++i) AppendLittleEndian(v[i], &out);
  }
  for (const Triangle& t : mesh.triangles) {
    if (!binary) {
      absl::StrAppend(&out, "3 ", t[0], " ", t[1], " ", t[2], "\n");
      continue;
    }
    AppendLittleEndian(std::uint8_t{3}, &out);
    for (std::uint32_t index : t) AppendLittleEndian(index, &out);
  }
  return out;
}

}  // namespace qstrr::geometry
