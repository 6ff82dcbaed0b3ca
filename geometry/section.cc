// Horizontal sections and shadows on a plane (section.h).
#include "geometry/section.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

#include "absl/container/flat_hash_map.h"
#include "absl/status/status.h"
#include "absl/strings/str_cat.h"

namespace qstrr::geometry {
namespace {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

double Cross(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// The point where segment ab crosses z = `z`; \pre a.z() < z <= b.z() or the reverse.
Vec3 CrossingPoint(const Vec3& a, const Vec3& b, double z) {
  const Vec3& lo = a.z() < b.z() ? a : b;
  const Vec3& hi = a.z() < b.z() ? b : a;
  const double t = (z - lo.z()) / (hi.z() - lo.z());
  return lo + t * (hi - lo);
}

// The points of the convex hull of `points` at the heights [lo, hi] (lo <= hi) that span its
// part there: the points in that slab and where the segments between two points cross its
// planes. Segments between any two points (not only the hull's edges) cross inside the hull, so
// the hull of the result is the slab's part of the hull.
std::vector<Vec3> ClipToSlab(const std::vector<Vec3>& points, double lo, double hi) {
  std::vector<Vec3> out;
  for (const Vec3& p : points) {
    if (p.z() >= lo && p.z() <= hi) out.push_back(p);
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (std::size_t j = i + 1; j < points.size(); ++j) {
      const Vec3& p = points[i];
      const Vec3& q = points[j];
      for (double h : {lo, hi}) {
        if ((p.z() - h) * (q.z() - h) < 0) out.push_back(CrossingPoint(p, q, h));
      }
    }
  }
  return out;
}

bool Inside(const Ring2& ring, const Vec2& p) {
  bool in = false;
  for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
    const Vec2& a = ring[i];
    const Vec2& b = ring[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      in = !in;
    }
  }
  return in;
}

// Rings of any orientation into polygons: counter-clockwise rings are outer rings, clockwise
// ones holes of the smallest outer ring around them.
std::vector<Polygon2> AssemblePolygons(std::vector<Ring2> rings) {
  std::vector<std::pair<double, Ring2>> by_size;
  for (Ring2& r : rings) {
    const double a = SignedArea(r);
    if (a != 0) by_size.push_back({a, std::move(r)});
  }
  std::sort(by_size.begin(), by_size.end(),
            [](const auto& x, const auto& y) { return std::abs(x.first) > std::abs(y.first); });
  std::vector<Polygon2> out;
  std::vector<double> areas;
  for (auto& [area, ring] : by_size) {
    if (area > 0) {
      out.push_back({std::move(ring), {}});
      areas.push_back(area);
      continue;
    }
    // A hole: of the smallest outer ring that holds a point of it (outer rings come larger
    // first, so the last found is the smallest).
    const Vec2 probe = 0.5 * (ring[0] + ring[1]);
    int owner = -1;
    for (std::size_t k = 0; k < out.size(); ++k) {
      if (areas[k] >= -area && Inside(out[k].outer, probe)) owner = static_cast<int>(k);
    }
    if (owner >= 0) out[owner].holes.push_back(std::move(ring));
  }
  return out;
}

// Drops repeated points (also the last equal to the first).
void DropRepeats(Ring2* ring) {
  Ring2 out;
  for (const Vec2& p : *ring) {
    if (out.empty() || p != out.back()) out.push_back(p);
  }
  while (out.size() > 1 && out.front() == out.back()) out.pop_back();
  *ring = std::move(out);
}

}  // namespace

double SignedArea(const Ring2& ring) {
  double a = 0;
  for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
    a += ring[j].x() * ring[i].y() - ring[i].x() * ring[j].y();
  }
  return 0.5 * a;
}

