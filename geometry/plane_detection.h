// Planes in point clouds by region growing (CGAL's Shape_detection): what a scan's floor,
// ceiling and walls are made of (ingest/segment.h labels them). Normals are estimated (PCA over
// each point's k nearest neighbours) when the cloud has none, or some of zero length.
#ifndef QSTRR_GEOMETRY_PLANE_DETECTION_H_
#define QSTRR_GEOMETRY_PLANE_DETECTION_H_

#include <cstdint>
#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"

namespace qstrr::geometry {

struct PlaneDetectionOptions {
  int neighbours = 12;           // k of the neighbourhoods
  double max_distance = 0.05;    // m: a point of a region is at most this far from its plane
  double max_angle = 20;         // degrees: between a point's normal and its region's
  int min_region_points = 200;   // smaller regions are left out
};

struct PlaneRegion {
  std::vector<uint32_t> points;  // indices into the cloud
  Eigen::Vector3d centroid;
  Eigen::Vector3d normal;        // unit; its sign is arbitrary
};

// The planar regions of the cloud (packed x, y, z; `normals` packed too, or empty), largest
// first. INVALID_ARGUMENT for bad options, a cloud smaller than the neighbourhoods, or normals
// that do not match the points.
absl::StatusOr<std::vector<PlaneRegion>> DetectPlanes(const std::vector<float>& xyz,
                                                      const std::vector<float>& normals,
                                                      const PlaneDetectionOptions& options);

}  // namespace qstrr::geometry

#endif  // QSTRR_GEOMETRY_PLANE_DETECTION_H_
