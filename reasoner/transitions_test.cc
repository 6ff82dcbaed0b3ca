// Event instants against hand-computed ones: a box car driving past a down-looking camera
// frustum, coarsely and finely sampled, both ways, on rotated paths; a fly-through of a thin
// slab between two samples.
#include "reasoner/transitions.h"

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "geometry/shapes.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "reasoner/events.h"
#include "reasoner/test_ontology.h"

namespace qstrr::reasoner {
namespace {

using geometry::Pose;
using geometry::Rcc8;
using geometry::Trajectory;

constexpr Instant kSecond = 1'000'000'000;
constexpr Instant kMs = 1'000'000;

ontology::Ontology DefaultOntology() { return DefaultOntologyForTests(); }

Pose At(double x, double y, double z) {
  return Pose{Eigen::Vector3d(x, y, z), Eigen::Quaterniond::Identity()};
}

Eigen::Quaterniond AboutZ(double angle) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()));
}

// The car drives along the direction `heading` (radians from +x) through the origin at `speed`,
// from distance -20 m at t = 0 to +20 m, sampled every `dt`; reversed: from +20 to -20.
Trajectory CarPath(double heading, Instant dt, bool reversed, double speed = 10) {
  const Instant end = static_cast<Instant>(40 / speed * kSecond);
  std::vector<std::pair<Instant, Pose>> samples;
  for (Instant t = 0;; t = std::min(end, t + dt)) {
    const double s = static_cast<double>(t) / kSecond * speed;
    const double along = reversed ? 20 - s : -20 + s;
    samples.push_back({t, Pose{AboutZ(heading) * Eigen::Vector3d(along, 0, 0), AboutZ(heading)}});
    if (t == end) break;
  }
  return *Trajectory::FromSamples(std::move(samples));
}

// A camera 3 m above the floor looking straight down, 60 degree fields of view, far plane on the
// floor: its range space reaches x = +-3 tan(30 degrees) there, its widest cross-section.
geometry::Solid DownLookingFrustum(double heading) {
  const Eigen::Quaterniond down(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()));
  return *geometry::MakeFrustum(Pose{Eigen::Vector3d(0, 0, 3), AboutZ(heading) * down}, M_PI / 3,
                                M_PI / 3, 0.5, 3);
}

struct Case {
  double heading;
  Instant dt;
  bool reversed;
};

class CarPastFrustum : public ::testing::TestWithParam<Case> {};

TEST_P(CarPastFrustum, EntersWhenItsFrontReachesTheWidestCrossSection) {
  const Case c = GetParam();
  const geometry::Solid car = *geometry::MakeBox({-2, -1, 0}, {2, 1, 1.5});
  const geometry::Solid view = DownLookingFrustum(c.heading);
  const Trajectory path = CarPath(c.heading, c.dt, c.reversed);
  auto track = TrackRelation(car, path, view, Trajectory(), 0, 4 * kSecond);
  ASSERT_TRUE(track.ok()) << track.status();
  // The front (2 m ahead of the centre) meets x = -w at 20 - w - 2 m of the way: 1.6268 s.
  const double w = 3 * std::tan(M_PI / 6);
  const double enter = (20 - w - 2) / 10, leave = (20 + w + 2) / 10;
  ASSERT_EQ(track->initial, Rcc8::kDC);
  ASSERT_EQ(track->transitions.size(), 4u) << track->probes << " probes";
  const std::vector<std::pair<Rcc8, Rcc8>> expected = {{Rcc8::kDC, Rcc8::kEC},
                                                       {Rcc8::kEC, Rcc8::kPO},
                                                       {Rcc8::kPO, Rcc8::kEC},
                                                       {Rcc8::kEC, Rcc8::kDC}};
  for (std::size_t i = 0; i < 4; ++i) {
    const Transition& t = track->transitions[i];
    EXPECT_EQ(std::make_pair(t.from, t.to), expected[i]) << i;
    const double truth = (i < 2 ? enter : leave) * kSecond;
    // Reported at the first probe after the change: within the 1 ms tolerance, not before.
    EXPECT_GE(t.time, truth - 1e3) << i;  // 1 us of slack for the rounding of the truth
    EXPECT_LE(t.time, truth + kMs) << i;
  }
  // Events from the ontology's patterns for a car and a camera range space.
  const ontology::Ontology o = DefaultOntology();
  PairHistory history(track->initial);
  auto events = history.Advance(track->transitions, EventPatterns(o, "Car", "CameraRangeSpace"));
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].type, "onEnter");
  EXPECT_NEAR(events[0].time, enter * kSecond, kMs);
  EXPECT_EQ(events[1].type, "onLeave");
  EXPECT_NEAR(events[1].time, leave * kSecond, kMs);
}

