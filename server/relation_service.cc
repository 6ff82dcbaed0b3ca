#include "server/relation_service.h"

#include "ontology/validate.h"
#include "server/convert.h"
#include "server/request_limits.h"
#include "server/status.h"

namespace qstrr::server {

grpc::Status RelationService::AssertRelation(grpc::ServerContext*,
                                             const v1::AssertRelationRequest* r,
                                             v1::RelationAssertion* out) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  auto assertion = FromProto(r->assertion());
  if (!assertion.ok()) return ToGrpcStatus(assertion.status());
  auto stored = kb_->AssertRelation(*std::move(assertion));
  if (!stored.ok()) return ToGrpcStatus(stored.status());
  ToProto(*stored, out);
  return grpc::Status::OK;
}

grpc::Status RelationService::RetractRelation(grpc::ServerContext*,
                                              const v1::RetractRelationRequest* r,
                                              v1::RetractRelationResponse* out) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  auto record_time = kb_->RetractRelation(r->id());
  if (!record_time.ok()) return ToGrpcStatus(record_time.status());
  *out->mutable_record_time() = ToProto(*record_time);
  return grpc::Status::OK;
}

grpc::Status RelationService::ListRelations(grpc::ServerContext*, const v1::ListRelationsRequest* r,
                                            v1::ListRelationsResponse* out) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  ontology::RelationQuery query;
  query.entity_id = r->entity_id();
  if (!r->building_id().empty()) {
    if (auto s = ontology::ValidateId(r->building_id()); !s.ok()) {
      return ToGrpcStatus(ontology::WithField("building_id", s));
    }
    query.building = r->building_id();
  }
  if (!r->relation().empty()) query.relations.push_back(r->relation());
  auto window = FromProto(r->window(), r->has_window(), /*begin_required=*/false, "window");
  if (!window.ok()) return ToGrpcStatus(window.status());
  query.window = *window;
  auto read = FromProto(r->read(), r->has_read());
  if (!read.ok()) return ToGrpcStatus(read.status());
  query.read = *read;
  query.include_retracted = r->include_retracted();
  auto limit = PageSize(r->page_size(), 100, 1000);
  if (!limit.ok()) return ToGrpcStatus(limit.status());
  query.limit = *limit;
  if (!r->page_token().empty()) {
    auto after = tokens_->Decode("relations", r->page_token());
    if (!after.ok()) return ToGrpcStatus(after.status());
    query.after_id = *after;
  }
  auto page = kb_->ListRelations(std::move(query));
  if (!page.ok()) return ToGrpcStatus(page.status());
  for (const auto& a : page->assertions) ToProto(a, out->add_assertions());
  if (!page->next_after_id.empty()) {
    out->set_next_page_token(tokens_->Encode("relations", page->next_after_id));
  }
  return grpc::Status::OK;
}

}  // namespace qstrr::server
