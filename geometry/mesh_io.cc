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

namespace qstrr::geometry {
namespace {

using Triangle = std::array<std::uint32_t, 3>;

// Indices are 32 bits wide, so a mesh has at most this many vertices.
constexpr std::int64_t kMaxVertices = std::int64_t{1} << 32;

// ---------------------------------------------------------------------------------------------
// Polygons to triangles.

// Twice the signed area of the 2-D triangle abc: positive when it turns counter-clockwise.
double Cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

// Appends the n - 2 triangles of the polygon `face` (n > 3 distinct indices into `vertices`),
// found by ear clipping in the plane normal to the polygon's Newell normal and in the polygon's
// own orientation. A simple polygon, convex or not, is covered exactly and without overlap; a
// degenerate or self-intersecting one still gets n - 2 triangles, the most convex ears left.
// A convex polygon gets the fan from its first vertex.
void TriangulatePolygon(const std::vector<Eigen::Vector3d>& vertices,
                        std::span<const std::uint32_t> face, std::vector<Triangle>* triangles) {
  const int n = static_cast<int>(face.size());
  // Relative to the first vertex, for accuracy far from the origin.
  const Eigen::Vector3d origin = vertices[face[0]];
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    normal += (vertices[face[i]] - origin).cross(vertices[face[(i + 1) % n]] - origin);
  }
  // (u, v, normal) is right-handed, so the polygon turns counter-clockwise in (u, v). A zero
  // normal (all vertices on a line) leaves every point at 0 and every ear degenerate.
  std::vector<Eigen::Vector2d> q(n, Eigen::Vector2d::Zero());
  if (normal.squaredNorm() > 0) {
    Eigen::Index axis;
    normal.cwiseAbs().minCoeff(&axis);
    const Eigen::Vector3d u = normal.cross(Eigen::Vector3d::Unit(axis)).normalized();
    const Eigen::Vector3d v = normal.normalized().cross(u);
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d p = vertices[face[i]] - origin;
      q[i] = Eigen::Vector2d(p.dot(u), p.dot(v));
    }
  }
  std::vector<int> prev(n), next(n);
  for (int i = 0; i < n; ++i) {
    prev[i] = (i + n - 1) % n;
    next[i] = (i + 1) % n;
  }
  // A corner is convex when it stands off the line through its neighbours by more than the
  // rounding of the coordinates, so that three vertices on a line do not make a sliver.
  double magnitude = 0;
  for (std::uint32_t i : face) magnitude = std::max(magnitude, vertices[i].cwiseAbs().maxCoeff());
  const double tolerance = 16 * std::numeric_limits<double>::epsilon() * magnitude;
  auto convexity = [&](int b) { return Cross2(q[prev[b]], q[b], q[next[b]]); };
  // An ear: a convex corner whose triangle holds no other vertex, not even on its boundary
  // (vertices at the same place as a corner do not count).
  auto is_ear = [&](int b) {
    const int a = prev[b], c = next[b];
    if (convexity(b) <= tolerance * (q[c] - q[a]).norm()) return false;
    for (int r = next[c]; r != a; r = next[r]) {
      if (q[r] == q[a] || q[r] == q[b] || q[r] == q[c]) continue;
      if (Cross2(q[a], q[b], q[r]) >= 0 && Cross2(q[b], q[c], q[r]) >= 0 &&
          Cross2(q[c], q[a], q[r]) >= 0) {
        return false;
      }
    }
    return true;
  };
  auto clip = [&](int b) {
    triangles->push_back({face[prev[b]], face[b], face[next[b]]});
    next[prev[b]] = next[b];
    prev[next[b]] = prev[b];
    return next[b];
  };
  int remaining = n;
  int b = 1;  // so that a convex polygon gets the fan from vertex 0
  int misses = 0;
  while (remaining > 3) {
    if (is_ear(b)) {
      b = clip(b);
      --remaining;
      misses = 0;
      continue;
    }
    b = next[b];
    if (++misses < remaining) continue;
    // No ear left: the polygon is not simple. Clip its most convex corner and go on.
    int best = b;
    for (int r = next[b]; r != b; r = next[r]) {
      if (convexity(r) > convexity(best)) best = r;
    }
    b = clip(best);
    --remaining;
    misses = 0;
  }
  triangles->push_back({face[prev[b]], face[b], face[next[b]]});
}

