// qstrr reason check|infer|inferred|related: the ReasoningService at a valid time (the server's
// knowledge base; `reason close` and `reason solve` in reason_commands.cc work on files alone).
#include <iostream>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "clients/cli/command.h"
#include "clients/cli/output.h"
#include "clients/cli/values.h"
#include "qstrr/v1/reasoning.grpc.pb.h"

namespace qstrr::cli {
namespace {

using qstrr::v1::ReasoningService;

std::unique_ptr<ReasoningService::Stub> Stub(Context& ctx) {
  return ReasoningService::NewStub(ctx.channel());
}

std::vector<FlagSpec> ContextFlags(std::vector<FlagSpec> more = {}) {
  std::vector<FlagSpec> flags = {
      {"--at", "T", "the valid time asked about (default: now)"},
      AsOfFlag(),
      {"--tolerance", "M",
       "metres within which measured relations judge contact (default 0: exact)"},
      {"--entities", "A,B,...", "entities that take part besides those the assertions name"}};
  flags.insert(flags.end(), more.begin(), more.end());
  return flags;
}

void ReadContext(ArgReader& r, qstrr::v1::ReasoningContext* c) {
  if (auto t = r.Time("--at")) *c->mutable_valid_time() = *t;
  if (auto t = r.Time("--as-of")) *c->mutable_read()->mutable_as_of() = *t;
  if (auto tol = r.Double("--tolerance")) c->set_tolerance(*tol);
  for (const std::string& id : r.List("--entities")) c->add_entity_ids(id);
}

std::string Basis(qstrr::v1::Basis b) {
  switch (b) {
    case qstrr::v1::MEASURED:
      return "measured";
    case qstrr::v1::ASSERTED:
      return "asserted";
    case qstrr::v1::INFERRED:
      return "inferred";
    default:
      return "-";
  }
}

std::string Relations(const qstrr::v1::TopologicalRelation& t) {
  return absl::StrJoin(t.relations(), " ");
}

// "SUBJECT RELATIONS OBJECT basis [assertions]" rows.
void PrintTopological(
    const google::protobuf::RepeatedPtrField<qstrr::v1::TopologicalRelation>& ts) {
  Table table({"SUBJECT", "RELATIONS", "OBJECT", "HOLDS", "BASIS", "ASSERTIONS"});
  for (const auto& t : ts) {
    table.Add({t.subject_id(), Relations(t), t.object_id(),
               t.holds().empty() ? "-" : absl::StrJoin(t.holds(), ","), Basis(t.basis()),
               t.assertion_ids().empty() ? "-" : absl::StrJoin(t.assertion_ids(), ",")});
  }
  table.Print(std::cout);
}

void PrintInferred(const google::protobuf::RepeatedPtrField<qstrr::v1::InferredRelation>& fs) {
  Table table({"SUBJECT", "RELATION", "OBJECT", "RULE", "ASSERTIONS"});
  for (const auto& f : fs) {
    table.Add({f.subject_id(), f.relation(), f.object_id(), f.rule(),
               absl::StrJoin(f.assertion_ids(), ",")});
  }
  table.Print(std::cout);
}

int RunCheck(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  qstrr::v1::CheckConsistencyRequest req;
  ReadContext(r, req.mutable_context());
  req.set_building_id(r.String("--building"));
  if (!r.ok()) return ctx.UsageError(r.status());
  qstrr::v1::CheckConsistencyResponse resp;
  auto stub = Stub(ctx);
  if (auto s = Call(ctx, *stub, &ReasoningService::Stub::CheckConsistency, req, &resp); !s.ok()) {
    return ctx.RpcError(s);
  }
  if (ctx.json()) {
    PrintJson(resp, std::cout);
    return kExitOk;
  }
  std::cout << (resp.consistent() ? "consistent" : "inconsistent") << " (" << resp.entities()
            << " entities, " << resp.assertions() << " topological assertions, " << resp.measured()
            << " measured relations)\n";
  for (const auto& c : resp.conflicts()) std::cout << "conflict: " << c.message() << "\n";
  for (const auto& v : resp.violations()) std::cout << "violation: " << v.message() << "\n";
  return kExitOk;
}

int RunInfer(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  qstrr::v1::InferRelationRequest req;
  req.set_subject_id(r.Positional(0));
  req.set_object_id(r.Positional(1));
  ReadContext(r, req.mutable_context());
  if (!r.ok()) return ctx.UsageError(r.status());
  qstrr::v1::InferRelationResponse resp;
  auto stub = Stub(ctx);
  if (auto s = Call(ctx, *stub, &ReasoningService::Stub::InferRelation, req, &resp); !s.ok()) {
    return ctx.RpcError(s);
  }
  if (ctx.json()) {
    PrintJson(resp, std::cout);
    return kExitOk;
  }
  const auto& t = resp.relation();
  std::cout << t.subject_id() << " " << Relations(t) << " " << t.object_id() << " ("
            << Basis(t.basis()) << (t.holds().empty() ? "" : "; holds: ")
            << absl::StrJoin(t.holds(), ", ") << ")\n";
  for (const auto& f : resp.inferred()) {
    std::cout << f.subject_id() << " " << f.relation() << " " << f.object_id() << " (" << f.rule()
              << ": " << absl::StrJoin(f.assertion_ids(), ", ") << ")\n";
  }
  return kExitOk;
}

int RunInferred(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  qstrr::v1::ListInferredRequest req;
  req.set_entity_id(r.Positional(0));
  ReadContext(r, req.mutable_context());
  if (!r.ok()) return ctx.UsageError(r.status());
  qstrr::v1::ListInferredResponse resp;
  auto stub = Stub(ctx);
  if (auto s = Call(ctx, *stub, &ReasoningService::Stub::ListInferred, req, &resp); !s.ok()) {
    return ctx.RpcError(s);
  }
  if (ctx.json()) {
    PrintJson(resp, std::cout);
    return kExitOk;
  }
  PrintTopological(resp.topological());
  if (!resp.inferred().empty()) {
    std::cout << "\n";
    PrintInferred(resp.inferred());
  }
  return kExitOk;
}

int RunRelated(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  qstrr::v1::QueryRelatedRequest req;
  req.set_entity_id(r.Positional(0));
  req.set_relation(r.Positional(1));
  req.set_concept_name(r.String("--concept"));
  req.set_entity_is_subject(r.Has("--subject"));
  ReadContext(r, req.mutable_context());
  if (!r.ok()) return ctx.UsageError(r.status());
  qstrr::v1::QueryRelatedResponse resp;
  auto stub = Stub(ctx);
  if (auto s = Call(ctx, *stub, &ReasoningService::Stub::QueryRelated, req, &resp); !s.ok()) {
    return ctx.RpcError(s);
  }
  if (ctx.json()) {
    PrintJson(resp, std::cout);
  } else if (!resp.topological().empty()) {
    PrintTopological(resp.topological());
  } else if (!resp.inferred().empty()) {
    PrintInferred(resp.inferred());
  }
  return kExitOk;
}

int RunReachable(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  qstrr::v1::ReachableRoomsRequest req;
  req.set_room_id(r.Positional(0));
  ReadContext(r, req.mutable_context());
  if (!r.ok()) return ctx.UsageError(r.status());
  qstrr::v1::ReachableRoomsResponse resp;
  auto stub = Stub(ctx);
  if (auto s = Call(ctx, *stub, &ReasoningService::Stub::ReachableRooms, req, &resp); !s.ok()) {
    return ctx.RpcError(s);
  }
  if (ctx.json()) {
    PrintJson(resp, std::cout);
    return kExitOk;
  }
  for (const auto& room : resp.rooms()) {
    std::cout << room.room_id() << " through " << absl::StrJoin(room.door_ids(), ", ") << "\n";
  }
  return kExitOk;
}

}  // namespace

std::vector<CommandSpec> ReasoningCommands() {
  // clang-format off
  return {
      {"reason", "check", "", 0, 0,
       ContextFlags({{"--building", "ID", "only the requirements of that building's entities"}}),
       "check the asserted requirements against each other and the measured geometry",
       "Prints \"consistent\" or \"inconsistent\" with the size of the check, then one line per "
       "conflict (the assertion that breaks, and the earlier assertions and measured relations it "
       "contradicts) and per broken axiom of the other relations. Exits 0 either way.\n"
       "With --building, only that building's requirements.\n"
       "  qstrr reason check --at 2026-12-12T08:00:00Z", RunCheck},
      {"reason", "infer", "SUBJECT OBJECT", 2, 2, ContextFlags(),
       "the RCC-8 relation of SUBJECT to OBJECT as refined by everything known",
       "Prints \"SUBJECT REL... OBJECT (basis; holds: ...)\": the base relations still possible "
       "(measured, asserted or inferred) and the relation types that certainly hold, then the "
       "other relations between the two that follow from their axioms.", RunInfer},
      {"reason", "inferred", "ENTITY", 1, 1, ContextFlags(),
       "list what is known or inferred of ENTITY: relations that are not the universal one", "",
       RunInferred},
      {"reason", "related", "ENTITY RELATION", 2, 2,
       ContextFlags({{"--concept", "C", "only entities of C and its subconcepts"},
                     {"--subject", "", "find x with RELATION(ENTITY, x) instead of (x, ENTITY)"}}),
       "the entities x with RELATION(x, ENTITY), expanding the relation and concept hierarchies",
       "  qstrr reason related room-2 P --concept Furniture   # a chair NTPP of room-2 is found",
       RunRelated},
      {"reason", "reachable", "ROOM", 1, 1, ContextFlags(),
       "the rooms that can be reached from ROOM through doors and openings, nearest first",
       "Prints \"ROOM through DOOR, DOOR, ...\": one shortest way to each. Two spaces are joined "
       "by a Door, or an Opening without a door, that both are bounded_by (as `qstrr import "
       "ifc` asserts from IFC's space boundaries, virtual ones included).", RunReachable},
  };
  // clang-format on
}

}  // namespace qstrr::cli
