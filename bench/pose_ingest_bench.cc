// Pose samples stored per second, durable: through qstrrd's StreamPoses (gRPC on loopback, the
// knowledge base's checks, the group-commit SQLite writer with synchronous=FULL), beside the
// baseline of the same rows inserted straight into SQLite with the same durability, batch size
// and table layout, in the same run and on the same disk.
//
//   build/bin/pose_ingest_bench [--benchmark_filter=...]
//
// Target (issue 2): at least 200,000 samples/s through the stream on a 2-core machine.
#include <sqlite3.h>
#include <unistd.h>

#include <filesystem>
#include <thread>

#include "benchmark/benchmark.h"
#include "grpcpp/grpcpp.h"
#include "qstrr/v1/entity.grpc.pb.h"
#include "qstrr/v1/pose.grpc.pb.h"
#include "server/server.h"

namespace {

constexpr int kEntities = 100;
constexpr int64_t kSamplesPerRun = 400000;
constexpr int64_t kStart = 1'700'000'000'000'000'000;  // ns

std::filesystem::path FreshDir(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() /
             ("qstrr_bench_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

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
// samples for their share of the entities, waiting for each acknowledgement (durable).
void BM_StreamPoses(benchmark::State& state) {
  const int batch = static_cast<int>(state.range(0));
  const int streams = static_cast<int>(state.range(1));
  for (auto _ : state) {
    state.PauseTiming();
    auto dir = FreshDir("stream");
    qstrr::server::ServerOptions options;
    options.listen = "127.0.0.1:0";
    options.db_path = (dir / "kb.db").string();
    auto server = qstrr::server::Server::Start(options);
    if (!server.ok()) {
      state.SkipWithError(std::string(server.status().message()).c_str());
      return;
    }
    auto channel = grpc::CreateChannel("127.0.0.1:" + std::to_string((*server)->port()),
                                       grpc::InsecureChannelCredentials());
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
        for (const auto& req : requests[s]) {
          if (!stream->Write(req) || !stream->Read(&ack)) break;
          acknowledged += ack.accepted();
        }
        stream->WritesDone();
        grpc::Status status = stream->Finish();
        if (!status.ok()) std::fprintf(stderr, "stream: %s\n", status.error_message().c_str());
      });
    }
    for (auto& c : clients) c.join();
    state.PauseTiming();
    if (acknowledged != per_stream * streams) state.SkipWithError("not every sample acknowledged");
    (*server)->Shutdown(absl::Seconds(5));
    (*server)->Wait();
    server->reset();
    std::filesystem::remove_all(dir);
    state.ResumeTiming();
  }
  state.counters["samples_per_second"] = benchmark::Counter(
      static_cast<double>(kSamplesPerRun / streams * streams) * state.iterations(),
      benchmark::Counter::kIsRate);
}

BENCHMARK(BM_RawSqliteInsert)
    ->Arg(1000)
    ->Arg(5000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);
BENCHMARK(BM_StreamPoses)
    ->Args({1000, 1})
    ->Args({5000, 1})
    ->Args({1000, 4})
    ->Args({5000, 4})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