// Checks one face and appends its triangles. `written` holds the vertex indices as the file
// wrote them (for the messages), `resolved` the same counted from 0. Errors are bare reasons;
// the caller says where.
absl::Status AddFace(std::span<const std::int64_t> written, std::span<const std::int64_t> resolved,
                     const std::vector<Eigen::Vector3d>& vertices,
                     std::vector<Triangle>* triangles) {
  const std::size_t n = resolved.size();
  if (n < 3) {
    return absl::InvalidArgumentError(absl::StrCat(n, " vertices, at least 3 needed"));
  }
  const auto count = static_cast<std::int64_t>(vertices.size());
  for (std::size_t k = 0; k < n; ++k) {
    if (resolved[k] < 0 || resolved[k] >= count) {
      return absl::InvalidArgumentError(
          absl::StrCat("vertex index ", written[k], " out of range (", count, " vertices)"));
    }
  }
  auto repeated = [&](std::size_t i, std::size_t j) {  // i < j
    if (written[i] == written[j]) {
      return absl::InvalidArgumentError(
          absl::StrCat("vertex index ", written[j], " appears twice"));
    }
    return absl::InvalidArgumentError(
        absl::StrCat("vertex indices ", written[i], " and ", written[j], " are the same vertex"));
  };
  if (n <= 16) {
    for (std::size_t j = 1; j < n; ++j) {
      for (std::size_t i = 0; i < j; ++i) {
        if (resolved[i] == resolved[j]) return repeated(i, j);
      }
    }
  } else {
    std::vector<std::pair<std::int64_t, std::size_t>> sorted(n);
    for (std::size_t k = 0; k < n; ++k) sorted[k] = {resolved[k], k};
    std::sort(sorted.begin(), sorted.end());
    for (std::size_t k = 1; k < n; ++k) {
      if (sorted[k].first == sorted[k - 1].first) {
        return repeated(sorted[k - 1].second, sorted[k].second);
      }
    }
  }
  if (n == 3) {
    triangles->push_back({static_cast<std::uint32_t>(resolved[0]),
                          static_cast<std::uint32_t>(resolved[1]),
                          static_cast<std::uint32_t>(resolved[2])});
    return absl::OkStatus();
  }
  std::vector<std::uint32_t> face(resolved.begin(), resolved.end());
  TriangulatePolygon(vertices, face, triangles);
  return absl::OkStatus();
}

// Faces kept until every vertex has been read (OBJ and PLY may list faces first), with where
// each came from.
struct PendingFaces {
  std::vector<std::int64_t> written;   // all faces' indices in a row
  std::vector<std::int64_t> resolved;  // the same counted from 0; empty when equal to `written`
  std::vector<std::size_t> ends;       // one past each face's last index
  std::vector<int> lines;              // each face's line (text formats)

  // Checks and triangulates every face; `where(face, line)` is the prefix of its messages.
  absl::Status Triangulate(const std::function<std::string(std::size_t, int)>& where,
                           TriangleMesh* mesh) const {
    std::span<const std::int64_t> all_written(written);
    std::span<const std::int64_t> all_resolved(resolved.empty() ? written : resolved);
    std::size_t begin = 0;
    for (std::size_t f = 0; f < ends.size(); ++f) {
      const std::size_t n = ends[f] - begin;
      absl::Status status = AddFace(all_written.subspan(begin, n), all_resolved.subspan(begin, n),
                                    mesh->vertices, &mesh->triangles);
      if (!status.ok()) {
        return absl::InvalidArgumentError(absl::StrCat(where(f, lines[f]), status.message()));
      }
      begin = ends[f];
    }
    return absl::OkStatus();
  }
};

// ---------------------------------------------------------------------------------------------
// Text.

absl::Status ParseCoordinate(absl::string_view word, double* value) {
  if (!absl::SimpleAtod(word, value)) {
    return absl::InvalidArgumentError(absl::StrCat("bad number '", word, "'"));
  }
  if (!std::isfinite(*value)) {
    return absl::InvalidArgumentError(absl::StrCat("non-finite coordinate '", word, "'"));
  }
  return absl::OkStatus();
}

absl::Status ParseVertex(std::span<const absl::string_view> words, Eigen::Vector3d* vertex) {
  if (words.size() < 3) {
    return absl::InvalidArgumentError(
        absl::StrCat("expected 'x y z', found ", words.size(), " values"));
  }
  for (int i = 0; i < 3; ++i) {
    if (absl::Status s = ParseCoordinate(words[i], &(*vertex)[i]); !s.ok()) return s;
  }
  return absl::OkStatus();
}

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

// The lines of a text one by one, without their comments ('#' to the end of the line), split
// into words, leaving out lines with no words.
class LineReader {
 public:
  // With `continuation`, a line ending in '\' goes on on the next line (OBJ).
  LineReader(absl::string_view text, bool continuation)
      : rest_(text), continuation_(continuation) {}

