// Pose samples stored per second, durable: through qstrrd's StreamPoses (gRPC on loopback, the
// knowledge base's checks, the group-commit SQLite writer with synchronous=FULL), beside the
// baseline of the same rows inserted straight into SQLite with the same durability, batch size
// and table layout, in the same run and on the same disk.
//
//   build/bin/pose_ingest_bench [--benchmark_filter=...]
//
// Target (issue 2): at least 200,000 samples/s through the stream on a 2-core machine; issue 13
// (part 4): on one stream, pipelined (BM_StreamPoses/.../1/window).
#include <sqlite3.h>
#include <unistd.h>

#include <filesystem>
#include <thread>

#include "benchmark/benchmark.h"
#include "grpcpp/grpcpp.h"
#include "qstrr/v1/entity.grpc.pb.h"
#include "qstrr/v1/event.grpc.pb.h"
#include "qstrr/v1/pose.grpc.pb.h"
#include "bench/bench_util.h"
#include "server/server.h"

namespace {

constexpr int kEntities = 100;
constexpr int64_t kSamplesPerRun = 400000;
constexpr int64_t kStart = 1'700'000'000'000'000'000;  // ns

using qstrr::bench::FreshDir;
using qstrr::bench::StartServer;

void Check(int rc, sqlite3* db) {
  if (rc != SQLITE_OK && rc != SQLITE_DONE && rc != SQLITE_ROW) {
    std::fprintf(stderr, "sqlite: %s\n", sqlite3_errmsg(db));
    std::abort();
  }
}

// The baseline: the same rows, the same table, one transaction per batch, WAL + FULL.
void BM_RawSqliteInsert(benchmark::State& state) {
  const int batch = static_cast<int>(state.range(0));
  for (auto _ : state) {
    state.PauseTiming();
    auto dir = FreshDir("raw");
    sqlite3* db;
    Check(sqlite3_open((dir / "raw.db").c_str(), &db), db);
    Check(sqlite3_exec(db,
                       "PRAGMA journal_mode=WAL; PRAGMA synchronous=FULL;"
                       "CREATE TABLE pose_samples(entity_key INTEGER NOT NULL, valid_time INTEGER "
                       "NOT NULL, record_time INTEGER NOT NULL, frame_key INTEGER NOT NULL, px "
                       "REAL NOT NULL, py REAL NOT NULL, pz REAL NOT NULL, qw REAL NOT NULL, qx "
                       "REAL NOT NULL, qy REAL NOT NULL, qz REAL NOT NULL, PRIMARY "
                       "KEY(entity_key, valid_time, record_time)) WITHOUT ROWID;",
                       nullptr, nullptr, nullptr),
          db);
    sqlite3_stmt* insert;
    Check(sqlite3_prepare_v2(
              db, "INSERT INTO pose_samples VALUES (?1, ?2, ?3, 1, ?4, ?5, 0, 1, 0, 0, 0)", -1,
              &insert, nullptr),
          db);
    state.ResumeTiming();
    for (int64_t i = 0; i < kSamplesPerRun;) {
      Check(sqlite3_exec(db, "BEGIN", nullptr, nullptr, nullptr), db);
      for (int k = 0; k < batch; ++k, ++i) {
        sqlite3_bind_int64(insert, 1, i % kEntities + 1);
        sqlite3_bind_int64(insert, 2, kStart + (i / kEntities) * 1000000);
        sqlite3_bind_int64(insert, 3, i / batch);
        sqlite3_bind_double(insert, 4, i * 0.001);
        sqlite3_bind_double(insert, 5, -i * 0.001);
        Check(sqlite3_step(insert), db);
        sqlite3_reset(insert);
      }
      Check(sqlite3_exec(db, "COMMIT", nullptr, nullptr, nullptr), db);
    }
    state.PauseTiming();
    sqlite3_finalize(insert);
    sqlite3_close(db);
    std::filesystem::remove_all(dir);
    state.ResumeTiming();
  }
  state.counters["samples_per_second"] = benchmark::Counter(
      static_cast<double>(kSamplesPerRun) * state.iterations(), benchmark::Counter::kIsRate);
}

// qstrrd in process on a loopback port; `streams` clients each stream batches of `batch`
// samples for their share of the entities, with up to `window` batches sent and not yet
// acknowledged (1: waiting for each acknowledgement; an acknowledgement means durable).
void BM_StreamPoses(benchmark::State& state) {
  const int batch = static_cast<int>(state.range(0));
  const int streams = static_cast<int>(state.range(1));
  const int window = static_cast<int>(state.range(2));
  for (auto _ : state) {
    state.PauseTiming();
    auto dir = FreshDir("stream");
    auto server = StartServer(dir);
    if (!server.ok()) {
      state.SkipWithError(std::string(server.status().message()).c_str());
      return;
    }
    auto channel = server->channel;
    auto entities = qstrr::v1::EntityService::NewStub(channel);
    for (int e = 0; e < kEntities; ++e) {
      grpc::ClientContext ctx;
      qstrr::v1::CreateEntityRequest req;
      req.mutable_entity()->set_id("robot-" + std::to_string(e));
      req.mutable_entity()->set_concept_name("Robot");
      qstrr::v1::Entity out;
      if (!entities->CreateEntity(&ctx, req, &out).ok()) std::abort();
    }
    // The requests are built before timing: the client's cost is not the server's.
    std::vector<std::vector<qstrr::v1::AppendPosesRequest>> requests(streams);
    const int64_t per_stream = kSamplesPerRun / streams;
    for (int s = 0; s < streams; ++s) {
      for (int64_t i = 0; i < per_stream;) {
        qstrr::v1::AppendPosesRequest req;
        req.set_batch_id(requests[s].size());
        for (int k = 0; k < batch && i < per_stream; ++k, ++i) {
          // Stream s owns the entities e with e % streams == s.
          const int64_t slot = i % (kEntities / streams);
          auto* sample = req.add_samples();
          sample->set_entity_id("robot-" + std::to_string(slot * streams + s));
          int64_t t = kStart + (i / (kEntities / streams)) * 1000000;
          sample->mutable_valid_time()->set_seconds(t / 1000000000);
          sample->mutable_valid_time()->set_nanos(t % 1000000000);
          sample->set_frame_id("map");
          sample->mutable_pose()->mutable_position()->set_x(i * 0.001);
          sample->mutable_pose()->mutable_position()->set_y(-i * 0.001);
          sample->mutable_pose()->mutable_orientation()->set_w(1);
        }
        requests[s].push_back(std::move(req));
      }
    }
    state.ResumeTiming();
    std::vector<std::thread> clients;
    std::atomic<int64_t> acknowledged = 0;
    for (int s = 0; s < streams; ++s) {
      clients.emplace_back([&, s] {
        auto poses = qstrr::v1::PoseService::NewStub(channel);
        grpc::ClientContext ctx;
        auto stream = poses->StreamPoses(&ctx);
        qstrr::v1::AppendPosesResponse ack;
        int in_flight = 0;
        bool broken = false;
        for (const auto& req : requests[s]) {
          if (!stream->Write(req)) {
            broken = true;
            break;
          }
          if (++in_flight < window) continue;
          if (!stream->Read(&ack)) {
            broken = true;
            break;
          }
          --in_flight;
          acknowledged += ack.accepted();
        }
        stream->WritesDone();
        while (!broken && in_flight > 0 && stream->Read(&ack)) {
          --in_flight;
          acknowledged += ack.accepted();
        }
        grpc::Status status = stream->Finish();
        if (!status.ok()) std::fprintf(stderr, "stream: %s\n", status.error_message().c_str());
      });
    }
    for (auto& c : clients) c.join();
    state.PauseTiming();
    if (acknowledged != per_stream * streams) state.SkipWithError("not every sample acknowledged");
    server->Stop(dir);
    state.ResumeTiming();
  }
  state.counters["samples_per_second"] = benchmark::Counter(
      static_cast<double>(kSamplesPerRun / streams * streams) * state.iterations(),
      benchmark::Counter::kIsRate);
}

// Issue 5: the same stream through the monitor, among 10,000 static entities (1 m boxes on a
// 4 m grid: rooms, furniture, cameras) with 100 moving ones (0.6 m robots at 1 m/s sampled at
// 10 Hz, each batch one second of all of them), beside the same stream with the monitor off
// (state.range(0) == 0), in the same run. Target: at least 100,000 updates/s, the monitor
// costing at most half of the throughput.
void BM_StreamPosesMonitored(benchmark::State& state) {
  const bool monitor = state.range(0) != 0;
  constexpr int kStatic = 10000, kMoving = 100, kSeconds = 30, kHz = 10;
  for (auto _ : state) {
    state.PauseTiming();
    auto dir = FreshDir(monitor ? "monitored" : "unmonitored");
    auto server = StartServer(dir, monitor);
    if (!server.ok()) {
      state.SkipWithError(std::string(server.status().message()).c_str());
      return;
    }
    auto channel = server->channel;
    auto entities = qstrr::v1::EntityService::NewStub(channel);
    auto create = [&](const std::string& id, const char* concept_name, double x, double y,
                      double size) {
      grpc::ClientContext ctx;
      qstrr::v1::CreateEntityRequest req;
      req.mutable_entity()->set_id(id);
      req.mutable_entity()->set_concept_name(concept_name);
      auto* box = req.mutable_entity()->mutable_shape()->mutable_box();
      box->mutable_min()->set_x(x);
      box->mutable_min()->set_y(y);
      box->mutable_max()->set_x(x + size);
      box->mutable_max()->set_y(y + size);
      box->mutable_max()->set_z(size);
      qstrr::v1::Entity out;
      if (auto st = entities->CreateEntity(&ctx, req, &out); !st.ok()) {
        std::fprintf(stderr, "create %s: %s\n", id.c_str(), st.error_message().c_str());
        std::abort();
      }
    };
    for (int i = 0; i < kStatic; ++i) {
      create("thing-" + std::to_string(i), i % 2 ? "Room" : "Cabinet", (i % 100) * 4.0,
             (i / 100) * 4.0, 1.0);
    }
    for (int m = 0; m < kMoving; ++m)
      create("robot-" + std::to_string(m), "Robot", -0.3, -0.3, 0.6);
    // Robot m drives along x at 1 m/s from x = 2 m + 40 (m % 10).
    std::vector<qstrr::v1::AppendPosesRequest> requests;
    for (int sec = 0; sec < kSeconds; ++sec) {
      qstrr::v1::AppendPosesRequest req;
      req.set_batch_id(sec);
      for (int m = 0; m < kMoving; ++m) {
        for (int k = 0; k < kHz; ++k) {
          const int64_t step = sec * kHz + k;
          auto* sample = req.add_samples();
          sample->set_entity_id("robot-" + std::to_string(m));
          const int64_t t = kStart + step * 100'000'000;
          sample->mutable_valid_time()->set_seconds(t / 1000000000);
          sample->mutable_valid_time()->set_nanos(t % 1000000000);
          sample->set_frame_id("map");
          sample->mutable_pose()->mutable_position()->set_x(2 + step * 0.1 + (m % 10) * 40);
          // Even robots drive through a row of boxes (entering and leaving each), odd ones
          // between two rows.
          sample->mutable_pose()->mutable_position()->set_y(m / 10 * 40 + (m % 2 ? 2.6 : 0.5));
          sample->mutable_pose()->mutable_orientation()->set_w(1);
        }
      }
      requests.push_back(std::move(req));
    }
    state.ResumeTiming();
    auto poses = qstrr::v1::PoseService::NewStub(channel);
    grpc::ClientContext ctx;
    auto stream = poses->StreamPoses(&ctx);
    qstrr::v1::AppendPosesResponse ack;
    int64_t acknowledged = 0;
    for (const auto& req : requests) {
      if (!stream->Write(req) || !stream->Read(&ack)) break;
      acknowledged += ack.accepted();
    }
    stream->WritesDone();
    grpc::Status status = stream->Finish();
    state.PauseTiming();
    if (!status.ok()) std::fprintf(stderr, "stream: %s\n", status.error_message().c_str());
    if (acknowledged != int64_t{kSeconds} * kMoving * kHz) {
      state.SkipWithError("not every sample acknowledged");
    }
    // What the monitor found, to show it did work.
    auto events = qstrr::v1::EventService::NewStub(channel);
    grpc::ClientContext ectx;
    qstrr::v1::ListEventsRequest ereq;
    ereq.set_page_size(1000);
    qstrr::v1::ListEventsResponse eresp;
    if (events->ListEvents(&ectx, ereq, &eresp).ok()) {
      state.counters["events_first_page"] = eresp.events_size();
    }
    // A restart on the same store: the monitor is loaded from the whole history.
    server->Shutdown();
    const absl::Time before = absl::Now();
    auto again = StartServer(dir, monitor);
    state.counters["restart_seconds"] = absl::ToDoubleSeconds(absl::Now() - before);
    if (!again.ok()) {
      state.SkipWithError(std::string(again.status().message()).c_str());
      return;
    }
    again->Stop(dir);
    state.ResumeTiming();
  }
  state.counters["updates_per_second"] =
      benchmark::Counter(static_cast<double>(kSeconds * kMoving * kHz) * state.iterations(),
                         benchmark::Counter::kIsRate);
}

// 25,000: about what one pipelined stream commits together (window 64, batches of 1,000).
BENCHMARK(BM_RawSqliteInsert)
    ->Arg(1000)
    ->Arg(5000)
    ->Arg(25000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);
BENCHMARK(BM_StreamPosesMonitored)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);
// {batch, streams, window}: one stream pipelined beside the same waiting for each ack.
BENCHMARK(BM_StreamPoses)
    ->Args({1000, 1, 1})
    ->Args({5000, 1, 1})
    ->Args({1000, 4, 1})
    ->Args({5000, 4, 1})
    ->Args({100, 1, 8})
    ->Args({100, 1, 64})
    ->Args({1000, 1, 8})
    ->Args({1000, 1, 32})
    ->Args({1000, 1, 64})
    ->Args({5000, 1, 8})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
