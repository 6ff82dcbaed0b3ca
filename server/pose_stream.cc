#include "server/pose_stream.h"

#include <algorithm>
#include <deque>
#include <iterator>
#include <thread>
#include <utility>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/strings/str_cat.h"
#include "absl/synchronization/mutex.h"
#include "grpcpp/server_context.h"
#include "server/convert.h"
#include "server/request_limits.h"
#include "server/status.h"

namespace qstrr::server {

namespace {

using Request = v1::AppendPosesRequest;
using Response = v1::AppendPosesResponse;

absl::Status InBatch(uint64_t batch_id, const absl::Status& s) {
  return absl::Status(s.code(), absl::StrCat("batch ", batch_id, ": ", s.message()));
}

// The reactor's state is shared by gRPC's callback threads (the reactions, which must not
// block) and the stream's applying thread (which blocks on the knowledge base), all under mu_.
// Reads and writes are each one at a time: at most one StartRead and one StartWrite are
// outstanding. They and Finish are started outside mu_.
class PoseStream final : public grpc::ServerBidiReactor<Request, Response> {
 public:
  PoseStream(grpc::CallbackServerContext* context, reasoner::KnowledgeBase* kb,
             PoseStreamOptions options)
      : context_(context), kb_(kb), options_(options) {
    reading_ = true;
    StartRead(&incoming_);
    applier_ = std::thread([this] { Run(); });
  }

  void OnReadDone(bool ok) override {
    {
      absl::MutexLock lock(&mu_);
      reading_ = false;
      if (!ok) {
        reads_done_ = true;  // the client's half-close, or the call is over
        return;
      }
      queued_samples_ += incoming_.samples_size();
      queue_.push_back(std::move(incoming_));
      incoming_.Clear();
    }
    MaybeRead();
  }

  void OnWriteDone(bool ok) override {
    const Response* next = nullptr;
    bool finish = false;
    {
      absl::MutexLock lock(&mu_);
      outgoing_.pop_front();
      if (!ok) {
        write_failed_ = true;  // the client went away: what was committed stays
        outgoing_.clear();
      }
      if (!outgoing_.empty()) {
        next = &outgoing_.front();  // deque: stays where it is while acks are added behind it
      } else {
        writing_ = false;
        finish = FinishDueLocked();
      }
    }
    if (next != nullptr) StartWrite(next);
    if (finish) {
      Finish(final_status_);
      return;
    }
    MaybeRead();  // the acks written make room
  }

  void OnCancel() override {
    absl::MutexLock lock(&mu_);
    cancelled_ = true;
  }

  void OnDone() override {
    // The applying thread has called Finish, its last step; it may still be returning.
    if (applier_.get_id() == std::this_thread::get_id()) {
      applier_.detach();
    } else {
      applier_.join();
    }
    delete this;
  }

 private:
  // The applying thread: takes runs of queued batches and applies them until the client has
  // sent all (OK), a batch is refused (its error) or the call is cancelled.
  void Run() {
    grpc::Status status = grpc::Status::OK;
    std::vector<Request> run;
    std::vector<const Request*> pointers;
    while (true) {
      {
        absl::MutexLock lock(&mu_);
        mu_.Await(absl::Condition(this, &PoseStream::ReadyLocked));
        if (cancelled_ || write_failed_) {
          status = grpc::Status(grpc::StatusCode::CANCELLED, "the stream was cancelled");
          break;
        }
        if (queue_.empty()) {
          if (context_->IsCancelled()) {
            status = grpc::Status(grpc::StatusCode::CANCELLED, "the stream was cancelled");
          }
          break;  // every batch the client sent is applied
        }
        TakeRunLocked(&run);
      }
      MaybeRead();
      pointers.clear();
      for (const Request& r : run) pointers.push_back(&r);
      absl::Status s = ApplyRun(
          pointers, [this](ontology::PoseBatch b) { return kb_->AppendPoses(std::move(b)); },
          [&](size_t i, ontology::TimeNs record_time) {
            Response ack;
            ack.set_batch_id(run[i].batch_id());
            ack.set_accepted(run[i].samples_size());
            *ack.mutable_record_time() = ToProto(record_time);
            Acknowledge(std::move(ack));
          });
      run.clear();
      if (!s.ok()) {
        status = ToGrpcStatus(s);
        break;
      }
    }
    bool finish;
    {
      absl::MutexLock lock(&mu_);
      stopped_ = true;  // nothing more is read or applied
      queue_.clear();
      final_status_ = std::move(status);
      finish_wanted_ = true;
      finish = FinishDueLocked();
    }
    if (finish) Finish(final_status_);
  }

