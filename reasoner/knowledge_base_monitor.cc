// The knowledge base's monitor (knowledge_base.h): loading it from the store, keeping it told of
// entities, deriving relation changes and events from pose batches, and reading them back.
#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <map>
#include <utility>

#include "absl/container/flat_hash_map.h"
#include "absl/container/flat_hash_set.h"
#include "absl/status/status.h"
#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "ontology/validate.h"
#include "reasoner/knowledge_base.h"
#include "reasoner/shape_solid.h"

namespace qstrr::reasoner {

using ontology::FormatTime;
using ontology::TimeNs;

std::optional<TimeNs> KnowledgeBase::ExistsFrom(const std::string& id) const {
  auto history = store_->EntityHistory(id, {});
  if (!history.ok()) return std::nullopt;
  std::optional<TimeNs> begin;
  for (const ontology::EntityVersion& v : *history) {
    if (!v.deleted && (!begin || v.valid_from < *begin)) begin = v.valid_from;
  }
  return begin;
}

absl::Status KnowledgeBase::AddToMonitor(const ontology::EntityVersion& version,
                                         geometry::Solid solid, geometry::Pose rest) {
  // It exists from its earliest version on (the one given, for one just created), in the
  // buildings its versions name: from its history when it has more than one.
  TimeNs begin = version.valid_from;
  std::vector<std::pair<geometry::Instant, std::string>> scopes;
  if (version.record.version > 1) {
    auto history = store_->EntityHistory(version.entity.id, {});
    if (!history.ok()) return history.status();
    for (const ontology::EntityVersion& h : *history) {
      if (!h.deleted) begin = std::min(begin, h.valid_from);
    }
    scopes = ScopesOverTime(*history);
  }
  if (auto s = monitor_->AddEntity(version.entity.id, version.entity.concept_name,
                                   std::move(solid), rest, begin, ScopeOf(version.entity));
      !s.ok()) {
    return s;
  }
  if (scopes.size() <= 1) return absl::OkStatus();
  return monitor_->SetScopes(version.entity.id, std::move(scopes), /*follow=*/false).status();
}

std::vector<std::pair<geometry::Instant, std::string>> KnowledgeBase::ScopesOverTime(
    const std::vector<ontology::EntityVersion>& history,
    const ontology::EntityVersion* written) const {
  // The version holding from each valid_from: the newest record there.
  std::map<TimeNs, const ontology::EntityVersion*> holding;
  for (const ontology::EntityVersion& v : history) {
    auto [it, added] = holding.try_emplace(v.valid_from, &v);
    if (!added && v.record.record_time >= it->second->record.record_time) it->second = &v;
  }
  if (written != nullptr) holding[written->valid_from] = written;
  std::vector<std::pair<geometry::Instant, std::string>> scopes;
  absl::ReaderMutexLock lock(&mutex_);
  for (const auto& [from, v] : holding) {
    if (v->deleted) continue;
    std::string scope = ScopeOfLocked(v->entity);
    if (!scopes.empty() && scopes.back().second == scope) continue;
    scopes.push_back({from, std::move(scope)});
  }
  return scopes;
}

absl::StatusOr<ontology::EntityVersion> KnowledgeBase::CorrectValidFrom(const std::string& id,
                                                                        TimeNs valid_from) {
  if (auto s = ontology::ValidateId(id); !s.ok()) return ontology::WithField("id", s);
  MonitorLock lock(this);
  ontology::DerivedFacts derived;
  bool moved = false;
  if (options_.monitor && monitor_->Contains(id)) {
    if (valid_from < monitor_->horizon()) {
      Log("monitor: a valid_from correction reaches before the correction window: replaying the "
          "history");
      if (auto s = LoadMonitor(/*from_history=*/true); !s.ok()) return s;
    }
    auto exists = ExistsFrom(id);
    if (exists && valid_from < *exists) {
      absl::ReaderMutexLock ontology(&mutex_);
      auto update = monitor_->ExistedFrom(id, valid_from);
      if (!update.ok()) return update.status();
      moved = true;
      went_back_ = update->went_back;
      AddDerived(*update, &derived);
    }
  }
  std::optional<ontology::EntityVersion> version;
  auto record_time = Commit(moved, &derived, [&]() -> absl::StatusOr<TimeNs> {
    auto v = store_->CorrectValidFrom(id, valid_from, derived);
    if (!v.ok()) return v.status();
    version = *std::move(v);
    return version->record.record_time;
  });
  if (!record_time.ok()) return record_time.status();
  return *std::move(version);
}

absl::Status KnowledgeBase::HistoryFor(const PoseCorrections& batch, bool correction) {
  if (!monitor_->NeedsHistory(batch, correction)) return absl::OkStatus();
  Log("monitor: a correction reaches before the correction window: replaying the history");
  if (auto s = LoadMonitor(/*from_history=*/true); !s.ok()) {
    return absl::Status(s.code(), absl::StrCat("replaying the history for a correction: ",
                                               s.message()));
  }
  return absl::OkStatus();
}

void KnowledgeBase::MonitorEntity(const ontology::EntityVersion& version) {
  if (!options_.monitor) return;
  // The solid is built outside every lock; the monitor takes it when it is free, so a created,
  // reshaped or deleted entity never waits for a long update (a correction) to end: that update
  // applies it when it lets go (MonitorLock).
  auto solid = ToSolid(version.entity.shape);
  PendingEntity change{version, {}};
  if (solid.ok() && *solid) change.solid = **std::move(solid);
  Queue(std::move(change));
}

void KnowledgeBase::ForgetEntity(const std::string& id) {
  PendingEntity change;
  change.version.entity.id = id;
  change.forget = true;
  Queue(std::move(change));
}

void KnowledgeBase::Queue(PendingEntity change) {
  {
    absl::MutexLock lock(&pending_mutex_);
    pending_.push_back(std::move(change));
  }
  if (monitor_mutex_.TryLock()) ReleaseMonitor();
}

void KnowledgeBase::ReleaseMonitor() {
  while (true) {
    ApplyPending();
    monitor_mutex_.Unlock();
    {
      absl::MutexLock lock(&pending_mutex_);
      if (pending_.empty()) return;
    }
    // Queued after the last look: take it in, unless another holder will.
    if (!monitor_mutex_.TryLock()) return;
  }
}

void KnowledgeBase::ApplyPending() {
  std::deque<PendingEntity> changes;
  {
    absl::MutexLock lock(&pending_mutex_);
    changes.swap(pending_);
  }
  for (PendingEntity& c : changes) ApplyEntity(c);
}

void KnowledgeBase::ApplyEntity(PendingEntity& change) {
  const ontology::EntityVersion& version = change.version;
  std::vector<std::string> views;  // cameras whose visible volumes to compute again
  if (change.forget || !change.solid) {
    (void)monitor_->Remove(version.entity.id);  // deleted, or a shape taken away
    occlusion_.Remove(version.entity.id, &views);
    RefreshViews(views);
    return;
  }
  if (occlusion_.Contains(version.entity.id) || OcclusionCandidate(version.entity)) {
    Occlude(version, *change.solid, AtRest(version.entity.id), &views);
  }
  if (monitor_->Contains(version.entity.id)) {
    (void)monitor_->UpdateSolid(version.entity.id, *std::move(change.solid));
    RefreshViews(views);
    return;
  }
  (void)AddToMonitor(version, *std::move(change.solid), geometry::Pose::Identity());
  RefreshViews(views);
  // Given a shape after it was attached, or after what hangs on it was: attach them now (their
  // pairs begin at the next update, as a new entity's do).
  std::vector<AttachmentInfo> mine;
  {
    absl::MutexLock lock(&attachments_mutex_);
    for (const auto& [child, a] : attachments_) {
      if (child == version.entity.id || a.parent == version.entity.id) mine.push_back(a);
    }
  }
  for (const AttachmentInfo& a : mine) {
    if (monitor_->Contains(a.child) && monitor_->Contains(a.parent)) {
      (void)AttachInMonitor(a, /*follow=*/false);  // refused when attached already
    }
  }
}

void KnowledgeBase::AddDerived(const MonitorUpdate& update, ontology::DerivedFacts* derived) {
  for (const Rewind& r : update.rewound) {
    derived->superseded.push_back({r.subject, r.object, r.after});
  }
  for (const RelationChange& c : update.changes) {
    derived->changes.push_back(
        {c.subject, c.object, std::string(geometry::Rcc8Name(c.relation)), c.time});
  }
  for (const MonitorEvent& e : update.events) {
    ontology::Event event;
    event.type = e.type;
    event.subject = e.subject;
    event.object = e.object;
    event.valid_time = e.time;
    // Where the pair was related then (an entity that changed building since keeps its events
    // in the building they happened in).
    if (auto scope = monitor_->PairScope(e.subject, e.object, e.time)) event.scope = *scope;
    derived->events.push_back(std::move(event));
  }
}


absl::Status KnowledgeBase::Derive(ontology::PoseBatch* batch, bool* moved) {
  *moved = false;
  if (!options_.monitor) return absl::OkStatus();
  // Each followed entity's samples in batch order. A batch the store will refuse derives
  // nothing and leaves the monitor as it was.
  PoseCorrections by_entity;
  absl::flat_hash_map<std::string, std::size_t> index;
  absl::flat_hash_set<std::string> others;
  for (const ontology::PoseSample& s : batch->samples) {
    if (!monitor_->Contains(s.entity_id)) {
      others.insert(s.entity_id);  // no shape (nothing to relate), or unknown
      continue;
    }
    auto [it, added] = index.try_emplace(s.entity_id, by_entity.size());
    if (added) by_entity.push_back({s.entity_id, {}});
    by_entity[it->second].second.push_back({s.valid_time, ToGeometryPose(s.pose)});
  }
  if (by_entity.empty()) return absl::OkStatus();
  for (const std::string& id : others) {
    if (store_->EntityHistory(id, {}).status().code() == absl::StatusCode::kNotFound) {
      return absl::OkStatus();  // an unknown entity: the store refuses the batch
    }
  }
  if (auto s = HistoryFor(by_entity, batch->correction); !s.ok()) return s;
  absl::ReaderMutexLock lock(&mutex_);
  if (batch->correction) {
    if (auto s = monitor_->CheckCorrections(by_entity); !s.ok()) return s;
  } else {
    for (const auto& [id, samples] : by_entity) {
      if (auto s = monitor_->CheckSamples(id, samples); !s.ok()) {
        // Not after the newest: the store refuses it with a better message.
        if (s.code() == absl::StatusCode::kInvalidArgument) return absl::OkStatus();
        return s;
      }
    }
  }
  *moved = true;  // past the checks: an error now leaves the monitor half moved
  updates_since_checkpoint_ += batch->samples.size();
  for (const auto& [id, samples] : by_entity) Unocclude(id);  // it moves now
  auto update = batch->correction ? monitor_->Correct(by_entity) : monitor_->Append(by_entity);
  if (!update.ok()) return update.status();
  went_back_ = update->went_back;
  AddDerived(*update, &batch->derived);
  return absl::OkStatus();
}

absl::StatusOr<TimeNs> KnowledgeBase::Commit(
    bool moved, ontology::DerivedFacts* derived,
    const std::function<absl::StatusOr<TimeNs>()>& write, bool may_checkpoint) {
  if (moved && may_checkpoint) {
    derived->checkpoint = DueCheckpoint(went_back_ || !derived->superseded.empty());
  }
  went_back_ = false;
  absl::StatusOr<TimeNs> record_time = write();
  if (record_time.ok() && derived->checkpoint) updates_since_checkpoint_ = 0;
  if (record_time.ok() && !(derived->events.empty() && derived->superseded.empty())) {
    // The new events (supersession records included) as the store numbered them, read once
    // for every watcher. Writes that derive events all commit here, under monitor_mutex_, so
    // they are published in sequence order.
    ontology::EventQuery query;
    query.after_seq = events_->Latest();
    query.limit = 10000;
    for (;;) {
      auto page = store_->ListEvents(query);
      if (!page.ok()) {
        // Committed all the same: the next commit's reading publishes them, and a watcher
        // catching up from the store finds them.
        break;
      }
      if (page->events.empty()) break;
      query.after_seq = page->events.back().seq;
      const bool more = page->next.has_value();
      events_->Publish(std::move(page->events));
      if (!more) break;
    }
  }
  if (!record_time.ok() && moved) {
    // The monitor moved on with values that were refused: start it again from the store (its
    // checkpoint and what followed).
    if (auto s = LoadMonitor(); !s.ok()) {
      return absl::InternalError(absl::StrCat(record_time.status().message(),
                                              "; and reloading the monitor failed: ", s.message()));
    }
  }
  return record_time;
}

absl::StatusOr<TimeNs> KnowledgeBase::AppendJointValues(ontology::JointBatch batch) {
  if (batch.values.empty()) return absl::InvalidArgumentError("values is empty");
  // Each entity's values in batch order, checked.
  std::vector<std::pair<std::string, std::vector<std::pair<Instant, double>>>> by_entity;
  absl::flat_hash_map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < batch.values.size(); ++i) {
    const ontology::JointValue& v = batch.values[i];
    const std::string where = absl::StrCat("values[", i, "]");
    if (auto s = ontology::ValidateId(v.entity_id); !s.ok()) {
      return ontology::WithField(absl::StrCat(where, ".entity_id"), s);
    }
    if (!std::isfinite(v.value)) {
      return absl::InvalidArgumentError(absl::StrCat(where, ".value: not a finite number"));
    }
    auto [it, added] = index.try_emplace(v.entity_id, by_entity.size());
    if (added) {
      std::optional<AttachmentInfo> a = AttachmentOf(v.entity_id, {});
      if (!a) {
        if (auto known = store_->EntityHistory(v.entity_id, {}); !known.ok()) {
          return ontology::WithField(where, known.status());
        }
      }
      if (!a || a->kind == geometry::Joint::Kind::kFixed) {
        return absl::FailedPreconditionError(absl::StrCat(
            where, ": entity '", v.entity_id, "' is not attached by a hinge or a slider",
            a ? absl::StrCat(" (its attachment to '", a->parent, "' is rigid)") : ""));
      }
      by_entity.push_back({v.entity_id, {}});
    } else if (v.valid_time <= by_entity[it->second].second.back().first) {
      return absl::InvalidArgumentError(absl::StrCat(
          where, ".valid_time: ", FormatTime(v.valid_time), " is not after the batch's previous ",
          "value of entity '", v.entity_id, "' (valid times must increase per entity)"));
    }
    by_entity[it->second].second.push_back({v.valid_time, v.value});
  }
  MonitorLock lock(this);
  bool moved = false;
  absl::Status derived = [&]() -> absl::Status {
    if (!options_.monitor) return absl::OkStatus();
    for (const auto& [id, values] : by_entity) {
      if (!monitor_->Contains(id)) continue;
      if (auto s = monitor_->CheckJointValues(id, values); !s.ok()) {
        // Not after the newest: the store refuses it with a better message.
        if (s.code() == absl::StatusCode::kInvalidArgument) return absl::OkStatus();
        return s;
      }
    }
    absl::ReaderMutexLock ontology(&mutex_);
    for (const auto& [id, values] : by_entity) {
      if (!monitor_->Contains(id)) continue;
      moved = true;
      updates_since_checkpoint_ += values.size();
      auto update = monitor_->AppendJointValues(id, values);
      if (!update.ok()) return update.status();
      AddDerived(*update, &batch.derived);
    }
    return absl::OkStatus();
  }();
  return Commit(moved, &batch.derived, [&]() -> absl::StatusOr<TimeNs> {
    if (!derived.ok()) return derived;
    return store_->AppendJointValues(batch);
  });
}

