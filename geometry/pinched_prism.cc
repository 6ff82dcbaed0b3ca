// Meshes of prisms whose footprint rings touch at points (a hole touching its shell, polygons
// meeting at a corner) are not 2-manifold, or touch themselves, so SolidFromMesh's checks refuse
// them; yet they bound regular regions, and files of extruded floor plans hold them. This file
// recognizes such a mesh as a prism and rebuilds it from its footprint (geometry/shapes.h).
#include "geometry/internal/pinched_prism.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>
#include <vector>

#include "geometry/internal/cgal_ops.h"
#include "geometry/shapes.h"

namespace qstrr::geometry::internal {
namespace {

using Xy = std::pair<double, double>;

Eigen::Vector2d ToVector(const Xy& p) { return {p.first, p.second}; }

double Area2(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

// The closed walks of the directed boundary edges, each split where it passes a point twice,
// into simple cycles.
std::vector<std::vector<Xy>> Cycles(std::multimap<Xy, Xy> edges) {
  std::vector<std::vector<Xy>> cycles;
  while (!edges.empty()) {
    std::vector<Xy> walk{edges.begin()->first};
    for (;;) {
      auto it = edges.find(walk.back());
      if (it == edges.end()) return {};  // not closed
      const Xy next = it->second;
      edges.erase(it);
      auto seen = std::find(walk.begin(), walk.end(), next);
      if (seen == walk.end()) {
        walk.push_back(next);
        continue;
      }
      cycles.emplace_back(seen, walk.end());
      walk.erase(seen + 1, walk.end());
      if (walk.size() == 1) break;
    }
  }
  return cycles;
}

}  // namespace

std::optional<Prism> RecognizePrism(const TriangleMesh& mesh) {
  if (mesh.vertices.empty()) return std::nullopt;
  double z0 = mesh.vertices[0].z(), z1 = z0;
  for (const auto& v : mesh.vertices) {
    if (!v.allFinite()) return std::nullopt;
    z0 = std::min(z0, v.z());
    z1 = std::max(z1, v.z());
  }
  if (!(z0 < z1)) return std::nullopt;
  for (const auto& v : mesh.vertices) {
    if (v.z() != z0 && v.z() != z1) return std::nullopt;
  }
  // Faces: caps at either height, walls standing on a line of the plane.
  std::multimap<Xy, Xy> top, bottom;  // directed boundary edges, bottom ones reversed
  double top_area = 0, bottom_area = 0, wall_area = 0;
  for (const auto& t : mesh.triangles) {
    for (std::uint32_t i : t) {
      if (i >= mesh.vertices.size()) return std::nullopt;
    }
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    const Eigen::Vector3d& b = mesh.vertices[t[1]];
    const Eigen::Vector3d& c = mesh.vertices[t[2]];
    const bool at0 = a.z() == z0 && b.z() == z0 && c.z() == z0;
    const bool at1 = a.z() == z1 && b.z() == z1 && c.z() == z1;
    if (at0 || at1) {
      const double area = Area2(a, b, c);
      if (at1 != (area > 0) || area == 0) return std::nullopt;  // caps face up and down
      (at1 ? top_area : bottom_area) += std::abs(area) / 2;
      auto& edges = at1 ? top : bottom;
      const Eigen::Vector3d* v[3] = {&a, &b, &c};
      for (int k = 0; k < 3; ++k) {
        Xy p{v[k]->x(), v[k]->y()}, q{v[(k + 1) % 3]->x(), v[(k + 1) % 3]->y()};
        if (at0) std::swap(p, q);
        // An edge met twice in opposite directions is inside the cap.
        bool inner = false;
        auto range = edges.equal_range(q);
        for (auto it = range.first; it != range.second; ++it) {
          if (it->second == p) {
            edges.erase(it);
            inner = true;
            break;
          }
        }
        if (!inner) edges.emplace(p, q);
      }
    } else {
      if (!AllCollinear2({{a.x(), a.y()}, {b.x(), b.y()}, {c.x(), c.y()}})) return std::nullopt;
      wall_area += (b - a).cross(c - a).norm() / 2;
    }
  }
  if (top != bottom) return std::nullopt;
  std::vector<std::vector<Xy>> cycles = Cycles(top);
  if (cycles.empty()) return std::nullopt;
  // Counter-clockwise cycles are outer rings, clockwise ones holes of the smallest outer ring
  // that holds one of their points strictly.
  std::vector<Polygon2> polygons;
  std::vector<Ring2> holes;
  double perimeter = 0;
  for (const auto& cycle : cycles) {
    Ring2 ring;
    for (const Xy& p : cycle) ring.push_back(ToVector(p));
    for (std::size_t i = 0; i < ring.size(); ++i)
      perimeter += (ring[(i + 1) % ring.size()] - ring[i]).norm();
    if (ring.size() < 3) return std::nullopt;
    if (IsCounterClockwise(ring)) {
      polygons.push_back(Polygon2{std::move(ring), {}});
    } else {
      holes.push_back(std::move(ring));
    }
  }
  for (Ring2& hole : holes) {
    std::optional<std::size_t> owner = SmallestRingHolding(polygons, hole);
    if (!owner) return std::nullopt;
    polygons[*owner].holes.push_back(std::move(hole));
  }
  // The walls must stand on the whole boundary: their area is the perimeter times the height.
  const double expected_wall = perimeter * (z1 - z0);
  if (std::abs(wall_area - expected_wall) > 1e-9 * std::max(1.0, expected_wall))
    return std::nullopt;
  if (std::abs(top_area - bottom_area) > 1e-9 * std::max(1.0, top_area)) return std::nullopt;
  return Prism{std::move(polygons), z0, z1};
}

std::optional<Solid> PinchedPrismFromMesh(const TriangleMesh& mesh) {
  std::optional<Prism> prism = RecognizePrism(mesh);
  if (!prism) return std::nullopt;
  absl::StatusOr<Solid> solid =
      MakeExtrudedPolygon(std::move(prism->footprint), prism->z_min, prism->z_max);
  if (!solid.ok()) return std::nullopt;
  return *std::move(solid);
}

}  // namespace qstrr::geometry::internal