Ring2 ConvexHull2(std::vector<Vec2> points) {
  std::sort(points.begin(), points.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() < 3) return points;
  Ring2 hull(2 * points.size());
  std::size_t k = 0;
  for (const Vec2& p : points) {  // lower chain
    while (k >= 2 && Cross(hull[k - 2], hull[k - 1], p) <= 0) --k;
    hull[k++] = p;
  }
  for (std::size_t i = points.size() - 1, t = k + 1; i-- > 0;) {  // upper chain
    while (k >= t && Cross(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);
  return hull;
}

absl::StatusOr<std::vector<Polygon2>> SectionOfMesh(const TriangleMesh& mesh, double z) {
  const Aabb box = BoundingBox(mesh);
  if (!(box.min.z() < z && z < box.max.z())) return std::vector<Polygon2>();  // at most touches
  auto above = [&](std::uint32_t v) { return mesh.vertices[v].z() >= z; };
  auto key = [](std::uint32_t a, std::uint32_t b) {
    return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
  };
  // Each triangle that crosses the plane gives a segment from where it crosses its edge going
  // down to where it crosses its edge going up: along the section's boundary with the inside on
  // the left (the outward normal, turned a quarter to the left about z, is the direction). The
  // next segment is the one of the triangle beyond the second edge, which goes down there.
  absl::flat_hash_map<std::uint64_t, std::uint64_t> next;
  absl::flat_hash_map<std::uint64_t, Vec2> point_of;
  for (const auto& t : mesh.triangles) {
    std::uint64_t down = 0, up = 0;
    int crossings = 0;
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t a = t[e], b = t[(e + 1) % 3];
      if (above(a) == above(b)) continue;
      ++crossings;
      (above(a) ? down : up) = key(a, b);
      if (!point_of.contains(key(a, b))) {
        point_of[key(a, b)] = CrossingPoint(mesh.vertices[a], mesh.vertices[b], z).head<2>();
      }
    }
    if (crossings == 0) continue;
    if (!next.emplace(down, up).second) {
      return absl::InternalError(
          absl::StrCat("section at z = ", z, ": an edge is crossed by more than two faces"));
    }
  }
  std::vector<Ring2> rings;
  while (!next.empty()) {
    Ring2 ring;
    const std::uint64_t start = next.begin()->first;
    std::uint64_t at = start;
    do {
      auto it = next.find(at);
      if (it == next.end()) {
        return absl::InternalError(
            absl::StrCat("section at z = ", z, ": the cuts do not close (not a closed mesh)"));
      }
      ring.push_back(point_of.at(at));
      at = it->second;
      next.erase(it);
    } while (at != start);
    DropRepeats(&ring);
    if (ring.size() >= 3) rings.push_back(std::move(ring));
  }
  return AssemblePolygons(std::move(rings));
}

absl::StatusOr<std::vector<Polygon2>> Section(const Solid& solid, double z) {
  if (const auto& prism = solid.prism()) {
    if (z < prism->z_min || z >= prism->z_max) return std::vector<Polygon2>();
    if (z > prism->z_min) return prism->footprint;
    return std::vector<Polygon2>();  // on the bottom face: above it only at its boundary
  }
  if (solid.convex()) {
    Ring2 ring = ConvexSection(solid.mesh().vertices, z);
    if (ring.empty()) return std::vector<Polygon2>();
    return std::vector<Polygon2>{{std::move(ring), {}}};
  }
  return SectionOfMesh(solid.mesh(), z);
}

Ring2 ConvexSection(const std::vector<Vec3>& points, double z) {
  std::vector<Vec2> at;
  bool below = false, above = false;
  for (const Vec3& p : points) {
    below = below || p.z() < z;
    above = above || p.z() > z;
  }
  if (!below || !above) return {};  // the plane misses the interior (or holds a face)
  for (const Vec3& p : ClipToSlab(points, z, z)) at.push_back(p.head<2>());
  Ring2 hull = ConvexHull2(std::move(at));
  if (hull.size() < 3) return {};
  return hull;
}

Ring2 ShadowOnPlane(const Vec3& center, const std::vector<Vec3>& points, double z, double reach) {
  const double dz = z - center.z();
  std::vector<Vec2> shadow;
  if (dz == 0) {
    // The plane through the centre: the occluder's section there and its projection far off.
    const Ring2 section = ConvexSection(points, z);
    for (const Vec2& p : section) {
      shadow.push_back(p);
      shadow.push_back(center.head<2>() + reach * (p - center.head<2>()));
    }
  } else {
    // The part of the hull between the plane and (nearly) the centre's height, projected from
    // the centre onto the plane: o at s = (o.z - c.z) / dz of the way goes to c + (o - c) / s.
    const double near = center.z() + dz / reach;
    const std::vector<Vec3> slab = ClipToSlab(points, std::min(near, z), std::max(near, z));
    for (const Vec3& o : slab) {
      const double s = (o.z() - center.z()) / dz;
      if (!(s > 0)) continue;
      shadow.push_back((center + (o - center) / s).head<2>());
    }
  }
  Ring2 hull = ConvexHull2(std::move(shadow));
  if (hull.size() < 3) return {};
  return hull;
}

}  // namespace qstrr::geometry