absl::StatusOr<std::string> KnowledgeBase::ConceptOfLabel(const std::string& label) const {
  auto plain = [](absl::string_view name) {
    std::string out;
    for (char c : name) {
      if (c != ' ' && c != '_' && c != '-') out.push_back(absl::ascii_tolower(c));
    }
    return out;
  };
  const std::string want = plain(label);
  absl::ReaderMutexLock lock(&mutex_);
  std::vector<std::string> found;
  for (const ontology::Concept& c : current_.concepts()) {
    if (plain(c.name) == want && current_.IsA(c.name, "PhysicalObject")) found.push_back(c.name);
  }
  if (found.size() == 1 && !want.empty()) return found[0];
  return absl::InvalidArgumentError(absl::StrCat(
      "label: '", label, "' is no concept of the ontology below PhysicalObject",
      found.size() > 1 ? " (it names several)" : "",
      "; extend the ontology with it (a label is not guessed)"));
}

absl::StatusOr<std::vector<KnowledgeBase::OpiOutcome>> KnowledgeBase::IngestOpis(
    std::vector<ontology::OpiRecord> records, std::vector<geometry::Solid> solids) {
  if (solids.size() != records.size()) {
    return absl::InternalError(
        absl::StrCat(records.size(), " OPI records with ", solids.size(), " solids"));
  }
  MonitorLock lock(this);
  std::vector<OpiOutcome> outcomes(records.size());
  bool moved = false;
  // What the store applied already (retries) needs no monitor.
  absl::flat_hash_map<std::string, int64_t> last_seq;
  for (const ontology::OpiRecord& r : records) {
    if (last_seq.contains(r.session_id)) continue;
    auto session = store_->GetSession(r.session_id);
    if (!session.ok()) return session.status();
    last_seq[r.session_id] = session->last_seq;
  }
  absl::Status derived = [&]() -> absl::Status {
    for (std::size_t i = 0; i < records.size(); ++i) {
      ontology::OpiRecord& r = records[i];
      OpiOutcome& out = outcomes[i];
      out.concept_name = r.entity.concept_name;
      geometry::Solid& solid = solids[i];
      if (r.seq <= last_seq[r.session_id] || !options_.monitor) {
        if (r.entity.id.empty()) r.entity.id = ontology::GenerateId(r.entity.concept_name);
        continue;
      }
      absl::ReaderMutexLock ontology_lock(&mutex_);
      auto overlapping =
          monitor_->Overlapping(solid, r.entity.concept_name, ScopeOfLocked(r.entity));
      if (!overlapping.ok()) return overlapping.status();
      // Only an object reported before is seen again (not a wall or a floor an OPI's label
      // happens to name): the first in id order, observed before this.
      std::optional<std::string> same;
      for (const std::string& id : *overlapping) {
        auto seen = store_->ListObservations(id);
        if (!seen.ok() || seen->empty()) continue;
        if (seen->back().observed > r.observed) {
          return absl::FailedPreconditionError(
              absl::StrCat("reports[", i, "]: observed at ", ontology::FormatTime(r.observed),
                           ", before the newest observation of '", id, "' it is merged into (",
                           ontology::FormatTime(seen->back().observed), "): report in time order"));
        }
        same = id;
        break;
      }
      moved = true;
      if (same) {
        r.entity.id = *same;  // the same object seen again
        r.merged = true;
        if (auto s = monitor_->UpdateSolid(r.entity.id, std::move(solid)); !s.ok()) return s;
      } else {
        r.entity.id = ontology::GenerateId(r.entity.concept_name);
        // A new object exists from when it was observed (its first version's valid_from).
        if (auto s = monitor_->AddEntity(r.entity.id, r.entity.concept_name, std::move(solid),
                                         geometry::Pose::Identity(), r.observed,
                                         ScopeOfLocked(r.entity));  // ontology_lock is held
            !s.ok()) {
          return s;
        }
      }
      auto arrival = monitor_->Arrive(r.entity.id, r.observed);
      if (!arrival.ok()) return arrival.status();
      AddDerived(arrival->update, &r.derived);
      for (const auto& [other, relation] : arrival->relations) {
        out.relations.push_back({other, std::string(geometry::Rcc8Name(relation))});
      }
      out.events = r.derived.events;
    }
    return absl::OkStatus();
  }();
  std::vector<ontology::OpiResult> results;
  ontology::DerivedFacts all;  // for waking the watchers
  for (const auto& r : records) {
    all.events.insert(all.events.end(), r.derived.events.begin(), r.derived.events.end());
  }
  // No checkpoint here (the reports' facts are written per report): the next pose batch's.
  auto record_time = Commit(
      moved, &all,
      [&]() -> absl::StatusOr<TimeNs> {
        if (!derived.ok()) return derived;
        auto applied = store_->AppendOpiReports(records);
        if (!applied.ok()) return applied.status();
        results = *std::move(applied);
        return results.empty() ? TimeNs{0} : results.back().record_time;
      },
      /*may_checkpoint=*/false);
  if (!record_time.ok()) return record_time.status();
  for (std::size_t i = 0; i < results.size(); ++i) {
    outcomes[i].result = results[i];
    if (results[i].duplicate) outcomes[i].events.clear();  // told the first time
    for (ontology::Event& e : outcomes[i].events) e.record_time = results[i].record_time;
  }
  return outcomes;
}

