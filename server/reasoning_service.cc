#include "server/reasoning_service.h"

#include <cmath>
#include <string>

#include "absl/strings/str_cat.h"
#include "ontology/validate.h"
#include "server/convert.h"
#include "server/request_limits.h"
#include "server/status.h"

namespace qstrr::server {
namespace {

using reasoner::Basis;

absl::StatusOr<reasoner::ReasoningContext> FromProto(const v1::ReasoningContext& c,
                                                     bool has_context) {
  reasoner::ReasoningContext out;
  out.valid_time = ontology::Now();
  if (!has_context) return out;
  if (c.has_valid_time()) {
    auto t = server::FromProto(c.valid_time(), "context.valid_time");
    if (!t.ok()) return t.status();
    out.valid_time = *t;
  }
  auto read = server::FromProto(c.read(), c.has_read());
  if (!read.ok()) return ontology::WithField("context.read", read.status());
  out.read = *read;
  if (!std::isfinite(c.tolerance()) || c.tolerance() < 0) {
    return absl::InvalidArgumentError(absl::StrCat(
        "context.tolerance: must be a finite number of metres >= 0, not ", c.tolerance()));
  }
  out.tolerance = c.tolerance();
  for (int i = 0; i < c.entity_ids_size(); ++i) {
    if (auto s = ontology::ValidateId(c.entity_ids(i)); !s.ok()) {
      return ontology::WithField(absl::StrCat("context.entity_ids[", i, "]"), s);
    }
    out.entity_ids.push_back(c.entity_ids(i));
  }
  return out;
}

v1::Basis ToProto(Basis b) {
  switch (b) {
    case Basis::kMeasured:
      return v1::MEASURED;
    case Basis::kAsserted:
      return v1::ASSERTED;
    case Basis::kInferred:
      return v1::INFERRED;
  }
  return v1::BASIS_UNSPECIFIED;
}

void ToProto(const reasoner::TopologicalRelation& r, v1::TopologicalRelation* out) {
  out->set_subject_id(r.subject);
  out->set_object_id(r.object);
  for (geometry::Rcc8 b : r.relations.relations()) {
    out->add_relations(std::string(geometry::Rcc8Name(b)));
  }
  for (const std::string& h : r.holds) out->add_holds(h);
  out->set_basis(ToProto(r.basis));
  for (const std::string& id : r.assertion_ids) out->add_assertion_ids(id);
}

void ToProto(const reasoner::Fact& f, v1::InferredRelation* out) {
  out->set_subject_id(f.subject);
  out->set_relation(f.relation);
  out->set_object_id(f.object);
  for (const std::string& id : f.assertion_ids) out->add_assertion_ids(id);
  out->set_rule(f.rule);
}

absl::Status CheckEntity(absl::string_view field, const std::string& id) {
  if (auto s = ontology::ValidateId(id); !s.ok()) return ontology::WithField(field, s);
  return absl::OkStatus();
}

}  // namespace

grpc::Status ReasoningService::CheckConsistency(grpc::ServerContext*,
                                                const v1::CheckConsistencyRequest* r,
                                                v1::CheckConsistencyResponse* out) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  auto context = FromProto(r->context(), r->has_context());
  if (!context.ok()) return ToGrpcStatus(context.status());
  auto report = reasoner_->CheckConsistency(
      *context, r->building_id().empty() ? std::nullopt : std::optional<std::string>(r->building_id()));
  if (!report.ok()) return ToGrpcStatus(report.status());
  out->set_consistent(report->consistent);
  for (const reasoner::Conflict& c : report->conflicts) {
    v1::Conflict* p = out->add_conflicts();
    p->set_message(c.message);
    p->set_minimal(c.minimal);
    if (!c.assertion.id.empty()) server::ToProto(c.assertion, p->mutable_assertion());
    for (const auto& a : c.with) server::ToProto(a, p->add_with_assertions());
    for (const auto& m : c.measured) ToProto(m, p->add_measured());
  }
  for (const reasoner::AxiomViolation& v : report->violations) {
    v1::AxiomViolation* p = out->add_violations();
    p->set_message(v.message);
    p->set_relation(v.relation);
    p->set_axiom(v.axiom);
    for (const std::string& id : v.assertion_ids) p->add_assertion_ids(id);
  }
  out->set_entities(report->entities);
  out->set_assertions(report->assertions);
  out->set_measured(report->measured);
  return grpc::Status::OK;
}