  // Moves to the next line with words; false at the end of the text.
  bool Next() {
    while (!rest_.empty()) {
      absl::string_view line = TakeRawLine();
      number_ = consumed_;
      if (continuation_ && !line.empty() && line.back() == '\\') {
        joined_.clear();
        while (!line.empty() && line.back() == '\\') {
          absl::StrAppend(&joined_, line.substr(0, line.size() - 1), " ");
          line = rest_.empty() ? absl::string_view() : TakeRawLine();
        }
        absl::StrAppend(&joined_, line);
        line = joined_;
      }
      if (std::size_t hash = line.find('#'); hash != absl::string_view::npos) {
        line = line.substr(0, hash);
      }
      words_.clear();
      for (std::size_t i = 0; i < line.size();) {
        while (i < line.size() && IsSpace(line[i])) ++i;
        std::size_t start = i;
        while (i < line.size() && !IsSpace(line[i])) ++i;
        if (i > start) words_.push_back(line.substr(start, i - start));
      }
      if (!words_.empty()) return true;
    }
    number_ = consumed_;
    return false;
  }
  // The current line, from 1 (a continued line by its first); at the end, the last line.
  int number() const { return number_; }
  std::span<const absl::string_view> words() const { return words_; }

 private:
  absl::string_view TakeRawLine() {
    const std::size_t end = rest_.find('\n');
    absl::string_view line = rest_.substr(0, end);
    rest_ = end == absl::string_view::npos ? absl::string_view() : rest_.substr(end + 1);
    ++consumed_;
    return line;
  }

  absl::string_view rest_;
  bool continuation_;
  int consumed_ = 0;
  int number_ = 0;
  std::string joined_;
  std::vector<absl::string_view> words_;
};

// Whether `word` is an OFF header: [ST][C][N]OFF; the 4-D and n-D ones are "unsupported".
enum class OffHeader { kOff, kUnsupported, kNotOff };
OffHeader ClassifyOffHeader(absl::string_view word) {
  absl::ConsumePrefix(&word, "ST");
  absl::ConsumePrefix(&word, "C");
  absl::ConsumePrefix(&word, "N");
  if (word == "OFF") return OffHeader::kOff;
  if (word == "4OFF" || word == "nOFF" || word == "4nOFF") return OffHeader::kUnsupported;
  return OffHeader::kNotOff;
}

}  // namespace

absl::StatusOr<TriangleMesh> ParseOff(absl::string_view text, absl::string_view source_name) {
  LineReader lines(text, /*continuation=*/false);
  auto error = [&](absl::string_view what) {
    return absl::InvalidArgumentError(absl::StrCat(source_name, ":", lines.number(), ": ", what));
  };
  if (!lines.Next()) {
    return absl::InvalidArgumentError(absl::StrCat(source_name, ": empty file, no OFF counts"));
  }
  std::span<const absl::string_view> counts = lines.words();
  std::int64_t nv = 0, nf = 0, ne = 0;
  if (!absl::SimpleAtoi(counts[0], &nv)) {
    switch (ClassifyOffHeader(counts[0])) {
      case OffHeader::kOff:
        break;
      case OffHeader::kUnsupported:
        return error(absl::StrCat("'", counts[0], "' files are not supported, only 3-D OFF"));
      case OffHeader::kNotOff:
        return error(
            absl::StrCat("expected the header 'OFF' or the counts, found '", counts[0], "'"));
    }
    if (counts.size() > 1 && counts[1] == "BINARY") return error("binary OFF is not supported");
    counts = counts.subspan(1);  // the counts may share the header's line
    if (counts.empty()) {
      if (!lines.Next()) return error("the file ends before the counts");
      counts = lines.words();
    }
  }
  if (counts.size() < 2 || counts.size() > 3 || !absl::SimpleAtoi(counts[0], &nv) ||
      !absl::SimpleAtoi(counts[1], &nf) ||
      (counts.size() == 3 && !absl::SimpleAtoi(counts[2], &ne)) || nv < 0 || nf < 0) {
    return error("expected the counts 'vertices faces [edges]'");
  }
  if (nv > kMaxVertices) return error(absl::StrCat("more than ", kMaxVertices, " vertices"));

  TriangleMesh mesh;
  // Each vertex and face takes at least 6 bytes: do not trust counts beyond the text's size.
  const auto at_most = static_cast<std::int64_t>(text.size() / 6);
  mesh.vertices.reserve(std::min(nv, at_most));
  mesh.triangles.reserve(std::min(nf, at_most));
  for (std::int64_t v = 0; v < nv; ++v) {
    if (!lines.Next()) {
      return error(absl::StrCat("the file ends after ", v, " of ", nv, " vertices"));
    }
    Eigen::Vector3d& vertex = mesh.vertices.emplace_back();
    if (absl::Status s = ParseVertex(lines.words(), &vertex); !s.ok()) {
      return error(absl::StrCat("vertex ", v, ": ", s.message()));
    }
  }
  std::vector<std::int64_t> face;
  for (std::int64_t f = 0; f < nf; ++f) {
    if (!lines.Next()) return error(absl::StrCat("the file ends after ", f, " of ", nf, " faces"));
    std::span<const absl::string_view> words = lines.words();
    std::int64_t n = 0;
    if (!absl::SimpleAtoi(words[0], &n) || n < 0) {
      return error(absl::StrCat("face ", f, ": bad vertex count '", words[0], "'"));
    }
    if (static_cast<std::int64_t>(words.size()) - 1 < n) {
      return error(
          absl::StrCat("face ", f, ": expected ", n, " vertex indices, found ", words.size() - 1));
    }
    face.resize(n);
    for (std::int64_t k = 0; k < n; ++k) {
      if (!absl::SimpleAtoi(words[k + 1], &face[k])) {
        return error(absl::StrCat("face ", f, ": bad vertex index '", words[k + 1], "'"));
      }
    }
    // Words after the indices are a colour, which a mesh does not keep.
    if (absl::Status s = AddFace(face, face, mesh.vertices, &mesh.triangles); !s.ok()) {
      return error(absl::StrCat("face ", f, ": ", s.message()));
    }
  }
  if (lines.Next()) return error(absl::StrCat("unexpected data after the ", nf, " faces"));
  return mesh;
}