  bool ReadyLocked() const ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) {
    return cancelled_ || write_failed_ || reads_done_ || !queue_.empty();
  }

  // The oldest queued batch and the ones after it of the same kind, as long as their samples
  // together stay within max_merged_samples. An empty batch goes alone (it is refused).
  void TakeRunLocked(std::vector<Request>* run) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) {
    int64_t samples = queue_.front().samples_size();
    const bool correction = queue_.front().correction();
    run->push_back(std::move(queue_.front()));
    queue_.pop_front();
    while (samples > 0 && !queue_.empty()) {
      const Request& next = queue_.front();
      if (next.correction() != correction || next.samples_size() == 0 ||
          samples + next.samples_size() > options_.max_merged_samples) {
        break;
      }
      samples += next.samples_size();
      run->push_back(std::move(queue_.front()));
      queue_.pop_front();
    }
    queued_samples_ -= samples;
  }

  // Starts the next read when there is room: the queue and the acks not yet written are the
  // stream's flow control.
  void MaybeRead() {
    {
      absl::MutexLock lock(&mu_);
      if (reading_ || reads_done_ || stopped_ || cancelled_) return;
      if (static_cast<int>(queue_.size()) >= options_.max_queued_batches ||
          queued_samples_ >= options_.max_queued_samples ||
          static_cast<int>(outgoing_.size()) >= options_.max_queued_batches) {
        return;
      }
      reading_ = true;
    }
    StartRead(&incoming_);
  }

  void Acknowledge(Response ack) {
    const Response* first = nullptr;
    {
      absl::MutexLock lock(&mu_);
      if (write_failed_) return;
      outgoing_.push_back(std::move(ack));
      if (!writing_) {
        writing_ = true;
        first = &outgoing_.front();
      }
    }
    if (first != nullptr) StartWrite(first);
  }

  // Whether Finish is to be called now: wanted, every ack written, not called yet.
  bool FinishDueLocked() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) {
    if (!finish_wanted_ || writing_ || finished_) return false;
    finished_ = true;
    return true;
  }

  grpc::CallbackServerContext* const context_;
  reasoner::KnowledgeBase* const kb_;
  const PoseStreamOptions options_;
  std::thread applier_;

  // Written by gRPC when a read completes; touched only while reading_ is false.
  Request incoming_;
  absl::Mutex mu_;
  std::deque<Request> queue_ ABSL_GUARDED_BY(mu_);
  int64_t queued_samples_ ABSL_GUARDED_BY(mu_) = 0;
  std::deque<Response> outgoing_ ABSL_GUARDED_BY(mu_);  // the front is being written
  bool reading_ ABSL_GUARDED_BY(mu_) = false;
  bool reads_done_ ABSL_GUARDED_BY(mu_) = false;
  bool writing_ ABSL_GUARDED_BY(mu_) = false;
  bool write_failed_ ABSL_GUARDED_BY(mu_) = false;
  bool cancelled_ ABSL_GUARDED_BY(mu_) = false;
  bool stopped_ ABSL_GUARDED_BY(mu_) = false;
  bool finish_wanted_ ABSL_GUARDED_BY(mu_) = false;
  bool finished_ ABSL_GUARDED_BY(mu_) = false;
  // Set once, before finish_wanted_.
  grpc::Status final_status_;
};

// Whether the only string fields of an AppendPosesRequest are its samples' entity_id and
// frame_id: then ToPoseBatch checks their lengths itself, which is what CheckStringLimits
// would (a field added to the messages makes this false, and CheckStringLimits does it).
bool OnlySampleIdsAreStrings() {
  using google::protobuf::FieldDescriptor;
  const auto* sample = v1::PoseSample::descriptor();
  std::vector<const google::protobuf::Descriptor*> todo = {v1::AppendPosesRequest::descriptor()};
  std::vector<const google::protobuf::Descriptor*> seen;
  while (!todo.empty()) {
    const google::protobuf::Descriptor* d = todo.back();
    todo.pop_back();
    if (std::find(seen.begin(), seen.end(), d) != seen.end()) continue;
    seen.push_back(d);
    for (int i = 0; i < d->field_count(); ++i) {
      const FieldDescriptor* f = d->field(i);
      if (f->type() == FieldDescriptor::TYPE_STRING) {
        if (d != sample || (f->name() != "entity_id" && f->name() != "frame_id")) return false;
      } else if (f->type() == FieldDescriptor::TYPE_MESSAGE) {
        todo.push_back(f->message_type());
      }
    }
  }
  return true;
}

}  // namespace

