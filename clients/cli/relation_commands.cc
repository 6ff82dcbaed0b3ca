// qstrr relation ...: asserted relations between entities (RelationService).
#include <iostream>

#include "absl/strings/str_cat.h"
#include "clients/cli/command.h"
#include "absl/time/clock.h"
#include "clients/cli/output.h"
#include "clients/cli/shape_flags.h"
#include "clients/cli/values.h"
#include "qstrr/v1/relation.grpc.pb.h"

namespace qstrr::cli {
namespace {

using qstrr::v1::RelationAssertion;
using qstrr::v1::RelationService;

std::unique_ptr<RelationService::Stub> Stub(Context& ctx) {
  return RelationService::NewStub(ctx.channel());
}

// "[2026-12-12T08:00:00Z, -)": half-open, "-" for an open end.
std::string FormatInterval(const qstrr::v1::Interval& i) {
  return absl::StrCat("[", TimeOrDash(i.has_begin(), i.begin()), ", ",
                      TimeOrDash(i.has_end(), i.end()), ")");
}

int RunAssert(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  qstrr::v1::AssertRelationRequest req;
  RelationAssertion* a = req.mutable_assertion();
  a->set_subject_id(r.Positional(0));
  a->set_relation(r.Positional(1));
  a->set_object_id(r.Positional(2));
  if (auto t = r.Time("--from")) *a->mutable_valid()->mutable_begin() = *t;
  if (auto t = r.Time("--to")) *a->mutable_valid()->mutable_end() = *t;
  a->set_id(r.String("--id"));
  a->set_source(r.String("--source"));
  if (!r.ok()) return ctx.UsageError(r.status());
  RelationAssertion resp;
  auto stub = Stub(ctx);
  if (auto s = Call(ctx, *stub, &RelationService::Stub::AssertRelation, req, &resp); !s.ok()) {
    return ctx.RpcError(s);
  }
  if (ctx.json()) {
    PrintJson(resp, std::cout);
  } else {
    std::cout << "asserted " << resp.id() << ": " << resp.subject_id() << " " << resp.relation()
              << " " << resp.object_id() << " " << FormatInterval(resp.valid()) << " (recorded "
              << TimeOrDash(resp.record().has_record_time(), resp.record().record_time()) << ")\n";
  }
  return kExitOk;
}

int RunAttach(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  qstrr::v1::AssertRelationRequest req;
  RelationAssertion* a = req.mutable_assertion();
  a->set_subject_id(r.Positional(0));
  a->set_object_id(r.Positional(1));
  a->set_relation(r.String("--relation", "origins_locked"));
  if (auto t = r.Time("--from")) {
    *a->mutable_valid()->mutable_begin() = *t;
  } else if (auto now = ToTimestamp(absl::Now()); now.ok()) {
    *a->mutable_valid()->mutable_begin() = *now;
  }
  a->set_id(r.String("--id"));
  a->set_source(r.String("--source"));
  qstrr::v1::Attachment* at = a->mutable_attachment();
  std::vector<double> axis = r.Numbers("--axis", 3);
  std::vector<double> position = r.Numbers("--offset-position", 3);
  std::vector<double> orientation = r.Numbers("--offset-orientation", 4);
  if (!r.ok()) return ctx.UsageError(r.status());
  if (!axis.empty()) SetVector(axis, 0, at->mutable_axis());
  if (!position.empty() || !orientation.empty()) {
    qstrr::v1::Pose* offset = at->mutable_offset();
    if (!position.empty()) SetVector(position, 0, offset->mutable_position());
    if (!orientation.empty()) SetQuaternion(orientation, 0, offset->mutable_orientation());
  }
  RelationAssertion resp;
  auto stub = Stub(ctx);
  if (auto s = Call(ctx, *stub, &RelationService::Stub::AssertRelation, req, &resp); !s.ok()) {
    return ctx.RpcError(s);
  }
  if (ctx.json()) {
    PrintJson(resp, std::cout);
  } else {
    const qstrr::v1::Pose& o = resp.attachment().offset();
    std::cout << "attached " << resp.subject_id() << " to " << resp.object_id() << " by "
              << resp.relation() << " (" << resp.id() << "), offset "
              << FormatVector(o.position()) << " "
              << FormatQuaternion(o.has_orientation(), o.orientation()) << "\n";
  }
  return kExitOk;
}

int RunRetract(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  qstrr::v1::RetractRelationRequest req;
  req.set_id(r.Positional(0));
  if (!r.ok()) return ctx.UsageError(r.status());
  qstrr::v1::RetractRelationResponse resp;
  auto stub = Stub(ctx);
  if (auto s = Call(ctx, *stub, &RelationService::Stub::RetractRelation, req, &resp); !s.ok()) {
    return ctx.RpcError(s);
  }
  if (ctx.json()) {
    PrintJson(resp, std::cout);
  } else {
    std::cout << "retracted " << req.id() << " (recorded "
              << TimeOrDash(resp.has_record_time(), resp.record_time()) << ")\n";
  }
  return kExitOk;
}

int RunList(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  qstrr::v1::ListRelationsRequest req;
  req.set_entity_id(r.String("--entity"));
  req.set_building_id(r.String("--building"));
  req.set_relation(r.String("--relation"));
  if (auto t = r.Time("--from")) *req.mutable_window()->mutable_begin() = *t;
  if (auto t = r.Time("--to")) *req.mutable_window()->mutable_end() = *t;
  if (auto t = r.Time("--as-of")) *req.mutable_read()->mutable_as_of() = *t;
  req.set_include_retracted(r.Has("--include-retracted"));
  std::optional<int64_t> limit = r.Int("--limit", 1, INT64_MAX);
  if (!r.ok()) return ctx.UsageError(r.status());
  auto stub = Stub(ctx);
  qstrr::v1::ListRelationsResponse all;
  grpc::Status s = FetchAll(
      limit, 1000, r.String("--page-token"),
      [&](int32_t page_size, const std::string& token, qstrr::v1::ListRelationsResponse* page) {
        req.set_page_size(page_size);
        req.set_page_token(token);
        return Call(ctx, *stub, &RelationService::Stub::ListRelations, req, page);
      },
      [](qstrr::v1::ListRelationsResponse& resp) { return resp.mutable_assertions(); }, &all);
  if (!s.ok()) return ctx.RpcError(s);
  if (ctx.json()) {
    PrintJson(all, std::cout);
    return kExitOk;
  }
  std::vector<std::string> header = {"ID", "SUBJECT", "RELATION", "OBJECT", "FROM", "TO", "SOURCE"};
  if (req.include_retracted()) header.push_back("RETRACTED");
  Table table(header);
  for (const RelationAssertion& a : all.assertions()) {
    std::vector<std::string> row = {a.id(),
                                    a.subject_id(),
                                    a.relation(),
                                    a.object_id(),
                                    TimeOrDash(a.valid().has_begin(), a.valid().begin()),
                                    TimeOrDash(a.valid().has_end(), a.valid().end()),
                                    a.source().empty() ? "-" : a.source()};
    if (req.include_retracted()) row.push_back(TimeOrDash(a.has_retracted_at(), a.retracted_at()));
    table.Add(std::move(row));
  }
  table.Print(std::cout);
  return kExitOk;
}

}  // namespace

std::vector<CommandSpec> RelationCommands() {
  // A table, one command per entry.
  // clang-format off
  return {
      {"relation", "assert", "SUBJECT RELATION OBJECT", 3, 3,
       {{"--from", "T", "when it begins to hold", true},
        {"--to", "T", "when it ends (exclusive; default: still holds)"},
        {"--id", "ID", "the assertion's id (default: generated)"},
        {"--source", "SOURCE", "who asserts it (a tool, a user)"}},
       "assert a relation of the ontology between two entities over [--from, --to)", "", RunAssert},
      {"relation", "attach", "CHILD PARENT", 2, 2,
       {{"--relation", "R", "origins_locked (rigid, the default), free_rotation_around_axis (a "
                            "hinge), sliding (a slider), or a subrelation of one of them"},
        {"--axis", "x,y,z", "the hinge's or the slider's axis in the attachment frame"},
        {"--offset-position", "x,y,z", "the child's attachment frame in the parent's (default: "
                                       "where the child is now)"},
        {"--offset-orientation", "w,x,y,z", "its orientation (a unit quaternion)"},
        {"--from", "T", "when the attachment begins (default: now)"},
        {"--id", "ID", "the assertion's id (default: generated)"},
        {"--source", "SOURCE", "who asserts it"}},
       "attach CHILD to PARENT: from then on it moves with it",
       "The child (an entity without pose samples of its own) moves rigidly with its parent, or "
       "through a hinge or a slider whose values qstrr pose joint appends. Attachments form a "
       "tree: a cycle is refused, and an attachment cannot be retracted.", RunAttach},
      {"relation", "retract", "ID", 1, 1,
       {},
       "retract an assertion (history keeps it)", "", RunRetract},
      {"relation", "list", "", 0, 0,
       {{"--entity", "E", "assertions whose subject or object is E"},
        {"--building", "ID", "assertions whose subject or object belongs to building ID"},
        {"--relation", "R", "only R and its specialisations (P finds TPP)"},
        {"--from", "T", "only assertions that hold at some time at or after T"},
        {"--to", "T", "only assertions that hold at some time before T"},
        AsOfFlag(),
        {"--include-retracted", "", "also list retracted assertions, with when"},
        LimitFlag(),
        PageTokenFlag()},
       "list asserted relations, one a line",
       "With --json, prints one qstrr.v1.ListRelationsResponse holding the assertions of all "
       "the pages read.",
       RunList},
  };
  // clang-format on
}

}  // namespace qstrr::cli
