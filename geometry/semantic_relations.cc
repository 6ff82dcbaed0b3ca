#include "geometry/semantic_relations.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "Eigen/Eigenvalues"
#include "absl/status/status.h"
#include "absl/strings/str_format.h"

namespace qstrr::geometry {
namespace {

constexpr double kHalfPi = 3.14159265358979323846 / 2;

// The span of the vertices along the unit direction `axis`.
double Span(const std::vector<Eigen::Vector3d>& vertices, const Eigen::Vector3d& axis) {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (const Eigen::Vector3d& v : vertices) {
    double d = axis.dot(v);
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  return hi - lo;
}

// How far the closed intervals [a_lo, a_hi] and [b_lo, b_hi] overlap; negative when apart.
double Overlap(double a_lo, double a_hi, double b_lo, double b_hi) {
  return std::min(a_hi, b_hi) - std::max(a_lo, b_lo);
}

bool AboveBoxes(const Aabb& a, const Aabb& b, double tol) {
  if (a.Empty() || b.Empty()) return false;
  return a.min.z() >= b.max.z() - tol &&
         Overlap(a.min.x(), a.max.x(), b.min.x(), b.max.x()) > tol &&
         Overlap(a.min.y(), a.max.y(), b.min.y(), b.max.y()) > tol;
}

absl::StatusOr<double> AngleBetweenParts(const TriangleMesh& a, const TriangleMesh& b) {
  absl::StatusOr<PlaneFit> plane_a = FitPlane(a);
  if (!plane_a.ok()) {
    return absl::Status(plane_a.status().code(),
                        absl::StrFormat("first part: %s", plane_a.status().message()));
  }
  absl::StatusOr<PlaneFit> plane_b = FitPlane(b);
  if (!plane_b.ok()) {
    return absl::Status(plane_b.status().code(),
                        absl::StrFormat("second part: %s", plane_b.status().message()));
  }
  return AngleBetweenPlanes(*plane_a, *plane_b);
}

}  // namespace

absl::StatusOr<PlaneFit> FitPlane(const TriangleMesh& mesh, double max_thickness_ratio) {
  assert(max_thickness_ratio >= 0);
  const std::vector<Eigen::Vector3d>& vertices = mesh.vertices;
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    if (!vertices[i].allFinite()) {
      return absl::InvalidArgumentError(absl::StrFormat("vertex %d is not finite", i));
    }
  }
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (std::uint32_t i : mesh.triangles[t]) {
      if (i >= vertices.size()) {
        return absl::InvalidArgumentError(
            absl::StrFormat("triangle %d refers to vertex %d of only %d", t, i, vertices.size()));
      }
    }
  }

  // Moments about the centre of the bounding box: about the frame's origin, the covariance of a
  // part 100 m away would lose its thickness to cancellation.
  const Aabb box = BoundingBox(mesh);
  const Eigen::Vector3d origin = 0.5 * (box.min + box.max);
  double area = 0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (const auto& tri : mesh.triangles) {
    const Eigen::Vector3d p0 = vertices[tri[0]] - origin;
    const Eigen::Vector3d p1 = vertices[tri[1]] - origin;
    const Eigen::Vector3d p2 = vertices[tri[2]] - origin;
    const double a = 0.5 * (p1 - p0).cross(p2 - p0).norm();
    const Eigen::Vector3d s = p0 + p1 + p2;
    area += a;
    first += (a / 3) * s;
    // The exact integral of x x^T over a triangle: A/12 (sum of p_i p_i^T + s s^T).
    second += (a / 12) *
              (p0 * p0.transpose() + p1 * p1.transpose() + p2 * p2.transpose() + s * s.transpose());
  }
  if (!(area > 0)) return absl::InvalidArgumentError("the surface has no area");

  const Eigen::Vector3d centroid = first / area;
  const Eigen::Matrix3d covariance = second / area - centroid * centroid.transpose();
  // Eigenvalues in increasing order.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  PlaneFit fit;
  fit.centroid = centroid + origin;
  fit.normal = solver.eigenvectors().col(0).normalized();
  Eigen::Index largest;
  fit.normal.cwiseAbs().maxCoeff(&largest);
  if (fit.normal[largest] < 0) fit.normal = -fit.normal;
  fit.thickness = Span(vertices, fit.normal);
  fit.extent = Span(vertices, solver.eigenvectors().col(1).normalized());
  if (fit.thickness > max_thickness_ratio * fit.extent) {
    return absl::InvalidArgumentError(
        absl::StrFormat("not planar: thickness %g m is more than %g of its extent %g m",
                        fit.thickness, max_thickness_ratio, fit.extent));
  }
  return fit;
}

double AngleBetweenPlanes(const PlaneFit& a, const PlaneFit& b) {
  // atan2 of sine and cosine stays accurate near 0 and pi/2, where acos and asin do not.
  return std::atan2(a.normal.cross(b.normal).norm(), std::abs(a.normal.dot(b.normal)));
}

bool Above(const TriangleMesh& a, const TriangleMesh& b, double tol) {
  assert(tol >= 0);
  return AboveBoxes(BoundingBox(a), BoundingBox(b), tol);
}

bool Under(const TriangleMesh& a, const TriangleMesh& b, double tol) { return Above(b, a, tol); }

bool EqualHeight(const TriangleMesh& a, const TriangleMesh& b, double tol) {
  assert(tol >= 0);
  const Aabb box_a = BoundingBox(a);
  const Aabb box_b = BoundingBox(b);
  if (box_a.Empty() || box_b.Empty()) return false;
  return std::abs(box_a.min.z() - box_b.min.z()) <= tol &&
         std::abs(box_a.max.z() - box_b.max.z()) <= tol;
}

absl::StatusOr<bool> Parallel(const TriangleMesh& a, const TriangleMesh& b, double angle_tol) {
  assert(angle_tol >= 0);
  absl::StatusOr<double> angle = AngleBetweenParts(a, b);
  if (!angle.ok()) return angle.status();
  return *angle <= angle_tol;
}

absl::StatusOr<bool> Orthogonal(const TriangleMesh& a, const TriangleMesh& b, double angle_tol) {
  assert(angle_tol >= 0);
  absl::StatusOr<double> angle = AngleBetweenParts(a, b);
  if (!angle.ok()) return angle.status();
  return std::abs(kHalfPi - *angle) <= angle_tol;
}

}  // namespace qstrr::geometry
