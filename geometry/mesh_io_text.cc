// Readers of the text mesh formats: OFF and OBJ (geometry/mesh_io.h).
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
namespace {

using internal::AddFace;
using internal::IsSpace;
using internal::kMaxVertices;
using internal::PendingFaces;
using internal::Triangle;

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

}  // namespace qstrr::geometry
