// The visible volume of a camera among occluders (geometry/visibility.h; issue 15), and relate
// throughput against it beside the plain frustum, in the same run.
//
//   build/bin/visibility_bench
//
// A garage level: pillars (0.6 m square, 3 m high) on a 5 m grid and walls (0.2 m thick boxes)
// between some of them, 20 or 200 occluders in all; one ceiling camera 2.8 m up in the middle,
// pitched down 30 degrees, 70 x 45 degree fields of view, 15 m range. BM_VisibleVolume: the time
// to compute its visible volume. BM_RelateCar: a car's box at random places against the visible
// volume, and (range(1) = 0, the baseline) against the plain frustum.
#include <algorithm>
#include <cmath>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "benchmark/benchmark.h"
#include "geometry/relate.h"
#include "geometry/shapes.h"
#include "geometry/visibility.h"

namespace qstrr::geometry {
namespace {

struct Garage {
  std::vector<Solid> occluders;
  Solid camera_view;
  Eigen::Vector3d centre;
};

Garage MakeGarage(int occluders) {
  const Eigen::Vector3d centre(25, 25, 2.8);
  const Eigen::Quaterniond look(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(M_PI / 6, Eigen::Vector3d::UnitY()));
  Garage g{{}, *MakeFrustum(Pose{centre, look}, 70 * M_PI / 180, 45 * M_PI / 180, 0.3, 15),
           centre};
  // Pillars on a 5 m grid around the camera, then walls between neighbours, nearest first.
  std::vector<std::pair<double, Solid>> all;
  for (int i = 0; i < 13; ++i) {
    for (int j = 0; j < 13; ++j) {
      const double x = -2.5 + 5 * i, y = -2.5 + 5 * j;
      if (std::abs(x - centre.x()) < 1 && std::abs(y - centre.y()) < 1) continue;  // not at it
      all.push_back({std::hypot(x - centre.x(), y - centre.y()),
                     *MakeBox({x - 0.3, y - 0.3, 0}, {x + 0.3, y + 0.3, 3})});
      if ((i + j) % 3 == 0) {  // a wall to the next pillar east
        all.push_back({std::hypot(x + 2.5 - centre.x(), y - centre.y()),
                       *MakeBox({x + 0.3, y - 0.1, 0}, {x + 4.7, y + 0.1, 3})});
      }
    }
  }
  std::sort(all.begin(), all.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  for (int k = 0; k < occluders && k < static_cast<int>(all.size()); ++k) {
    g.occluders.push_back(all[k].second);
  }
  return g;
}

std::vector<const Solid*> Pointers(const std::vector<Solid>& v) {
  std::vector<const Solid*> out;
  for (const Solid& s : v) out.push_back(&s);
  return out;
}

void BM_VisibleVolume(benchmark::State& state) {
  const Garage g = MakeGarage(static_cast<int>(state.range(0)));
  const auto occluders = Pointers(g.occluders);
  VisibilityStats stats;
  std::size_t triangles = 0;
  for (auto _ : state) {
    stats = {};
    auto visible = VisibleVolume(g.camera_view, g.centre, occluders, &stats);
    if (!visible.ok()) {
      state.SkipWithError(std::string(visible.status().message()).c_str());
      return;
    }
    triangles = *visible ? (**visible).mesh().triangles.size() : 0;
  }
  state.counters["occluders"] = static_cast<double>(g.occluders.size());
  state.counters["near"] = stats.occluders_near;
  state.counters["shadows"] = stats.shadows;
  state.counters["triangles"] = static_cast<double>(triangles);
}
BENCHMARK(BM_VisibleVolume)->Arg(20)->Arg(200)->Unit(benchmark::kMillisecond)->Iterations(3);

// range(0): occluders; range(1): 1 the visible volume, 0 the plain frustum (the baseline).
void BM_RelateCar(benchmark::State& state) {
  const Garage g = MakeGarage(static_cast<int>(state.range(0)));
  std::optional<Solid> visible;
  if (state.range(1) == 1) {
    auto v = VisibleVolume(g.camera_view, g.centre, Pointers(g.occluders));
    if (!v.ok() || !*v) {
      state.SkipWithError("no visible volume");
      return;
    }
    visible = **v;
  }
  const Solid& view = visible ? *visible : g.camera_view;
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> u(10, 40);
  std::vector<Solid> cars;
  for (int i = 0; i < 256; ++i) {
    const double x = u(rng), y = u(rng);
    cars.push_back(*MakeBox({x - 2.25, y - 0.9, 0}, {x + 2.25, y + 0.9, 1.5}));
  }
  std::size_t i = 0, seen = 0;
  for (auto _ : state) {
    auto r = Relate(cars[i++ % cars.size()], view);
    if (r.ok() && *r != Rcc8::kDC && *r != Rcc8::kEC) ++seen;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["seen_share"] = static_cast<double>(seen) / state.iterations();
}
BENCHMARK(BM_RelateCar)->ArgsProduct({{20, 200}, {0, 1}});

}  // namespace
}  // namespace qstrr::geometry

BENCHMARK_MAIN();
