#include "reasoner/monitor.h"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "geometry/shapes.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "reasoner/test_ontology.h"

namespace qstrr::reasoner {
namespace {

using geometry::Pose;
using geometry::Rcc8;
using ::testing::ElementsAre;

constexpr Instant kSecond = 1'000'000'000;
constexpr Instant kMs = 1'000'000;

ontology::Ontology DefaultOntology() { return DefaultOntologyForTests(); }

Pose At(double x, double y = 0, double z = 0) {
  return Pose{Eigen::Vector3d(x, y, z), Eigen::Quaterniond::Identity()};
}

// "type subject object" of each event.
std::vector<std::string> Names(const std::vector<MonitorEvent>& events) {
  std::vector<std::string> out;
  for (const auto& e : events) out.push_back(e.type + " " + e.subject + " " + e.object);
  return out;
}

class MonitorTest : public ::testing::Test {
 protected:
  MonitorTest() : ontology_(DefaultOntology()), monitor_(&ontology_, {}) {
    // A 20 m garage; a car of 4 x 2 x 1.5 m drives in from x = -10 at 5 m/s.
    EXPECT_TRUE(
        monitor_.AddEntity("garage", "Garage", *geometry::MakeBox({0, 0, 0}, {20, 10, 3})).ok());
    EXPECT_TRUE(
        monitor_.AddEntity("car", "Car", *geometry::MakeBox({-2, -1, 0}, {2, 1, 1.5})).ok());
  }

  // Samples of the car every `dt` from `t0` to `t1` along x = -10 + 5 t.
  static std::vector<std::pair<Instant, Pose>> Drive(Instant t0, Instant t1, Instant dt) {
    std::vector<std::pair<Instant, Pose>> out;
    for (Instant t = t0; t <= t1; t += dt) {
      out.push_back({t, At(-10 + 5.0 * t / kSecond, 5, 0.1)});
    }
    return out;
  }

