// How long qstrrd takes to reopen a store (Server::Start until it serves) as the history
// grows: the lane building of bench_util.h (2,000 rooms, 100 robots driving through them at
// 10 Hz, a batch one second of all of them: 1,000 samples), streamed through StreamPoses with
// the monitor on; then a restart on the same store. The baseline, measured in the same run:
// the same store with the rooms and robots and no samples (state.range(0) == 0).
//
//   build/bin/restart_bench [--benchmark_filter=...]
//
// Target (issue 13): under 2 s for 20,000, 200,000 and 2,000,000 samples, the largest at most
// 3 times the smallest.
#include <string>
#include <vector>

#include "bench/bench_util.h"
#include "benchmark/benchmark.h"
#include "grpcpp/grpcpp.h"
#include "qstrr/v1/pose.grpc.pb.h"

namespace {

using qstrr::bench::FreshDir;
using qstrr::bench::LaneBuilding;
using qstrr::bench::StartServer;
using qstrr::bench::StartWithLaneBuilding;
using qstrr::bench::StreamAcknowledged;

void BM_Restart(benchmark::State& state) {
  const int64_t samples = state.range(0);
  for (auto _ : state) {
    state.PauseTiming();
    auto dir = FreshDir("restart");
    auto server = StartWithLaneBuilding(dir);
    if (!server.ok()) {
      state.SkipWithError(std::string(server.status().message()).c_str());
      return;
    }
    const int64_t batches = samples / (LaneBuilding::kRobots * LaneBuilding::kHz);
    {
      // Freed before the timing resumes (2,000 batches of protos take a while to free).
      std::vector<qstrr::v1::AppendPosesRequest> requests;
      for (int64_t sec = 0; sec < batches; ++sec) requests.push_back(LaneBuilding::Batch(sec));
      if (StreamAcknowledged(*server->channel, requests) !=
          batches * LaneBuilding::kRobots * LaneBuilding::kHz) {
        state.SkipWithError("not every sample acknowledged");
      }
    }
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
