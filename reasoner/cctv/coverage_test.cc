// ComputeCoverage on hand-computed cases: cameras over a car's lane.
#include "reasoner/cctv/coverage.h"

#include <cmath>
#include <utility>
#include <vector>

#include "geometry/shapes.h"
#include "gtest/gtest.h"

namespace qstrr::reasoner::cctv {
namespace {

using geometry::Pose;
using geometry::Trajectory;

constexpr Instant kSecond = 1'000'000'000;
constexpr Instant kMs = 1'000'000;

// A car driving along x from -20 to 20 m at 10 m/s, sampled every second.
Trajectory CarPath() {
  std::vector<std::pair<Instant, Pose>> samples;
  for (int s = 0; s <= 4; ++s) {
    samples.push_back({s * kSecond, Pose{Eigen::Vector3d(-20 + 10 * s, 0, 0),
                                         Eigen::Quaterniond::Identity()}});
  }
  return *Trajectory::FromSamples(std::move(samples));
}

// Two ceiling cameras 20 m apart over the car's lane: it is seen under each for the time its
// 4 m length overlaps the 2 w wide footprint of the range space, and blind between and around.
TEST(Coverage, VisibleSpansAndBlindSpots) {
  const geometry::Solid car = *geometry::MakeBox({-2, -1, 0}, {2, 1, 1.5});
  const Trajectory path = CarPath();
  const Eigen::Quaterniond down(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()));
  const geometry::Solid west =
      *geometry::MakeFrustum(Pose{Eigen::Vector3d(-10, 0, 3), down}, M_PI / 3, M_PI / 3, 0.5, 3);
  const geometry::Solid east =
      *geometry::MakeFrustum(Pose{Eigen::Vector3d(10, 0, 3), down}, M_PI / 3, M_PI / 3, 0.5, 3);
  const Trajectory fixed;
  auto coverage = ComputeCoverage(
      {"car", &car, &path}, {{"west", &west, &fixed}, {"east", &east, &fixed}}, 0, 4 * kSecond);
  ASSERT_TRUE(coverage.ok()) << coverage.status();
  const double w = 3 * std::tan(M_PI / 6);
  auto near = [](const TimeSpan& s, double b, double e) {
    return std::abs(s.begin - b * kSecond) <= kMs && std::abs(s.end - e * kSecond) <= kMs;
  };
  ASSERT_EQ(coverage->per_range_space.size(), 2u);
  ASSERT_EQ(coverage->per_range_space[0].visible.size(), 1u);
  EXPECT_TRUE(near(coverage->per_range_space[0].visible[0], (10 - w - 2) / 10, (10 + w + 2) / 10));
  ASSERT_EQ(coverage->per_range_space[1].visible.size(), 1u);
  EXPECT_TRUE(near(coverage->per_range_space[1].visible[0], (30 - w - 2) / 10, (30 + w + 2) / 10));
  ASSERT_EQ(coverage->blind.size(), 3u);
  EXPECT_EQ(coverage->blind[0].begin, 0);
  EXPECT_TRUE(near(coverage->blind[1], (10 + w + 2) / 10, (30 - w - 2) / 10));
  EXPECT_EQ(coverage->blind[2].end, 4 * kSecond);
  EXPECT_FALSE(ComputeCoverage({"car", &car, &path}, {}, 5, 5).ok());
  // No range spaces: blind all along.
  auto none = ComputeCoverage({"car", &car, &path}, {}, 0, kSecond);
  ASSERT_TRUE(none.ok());
  EXPECT_EQ(none->blind, (std::vector<TimeSpan>{{0, kSecond}}));

  // The area watched: a garage from x = 0 (the west camera's view lies outside it). The car is
  // in it once its front passes x = 0 (x = -20 + 10 t, 2 m to its front: 1.8 s); before, it is
  // not a blind spot.
  const geometry::Solid garage = *geometry::MakeBox({0, -5, 0}, {30, 5, 3});
  const MovingSolid area{"garage", &garage, &fixed};
  auto watched = ComputeCoverage({"car", &car, &path},
                                 {{"west", &west, &fixed}, {"east", &east, &fixed}}, 0,
                                 4 * kSecond, {}, &area);
  ASSERT_TRUE(watched.ok()) << watched.status();
  ASSERT_EQ(watched->in_area.size(), 1u);
  EXPECT_TRUE(near(watched->in_area[0], 1.8, 4));
  ASSERT_EQ(watched->blind.size(), 2u);
  EXPECT_TRUE(near(watched->blind[0], 1.8, (30 - w - 2) / 10));
  EXPECT_TRUE(near(watched->blind[1], (30 + w + 2) / 10, 4));
  EXPECT_EQ(watched->per_range_space[0].visible, coverage->per_range_space[0].visible);
  // Never in the area: never blind.
  const geometry::Solid elsewhere = *geometry::MakeBox({100, -5, 0}, {130, 5, 3});
  const MovingSolid away{"elsewhere", &elsewhere, &fixed};
  auto outside = ComputeCoverage({"car", &car, &path}, {}, 0, 4 * kSecond, {}, &away);
  ASSERT_TRUE(outside.ok());
  EXPECT_TRUE(outside->blind.empty() && outside->in_area.empty());
}

}  // namespace
}  // namespace qstrr::reasoner::cctv
