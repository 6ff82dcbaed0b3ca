// How long qstrrd takes to reopen a store (Server::Start until it serves) as the history
// grows: 2,000 rooms (10 m boxes on a 50 x 40 grid), 100 robots driving lanes through them at
// 1 m/s sampled at 10 Hz (a batch is one second of all of them: 1,000 samples), streamed through
// StreamPoses with the monitor on; then a restart on the same store. The baseline, measured in
// the same run: the same store with the rooms and robots and no samples (state.range(0) == 0).
//
//   build/bin/restart_bench [--benchmark_filter=...]
//
// Target (issue 13): under 2 s for 20,000, 200,000 and 2,000,000 samples, the largest at most
// 3 times the smallest.
#include <cmath>
#include <string>
#include <vector>

#include "bench/bench_util.h"
#include "benchmark/benchmark.h"
#include "grpcpp/grpcpp.h"
#include "qstrr/v1/entity.grpc.pb.h"
#include "qstrr/v1/pose.grpc.pb.h"

namespace {

constexpr int kRoomsX = 50, kRoomsY = 40, kRobots = 100, kHz = 10;
constexpr int64_t kStart = 1'700'000'000'000'000'000;  // ns

using qstrr::bench::FreshDir;
using qstrr::bench::StartServer;

void Create(qstrr::v1::EntityService::Stub& stub, const std::string& id, const char* concept_name,
            double x0, double y0, double x1, double y1, double z1) {
  grpc::ClientContext ctx;
  qstrr::v1::CreateEntityRequest req;
  req.mutable_entity()->set_id(id);
  req.mutable_entity()->set_concept_name(concept_name);
  req.mutable_valid_time()->set_seconds(kStart / 1'000'000'000 - 3600);
  auto* box = req.mutable_entity()->mutable_shape()->mutable_box();
  box->mutable_min()->set_x(x0);
  box->mutable_min()->set_y(y0);
  box->mutable_max()->set_x(x1);
  box->mutable_max()->set_y(y1);
  box->mutable_max()->set_z(z1);
  qstrr::v1::Entity out;
  if (auto st = stub.CreateEntity(&ctx, req, &out); !st.ok()) {
    std::fprintf(stderr, "create %s: %s\n", id.c_str(), st.error_message().c_str());
    std::abort();
  }
}

// Robot m drives along the lane y = 10 (m % 40) + 5 (through the rooms' middles), to and fro
// between x = 0 and x = 500 at 1 m/s, starting at x = 5 (m / 40).
double X(int m, int64_t step) {
  const double d = std::fmod(5.0 * (m / kRoomsY) + step * 0.1, 1000.0);
  return d < 500 ? d : 1000 - d;
}

void BM_Restart(benchmark::State& state) {
  const int64_t samples = state.range(0);
  for (auto _ : state) {
    state.PauseTiming();
    auto dir = FreshDir("restart");
    auto server = StartServer(dir);
    if (!server.ok()) {
      state.SkipWithError(std::string(server.status().message()).c_str());
      return;
    }
    auto entities = qstrr::v1::EntityService::NewStub(server->channel);
    for (int i = 0; i < kRoomsX * kRoomsY; ++i) {
      const double x = (i % kRoomsX) * 10.0, y = (i / kRoomsX) * 10.0;
      Create(*entities, "room-" + std::to_string(i), "Room", x, y, x + 10, y + 10, 3);
    }
    for (int m = 0; m < kRobots; ++m) {
      Create(*entities, "robot-" + std::to_string(m), "Robot", -0.3, -0.3, 0.3, 0.3, 0.6);
    }
    auto poses = qstrr::v1::PoseService::NewStub(server->channel);
    grpc::ClientContext ctx;
    auto stream = poses->StreamPoses(&ctx);
    qstrr::v1::AppendPosesResponse ack;
    int64_t acknowledged = 0;
    const int64_t batches = samples / (kRobots * kHz);
    for (int64_t sec = 0; sec < batches; ++sec) {
      qstrr::v1::AppendPosesRequest req;
      req.set_batch_id(sec);
      for (int m = 0; m < kRobots; ++m) {
        for (int k = 0; k < kHz; ++k) {
          const int64_t step = sec * kHz + k;
          auto* sample = req.add_samples();
          sample->set_entity_id("robot-" + std::to_string(m));
          const int64_t t = kStart + step * 100'000'000;
          sample->mutable_valid_time()->set_seconds(t / 1'000'000'000);
          sample->mutable_valid_time()->set_nanos(t % 1'000'000'000);
          sample->set_frame_id("map");
          sample->mutable_pose()->mutable_position()->set_x(X(m, step));
          sample->mutable_pose()->mutable_position()->set_y(10.0 * (m % kRoomsY) + 5);
          sample->mutable_pose()->mutable_orientation()->set_w(1);
        }
      }
      if (!stream->Write(req) || !stream->Read(&ack)) break;
      acknowledged += ack.accepted();
    }
    stream->WritesDone();
    if (auto st = stream->Finish(); !st.ok()) {
      std::fprintf(stderr, "stream: %s\n", st.error_message().c_str());
    }
    if (acknowledged != batches * kRobots * kHz) state.SkipWithError("not every sample acknowledged");
    server->Shutdown();
    state.ResumeTiming();
    auto again = StartServer(dir);
    state.PauseTiming();
    if (!again.ok()) {
      state.SkipWithError(std::string(again.status().message()).c_str());
      return;
    }
    again->Stop(dir);
    state.ResumeTiming();
  }
  state.counters["samples"] = static_cast<double>(samples);
}

BENCHMARK(BM_Restart)
    ->Arg(0)
    ->Arg(20'000)
    ->Arg(200'000)
    ->Arg(2'000'000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
