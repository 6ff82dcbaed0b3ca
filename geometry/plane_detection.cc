#include "geometry/plane_detection.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Point_set_3.h>
#include <CGAL/Shape_detection/Region_growing/Region_growing.h>
#include <CGAL/Shape_detection/Region_growing/Region_growing_on_point_set.h>
#include <CGAL/pca_estimate_normals.h>

#include <algorithm>

#include "Eigen/Eigenvalues"
#include "absl/strings/str_cat.h"
#include "boost/iterator/function_output_iterator.hpp"

namespace qstrr::geometry {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Vector = Kernel::Vector_3;
using PointSet = CGAL::Point_set_3<Point>;
using NeighborQuery =
    CGAL::Shape_detection::Point_set::K_neighbor_query<Kernel, PointSet, PointSet::Point_map>;
using RegionType = CGAL::Shape_detection::Point_set::Least_squares_plane_fit_region<
    Kernel, PointSet, PointSet::Point_map, PointSet::Vector_map>;
using RegionGrowing = CGAL::Shape_detection::Region_growing<PointSet, NeighborQuery, RegionType>;

}  // namespace

absl::StatusOr<std::vector<PlaneRegion>> DetectPlanes(const std::vector<float>& xyz,
                                                      const std::vector<float>& normals,
                                                      const PlaneDetectionOptions& o) {
  const std::size_t n = xyz.size() / 3;
  if (o.neighbours < 3 || !(o.max_distance > 0) || !(o.max_angle > 0 && o.max_angle < 90) ||
      o.min_region_points < 3) {
    return absl::InvalidArgumentError(
        "plane detection: neighbours >= 3, max_distance > 0, max_angle in (0, 90) degrees and "
        "min_region_points >= 3");
  }
  if (n <= static_cast<std::size_t>(o.neighbours)) {
    return absl::InvalidArgumentError(
        absl::StrCat("plane detection: ", n, " points, fewer than the neighbourhoods need"));
  }
  if (!normals.empty() && normals.size() != xyz.size()) {
    return absl::InvalidArgumentError("plane detection: the normals do not match the points");
  }
  // Normals of (nearly) zero length say nothing: estimate them all then.
  bool given = !normals.empty();
  for (std::size_t i = 0; given && i < n; ++i) {
    const double len2 = double{normals[3 * i]} * normals[3 * i] +
                        double{normals[3 * i + 1]} * normals[3 * i + 1] +
                        double{normals[3 * i + 2]} * normals[3 * i + 2];
    if (!(len2 > 1e-12)) given = false;
  }
  PointSet points(/*with_normal_map=*/true);
  points.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    auto it = points.insert(Point(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]));
    if (given) {
      points.normal(*it) = Vector(normals[3 * i], normals[3 * i + 1], normals[3 * i + 2]);
    }
  }
  if (!given) {
    CGAL::pca_estimate_normals<CGAL::Sequential_tag>(
        points, o.neighbours,
        points.parameters().point_map(points.point_map()).normal_map(points.normal_map()));
  }
  NeighborQuery neighbors(points, static_cast<std::size_t>(o.neighbours), points.point_map());
  RegionType region(points, o.max_distance, o.max_angle,
                    static_cast<std::size_t>(o.min_region_points), points.point_map(),
                    points.normal_map());
  RegionGrowing growing(points, neighbors, region);
  std::vector<PlaneRegion> out;
  growing.detect(boost::make_function_output_iterator([&](const std::vector<std::size_t>& r) {
    PlaneRegion plane;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (std::size_t i : r) {
      plane.points.push_back(static_cast<uint32_t>(i));
      sum += Eigen::Vector3d(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
    }
    plane.centroid = sum / static_cast<double>(r.size());
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
    for (std::size_t i : r) {
      const Eigen::Vector3d d =
          Eigen::Vector3d(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]) - plane.centroid;
      covariance += d * d.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
    plane.normal = solver.eigenvectors().col(0).normalized();  // the smallest eigenvalue's
    out.push_back(std::move(plane));
  }));
  std::stable_sort(out.begin(), out.end(), [](const PlaneRegion& a, const PlaneRegion& b) {
    return a.points.size() > b.points.size();
  });
  return out;
}

}  // namespace qstrr::geometry
