// Ingest beside watchers and readers: samples/s through one StreamPoses stream (the lane
// building of bench_util.h: 2,000 rooms, 100 robots, a batch one second of all of them, the
// monitor on: a robot enters and leaves a room every 10 s) alone (the baseline, measured in the
// same run), beside state.range(0) WatchEvents streams each following one robot (every event
// delivered once: checked against ListEvents after the run), and beside state.range(1) reader
// threads (ListEntities, GetPose, ListEvents in a loop). The watchers are callback streams
// (RobotWatchers), or with client_threads:1 a blocking thread each: the clients run in this
// process, on the server's two cores, so that is what a thread per watcher costs the client.
//
//   build/bin/watch_bench [--benchmark_filter=...]
//
// Targets (issue 13): beside 1,000 watchers at least 80 % of alone; beside 20 readers at least
// 50 %.
#include <atomic>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "bench/bench_util.h"
#include "benchmark/benchmark.h"
#include "grpcpp/grpcpp.h"
#include "qstrr/v1/entity.grpc.pb.h"
#include "qstrr/v1/event.grpc.pb.h"
#include "qstrr/v1/pose.grpc.pb.h"

namespace {

constexpr int kSeconds = 300;  // of the robots' motion: 300,000 samples

using qstrr::bench::FreshDir;
using qstrr::bench::LaneBuilding;
using qstrr::bench::StartWithLaneBuilding;
using qstrr::bench::StreamAcknowledged;

// The seqs of every event of `robot` stored (ListEvents pages).
std::vector<int64_t> StoredSeqs(qstrr::v1::EventService::Stub& stub, const std::string& robot) {
  std::vector<int64_t> seqs;
  qstrr::v1::ListEventsRequest req;
  req.set_entity_id(robot);
  req.set_page_size(1000);
  while (true) {
    grpc::ClientContext ctx;
    qstrr::v1::ListEventsResponse out;
    if (!stub.ListEvents(&ctx, req, &out).ok()) break;
    for (const auto& e : out.events()) seqs.push_back(e.seq());
    if (out.next_page_token().empty()) break;
    req.set_page_token(out.next_page_token());
  }
  std::sort(seqs.begin(), seqs.end());
  return seqs;
}

void BM_IngestBeside(benchmark::State& state) {
  const int watchers = static_cast<int>(state.range(0));
  const int readers = static_cast<int>(state.range(1));
  const bool client_threads = state.range(2) != 0;
  std::vector<qstrr::v1::AppendPosesRequest> batches;
  for (int sec = 0; sec < kSeconds; ++sec) batches.push_back(LaneBuilding::Batch(sec));
  int64_t events = 0;
  std::atomic<int64_t> reads = 0;
  double read_rate = 0;
  for (auto _ : state) {
    state.PauseTiming();
    auto dir = FreshDir("watch");
    auto server = StartWithLaneBuilding(dir);
    if (!server.ok()) {
      state.SkipWithError(std::string(server.status().message()).c_str());
      return;
    }
    // Watchers, each its own stream on the one channel (gRPC shares the connection), and
    // readers.
    std::atomic<bool> stop = false;
    std::optional<qstrr::bench::RobotWatchers> callback_watchers;
    std::vector<std::unique_ptr<grpc::ClientContext>> contexts;
    std::vector<std::vector<int64_t>> seen(watchers);
    std::vector<std::atomic<std::size_t>> received(watchers);
    std::atomic<int> ready = 0;
    std::vector<std::thread> threads;
    if (client_threads) {
      for (int w = 0; w < watchers; ++w) contexts.push_back(std::make_unique<grpc::ClientContext>());
      for (int w = 0; w < watchers; ++w) {
        threads.emplace_back([&, w] {
          qstrr::bench::WatchRobot(*server->channel, contexts[w].get(),
                                   w % LaneBuilding::kRobots, &ready, [&, w](int64_t seq) {
                                     seen[w].push_back(seq);
                                     ++received[w];
                                   });
        });
      }
      while (ready < watchers) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    } else {
      callback_watchers.emplace(*server->channel, watchers);
      callback_watchers->WaitReady();
    }
    auto received_by = [&](int w) {
      return client_threads ? received[w].load() : callback_watchers->Received(w);
    };
    for (int r = 0; r < readers; ++r) {
      threads.emplace_back([&, r] {
        for (int i = r; !stop; ++i) {
          qstrr::bench::ReadOnce(*server->channel, i);
          ++reads;
        }
      });
    }
    state.ResumeTiming();
    const int64_t reads_before = reads;
    const absl::Time began = absl::Now();
    const int64_t acknowledged = StreamAcknowledged(*server->channel, batches);
    read_rate += (reads - reads_before) / absl::ToDoubleSeconds(absl::Now() - began);
    state.PauseTiming();
    if (acknowledged != int64_t{kSeconds} * LaneBuilding::kRobots * LaneBuilding::kHz) {
      state.SkipWithError("not every sample acknowledged");
    }
    // Every watcher gets every event of its robot once: wait for them, then compare.
    auto stub = qstrr::v1::EventService::NewStub(server->channel);
    std::vector<std::vector<int64_t>> stored(LaneBuilding::kRobots);
    for (int m = 0; m < LaneBuilding::kRobots; ++m) {
      stored[m] = StoredSeqs(*stub, "robot-" + std::to_string(m));
      events += stored[m].size();
    }
    const absl::Time deadline = absl::Now() + absl::Seconds(60);
    int missing = 0;
    for (int w = 0; w < watchers; ++w) {
      const auto& want = stored[w % LaneBuilding::kRobots];
      while (received_by(w) < want.size() && absl::Now() < deadline) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    }
    for (auto& c : contexts) c->TryCancel();
    if (callback_watchers) callback_watchers->Stop();
    stop = true;
    for (auto& t : threads) t.join();
    for (int w = 0; w < watchers; ++w) {
      const auto& got = client_threads ? seen[w] : callback_watchers->Seqs(w);
      if (got != stored[w % LaneBuilding::kRobots]) ++missing;
    }
    if (missing > 0) {
      state.SkipWithError((std::to_string(missing) + " watchers did not see each of their "
                           "events once").c_str());
    }
    server->Stop(dir);
    state.ResumeTiming();
  }
  state.counters["samples_per_second"] = benchmark::Counter(
      static_cast<double>(kSeconds) * LaneBuilding::kRobots * LaneBuilding::kHz *
          state.iterations(),
      benchmark::Counter::kIsRate);
  state.counters["events"] = static_cast<double>(events) / state.iterations();
  // Rounds of ReadOnce (three calls) per second, all readers together, while the stream ran.
  if (readers > 0) state.counters["reads_per_second"] = read_rate / state.iterations();
}

BENCHMARK(BM_IngestBeside)
    ->ArgNames({"watchers", "readers", "client_threads"})
    ->Args({0, 0, 0})
    ->Args({200, 0, 0})
    ->Args({1'000, 0, 0})
    ->Args({1'000, 0, 1})
    ->Args({0, 20, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
