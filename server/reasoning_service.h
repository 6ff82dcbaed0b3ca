// ReasoningService: consistency of the requirements with the measured relations, the refined
// relation of two entities, what is inferred for an entity, and hierarchy-expanding queries, at
// a valid time (reasoner/spatial_reasoner.h).
#ifndef QSTRR_SERVER_REASONING_SERVICE_H_
#define QSTRR_SERVER_REASONING_SERVICE_H_

#include "qstrr/v1/reasoning.grpc.pb.h"
#include "reasoner/spatial_reasoner.h"

namespace qstrr::server {

class ReasoningService final : public v1::ReasoningService::Service {
 public:
  // `reasoner` is borrowed and outlives the service.
  explicit ReasoningService(reasoner::SpatialReasoner* reasoner) : reasoner_(reasoner) {}

  grpc::Status CheckConsistency(grpc::ServerContext*, const v1::CheckConsistencyRequest*,
                                v1::CheckConsistencyResponse*) override;
  grpc::Status InferRelation(grpc::ServerContext*, const v1::InferRelationRequest*,
                             v1::InferRelationResponse*) override;
  grpc::Status ListInferred(grpc::ServerContext*, const v1::ListInferredRequest*,
                            v1::ListInferredResponse*) override;
  grpc::Status QueryRelated(grpc::ServerContext*, const v1::QueryRelatedRequest*,
                            v1::QueryRelatedResponse*) override;
  grpc::Status ReachableRooms(grpc::ServerContext*, const v1::ReachableRoomsRequest*,
                              v1::ReachableRoomsResponse*) override;

 private:
  reasoner::SpatialReasoner* const reasoner_;
};

}  // namespace qstrr::server

#endif  // QSTRR_SERVER_REASONING_SERVICE_H_
