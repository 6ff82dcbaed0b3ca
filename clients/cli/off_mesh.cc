// ParseOff (declared in shape_flags.h): ASCII OFF to a qstrr.v1.Mesh.
#include <cstdint>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "clients/cli/shape_flags.h"
#include "clients/cli/values.h"

namespace qstrr::cli {
namespace {

// A line of the file without its comment, split into words; blank lines are left out.
struct OffLine {
  int number;
  std::vector<std::string> words;
};

std::vector<OffLine> SplitOff(absl::string_view text) {
  std::vector<OffLine> lines;
  int number = 0;
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    ++number;
    if (size_t hash = line.find('#'); hash != absl::string_view::npos) line = line.substr(0, hash);
    std::vector<std::string> words =
        absl::StrSplit(line, absl::ByAnyChar(" \t\r\f\v"), absl::SkipEmpty());
    if (!words.empty()) lines.push_back({number, std::move(words)});
  }
  return lines;
}

}  // namespace

absl::StatusOr<qstrr::v1::Mesh> ParseOff(absl::string_view text, absl::string_view name) {
  std::vector<OffLine> lines = SplitOff(text);
  auto error = [&](int line, absl::string_view what) {
    return absl::InvalidArgumentError(absl::StrCat(name, ":", line, ": ", what));
  };
  if (lines.empty()) return absl::InvalidArgumentError(absl::StrCat(name, ": empty file"));

  size_t at = 0;
  std::vector<std::string> counts = lines[0].words;
  if (counts[0] == "OFF") {
    counts.erase(counts.begin());  // "OFF" may share its line with the counts
    if (counts.empty()) {
      if (lines.size() < 2) {
        return absl::InvalidArgumentError(absl::StrCat(name, ": no vertex and face counts"));
      }
      counts = lines[++at].words;
    }
  } else if (absl::StrContains(counts[0], "OFF")) {
    return error(lines[0].number, absl::StrCat("\"", counts[0],
                                               "\" files are not supported; "
                                               "only plain ASCII OFF"));
  } else {
    return error(lines[0].number, "not an OFF file (the first line must be \"OFF\")");
  }
  const int counts_line = lines[at].number;
  int64_t nv = 0, nf = 0, ne = 0;
  if (counts.size() < 2 || counts.size() > 3 || !absl::SimpleAtoi(counts[0], &nv) ||
      !absl::SimpleAtoi(counts[1], &nf) ||
      (counts.size() == 3 && !absl::SimpleAtoi(counts[2], &ne)) || nv < 0 || nf < 0) {
    return error(counts_line, "expected the counts \"VERTICES FACES [EDGES]\"");
  }
  ++at;

  qstrr::v1::Mesh mesh;
  mesh.mutable_vertices_f64()->Reserve(static_cast<int>(3 * nv));
  for (int64_t v = 0; v < nv; ++v, ++at) {
    if (at >= lines.size()) {
      return absl::InvalidArgumentError(
          absl::StrCat(name, ": the file ends after ", v, " of ", nv, " vertices"));
    }
    const OffLine& line = lines[at];
    if (line.words.size() != 3) {
      return error(line.number, absl::StrCat("vertex ", v, ": expected \"x y z\", got ",
                                             line.words.size(), " values"));
    }
    for (const std::string& w : line.words) {
      absl::StatusOr<double> c = ParseDouble(w);
      if (!c.ok())
        return error(line.number, absl::StrCat("vertex ", v, ": ", c.status().message()));
      mesh.add_vertices_f64(*c);
    }
  }
  mesh.mutable_indices()->Reserve(static_cast<int>(3 * nf));
  for (int64_t f = 0; f < nf; ++f, ++at) {
    if (at >= lines.size()) {
      return absl::InvalidArgumentError(
          absl::StrCat(name, ": the file ends after ", f, " of ", nf, " faces"));
    }
    const OffLine& line = lines[at];
    int64_t n = 0;
    if (!absl::SimpleAtoi(line.words[0], &n) || n < 1) {
      return error(line.number, absl::StrCat("face ", f, ": expected \"3 I J K\""));
    }
    if (n != 3) {
      return error(line.number, absl::StrCat("face ", f, " has ", n,
                                             " vertices; only triangles "
                                             "are supported (triangulate the mesh first)"));
    }
    if (line.words.size() < 4) {
      return error(line.number, absl::StrCat("face ", f, ": expected 3 vertex indices"));
    }
    // Words after the three indices are a colour, which the API does not keep.
    for (int k = 1; k <= 3; ++k) {
      int64_t index = 0;
      if (!absl::SimpleAtoi(line.words[k], &index) || index < 0 || index >= nv) {
        return error(line.number, absl::StrCat("face ", f, ": vertex index \"", line.words[k],
                                               "\" is not in 0..", nv - 1));
      }
      mesh.add_indices(static_cast<uint32_t>(index));
    }
  }
  if (at < lines.size()) {
    return error(lines[at].number, absl::StrCat("unexpected data after the ", nf, " faces"));
  }
  return mesh;
}

}  // namespace qstrr::cli
