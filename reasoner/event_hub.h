// The fan-out of committed events to watchers, from memory. The knowledge base publishes each
// commit's events (supersession records included) here once they are durable, in sequence
// order; the hub keeps a window of the most recent ones and pushes each event to the
// subscriptions whose filter it matches. A watcher whose cursor lies before the window catches
// up from the store, then subscribes. So a commit costs the writer one pass over its events and
// the matching subscriptions (not one store read per watcher), and a slow watcher only grows its
// own bounded backlog: past it, the subscription is ended and names the seq to resume from.
//
// Thread safety: thread-safe. A Subscription is used by one thread at a time.
#ifndef QSTRR_REASONER_EVENT_HUB_H_
#define QSTRR_REASONER_EVENT_HUB_H_

#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/container/flat_hash_map.h"
#include "absl/container/flat_hash_set.h"
#include "absl/functional/any_invocable.h"
#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"
#include "ontology/instance.h"
#include "ontology/store.h"

namespace qstrr::reasoner {

struct EventHubOptions {
  // Events kept in memory for watchers that subscribe a little behind the newest.
  std::size_t window = 100'000;
  // Matching events a subscription may hold undelivered before it is ended.
  std::size_t backlog = 20'000;
};

// Which events a watcher wants: empty fields match any.
struct EventFilter {
  std::string type;
  std::string entity_id;  // subject or object
  std::string building;   // the events of this building's entities (Event::scope)
  bool Matches(const ontology::Event& e) const {
    return (type.empty() || e.type == type) &&
           (entity_id.empty() || e.subject == entity_id || e.object == entity_id) &&
           (building.empty() || e.scope == building);
  }
};

class EventHub {
 public:
  // Events are shared between the window and every subscription's backlog, and never change
  // once published: one copy however many watch them.
  using EventRef = std::shared_ptr<const ontology::Event>;

  // `latest` is the greatest sequence number already stored (published events follow it).
  EventHub(int64_t latest, EventHubOptions options = {});
  ~EventHub();
  EventHub(const EventHub&) = delete;
  EventHub& operator=(const EventHub&) = delete;

  // The greatest sequence number published.
  int64_t Latest() const;

  // Publishes events with sequence numbers after Latest(), in increasing order. Events at or
  // before Latest() are skipped (published already).
  void Publish(std::vector<ontology::Event> events);

  class Subscription;
  // A subscription for the events after `after_seq` that match `filter`; nullptr when events
  // after `after_seq` have left the window already (catch up from the store first). The
  // subscription must be destroyed before the hub.
  std::unique_ptr<Subscription> Subscribe(EventFilter filter, int64_t after_seq);

  class Subscription {
   public:
    ~Subscription();
    Subscription(const Subscription&) = delete;
    Subscription& operator=(const Subscription&) = delete;

    struct Batch {
      std::vector<EventRef> events;  // in sequence order
      int64_t watched_to = 0;        // every event up to here was considered
    };
    // The matching events not delivered yet, waiting up to `timeout` for one; events may be
    // empty when the wait ran out (watched_to then says how far the hub got). At most
    // `max_events` (the rest stay for the next call). RESOURCE_EXHAUSTED, naming the seq to
    // resume from, when the backlog overflowed.
    absl::StatusOr<Batch> Next(absl::Duration timeout, std::size_t max_events = 1000);

    // Next without waiting, for watchers that share threads: when there is nothing to deliver
    // (events empty), `on_ready` is armed instead and called once, from the publishing thread
    // and under the hub's lock, when a matching event arrives or the backlog overflows. It must
    // be quick and must not call into the hub (schedule the next Poll elsewhere). An armed
    // callback is replaced by the next Poll's.
    absl::StatusOr<Batch> Poll(std::size_t max_events, absl::AnyInvocable<void()> on_ready);
    // Takes back an armed on_ready without calling it: true when there was one (then it will
    // not be called), false when none was armed or it has been called already.
    bool Disarm();

   private:
    friend class EventHub;
    Subscription(EventHub* hub, EventFilter filter, int64_t watched)
        : hub_(hub), filter_(std::move(filter)), delivered_(watched) {}
    EventHub* const hub_;
    const EventFilter filter_;
    // Guarded by hub_->mutex_ (the annotations cannot name another object's mutex).
    absl::CondVar ready_;  // signalled when pending_ grows or the backlog overflows
    absl::AnyInvocable<void()> on_ready_;  // armed by Poll, called by Deliver
    std::deque<EventRef> pending_;
    int64_t delivered_;  // every event up to here was delivered or left out
    bool overflowed_ = false;
  };

 private:
  void Deliver(const EventRef& e, Subscription* s) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_);
  // The batch of what `s` has pending (the body of Next and Poll).
  absl::StatusOr<Subscription::Batch> TakeLocked(Subscription* s, std::size_t max_events)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_);
  void Remove(Subscription* s);

  const EventHubOptions options_;
  mutable absl::Mutex mutex_;
  int64_t latest_ ABSL_GUARDED_BY(mutex_);
  // The greatest seq no longer in the window (kept in the store only).
  int64_t evicted_to_ ABSL_GUARDED_BY(mutex_);
  std::deque<EventRef> window_ ABSL_GUARDED_BY(mutex_);
  // Subscriptions by the entity they follow, and those that follow any.
  absl::flat_hash_map<std::string, absl::flat_hash_set<Subscription*>> by_entity_
      ABSL_GUARDED_BY(mutex_);
  absl::flat_hash_set<Subscription*> any_entity_ ABSL_GUARDED_BY(mutex_);
};

}  // namespace qstrr::reasoner

#endif  // QSTRR_REASONER_EVENT_HUB_H_
