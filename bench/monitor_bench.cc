// The monitor alone (reasoner/monitor.h), without gRPC or the store: pose updates per second
// with 10,000 static 1 m boxes on a 4 m grid (half of them rooms) and 100 robots at 1 m/s
// sampled at 10 Hz, each update one second of one robot. The in-run baseline is the same
// updates with no static entities (what the moving robots cost among themselves).
// BM_BuildingChanges: the same robots driving from one building to another.
//
//   build/bin/monitor_bench
#include <chrono>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "benchmark/benchmark.h"
#include "geometry/shapes.h"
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
    samples.push_back({step * kSecond / kHz,
                       geometry::Pose{Eigen::Vector3d(2 + step * 0.1 + (m % 10) * 40,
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
      late_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() -
                                                           start)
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

}  // namespace
}  // namespace qstrr::reasoner

BENCHMARK_MAIN();
