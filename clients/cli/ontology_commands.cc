// qstrr ontology ...: read and extend the ontology (OntologyService).
#include <iostream>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "clients/cli/command.h"
#include "clients/cli/output.h"
#include "clients/cli/values.h"
#include "qstrr/v1/ontology.grpc.pb.h"

namespace qstrr::cli {
namespace {

using qstrr::v1::OntologyService;

std::unique_ptr<OntologyService::Stub> Stub(Context& ctx) {
  return OntologyService::NewStub(ctx.channel());
}

void SetAsOf(ArgReader& r, qstrr::v1::ReadOptions* read) {
  if (auto t = r.Time("--as-of")) *read->mutable_as_of() = *t;
}

std::string Axioms(const qstrr::v1::RelationType& rel) {
  std::vector<std::string> axioms;
  if (rel.transitive()) axioms.push_back("transitive");
  if (rel.symmetric()) axioms.push_back("symmetric");
  if (rel.reflexive()) axioms.push_back("reflexive");
  if (rel.irreflexive()) axioms.push_back("irreflexive");
  if (rel.asymmetric()) axioms.push_back("asymmetric");
  return JoinOrDash(axioms);
}

std::vector<std::string> Names(const google::protobuf::RepeatedPtrField<std::string>& names) {
  return {names.begin(), names.end()};
}

int RunGet(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  qstrr::v1::GetOntologyRequest req;
  SetAsOf(r, req.mutable_read());
  if (!r.ok()) return ctx.UsageError(r.status());
  qstrr::v1::Ontology resp;
  auto stub = Stub(ctx);
  if (auto s = Call(ctx, *stub, &OntologyService::Stub::GetOntology, req, &resp); !s.ok()) {
    return ctx.RpcError(s);
  }
  if (ctx.json()) {
    PrintJson(resp, std::cout);
  } else {
    std::cout << "version         " << resp.version() << "\n"
              << "concepts        " << resp.concepts_size() << "\n"
              << "relation types  " << resp.relation_types_size() << "\n"
              << "event types     " << resp.event_types_size() << "\n";
  }
  return kExitOk;
}

int RunExport(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  qstrr::v1::ExportOntologyRequest req;
  SetAsOf(r, req.mutable_read());
  if (!r.ok()) return ctx.UsageError(r.status());
  qstrr::v1::ExportOntologyResponse resp;
  auto stub = Stub(ctx);
  if (auto s = Call(ctx, *stub, &OntologyService::Stub::ExportOntology, req, &resp); !s.ok()) {
    return ctx.RpcError(s);
  }
  if (ctx.json()) {
    PrintJson(resp, std::cout);
  } else {
    std::cout << resp.text();
    if (!resp.text().empty() && resp.text().back() != '\n') std::cout << "\n";
  }
  return kExitOk;
}

int RunConcepts(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  qstrr::v1::ListConceptsRequest req;
  req.set_under(r.String("--under"));
  req.set_strict(r.Has("--strict"));
  if (req.strict() && req.under().empty()) r.Fail("--strict needs --under");
  SetAsOf(r, req.mutable_read());
  if (!r.ok()) return ctx.UsageError(r.status());
  qstrr::v1::ListConceptsResponse resp;
  auto stub = Stub(ctx);
  if (auto s = Call(ctx, *stub, &OntologyService::Stub::ListConcepts, req, &resp); !s.ok()) {
    return ctx.RpcError(s);
  }
  if (ctx.json()) {
    PrintJson(resp, std::cout);
    return kExitOk;
  }
  Table table({"NAME", "TYPE", "PARENTS"});
  for (const auto& c : resp.concepts()) {
    table.Add(
        {c.name(), QualitativeTypeName(c.qualitative_type()), JoinOrDash(Names(c.parents()))});
  }
  table.Print(std::cout);
  return kExitOk;
}

int RunConcept(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  qstrr::v1::GetConceptRequest req;
  req.set_name(r.Positional(0));
  SetAsOf(r, req.mutable_read());
  if (!r.ok()) return ctx.UsageError(r.status());
  qstrr::v1::Concept resp;
  auto stub = Stub(ctx);
  if (auto s = Call(ctx, *stub, &OntologyService::Stub::GetConcept, req, &resp); !s.ok()) {
    return ctx.RpcError(s);
  }
  if (ctx.json()) {
    PrintJson(resp, std::cout);
    return kExitOk;
  }
  Table table({"name", resp.name()});
  table.Add({"type", QualitativeTypeName(resp.qualitative_type())});
  table.Add({"parents", JoinOrDash(Names(resp.parents()))});
  table.Add({"doc", resp.doc().empty() ? "-" : resp.doc()});
  table.Print(std::cout);
  return kExitOk;
}

int RunIsA(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  qstrr::v1::IsARequest req;
  req.set_concept_name(r.Positional(0));
  req.set_ancestor(r.Positional(1));
  SetAsOf(r, req.mutable_read());
  if (!r.ok()) return ctx.UsageError(r.status());
  qstrr::v1::IsAResponse resp;
  auto stub = Stub(ctx);
  if (auto s = Call(ctx, *stub, &OntologyService::Stub::IsA, req, &resp); !s.ok()) {
    return ctx.RpcError(s);
  }
  if (ctx.json()) {
    PrintJson(resp, std::cout);
  } else {
    std::cout << (resp.is_a() ? "yes" : "no") << "\n";
  }
  return kExitOk;
}

int RunRelations(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  qstrr::v1::ListRelationTypesRequest req;
  req.set_under(r.String("--under"));
  req.set_strict(r.Has("--strict"));
  if (req.strict() && req.under().empty()) r.Fail("--strict needs --under");
  SetAsOf(r, req.mutable_read());
  if (!r.ok()) return ctx.UsageError(r.status());
  qstrr::v1::ListRelationTypesResponse resp;
  auto stub = Stub(ctx);
  if (auto s = Call(ctx, *stub, &OntologyService::Stub::ListRelationTypes, req, &resp); !s.ok()) {
    return ctx.RpcError(s);
  }
  if (ctx.json()) {
    PrintJson(resp, std::cout);
    return kExitOk;
  }
  Table table({"NAME", "FAMILY", "PARENTS", "AXIOMS", "INVERSE"});
  for (const auto& rel : resp.relation_types()) {
    table.Add({rel.name(), RelationFamilyName(rel.family()), JoinOrDash(Names(rel.parents())),
               Axioms(rel), rel.inverse_of().empty() ? "-" : rel.inverse_of()});
  }
  table.Print(std::cout);
  return kExitOk;
}

int RunRelation(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  qstrr::v1::GetRelationTypeRequest req;
  req.set_name(r.Positional(0));
  SetAsOf(r, req.mutable_read());
  if (!r.ok()) return ctx.UsageError(r.status());
  qstrr::v1::RelationType resp;
  auto stub = Stub(ctx);
  if (auto s = Call(ctx, *stub, &OntologyService::Stub::GetRelationType, req, &resp); !s.ok()) {
    return ctx.RpcError(s);
  }
  if (ctx.json()) {
    PrintJson(resp, std::cout);
    return kExitOk;
  }
  Table table({"name", resp.name()});
  table.Add({"family", RelationFamilyName(resp.family())});
  table.Add({"parents", JoinOrDash(Names(resp.parents()))});
  table.Add({"axioms", Axioms(resp)});
  table.Add({"inverse", resp.inverse_of().empty() ? "-" : resp.inverse_of()});
  table.Add({"doc", resp.doc().empty() ? "-" : resp.doc()});
  table.Print(std::cout);
  return kExitOk;
}

int RunEvents(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  qstrr::v1::ListEventTypesRequest req;
  SetAsOf(r, req.mutable_read());
  if (!r.ok()) return ctx.UsageError(r.status());
  qstrr::v1::ListEventTypesResponse resp;
  auto stub = Stub(ctx);
  if (auto s = Call(ctx, *stub, &OntologyService::Stub::ListEventTypes, req, &resp); !s.ok()) {
    return ctx.RpcError(s);
  }
  if (ctx.json()) {
    PrintJson(resp, std::cout);
    return kExitOk;
  }
  Table table({"NAME", "SEQUENCE", "SUBJECT", "OBJECT"});
  for (const auto& e : resp.event_types()) {
    table.Add({e.name(), absl::StrJoin(e.sequence(), "->"),
               e.subject_concept().empty() ? "-" : e.subject_concept(),
               e.object_concept().empty() ? "-" : e.object_concept()});
  }
  table.Print(std::cout);
  return kExitOk;
}

// Sends one ExtendOntology request; `what` names the addition in the output.
int Extend(Context& ctx, const qstrr::v1::ExtendOntologyRequest& req, const std::string& what) {
  qstrr::v1::ExtendOntologyResponse resp;
  auto stub = Stub(ctx);
  if (auto s = Call(ctx, *stub, &OntologyService::Stub::ExtendOntology, req, &resp); !s.ok()) {
    return ctx.RpcError(s);
  }
  if (ctx.json()) {
    PrintJson(resp, std::cout);
  } else {
    std::cout << "added " << what << " (ontology version " << resp.version() << ", recorded "
              << TimeOrDash(resp.has_record_time(), resp.record_time()) << ")\n";
  }
  return kExitOk;
}

int RunAddConcept(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  qstrr::v1::ExtendOntologyRequest req;
  qstrr::v1::Concept* c = req.mutable_concept_def();
  c->set_name(r.Positional(0));
  for (const std::string& parent : r.List("--is-a")) c->add_parents(parent);
  if (r.ok() && r.Has("--type")) {
    absl::StatusOr<qstrr::v1::QualitativeType> t = ParseQualitativeType(r.String("--type"));
    if (t.ok()) {
      c->set_qualitative_type(*t);
    } else {
      r.Fail(absl::StrCat("--type: ", t.status().message()));
    }
  }
  c->set_doc(r.String("--doc"));
  if (!r.ok()) return ctx.UsageError(r.status());
  return Extend(ctx, req, absl::StrCat("concept ", c->name()));
}

int RunAddRelation(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  qstrr::v1::ExtendOntologyRequest req;
  qstrr::v1::RelationType* rel = req.mutable_relation_type();
  rel->set_name(r.Positional(0));
  for (const std::string& parent : r.List("--is-a")) rel->add_parents(parent);
  if (r.ok() && r.Has("--family")) {
    absl::StatusOr<qstrr::v1::RelationFamily> f = ParseRelationFamily(r.String("--family"));
    if (f.ok()) {
      rel->set_family(*f);
    } else {
      r.Fail(absl::StrCat("--family: ", f.status().message()));
    }
  }
  for (const std::string& axiom : r.List("--axioms")) {
    if (axiom == "transitive") {
      rel->set_transitive(true);
    } else if (axiom == "symmetric") {
      rel->set_symmetric(true);
    } else if (axiom == "reflexive") {
      rel->set_reflexive(true);
    } else if (axiom == "irreflexive") {
      rel->set_irreflexive(true);
    } else if (axiom == "asymmetric") {
      rel->set_asymmetric(true);
    } else {
      r.Fail(absl::StrCat("--axioms: unknown axiom \"", axiom,
                          "\" (transitive, symmetric, reflexive, irreflexive, asymmetric)"));
    }
  }
  rel->set_inverse_of(r.String("--inverse"));
  rel->set_doc(r.String("--doc"));
  if (!r.ok()) return ctx.UsageError(r.status());
  return Extend(ctx, req, absl::StrCat("relation type ", rel->name()));
}

int RunAddEvent(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  qstrr::v1::ExtendOntologyRequest req;
  qstrr::v1::EventType* e = req.mutable_event_type();
  e->set_name(r.Positional(0));
  for (const std::string& rel : r.List("--sequence")) e->add_sequence(rel);
  e->set_subject_concept(r.String("--subject"));
  e->set_object_concept(r.String("--object"));
  e->set_doc(r.String("--doc"));
  if (!r.ok()) return ctx.UsageError(r.status());
  return Extend(ctx, req, absl::StrCat("event type ", e->name()));
}

}  // namespace

std::vector<CommandSpec> OntologyCommands() {
  const FlagSpec doc = {"--doc", "TEXT", "a description"};
  const FlagSpec is_a = {"--is-a", "P1,P2", "the direct parents in the hierarchy"};
  // A table, one command per entry.
  // clang-format off
  return {
      {"ontology", "get", "", 0, 0,
       {AsOfFlag()},
       "print the ontology's version and the number of concepts, relation and event types",
       "With --json, prints the whole qstrr.v1.Ontology message.",
       RunGet},
      {"ontology", "export", "", 0, 0,
       {AsOfFlag()},
       "print the ontology in its readable file format (docs/ontology-format.md)", "", RunExport},
      {"ontology", "concepts", "", 0, 0,
       {{"--under", "C", "only C and its subconcepts"},
        {"--strict", "", "with --under: leave C itself out"},
        AsOfFlag()},
       "list concepts: name, qualitative type, parents", "", RunConcepts},
      {"ontology", "concept", "NAME", 1, 1, {AsOfFlag()}, "print one concept", "", RunConcept},
      {"ontology", "is-a", "CONCEPT ANCESTOR", 2, 2,
       {AsOfFlag()},
       "print yes when CONCEPT is ANCESTOR or one of its subconcepts, else no",
       "Exits 0 for yes and for no; an unknown concept is a NOT_FOUND error (exit 1).",
       RunIsA},
      {"ontology", "relations", "", 0, 0,
       {{"--under", "R", "only R and its specialisations"},
        {"--strict", "", "with --under: leave R itself out"},
        AsOfFlag()},
       "list relation types: name, family, parents, axioms, inverse", "", RunRelations},
      {"ontology", "relation", "NAME", 1, 1,
       {AsOfFlag()},
       "print one relation type", "", RunRelation},
      {"ontology", "events", "", 0, 0,
       {AsOfFlag()},
       "list event types: name, RCC-8 sequence, subject and object concepts", "", RunEvents},
      {"ontology", "add-concept", "NAME", 1, 1,
       {is_a,
        {"--type", "TYPE",
         "real_physical_object, functional_space, operational_space, range_space or "
         "empty_space (default: inherited from the parents)"},
        doc},
       "add a concept to the ontology", "", RunAddConcept},
      {"ontology", "add-relation", "NAME", 1, 1,
       {is_a,
        {"--family", "FAMILY",
         "topological, semantic or quantitative (default: inherited from the parents)"},
        {"--axioms", "A1,A2", "any of transitive, symmetric, reflexive, irreflexive, asymmetric"},
        {"--inverse", "NAME", "the converse relation type"},
        doc},
       "add a relation type to the ontology", "", RunAddRelation},
      {"ontology", "add-event", "NAME", 1, 1,
       {{"--sequence", "R1,R2,...", "the RCC-8 base relations it passes through: DC,EC,PO", true},
        {"--subject", "C", "only subjects of concept C (or a subconcept)"},
        {"--object", "C", "only objects of concept C (or a subconcept)"},
        doc},
       "add a spatio-temporal event type to the ontology", "", RunAddEvent},
  };
  // clang-format on
}

}  // namespace qstrr::cli