absl::StatusOr<ontology::EventPage> KnowledgeBase::ListEvents(ontology::EventQuery query,
                                                              const std::string& concept_name,
                                                              const std::string& building) {
  if (!building.empty()) {
    if (auto s = CheckBuildingFilter(building, query.read); !s.ok()) return s;
  }
  // The building an event happened in is stored with it: an entity that moved between
  // buildings has events in both.
  if (!building.empty()) query.building = building;
  if (!concept_name.empty()) {
    auto ids = EntityIds(concept_name, ontology::kTimeMax, query.read);
    if (!ids.ok()) return ids.status();
    query.among = *std::move(ids);
  }
  if (!query.entity_id.empty()) {
    if (auto s = ontology::ValidateId(query.entity_id); !s.ok()) {
      return absl::Status(s.code(), absl::StrCat("entity_id: ", s.message()));
    }
  }
  if (query.window.end && *query.window.end < query.window.begin) {
    return absl::InvalidArgumentError("window: end precedes begin");
  }
  if (query.types.size() > 1) return absl::InvalidArgumentError("at most one event type");
  if (!query.types.empty()) {
    absl::ReaderMutexLock lock(&mutex_);
    if (current_.FindEventType(query.types[0]) == nullptr) {
      return absl::InvalidArgumentError(
          absl::StrCat("event_type: unknown event type '", query.types[0], "'"));
    }
  }
  return store_->ListEvents(query);
}