INSTANTIATE_TEST_SUITE_P(Sampling, CarPastFrustum,
                         ::testing::Values(Case{0, 4 * kSecond, false}, Case{0, 10 * kMs, false},
                                           Case{0, 4 * kSecond, true}, Case{0, 333 * kMs, true},
                                           Case{0.7, 4 * kSecond, false}, Case{2.1, 50 * kMs, true},
                                           Case{-1.3, 1 * kSecond, false}));

TEST(TrackRelation, AnObjectFlyingThroughAThinSlabBetweenTwoSamplesEntersAndLeaves) {
  const geometry::Solid slab = *geometry::MakeBox({5, -5, -5}, {5.1, 5, 5});
  const geometry::Solid cube = *geometry::MakeBox({-0.1, -0.1, -0.1}, {0.1, 0.1, 0.1});
  // 10 m/s, samples 1 s apart: at 0 s it is at x = 0, at 1 s at x = 10, past the slab.
  const Trajectory path = *Trajectory::FromSamples({{0, At(0, 0, 0)}, {kSecond, At(10, 0, 0)}});
  auto track = TrackRelation(cube, path, slab, Trajectory(), 0, kSecond);
  ASSERT_TRUE(track.ok()) << track.status();
  ASSERT_EQ(track->transitions.size(), 4u);
  // The front reaches x = 5 at 0.49 s; the back leaves x = 5.1 at 0.52 s.
  EXPECT_NEAR(track->transitions[0].time, 0.49 * kSecond, kMs);
  EXPECT_EQ(track->transitions[1].to, Rcc8::kPO);
  EXPECT_NEAR(track->transitions[3].time, 0.52 * kSecond, kMs);
  PairHistory history(track->initial);
  auto events =
      history.Advance(track->transitions, EventPatterns(DefaultOntology(), "Box", "EmptySpace"));
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].type, "onEnter");
  EXPECT_EQ(events[1].type, "onLeave");
}

TEST(TrackRelation, StartingAndStoppingInside) {
  const geometry::Solid room = *geometry::MakeBox({0, 0, 0}, {10, 10, 3});
  const geometry::Solid cube = *geometry::MakeBox({-0.5, -0.5, 0.5}, {0.5, 0.5, 1.5});
  // From outside (x = -2) to the middle (x = 5) and back out through the other wall (x = 12).
  const Trajectory path = *Trajectory::FromSamples(
      {{0, At(-2, 5, 0)}, {7 * kSecond, At(5, 5, 0)}, {14 * kSecond, At(12, 5, 0)}});
  auto track = TrackRelation(cube, path, room, Trajectory(), 0, 14 * kSecond);
  ASSERT_TRUE(track.ok()) << track.status();
  std::vector<Rcc8> states = {track->initial};
  for (const Transition& t : track->transitions) states.push_back(t.to);
  EXPECT_THAT(states,
              ::testing::ElementsAre(Rcc8::kDC, Rcc8::kEC, Rcc8::kPO, Rcc8::kTPP, Rcc8::kNTPP,
                                     Rcc8::kTPP, Rcc8::kPO, Rcc8::kEC, Rcc8::kDC));
  // Wholly inside (NTPP) once the back passes x = 0: x_centre = 0.5 at 2.5 s.
  EXPECT_NEAR(track->transitions[3].time, 2.5 * kSecond, kMs);
  PairHistory history(track->initial);
  auto events =
      history.Advance(track->transitions, EventPatterns(DefaultOntology(), "Box", "Room"));
  std::vector<std::string> types;
  for (const auto& e : events) types.push_back(e.type);
  EXPECT_THAT(types, ::testing::ElementsAre("onEnter", "onStartInside", "onStopInside", "onLeave"));
}

