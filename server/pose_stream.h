// StreamPoses with pipelining: a client may send batches ahead of their acknowledgements. The
// stream reads ahead into a bounded queue (flow control: it stops reading while the queue is
// full, so a fast client cannot make the server buffer without limit) while one thread per
// stream applies what is queued: consecutive batches of one kind (plain or correction), up to
// kMaxSamplesPerBatch samples together, as one KnowledgeBase::AppendPoses call (one transaction,
// one fsync), then writes each batch's acknowledgement, in order.
//
// The rule (docs/api.md, proto/qstrr/v1/pose.proto): a refused batch ends the stream with its
// error, "batch <batch_id>: <message>". The batches before it are applied and acknowledged
// exactly as if each had been sent alone (when the merged call is refused they are applied one
// at a time, so the refusal and its message are the refused batch's own); nothing after it is
// applied, whether it was sent already or not.
#ifndef QSTRR_SERVER_POSE_STREAM_H_
#define QSTRR_SERVER_POSE_STREAM_H_

#include <cstdint>
#include <functional>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "grpcpp/support/server_callback.h"
#include "ontology/instance.h"
#include "qstrr/v1/pose.pb.h"
#include "reasoner/knowledge_base.h"

namespace qstrr::server {

// Most samples one batch may carry; more is RESOURCE_EXHAUSTED.
inline constexpr int kMaxSamplesPerBatch = 100000;

struct PoseStreamOptions {
  // Reading stops while this many batches wait, or batches of at least this many samples
  // together, and goes on as the applying takes them.
  int max_queued_batches = 64;
  int64_t max_queued_samples = kMaxSamplesPerBatch;
  // Most samples of the batches applied together; a batch larger alone is applied alone.
  int64_t max_merged_samples = kMaxSamplesPerBatch;
};

// The checks of one request (string limits, the batch size) and its conversion; the errors
// name the sample ("samples[3].valid_time ..."), not the batch.
absl::StatusOr<ontology::PoseBatch> ToPoseBatch(const v1::AppendPosesRequest& request);

// The append a run of batches goes through (KnowledgeBase::AppendPoses).
using AppendPosesFn = std::function<absl::StatusOr<ontology::TimeNs>(ontology::PoseBatch)>;

// Applies `run` (consecutive batches of one stream and kind) as one append, or, when that is
// refused or a batch does not convert, those before the refused batch one at a time. Calls
// `applied(i, record_time)` for each applied batch, in order: they are always a prefix of
// `run`. Returns OK when every batch was applied, else the refused batch's error prefixed
// "batch <batch_id>: ". Pointers borrowed for the call.
absl::Status ApplyRun(absl::Span<const v1::AppendPosesRequest* const> run,
                      const AppendPosesFn& append,
                      const std::function<void(size_t, ontology::TimeNs)>& applied);

// A reactor for one StreamPoses call; it deletes itself when the call is done. `kb` is
// borrowed and outlives the call (the server waits for its calls before it goes).
grpc::ServerBidiReactor<v1::AppendPosesRequest, v1::AppendPosesResponse>* NewPoseStream(
    grpc::CallbackServerContext* context, reasoner::KnowledgeBase* kb,
    PoseStreamOptions options = {});

}  // namespace qstrr::server

#endif  // QSTRR_SERVER_POSE_STREAM_H_
