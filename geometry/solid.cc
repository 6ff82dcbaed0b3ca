#include "geometry/solid.h"

#include <algorithm>
#include <limits>
#include <tuple>

#include "Eigen/Geometry"
#include "absl/container/flat_hash_map.h"

namespace qstrr::geometry {
namespace {

using DirectionKey = std::tuple<std::int64_t, std::int64_t, std::int64_t>;

// A unit vector's coordinates rounded to 1e-9 (half away from zero, inline: llround is a call).
DirectionKey KeyOf(const Eigen::Vector3d& d) {
  auto round = [](double x) {
    x *= 1e9;
    return static_cast<std::int64_t>(x >= 0 ? x + 0.5 : x - 0.5);
  };
  return {round(d.x()), round(d.y()), round(d.z())};
}

// Faces are groups of triangles with the same normal (to 1e-12: a convex hull's coplanar
// triangles), crease edges those between different groups.
std::optional<ConvexFeatures> FindConvexFeatures(const TriangleMesh& mesh) {
  ConvexFeatures f;
  const std::size_t nt = mesh.triangles.size();
  std::vector<std::uint32_t> group(nt);
  std::vector<double> best_area;  // per group: the area of the triangle its normal comes from
  absl::flat_hash_map<DirectionKey, std::uint32_t> by_key;
  by_key.reserve(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& tri = mesh.triangles[t];
    const Eigen::Vector3d& a = mesh.vertices[tri[0]];
    const Eigen::Vector3d e1 = mesh.vertices[tri[1]] - a, e2 = mesh.vertices[tri[2]] - a;
    const Eigen::Vector3d cross = e1.cross(e2);
    const double area = cross.norm() / 2;
    const Eigen::Vector3d n = cross / (2 * area);
    // Conditioning of the normal: its direction error is about epsilon / (area / longest^2).
    const double longest2 = std::max({e1.squaredNorm(), e2.squaredNorm(), (e2 - e1).squaredNorm()});
    const double conditioning = area / longest2;
    auto [it, added] = by_key.emplace(KeyOf(n), static_cast<std::uint32_t>(f.normals.size()));
    if (added) {
      f.normals.push_back(n);
      best_area.push_back(area);
      f.conditioning = std::min(f.conditioning, conditioning);
    } else if (area > best_area[it->second]) {
      // The largest triangle of a face gives its best-conditioned normal.
      f.normals[it->second] = n;
      best_area[it->second] = area;
    }
    group[t] = it->second;
  }
  // The work below is vertices x faces; huge hulls go to the general path instead.
  const std::size_t ng = f.normals.size();
  if (static_cast<double>(mesh.vertices.size()) * static_cast<double>(ng) > 4e6) {
    return std::nullopt;
  }
  // Offsets: every vertex against every normal, the normals' coordinates in their own arrays
  // so that the inner loop's iterations are independent.
  std::vector<double> nx(ng), ny(ng), nz(ng);
  for (std::size_t g = 0; g < ng; ++g) {
    nx[g] = f.normals[g].x(), ny[g] = f.normals[g].y(), nz[g] = f.normals[g].z();
  }
  f.offsets.assign(ng, -std::numeric_limits<double>::infinity());
  double* offsets = f.offsets.data();
  for (const auto& v : mesh.vertices) {
    const double x = v.x(), y = v.y(), z = v.z();
    for (std::size_t g = 0; g < ng; ++g) {
      offsets[g] = std::max(offsets[g], nx[g] * x + ny[g] * y + nz[g] * z);
    }
  }
  // Directed edge (a, b) -> its triangle's group; a crease where (b, a) is in another group.
  absl::flat_hash_map<std::uint64_t, std::uint32_t> edges;
  edges.reserve(3 * nt);
  for (std::size_t t = 0; t < nt; ++t) {
    for (int k = 0; k < 3; ++k) {
      const std::uint64_t a = mesh.triangles[t][k], b = mesh.triangles[t][(k + 1) % 3];
      edges.emplace((a << 32) | b, group[t]);
    }
  }
  absl::flat_hash_map<DirectionKey, std::size_t> by_direction;
  for (std::size_t t = 0; t < nt; ++t) {  // in the triangles' order, not the map's
    for (int k = 0; k < 3; ++k) {
      const std::uint64_t a = mesh.triangles[t][k], b = mesh.triangles[t][(k + 1) % 3];
      if (a > b) continue;
      auto twin = edges.find((b << 32) | a);
      if (twin == edges.end() || twin->second == group[t]) continue;
      Eigen::Vector3d d = (mesh.vertices[b] - mesh.vertices[a]).normalized();
      // One direction for d and -d: its largest coordinate positive. The first direction of a
      // bucket of the rounded coordinates stands for the bucket; directions parallel to within
      // 1e-12 but in neighbouring buckets are kept twice, which costs the separating axes a test
      // and changes no answer.
      Eigen::Index largest;
      d.cwiseAbs().maxCoeff(&largest);
      if (d[largest] < 0) d = -d;
      auto [at, fresh] = by_direction.emplace(KeyOf(d), f.edge_directions.size());
      if (fresh || f.edge_directions[at->second].cross(d).norm() > 1e-12) {
        f.edge_directions.push_back(d);
      }
    }
  }
  return f;
}

}  // namespace

Solid::Solid(Kind kind, TriangleMesh mesh, std::optional<Prism> prism, bool pinched)
    : kind_(kind), mesh_(std::move(mesh)), prism_(std::move(prism)), pinched_(pinched) {
  bounds_ = BoundingBox(mesh_);
  for (const auto& faces : FacesByComponent(mesh_)) {
    component_vertices_.push_back(mesh_.triangles[faces[0]][0]);
  }
  if (convex()) convex_features_ = FindConvexFeatures(mesh_);
}

}  // namespace qstrr::geometry
