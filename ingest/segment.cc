#include "ingest/segment.h"

#include <algorithm>
#include <cmath>

#include "geometry/semantic_relations.h"
#include "geometry/shapes.h"

namespace qstrr::ingest {

absl::StatusOr<Segmentation> SegmentCloud(const std::vector<float>& xyz,
                                          const std::vector<float>& normals,
                                          const Eigen::Vector3d& sensor,
                                          const SegmentOptions& o) {
  auto planes = geometry::DetectPlanes(xyz, normals, o.planes);
  if (!planes.ok()) return planes.status();
  Segmentation out;
  out.planes = static_cast<int>(planes->size());
  const double level = std::cos(o.attitude_tolerance * M_PI / 180);
  const double plumb = std::sin(o.attitude_tolerance * M_PI / 180);
  std::vector<Segment> floors, ceilings, walls;
  for (const geometry::PlaneRegion& p : *planes) {
    Segment s;
    Eigen::Vector3d n = p.normal;
    if (std::abs(n.z()) >= level) {
      const bool below = p.centroid.z() < sensor.z();
      s.concept_name = below ? "Floor" : "Ceiling";
      if ((n.z() < 0) == below) n = -n;  // a floor's normal up, a ceiling's down
    } else if (std::abs(n.z()) <= plumb) {
      s.concept_name = "Wall";
      if (n.dot(sensor - p.centroid) < 0) n = -n;  // towards the sensor
    } else {
      continue;  // slanted: a ramp, a roof, a table's edge; not a floor, a ceiling or a wall
    }
    s.normal = n;
    s.centroid = p.centroid;
    s.point_count = static_cast<int64_t>(p.points.size());
    std::vector<Eigen::Vector3d> thick;
    thick.reserve(2 * p.points.size());
    const Eigen::Vector3d half = n * (o.thickness / 2);
    for (uint32_t i : p.points) {
      const Eigen::Vector3d v(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
      thick.push_back(v - half);
      thick.push_back(v + half);
    }
    auto solid = geometry::MakeConvexHull(thick);
    if (!solid.ok()) continue;  // a degenerate region (all points on one line)
    s.mesh = solid->mesh();
    (s.concept_name == "Floor" ? floors : s.concept_name == "Ceiling" ? ceilings : walls)
        .push_back(std::move(s));
  }
  for (auto* group : {&floors, &ceilings, &walls}) {
    for (Segment& s : *group) out.segments.push_back(std::move(s));
  }
  const double angle = o.angle_tolerance * M_PI / 180;
  for (int a = 0; a < static_cast<int>(out.segments.size()); ++a) {
    for (int b = a + 1; b < static_cast<int>(out.segments.size()); ++b) {
      const Segment& sa = out.segments[a];
      const Segment& sb = out.segments[b];
      const double between = std::acos(std::min(1.0, std::abs(sa.normal.dot(sb.normal))));
      if (between <= angle) out.relations.push_back({a, b, "parallel"});
      if (std::abs(M_PI / 2 - between) <= angle) out.relations.push_back({a, b, "orthogonal"});
      if (geometry::Above(sa.mesh, sb.mesh, o.length_tolerance)) {
        out.relations.push_back({a, b, "above"});
      } else if (geometry::Above(sb.mesh, sa.mesh, o.length_tolerance)) {
        out.relations.push_back({b, a, "above"});
      }
    }
  }
  return out;
}

}  // namespace qstrr::ingest
