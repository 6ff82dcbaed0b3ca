// Floor coverage (EventService.GetFloorCoverage; issue 15) through qstrrd in process on a
// loopback port, as the design tools ask it: a storey of 50 x 50 m in 25 rooms of 10 x 10 m,
// walls between them (0.2 m thick, a 1 m doorway in each), pillars and shelves, and ceiling
// cameras 2.8 m up, pitched down 35 degrees, 70 x 45 degree fields of view, 12 m range,
// 1920 x 1080 pixels; the floor at 1.0 m.
//
//   build/bin/floor_coverage_bench
//
// BM_FloorCoverage/CAMERAS/OCCLUDERS/OCCLUSION: one call; OCCLUSION 0 is the baseline (the
// cameras' whole frusta, the same overlay, in the same run); the target is under 2 s for 40
// cameras and 300 occluders. BM_FloorCoverageAtLevel: the same at recognition.
#include <cmath>
#include <random>
#include <string>

#include "bench/bench_util.h"
#include "benchmark/benchmark.h"

namespace qstrr::bench {
namespace {

constexpr int64_t kT = 1'700'000'000'000'000'000;

struct Storey {
  std::filesystem::path dir;
  InProcess server;
  int occluders = 0;
};

// The storey with `cameras` cameras and (about) `occluders` opaque entities: the walls first
// (60 pieces), then pillars on a 5 m grid and shelves in the rooms, as many as asked.
Storey MakeStorey(int cameras, int occluders) {
  Storey s;
  s.dir = FreshDir("floor_" + std::to_string(cameras) + "_" + std::to_string(occluders));
  auto started = StartServer(s.dir, /*monitor=*/false);
  if (!started.ok()) std::abort();
  s.server = *std::move(started);
  qstrr::v1::CreateEntitiesRequest req;
  SetTime(kT, req.mutable_valid_time());
  auto box = [&](const std::string& id, const char* concept_name, double x0, double y0, double z0,
                 double x1, double y1, double z1) {
    AddBox(&req, id, concept_name, {x0, y0, z0}, {x1, y1, z1});
  };
  box("storey", "Storey", 0, 0, 0, 50, 50, 3);
  for (int i = 0; i < 25; ++i) {
    const double x = 10 * (i % 5), y = 10 * (i / 5);
    box("room-" + std::to_string(i), "Room", x, y, 0, x + 10, y + 10, 3);
  }
  int n = 0;
  // Walls on the rooms' inner borders, each 10 m side in two pieces around a 1 m doorway.
  for (int k = 1; k < 5 && n < occluders; ++k) {
    for (int j = 0; j < 5 && n < occluders; ++j) {
      const double c = 10 * k, a = 10 * j;
      box("wall-x-" + std::to_string(n), "Wall", c - 0.1, a, 0, c + 0.1, a + 4.5, 3);
      box("wall-x-" + std::to_string(n + 1), "Wall", c - 0.1, a + 5.5, 0, c + 0.1, a + 10, 3);
      box("wall-y-" + std::to_string(n + 2), "Wall", a, c - 0.1, 0, a + 4.5, c + 0.1, 3);
      box("wall-y-" + std::to_string(n + 3), "Wall", a + 5.5, c - 0.1, 0, a + 10, c + 0.1, 3);
      n += 4;
    }
  }
  std::mt19937 rng(15);
  std::uniform_real_distribution<double> in_room(1.0, 8.0);
  for (int i = 0; n < occluders; ++i, ++n) {
    if (i % 2 == 0) {  // a pillar in a room's middle area
      const double x = 10 * ((i / 2) % 5) + in_room(rng), y = 10 * ((i / 10) % 5) + in_room(rng);
      box("pillar-" + std::to_string(i), "Pillar", x, y, 0, x + 0.4, y + 0.4, 3);
    } else {  // a shelf 2 m high, 1.2 x 0.4 m
      const double x = 10 * ((i / 2) % 5) + in_room(rng), y = 10 * ((i / 10) % 5) + in_room(rng);
      box("shelf-" + std::to_string(i), "Shelf", x, y, 0, x + 1.2, y + 0.4, 2);
    }
  }
  s.occluders = n;
  std::uniform_real_distribution<double> yaw(-M_PI, M_PI);
  for (int c = 0; c < cameras; ++c) {
    // Spread over the rooms, in a corner-ish place of each.
    const int room = c % 25;
    const double x = 10 * (room % 5) + 1 + 8 * ((c / 25) % 2),
                 y = 10 * (room / 5) + 1 + 8 * ((c / 50) % 2);
    const double a =
        std::atan2(10 * (room / 5) + 5 - y, 10 * (room % 5) + 5 - x) + 0.2 * yaw(rng) / M_PI;
    const double p = 35 * M_PI / 180;
    qstrr::v1::Entity* e = req.add_entities();
    e->set_id("cam-" + std::to_string(c));
    e->set_concept_name("CameraRangeSpace");
    auto* f = e->mutable_shape()->mutable_frustum();
    f->mutable_apex()->mutable_position()->set_x(x);
    f->mutable_apex()->mutable_position()->set_y(y);
    f->mutable_apex()->mutable_position()->set_z(2.8);
    auto* q = f->mutable_apex()->mutable_orientation();
    q->set_w(std::cos(a / 2) * std::cos(p / 2));
    q->set_x(-std::sin(a / 2) * std::sin(p / 2));
    q->set_y(std::cos(a / 2) * std::sin(p / 2));
    q->set_z(std::sin(a / 2) * std::cos(p / 2));
    f->set_horizontal_fov(70 * M_PI / 180);
    f->set_vertical_fov(45 * M_PI / 180);
    f->set_near(0.3);
    f->set_far(12);
    f->set_horizontal_pixels(1920);
    f->set_vertical_pixels(1080);
  }
  auto stub = qstrr::v1::EntityService::NewStub(s.server.channel);
  grpc::ClientContext ctx;
  qstrr::v1::CreateEntitiesResponse out;
  if (!stub->CreateEntities(&ctx, req, &out).ok()) std::abort();
  return s;
}

void Run(benchmark::State& state, qstrr::v1::DoriLevel level) {
  Storey s = MakeStorey(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  auto stub = qstrr::v1::EventService::NewStub(s.server.channel);
  qstrr::v1::GetFloorCoverageRequest req;
  req.set_region_id("storey");
  req.set_level(level);
  req.set_ignore_occlusion(state.range(2) == 0);
  SetTime(kT + 1, req.mutable_valid_time());
  qstrr::v1::GetFloorCoverageResponse out;
  for (auto _ : state) {
    grpc::ClientContext ctx;
    out.Clear();
    grpc::Status st = stub->GetFloorCoverage(&ctx, req, &out);
    if (!st.ok()) {
      state.SkipWithError(st.error_message().c_str());
      break;
    }
  }
  state.counters["occluders"] = s.occluders;
  state.counters["seen_pct"] = 100 * out.seen_area() / std::max(1e-9, out.floor_area());
  state.counters["redundant_m2"] = out.redundant_area();
  state.counters["response_kB"] = out.ByteSizeLong() / 1024.0;
  s.server.Stop(s.dir);
}

void BM_FloorCoverage(benchmark::State& state) { Run(state, qstrr::v1::DORI_LEVEL_UNSPECIFIED); }
void BM_FloorCoverageAtLevel(benchmark::State& state) { Run(state, qstrr::v1::DORI_RECOGNITION); }

BENCHMARK(BM_FloorCoverage)
    ->ArgsProduct({{10}, {75}, {0, 1}})
    ->ArgsProduct({{20}, {150}, {0, 1}})
    ->ArgsProduct({{40}, {300}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_FloorCoverageAtLevel)
    ->Args({40, 300, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace qstrr::bench

BENCHMARK_MAIN();
