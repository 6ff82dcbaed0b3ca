// The monitor alone (reasoner/monitor.h), without gRPC or the store: pose updates per second
// with 10,000 static 1 m boxes on a 4 m grid (half of them rooms) and 100 robots at 1 m/s
// sampled at 10 Hz, each update one second of one robot. The in-run baseline is the same
// updates with no static entities (what the moving robots cost among themselves).
// BM_BuildingChanges: the same robots driving from one building to another. BM_AmongCameras:
// cars and people under 40 cameras among 300 occluders, the cameras' range spaces their whole
// frusta (the baseline) or their visible volumes (occlusion, issue 15).
//
//   build/bin/monitor_bench
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "Eigen/Geometry"
#include "absl/strings/str_cat.h"
#include "benchmark/benchmark.h"
#include "geometry/shapes.h"
#include "geometry/visibility.h"
#include "reasoner/monitor.h"
#include "reasoner/test_ontology.h"

namespace qstrr::reasoner {
namespace {

constexpr Instant kSecond = 1'000'000'000;

constexpr int kHz = 10;

// Second `sec` of robot m's drive at 1 m/s along x, sampled at kHz: robots in rows 40 m apart,
// every other one 2.1 m further along y (through the row of rooms).
std::vector<std::pair<Instant, geometry::Pose>> RobotSecond(int m, int sec) {
  std::vector<std::pair<Instant, geometry::Pose>> samples;
  for (int k = 0; k < kHz; ++k) {
    const int step = sec * kHz + k;
    samples.push_back(
        {step * kSecond / kHz, geometry::Pose{Eigen::Vector3d(2 + step * 0.1 + (m % 10) * 40,
                                                              m / 10 * 40 + (m % 2 ? 2.6 : 0.5), 0),
                                              Eigen::Quaterniond::Identity()}});
  }
  return samples;
}

void BM_MonitorUpdates(benchmark::State& state) {
  const int statics = static_cast<int>(state.range(0));
  constexpr int kMoving = 100, kSeconds = 30;
  const ontology::Ontology ontology = DefaultOntologyForTests();
  int64_t events = 0;
  for (auto _ : state) {
    state.PauseTiming();
    Monitor monitor(&ontology, {});
    for (int i = 0; i < statics; ++i) {
      const double x = (i % 100) * 4.0, y = (i / 100) * 4.0;
      if (!monitor
               .AddEntity(absl::StrCat("thing-", i), i % 2 ? "Room" : "Cabinet",
                          *geometry::MakeBox({x, y, 0}, {x + 1, y + 1, 1}))
               .ok()) {
        std::abort();
      }
    }
    for (int m = 0; m < kMoving; ++m) {
      if (!monitor
               .AddEntity(absl::StrCat("robot-", m), "Robot",
                          *geometry::MakeBox({-0.3, -0.3, 0}, {0.3, 0.3, 0.6}))
               .ok()) {
        std::abort();
      }
    }
    state.ResumeTiming();
    for (int sec = 0; sec < kSeconds; ++sec) {
      for (int m = 0; m < kMoving; ++m) {
        const auto samples = RobotSecond(m, sec);
        auto update = monitor.AppendSamples(absl::StrCat("robot-", m), samples);
        if (!update.ok()) std::abort();
        events += update->events.size();
      }
    }
  }
  state.counters["updates_per_second"] =
      benchmark::Counter(static_cast<double>(kSeconds * kMoving * kHz) * state.iterations(),
                         benchmark::Counter::kIsRate);
  state.counters["events"] = static_cast<double>(events) / state.iterations();
}
BENCHMARK(BM_MonitorUpdates)->Arg(0)->Arg(10000)->Unit(benchmark::kMillisecond)->Iterations(3);

// Robots that drive from one building to another (issue 14): two buildings with the same grid
// of static boxes at the same local coordinates (range(0) in each), 100 robots sampled at 10 Hz
// for 30 s as above, all in building a. range(1): 0 none changes building (the in-run
// baseline); 1 each moves to b at 10 s and back to a at 20 s, told as it happens (before the
// samples after the change); 2 the same changes told late, after the 30 s were followed in a
// (each SetScopes takes the robot's pairs back to 10 s and follows them again).
void BM_BuildingChanges(benchmark::State& state) {
  const int statics = static_cast<int>(state.range(0));
  const int mode = static_cast<int>(state.range(1));
  constexpr int kMoving = 100, kSeconds = 30;
  const ontology::Ontology ontology = DefaultOntologyForTests();
  const std::vector<std::pair<Instant, std::string>> there = {{0, "a"}, {10 * kSecond, "b"}};
  const std::vector<std::pair<Instant, std::string>> back = {
      {0, "a"}, {10 * kSecond, "b"}, {20 * kSecond, "a"}};
  int64_t events = 0;
  double late_ms = 0;
  for (auto _ : state) {
    state.PauseTiming();
    Monitor monitor(&ontology, {});
    for (const char* building : {"a", "b"}) {
      for (int i = 0; i < statics; ++i) {
        const double x = (i % 100) * 4.0, y = (i / 100) * 4.0;
        if (!monitor
                 .AddEntity(absl::StrCat(building, "-thing-", i), i % 2 ? "Room" : "Cabinet",
                            *geometry::MakeBox({x, y, 0}, {x + 1, y + 1, 1}),
                            geometry::Pose::Identity(), std::numeric_limits<Instant>::min(),
                            building)
                 .ok()) {
          std::abort();
        }
      }
    }
    for (int m = 0; m < kMoving; ++m) {
      if (!monitor
               .AddEntity(absl::StrCat("robot-", m), "Robot",
                          *geometry::MakeBox({-0.3, -0.3, 0}, {0.3, 0.3, 0.6}),
                          geometry::Pose::Identity(), std::numeric_limits<Instant>::min(), "a")
               .ok()) {
        std::abort();
      }
    }
    state.ResumeTiming();
    for (int sec = 0; sec < kSeconds; ++sec) {
      for (int m = 0; m < kMoving; ++m) {
        const std::string id = absl::StrCat("robot-", m);
        if (mode == 1 && (sec == 10 || sec == 20)) {
          auto set = monitor.SetScopes(id, sec == 10 ? there : back);
          if (!set.ok()) std::abort();
          events += set->events.size();
        }
        const auto samples = RobotSecond(m, sec);
        auto update = monitor.AppendSamples(id, samples);
        if (!update.ok()) std::abort();
        events += update->events.size();
      }
    }
    if (mode == 2) {
      const auto start = std::chrono::steady_clock::now();
      for (int m = 0; m < kMoving; ++m) {
        auto set = monitor.SetScopes(absl::StrCat("robot-", m), back);
        if (!set.ok()) std::abort();
        events += set->events.size();
      }
      late_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                     .count();
    }
  }
  state.counters["updates_per_second"] =
      benchmark::Counter(static_cast<double>(kSeconds * kMoving * kHz) * state.iterations(),
                         benchmark::Counter::kIsRate);
  state.counters["events"] = static_cast<double>(events) / state.iterations();
  if (mode == 2) {
    state.counters["late_change_ms"] = late_ms / state.iterations() / kMoving;  // one robot's
  }
}
BENCHMARK(BM_BuildingChanges)
    ->ArgsProduct({{1000, 5000}, {0, 1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

// A storey of 50 x 50 m in 25 rooms (as bench/floor_coverage_bench.cc): walls between the rooms
// with doorways, pillars and shelves, 300 occluders; 40 ceiling cameras 2.8 m up, pitched down
// 35 degrees, 70 x 45 degree fields of view, 12 m range; 60 people (0.5 x 0.5 x 1.8 m at
// 1.2 m/s) and 40 cars (4.5 x 1.8 x 1.5 m at 3 m/s) crossing it along x, sampled at 10 Hz,
// 20 s. range(0): 0 the cameras' whole frusta (the baseline), 1 their visible volumes.
void BM_AmongCameras(benchmark::State& state) {
  const bool occluded = state.range(0) == 1;
  constexpr int kPeople = 60, kCars = 40, kSeconds = 20;
  const ontology::Ontology ontology = DefaultOntologyForTests();
  std::vector<geometry::Solid> occluders;
  for (int k = 1; k < 5; ++k) {
    for (int j = 0; j < 5; ++j) {
      const double c = 10 * k, a = 10 * j;
      occluders.push_back(*geometry::MakeBox({c - 0.1, a, 0}, {c + 0.1, a + 4.5, 3}));
      occluders.push_back(*geometry::MakeBox({c - 0.1, a + 5.5, 0}, {c + 0.1, a + 10, 3}));
      occluders.push_back(*geometry::MakeBox({a, c - 0.1, 0}, {a + 4.5, c + 0.1, 3}));
      occluders.push_back(*geometry::MakeBox({a + 5.5, c - 0.1, 0}, {a + 10, c + 0.1, 3}));
    }
  }
  for (int i = 0; occluders.size() < 300; ++i) {
    const double x = 10 * ((i / 2) % 5) + 1 + (i * 37 % 70) / 10.0;
    const double y = 10 * ((i / 10) % 5) + 1 + (i * 53 % 70) / 10.0;
    occluders.push_back(i % 2 ? *geometry::MakeBox({x, y, 0}, {x + 1.2, y + 0.4, 2})
                              : *geometry::MakeBox({x, y, 0}, {x + 0.4, y + 0.4, 3}));
  }
  std::vector<const geometry::Solid*> blocking;
  for (const auto& o : occluders) blocking.push_back(&o);
  std::vector<geometry::Solid> views;
  double view_seconds = 0;
  int failed_views = 0;
  for (int c = 0; c < 40; ++c) {
    const int room = c % 25;
    const double x = 10 * (room % 5) + 1 + 8 * ((c / 25) % 2), y = 10 * (room / 5) + 1;
    const double yaw = std::atan2(10 * (room / 5) + 5 - y, 10 * (room % 5) + 5 - x);
    const Eigen::Vector3d centre(x, y, 2.8);
    const Eigen::Quaterniond look(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(35 * M_PI / 180, Eigen::Vector3d::UnitY()));
    geometry::Solid frustum = *geometry::MakeFrustum(geometry::Pose{centre, look}, 70 * M_PI / 180,
                                                     45 * M_PI / 180, 0.3, 12);
    if (occluded) {
      const auto begun = std::chrono::steady_clock::now();
      auto visible = geometry::VisibleVolume(frustum, centre, blocking);
      view_seconds +=
          std::chrono::duration<double>(std::chrono::steady_clock::now() - begun).count();
      if (!visible.ok() || !*visible) {
        // As the knowledge base does: a camera whose view cannot be computed keeps its frustum.
        ++failed_views;
        views.push_back(std::move(frustum));
        continue;
      }
      views.push_back(**visible);
    } else {
      views.push_back(std::move(frustum));
    }
  }
  auto mover = [](int m, int sec) {
    const bool car = m >= kPeople;
    const double speed = car ? 3.0 : 1.2;
    const double y0 = 2.5 + (m % 25) * 1.9;
    std::vector<std::pair<Instant, geometry::Pose>> samples;
    for (int k = 0; k < kHz; ++k) {
      const int step = sec * kHz + k;
      const double x = std::fmod(1 + m * 0.7 + step * speed / kHz, 48.0);
      samples.push_back({step * kSecond / kHz, geometry::Pose{Eigen::Vector3d(x, y0, 0),
                                                              Eigen::Quaterniond::Identity()}});
    }
    return samples;
  };
  int64_t events = 0;
  for (auto _ : state) {
    state.PauseTiming();
    Monitor monitor(&ontology, {});
    for (std::size_t i = 0; i < occluders.size(); ++i) {
      if (!monitor
               .AddEntity(absl::StrCat("occluder-", i), i < 100 ? "Wall" : "Pillar", occluders[i])
               .ok()) {
        std::abort();
      }
    }
    for (std::size_t c = 0; c < views.size(); ++c) {
      if (!monitor.AddEntity(absl::StrCat("view-", c), "CameraRangeSpace", views[c]).ok()) {
        std::abort();
      }
    }
    for (int m = 0; m < kPeople + kCars; ++m) {
      auto shape = m >= kPeople ? geometry::MakeBox({-2.25, -0.9, 0}, {2.25, 0.9, 1.5})
                                : geometry::MakeBox({-0.25, -0.25, 0}, {0.25, 0.25, 1.8});
      if (!monitor.AddEntity(absl::StrCat("mover-", m), m >= kPeople ? "Car" : "Person", *shape)
               .ok()) {
        std::abort();
      }
    }
    state.ResumeTiming();
    for (int sec = 0; sec < kSeconds; ++sec) {
      for (int m = 0; m < kPeople + kCars; ++m) {
        auto update = monitor.AppendSamples(absl::StrCat("mover-", m), mover(m, sec));
        if (!update.ok()) std::abort();
        events += update->events.size();
      }
    }
  }
  state.counters["samples_per_second"] = benchmark::Counter(
      static_cast<double>(kSeconds * (kPeople + kCars) * kHz) * state.iterations(),
      benchmark::Counter::kIsRate);
  state.counters["events"] = static_cast<double>(events) / state.iterations();
  state.counters["views_s"] = view_seconds;
  state.counters["failed_views"] = failed_views;
}
BENCHMARK(BM_AmongCameras)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace
}  // namespace qstrr::reasoner

BENCHMARK_MAIN();
