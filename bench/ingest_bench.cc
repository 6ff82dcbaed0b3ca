// Ingest from mapping workers (issue 6), each beside its baseline in the same run:
// - BM_UploadMap: points stored per second, durable, through qstrrd's UploadMap stream (gRPC on
//   loopback, the checks and CRC-32 of every chunk, SQLite with synchronous=FULL), beside
//   BM_RawDiskWrite: the same bytes written to a file in the same folder with an fsync per chunk.
//   Target: at least 20 million points/s.
// - BM_DetectChanges: a 1,000,000-point scan against a 10,000,000-point reference (a floor with
//   objects), with the reference's index built (cold) and kept from the call before (warm),
//   beside BM_BuildOnly, the index alone. Target: under 2 s.
// - BM_ReportOpis/W: OPIs of 2,000 points reported per second among 10,000 entities, with their
//   relations and events derived and stored durably, by W workers at once (each its session,
//   batches of 100), beside BM_HullsOnly, the OPIs' solids alone (the least an OPI costs), and
//   BM_HullsCgal, the same solids by CGAL's convex_hull_3 (the hull before Quickhull).
//   Target: at least 5,000/s.
//
//   build/bin/ingest_bench [--benchmark_filter=...]
#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>

#include <atomic>
#include <cstring>
#include <filesystem>
#include <random>
#include <thread>

#include "benchmark/benchmark.h"
#include "grpcpp/grpcpp.h"
#include "geometry/internal/cgal_ops.h"
#include "geometry/shapes.h"
#include "ingest/change_detection.h"
#include "qstrr/v1/entity.grpc.pb.h"
#include "qstrr/v1/ingest.grpc.pb.h"
#include "bench/bench_util.h"
#include "server/server.h"