absl::StatusOr<TriangleMesh> ParseObj(absl::string_view text, absl::string_view source_name) {
  LineReader lines(text, /*continuation=*/true);
  auto error = [&](absl::string_view what) {
    return absl::InvalidArgumentError(absl::StrCat(source_name, ":", lines.number(), ": ", what));
  };
  TriangleMesh mesh;
  PendingFaces faces;
  while (lines.Next()) {
    std::span<const absl::string_view> words = lines.words();
    if (words[0] == "v") {
      const std::size_t v = mesh.vertices.size();
      if (static_cast<std::int64_t>(v) == kMaxVertices) {
        return error(absl::StrCat("more than ", kMaxVertices, " vertices"));
      }
      if (absl::Status s = ParseVertex(words.subspan(1), &mesh.vertices.emplace_back()); !s.ok()) {
        return error(absl::StrCat("vertex ", v, ": ", s.message()));
      }
    } else if (words[0] == "f" || words[0] == "fo") {
      const std::size_t f = faces.ends.size();
      const auto defined = static_cast<std::int64_t>(mesh.vertices.size());
      for (absl::string_view ref : words.subspan(1)) {
        // i, i/t, i//n or i/t/n: only i matters here, but t and n must be numbers or empty.
        std::array<absl::string_view, 3> parts;
        std::size_t count = 0;
        for (absl::string_view rest = ref;; ++count) {
          const std::size_t slash = rest.find('/');
          if (count < 3) parts[count] = rest.substr(0, slash);
          if (slash == absl::string_view::npos) break;
          rest = rest.substr(slash + 1);
        }
        std::int64_t index = 0, other = 0;
        if (count >= 3 || !absl::SimpleAtoi(parts[0], &index) ||
            (!parts[1].empty() && !absl::SimpleAtoi(parts[1], &other)) ||
            (!parts[2].empty() && !absl::SimpleAtoi(parts[2], &other))) {
          return error(absl::StrCat("face ", f, ": bad vertex reference '", ref, "'"));
        }
        if (index == 0) {
          return error(absl::StrCat("face ", f, ": vertex index 0 (OBJ counts from 1)"));
        }
        if (index < 0 && defined + index < 0) {
          return error(absl::StrCat("face ", f, ": vertex index ", index, " out of range (",
                                    defined, " vertices defined before the face)"));
        }
        faces.written.push_back(index);
        faces.resolved.push_back(index > 0 ? index - 1 : defined + index);
      }
      faces.ends.push_back(faces.written.size());
      faces.lines.push_back(lines.number());
    }
    // Everything else (vt, vn, vp, g, o, s, usemtl, mtllib, l, p, curves, ...) is not a face.
  }
  if (absl::Status s = faces.Triangulate(
          [&](std::size_t f, int line) {
            return absl::StrCat(source_name, ":", line, ": face ", f, ": ");
          },
          &mesh);
      !s.ok()) {
    return s;
  }
  return mesh;
}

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
