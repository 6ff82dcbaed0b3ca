// How qstrrd's writes grow with the building (issue 13, "Figures"): entities created per second
// by CreateEntities (one transaction a batch) beside one CreateEntity call each (the baseline,
// one durable commit each), at two sizes; and pose samples ingested per second through
// StreamPoses with the monitor on, robots moving among static boxes, as the building grows from
// 10,000 static / 100 moving entities to 100,000 / 1,000 (the smallest size is the baseline of
// the others; with the monitor off beside it at the two ends).
//
//   build/bin/building_scale_bench [--benchmark_filter=...]
//
// Targets (issue 13): at least 20,000 entities/s through CreateEntities; ingest at 100,000 /
// 1,000 within 25 % of ingest at 10,000 / 100, per sample.
#include <cmath>
#include <string>
#include <vector>

#include "bench/bench_util.h"
#include "benchmark/benchmark.h"
#include "grpcpp/grpcpp.h"
#include "qstrr/v1/entity.grpc.pb.h"
#include "qstrr/v1/pose.grpc.pb.h"

namespace {

constexpr int64_t kStart = 1'700'000'000'000'000'000;  // ns
constexpr int kMaxBatch = 10'000;                      // CreateEntities' limit

using qstrr::bench::FreshDir;
using qstrr::bench::StartServer;
using qstrr::v1::EntityService;

void SetTime(int64_t t, google::protobuf::Timestamp* out) {
  out->set_seconds(t / 1'000'000'000);
  out->set_nanos(static_cast<int32_t>(t % 1'000'000'000));
}

// Entity i of the static building: 1 m boxes on a 4 m grid of `columns`, half of them rooms.
qstrr::v1::Entity StaticBox(int i, int columns) {
  qstrr::v1::Entity e;
  e.set_id("thing-" + std::to_string(i));
  e.set_concept_name(i % 2 ? "Room" : "Cabinet");
  const double x = (i % columns) * 4.0, y = (i / columns) * 4.0;
  auto* box = e.mutable_shape()->mutable_box();
  box->mutable_min()->set_x(x);
  box->mutable_min()->set_y(y);
  box->mutable_max()->set_x(x + 1);
  box->mutable_max()->set_y(y + 1);
  box->mutable_max()->set_z(1);
  return e;
}

qstrr::v1::Entity Robot(int m) {
  qstrr::v1::Entity e;
  e.set_id("robot-" + std::to_string(m));
  e.set_concept_name("Robot");
  auto* box = e.mutable_shape()->mutable_box();
  box->mutable_min()->set_x(-0.3);
  box->mutable_min()->set_y(-0.3);
  box->mutable_max()->set_x(0.3);
  box->mutable_max()->set_y(0.3);
  box->mutable_max()->set_z(0.6);
  return e;
}

// Creates `entities` in batches of at most kMaxBatch; false (and a message) on a refusal.
bool CreateInBatches(EntityService::Stub& stub, const std::vector<qstrr::v1::Entity>& entities,
                     benchmark::State& state) {
  for (size_t begin = 0; begin < entities.size(); begin += kMaxBatch) {
    qstrr::v1::CreateEntitiesRequest req;
    SetTime(kStart - 3'600'000'000'000, req.mutable_valid_time());
    for (size_t i = begin; i < std::min(entities.size(), begin + kMaxBatch); ++i) {
      *req.add_entities() = entities[i];
    }
    grpc::ClientContext ctx;
    qstrr::v1::CreateEntitiesResponse out;
    if (auto st = stub.CreateEntities(&ctx, req, &out); !st.ok()) {
      state.SkipWithError(("CreateEntities: " + st.error_message()).c_str());
      return false;
    }
  }
  return true;
}

// Entities/s into an empty store: state.range(0) boxes, by CreateEntities in batches of
// kMaxBatch (state.range(1) == 1) or by one CreateEntity each (0, the baseline). The requests
// are built before timing.
void BM_CreateEntities(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const bool batched = state.range(1) != 0;
  const int columns = static_cast<int>(std::ceil(std::sqrt(n)));
  std::vector<qstrr::v1::Entity> entities;
  for (int i = 0; i < n; ++i) entities.push_back(StaticBox(i, columns));
  for (auto _ : state) {
    state.PauseTiming();
    auto dir = FreshDir(batched ? "batched" : "single");
    auto server = StartServer(dir);
    if (!server.ok()) {
      state.SkipWithError(std::string(server.status().message()).c_str());
      return;
    }
    auto stub = EntityService::NewStub(server->channel);
    state.ResumeTiming();
    if (batched) {
      if (!CreateInBatches(*stub, entities, state)) return;
    } else {
      for (const qstrr::v1::Entity& e : entities) {
        qstrr::v1::CreateEntityRequest req;
        *req.mutable_entity() = e;
        grpc::ClientContext ctx;
        qstrr::v1::Entity out;
        if (auto st = stub->CreateEntity(&ctx, req, &out); !st.ok()) {
          state.SkipWithError(("CreateEntity: " + st.error_message()).c_str());
          return;
        }
      }
    }
    state.PauseTiming();
    server->Stop(dir);
    state.ResumeTiming();
  }
  state.counters["entities_per_second"] = benchmark::Counter(
      static_cast<double>(n) * state.iterations(), benchmark::Counter::kIsRate);
}

// Samples/s through one StreamPoses stream among state.range(0) static boxes (created by
// CreateEntities before timing) with state.range(1) robots (0.6 m, 1 m/s, 10 Hz, one batch a
// second of all of them, kSeconds of it), the monitor on unless state.range(2) == 0. The robots
// spread over the building as it grows (one lane per grid row, more robots per lane when there
// are more robots than rows); even ones drive through a row of boxes (entering and leaving each),
// odd ones between two rows.
void BM_IngestAmongStatic(benchmark::State& state) {
  constexpr int kSeconds = 20, kHz = 10;
  const int n_static = static_cast<int>(state.range(0));
  const int n_moving = static_cast<int>(state.range(1));
  const bool monitor = state.range(2) != 0;
  const int columns = static_cast<int>(std::ceil(std::sqrt(n_static)));
  const int rows = (n_static + columns - 1) / columns;
  const int per_row = (n_moving + rows - 1) / rows;
  std::vector<qstrr::v1::Entity> entities;
  for (int i = 0; i < n_static; ++i) entities.push_back(StaticBox(i, columns));
  for (int m = 0; m < n_moving; ++m) entities.push_back(Robot(m));
  std::vector<qstrr::v1::AppendPosesRequest> requests;
  for (int sec = 0; sec < kSeconds; ++sec) {
    qstrr::v1::AppendPosesRequest req;
    req.set_batch_id(sec);
    for (int m = 0; m < n_moving; ++m) {
      const int row = m % rows, slot = m / rows;
      const double x0 = 2 + slot * (columns * 4.0 / per_row);
      for (int k = 0; k < kHz; ++k) {
        const int64_t step = sec * kHz + k;
        auto* sample = req.add_samples();
        sample->set_entity_id("robot-" + std::to_string(m));
        SetTime(kStart + step * 100'000'000, sample->mutable_valid_time());
        sample->set_frame_id("map");
        sample->mutable_pose()->mutable_position()->set_x(x0 + step * 0.1);
        sample->mutable_pose()->mutable_position()->set_y(row * 4.0 + (m % 2 ? 2.6 : 0.5));
        sample->mutable_pose()->mutable_orientation()->set_w(1);
      }
    }
    requests.push_back(std::move(req));
  }
  for (auto _ : state) {
    state.PauseTiming();
    auto dir = FreshDir("ingest");
    auto server = StartServer(dir, monitor);
    if (!server.ok()) {
      state.SkipWithError(std::string(server.status().message()).c_str());
      return;
    }
    auto stub = EntityService::NewStub(server->channel);
    if (!CreateInBatches(*stub, entities, state)) return;
    state.ResumeTiming();
    const int64_t acknowledged = qstrr::bench::StreamAcknowledged(*server->channel, requests);
    state.PauseTiming();
    if (acknowledged != int64_t{kSeconds} * kHz * n_moving) {
      state.SkipWithError("not every sample acknowledged");
    }
    server->Stop(dir);
    state.ResumeTiming();
  }
  state.counters["samples_per_second"] =
      benchmark::Counter(static_cast<double>(kSeconds) * kHz * n_moving * state.iterations(),
                         benchmark::Counter::kIsRate);
}

BENCHMARK(BM_CreateEntities)
    ->ArgNames({"entities", "batched"})
    ->Args({1'000, 0})
    ->Args({1'000, 1})
    ->Args({10'000, 0})
    ->Args({10'000, 1})
    ->Args({100'000, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);
BENCHMARK(BM_IngestAmongStatic)
    ->ArgNames({"static", "moving", "monitor"})
    ->Args({10'000, 100, 0})
    ->Args({10'000, 100, 1})
    ->Args({30'000, 300, 1})
    ->Args({100'000, 1'000, 1})
    ->Args({100'000, 1'000, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
