// How long an unrelated write waits while a correction runs: CreateEntity latencies (p50, p99,
// max) from a client creating entities one after another while another client sends one
// correction of 100,000 samples (every sample of the lane building's 100 robots over 100 s,
// moved 1 m sideways: the monitor follows every pair again), beside the same client with no
// correction (the baseline, measured in the same run: state.range(0) == 0).
//
//   build/bin/correction_latency_bench
//
// Target (issue 13): p99 under 50 ms while the correction runs.
#include <algorithm>
#include <atomic>
#include <string>
#include <thread>
#include <vector>

#include "absl/time/clock.h"
#include "bench/bench_util.h"
#include "benchmark/benchmark.h"
#include "grpcpp/grpcpp.h"
#include "qstrr/v1/entity.grpc.pb.h"
#include "qstrr/v1/pose.grpc.pb.h"

namespace {

constexpr int kSeconds = 100;  // 100,000 samples

using qstrr::bench::FreshDir;
using qstrr::bench::LaneBuilding;
using qstrr::bench::StartWithLaneBuilding;
using qstrr::bench::StreamAcknowledged;

void BM_CreateEntityBesideCorrection(benchmark::State& state) {
  const bool correction = state.range(0) != 0;
  std::vector<double> latencies_ms;
  double correction_s = 0;
  for (auto _ : state) {
    state.PauseTiming();
    auto dir = FreshDir("correction");
    auto server = StartWithLaneBuilding(dir);
    if (!server.ok()) {
      state.SkipWithError(std::string(server.status().message()).c_str());
      return;
    }
    auto poses = qstrr::v1::PoseService::NewStub(server->channel);
    qstrr::v1::AppendPosesRequest fix;
    fix.set_correction(true);
    std::vector<qstrr::v1::AppendPosesRequest> batches;
    for (int sec = 0; sec < kSeconds; ++sec) {
      batches.push_back(LaneBuilding::Batch(sec));
      for (auto s : batches.back().samples()) {
        s.mutable_pose()->mutable_position()->set_y(s.pose().position().y() + 1);
        *fix.add_samples() = std::move(s);
      }
    }
    StreamAcknowledged(*server->channel, batches);
    state.ResumeTiming();
    std::atomic<bool> done = !correction;
    std::thread corrector;
    if (correction) {
      corrector = std::thread([&] {
        const absl::Time begin = absl::Now();
        grpc::ClientContext ctx;
        qstrr::v1::AppendPosesResponse out;
        auto st = poses->AppendPoses(&ctx, fix, &out);
        if (!st.ok()) std::fprintf(stderr, "correction: %s\n", st.error_message().c_str());
        correction_s = absl::ToDoubleSeconds(absl::Now() - begin);
        done = true;
      });
    }
    auto entities = qstrr::v1::EntityService::NewStub(server->channel);
    for (int i = 0; i < 200 || !done; ++i) {
      grpc::ClientContext ctx;
      qstrr::v1::CreateEntityRequest req;
      req.mutable_entity()->set_id("chair-" + std::to_string(i));
      req.mutable_entity()->set_concept_name("Chair");
      auto* box = req.mutable_entity()->mutable_shape()->mutable_box();
      box->mutable_min()->set_x(i % 500);
      box->mutable_min()->set_y(-20);
      box->mutable_max()->set_x(i % 500 + 0.5);
      box->mutable_max()->set_y(-19.5);
      box->mutable_max()->set_z(1);
      qstrr::v1::Entity out;
      const absl::Time begin = absl::Now();
      if (auto st = entities->CreateEntity(&ctx, req, &out); !st.ok()) {
        state.SkipWithError(("CreateEntity: " + st.error_message()).c_str());
        break;
      }
      latencies_ms.push_back(absl::ToDoubleMilliseconds(absl::Now() - begin));
    }
    if (corrector.joinable()) corrector.join();
    state.PauseTiming();
    server->Stop(dir);
    state.ResumeTiming();
  }
  std::sort(latencies_ms.begin(), latencies_ms.end());
  auto at = [&](double q) {
    return latencies_ms.empty() ? 0.0 : latencies_ms[static_cast<size_t>(q * (latencies_ms.size() - 1))];
  };
  state.counters["creates"] = static_cast<double>(latencies_ms.size());
  state.counters["p50_ms"] = at(0.5);
  state.counters["p99_ms"] = at(0.99);
  state.counters["max_ms"] = latencies_ms.empty() ? 0.0 : latencies_ms.back();
  state.counters["correction_s"] = correction_s;
}

BENCHMARK(BM_CreateEntityBesideCorrection)
    ->ArgName("correction")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
