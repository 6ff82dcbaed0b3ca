// PoseService: pose samples over time, one batch at a time or as a stream of batches.
#ifndef QSTRR_SERVER_POSE_SERVICE_H_
#define QSTRR_SERVER_POSE_SERVICE_H_

#include "qstrr/v1/pose.grpc.pb.h"
#include "reasoner/knowledge_base.h"
#include "server/pose_stream.h"
#include "server/status.h"

namespace qstrr::server {

// StreamPoses is served by the callback API (server/pose_stream.h: it reads ahead while it
// applies, and can end the stream while a read is outstanding); the other RPCs synchronously.
class PoseService final
    : public v1::PoseService::WithCallbackMethod_StreamPoses<v1::PoseService::Service> {
 public:
  // Both borrowed; they outlive the service.
  PoseService(reasoner::KnowledgeBase* kb, const PageTokens* tokens,
              PoseStreamOptions stream_options = {})
      : kb_(kb), tokens_(tokens), stream_options_(stream_options) {}

  grpc::Status AppendPoses(grpc::ServerContext*, const v1::AppendPosesRequest*,
                           v1::AppendPosesResponse*) override;
  grpc::ServerBidiReactor<v1::AppendPosesRequest, v1::AppendPosesResponse>* StreamPoses(
      grpc::CallbackServerContext* context) override;
  grpc::Status GetPose(grpc::ServerContext*, const v1::GetPoseRequest*,
                       v1::GetPoseResponse*) override;
  grpc::Status ListPoses(grpc::ServerContext*, const v1::ListPosesRequest*,
                         v1::ListPosesResponse*) override;
  grpc::Status AppendPath(grpc::ServerContext*, const v1::AppendPathRequest*,
                          v1::AppendPosesResponse*) override;
  grpc::Status AppendJointValues(grpc::ServerContext*, const v1::AppendJointValuesRequest*,
                                 v1::AppendJointValuesResponse*) override;
  grpc::Status ListJointValues(grpc::ServerContext*, const v1::ListJointValuesRequest*,
                               v1::ListJointValuesResponse*) override;

 private:
  reasoner::KnowledgeBase* const kb_;
  const PageTokens* const tokens_;
  const PoseStreamOptions stream_options_;
};

}  // namespace qstrr::server

#endif  // QSTRR_SERVER_POSE_SERVICE_H_