namespace {

constexpr int64_t kPoints = 20'000'000;

using qstrr::bench::FreshDir;
using qstrr::bench::StartServer;

// A chunk of `n` points (packed float32 xyz) and its CRC-32.
std::string ChunkBytes(int64_t n, int64_t first) {
  std::vector<float> xyz(3 * n);
  for (int64_t i = 0; i < n; ++i) {
    xyz[3 * i] = static_cast<float>((first + i) % 10000) * 0.01f;
    xyz[3 * i + 1] = static_cast<float>((first + i) / 10000) * 0.01f;
    xyz[3 * i + 2] = static_cast<float>(i % 7) * 0.1f;
  }
  std::string bytes(12 * n, '\0');
  std::memcpy(bytes.data(), xyz.data(), bytes.size());
  return bytes;
}

uint32_t Crc(const std::string& bytes) {
  return static_cast<uint32_t>(crc32(0, reinterpret_cast<const Bytef*>(bytes.data()),
                                     static_cast<uInt>(bytes.size())));
}

void BM_RawDiskWrite(benchmark::State& state) {
  const int64_t per = state.range(0);
  const std::string chunk = ChunkBytes(per, 0);
  for (auto _ : state) {
    state.PauseTiming();
    auto dir = FreshDir("raw_disk");
    const int fd = ::open((dir / "points.bin").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    state.ResumeTiming();
    for (int64_t done = 0; done < kPoints; done += per) {
      if (::write(fd, chunk.data(), chunk.size()) != static_cast<ssize_t>(chunk.size())) {
        state.SkipWithError("write failed");
        break;
      }
      ::fsync(fd);
    }
    state.PauseTiming();
    ::close(fd);
    std::filesystem::remove_all(dir);
    state.ResumeTiming();
  }
  state.counters["points_per_second"] =
      benchmark::Counter(static_cast<double>(kPoints) * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["MB_per_second"] = benchmark::Counter(
      12.0 * kPoints * state.iterations() / 1e6, benchmark::Counter::kIsRate);
}

void BM_UploadMap(benchmark::State& state) {
  const int64_t per = state.range(0);
  const int chunks = static_cast<int>(kPoints / per);
  std::vector<std::string> bytes;
  uint32_t total = 0;
  for (int i = 0; i < chunks; ++i) {
    bytes.push_back(ChunkBytes(per, i * per));
    total = static_cast<uint32_t>(crc32_combine(total, Crc(bytes.back()),
                                                static_cast<z_off_t>(bytes.back().size())));
  }
  int run = 0;
  for (auto _ : state) {
    state.PauseTiming();
    auto dir = FreshDir("upload");
    auto server = StartServer(dir);
    if (!server.ok()) {
      state.SkipWithError(std::string(server.status().message()).c_str());
      return;
    }
    auto channel = server->channel;
    auto stub = qstrr::v1::IngestService::NewStub(channel);
    qstrr::v1::WorkerSession session;
    {
      grpc::ClientContext ctx;
      qstrr::v1::RegisterWorkerRequest req;
      req.set_worker_id("mapper");
      req.set_robot_id("robot");
      req.set_map_frame("map");
      stub->RegisterWorker(&ctx, req, &session);
    }
    std::vector<qstrr::v1::MapChunk> messages(chunks);
    for (int i = 0; i < chunks; ++i) {
      qstrr::v1::MapChunk& c = messages[i];
      c.set_session_id(session.session_id());
      c.set_seq(i + 1);
      c.set_upload_id("scan-" + std::to_string(run));
      c.set_index(i);
      c.set_xyz(bytes[i]);
      c.set_crc32(Crc(bytes[i]));
      if (i == 0) {
        auto* h = c.mutable_header();
        h->set_frame_id("map");
        h->mutable_acquisition_time()->set_seconds(1'800'000'000);
        h->set_point_count(kPoints);
        h->set_chunk_count(chunks);
        h->set_crc32(total);
      }
    }
    state.ResumeTiming();
    grpc::ClientContext ctx;
    auto stream = stub->UploadMap(&ctx);
    qstrr::v1::MapChunkAck ack;
    for (const auto& c : messages) {
      if (!stream->Write(c) || !stream->Read(&ack)) break;
    }
    stream->WritesDone();
    grpc::Status status = stream->Finish();
    state.PauseTiming();
    if (!status.ok() || ack.map_id().empty()) {
      state.SkipWithError(("upload: " + status.error_message()).c_str());
    }
    server->Stop(dir);
    ++run;
    state.ResumeTiming();
  }
  state.counters["points_per_second"] =
      benchmark::Counter(static_cast<double>(kPoints) * state.iterations(), benchmark::Counter::kIsRate);
}

// A floor of `n` points over 100 x 100 m with 50 boxes standing on it; the scan has 5 more.
std::vector<float> Scene(int64_t n, int boxes, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(0, 100), h(0, 1), side(0, 0.5);
  std::vector<float> xyz;
  xyz.reserve(3 * n);
  const int64_t on_boxes = n / 20;
  for (int64_t i = 0; i < n - on_boxes; ++i) xyz.insert(xyz.end(), {u(rng), u(rng), 0});
  std::mt19937 placement(1);  // the same boxes in reference and scan
  std::uniform_real_distribution<float> where(5, 95);
  for (int b = 0; b < boxes; ++b) {
    const float x = where(placement), y = where(placement);
    for (int64_t i = 0; i < on_boxes / boxes; ++i) {
      xyz.insert(xyz.end(), {x + side(rng), y + side(rng), h(rng) * 0.5f});
    }
  }
  return xyz;
}

void BM_DetectChanges(benchmark::State& state) {
  const bool warm = state.range(0) != 0;
  std::mt19937 rng(3);
  const std::vector<float> reference = Scene(10'000'000, 50, rng);
  std::vector<float> scan = Scene(1'000'000, 50, rng);
  std::uniform_real_distribution<float> u(0, 1);
  for (int b = 0; b < 5; ++b) {  // five new 0.4 m objects
    for (int i = 0; i < 2000; ++i) {
      scan.insert(scan.end(), {10.0f + 15 * b + 0.4f * u(rng), 50 + 0.4f * u(rng), 0.2f + 0.4f * u(rng)});
    }
  }
  qstrr::ingest::ChangeOptions options;
  auto grid = std::make_unique<qstrr::ingest::PointGrid>(reference, 0.1f);
  int64_t found = 0;
  for (auto _ : state) {
    if (!warm) grid = std::make_unique<qstrr::ingest::PointGrid>(reference, 0.1f);
    auto report = qstrr::ingest::DetectChanges(*grid, reference, scan, options);
    if (!report.ok()) {
      state.SkipWithError(std::string(report.status().message()).c_str());
      return;
    }
    found = static_cast<int64_t>(report->appeared.size());
  }
  state.counters["objects_found"] = static_cast<double>(found);
}

void BM_BuildOnly(benchmark::State& state) {
  std::mt19937 rng(3);
  const std::vector<float> reference = Scene(10'000'000, 50, rng);
  for (auto _ : state) {
    qstrr::ingest::PointGrid grid(reference, 0.1f);
    benchmark::DoNotOptimize(grid.size());
  }
}

// OPI reports of 2,000 points each, in batches of 100, among 10,000 entities (rooms and
// furniture, 1 m boxes on a 4 m grid), with their relations and events derived on arrival,
// beside the convex hulls of the same points alone (the least an OPI costs).
std::vector<std::string> OpiPoints(int count) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0, 0.4f), where(0, 396);
  std::vector<std::string> out;
  for (int i = 0; i < count; ++i) {
    const float x = where(rng), y = where(rng);
    std::vector<float> xyz;
    for (int k = 0; k < 2000; ++k) xyz.insert(xyz.end(), {x + u(rng), y + u(rng), 0.05f + u(rng)});
    std::string bytes(xyz.size() * 4, '\0');
    std::memcpy(bytes.data(), xyz.data(), bytes.size());
    out.push_back(std::move(bytes));
  }
  return out;
}

constexpr int kOpis = 2000;

void BM_ReportOpis(benchmark::State& state) {
  const int workers = static_cast<int>(state.range(0));
  const std::vector<std::string> opis = OpiPoints(kOpis);
  for (auto _ : state) {
    state.PauseTiming();
    auto dir = FreshDir("opis");
    auto server = StartServer(dir);
    if (!server.ok()) {
      state.SkipWithError(std::string(server.status().message()).c_str());
      return;
    }
    auto channel = server->channel;
    auto entities = qstrr::v1::EntityService::NewStub(channel);
    for (int i = 0; i < 10000; ++i) {
      grpc::ClientContext ctx;
      qstrr::v1::CreateEntityRequest req;
      req.mutable_entity()->set_id("thing-" + std::to_string(i));
      req.mutable_entity()->set_concept_name(i % 2 ? "Room" : "Cabinet");
      auto* box = req.mutable_entity()->mutable_shape()->mutable_box();
      box->mutable_min()->set_x((i % 100) * 4.0);
      box->mutable_min()->set_y((i / 100) * 4.0);
      box->mutable_max()->set_x((i % 100) * 4.0 + 1);
      box->mutable_max()->set_y((i / 100) * 4.0 + 1);
      box->mutable_max()->set_z(1);
      qstrr::v1::Entity out;
      entities->CreateEntity(&ctx, req, &out);
    }
    auto stub = qstrr::v1::IngestService::NewStub(channel);
    // Each worker its session and its share of the OPIs (every workers-th), in batches of 100.
    std::vector<std::vector<qstrr::v1::ReportOpisRequest>> batches(workers);
    for (int w = 0; w < workers; ++w) {
      qstrr::v1::WorkerSession session;
      grpc::ClientContext ctx;
      qstrr::v1::RegisterWorkerRequest req;
      req.set_worker_id("mapper-" + std::to_string(w));
      req.set_robot_id("robot-" + std::to_string(w));
      req.set_map_frame("map");
      stub->RegisterWorker(&ctx, req, &session);
      int64_t seq = 0;
      for (int k = w; k < kOpis; k += workers) {
        if (seq % 100 == 0) batches[w].emplace_back();
        auto* r = batches[w].back().add_reports();
        r->set_session_id(session.session_id());
        r->set_seq(++seq);
        r->set_label(k % 2 ? "backpack" : "suitcase");
        r->set_confidence(0.9f);
        r->set_xyz(opis[k]);
        r->mutable_observed()->set_seconds(1'800'000'000 + k);
      }
    }
    std::atomic<int64_t> events = 0;
    std::atomic<bool> failed = false;
    state.ResumeTiming();
    std::vector<std::thread> threads;
    for (int w = 0; w < workers; ++w) {
      threads.emplace_back([&, w] {
        for (const auto& req : batches[w]) {
          grpc::ClientContext ctx;
          qstrr::v1::ReportOpisResponse resp;
          if (auto st = stub->ReportOpis(&ctx, req, &resp); !st.ok()) {
            failed = true;
            return;
          }
          for (const auto& o : resp.outcomes()) events += o.events_size();
        }
      });
    }
    for (auto& t : threads) t.join();
    if (failed) {
      state.SkipWithError("a ReportOpis call failed");
      break;
    }
    state.PauseTiming();
    state.counters["events"] = static_cast<double>(events.load());
    server->Stop(dir);
    state.ResumeTiming();
  }
  state.counters["opis_per_second"] =
      benchmark::Counter(double{kOpis} * state.iterations(), benchmark::Counter::kIsRate);
}

// The points of an OPI as doubles, as ReportOpis reads them.
std::vector<Eigen::Vector3d> Points(const std::string& bytes) {
  std::vector<Eigen::Vector3d> points(bytes.size() / 12);
  for (std::size_t k = 0; k < points.size(); ++k) {
    float v[3];
    std::memcpy(v, bytes.data() + 12 * k, 12);
    points[k] = {v[0], v[1], v[2]};
  }
  return points;
}

// The solids alone: Quickhull (what ReportOpis uses) beside CGAL's convex_hull_3 (what it used
// before), each with the Solid (its SAT features) built.
void BM_HullsOnly(benchmark::State& state) {
  const std::vector<std::string> opis = OpiPoints(kOpis);
  for (auto _ : state) {
    for (const std::string& bytes : opis) {
      benchmark::DoNotOptimize(qstrr::geometry::MakeConvexHull(Points(bytes)));
    }
  }
  state.counters["opis_per_second"] =
      benchmark::Counter(double{kOpis} * state.iterations(), benchmark::Counter::kIsRate);
}

void BM_HullsCgal(benchmark::State& state) {
  const std::vector<std::string> opis = OpiPoints(kOpis);
  for (auto _ : state) {
    for (const std::string& bytes : opis) {
      benchmark::DoNotOptimize(qstrr::geometry::Solid(
          qstrr::geometry::Solid::Kind::kConvex,
          qstrr::geometry::internal::CgalConvexHullMesh(Points(bytes))));
    }
  }
  state.counters["opis_per_second"] =
      benchmark::Counter(double{kOpis} * state.iterations(), benchmark::Counter::kIsRate);
}

BENCHMARK(BM_RawDiskWrite)->Arg(1'000'000)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);
BENCHMARK(BM_UploadMap)->Arg(1'000'000)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);
BENCHMARK(BM_DetectChanges)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_BuildOnly)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_ReportOpis)->Arg(1)->Arg(2)->Arg(4)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);
BENCHMARK(BM_HullsOnly)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_HullsCgal)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace

int main(int argc, char** argv) {
  qstrr::server::TuneProcess();  // as qstrrd does
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
