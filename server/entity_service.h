// EntityService: create, update, delete, get and list the entities of the instance base.
#ifndef QSTRR_SERVER_ENTITY_SERVICE_H_
#define QSTRR_SERVER_ENTITY_SERVICE_H_

#include "qstrr/v1/entity.grpc.pb.h"
#include "reasoner/knowledge_base.h"
#include "server/request_limits.h"
#include "server/status.h"

namespace qstrr::server {

// The most entities one CreateEntities request may hold (docs/api.md, "Limits").
inline constexpr int kMaxEntitiesPerBatch = 10'000;
// Most relations one CreateEntities may assert.
inline constexpr int kMaxRelationsPerBatch = 100'000;

class EntityService final : public v1::EntityService::Service {
 public:
  // `kb` and `tokens` are borrowed and outlive the service.
  EntityService(reasoner::KnowledgeBase* kb, const PageTokens* tokens, ShapeLimits shape_limits)
      : kb_(kb), tokens_(tokens), shape_limits_(shape_limits) {}

  grpc::Status CreateEntity(grpc::ServerContext*, const v1::CreateEntityRequest*,
                            v1::Entity*) override;
  // All or nothing in one transaction; errors name the entity by its index (entities[i].field).
  grpc::Status CreateEntities(grpc::ServerContext*, const v1::CreateEntitiesRequest*,
                              v1::CreateEntitiesResponse*) override;
  grpc::Status ApplyChanges(grpc::ServerContext*, const v1::ApplyChangesRequest*,
                            v1::ApplyChangesResponse*) override;
  grpc::Status UpdateEntity(grpc::ServerContext*, const v1::UpdateEntityRequest*,
                            v1::Entity*) override;
  grpc::Status DeleteEntity(grpc::ServerContext*, const v1::DeleteEntityRequest*,
                            v1::DeleteEntityResponse*) override;
  grpc::Status CorrectValidFrom(grpc::ServerContext*, const v1::CorrectValidFromRequest*,
                                v1::Entity*) override;
  grpc::Status GetEntity(grpc::ServerContext*, const v1::GetEntityRequest*, v1::Entity*) override;
  grpc::Status ListEntities(grpc::ServerContext*, const v1::ListEntitiesRequest*,
                            v1::ListEntitiesResponse*) override;
  grpc::Status GetEntityHistory(grpc::ServerContext*, const v1::GetEntityHistoryRequest*,
                                v1::GetEntityHistoryResponse*) override;

 private:
  void ToProto(const ontology::EntityVersion& v, v1::Entity* out) const;

  reasoner::KnowledgeBase* const kb_;
  const PageTokens* const tokens_;
  const ShapeLimits shape_limits_;
};

}  // namespace qstrr::server

#endif  // QSTRR_SERVER_ENTITY_SERVICE_H_
