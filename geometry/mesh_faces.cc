#include "geometry/internal/mesh_faces.h"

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
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace qstrr::geometry::internal {

// ---------------------------------------------------------------------------------------------
// Polygons to triangles.

// Twice the signed area of the 2-D triangle abc: positive when it turns counter-clockwise.
namespace {

double Cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

}  // namespace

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

absl::Status PendingFaces::Triangulate(const std::function<std::string(std::size_t, int)>& where,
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

}  // namespace qstrr::geometry::internal
