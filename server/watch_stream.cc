#include "server/watch_stream.h"

#include <algorithm>
#include <atomic>
#include <memory>
#include <string>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/synchronization/mutex.h"
#include "server/convert.h"
#include "server/request_limits.h"
#include "server/status.h"

namespace qstrr::server {
namespace {

using Response = v1::WatchEventsResponse;

// One token drives the stream: a scheduled step, a write in flight, or an armed subscription
// (whose on_ready schedules the next step); exactly one of them at a time, so Step never runs
// twice at once. OnCancel takes the token back from an idle subscription (Disarm), else the
// holder sees the cancellation at its next step. Steps hold the reactor alive (holds_): it is
// deleted when gRPC is done with it and no step is scheduled.
class WatchStream final : public grpc::ServerWriteReactor<Response> {
 public:
  WatchStream(grpc::CallbackServerContext* context, const v1::WatchEventsRequest& request,
              reasoner::KnowledgeBase* kb, WorkQueue* work)
      : context_(context),
        kb_(kb),
        work_(work),
        filter_{request.event_type(), request.entity_id(), request.building_id()},
        watched_(request.after_seq()) {
    if (grpc::Status s = CheckRequest(request); !s.ok()) {
      Finish(s);
      return;
    }
    if (request.after_seq() < 0) {
      Finish(ToGrpcStatus(absl::InvalidArgumentError(
          absl::StrCat("after_seq: must be >= 0, not ", request.after_seq()))));
      return;
    }
    if (!request.event_type().empty()) query_.types.push_back(request.event_type());
    query_.entity_id = request.entity_id();
    query_.limit = 1000;
    Schedule();
  }

  void OnWriteDone(bool ok) override {
    if (!ok) write_failed_ = true;  // the client has gone
    Schedule();
  }

  void OnCancel() override {
    cancelled_ = true;
    absl::MutexLock lock(&mu_);
    if (live_ != nullptr && live_->Disarm()) Schedule();
  }

  void OnDone() override { Release(); }

 private:
  // Hands the token to a step on the work queue.
  void Schedule() {
    holds_.fetch_add(1, std::memory_order_relaxed);
    work_->Schedule([this] {
      Step();
      Release();
    });
  }

  void Release() {
    if (holds_.fetch_sub(1, std::memory_order_acq_rel) == 1) delete this;
  }

  void Step() {
    if (cancelled_ || write_failed_ || context_->IsCancelled()) {
      End(grpc::Status::OK);  // nobody reads what it would say
      return;
    }
    if (live_ == nullptr) {
      CatchUp();
    } else {
      Live();
    }
  }

  // One page from the store; subscribes instead once the hub's window reaches the cursor. The
  // first round always reads the store: it checks the filter, and the first message says where
  // the catch-up ended, events or not.
  void CatchUp() {
    if (!first_) {
      if (auto live = kb_->event_hub().Subscribe(filter_, watched_)) {
        {
          absl::MutexLock lock(&mu_);
          live_ = std::move(live);
        }
        Live();
        return;
      }
    }
    // Read before the page: every event up to it is in the store by then.
    const int64_t latest = kb_->LatestEventSeq();
    if (!filter_.building.empty()) {
      // The store keeps the building each event happened in. Checked on the first page only:
      // a building deleted since still has its events.
      if (first_) {
        if (auto s = kb_->CheckBuildingFilter(filter_.building, {}); !s.ok()) {
          End(ToGrpcStatus(s));  // it names building_id
          return;
        }
      }
      query_.building = filter_.building;
    }
    query_.after_seq = watched_;
    auto page = kb_->ListEvents(query_);
    if (!page.ok()) {
      End(ToGrpcStatus(page.status()));
      return;
    }
    // A last page has seen everything up to `latest` (what the filter left out too).
    watched_ = page->next
                   ? page->events.back().seq
                   : std::max(latest, page->events.empty() ? watched_ : page->events.back().seq);
    if (page->events.empty() && !first_) {
      Schedule();  // nothing to say: the next page, or the subscription, in a later step
      return;
    }
    first_ = false;
    response_.Clear();
    for (const ontology::Event& e : page->events) ToProto(e, response_.add_events());
    response_.set_watched_to_seq(watched_);
    StartWrite(&response_);
  }

  // What the subscription holds, or, with nothing, the token to the subscription.
  void Live() {
    auto batch = live_->Poll(1000, [this] { Schedule(); });
    if (!batch.ok()) {
      End(ToGrpcStatus(batch.status()));
      return;
    }
    if (batch->events.empty()) {
      // Armed. A cancellation that came meanwhile found nothing to disarm: take the token back.
      if (cancelled_ && live_->Disarm()) Schedule();
      return;
    }
    response_.Clear();
    for (const auto& e : batch->events) ToProto(*e, response_.add_events());
    response_.set_watched_to_seq(batch->watched_to);
    StartWrite(&response_);
  }

  void End(const grpc::Status& status) {
    std::unique_ptr<reasoner::EventHub::Subscription> live;
    {
      absl::MutexLock lock(&mu_);
      live = std::move(live_);
    }
    live.reset();  // no on_ready after this
    Finish(status);
  }

  grpc::CallbackServerContext* const context_;
  reasoner::KnowledgeBase* const kb_;
  WorkQueue* const work_;
  const reasoner::EventFilter filter_;
  ontology::EventQuery query_;
  int64_t watched_;  // every event up to here has been considered
  bool first_ = true;
  Response response_;  // the write in flight
  std::atomic<bool> cancelled_ = false;
  std::atomic<bool> write_failed_ = false;
  std::atomic<int> holds_ = 1;  // gRPC's, until OnDone, and one per scheduled step
  // Set and reset by steps; OnCancel reads it under mu_ (mu_ before the hub's lock).
  absl::Mutex mu_;
  std::unique_ptr<reasoner::EventHub::Subscription> live_;
};

}  // namespace

grpc::ServerWriteReactor<v1::WatchEventsResponse>* NewWatchStream(
    grpc::CallbackServerContext* context, const v1::WatchEventsRequest& request,
    reasoner::KnowledgeBase* kb, WorkQueue* work) {
  return new WatchStream(context, request, kb, work);
}

}  // namespace qstrr::server