TEST(TrackRelation, StaticPairsAreProbedOnce) {
  const geometry::Solid a = *geometry::MakeBox({0, 0, 0}, {1, 1, 1});
  const geometry::Solid b = *geometry::MakeBox({1, 0, 0}, {2, 1, 1});
  auto track = TrackRelation(a, Trajectory(), b, Trajectory(), 0, 100 * kSecond);
  ASSERT_TRUE(track.ok());
  EXPECT_EQ(track->initial, Rcc8::kEC);
  EXPECT_TRUE(track->transitions.empty());
  EXPECT_LE(track->probes, 2);
}

// A camera carried along x at 1 m/s, 3 m up; its range space is attached to it (fixed joint,
// looking down) and enters the footprint of a crate when its leading edge reaches the crate.
TEST(TrackRelation, AnAttachedRangeSpaceMovesWithItsCamera) {
  const Trajectory camera =
      *Trajectory::FromSamples({{0, At(-10, 0, 3)}, {20 * kSecond, At(10, 0, 3)}});
  const Eigen::Quaterniond down(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()));
  const Trajectory view =
      *Trajectory::Attached(&camera, Pose{Eigen::Vector3d::Zero(), down}, geometry::Joint{});
  const geometry::Solid frustum =
      *geometry::MakeFrustum(Pose::Identity(), M_PI / 3, M_PI / 3, 0.5, 3);
  const geometry::Solid crate = *geometry::MakeBox({-0.5, -0.5, 0}, {0.5, 0.5, 1});
  auto track = TrackRelation(crate, Trajectory(), frustum, view, 0, 20 * kSecond);
  ASSERT_TRUE(track.ok()) << track.status();
  ASSERT_GE(track->transitions.size(), 2u);
  // The far plane's leading edge x_c + w meets the crate's face x = -0.5.
  const double w = 3 * std::tan(M_PI / 6);
  EXPECT_EQ(track->transitions[0].to, Rcc8::kEC);
  EXPECT_NEAR(track->transitions[0].time, (10 - 0.5 - w) * kSecond, kMs);
  EXPECT_EQ(track->transitions.back().to, Rcc8::kDC);
  EXPECT_NEAR(track->transitions.back().time, (10 + 0.5 + w) * kSecond, kMs);
}

// A 1 m door leaf hinged at the origin swings from 0 to 90 degrees in 2 s and hits a box in its
// operational space when the leaf reaches the box's corner nearest in angle, (0.8, 0.5).
TEST(TrackRelation, AHingedDoorSweepsItsOperationalSpace) {
  const geometry::Solid leaf = *geometry::MakeBox({0, -0.05, 0}, {1, 0, 2});
  const geometry::Solid box = *geometry::MakeBox({0.6, 0.5, 0}, {0.8, 0.7, 1});
  const Trajectory wall;  // the door's parent, at rest
  geometry::Joint hinge{
      geometry::Joint::Kind::kHinge, Eigen::Vector3d::UnitZ(), {{0, 0.0}, {2 * kSecond, M_PI / 2}}};
  const Trajectory door = *Trajectory::Attached(&wall, Pose::Identity(), hinge);
  auto track = TrackRelation(leaf, door, box, Trajectory(), 0, 2 * kSecond);
  ASSERT_TRUE(track.ok()) << track.status();
  ASSERT_FALSE(track->transitions.empty());
  const double contact = std::atan2(0.5, 0.8) / (M_PI / 2) * 2;
  EXPECT_EQ(track->transitions[0].from, Rcc8::kDC);
  EXPECT_EQ(track->transitions[0].to, Rcc8::kEC);
  EXPECT_NEAR(track->transitions[0].time, contact * kSecond, kMs);
  EXPECT_FALSE(Trajectory::Attached(&wall, Pose::Identity(),
                                    {geometry::Joint::Kind::kHinge, Eigen::Vector3d(1, 1, 0), {}})
                   .ok());
}

}  // namespace
}  // namespace qstrr::reasoner
