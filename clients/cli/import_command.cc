// qstrr import ifc: a building from an IFC file (bim/). The file is read here, in the client,
// never in qstrrd (a malformed or hostile file cannot take the service down); a new building goes
// to the server as one CreateEntities with its relations, a revision of a stored one as one
// ApplyChanges holding what changed (bim/revision.h): one transaction, all or nothing.
#include <iostream>
#include <string>
#include <variant>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/time/clock.h"
#include "bim/import_plan.h"
#include "bim/read_ifc.h"
#include "bim/revision.h"
#include "clients/cli/command.h"
#include "clients/cli/import_request.h"
#include "clients/cli/output.h"
#include "clients/cli/values.h"
#include "qstrr/v1/entity.grpc.pb.h"
#include "qstrr/v1/relation.grpc.pb.h"
#include "server/convert.h"

namespace qstrr::cli {
namespace {

constexpr int kMaxEntities = 10'000;  // CreateEntities' limit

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
  out << "relations: " << report.relations << " (doors hinged to their walls: " << report.hinges
      << ")\n";
  if (!report.unhinged.empty()) {
    out << "doors not hinged (no shape to turn): " << absl::StrJoin(report.unhinged, ", ") << "\n";
  }
  if (!report.hulls.empty()) {
    out << "convex hulls instead of meshes: " << report.hulls.size() << "\n";
    for (const auto& h : report.hulls) out << "  " << h.entity_id << ": " << h.reason << "\n";
  }
  if (!report.repaired.empty()) {
    out << "meshes repaired: " << report.repaired.size() << "\n";
    for (const auto& r : report.repaired) {
      out << "  " << r.entity_id << ": " << r.repairs << " (" << r.problem << ")\n";
    }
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

// An imported entity as a request carries it.
void EntityToProto(const ontology::Entity& e, v1::Entity* out) {
  out->set_id(e.id);
  out->set_concept_name(e.concept_name);
  out->set_label(e.label);
  out->set_building_id(e.building_id);
  if (e.placement) server::ToProto(*e.placement, out->mutable_placement());
  server::ToProto(e.attributes, out->mutable_attributes());
  if (!std::holds_alternative<std::monostate>(e.shape)) {
    server::ToProto(e.shape, out->mutable_shape());
  }
}

// An assertion of `a`'s subject, relation, object and source over [begin, end), for a request
// (no id: the server gives one).
void RelationToProto(ontology::RelationAssertion a, ontology::TimeNs begin,
                     std::optional<ontology::TimeNs> end, v1::RelationAssertion* out) {
  a.id.clear();
  a.valid = {begin, end};
  server::ToProto(a, out);
  out->clear_record();
}

// A failed call as a status of the same code that names the call.
absl::Status RpcFailure(absl::string_view method, const grpc::Status& rpc) {
  return absl::Status(static_cast<absl::StatusCode>(rpc.error_code()),
                      absl::StrCat(method, ": ", rpc.error_message()));
}

}  // namespace

absl::StatusOr<bim::StoredBuilding> ReadStoredBuilding(Context& ctx, const std::string& building,
                                                       grpc::Status* rpc) {
  auto entities = v1::EntityService::NewStub(ctx.channel());
  v1::ListEntitiesRequest list_entities;
  list_entities.set_building_id(building);
  v1::ListEntitiesResponse all_entities;
  *rpc = FetchAll(
      std::nullopt, 1000, "",
      [&](int32_t page_size, const std::string& token, v1::ListEntitiesResponse* page) {
        list_entities.set_page_size(page_size == 0 ? 1000 : page_size);
        list_entities.set_page_token(token);
        return Call(ctx, *entities, &v1::EntityService::Stub::ListEntities, list_entities, page);
      },
      [](v1::ListEntitiesResponse& resp) { return resp.mutable_entities(); }, &all_entities);
  if (!rpc->ok()) return RpcFailure("ListEntities", *rpc);
  auto relations = v1::RelationService::NewStub(ctx.channel());
  v1::ListRelationsRequest list_relations;
  list_relations.set_building_id(building);
  v1::ListRelationsResponse all_relations;
  *rpc = FetchAll(
      std::nullopt, 1000, "",
      [&](int32_t page_size, const std::string& token, v1::ListRelationsResponse* page) {
        list_relations.set_page_size(page_size == 0 ? 1000 : page_size);
        list_relations.set_page_token(token);
        return Call(ctx, *relations, &v1::RelationService::Stub::ListRelations, list_relations,
                    page);
      },
      [](v1::ListRelationsResponse& resp) { return resp.mutable_assertions(); }, &all_relations);
  if (!rpc->ok()) return RpcFailure("ListRelations", *rpc);

  bim::StoredBuilding stored;
  for (const v1::Entity& e : all_entities.entities()) {
    auto entity = server::FromProto(e);
    if (!entity.ok()) return entity.status();
    auto valid_from = server::FromProto(e.valid_from(), "valid_from");
    if (!valid_from.ok()) return valid_from.status();
    stored.entities.push_back({*std::move(entity), *valid_from, {0, e.record().version()}});
  }
  for (const v1::RelationAssertion& a : all_relations.assertions()) {
    auto assertion = server::FromProto(a);
    if (!assertion.ok()) return assertion.status();
    stored.relations.push_back(*std::move(assertion));
  }
  return stored;
}

namespace {

std::string Describe(const ontology::Entity& e) {
  return absl::StrCat(e.id, "  ", e.concept_name, " '", e.label, "'");
}

std::string Describe(const ontology::RelationAssertion& a) {
  return absl::StrCat(a.subject_id, " ", a.relation, " ", a.object_id);
}

void PrintRevision(const std::string& building, const google::protobuf::Timestamp& valid_time,
                   const bim::Revision& r, const bim::StoredBuilding& stored, std::ostream& out) {
  out << "revision of building " << building << " from " << FormatTimestamp(valid_time) << ": "
      << r.creates.size() << " created, " << r.updates.size() << " changed, "
      << r.deletions.size() << " deleted; relations: " << r.asserts.size() << " asserted, "
      << r.ends.size() << " ended\n";
  auto before = [&](const std::string& id) -> const ontology::Entity* {
    for (const auto& v : stored.entities) {
      if (v.entity.id == id) return &v.entity;
    }
    return nullptr;
  };
  for (const auto& e : r.creates) out << "  + " << Describe(e) << "\n";
  for (const auto& u : r.updates) {
    const ontology::Entity* was = before(u.entity.id);
    std::vector<std::string> what;
    for (const std::string& field : u.changed) {
      if (field == "label" && was != nullptr) {
        what.push_back(absl::StrCat("label '", was->label, "' -> '", u.entity.label, "'"));
      } else if (field == "concept_name" && was != nullptr) {
        what.push_back(absl::StrCat("concept ", was->concept_name, " -> ", u.entity.concept_name));
      } else {
        what.push_back(field);
      }
    }
    out << "  ~ " << Describe(u.entity) << ": " << absl::StrJoin(what, ", ") << "\n";
  }
  for (const auto& d : r.deletions) {
    const ontology::Entity* was = before(d.id);
    out << "  - " << (was != nullptr ? Describe(*was) : d.id) << "\n";
  }
  for (const auto& a : r.asserts) out << "  + relation " << Describe(a) << "\n";
  for (const auto& a : r.ends) out << "  - relation " << Describe(a) << " (" << a.id << ")\n";
}

}  // namespace

v1::ApplyChangesRequest ToApplyChangesRequest(const bim::Revision& r,
                                              const google::protobuf::Timestamp& valid_time,
                                              ontology::TimeNs valid_ns) {
  v1::ApplyChangesRequest req;
  *req.mutable_valid_time() = valid_time;
  for (const auto& e : r.creates) EntityToProto(e, req.add_entities()->mutable_create());
  for (const auto& u : r.updates) {
    v1::EntityChange* c = req.add_entities();
    EntityToProto(u.entity, c->mutable_update());
    c->set_expected_version(u.expected_version);
  }
  for (const auto& d : r.deletions) {
    v1::EntityChange* c = req.add_entities();
    c->set_delete_id(d.id);
    c->set_expected_version(d.expected_version);
  }
  for (const auto& a : r.asserts) RelationToProto(a, valid_ns, std::nullopt, req.add_relations());
  for (const auto& a : r.ends) {
    req.add_retractions(a.id);
    if (a.valid.begin >= valid_ns) continue;  // began at the revision: it never held
    RelationToProto(a, a.valid.begin, valid_ns, req.add_relations());
  }
  return req;
}

namespace {

int Revise(Context& ctx, const std::string& building, const bim::ImportPlan& plan,
           const google::protobuf::Timestamp& valid_time, bool dry_run) {
  auto valid_ns = server::FromProto(valid_time, "--valid-time");
  if (!valid_ns.ok()) return ctx.UsageError(valid_ns.status());
  grpc::Status rpc;
  auto stored = ReadStoredBuilding(ctx, building, &rpc);
  if (!rpc.ok()) return ctx.RpcError(rpc);
  if (!stored.ok()) {
    std::cerr << "qstrr: the stored building " << building << ": " << stored.status().message()
              << " (nothing sent)\n";
    return kExitRpcError;
  }
  auto revision = bim::PlanRevision(plan, *stored, building, *valid_ns);
  if (!revision.ok()) {
    std::cerr << "qstrr: " << revision.status().message() << " (nothing sent)\n";
    return kExitRpcError;
  }
  if (revision->empty()) {
    if (ctx.json()) {
      PrintJson(v1::ApplyChangesResponse(), std::cout);
    } else {
      std::cout << "no changes: building " << building << " is as the file describes it\n";
    }
    return kExitOk;
  }
  if (!ctx.json()) PrintRevision(building, valid_time, *revision, *stored, std::cout);
  if (dry_run) {
    if (!ctx.json()) std::cout << "dry run: nothing sent\n";
    return kExitOk;
  }
  const v1::ApplyChangesRequest req = ToApplyChangesRequest(*revision, valid_time, *valid_ns);
  auto stub = v1::EntityService::NewStub(ctx.channel());
  v1::ApplyChangesResponse resp;
  if (auto s = Call(ctx, *stub, &v1::EntityService::Stub::ApplyChanges, req, &resp); !s.ok()) {
    return ctx.RpcError(s);
  }
  if (ctx.json()) {
    PrintJson(resp, std::cout);
  } else {
    std::cout << "revised building " << building << ": " << resp.entities_size()
              << " entity versions and " << resp.relations_size() << " relation assertions written"
              << " at " << FormatTimestamp(resp.record_time()) << "\n";
  }
  return kExitOk;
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
  if (!valid_time) {
    auto now = ToTimestamp(absl::Now());
    if (!now.ok()) return ctx.UsageError(now.status());
    valid_time = *now;
  }
  // A building stored already is revised; a new one created.
  auto stub = v1::EntityService::NewStub(ctx.channel());
  v1::GetEntityRequest get;
  get.set_id(building);
  v1::Entity stored_building;
  grpc::Status found = Call(ctx, *stub, &v1::EntityService::Stub::GetEntity, get, &stored_building);
  if (found.ok()) return Revise(ctx, building, *plan, *valid_time, dry_run);
  if (found.error_code() != grpc::StatusCode::NOT_FOUND) {
    if (dry_run && found.error_code() == grpc::StatusCode::UNAVAILABLE) {
      if (!ctx.json()) {
        std::cout << "dry run: qstrrd at " << ctx.server()
                  << " is not reachable, so what the file changes in a stored building is not "
                     "shown; nothing sent\n";
      }
      return kExitOk;
    }
    return ctx.RpcError(found);
  }
  if (dry_run) {
    if (!ctx.json()) {
      std::cout << "dry run: building " << building << " is new; " << plan->entities.size()
                << " entities and " << plan->relations.size()
                << " relations would be created; nothing sent\n";
    }
    return kExitOk;
  }
  const v1::CreateEntitiesRequest req = ToCreateEntitiesRequest(*plan, *valid_time);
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
  // valid_time is a checked one (ArgReader::Time, ToTimestamp), so begin holds a value.
  const auto begin = server::FromProto(valid_time, "valid_time");
  for (const ontology::Entity& e : plan.entities) EntityToProto(e, req.add_entities());
  for (const ontology::RelationAssertion& a : plan.relations) {
    RelationToProto(a, begin.value_or(0), std::nullopt, req.add_relations());
  }
  return req;
}

std::vector<CommandSpec> ImportCommands() {
  return {
      {"import", "ifc", "FILE", 1, 1,
       {{"--building", "ID", "the id of the Building the file becomes", true},
        {"--valid-time", "T", "when it, or the revision, began to hold (default: now)"},
        {"--dry-run", "", "print what would be imported or changed; send nothing"}},
       "import a building from an IFC file (IFC2X3 or IFC4), or a revision of it, all or nothing",
       "The file is read by the client (IFC++). A new building is sent as one CreateEntities with "
       "its relations; for a building stored already, only what changed is sent, as one "
       "ApplyChanges (entities matched by GlobalId: new versions from --valid-time, deletions, "
       "relations asserted and ended), and the changes are printed; the same file twice changes "
       "nothing. Either is one transaction. Prints what was read: the entities by concept, the "
       "IFC classes left out, the elements whose meshes were repaired and how, those that got the "
       "convex hull of their points (open shells, meshes beyond repair) and why, and the space "
       "boundaries whose shapes are not EC. docs/bim.md has the mapping.",
       RunImportIfc},
  };
}

}  // namespace qstrr::cli
