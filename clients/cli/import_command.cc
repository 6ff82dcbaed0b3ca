// qstrr import ifc: a building from an IFC file (bim/). The file is read here, in the client,
// never in qstrrd (a malformed or hostile file cannot take the service down); the building goes
// to the server as one CreateEntities with its relations: one transaction, all or nothing.
#include <iostream>
#include <string>
#include <variant>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/time/clock.h"
#include "bim/import_plan.h"
#include "bim/read_ifc.h"
#include "clients/cli/command.h"
#include "clients/cli/import_request.h"
#include "clients/cli/output.h"
#include "clients/cli/values.h"
#include "qstrr/v1/entity.grpc.pb.h"

namespace qstrr::cli {
namespace {

constexpr int kMaxEntities = 10'000;  // CreateEntities' limit

void ToProto(const ontology::Shape& shape, v1::Shape* out) {
  if (const auto* m = std::get_if<ontology::MeshShape>(&shape)) {
    out->mutable_mesh()->mutable_vertices_f64()->Add(m->vertices.begin(), m->vertices.end());
    out->mutable_mesh()->mutable_indices()->Add(m->indices.begin(), m->indices.end());
  } else if (const auto* h = std::get_if<ontology::ConvexHullShape>(&shape)) {
    out->mutable_convex_hull()->mutable_points()->Add(h->points.begin(), h->points.end());
  } else if (const auto* b = std::get_if<ontology::BoxShape>(&shape)) {
    v1::Box* box = out->mutable_box();
    box->mutable_min()->set_x(b->min.x);
    box->mutable_min()->set_y(b->min.y);
    box->mutable_min()->set_z(b->min.z);
    box->mutable_max()->set_x(b->max.x);
    box->mutable_max()->set_y(b->max.y);
    box->mutable_max()->set_z(b->max.z);
  }
}

void PrintReport(const std::string& path, const bim::IfcModel& model,
                 const bim::ImportReport& report, std::ostream& out) {
  out << "read " << path << " (" << model.schema << "): building '"
      << (model.building.long_name.empty() ? model.building.name : model.building.long_name)
      << "', " << model.storeys.size() << " storeys, " << model.elements.size() << " elements\n";
  std::vector<std::string> parts;
  for (const auto& [concept_name, n] : report.entities_by_concept) {
    parts.push_back(absl::StrCat(concept_name, " ", n));
  }
  out << "entities: " << absl::StrJoin(parts, ", ") << "\n";
  parts.clear();
  for (const auto& [ifc_class, n] : report.skipped_by_class) {
    parts.push_back(absl::StrCat(ifc_class, " ", n));
  }
  if (!parts.empty()) out << "not imported: " << absl::StrJoin(parts, ", ") << "\n";
  out << "relations: " << report.relations << "\n";
  if (!report.hulls.empty()) {
    out << "convex hulls instead of meshes: " << report.hulls.size() << "\n";
    for (const auto& h : report.hulls) out << "  " << h.entity_id << ": " << h.reason << "\n";
  }
  if (!report.without_shape.empty()) {
    out << "without a shape (no geometry): " << absl::StrJoin(report.without_shape, ", ") << "\n";
  }
  out << "space boundaries checked against the shapes: " << report.boundaries_checked
      << ", not EC: " << report.boundary_mismatches.size() << "\n";
  for (const auto& b : report.boundary_mismatches) {
    out << "  " << b.space_id << " bounded_by " << b.element_id << ": " << b.relation << "\n";
  }
}

int RunImportIfc(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  const std::string path = r.Positional(0);
  const std::string building = r.String("--building");
  std::optional<google::protobuf::Timestamp> valid_time = r.Time("--valid-time");
  const bool dry_run = r.Has("--dry-run");
  if (!r.ok()) return ctx.UsageError(r.status());
  auto model = bim::ReadIfc(path);
  if (!model.ok()) {
    std::cerr << "qstrr: " << path << ": " << model.status().message() << " (nothing sent)\n";
    return kExitUsage;
  }
  auto plan = bim::PlanImport(*model, building);
  if (!plan.ok()) {
    std::cerr << "qstrr: " << plan.status().message() << " (nothing sent)\n";
    return kExitUsage;
  }
  if (!ctx.json()) PrintReport(path, *model, plan->report, std::cout);
  if (static_cast<int>(plan->entities.size()) > kMaxEntities) {
    std::cerr << "qstrr: " << path << ": " << plan->entities.size()
              << " entities, more than one transaction takes (" << kMaxEntities
              << ") (nothing sent)\n";
    return kExitUsage;
  }
  if (dry_run) {
    if (!ctx.json()) std::cout << "dry run: nothing sent\n";
    return kExitOk;
  }
  if (!valid_time) {
    auto now = ToTimestamp(absl::Now());
    if (!now.ok()) return ctx.UsageError(now.status());
    valid_time = *now;
  }
  const v1::CreateEntitiesRequest req = ToCreateEntitiesRequest(*plan, *valid_time);
  auto stub = v1::EntityService::NewStub(ctx.channel());
  v1::CreateEntitiesResponse resp;
  if (auto s = Call(ctx, *stub, &v1::EntityService::Stub::CreateEntities, req, &resp); !s.ok()) {
    return ctx.RpcError(s);
  }
  if (ctx.json()) {
    PrintJson(resp, std::cout);
  } else {
    std::cout << "imported " << resp.entities_size() << " entities and " << resp.relations_size()
              << " relations into building " << building << "\n";
  }
  return kExitOk;
}

}  // namespace

v1::CreateEntitiesRequest ToCreateEntitiesRequest(const bim::ImportPlan& plan,
                                                  const google::protobuf::Timestamp& valid_time) {
  v1::CreateEntitiesRequest req;
  *req.mutable_valid_time() = valid_time;
  for (const ontology::Entity& e : plan.entities) {
    v1::Entity* out = req.add_entities();
    out->set_id(e.id);
    out->set_concept_name(e.concept_name);
    out->set_label(e.label);
    out->set_building_id(e.building_id);
    if (!std::holds_alternative<std::monostate>(e.shape)) ToProto(e.shape, out->mutable_shape());
  }
  for (const ontology::RelationAssertion& a : plan.relations) {
    v1::RelationAssertion* out = req.add_relations();
    out->set_subject_id(a.subject_id);
    out->set_relation(a.relation);
    out->set_object_id(a.object_id);
    out->set_source(a.source);
    *out->mutable_valid()->mutable_begin() = valid_time;
  }
  return req;
}

std::vector<CommandSpec> ImportCommands() {
  return {
      {"import", "ifc", "FILE", 1, 1,
       {{"--building", "ID", "the id of the Building the file becomes", true},
        {"--valid-time", "T", "when it began to exist (default: now)"},
        {"--dry-run", "", "read the file and print what would be imported; send nothing"}},
       "import a building from an IFC file (IFC2X3 or IFC4), all or nothing",
       "The file is read by the client (IFC++), and the building sent as one CreateEntities with "
       "its relations: one transaction. Prints what was read and imported: the entities by "
       "concept, the IFC classes left out, the elements that got the convex hull of their points "
       "(open shells) and the space boundaries whose shapes are not EC. docs/bim.md has the "
       "mapping.",
       RunImportIfc},
  };
}

}  // namespace qstrr::cli
