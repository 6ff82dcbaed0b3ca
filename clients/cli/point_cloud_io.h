// Point-cloud files for `qstrr map upload|get`: PLY (ASCII, binary little- and big-endian),
// PCD (ASCII and binary) and XYZ (one point a line). Reading keeps x, y, z, the normals, an
// intensity and per-point labels when the file has them; other properties are skipped. Errors
// (INVALID_ARGUMENT) name the file and the line, or the byte offset, and what was wrong.
#ifndef QSTRR_CLIENTS_CLI_POINT_CLOUD_IO_H_
#define QSTRR_CLIENTS_CLI_POINT_CLOUD_IO_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace qstrr::cli {

struct PointCloud {
  std::vector<float> xyz;        // 3 a point
  std::vector<float> normals;    // empty, or 3 a point
  std::vector<float> intensity;  // empty, or 1 a point
  std::vector<uint32_t> labels;  // empty, or 1 a point
  std::size_t size() const { return xyz.size() / 3; }
};

enum class CloudFormat { kPly, kPcd, kXyz };

// The format named (ply, pcd, xyz), or else the one of the file's extension.
absl::StatusOr<CloudFormat> CloudFormatOf(const std::string& path, const std::string& named);

// Parses `bytes` (the whole file); `name` is for messages.
absl::StatusOr<PointCloud> ReadCloud(absl::string_view bytes, CloudFormat format,
                                     absl::string_view name);
// The file's text or bytes; binary PLY is little-endian.
std::string WriteCloud(const PointCloud& cloud, CloudFormat format, bool ascii);

}  // namespace qstrr::cli

#endif  // QSTRR_CLIENTS_CLI_POINT_CLOUD_IO_H_