  ontology::Ontology ontology_;
  Monitor monitor_;
};

TEST_F(MonitorTest, ACarDrivingIntoTheGarage) {
  auto update = monitor_.AppendSamples("car", Drive(0, 4 * kSecond, 2 * kSecond));
  ASSERT_TRUE(update.ok()) << update.status();
  // Front at x = 0 when -10 + 5t + 2 = 0: 1.6 s; wholly inside when the back passes 0: 2.4 s.
  EXPECT_THAT(Names(update->events), ElementsAre("onEnter car garage", "onStartInside car garage"));
  EXPECT_NEAR(update->events[0].time, 1.6 * kSecond, kMs);
  EXPECT_NEAR(update->events[1].time, 2.4 * kSecond, kMs);
  auto now = monitor_.Current("garage", "car");
  ASSERT_TRUE(now.has_value());
  EXPECT_EQ(now->first, Rcc8::kNTPPi);
  EXPECT_EQ(now->second, 4 * kSecond);
  // The relation changes, oldest first, the subject the smaller id.
  std::vector<Rcc8> states;
  for (const auto& c : update->changes) {
    EXPECT_EQ(c.subject, "car");
    states.push_back(c.relation);
  }
  EXPECT_THAT(states, ElementsAre(Rcc8::kEC, Rcc8::kPO, Rcc8::kTPP, Rcc8::kNTPP));
}

TEST(MonitorScopeTest, EntitiesOfDifferentBuildingsAreNeverPaired) {
  // Two buildings that use the same local coordinates: a garage in each, a car in the first.
  ontology::Ontology ontology = DefaultOntology();
  Monitor monitor(&ontology, {});
  auto box = [](double x0, double x1) { return *geometry::MakeBox({x0, 0, 0}, {x1, 10, 3}); };
  ASSERT_TRUE(monitor.AddEntity("garage-a", "Garage", box(0, 20), Pose::Identity(),
                                std::numeric_limits<Instant>::min(), "site-a")
                  .ok());
  ASSERT_TRUE(monitor.AddEntity("garage-b", "Garage", box(0, 20), Pose::Identity(),
                                std::numeric_limits<Instant>::min(), "site-b")
                  .ok());
  ASSERT_TRUE(monitor.AddEntity("car", "Car", *geometry::MakeBox({-2, -1, 0}, {2, 1, 1.5}),
                                Pose::Identity(), std::numeric_limits<Instant>::min(), "site-a")
                  .ok());
  // A second car in the other building, driving the same path at the same time.
  ASSERT_TRUE(monitor.AddEntity("van", "Car", *geometry::MakeBox({-2, -1, 0}, {2, 1, 1.5}),
                                Pose::Identity(), std::numeric_limits<Instant>::min(), "site-b")
                  .ok());
  std::vector<std::pair<Instant, Pose>> path;
  for (Instant t = 0; t <= 4 * kSecond; t += kSecond / 10) {
    path.push_back({t, At(-10 + 5.0 * t / kSecond, 5, 0.1)});
  }
  auto a = monitor.AppendSamples("car", path);
  auto b = monitor.AppendSamples("van", path);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_THAT(Names(a->events), ElementsAre("onEnter car garage-a", "onStartInside car garage-a"));
  EXPECT_THAT(Names(b->events), ElementsAre("onEnter van garage-b", "onStartInside van garage-b"));
  EXPECT_FALSE(monitor.Current("car", "garage-b").has_value());
  EXPECT_FALSE(monitor.Current("car", "van").has_value());  // the same place, not the same world
  // An object that arrives in one building relates only to that building's entities.
  ASSERT_TRUE(monitor.AddEntity("bag", "Box", *geometry::MakeBox({5, 5, 0}, {5.5, 5.5, 0.5}),
                                Pose::Identity(), std::numeric_limits<Instant>::min(), "site-b")
                  .ok());
  auto arrived = monitor.Arrive("bag", 5 * kSecond);
  ASSERT_TRUE(arrived.ok()) << arrived.status();
  ASSERT_EQ(arrived->relations.size(), 1u);
  EXPECT_EQ(arrived->relations[0].first, "garage-b");
}

// Two garages at the same local coordinates, one in each building; a car in the first.
class MonitorScopeChangeTest : public ::testing::Test {
 protected:
  MonitorScopeChangeTest() : ontology_(DefaultOntology()), monitor_(&ontology_, {}) {
    auto garage = [] { return *geometry::MakeBox({0, 0, 0}, {20, 10, 3}); };
    EXPECT_TRUE(monitor_.AddEntity("garage-a", "Garage", garage(), Pose::Identity(), kEver, "a").ok());
    EXPECT_TRUE(monitor_.AddEntity("garage-b", "Garage", garage(), Pose::Identity(), kEver, "b").ok());
    EXPECT_TRUE(monitor_.AddEntity("car", "Car", *geometry::MakeBox({-2, -1, 0}, {2, 1, 1.5}),
                                   Pose::Identity(), kEver, "a")
                    .ok());
  }
  // The car drives in from x = -10 at 5 m/s and parks at x = 10 (from 4 s on).
  static std::vector<std::pair<Instant, Pose>> Drive(Instant t0, Instant t1) {
    std::vector<std::pair<Instant, Pose>> out;
    for (Instant t = t0; t <= t1; t += kSecond / 2) {
      out.push_back({t, At(std::min(-10 + 5.0 * t / kSecond, 10.0), 5, 0.1)});
    }
    return out;
  }
  static constexpr Instant kEver = std::numeric_limits<Instant>::min();
  ontology::Ontology ontology_;
  Monitor monitor_;
};

TEST_F(MonitorScopeChangeTest, ACarThatChangesBuildingLeavesOneGarageAndEntersTheOther) {
  ASSERT_TRUE(monitor_.AppendSamples("car", Drive(0, 4 * kSecond)).ok());
  ASSERT_EQ(monitor_.Current("car", "garage-a")->first, Rcc8::kNTPP);
  // From 5 s on the car is in building b (its poses in b's frame): a change ahead of its pairs.
  auto set = monitor_.SetScopes("car", {{0, "a"}, {5 * kSecond, "b"}});
  ASSERT_TRUE(set.ok()) << set.status();
  EXPECT_TRUE(set->events.empty());
  EXPECT_EQ(monitor_.ScopeOf("car"), "b");
  EXPECT_EQ(monitor_.ScopeOf("car", 5 * kSecond - 1), "a");
  auto update = monitor_.AppendSamples("car", Drive(5 * kSecond, 6 * kSecond));
  ASSERT_TRUE(update.ok()) << update.status();
  // At 5 s it leaves garage a (through the states skipped) and enters garage b, at once.
  std::vector<std::string> names = Names(update->events);
  EXPECT_THAT(names, ::testing::Contains("onLeave car garage-a"));
  EXPECT_THAT(names, ::testing::Contains("onEnter car garage-b"));
  for (const MonitorEvent& e : update->events) EXPECT_EQ(e.time, 5 * kSecond) << e.type;
  EXPECT_EQ(monitor_.Current("car", "garage-a")->first, Rcc8::kDC);
  EXPECT_EQ(monitor_.Current("car", "garage-b")->first, Rcc8::kNTPP);
  EXPECT_EQ(monitor_.PairScope("car", "garage-a", 5 * kSecond), "a");
  EXPECT_EQ(monitor_.PairScope("car", "garage-b", 5 * kSecond), "b");
  EXPECT_EQ(monitor_.PairScope("car", "garage-a", 6 * kSecond), std::nullopt);
  // Later samples in b relate to b only.
  auto later = monitor_.AppendSamples("car", Drive(6 * kSecond + kSecond / 2, 7 * kSecond));
  ASSERT_TRUE(later.ok());
  EXPECT_TRUE(later->events.empty());
  EXPECT_EQ(monitor_.Current("car", "garage-a")->first, Rcc8::kDC);
}

TEST_F(MonitorScopeChangeTest, ALateChangeTakesThePairsBackAndGivesTheSameFacts) {
  // The change told after the car's pairs were followed past it: they go back to 5 s.
  ASSERT_TRUE(monitor_.AppendSamples("car", Drive(0, 4 * kSecond)).ok());
  ASSERT_TRUE(monitor_.AppendSamples("car", Drive(5 * kSecond, 8 * kSecond)).ok());
  auto set = monitor_.SetScopes("car", {{0, "a"}, {5 * kSecond, "b"}});
  ASSERT_TRUE(set.ok()) << set.status();
  EXPECT_TRUE(set->went_back);
  ASSERT_EQ(set->rewound.size(), 1u);
  EXPECT_EQ(set->rewound[0].object, "garage-a");
  EXPECT_EQ(set->rewound[0].after, 5 * kSecond - 1);  // what was derived at 5 s too
  EXPECT_THAT(Names(set->events), ::testing::Contains("onLeave car garage-a"));
  EXPECT_THAT(Names(set->events), ::testing::Contains("onEnter car garage-b"));
  for (const MonitorEvent& e : set->events) EXPECT_EQ(e.time, 5 * kSecond) << e.type;
  EXPECT_EQ(monitor_.Current("car", "garage-b")->first, Rcc8::kNTPP);
  EXPECT_EQ(monitor_.Current("car", "garage-b")->second, 8 * kSecond);
  // The same scopes again change nothing; back to one building undoes it.
  auto same = monitor_.SetScopes("car", {{0, "a"}, {5 * kSecond, "b"}});
  ASSERT_TRUE(same.ok());
  EXPECT_TRUE(same->changes.empty() && same->rewound.empty());
  auto undone = monitor_.SetScopes("car", {{0, "a"}});
  ASSERT_TRUE(undone.ok()) << undone.status();
  EXPECT_EQ(monitor_.Current("car", "garage-a")->first, Rcc8::kNTPP);
  EXPECT_EQ(monitor_.Current("car", "garage-a")->second, 8 * kSecond);
  EXPECT_FALSE(monitor_.Current("car", "garage-b").has_value());  // never related after all
}

TEST_F(MonitorScopeChangeTest, ThereAndBackAgain) {
  ASSERT_TRUE(
      monitor_.SetScopes("car", {{0, "a"}, {5 * kSecond, "b"}, {7 * kSecond, "a"}}).ok());
  auto update = monitor_.AppendSamples("car", Drive(0, 9 * kSecond));
  ASSERT_TRUE(update.ok()) << update.status();
  EXPECT_THAT(Names(update->events),
              ElementsAre("onEnter car garage-a", "onStartInside car garage-a",
                          "onStopInside car garage-a", "onLeave car garage-a",  // at 5 s
                          "onEnter car garage-b", "onStartInside car garage-b",
                          "onEnter car garage-a", "onStartInside car garage-a",  // at 7 s
                          "onStopInside car garage-b", "onLeave car garage-b"));
  for (std::size_t i = 2; i < update->events.size(); ++i) {
    EXPECT_EQ(update->events[i].time, i < 6 ? 5 * kSecond : 7 * kSecond) << i;
  }
  EXPECT_EQ(monitor_.Current("car", "garage-a")->first, Rcc8::kNTPP);
  EXPECT_EQ(monitor_.Current("car", "garage-b")->first, Rcc8::kDC);
}

TEST_F(MonitorScopeChangeTest, AnEntityAtRestChangesBuilding) {
  ASSERT_TRUE(monitor_.AddEntity("bag", "Box", *geometry::MakeBox({5, 5, 0.1}, {5.5, 5.5, 0.6}),
                                 Pose::Identity(), kEver, "a")
                  .ok());
  ASSERT_TRUE(monitor_.Arrive("bag", kSecond).ok());
  ASSERT_EQ(monitor_.Current("bag", "garage-a")->first, Rcc8::kNTPP);
  auto set = monitor_.SetScopes("bag", {{0, "a"}, {2 * kSecond, "b"}});
  ASSERT_TRUE(set.ok()) << set.status();
  EXPECT_EQ(monitor_.Current("bag", "garage-a")->first, Rcc8::kDC);
  EXPECT_EQ(monitor_.Current("bag", "garage-b")->first, Rcc8::kNTPP);
  for (const RelationChange& c : set->changes) EXPECT_EQ(c.time, 2 * kSecond);
}

TEST_F(MonitorScopeChangeTest, BadScopesChangeNothing) {
  EXPECT_EQ(monitor_.SetScopes("truck", {{0, "a"}}).status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(monitor_.SetScopes("car", {}).status().code(), absl::StatusCode::kInvalidArgument);
  auto s = monitor_.SetScopes("car", {{0, "a"}, {5 * kSecond, "b"}, {5 * kSecond, "a"}});
  EXPECT_EQ(s.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(s.status().message()), ::testing::HasSubstr("scopes[2]"));
  EXPECT_EQ(monitor_.ScopeOf("car", 6 * kSecond), "a");
}

TEST_F(MonitorTest, ACheckpointNamesOnlyWhatMovedOrWasFollowed) {
  // A shed far from the car's lane: never in a pair, so as it was added.
  ASSERT_TRUE(
      monitor_.AddEntity("shed", "Room", *geometry::MakeBox({0, 100, 0}, {5, 105, 3})).ok());
  ASSERT_TRUE(monitor_.AppendSamples("car", Drive(0, 4 * kSecond, kSecond / 10)).ok());
  std::vector<std::string> ids;
  for (const auto& e : monitor_.Checkpoint().entities) ids.push_back(e.id);
  EXPECT_THAT(ids, ElementsAre("car", "garage"));  // the car sampled, the garage in its pair
  // Restored from it, a monitor derives what this one does from here on.
  Monitor restored(&ontology_, {});
  ASSERT_TRUE(
      restored.AddEntity("garage", "Garage", *geometry::MakeBox({0, 0, 0}, {20, 10, 3})).ok());
  ASSERT_TRUE(
      restored.AddEntity("car", "Car", *geometry::MakeBox({-2, -1, 0}, {2, 1, 1.5})).ok());
  ASSERT_TRUE(
      restored.AddEntity("shed", "Room", *geometry::MakeBox({0, 100, 0}, {5, 105, 3})).ok());
  ASSERT_TRUE(restored.LoadMotion("car", Drive(0, 4 * kSecond, kSecond / 10)).ok());
  restored.Restore(monitor_.Checkpoint());
  const auto on = Drive(4 * kSecond + kSecond / 10, 8 * kSecond, kSecond / 10);
  auto a = monitor_.AppendSamples("car", on);
  auto b = restored.AppendSamples("car", on);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_THAT(Names(a->events), ElementsAre("onStopInside car garage", "onLeave car garage"));
  EXPECT_EQ(Names(a->events), Names(b->events));
}

TEST_F(MonitorTest, UpdatesInPiecesGiveTheSameEventsAsOne) {
  std::vector<MonitorEvent> all;
  for (Instant t = 0; t < 4 * kSecond; t += 2 * kSecond) {
    auto update = monitor_.AppendSamples(
        "car", Drive(t == 0 ? 0 : t + kSecond / 2, t + 2 * kSecond, kSecond / 2));
    ASSERT_TRUE(update.ok()) << update.status();
    all.insert(all.end(), update->events.begin(), update->events.end());
  }
  ASSERT_THAT(Names(all), ElementsAre("onEnter car garage", "onStartInside car garage"));
  EXPECT_NEAR(all[0].time, 1.6 * kSecond, kMs);
  EXPECT_NEAR(all[1].time, 2.4 * kSecond, kMs);
}

TEST_F(MonitorTest, APairWaitsForTheSlowerOfTwoMovingEntities) {
  // A person walks along the car's lane towards it; the person's samples lag behind.
  ASSERT_TRUE(
      monitor_.AddEntity("walker", "Person", *geometry::MakeBox({-0.3, -0.3, 0}, {0.3, 0.3, 1.8}))
          .ok());
  ASSERT_TRUE(monitor_.AppendSamples("walker", {{0, At(-2, 5)}}).ok());
  auto car = monitor_.AppendSamples("car", Drive(0, 4 * kSecond, kSecond));
  ASSERT_TRUE(car.ok());
  // The walker's newest sample is at 0: the pair waits for it (followed up to 0, nothing yet).
  EXPECT_FALSE(monitor_.Current("car", "walker").has_value());
  auto walker = monitor_.AppendSamples("walker", {{4 * kSecond, At(-2, 5)}});
  ASSERT_TRUE(walker.ok());
  // Standing at x = -2 (spanning -2.3..-1.7) the car (front at -10 + 5t + 2) touches at 1.06 s.
  std::vector<std::string> names = Names(walker->events);
  EXPECT_TRUE(names.empty()) << "a person is not a space: no onEnter for the pair";
  ASSERT_FALSE(walker->changes.empty());
  EXPECT_EQ(walker->changes[0].relation, Rcc8::kEC);
  EXPECT_NEAR(walker->changes[0].time, (10 - 2 - 2.3) / 5 * kSecond, kMs);
  EXPECT_EQ(monitor_.Current("car", "walker")->second, 4 * kSecond);
}

TEST_F(MonitorTest, AnAttachedRangeSpaceMovesWithItsRobot) {
  ASSERT_TRUE(
      monitor_.AddEntity("robot", "Robot", *geometry::MakeBox({-0.3, -0.3, 0}, {0.3, 0.3, 1}))
          .ok());
  const Eigen::Quaterniond down(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()));
  ASSERT_TRUE(monitor_
                  .AddEntity("robot-view", "CameraRangeSpace",
                             *geometry::MakeFrustum(Pose::Identity(), M_PI / 3, M_PI / 3, 0.2, 1.0))
                  .ok());
  ASSERT_TRUE(
      monitor_
          .Attach("robot-view", "robot", Pose{Eigen::Vector3d(0, 0, 1.0), down}, geometry::Joint{})
          .ok());
  ASSERT_TRUE(
      monitor_.AddEntity("bag", "Backpack", *geometry::MakeBox({29.8, 29.8, 0}, {30.2, 30.2, 0.4}))
          .ok());
  // The robot drives along y = 30 from x = 25 to 35 in 10 s; its view reaches x + tan(30) at
  // the floor and meets the bag at x = 29.8 - 0.577: 4.22 s after the start.
  auto update = monitor_.AppendSamples("robot", {{0, At(25, 30)}, {10 * kSecond, At(35, 30)}});
  ASSERT_TRUE(update.ok()) << update.status();
  std::vector<MonitorEvent> bag;
  for (const auto& e : update->events) {
    if (e.subject == "bag" && e.object == "robot-view") bag.push_back(e);
  }
  // The bag fits in the view: wholly inside between entering and leaving.
  ASSERT_THAT(Names(bag), ElementsAre("onEnter bag robot-view", "onStartInside bag robot-view",
                                      "onStopInside bag robot-view", "onLeave bag robot-view"));
  EXPECT_NEAR(bag[0].time, (29.8 - std::tan(M_PI / 6) - 25) * kSecond, kMs);
  EXPECT_NEAR(bag[3].time, (30.2 + std::tan(M_PI / 6) - 25) * kSecond, kMs);
}

TEST_F(MonitorTest, AHingedDoorSwingsWithItsJointValues) {
  ASSERT_TRUE(
      monitor_.AddEntity("wall", "Wall", *geometry::MakeBox({-1, -0.2, 0}, {0, 0, 2})).ok());
  ASSERT_TRUE(
      monitor_.AddEntity("door", "Door", *geometry::MakeBox({0, -0.05, 0}, {1, 0, 2})).ok());
  ASSERT_TRUE(
      monitor_
          .AddEntity("swing", "DoorSwingSpace", *geometry::MakeBox({0.6, 0.5, 0}, {0.8, 0.7, 1}))
          .ok());
  ASSERT_TRUE(monitor_
                  .Attach("door", "wall", Pose::Identity(),
                          {geometry::Joint::Kind::kHinge, Eigen::Vector3d::UnitZ(), {{0, 0.0}}})
                  .ok());
  auto update = monitor_.AppendJointValues("door", {{2 * kSecond, M_PI / 2}});
  ASSERT_TRUE(update.ok()) << update.status();
  std::vector<RelationChange> door_swing;
  for (const auto& c : update->changes) {
    if (c.subject == "door" && c.object == "swing") door_swing.push_back(c);
  }
  ASSERT_FALSE(door_swing.empty());
  EXPECT_EQ(door_swing[0].relation, Rcc8::kEC);
  EXPECT_NEAR(door_swing[0].time, std::atan2(0.5, 0.8) / (M_PI / 2) * 2 * kSecond, kMs);
  EXPECT_THAT(Names(update->events), ::testing::Contains("onEnter door swing"));
}

TEST_F(MonitorTest, BadUpdatesChangeNothing) {
  EXPECT_EQ(monitor_.AppendSamples("nobody", {{0, At(0)}}).status().code(),
            absl::StatusCode::kNotFound);
  ASSERT_TRUE(monitor_.AppendSamples("car", {{kSecond, At(-10, 5)}}).ok());
  auto old = monitor_.AppendSamples("car", {{kSecond, At(-9, 5)}});
  EXPECT_EQ(old.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(old.status().message().find("not after"), std::string::npos);
  EXPECT_EQ(monitor_.AddEntity("car", "Car", *geometry::MakeBox({0, 0, 0}, {1, 1, 1})).code(),
            absl::StatusCode::kAlreadyExists);
  // Attachments: the car has samples; cycles are refused.
  EXPECT_EQ(monitor_.Attach("car", "garage", Pose::Identity(), {}).status().code(),
            absl::StatusCode::kFailedPrecondition);
  ASSERT_TRUE(monitor_.AddEntity("a", "Box", *geometry::MakeBox({0, 0, 0}, {1, 1, 1})).ok());
  ASSERT_TRUE(monitor_.AddEntity("b", "Box", *geometry::MakeBox({0, 0, 0}, {1, 1, 1})).ok());
  ASSERT_TRUE(monitor_.Attach("a", "b", Pose::Identity(), {}).ok());
  auto cycle = monitor_.Attach("b", "a", Pose::Identity(), {});
  EXPECT_EQ(cycle.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_NE(cycle.status().message().find("cycle"), std::string::npos);
  EXPECT_EQ(monitor_.AppendSamples("a", {{0, At(0)}}).status().code(),
            absl::StatusCode::kFailedPrecondition);
}

// A correction gives what the corrected samples would have given from the start.
TEST_F(MonitorTest, ACorrectionRecomputesWhatFollows) {
  ASSERT_TRUE(monitor_.AppendSamples("car", Drive(0, 4 * kSecond, kSecond)).ok());
  // The car stopped at x = -3 (front at -1) from 1 s on: it never entered.
  std::vector<std::pair<Instant, Pose>> stopped;
  for (Instant t = 2 * kSecond; t <= 4 * kSecond; t += kSecond) stopped.push_back({t, At(-5, 5, 0.1)});
  auto update = monitor_.Correct({{"car", stopped}});
  ASSERT_TRUE(update.ok()) << update.status();
  // The car's pair with the garage is taken back to its newest unchanged sample, at 1 s.
  ASSERT_EQ(update->rewound.size(), 1u);
  EXPECT_EQ(update->rewound[0].subject, "car");
  EXPECT_EQ(update->rewound[0].object, "garage");
  EXPECT_EQ(update->rewound[0].after, kSecond);
  EXPECT_TRUE(update->events.empty());
  EXPECT_TRUE(update->changes.empty());
  EXPECT_EQ(monitor_.Current("car", "garage")->first, Rcc8::kDC);

  // Corrected again: it went on at 1 s after all, a second later: onEnter and onStartInside
  // anew, one second late, as a fresh monitor finds them.
  std::vector<std::pair<Instant, Pose>> late;
  for (Instant t = 2 * kSecond; t <= 5 * kSecond; t += kSecond) {
    late.push_back({t, At(-10 + 5.0 * (t - kSecond) / kSecond, 5, 0.1)});
  }
  auto again = monitor_.Correct({{"car", late}});
  ASSERT_TRUE(again.ok()) << again.status();
  // The pair has nothing after 1 s to replace (the first correction took it away).
  EXPECT_TRUE(again->rewound.empty());
  ASSERT_THAT(Names(again->events), ElementsAre("onEnter car garage", "onStartInside car garage"));
  EXPECT_NEAR(again->events[0].time, 2.6 * kSecond, kMs);
  EXPECT_NEAR(again->events[1].time, 3.4 * kSecond, kMs);

  Monitor fresh(&ontology_, {});
  ASSERT_TRUE(
      fresh.AddEntity("garage", "Garage", *geometry::MakeBox({0, 0, 0}, {20, 10, 3})).ok());
  ASSERT_TRUE(fresh.AddEntity("car", "Car", *geometry::MakeBox({-2, -1, 0}, {2, 1, 1.5})).ok());
  std::vector<std::pair<Instant, Pose>> all = Drive(0, kSecond, kSecond);
  all.insert(all.end(), late.begin(), late.end());
  auto direct = fresh.AppendSamples("car", all);
  ASSERT_TRUE(direct.ok());
  ASSERT_EQ(direct->events.size(), again->events.size());
  for (std::size_t i = 0; i < direct->events.size(); ++i) {
    EXPECT_NEAR(direct->events[i].time, again->events[i].time, kMs);
  }
  EXPECT_EQ(fresh.Current("car", "garage"), monitor_.Current("car", "garage"));
}

TEST_F(MonitorTest, ACorrectionBeforeTheFirstSampleFollowsEveryPairAgain) {
  // First seen inside at 4 s; a correction adds where it was before: outside at 0 s.
  ASSERT_TRUE(monitor_.AppendSamples("car", {{4 * kSecond, At(10, 5, 0.1)}}).ok());
  ASSERT_TRUE(monitor_.AppendSamples("car", {{5 * kSecond, At(10, 5, 0.1)}}).ok());
  EXPECT_EQ(monitor_.Current("car", "garage")->first, Rcc8::kNTPP);
  auto update = monitor_.Correct({{"car", {{0, At(-10, 5, 0.1)}}}});
  ASSERT_TRUE(update.ok()) << update.status();
  ASSERT_EQ(update->rewound.size(), 1u);
  EXPECT_EQ(update->rewound[0].after, std::numeric_limits<Instant>::min());
  // From x = -10 at 0 s to 10 at 4 s: 5 m/s, the front at 0 at 1.6 s.
  ASSERT_THAT(Names(update->events), ElementsAre("onEnter car garage", "onStartInside car garage"));
  EXPECT_NEAR(update->events[0].time, 1.6 * kSecond, kMs);
  EXPECT_EQ(monitor_.Current("car", "garage")->second, 5 * kSecond);
}

TEST_F(MonitorTest, ACorrectionMovesWhatIsAttached) {
  // A camera's range space on a robot; the robot's corrected path takes it over the car parked
  // at x = 10.
  ASSERT_TRUE(monitor_.AppendSamples("car", {{0, At(10, 5, 0.1)}}).ok());
  ASSERT_TRUE(monitor_.AddEntity("robot", "Robot", *geometry::MakeBox({-0.2, -0.2, 0}, {0.2, 0.2, 1}))
                  .ok());
  ASSERT_TRUE(monitor_.AddEntity("view", "RangeSpace", *geometry::MakeBox({-1, -1, 0}, {1, 1, 3}))
                  .ok());
  ASSERT_TRUE(monitor_.Attach("view", "robot", Pose::Identity(), {}).ok());
  ASSERT_TRUE(monitor_.AppendSamples("robot", {{0, At(30, 5)}, {4 * kSecond, At(30, 5)}}).ok());
  ASSERT_TRUE(monitor_.AppendSamples("car", {{4 * kSecond, At(10, 5, 0.1)}}).ok());
  EXPECT_FALSE(monitor_.Current("car", "view").has_value()) << "too far apart to follow";
  auto update = monitor_.Correct({{"robot", {{4 * kSecond, At(10, 5)}}}});
  ASSERT_TRUE(update.ok()) << update.status();
  EXPECT_EQ(monitor_.Current("car", "view")->first, Rcc8::kPO);
  EXPECT_THAT(Names(update->events), ::testing::Contains("onEnter car view"));
}

TEST_F(MonitorTest, BadCorrectionsChangeNothing) {
  ASSERT_TRUE(monitor_.AppendSamples("car", Drive(0, 4 * kSecond, kSecond)).ok());
  EXPECT_EQ(monitor_.Correct({{"nobody", {{0, At(0)}}}}).status().code(),
            absl::StatusCode::kNotFound);
  EXPECT_EQ(monitor_.Correct({{"car", {{kSecond, At(0)}, {kSecond, At(1)}}}}).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(monitor_.Correct({{"car", {{kSecond, At(0)}}}, {"car", {{kSecond, At(0)}}}})
                .status()
                .code(),
            absl::StatusCode::kInvalidArgument);
  // The second entity is unknown: the first is not corrected either.
  EXPECT_EQ(monitor_.Correct({{"car", {{kSecond, At(-20)}}}, {"nobody", {{0, At(0)}}}})
                .status()
                .code(),
            absl::StatusCode::kNotFound);
  EXPECT_EQ(monitor_.Current("car", "garage")->first, Rcc8::kNTPP);
}

TEST_F(MonitorTest, SamplesOfSeveralEntitiesGiveTheSameWhateverTheirOrder) {
  // A truck stands at x = 0 on the car's lane from 0 s; the car's front reaches its back
  // (x = -2) when the car is at -4: 1.2 s.
  std::vector<Rcc8> seen[3];
  for (int order = 0; order < 3; ++order) {
    Monitor m(&ontology_, {});
    ASSERT_TRUE(m.AddEntity("car", "Car", *geometry::MakeBox({-2, -1, 0}, {2, 1, 1.5})).ok());
    ASSERT_TRUE(m.AddEntity("truck", "Car", *geometry::MakeBox({-2, -1, 0}, {2, 1, 1.5})).ok());
    PoseCorrections car = {{"car", Drive(0, 4 * kSecond, 2 * kSecond)}};
    PoseCorrections truck = {{"truck", {{0, At(0, 5, 0.1)}, {2 * kSecond, At(0, 5, 0.1)}}}};
    std::vector<RelationChange> changes;
    auto take = [&](const PoseCorrections& batch) {
      auto u = m.Append(batch);
      ASSERT_TRUE(u.ok()) << u.status();
      changes.insert(changes.end(), u->changes.begin(), u->changes.end());
    };
    if (order == 0) {
      take(car);
      take(truck);
    } else if (order == 1) {
      take(truck);
      take(car);
    } else {
      take({car[0], truck[0]});
    }
    ASSERT_FALSE(changes.empty()) << order;
    EXPECT_NEAR(changes[0].time, 1.2 * kSecond, kMs) << order;
    for (const auto& c : changes) seen[order].push_back(c.relation);
  }
  EXPECT_EQ(seen[0], seen[1]);
  EXPECT_EQ(seen[0], seen[2]);
}

TEST_F(MonitorTest, AnAttachmentFromAnInstantTakesTheChildsPairsBack) {
  // A view stands over the garage's door while the car drives in (0..4 s); at 2 s it is
  // attached to a robot far away: from then on it is there, so the car never overlaps it after.
  ASSERT_TRUE(monitor_.AddEntity("view", "RangeSpace", *geometry::MakeBox({-1, 4, 0}, {1, 6, 3}))
                  .ok());
  ASSERT_TRUE(monitor_.AddEntity("robot", "Robot", *geometry::MakeBox({-0.3, -0.3, 0}, {0.3, 0.3, 1}))
                  .ok());
  ASSERT_TRUE(monitor_.AppendSamples("robot", {{0, At(100)}, {4 * kSecond, At(100)}}).ok());
  ASSERT_TRUE(monitor_.AppendSamples("car", Drive(0, 4 * kSecond, kSecond)).ok());
  ASSERT_EQ(monitor_.Current("car", "view")->first, Rcc8::kDC);  // passed through it already
  // The offset keeps it where it is at 2 s: the robot at x = 100 is 100 m behind it.
  auto update = monitor_.Attach("view", "robot", At(-100), {}, 2 * kSecond, /*follow=*/true);
  ASSERT_TRUE(update.ok()) << update.status();
  ASSERT_FALSE(update->rewound.empty());
  EXPECT_EQ(update->rewound[0].after, 2 * kSecond);
  // Before 2 s the car entered it (its front at x = -1 at 1.4 s); the rest is replaced: the
  // view is at x = 0 all along (the robot does not move), so the car leaves it as before.
  std::vector<std::string> names = Names(update->events);
  EXPECT_EQ(names, (std::vector<std::string>{"onLeave car view"}));
}


// Memory stays bounded as history grows: trimmed to a window, the samples and pair log entries
// kept are those of the window, however long the car drives in and out; the events are the same
// as without trimming.
TEST_F(MonitorTest, TrimmingKeepsMemoryBoundedAndTheFactsTheSame) {
  ontology::Ontology ontology = DefaultOntology();
  Monitor untrimmed(&ontology, {});
  ASSERT_TRUE(
      untrimmed.AddEntity("garage", "Garage", *geometry::MakeBox({0, 0, 0}, {20, 10, 3})).ok());
  ASSERT_TRUE(
      untrimmed.AddEntity("car", "Car", *geometry::MakeBox({-2, -1, 0}, {2, 1, 1.5})).ok());
  // To and fro through the garage: x from -10 to 30 and back every 16 s, sampled at 10 Hz.
  auto x = [](Instant t) {
    const double phase = std::fmod(static_cast<double>(t) / kSecond, 16.0);
    return phase < 8 ? -10 + 5 * phase : 30 - 5 * (phase - 8);
  };
  std::vector<std::size_t> samples, entries;
  std::size_t events = 0, untrimmed_events = 0;
  for (int minute = 0; minute < 20; ++minute) {
    std::vector<std::pair<Instant, Pose>> batch;
    for (int k = 0; k < 600; ++k) {
      const Instant t = (minute * 600 + k) * kSecond / 10;
      batch.push_back({t, At(x(t), 5, 0.1)});
    }
    auto a = monitor_.AppendSamples("car", batch);
    auto b = untrimmed.AppendSamples("car", batch);
    ASSERT_TRUE(a.ok() && b.ok());
    events += a->events.size();
    untrimmed_events += b->events.size();
    ASSERT_EQ(Names(a->events), Names(b->events)) << "minute " << minute;
    monitor_.Trim(batch.back().first - 30 * kSecond);
    samples.push_back(monitor_.Size().samples);
    entries.push_back(monitor_.Size().log_entries);
  }
  EXPECT_EQ(events, untrimmed_events);
  EXPECT_GT(events, 200u);  // 4 events a pass, 75 passes
  // 30 s of samples at 10 Hz (and one before), and the states of the passes in 30 s.
  EXPECT_LE(samples.back(), 302u);
  EXPECT_EQ(samples.back(), samples[5]);
  EXPECT_LE(entries.back(), entries[5] + 8);
  EXPECT_EQ(untrimmed.Size().samples, 12000u);
  EXPECT_GT(untrimmed.Size().log_entries, 10 * entries.back());
}

}  // namespace
}  // namespace qstrr::reasoner