absl::StatusOr<std::vector<KnowledgeBase::RelationSpan>> KnowledgeBase::RelationHistory(
    const std::string& a, const std::string& b, ontology::Interval window,
    ontology::ReadOptions read) {
  if (auto s = ontology::ValidateId(a); !s.ok()) {
    return absl::Status(s.code(), absl::StrCat("subject_id: ", s.message()));
  }
  if (auto s = ontology::ValidateId(b); !s.ok()) {
    return absl::Status(s.code(), absl::StrCat("object_id: ", s.message()));
  }
  if (window.end && *window.end < window.begin) {
    return absl::InvalidArgumentError("window: end precedes begin");
  }
  auto changes = store_->RelationChanges(a, b, window.EndOrMax(), read);
  if (!changes.ok()) return changes.status();
  std::vector<RelationSpan> spans;
  geometry::Rcc8 current = geometry::Rcc8::kDC;
  TimeNs since = ontology::kTimeMin;
  auto close = [&](TimeNs until) {
    const TimeNs begin = std::max(since, window.begin);
    if (until > begin) spans.push_back({current, {begin, until}});
  };
  for (const ontology::RelationChange& c : *changes) {
    std::optional<geometry::Rcc8> r = geometry::Rcc8FromName(c.relation);
    if (!r) return absl::InternalError(absl::StrCat("stored relation '", c.relation, "'"));
    const geometry::Rcc8 oriented = c.subject == a ? *r : geometry::Converse(*r);
    if (oriented == current) continue;
    close(c.valid_time);
    current = oriented;
    since = c.valid_time;
  }
  // The last span: open, or clipped to the window's end.
  const TimeNs begin = std::max(since, window.begin);
  spans.push_back({current, {begin, window.end}});
  return spans;
}

absl::StatusOr<KnowledgeBase::RelationAt> KnowledgeBase::GetRelationAt(const std::string& a,
                                                                       const std::string& b,
                                                                       TimeNs t,
                                                                       ontology::ReadOptions read) {
  if (auto s = ontology::ValidateId(a); !s.ok()) {
    return absl::Status(s.code(), absl::StrCat("subject_id: ", s.message()));
  }
  if (auto s = ontology::ValidateId(b); !s.ok()) {
    return absl::Status(s.code(), absl::StrCat("object_id: ", s.message()));
  }
  auto changes = store_->RelationChanges(a, b, t == ontology::kTimeMax ? t : t + 1, read);
  if (!changes.ok()) return changes.status();
  RelationAt at;
  if (changes->empty()) return at;
  const ontology::RelationChange& last = changes->back();
  std::optional<geometry::Rcc8> r = geometry::Rcc8FromName(last.relation);
  if (!r) return absl::InternalError(absl::StrCat("stored relation '", last.relation, "'"));
  at.relation = last.subject == a ? *r : geometry::Converse(*r);
  at.since = last.valid_time;
  return at;
}

}  // namespace qstrr::reasoner