absl::StatusOr<ontology::PoseBatch> ToPoseBatch(const v1::AppendPosesRequest& request) {
  if (request.samples_size() > kMaxSamplesPerBatch) {
    // The string limits first, as for every request.
    if (absl::Status s = CheckStringLimits(request); !s.ok()) return s;
    return absl::ResourceExhaustedError(absl::StrCat("batch has ", request.samples_size(),
                                                     " samples; at most ", kMaxSamplesPerBatch));
  }
  // The common case without a field name made per sample (they cost as much as the rest of
  // the conversion): a sample found wrong sends the whole batch the careful way, which finds
  // the first error as it always did.
  static const bool kCheckedHere = OnlySampleIdsAreStrings();
  static const size_t kMaxId = MaxStringLength("entity_id");
  static const size_t kMaxFrame = MaxStringLength("frame_id");
  ontology::PoseBatch batch;
  batch.correction = request.correction();
  batch.samples.reserve(request.samples_size());
  bool careful = !kCheckedHere;
  for (int i = 0; i < request.samples_size() && !careful; ++i) {
    const v1::PoseSample& s = request.samples(i);
    if (s.entity_id().size() > kMaxId || s.frame_id().size() > kMaxFrame || !s.has_valid_time() ||
        !s.has_pose()) {
      careful = true;
      break;
    }
    auto t = FromProto(s.valid_time(), "");
    if (!t.ok()) {
      careful = true;
      break;
    }
    ontology::PoseSample& out = batch.samples.emplace_back();
    out.entity_id = s.entity_id();
    out.valid_time = *t;
    out.frame_id = s.frame_id();
    out.pose = FromProto(s.pose());
  }
  if (!careful) return batch;
  if (absl::Status s = CheckStringLimits(request); !s.ok()) return s;
  batch.samples.clear();
  for (int i = 0; i < request.samples_size(); ++i) {
    auto sample = FromProto(request.samples(i), absl::StrCat("samples[", i, "]"));
    if (!sample.ok()) return sample.status();
    batch.samples.push_back(*std::move(sample));
  }
  return batch;
}

absl::Status ApplyRun(absl::Span<const v1::AppendPosesRequest* const> run,
                      const AppendPosesFn& append,
                      const std::function<void(size_t, ontology::TimeNs)>& applied) {
  // A batch that does not convert ends the run: the ones before it go in, it is refused.
  std::vector<ontology::PoseBatch> batches;
  absl::Status refused;
  for (const Request* r : run) {
    auto batch = ToPoseBatch(*r);
    if (!batch.ok()) {
      refused = InBatch(r->batch_id(), batch.status());
      break;
    }
    batches.push_back(*std::move(batch));
  }
  if (batches.size() == 1) {
    auto record_time = append(std::move(batches[0]));
    if (!record_time.ok()) return InBatch(run[0]->batch_id(), record_time.status());
    applied(0, *record_time);
  } else if (batches.size() > 1) {
    ontology::PoseBatch merged;
    merged.correction = batches[0].correction;
    size_t total = 0;
    for (const auto& b : batches) total += b.samples.size();
    merged.samples.reserve(total);
    for (auto& b : batches) {
      std::move(b.samples.begin(), b.samples.end(), std::back_inserter(merged.samples));
    }
    auto record_time = append(std::move(merged));
    if (record_time.ok()) {
      for (size_t i = 0; i < batches.size(); ++i) applied(i, *record_time);
    } else {
      // Refused together (a refused merged call changes nothing): one at a time, so that
      // the refusal, its message and the sample it names are the refused batch's own.
      for (size_t i = 0; i < batches.size(); ++i) {
        auto batch = ToPoseBatch(*run[i]);  // converted before: it does again
        if (!batch.ok()) return InBatch(run[i]->batch_id(), batch.status());
        auto one = append(*std::move(batch));
        if (!one.ok()) return InBatch(run[i]->batch_id(), one.status());
        applied(i, *one);
      }
    }
  }
  return refused;
}

grpc::ServerBidiReactor<v1::AppendPosesRequest, v1::AppendPosesResponse>* NewPoseStream(
    grpc::CallbackServerContext* context, reasoner::KnowledgeBase* kb,
    PoseStreamOptions options) {
  return new PoseStream(context, kb, options);
}

}  // namespace qstrr::server
