// Reader of PLY meshes, ascii and binary (geometry/mesh_io.h).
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
#include "geometry/mesh_io.h"

namespace qstrr::geometry {

using internal::IsSpace;
using internal::kMaxVertices;
using internal::PendingFaces;

namespace {

// ---------------------------------------------------------------------------------------------
// PLY.

enum class Scalar { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

struct ScalarInfo {
  absl::string_view name;  // the PLY 1.0 name; the sized alias is in kScalarAliases
  int size;
  bool integer;
  double min, max;  // of the integer types
};

constexpr ScalarInfo kScalars[] = {
    {"char", 1, true, -128, 127},
    {"uchar", 1, true, 0, 255},
    {"short", 2, true, -32768, 32767},
    {"ushort", 2, true, 0, 65535},
    {"int", 4, true, -2147483648.0, 2147483647.0},
    {"uint", 4, true, 0, 4294967295.0},
    {"float", 4, false, 0, 0},
    {"double", 8, false, 0, 0},
};
constexpr absl::string_view kScalarAliases[] = {"int8",  "uint8",  "int16",   "uint16",
                                                "int32", "uint32", "float32", "float64"};

const ScalarInfo& Info(Scalar t) { return kScalars[static_cast<int>(t)]; }

std::optional<Scalar> ScalarNamed(absl::string_view name) {
  for (int i = 0; i < 8; ++i) {
    if (name == kScalars[i].name || name == kScalarAliases[i]) return static_cast<Scalar>(i);
  }
  return std::nullopt;
}

struct PlyProperty {
  std::string name;
  Scalar type;  // of the items, for a list
  bool list = false;
  Scalar count_type = Scalar::kUint8;
};

struct PlyElement {
  std::string name;
  std::int64_t count = 0;
  int line = 0;  // of its declaration
  std::vector<PlyProperty> properties;
};

enum class PlyFormat { kAscii, kBinaryLittleEndian, kBinaryBigEndian };

struct PlyHeader {
  PlyFormat format = PlyFormat::kAscii;
  std::vector<PlyElement> elements;
  std::size_t body_offset = 0;  // of the first byte after "end_header\n"
  int lines = 0;                // in the header
};

absl::StatusOr<PlyHeader> ParsePlyHeader(absl::string_view bytes, absl::string_view source_name) {
  PlyHeader header;
  bool has_format = false;
  std::size_t pos = 0;
  auto error = [&](absl::string_view what) {
    return absl::InvalidArgumentError(absl::StrCat(source_name, ":", header.lines, ": ", what));
  };
  while (true) {
    const std::size_t end = bytes.find('\n', pos);
    if (end == absl::string_view::npos) {
      if (header.lines == 0) {
        return absl::InvalidArgumentError(
            absl::StrCat(source_name, ": not a PLY file (no 'ply' line)"));
      }
      return absl::InvalidArgumentError(
          absl::StrCat(source_name, ": the header has no end_header"));
    }
    absl::string_view line = bytes.substr(pos, end - pos);
    pos = end + 1;
    ++header.lines;
    std::vector<absl::string_view> words;
    for (std::size_t i = 0; i < line.size();) {
      while (i < line.size() && IsSpace(line[i])) ++i;
      std::size_t start = i;
      while (i < line.size() && !IsSpace(line[i])) ++i;
      if (i > start) words.push_back(line.substr(start, i - start));
    }
    if (header.lines == 1) {
      if (words.size() != 1 || words[0] != "ply") return error("not a PLY file (no 'ply' line)");
      continue;
    }
    if (words.empty() || words[0] == "comment" || words[0] == "obj_info") continue;
    if (words[0] == "format") {
      if (words.size() != 3) return error("expected 'format <type> 1.0'");
      if (words[1] == "ascii") {
        header.format = PlyFormat::kAscii;
      } else if (words[1] == "binary_little_endian") {
        header.format = PlyFormat::kBinaryLittleEndian;
      } else if (words[1] == "binary_big_endian") {
        header.format = PlyFormat::kBinaryBigEndian;
      } else {
        return error(absl::StrCat("unknown format '", words[1], "'"));
      }
      if (words[2] != "1.0") return error(absl::StrCat("unsupported version '", words[2], "'"));
      has_format = true;
    } else if (words[0] == "element") {
      PlyElement& element = header.elements.emplace_back();
      if (words.size() != 3 || !absl::SimpleAtoi(words[2], &element.count) || element.count < 0) {
        return error("expected 'element <name> <count>'");
      }
      element.name = std::string(words[1]);
      element.line = header.lines;
    } else if (words[0] == "property") {
      if (header.elements.empty()) return error("property before any element");
      PlyProperty property;
      const bool list = words.size() == 5 && words[1] == "list";
      if (!list && words.size() != 3) {
        return error("expected 'property <type> <name>' or 'property list <type> <type> <name>'");
      }
      for (std::size_t i = list ? 2 : 1; i + 1 < words.size(); ++i) {
        if (!ScalarNamed(words[i])) {
          return error(absl::StrCat("unknown property type '", words[i], "'"));
        }
      }
      property.list = list;
      property.type = *ScalarNamed(words[words.size() - 2]);
      if (list) {
        property.count_type = *ScalarNamed(words[2]);
        if (!Info(property.count_type).integer) {
          return error(absl::StrCat("list length type '", words[2], "' is not an integer type"));
        }
      }
      property.name = std::string(words.back());
      header.elements.back().properties.push_back(std::move(property));
    } else if (words[0] == "end_header") {
      if (!has_format) return error("end_header before the format line");
      header.body_offset = pos;
      return header;
    } else {
      return error(absl::StrCat("unknown header line '", words[0], "'"));
    }
  }
}

// Reads the values after the header, in either byte order or as ascii words. Errors are bare
// reasons; the caller says where.
class PlyBodyReader {
 public:
  PlyBodyReader(absl::string_view body, PlyFormat format, int header_lines)
      : body_(body),
        ascii_(format == PlyFormat::kAscii),
        swap_((format == PlyFormat::kBinaryLittleEndian) !=
              (std::endian::native == std::endian::little)),
        line_(header_lines + 1) {}