grpc::Status ReasoningService::InferRelation(grpc::ServerContext*,
                                             const v1::InferRelationRequest* r,
                                             v1::InferRelationResponse* out) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  if (auto s = CheckEntity("subject_id", r->subject_id()); !s.ok()) return ToGrpcStatus(s);
  if (auto s = CheckEntity("object_id", r->object_id()); !s.ok()) return ToGrpcStatus(s);
  auto context = FromProto(r->context(), r->has_context());
  if (!context.ok()) return ToGrpcStatus(context.status());
  auto inference = reasoner_->InferRelation(r->subject_id(), r->object_id(), *context);
  if (!inference.ok()) return ToGrpcStatus(inference.status());
  ToProto(inference->relation, out->mutable_relation());
  for (const reasoner::Fact& f : inference->facts) ToProto(f, out->add_inferred());
  return grpc::Status::OK;
}

grpc::Status ReasoningService::ListInferred(grpc::ServerContext*, const v1::ListInferredRequest* r,
                                            v1::ListInferredResponse* out) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  if (auto s = CheckEntity("entity_id", r->entity_id()); !s.ok()) return ToGrpcStatus(s);
  auto context = FromProto(r->context(), r->has_context());
  if (!context.ok()) return ToGrpcStatus(context.status());
  auto inferred = reasoner_->ListInferred(r->entity_id(), *context);
  if (!inferred.ok()) return ToGrpcStatus(inferred.status());
  for (const auto& t : inferred->topological) ToProto(t, out->add_topological());
  for (const auto& f : inferred->facts) ToProto(f, out->add_inferred());
  return grpc::Status::OK;
}

grpc::Status ReasoningService::QueryRelated(grpc::ServerContext*, const v1::QueryRelatedRequest* r,
                                            v1::QueryRelatedResponse* out) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  if (auto s = CheckEntity("entity_id", r->entity_id()); !s.ok()) return ToGrpcStatus(s);
  if (r->relation().empty()) {
    return ToGrpcStatus(absl::InvalidArgumentError("relation: required (a relation type)"));
  }
  auto context = FromProto(r->context(), r->has_context());
  if (!context.ok()) return ToGrpcStatus(context.status());
  auto related = reasoner_->QueryRelated(r->entity_id(), r->relation(), r->concept_name(),
                                         r->entity_is_subject(), *context);
  if (!related.ok()) return ToGrpcStatus(related.status());
  const bool subject = r->entity_is_subject();
  for (const auto& t : related->topological) {
    ToProto(t, out->add_topological());
    out->add_entity_ids(subject ? t.object : t.subject);
  }
  for (const auto& f : related->facts) {
    ToProto(f, out->add_inferred());
    out->add_entity_ids(subject ? f.object : f.subject);
  }
  return grpc::Status::OK;
}

grpc::Status ReasoningService::ReachableRooms(grpc::ServerContext*,
                                              const v1::ReachableRoomsRequest* r,
                                              v1::ReachableRoomsResponse* out) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  if (auto s = CheckEntity("room_id", r->room_id()); !s.ok()) return ToGrpcStatus(s);
  auto context = FromProto(r->context(), r->has_context());
  if (!context.ok()) return ToGrpcStatus(context.status());
  auto rooms = reasoner_->ReachableRooms(r->room_id(), *context);
  if (!rooms.ok()) return ToGrpcStatus(rooms.status());
  for (const auto& room : *rooms) {
    v1::ReachableRoom* p = out->add_rooms();
    p->set_room_id(room.room);
    for (const std::string& d : room.doors) p->add_door_ids(d);
  }
  return grpc::Status::OK;
}

}  // namespace qstrr::server
