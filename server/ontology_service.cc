#include "server/ontology_service.h"

#include "absl/strings/str_cat.h"
#include "ontology/limits.h"
#include "ontology/ontology_format.h"
#include "server/convert.h"
#include "server/request_limits.h"
#include "server/status.h"

namespace qstrr::server {
namespace {

// The ontology as of the request's read options.
template <typename Request>
absl::StatusOr<ontology::Ontology> OntologyFor(reasoner::KnowledgeBase& kb, const Request& r) {
  auto read = FromProto(r.read(), r.has_read());
  if (!read.ok()) return read.status();
  return kb.GetOntology(*read);
}

absl::Status UnknownName(absl::string_view what, absl::string_view name) {
  return absl::NotFoundError(absl::StrCat("unknown ", what, " ", ontology::Quote(name)));
}

}  // namespace

grpc::Status OntologyService::GetOntology(grpc::ServerContext*, const v1::GetOntologyRequest* r,
                                          v1::Ontology* out) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  auto o = OntologyFor(*kb_, *r);
  if (!o.ok()) return ToGrpcStatus(o.status());
  out->set_version(o->version());
  for (const auto& c : o->concepts()) ToProto(c, out->add_concepts());
  for (const auto& t : o->relation_types()) ToProto(t, out->add_relation_types());
  for (const auto& e : o->event_types()) ToProto(e, out->add_event_types());
  return grpc::Status::OK;
}

grpc::Status OntologyService::ExportOntology(grpc::ServerContext*,
                                             const v1::ExportOntologyRequest* r,
                                             v1::ExportOntologyResponse* out) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  auto o = OntologyFor(*kb_, *r);
  if (!o.ok()) return ToGrpcStatus(o.status());
  out->set_text(ontology::FormatOntology(o->definitions()));
  out->set_version(o->version());
  return grpc::Status::OK;
}

grpc::Status OntologyService::GetConcept(grpc::ServerContext*, const v1::GetConceptRequest* r,
                                         v1::Concept* out) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  auto o = OntologyFor(*kb_, *r);
  if (!o.ok()) return ToGrpcStatus(o.status());
  const ontology::Concept* c = o->FindConcept(r->name());
  if (c == nullptr) return ToGrpcStatus(UnknownName("concept", r->name()));
  ToProto(*c, out);
  return grpc::Status::OK;
}

grpc::Status OntologyService::ListConcepts(grpc::ServerContext*, const v1::ListConceptsRequest* r,
                                           v1::ListConceptsResponse* out) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  auto o = OntologyFor(*kb_, *r);
  if (!o.ok()) return ToGrpcStatus(o.status());
  if (r->under().empty()) {
    for (const auto& c : o->concepts()) ToProto(c, out->add_concepts());
    return grpc::Status::OK;
  }
  if (o->FindConcept(r->under()) == nullptr) {
    return ToGrpcStatus(UnknownName("concept", r->under()));
  }
  for (const std::string& name : o->Subconcepts(r->under(), !r->strict())) {
    ToProto(*o->FindConcept(name), out->add_concepts());
  }
  return grpc::Status::OK;
}

grpc::Status OntologyService::IsA(grpc::ServerContext*, const v1::IsARequest* r,
                                  v1::IsAResponse* out) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  auto o = OntologyFor(*kb_, *r);
  if (!o.ok()) return ToGrpcStatus(o.status());
  for (const std::string* name : {&r->concept_name(), &r->ancestor()}) {
    if (o->FindConcept(*name) == nullptr) return ToGrpcStatus(UnknownName("concept", *name));
  }
  out->set_is_a(o->IsA(r->concept_name(), r->ancestor()));
  return grpc::Status::OK;
}

grpc::Status OntologyService::GetRelationType(grpc::ServerContext*,
                                              const v1::GetRelationTypeRequest* r,
                                              v1::RelationType* out) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  auto o = OntologyFor(*kb_, *r);
  if (!o.ok()) return ToGrpcStatus(o.status());
  const ontology::RelationType* t = o->FindRelationType(r->name());
  if (t == nullptr) return ToGrpcStatus(UnknownName("relation type", r->name()));
  ToProto(*t, out);
  return grpc::Status::OK;
}

grpc::Status OntologyService::ListRelationTypes(grpc::ServerContext*,
                                                const v1::ListRelationTypesRequest* r,
                                                v1::ListRelationTypesResponse* out) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  auto o = OntologyFor(*kb_, *r);
  if (!o.ok()) return ToGrpcStatus(o.status());
  if (r->under().empty()) {
    for (const auto& t : o->relation_types()) ToProto(t, out->add_relation_types());
    return grpc::Status::OK;
  }
  if (o->FindRelationType(r->under()) == nullptr) {
    return ToGrpcStatus(UnknownName("relation type", r->under()));
  }
  for (const std::string& name : o->Subrelations(r->under(), !r->strict())) {
    ToProto(*o->FindRelationType(name), out->add_relation_types());
  }
  return grpc::Status::OK;
}

grpc::Status OntologyService::ListEventTypes(grpc::ServerContext*,
                                             const v1::ListEventTypesRequest* r,
                                             v1::ListEventTypesResponse* out) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  auto o = OntologyFor(*kb_, *r);
  if (!o.ok()) return ToGrpcStatus(o.status());
  for (const auto& e : o->event_types()) ToProto(e, out->add_event_types());
  return grpc::Status::OK;
}

grpc::Status OntologyService::ExtendOntology(grpc::ServerContext*,
                                             const v1::ExtendOntologyRequest* r,
                                             v1::ExtendOntologyResponse* out) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  absl::StatusOr<ontology::OntologyChange> change;
  switch (r->addition_case()) {
    case v1::ExtendOntologyRequest::kConceptDef: {
      auto c = FromProto(r->concept_def());
      change = c.ok() ? kb_->AddConcept(*std::move(c)) : c.status();
      break;
    }
    case v1::ExtendOntologyRequest::kRelationType: {
      auto t = FromProto(r->relation_type());
      change = t.ok() ? kb_->AddRelationType(*std::move(t)) : t.status();
      break;
    }
    case v1::ExtendOntologyRequest::kEventType:
      change = kb_->AddEventType(FromProto(r->event_type()));
      break;
    case v1::ExtendOntologyRequest::ADDITION_NOT_SET:
      change =
          absl::InvalidArgumentError("addition: set one of concept_def, relation_type, event_type");
      break;
  }
  if (!change.ok()) return ToGrpcStatus(change.status());
  out->set_version(change->version);
  *out->mutable_record_time() = ToProto(change->record_time);
  return grpc::Status::OK;
}

}  // namespace qstrr::server
