#include "geometry/pose.h"

#include <cmath>

#include "gtest/gtest.h"

namespace qstrr::geometry {
namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Quaterniond AboutZ(double angle) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()));
}

TEST(PoseTest, ComposeAppliesRightThenLeft) {
  Pose a{Eigen::Vector3d(1, 0, 0), AboutZ(kPi / 2)};
  Pose b{Eigen::Vector3d(1, 0, 0), Eigen::Quaterniond::Identity()};
  Eigen::Vector3d p = Compose(a, b) * Eigen::Vector3d(0, 0, 0);
  EXPECT_NEAR(p.x(), 1, 1e-12);
  EXPECT_NEAR(p.y(), 1, 1e-12);
  EXPECT_NEAR(p.z(), 0, 1e-12);
}

TEST(PoseTest, InverseUndoesPose) {
  Pose a{Eigen::Vector3d(3, -2, 5), Eigen::Quaterniond(0.5, 0.5, 0.5, 0.5)};
  Pose id = Compose(a, Inverse(a));
  EXPECT_LT(id.translation.norm(), 1e-12);
  EXPECT_NEAR(std::abs(id.rotation.w()), 1, 1e-12);
  Eigen::Vector3d q(0.3, 0.7, -1.1);
  EXPECT_LT((Inverse(a) * (a * q) - q).norm(), 1e-12);
}

TEST(PoseTest, InterpolateEndsAndMiddle) {
  Pose a{Eigen::Vector3d(0, 0, 0), AboutZ(0)};
  Pose b{Eigen::Vector3d(10, 0, 2), AboutZ(kPi / 2)};
  EXPECT_LT((Interpolate(a, b, 0).translation - a.translation).norm(), 1e-12);
  EXPECT_LT((Interpolate(a, b, 1).translation - b.translation).norm(), 1e-12);
  Pose mid = Interpolate(a, b, 0.5);
  EXPECT_LT((mid.translation - Eigen::Vector3d(5, 0, 1)).norm(), 1e-12);
  EXPECT_NEAR(mid.rotation.angularDistance(AboutZ(kPi / 4)), 0, 1e-12);
}

TEST(PoseTest, InterpolateTakesShorterArc) {
  // The same rotation with opposite signs: slerp must not swing through 360 degrees.
  Pose a{Eigen::Vector3d::Zero(), AboutZ(0.1)};
  Eigen::Quaterniond neg = AboutZ(0.3);
  neg.coeffs() *= -1;
  Pose b{Eigen::Vector3d::Zero(), neg};
  Pose mid = Interpolate(a, b, 0.5);
  EXPECT_NEAR(mid.rotation.angularDistance(AboutZ(0.2)), 0, 1e-12);
}

}  // namespace
}  // namespace qstrr::geometry
