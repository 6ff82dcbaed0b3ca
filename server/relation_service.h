// RelationService: relations asserted between entities over valid-time intervals.
#ifndef QSTRR_SERVER_RELATION_SERVICE_H_
#define QSTRR_SERVER_RELATION_SERVICE_H_

#include "qstrr/v1/relation.grpc.pb.h"
#include "reasoner/knowledge_base.h"
#include "server/status.h"

namespace qstrr::server {

class RelationService final : public v1::RelationService::Service {
 public:
  // `kb` is borrowed and outlives the service.
  // Both borrowed; they outlive the service.
  RelationService(reasoner::KnowledgeBase* kb, const PageTokens* tokens)
      : kb_(kb), tokens_(tokens) {}

  grpc::Status AssertRelation(grpc::ServerContext*, const v1::AssertRelationRequest*,
                              v1::RelationAssertion*) override;
  grpc::Status RetractRelation(grpc::ServerContext*, const v1::RetractRelationRequest*,
                               v1::RetractRelationResponse*) override;
  grpc::Status ListRelations(grpc::ServerContext*, const v1::ListRelationsRequest*,
                             v1::ListRelationsResponse*) override;

 private:
  reasoner::KnowledgeBase* const kb_;
  const PageTokens* const tokens_;
};

}  // namespace qstrr::server

#endif  // QSTRR_SERVER_RELATION_SERVICE_H_
