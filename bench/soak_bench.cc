// A soak: one simulated hour of 100 robots at 10 Hz (3,600,000 samples, a batch one second of
// all of them) among 10,000 static entities (the lane building's 2,000 rooms and 8,000
// cabinets), streamed through StreamPoses as fast as it goes with the monitor on, beside 200
// WatchEvents streams (two per robot; each event checked to come once and in order) and 8
// reader threads (ListEntities, GetPose, ListEvents in a loop); then a restart on the store.
// It prints, per 5 simulated minutes, the samples/s and the process's resident memory (server
// and clients: they run in one process); the first window is the baseline of the others.
//
//   build/bin/soak_bench [--minutes=60] [--watchers=200] [--readers=8] [--watch_window=N]
//
// --watch_window: the server's window of recent events (default 100,000, about 200 bytes each:
// an hour of this soak has about 70,000 events, so the window is still filling at its end).
//
// Targets (issue 13): throughput flat, memory bounded, restart at the end under 2 s.
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "absl/time/clock.h"
#include "bench/bench_util.h"
#include "grpcpp/grpcpp.h"
#include "qstrr/v1/entity.grpc.pb.h"
#include "qstrr/v1/event.grpc.pb.h"
#include "qstrr/v1/pose.grpc.pb.h"

namespace {

using qstrr::bench::FreshDir;
using qstrr::bench::LaneBuilding;
using qstrr::bench::StartServer;
using qstrr::bench::StartWithLaneBuilding;

constexpr int kCabinets = 8'000;
int kWatchers = 200, kReaders = 8;
int64_t kWatchWindow = 0;  // the server's default

double RssMiB() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * (sysconf(_SC_PAGESIZE) / 1048576.0);
}

int Run(int minutes) {
  auto dir = FreshDir("soak");
  auto server = StartWithLaneBuilding(dir, kCabinets, kWatchWindow);
  if (!server.ok()) {
    std::fprintf(stderr, "start: %s\n", std::string(server.status().message()).c_str());
    return 1;
  }
  std::atomic<bool> stop = false;
  std::vector<std::unique_ptr<grpc::ClientContext>> contexts(kWatchers);
  std::vector<int64_t> received(kWatchers, 0), last_seq(kWatchers, 0);
  std::atomic<int> out_of_order = 0, ready = 0;
  std::vector<std::thread> threads;
  for (int w = 0; w < kWatchers; ++w) {
    contexts[w] = std::make_unique<grpc::ClientContext>();
    threads.emplace_back([&, w] {
      qstrr::bench::WatchRobot(*server->channel, contexts[w].get(), w % LaneBuilding::kRobots,
                               &ready, [&, w](int64_t seq) {
                                 if (seq <= last_seq[w]) ++out_of_order;
                                 last_seq[w] = seq;
                                 ++received[w];
                               });
    });
  }
  for (int r = 0; r < kReaders; ++r) {
    threads.emplace_back([&, r] {
      for (int i = r; !stop; ++i) qstrr::bench::ReadOnce(*server->channel, i);
    });
  }
  while (ready < kWatchers) std::this_thread::sleep_for(std::chrono::milliseconds(10));

  auto poses = qstrr::v1::PoseService::NewStub(server->channel);
  grpc::ClientContext ctx;
  auto stream = poses->StreamPoses(&ctx);
  qstrr::v1::AppendPosesResponse ack;
  std::printf("%-14s %12s %10s\n", "minutes", "samples/s", "RSS MiB");
  absl::Time window_start = absl::Now();
  double first_rate = 0;
  constexpr int kWindow = 300;  // batches: 5 simulated minutes
  for (int sec = 0; sec < minutes * 60; ++sec) {
    if (!stream->Write(LaneBuilding::Batch(sec)) || !stream->Read(&ack)) {
      std::fprintf(stderr, "stream ended at second %d\n", sec);
      break;
    }
    if ((sec + 1) % kWindow == 0) {
      const double rate = kWindow * LaneBuilding::kRobots * LaneBuilding::kHz /
                          absl::ToDoubleSeconds(absl::Now() - window_start);
      if (first_rate == 0) first_rate = rate;
      std::printf("%3d - %3d      %12.0f %10.1f   (%.0f %% of the first)\n",
                  (sec + 1) / 60 - 5, (sec + 1) / 60, rate, RssMiB(), 100 * rate / first_rate);
      std::fflush(stdout);
      window_start = absl::Now();
    }
  }
  stream->WritesDone();
  if (auto st = stream->Finish(); !st.ok()) {
    std::fprintf(stderr, "stream: %s\n", st.error_message().c_str());
  }
  std::this_thread::sleep_for(std::chrono::seconds(1));
  for (auto& c : contexts) c->TryCancel();
  stop = true;
  for (auto& t : threads) t.join();
  int64_t total = 0;
  for (int64_t n : received) total += n;
  std::printf("watchers: %lld events received, %d out of order\n",
              static_cast<long long>(total), out_of_order.load());
  server->Shutdown();
  const absl::Time before = absl::Now();
  auto again = StartServer(dir);
  if (!again.ok()) {
    std::fprintf(stderr, "restart: %s\n", std::string(again.status().message()).c_str());
    return 1;
  }
  std::printf("restart: %.2f s\n", absl::ToDoubleSeconds(absl::Now() - before));
  again->Stop(dir);
  return out_of_order == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  int minutes = 60;
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg.rfind("--minutes=", 0) == 0) minutes = std::stoi(arg.substr(10));
    if (arg.rfind("--watchers=", 0) == 0) kWatchers = std::stoi(arg.substr(11));
    if (arg.rfind("--readers=", 0) == 0) kReaders = std::stoi(arg.substr(10));
    if (arg.rfind("--watch_window=", 0) == 0) kWatchWindow = std::stoll(arg.substr(15));
  }
  return Run(minutes);
}
