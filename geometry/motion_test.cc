#include "geometry/motion.h"

#include <cmath>

#include "gtest/gtest.h"

namespace qstrr::geometry {
namespace {

Pose At(double x, double angle = 0) {
  return Pose{Eigen::Vector3d(x, 0, 0),
              Eigen::Quaterniond(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()))};
}

TEST(Trajectory, InterpolatesAndHoldsAtTheEnds) {
  auto t = Trajectory::FromSamples({{10, At(0)}, {20, At(10, M_PI / 2)}});
  ASSERT_TRUE(t.ok());
  EXPECT_DOUBLE_EQ(t->At(0).translation.x(), 0);   // before the first: held
  EXPECT_DOUBLE_EQ(t->At(15).translation.x(), 5);  // halfway
  EXPECT_NEAR(t->At(15).rotation.angularDistance(At(0, M_PI / 4).rotation), 0, 1e-12);
  EXPECT_DOUBLE_EQ(t->At(99).translation.x(), 10);  // after the last: held
  EXPECT_TRUE(t->moving());
  EXPECT_FALSE(Trajectory(At(3)).moving());
  EXPECT_EQ(t->KnotsBetween(0, 30), (std::vector<Instant>{10, 20}));
  EXPECT_EQ(t->KnotsBetween(10, 20), std::vector<Instant>{});
}

TEST(Trajectory, RefusesSamplesOutOfOrder) {
  EXPECT_FALSE(Trajectory::FromSamples({}).ok());
  auto bad = Trajectory::FromSamples({{10, At(0)}, {10, At(1)}});
  EXPECT_EQ(bad.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(bad.status().message().find("sample 1"), std::string::npos);
}

TEST(Trajectory, SpliceReplacesAndInsertsInThePast) {
  auto t = Trajectory::FromSamples({{10, At(0)}, {20, At(10)}, {30, At(20)}});
  ASSERT_TRUE(t.ok());
  ASSERT_TRUE(t->Splice({{15, At(7)}, {20, At(12)}, {40, At(30)}}).ok());
  std::vector<Instant> instants;
  for (const auto& [i, p] : t->samples()) instants.push_back(i);
  EXPECT_EQ(instants, (std::vector<Instant>{10, 15, 20, 30, 40}));
  EXPECT_DOUBLE_EQ(t->At(20).translation.x(), 12);  // replaced
  EXPECT_DOUBLE_EQ(t->At(15).translation.x(), 7);   // inserted
  EXPECT_EQ(t->Splice({{5, At(0)}, {5, At(1)}}).code(), absl::StatusCode::kInvalidArgument);
  Trajectory rest(At(3));
  ASSERT_TRUE(rest.Splice({{1, At(4)}}).ok());
  EXPECT_TRUE(rest.sampled());
  EXPECT_DOUBLE_EQ(rest.At(0).translation.x(), 4);
}

TEST(Trajectory, AnAttachmentBeginsAtItsInstant) {
  auto parent = Trajectory::FromSamples({{0, At(0)}, {100, At(100)}});
  ASSERT_TRUE(parent.ok());
  // At rest at x = 5 until 50, then 5 m ahead of the parent (at 50 on: 55 .. 105): it jumps.
  auto child = Trajectory::Attached(&*parent, At(5), Joint{}, 50, At(5));
  ASSERT_TRUE(child.ok());
  EXPECT_DOUBLE_EQ(child->At(20).translation.x(), 5);
  EXPECT_DOUBLE_EQ(child->At(50).translation.x(), 55);
  EXPECT_DOUBLE_EQ(child->At(100).translation.x(), 105);
  EXPECT_EQ(child->KnotsBetween(0, 100), std::vector<Instant>{50});
  EXPECT_DOUBLE_EQ(child->MaxDisplacement(0, 40, 0), 0);         // at rest
  EXPECT_GE(child->MaxDisplacement(0, 50, 0), 50);                // the jump
  EXPECT_NEAR(child->MaxDisplacement(50, 100, 0), 50, 1e-9);     // with the parent
  // Joint values appended in place.
  Joint hinge;
  hinge.kind = Joint::Kind::kHinge;
  auto door = Trajectory::Attached(&*parent, Pose::Identity(), hinge);
  ASSERT_TRUE(door.ok());
  ASSERT_TRUE(door->AppendJointValues({{0, 0.0}, {10, 1.0}}).ok());
  EXPECT_EQ(door->AppendJointValues({{10, 2.0}}).code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(door->joint().values.size(), 2u);
  EXPECT_EQ(parent->AppendJointValues({{20, 1.0}}).code(), absl::StatusCode::kFailedPrecondition);
}

TEST(MaxDisplacement, BoundsEveryPointOnTheWay) {
  const Pose a = At(0), b = At(1, M_PI / 2);
  const double bound = MaxDisplacement(a, b, 2.0);
  EXPECT_DOUBLE_EQ(bound, 1 + 2.0 * M_PI / 2);
  // Points within radius 2 never get farther than the bound from where they started.
  for (double f = 0; f <= 1; f += 0.05) {
    const Pose p = Interpolate(a, b, f);
    for (const Eigen::Vector3d& q :
         {Eigen::Vector3d(2, 0, 0), Eigen::Vector3d(0, -2, 0), Eigen::Vector3d(1.2, 1.2, 0.9)}) {
      EXPECT_LE((p * q - a * q).norm(), bound + 1e-12);
    }
  }
  EXPECT_DOUBLE_EQ(Radius(Aabb{Eigen::Vector3d(-1, -2, 0), Eigen::Vector3d(3, 1, 2)}),
                   std::sqrt(9.0 + 4 + 4));
}

TEST(PlannedPath, ReachesEachWaypointAtTheSpeed) {
  auto path = PlannedPath(1000, {At(0), At(10), At(10, M_PI)}, 2.0);
  ASSERT_FALSE(path.ok());  // the last two are at the same position
  path = PlannedPath(
      1000, {At(0), At(10), Pose{Eigen::Vector3d(10, 5, 0), At(0, M_PI / 2).rotation}}, 2.0);
  ASSERT_TRUE(path.ok()) << path.status();
  ASSERT_EQ(path->samples().size(), 3u);
  EXPECT_EQ(path->samples()[1].first, 1000 + 5'000'000'000);  // 10 m at 2 m/s
  EXPECT_EQ(path->samples()[2].first, 1000 + 7'500'000'000);  // then 5 m more
  EXPECT_DOUBLE_EQ(path->At(1000 + 2'500'000'000).translation.x(), 5);
  EXPECT_FALSE(PlannedPath(0, {}, 1).ok());
  EXPECT_FALSE(PlannedPath(0, {At(0), At(1)}, 0).ok());
  EXPECT_FALSE(PlannedPath(0, {At(0), At(1)}, NAN).ok());
}

TEST(PlannedPath, RefusesAPathThatEndsPastTheLatestInstant) {
  // 1e9 m at 1e-9 m/s is 1e18 s: past int64 nanoseconds (292 years), refused, not overflowed.
  auto path = PlannedPath(0, {At(0), At(1e9)}, 1e-9);
  ASSERT_FALSE(path.ok());
  EXPECT_EQ(path.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(path.status().message().find("waypoint 1"), absl::string_view::npos);
  // 100 years from the start is fine (within 2262 from 1970).
  EXPECT_TRUE(PlannedPath(0, {At(0), At(100 * 365.25 * 86400)}, 1).ok());
}

}  // namespace
}  // namespace qstrr::geometry
