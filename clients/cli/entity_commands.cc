// qstrr entity ...: the instance base's entities (EntityService).
#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/numbers.h"
#include "clients/cli/command.h"
#include "clients/cli/entity_jsonl.h"
#include "clients/cli/output.h"
#include "clients/cli/shape_flags.h"
#include "clients/cli/values.h"
#include "qstrr/v1/entity.grpc.pb.h"

namespace qstrr::cli {
namespace {

using qstrr::v1::Entity;
using qstrr::v1::EntityService;

std::unique_ptr<EntityService::Stub> Stub(Context& ctx) {
  return EntityService::NewStub(ctx.channel());
}

std::string Recorded(const qstrr::v1::RecordInfo& record) {
  return TimeOrDash(record.has_record_time(), record.record_time());
}

std::string OrDash(const std::string& s) { return s.empty() ? "-" : s; }

void PrintEntity(const Entity& e, std::ostream& out) {
  Table t({"id", e.id()});
  t.Add({"concept", e.concept_name()});
  t.Add({"type", QualitativeTypeName(e.qualitative_type())});
  t.Add({"label", OrDash(e.label())});
  if (!e.building_id().empty()) t.Add({"building", e.building_id()});
  if (e.has_placement()) {
    const auto& p = e.placement();
    t.Add({"placement", absl::StrCat("at ", FormatVector(p.position()), ", orientation ",
                                     FormatDouble(p.orientation().w()), ",",
                                     FormatDouble(p.orientation().x()), ",",
                                     FormatDouble(p.orientation().y()), ",",
                                     FormatDouble(p.orientation().z()))});
  }
  t.Add({"valid from", TimeOrDash(e.has_valid_from(), e.valid_from())});
  t.Add({"version", absl::StrCat(e.record().version(), " (recorded ", Recorded(e.record()), ")")});
  t.Add({"shape", ShapeSummary(e.shape())});
  const qstrr::v1::PhysicalAttributes& a = e.attributes();
  if (a.has_mass()) t.Add({"mass", FormatDouble(a.mass())});
  if (a.has_center_of_mass()) t.Add({"center of mass", FormatVector(a.center_of_mass())});
  if (a.inertia_size() > 0) {
    std::vector<std::string> values;
    for (double v : a.inertia()) values.push_back(FormatDouble(v));
    t.Add({"inertia", absl::StrJoin(values, ",")});
  }
  if (!a.material().empty()) t.Add({"material", a.material()});
  if (a.has_friction()) t.Add({"friction", FormatDouble(a.friction())});
  if (a.has_restitution()) t.Add({"restitution", FormatDouble(a.restitution())});
  if (a.has_opaque()) t.Add({"opaque", a.opaque() ? "true" : "false"});
  t.Print(out);
}

// Prints one entity response: JSON, or the key-value block.
int PrintOne(Context& ctx, const Entity& e) {
  if (ctx.json()) {
    PrintJson(e, std::cout);
  } else {
    PrintEntity(e, std::cout);
  }
  return kExitOk;
}

// A new mass without a new inertia: the inertia tensor of the same body at the new mass. The
// tensor is linear in the mass at a given shape and mass distribution, so the stored one is
// scaled by new / old; without an old mass it is dropped, and the server derives it from the
// shape again (as on create). The centre of mass does not depend on the mass.
void RescaleInertia(const qstrr::v1::PhysicalAttributes& old, bool inertia_given,
                    qstrr::v1::PhysicalAttributes* updated) {
  if (inertia_given || !updated->has_mass() || updated->inertia_size() == 0) return;
  if (old.has_mass() && old.mass() == updated->mass()) return;
  if (!old.has_mass() || old.mass() <= 0) {
    updated->clear_inertia();
    return;
  }
  const double scale = updated->mass() / old.mass();
  for (double& v : *updated->mutable_inertia()) v *= scale;
}

int RunCreate(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  qstrr::v1::CreateEntityRequest req;
  Entity* e = req.mutable_entity();
  e->set_concept_name(r.String("--concept"));
  e->set_id(r.String("--id"));
  e->set_label(r.String("--label"));
  e->set_building_id(r.String("--building"));
  const std::vector<double> at = r.Numbers("--placement", 3);
  const std::vector<double> turned = r.Numbers("--placement-orientation", 4);
  if (!at.empty() || !turned.empty()) {
    qstrr::v1::Pose* p = e->mutable_placement();
    if (!at.empty()) {
      p->mutable_position()->set_x(at[0]);
      p->mutable_position()->set_y(at[1]);
      p->mutable_position()->set_z(at[2]);
    }
    p->mutable_orientation()->set_w(turned.empty() ? 1 : turned[0]);
    if (!turned.empty()) {
      p->mutable_orientation()->set_x(turned[1]);
      p->mutable_orientation()->set_y(turned[2]);
      p->mutable_orientation()->set_z(turned[3]);
    }
  }
  ReadShapeFlags(r, e->mutable_shape());
  if (!ReadAttributeFlags(r, e->mutable_attributes())) e->clear_attributes();
  if (auto t = r.Time("--valid-time")) *req.mutable_valid_time() = *t;
  if (!r.ok()) return ctx.UsageError(r.status());
  if (e->shape().kind_case() == qstrr::v1::Shape::KIND_NOT_SET) {
    e->clear_shape();
  }
  Entity resp;
  auto stub = Stub(ctx);
  if (auto s = Call(ctx, *stub, &EntityService::Stub::CreateEntity, req, &resp); !s.ok()) {
    return ctx.RpcError(s);
  }
  return PrintOne(ctx, resp);
}

// The entity a refused batch's error names: "entities[K]...".
const std::regex kEntityItem(R"(entities\[(\d+)\])");

// Reads the whole file first (a line that does not parse sends nothing), then creates the
// entities in batches, each one CreateEntities call: all or nothing per batch.
int RunImport(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  const std::string path = r.Positional(0);
  const std::string name = path == "-" ? "<stdin>" : path;
  const int64_t batch_size = r.Int("--batch", 1, 10000).value_or(1000);
  qstrr::v1::CreateEntitiesRequest prototype;
  if (auto t = r.Time("--valid-time")) *prototype.mutable_valid_time() = *t;
  std::ifstream file;
  if (r.ok() && path != "-") {
    file.open(path);
    if (!file) r.Fail(absl::StrCat("cannot open ", path));
  }
  if (!r.ok()) return ctx.UsageError(r.status());
  std::istream& in = path == "-" ? std::cin : file;
  const std::string mesh_dir =
      path == "-" ? "" : std::filesystem::path(path).parent_path().string();

  std::vector<Entity> entities;
  std::vector<int> lines;  // the line of each entity
  std::string text;
  for (int number = 1; std::getline(in, text); ++number) {
    Entity e;
    absl::StatusOr<bool> parsed = ParseEntityLine(text, mesh_dir, &e);
    if (!parsed.ok()) {
      std::cerr << "qstrr: " << name << ":" << number << ": " << parsed.status().message()
                << " (nothing sent)\n";
      return kExitUsage;
    }
    if (!*parsed) continue;
    entities.push_back(std::move(e));
    lines.push_back(number);
  }
  if (in.bad()) {
    std::cerr << "qstrr: cannot read " << name << " (nothing sent)\n";
    return kExitUsage;
  }

  auto stub = Stub(ctx);
  qstrr::v1::CreateEntitiesResponse all;
  int64_t batches = 0;
  for (size_t begin = 0; begin < entities.size(); begin += batch_size) {
    const size_t end = std::min(entities.size(), begin + static_cast<size_t>(batch_size));
    qstrr::v1::CreateEntitiesRequest req = prototype;
    for (size_t i = begin; i < end; ++i) *req.add_entities() = std::move(entities[i]);
    qstrr::v1::CreateEntitiesResponse resp;
    if (auto s = Call(ctx, *stub, &EntityService::Stub::CreateEntities, req, &resp); !s.ok()) {
      if (begin > 0) {
        std::cerr << "qstrr: created " << begin << " entities (lines " << lines.front() << "-"
                  << lines[begin - 1] << ") in " << batches << " batch"
                  << (batches == 1 ? "" : "es") << "; not the rest\n";
      }
      const std::vector<int> batch_lines(lines.begin() + begin, lines.begin() + end);
      return ctx.RpcError(grpc::Status(
          s.error_code(),
          s.error_message() + WhereInInput(s.error_message(), kEntityItem, batch_lines, name)));
    }
    ++batches;
    for (Entity& e : *resp.mutable_entities()) *all.add_entities() = std::move(e);
  }
  if (ctx.json()) {
    PrintJson(all, std::cout);
  } else {
    std::cout << "created " << all.entities_size() << " entit"
              << (all.entities_size() == 1 ? "y" : "ies") << " in " << batches << " batch"
              << (batches == 1 ? "" : "es") << "\n";
  }
  return kExitOk;
}

int RunUpdate(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  qstrr::v1::UpdateEntityRequest req;
  Entity* e = req.mutable_entity();
  e->set_id(r.Positional(0));
  auto* mask = req.mutable_update_mask();
  if (r.Has("--concept")) {
    e->set_concept_name(r.String("--concept"));
    mask->add_paths("concept_name");
  }
  if (r.Has("--label")) {
    e->set_label(r.String("--label"));
    mask->add_paths("label");
  }
  if (r.Has("--building")) {
    e->set_building_id(r.String("--building"));
    mask->add_paths("building_id");
  }
  if (ReadShapeFlags(r, e->mutable_shape())) mask->add_paths("shape");
  qstrr::v1::PhysicalAttributes attrs;
  bool has_attrs = ReadAttributeFlags(r, &attrs);
  if (auto t = r.Time("--valid-time")) *req.mutable_valid_time() = *t;
  if (r.ok() && mask->paths().empty() && !has_attrs) {
    r.Fail(
        "nothing to update: give --concept, --label, --building, a shape flag or an attribute "
        "flag");
  }
  if (!r.ok()) return ctx.UsageError(r.status());
  if (e->shape().kind_case() == qstrr::v1::Shape::KIND_NOT_SET) {
    e->clear_shape();
  }
  auto stub = Stub(ctx);
  if (has_attrs) {
    // The mask replaces the attributes as a group: start from the stored ones so that the
    // attributes not given on the command line stay.
    qstrr::v1::GetEntityRequest get;
    get.set_id(e->id());
    Entity current;
    if (auto s = Call(ctx, *stub, &EntityService::Stub::GetEntity, get, &current); !s.ok()) {
      return ctx.RpcError(s);
    }
    *e->mutable_attributes() = current.attributes();
    ReadAttributeFlags(r, e->mutable_attributes());
    RescaleInertia(current.attributes(), r.Has("--inertia"), e->mutable_attributes());
    mask->add_paths("attributes");
  }
  Entity resp;
  if (auto s = Call(ctx, *stub, &EntityService::Stub::UpdateEntity, req, &resp); !s.ok()) {
    return ctx.RpcError(s);
  }
  return PrintOne(ctx, resp);
}

int RunDelete(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  qstrr::v1::DeleteEntityRequest req;
  req.set_id(r.Positional(0));
  if (auto t = r.Time("--valid-time")) *req.mutable_valid_time() = *t;
  if (!r.ok()) return ctx.UsageError(r.status());
  qstrr::v1::DeleteEntityResponse resp;
  auto stub = Stub(ctx);
  if (auto s = Call(ctx, *stub, &EntityService::Stub::DeleteEntity, req, &resp); !s.ok()) {
    return ctx.RpcError(s);
  }
  if (ctx.json()) {
    PrintJson(resp, std::cout);
  } else {
    std::cout << "deleted " << req.id() << " (version " << resp.record().version() << ", recorded "
              << Recorded(resp.record()) << ")\n";
  }
  return kExitOk;
}

int RunCorrectFrom(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  qstrr::v1::CorrectValidFromRequest req;
  req.set_id(r.Positional(0));
  if (auto t = r.Time("--valid-time")) *req.mutable_valid_from() = *t;
  if (!r.ok()) return ctx.UsageError(r.status());
  if (!req.has_valid_from()) return ctx.UsageError(absl::InvalidArgumentError("--valid-time is required"));
  Entity resp;
  auto stub = Stub(ctx);
  if (auto s = Call(ctx, *stub, &EntityService::Stub::CorrectValidFrom, req, &resp); !s.ok()) {
    return ctx.RpcError(s);
  }
  return PrintOne(ctx, resp);
}

int RunGet(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  qstrr::v1::GetEntityRequest req;
  req.set_id(r.Positional(0));
  if (auto t = r.Time("--at")) *req.mutable_valid_time() = *t;
  if (auto t = r.Time("--as-of")) *req.mutable_read()->mutable_as_of() = *t;
  if (!r.ok()) return ctx.UsageError(r.status());
  Entity resp;
  auto stub = Stub(ctx);
  if (auto s = Call(ctx, *stub, &EntityService::Stub::GetEntity, req, &resp); !s.ok()) {
    return ctx.RpcError(s);
  }
  return PrintOne(ctx, resp);
}

int RunList(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  qstrr::v1::ListEntitiesRequest req;
  req.set_concept_name(r.String("--concept"));
  req.set_building_id(r.String("--building"));
  if (auto t = r.Time("--at")) *req.mutable_valid_time() = *t;
  if (auto t = r.Time("--as-of")) *req.mutable_read()->mutable_as_of() = *t;
  req.set_without_shapes(r.Has("--without-shapes"));
  std::optional<int64_t> limit = r.Int("--limit", 1, INT64_MAX);
  if (!r.ok()) return ctx.UsageError(r.status());
  auto stub = Stub(ctx);
  qstrr::v1::ListEntitiesResponse all;
  grpc::Status s = FetchAll(
      limit, 1000, r.String("--page-token"),
      [&](int32_t page_size, const std::string& token, qstrr::v1::ListEntitiesResponse* page) {
        req.set_page_size(page_size);
        req.set_page_token(token);
        return Call(ctx, *stub, &EntityService::Stub::ListEntities, req, page);
      },
      [](qstrr::v1::ListEntitiesResponse& resp) { return resp.mutable_entities(); }, &all);
  if (!s.ok()) return ctx.RpcError(s);
  if (ctx.json()) {
    PrintJson(all, std::cout);
    return kExitOk;
  }
  Table table({"ID", "CONCEPT", "TYPE", "LABEL", "VALID_FROM", "VERSION", "SHAPE"});
  for (const Entity& e : all.entities()) {
    table.Add({e.id(), e.concept_name(), QualitativeTypeName(e.qualitative_type()),
               OrDash(e.label()), TimeOrDash(e.has_valid_from(), e.valid_from()),
               absl::StrCat(e.record().version()),
               req.without_shapes() ? "(left out)" : ShapeSummary(e.shape())});
  }
  table.Print(std::cout);
  return kExitOk;
}

int RunHistory(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  qstrr::v1::GetEntityHistoryRequest req;
  req.set_id(r.Positional(0));
  if (auto t = r.Time("--as-of")) *req.mutable_read()->mutable_as_of() = *t;
  if (!r.ok()) return ctx.UsageError(r.status());
  qstrr::v1::GetEntityHistoryResponse resp;
  auto stub = Stub(ctx);
  if (auto s = Call(ctx, *stub, &EntityService::Stub::GetEntityHistory, req, &resp); !s.ok()) {
    return ctx.RpcError(s);
  }
  if (ctx.json()) {
    PrintJson(resp, std::cout);
    return kExitOk;
  }
  Table table({"VERSION", "RECORDED", "VALID_FROM", "STATE", "CONCEPT", "LABEL", "SHAPE"});
  for (const auto& v : resp.versions()) {
    const Entity& e = v.entity();
    table.Add({absl::StrCat(e.record().version()), Recorded(e.record()),
               TimeOrDash(e.has_valid_from(), e.valid_from()), v.deleted() ? "deleted" : "live",
               e.concept_name(), OrDash(e.label()), ShapeSummary(e.shape())});
  }
  table.Print(std::cout);
  return kExitOk;
}

std::vector<FlagSpec> Concat(std::vector<FlagSpec> a, const std::vector<FlagSpec>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

}  // namespace

std::vector<CommandSpec> EntityCommands() {
  const FlagSpec at = {"--at", "T", "the entity as it was at valid time T (default: latest)"};
  const std::string shapes_doc =
      "Shapes (one of the shape flags): numbers are comma-separated. --extrude takes polygons "
      "separated by '|', the rings of a polygon by ';' (the outer ring first, then its holes), "
      "points by ',' and x from y by a blank:\n"
      "  --extrude \"0 0, 4 0, 4 3, 0 3; 1 1, 2 1, 2 2 | 5 0, 6 0, 6 1\" --z 0,2.5\n"
      "--mesh reads an OFF, PLY or OBJ mesh file; --shape-json a qstrr.v1.Shape such as\n"
      "  {\"box\": {\"min\": {\"x\": 0}, \"max\": {\"x\": 1, \"y\": 1, \"z\": 1}}}";
  // A table, one command per entry.
  // clang-format off
  return {
      {"entity", "create", "", 0, 0,
       Concat(Concat({{"--concept", "C", "the entity's concept", true},
                      {"--id", "ID", "the id ([A-Za-z0-9_.:-], at most 128; default: generated)"},
                      {"--label", "LABEL", "the semantic label"},
                      {"--building", "ID", "the Building it belongs to (default: the default "
                                           "building)"},
                      {"--placement", "x,y,z", "a Building's placement on the site: where its "
                                               "frame's origin is (default: the site's)"},
                      {"--placement-orientation", "w,x,y,z",
                       "a Building's orientation on the site (default: the site's axes)"},
                      {"--valid-time", "T", "when it began to exist (default: now)"}},
                     ShapeFlags()),
              AttributeFlags()),
       "create an entity and print it", shapes_doc, RunCreate},
      {"entity", "import", "FILE|-", 1, 1,
       {{"--batch", "N", "entities per request, each all or nothing (default 1000, at most 10000)"},
        {"--valid-time", "T", "when they began to exist (default: now)"}},
       "create the entities of a JSON-lines file, in batches",
       "One entity a line, a JSON object: \"id\", \"concept\" (required), \"label\", "
       "\"building\", one shape "
       "(\"box\": [minx,miny,minz,maxx,maxy,maxz], \"oriented_box\": [cx,cy,cz,qw,qx,qy,qz,hx,hy,"
       "hz], \"mesh\": \"FILE\" relative to the file's folder, or \"shape\": a qstrr.v1.Shape), "
       "\"mass\", \"center_of_mass\", \"inertia\", \"material\", \"friction\", "
       "\"restitution\", \"opaque\" (true or false). Blank lines and lines starting with '#' "
       "are skipped:\n"
       "  {\"id\": \"room-1\", \"concept\": \"Room\", \"box\": [0, 0, 0, 4, 3, 2.5]}\n"
       "The whole file is read first: a line that does not parse sends nothing (exit 2, naming "
       "FILE:LINE). Each batch is one CreateEntities call, created in one transaction; a refused "
       "batch creates nothing, the batches before it stay. Prints the count (--json: one "
       "qstrr.v1.CreateEntitiesResponse with every entity created).",
       RunImport},
      {"entity", "update", "ID", 1, 1,
       Concat(Concat({{"--concept", "C", "a new concept"},
                      {"--label", "LABEL", "a new label"},
                      {"--building", "ID", "the Building it moves to at the valid time ('' the "
                                           "default building)"},
                      {"--valid-time", "T", "when the new version began to hold (default: now)"}},
                     ShapeFlags()),
              AttributeFlags()),
       "change the concept, label, building, shape or attributes given, and print the new "
       "version",
       "Only the groups given change (the update mask). Attribute flags change the attributes "
       "named and keep the others: the client reads the stored attributes first. --building "
       "moves the entity to another building from the valid time on: its poses from then on "
       "are in that building's frame, and its relations with the building it leaves end then "
       "(onLeave), those with the one it enters begin (onEnter).\n" +
           shapes_doc,
       RunUpdate},
      {"entity", "delete", "ID", 1, 1,
       {{"--valid-time", "T", "when it ceased to exist (default: now)"}},
       "delete an entity (a tombstone: its history stays)", "", RunDelete},
      {"entity", "correct-from", "ID", 1, 1,
       {{"--valid-time", "T", "when it really began to exist: before its present beginning"}},
       "correct when an entity began to exist to an earlier time (a new version; what follows "
       "from it is derived again)",
       "", RunCorrectFrom},
      {"entity", "get", "ID", 1, 1, {at, AsOfFlag()}, "print one entity", "", RunGet},
      {"entity", "list", "", 0, 0,
       {{"--concept", "C", "only entities of C or a subconcept"},
        {"--building", "ID", "only the entities of building ID, and the building"},
        {"--at", "T", "the entities that existed at valid time T (default: now)"},
        AsOfFlag(),
        {"--without-shapes", "", "leave the shapes out (they can be large)"},
        LimitFlag(),
        PageTokenFlag()},
       "list entities, one a line",
       "With --json, prints one qstrr.v1.ListEntitiesResponse holding the entities of all the "
       "pages read.",
       RunList},
      {"entity", "history", "ID", 1, 1,
       {AsOfFlag()},
       "list the versions of an entity, oldest first, tombstones included", "", RunHistory},
  };
  // clang-format on
}

}  // namespace qstrr::cli