  bool ascii() const { return ascii_; }
  // For ascii, the line of the last word read, or of the end of the data.
  int line() const { return line_; }

  // Reads one value of type `t`; every PLY scalar is exact as a double.
  absl::Status Read(Scalar t, double* value) {
    return ascii_ ? ReadWord(t, value) : ReadBinary(t, value);
  }

  absl::Status Skip(Scalar t, std::int64_t n) {
    if (!ascii_) {
      const std::size_t size = Info(t).size;
      if (static_cast<std::uint64_t>(n) > (body_.size() - pos_) / size) return EndOfData();
      pos_ += n * size;
      return absl::OkStatus();
    }
    absl::string_view word;
    for (std::int64_t i = 0; i < n; ++i) {
      if (!NextWord(&word)) return EndOfData();
    }
    return absl::OkStatus();
  }

 private:
  static absl::Status EndOfData() { return absl::InvalidArgumentError("unexpected end of data"); }

  bool NextWord(absl::string_view* word) {
    while (pos_ < body_.size() && (IsSpace(body_[pos_]) || body_[pos_] == '\n')) {
      if (body_[pos_++] == '\n') ++line_;
    }
    const std::size_t start = pos_;
    while (pos_ < body_.size() && !IsSpace(body_[pos_]) && body_[pos_] != '\n') ++pos_;
    *word = body_.substr(start, pos_ - start);
    return pos_ > start;
  }

  absl::Status ReadWord(Scalar t, double* value) {
    absl::string_view word;
    if (!NextWord(&word)) return EndOfData();
    const ScalarInfo& info = Info(t);
    if (!info.integer) {
      if (absl::SimpleAtod(word, value)) return absl::OkStatus();
      return absl::InvalidArgumentError(absl::StrCat("bad number '", word, "'"));
    }
    std::int64_t i = 0;
    if (!absl::SimpleAtoi(word, &i)) {
      return absl::InvalidArgumentError(absl::StrCat("bad integer '", word, "'"));
    }
    *value = static_cast<double>(i);
    if (*value < info.min || *value > info.max) {
      return absl::InvalidArgumentError(
          absl::StrCat("value ", word, " out of range for ", info.name));
    }
    return absl::OkStatus();
  }

  absl::Status ReadBinary(Scalar t, double* value) {
    const std::size_t size = Info(t).size;
    if (body_.size() - pos_ < size) return EndOfData();
    unsigned char b[8];
    std::memcpy(b, body_.data() + pos_, size);
    pos_ += size;
    if (swap_) std::reverse(b, b + size);
    auto as = [&b]<typename T>(T) {
      T v;
      std::memcpy(&v, b, sizeof(T));
      return static_cast<double>(v);
    };
    switch (t) {
      case Scalar::kInt8:
        *value = as(std::int8_t{});
        break;
      case Scalar::kUint8:
        *value = as(std::uint8_t{});
        break;
      case Scalar::kInt16:
        *value = as(std::int16_t{});
        break;
      case Scalar::kUint16:
        *value = as(std::uint16_t{});
        break;
      case Scalar::kInt32:
        *value = as(std::int32_t{});
        break;
      case Scalar::kUint32:
        *value = as(std::uint32_t{});
        break;
      case Scalar::kFloat32:
        *value = as(float{});
        break;
      case Scalar::kFloat64:
        *value = as(double{});
        break;
    }
    return absl::OkStatus();
  }

