// EventService: the events and relations over time the monitor derived (reasoner/monitor.h).
#ifndef QSTRR_SERVER_EVENT_SERVICE_H_
#define QSTRR_SERVER_EVENT_SERVICE_H_

#include "qstrr/v1/event.grpc.pb.h"
#include "reasoner/cctv/evaluation.h"
#include "reasoner/knowledge_base.h"
#include "reasoner/spatial_reasoner.h"
#include "server/status.h"
#include "server/work_queue.h"

namespace qstrr::server {

class EventService final
    : public v1::EventService::WithCallbackMethod_WatchEvents<v1::EventService::Service> {
 public:
  // `kb`, `reasoner`, `tokens` and `watch_work` (where the WatchEvents streams run their steps,
  // server/watch_stream.h) are borrowed and outlive the service.
  EventService(reasoner::KnowledgeBase* kb, reasoner::SpatialReasoner* reasoner,
               const PageTokens* tokens, WorkQueue* watch_work)
      : kb_(kb), reasoner_(reasoner), coverage_(kb), tokens_(tokens), watch_work_(watch_work) {}

  grpc::Status ListEvents(grpc::ServerContext*, const v1::ListEventsRequest*,
                          v1::ListEventsResponse*) override;
  grpc::Status GetRelationAt(grpc::ServerContext*, const v1::GetRelationAtRequest*,
                             v1::GetRelationAtResponse*) override;
  grpc::ServerWriteReactor<v1::WatchEventsResponse>* WatchEvents(
      grpc::CallbackServerContext* context, const v1::WatchEventsRequest* request) override;
  grpc::Status GetCoverage(grpc::ServerContext*, const v1::GetCoverageRequest*,
                           v1::GetCoverageResponse*) override;
  grpc::Status GetFloorCoverage(grpc::ServerContext*, const v1::GetFloorCoverageRequest*,
                                v1::GetFloorCoverageResponse*) override;
  grpc::Status GetRelationHistory(grpc::ServerContext*, const v1::GetRelationHistoryRequest*,
                                  v1::GetRelationHistoryResponse*) override;
  grpc::Status ListRelated(grpc::ServerContext*, const v1::ListRelatedRequest*,
                           v1::ListRelatedResponse*) override;

 private:
  reasoner::KnowledgeBase* const kb_;
  reasoner::SpatialReasoner* const reasoner_;
  reasoner::cctv::CoverageEvaluator coverage_;
  const PageTokens* const tokens_;
  WorkQueue* const watch_work_;
};

}  // namespace qstrr::server

#endif  // QSTRR_SERVER_EVENT_SERVICE_H_
