// IFC import end to end, by stage: reading the file (IFC++ and its geometry), planning (the
// mapping, every mesh's check, the space boundaries' RCC-8) and the commit (one CreateEntities
// with the relations through qstrrd in process: validation, the store, the monitor). The KIT
// house (AC14-FZK-Haus.ifc, 2 storeys) is the baseline; taller buildings stack copies of the
// whole house at offsets of its height (state.range(0) copies: 2 storeys each), so their read
// stage is the house's read (one file) and the rest grows with them.
//
// Then the revisions, as `qstrr import ifc` makes them of the stored building: reading it back
// (every member with its shape, every relation), planning the revision, and (for a changed
// design: one element in ten relabelled, one piece of furniture in five taken out, with its
// relations ended) the ApplyChanges commit. The
// same design again must plan no change at all.
//
//   build/bin/ifc_import_bench [--benchmark_filter=...]
//
// Targets (issue 14): the house under 3 s; 50 storeys (about 2,900 entities) under 60 s.
#include <string>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "bench/bench_util.h"
#include "benchmark/benchmark.h"
#include "bim/import_plan.h"
#include "bim/read_ifc.h"
#include "bim/revision.h"
#include "clients/cli/command.h"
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
  double stored_s = 0, same_s = 0, changed_s = 0, apply_s = 0;
  int64_t entities = 0, relations = 0, changes = 0, updates = 0, deletions = 0, ended = 0;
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

    // The revisions: the same design, then a changed one, a second later.
    qstrr::cli::Context cli(absl::StrCat("127.0.0.1:", server->server->port()), false,
                            absl::Minutes(5));
    grpc::Status rpc;
    auto stored = qstrr::cli::ReadStoredBuilding(cli, "tower", &rpc);
    if (!stored.ok()) {
      state.SkipWithError(rpc.ok() ? std::string(stored.status().message()).c_str()
                                   : rpc.error_message().c_str());
      return;
    }
    absl::Time t4 = absl::Now();
    const qstrr::ontology::TimeNs revised_ns = 1'700'000'001'000'000'000;
    auto same = qstrr::bim::PlanRevision(*plan, *stored, "tower", revised_ns);
    if (!same.ok() || !same->empty()) {
      state.SkipWithError("the same design planned a change");
      return;
    }
    absl::Time t5 = absl::Now();
    qstrr::bim::ImportPlan next = *plan;
    std::vector<qstrr::ontology::Entity> kept;
    int furniture = 0;
    for (std::size_t i = 0; i < next.entities.size(); ++i) {
      qstrr::ontology::Entity& e = next.entities[i];
      if (e.concept_name == "Furniture" && ++furniture % 5 == 0) continue;  // taken out
      if (i % 10 == 0) e.label += " (revised)";
      kept.push_back(std::move(e));
    }
    next.entities = std::move(kept);
    auto changed = qstrr::bim::PlanRevision(next, *stored, "tower", revised_ns);
    if (!changed.ok()) {
      state.SkipWithError(std::string(changed.status().message()).c_str());
      return;
    }
    google::protobuf::Timestamp revised;
    revised.set_seconds(1'700'000'001);
    const auto apply = qstrr::cli::ToApplyChangesRequest(*changed, revised, revised_ns);
    absl::Time t6 = absl::Now();
    grpc::ClientContext apply_ctx;
    qstrr::v1::ApplyChangesResponse applied;
    if (grpc::Status s = stub->ApplyChanges(&apply_ctx, apply, &applied); !s.ok()) {
      state.SkipWithError(s.error_message().c_str());
      return;
    }
    absl::Time t7 = absl::Now();
    state.PauseTiming();
    read_s += absl::ToDoubleSeconds(t1 - t0);
    plan_s += absl::ToDoubleSeconds(t2 - t1);
    commit_s += absl::ToDoubleSeconds(t3 - t2);
    stored_s += absl::ToDoubleSeconds(t4 - t3);
    same_s += absl::ToDoubleSeconds(t5 - t4);
    changed_s += absl::ToDoubleSeconds(t6 - t5);
    apply_s += absl::ToDoubleSeconds(t7 - t6);
    entities = resp.entities_size();
    relations = resp.relations_size();
    changes = applied.entities_size() + applied.relations_size();
    updates = static_cast<int64_t>(changed->updates.size());
    deletions = static_cast<int64_t>(changed->deletions.size());
    ended = static_cast<int64_t>(changed->ends.size());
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
  state.counters["rev_read_s"] = stored_s / n;
  state.counters["rev_same_s"] = same_s / n;
  state.counters["rev_plan_s"] = changed_s / n;
  state.counters["rev_commit_s"] = apply_s / n;
  state.counters["rev_writes"] = static_cast<double>(changes);
  state.counters["rev_updated"] = static_cast<double>(updates);
  state.counters["rev_deleted"] = static_cast<double>(deletions);
  state.counters["rev_ended"] = static_cast<double>(ended);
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