  absl::string_view body_;
  bool ascii_;
  bool swap_;
  std::size_t pos_ = 0;
  int line_;
};

// What a property means to the mesh.
enum class Role { kSkip, kX, kY, kZ, kIndices };

}  // namespace

absl::StatusOr<TriangleMesh> ParsePly(absl::string_view bytes, absl::string_view source_name) {
  absl::StatusOr<PlyHeader> header = ParsePlyHeader(bytes, source_name);
  if (!header.ok()) return header.status();
  auto header_error = [&](const PlyElement& e, absl::string_view what) {
    return absl::InvalidArgumentError(absl::StrCat(source_name, ":", e.line, ": ", what));
  };

  // The first "vertex" and "face" elements are the mesh; every other one is skipped.
  std::vector<std::vector<Role>> roles(header->elements.size());
  const PlyElement* vertex_element = nullptr;
  const PlyElement* face_element = nullptr;
  for (std::size_t e = 0; e < header->elements.size(); ++e) {
    const PlyElement& element = header->elements[e];
    roles[e].assign(element.properties.size(), Role::kSkip);
    if (element.name == "vertex" && vertex_element == nullptr) {
      vertex_element = &element;
      if (element.count > kMaxVertices) {
        return header_error(element, absl::StrCat("more than ", kMaxVertices, " vertices"));
      }
      constexpr std::array<std::pair<absl::string_view, Role>, 3> kAxes = {
          {{"x", Role::kX}, {"y", Role::kY}, {"z", Role::kZ}}};
      for (const auto& [name, role] : kAxes) {
        auto it = std::find_if(element.properties.begin(), element.properties.end(),
                               [&](const PlyProperty& p) { return p.name == name && !p.list; });
        if (it == element.properties.end()) {
          return header_error(element, absl::StrCat("element vertex has no property '", name, "'"));
        }
        roles[e][it - element.properties.begin()] = role;
      }
    } else if (element.name == "face" && face_element == nullptr) {
      face_element = &element;
      auto it = std::find_if(
          element.properties.begin(), element.properties.end(), [](const PlyProperty& p) {
            return p.list && (p.name == "vertex_indices" || p.name == "vertex_index");
          });
      if (it == element.properties.end()) {
        return header_error(element,
                            "element face has no list property 'vertex_indices' or "
                            "'vertex_index'");
      }
      if (!Info(it->type).integer) {
        return header_error(element, absl::StrCat("vertex indices of type '", Info(it->type).name,
                                                  "', not an integer type"));
      }
      roles[e][it - element.properties.begin()] = Role::kIndices;
    }
  }

  PlyBodyReader reader(bytes.substr(header->body_offset), header->format, header->lines);
  auto where = [&](const PlyElement& e, std::int64_t i) {
    return reader.ascii()
               ? absl::StrCat(source_name, ":", reader.line(), ": ", e.name, " ", i, ": ")
               : absl::StrCat(source_name, ": ", e.name, " ", i, ": ");
  };
  TriangleMesh mesh;
  PendingFaces faces;
  const auto at_most = static_cast<std::int64_t>(bytes.size() / 3);
  if (vertex_element != nullptr) mesh.vertices.reserve(std::min(vertex_element->count, at_most));
  if (face_element != nullptr) {
    faces.ends.reserve(std::min(face_element->count, at_most));
    faces.lines.reserve(reader.ascii() ? std::min(face_element->count, at_most) : 0);
  }
  for (std::size_t e = 0; e < header->elements.size(); ++e) {
    const PlyElement& element = header->elements[e];
    for (std::int64_t i = 0; i < element.count; ++i) {
      Eigen::Vector3d point = Eigen::Vector3d::Zero();
      for (std::size_t p = 0; p < element.properties.size(); ++p) {
        const PlyProperty& property = element.properties[p];
        const Role role = roles[e][p];
        double value = 0;
        absl::Status status;
        if (!property.list) {
          status = role == Role::kSkip ? reader.Skip(property.type, 1)
                                       : reader.Read(property.type, &value);
          if (status.ok() && role != Role::kSkip) {
            point[static_cast<int>(role) - static_cast<int>(Role::kX)] = value;
          }
        } else if (status = reader.Read(property.count_type, &value); status.ok()) {
          const auto n = static_cast<std::int64_t>(value);
          if (n < 0) {
            status = absl::InvalidArgumentError(absl::StrCat("negative list length ", n));
          } else if (role == Role::kSkip) {
            status = reader.Skip(property.type, n);
          } else {
            for (std::int64_t k = 0; k < n && status.ok(); ++k) {
              if (status = reader.Read(property.type, &value); status.ok()) {
                faces.written.push_back(static_cast<std::int64_t>(value));
              }
            }
            faces.ends.push_back(faces.written.size());
            if (reader.ascii()) faces.lines.push_back(reader.line());
          }
        }
        if (!status.ok()) {
          return absl::InvalidArgumentError(absl::StrCat(where(element, i), status.message()));
        }
      }
      if (&element == vertex_element) {
        if (!point.allFinite()) {
          return absl::InvalidArgumentError(absl::StrCat(where(element, i),
                                                         "non-finite coordinate (", point.x(), ", ",
                                                         point.y(), ", ", point.z(), ")"));
        }
        mesh.vertices.push_back(point);
      }
    }
  }
  if (!reader.ascii()) faces.lines.assign(faces.ends.size(), 0);
  if (absl::Status s = faces.Triangulate(
          [&](std::size_t f, int line) {
            return reader.ascii() ? absl::StrCat(source_name, ":", line, ": face ", f, ": ")
                                  : absl::StrCat(source_name, ": face ", f, ": ");
          },
          &mesh);
      !s.ok()) {
    return s;
  }
  return mesh;
}

}  // namespace qstrr::geometry
