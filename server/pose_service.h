// PoseService: pose samples over time, one batch at a time or as a stream of batches.
#ifndef QSTRR_SERVER_POSE_SERVICE_H_
#define QSTRR_SERVER_POSE_SERVICE_H_

#include "qstrr/v1/pose.grpc.pb.h"
#include "reasoner/knowledge_base.h"
#include "server/status.h"

namespace qstrr::server {

// Most samples one batch may carry; more is RESOURCE_EXHAUSTED.
inline constexpr int kMaxSamplesPerBatch = 100000;

class PoseService final : public v1::PoseService::Service {
 public:
  // `kb` is borrowed and outlives the service.
  // Both borrowed; they outlive the service.
  PoseService(reasoner::KnowledgeBase* kb, const PageTokens* tokens) : kb_(kb), tokens_(tokens) {}

  grpc::Status AppendPoses(grpc::ServerContext*, const v1::AppendPosesRequest*,
                           v1::AppendPosesResponse*) override;
  grpc::Status StreamPoses(
      grpc::ServerContext*,
      grpc::ServerReaderWriter<v1::AppendPosesResponse, v1::AppendPosesRequest>*) override;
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
  // Converts, checks and appends one batch; fills the acknowledgement.
  absl::Status Append(const v1::AppendPosesRequest& request, v1::AppendPosesResponse* out);

  reasoner::KnowledgeBase* const kb_;
  const PageTokens* const tokens_;
};

}  // namespace qstrr::server

#endif  // QSTRR_SERVER_POSE_SERVICE_H_
