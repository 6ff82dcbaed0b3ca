// Semantic map building (docs/ingest.md): the planes of a map (geometry/plane_detection.h)
// labelled by their attitude and the sensor's position: floor (horizontal, below the sensor,
// its normal up), ceiling (horizontal, above, normal down), walls (vertical, normal towards the
// sensor); with the semantic-net relations between them (parallel, orthogonal, above).
#ifndef QSTRR_INGEST_SEGMENT_H_
#define QSTRR_INGEST_SEGMENT_H_

#include <string>
#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "geometry/mesh.h"
#include "geometry/plane_detection.h"

namespace qstrr::ingest {

struct SegmentOptions {
  geometry::PlaneDetectionOptions planes;
  double attitude_tolerance = 10;  // degrees: how far from level or plumb a plane may be
  double thickness = 0.02;         // m: a plane's shape is its points' hull this thick
  double angle_tolerance = 5;      // degrees, for parallel and orthogonal
  double length_tolerance = 0.05;  // m, for above
};

struct Segment {
  std::string concept_name;  // Floor, Ceiling or Wall
  Eigen::Vector3d normal;    // oriented as above
  Eigen::Vector3d centroid;
  int64_t point_count = 0;
  geometry::TriangleMesh mesh;  // its points' hull, `thickness` thick
};

struct SegmentRelation {
  int a = 0, b = 0;  // segment indices
  std::string relation;  // parallel, orthogonal, above
};

struct Segmentation {
  std::vector<Segment> segments;  // floors, ceilings, walls, each by size
  std::vector<SegmentRelation> relations;
  int planes = 0;  // planar regions found, slanted ones (not labelled) included
};

// INVALID_ARGUMENT for bad options or clouds (geometry::DetectPlanes).
absl::StatusOr<Segmentation> SegmentCloud(const std::vector<float>& xyz,
                                          const std::vector<float>& normals,
                                          const Eigen::Vector3d& sensor,
                                          const SegmentOptions& options);

}  // namespace qstrr::ingest

#endif  // QSTRR_INGEST_SEGMENT_H_
