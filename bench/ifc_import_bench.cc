// IFC import end to end, by stage: reading the file (IFC++ and its geometry), planning (the
// mapping, every mesh's check, the space boundaries' RCC-8) and the commit (one CreateEntities
// with the relations through qstrrd in process: validation, the store, the monitor). The KIT
// house (AC14-FZK-Haus.ifc, 2 storeys) is the baseline; taller buildings stack copies of the
// whole house at offsets of its height (state.range(0) copies: 2 storeys each), so their read
// stage is the house's read (one file) and the rest grows with them.
//
//   build/bin/ifc_import_bench [--benchmark_filter=...]
//
// Targets (issue 14): the house under 3 s; 50 storeys (about 2,900 entities) under 60 s.
#include <string>

#include "absl/time/clock.h"
#include "bench/bench_util.h"
#include "benchmark/benchmark.h"
#include "bim/import_plan.h"
#include "bim/read_ifc.h"
#include "clients/cli/import_request.h"
#include "grpcpp/grpcpp.h"
#include "qstrr/v1/entity.grpc.pb.h"

namespace {

constexpr char kHouse[] = "/usr/share/assimp/models/IFC/AC14-FZK-Haus.ifc";

// `copies` of the house stacked, each `height` above the one below (GlobalIds given a suffix).
qstrr::bim::IfcModel Stack(const qstrr::bim::IfcModel& house, int copies) {
  double top = 0;
  for (const auto& e : house.elements) {
    for (const auto& v : e.mesh.vertices) top = std::max(top, v.z());
  }
  qstrr::bim::IfcModel out = house;
  out.storeys.clear();
  out.elements.clear();
  out.containments.clear();
  out.aggregations.clear();
  out.voids.clear();
  out.fills.clear();
  out.space_boundaries.clear();
  for (int c = 0; c < copies; ++c) {
    const std::string suffix = c == 0 ? "" : "-" + std::to_string(c);
    auto id = [&](const std::string& gid) {
      return gid.empty() || gid == house.building.global_id ? gid : gid + suffix;
    };
    const double dz = c * top;
    for (auto s : house.storeys) {
      s.object.global_id = id(s.object.global_id);
      s.elevation += dz;
      out.storeys.push_back(std::move(s));
    }
    for (auto e : house.elements) {
      e.object.global_id = id(e.object.global_id);
      e.storey_id = id(e.storey_id);
      for (auto& v : e.mesh.vertices) v.z() += dz;
      out.elements.push_back(std::move(e));
    }
    for (auto r : house.containments) {
      r.structure_id = id(r.structure_id);
      for (auto& x : r.element_ids) x = id(x);
      out.containments.push_back(std::move(r));
    }
    for (auto r : house.aggregations) {
      r.whole_id = id(r.whole_id);
      for (auto& x : r.part_ids) x = id(x);
      out.aggregations.push_back(std::move(r));
    }
    for (auto r : house.voids) {
      r.element_id = id(r.element_id);
      r.opening_id = id(r.opening_id);
      out.voids.push_back(std::move(r));
    }
    for (auto r : house.fills) {
      r.opening_id = id(r.opening_id);
      r.element_id = id(r.element_id);
      out.fills.push_back(std::move(r));
    }
    for (auto r : house.space_boundaries) {
      r.space_id = id(r.space_id);
      r.element_id = id(r.element_id);
      out.space_boundaries.push_back(std::move(r));
    }
  }
  std::sort(out.storeys.begin(), out.storeys.end(),
            [](const auto& a, const auto& b) { return a.elevation < b.elevation; });
  return out;
}

void BM_ImportIfc(benchmark::State& state) {
  const int copies = static_cast<int>(state.range(0));
  double read_s = 0, plan_s = 0, commit_s = 0;
  int64_t entities = 0, relations = 0;
  for (auto _ : state) {
    state.PauseTiming();
    auto dir = qstrr::bench::FreshDir("ifc");
    auto server = qstrr::bench::StartServer(dir);
    if (!server.ok()) {
      state.SkipWithError(std::string(server.status().message()).c_str());
      return;
    }
    auto stub = qstrr::v1::EntityService::NewStub(server->channel);
    state.ResumeTiming();
    absl::Time t0 = absl::Now();
    auto house = qstrr::bim::ReadIfc(kHouse);
    if (!house.ok()) {
      state.SkipWithError(std::string(house.status().message()).c_str());
      return;
    }
    absl::Time t1 = absl::Now();
    auto plan = qstrr::bim::PlanImport(copies == 1 ? *house : Stack(*house, copies), "tower");
    if (!plan.ok()) {
      state.SkipWithError(std::string(plan.status().message()).c_str());
      return;
    }
    google::protobuf::Timestamp when;
    when.set_seconds(1'700'000'000);
    const auto request = qstrr::cli::ToCreateEntitiesRequest(*plan, when);
    absl::Time t2 = absl::Now();
    grpc::ClientContext ctx;
    qstrr::v1::CreateEntitiesResponse resp;
    if (grpc::Status s = stub->CreateEntities(&ctx, request, &resp); !s.ok()) {
      state.SkipWithError(s.error_message().c_str());
      return;
    }
    absl::Time t3 = absl::Now();
    state.PauseTiming();
    read_s += absl::ToDoubleSeconds(t1 - t0);
    plan_s += absl::ToDoubleSeconds(t2 - t1);
    commit_s += absl::ToDoubleSeconds(t3 - t2);
    entities = resp.entities_size();
    relations = resp.relations_size();
    server->Stop(dir);
    state.ResumeTiming();
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["storeys"] = 2.0 * copies;
  state.counters["entities"] = static_cast<double>(entities);
  state.counters["relations"] = static_cast<double>(relations);
  state.counters["read_s"] = read_s / n;
  state.counters["plan_s"] = plan_s / n;
  state.counters["commit_s"] = commit_s / n;
}

BENCHMARK(BM_ImportIfc)
    ->ArgName("copies")
    ->Arg(1)
    ->Arg(5)
    ->Arg(25)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
