#include "reasoner/event_hub.h"

#include <algorithm>

#include "absl/strings/str_cat.h"

namespace qstrr::reasoner {

EventHub::EventHub(int64_t latest, EventHubOptions options)
    : options_(options), latest_(latest), evicted_to_(latest) {}

EventHub::~EventHub() = default;

int64_t EventHub::Latest() const {
  absl::MutexLock lock(&mutex_);
  return latest_;
}

void EventHub::Deliver(const EventRef& e, Subscription* s) {
  if (s->overflowed_ || e->seq <= s->delivered_ || !s->filter_.Matches(*e)) return;
  if (s->pending_.size() >= options_.backlog) {
    s->overflowed_ = true;
    s->pending_.clear();  // its watcher resumes from the store
  } else {
    s->pending_.push_back(e);
  }
  s->ready_.Signal();
  if (s->on_ready_) {
    auto on_ready = std::move(s->on_ready_);
    s->on_ready_ = nullptr;
    on_ready();
  }
}

void EventHub::Publish(std::vector<ontology::Event> events) {
  absl::MutexLock lock(&mutex_);
  for (ontology::Event& event : events) {
    if (event.seq <= latest_) continue;
    latest_ = event.seq;
    auto e = std::make_shared<const ontology::Event>(std::move(event));
    window_.push_back(e);
    if (window_.size() > options_.window) {
      evicted_to_ = window_.front()->seq;
      window_.pop_front();
    }
    for (Subscription* s : any_entity_) Deliver(e, s);
    for (const std::string* id : {&e->subject, &e->object}) {
      if (id == &e->object && e->object == e->subject) break;
      auto it = by_entity_.find(*id);
      if (it == by_entity_.end()) continue;
      for (Subscription* s : it->second) Deliver(e, s);
    }
  }
}

std::unique_ptr<EventHub::Subscription> EventHub::Subscribe(EventFilter filter, int64_t after_seq) {
  absl::MutexLock lock(&mutex_);
  if (after_seq < evicted_to_) return nullptr;
  auto first = std::upper_bound(window_.begin(), window_.end(), after_seq,
                                [](int64_t seq, const EventRef& e) { return seq < e->seq; });
  std::deque<EventRef> pending;
  for (auto it = first; it != window_.end(); ++it) {
    if (!filter.Matches(**it)) continue;
    // More than a backlog to take over: the watcher reads on from the store.
    if (pending.size() >= options_.backlog) return nullptr;
    pending.push_back(*it);
  }
  std::unique_ptr<Subscription> s(new Subscription(this, std::move(filter), after_seq));
  s->pending_ = std::move(pending);
  if (s->filter_.entity_id.empty()) {
    any_entity_.insert(s.get());
  } else {
    by_entity_[s->filter_.entity_id].insert(s.get());
  }
  return s;
}

void EventHub::Remove(Subscription* s) {
  absl::MutexLock lock(&mutex_);
  if (s->filter_.entity_id.empty()) {
    any_entity_.erase(s);
    return;
  }
  auto it = by_entity_.find(s->filter_.entity_id);
  if (it == by_entity_.end()) return;
  it->second.erase(s);
  if (it->second.empty()) by_entity_.erase(it);
}

EventHub::Subscription::~Subscription() { hub_->Remove(this); }

absl::StatusOr<EventHub::Subscription::Batch> EventHub::Subscription::Next(
    absl::Duration timeout, std::size_t max_events) {
  absl::MutexLock lock(&hub_->mutex_);
  const absl::Time deadline = absl::Now() + timeout;
  while (pending_.empty() && !overflowed_) {
    if (ready_.WaitWithDeadline(&hub_->mutex_, deadline)) break;  // timed out
  }
  return hub_->TakeLocked(this, max_events);
}

absl::StatusOr<EventHub::Subscription::Batch> EventHub::Subscription::Poll(
    std::size_t max_events, absl::AnyInvocable<void()> on_ready) {
  absl::MutexLock lock(&hub_->mutex_);
  on_ready_ = nullptr;
  auto batch = hub_->TakeLocked(this, max_events);
  if (batch.ok() && batch->events.empty()) on_ready_ = std::move(on_ready);
  return batch;
}

bool EventHub::Subscription::Disarm() {
  absl::MutexLock lock(&hub_->mutex_);
  if (!on_ready_) return false;
  on_ready_ = nullptr;
  return true;
}

absl::StatusOr<EventHub::Subscription::Batch> EventHub::TakeLocked(Subscription* s,
                                                                   std::size_t max_events) {
  if (s->overflowed_) {
    return absl::ResourceExhaustedError(
        absl::StrCat("the watcher fell behind (more than ", options_.backlog,
                     " events not delivered); resume with after_seq = ", s->delivered_));
  }
  Subscription::Batch batch;
  const std::size_t n = std::min(max_events, s->pending_.size());
  batch.events.assign(s->pending_.begin(), s->pending_.begin() + n);
  s->pending_.erase(s->pending_.begin(), s->pending_.begin() + n);
  if (n > 0) s->delivered_ = batch.events.back()->seq;
  // Every matching event up to the hub's newest is pending: with none left, all was considered.
  if (s->pending_.empty()) s->delivered_ = std::max(s->delivered_, latest_);
  batch.watched_to = s->delivered_;
  return batch;
}

}  // namespace qstrr::reasoner
