// The knowledge base's monitor loaded from the store (knowledge_base.h): from the newest
// checkpoint and the tail of the history after it, or from the whole history; and the
// checkpoints written as the monitor moves on.
#include <algorithm>
#include <limits>
#include <utility>

#include "absl/container/flat_hash_map.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/time/clock.h"
#include "reasoner/knowledge_base.h"
#include "reasoner/monitor_checkpoint.h"
#include "reasoner/shape_solid.h"

namespace qstrr::reasoner {

using ontology::TimeNs;

namespace {

using Samples = std::vector<std::pair<Instant, geometry::Pose>>;

// Every sample of an entity from `begin` on, ascending.
absl::Status ReadSamples(ontology::Store& store, const std::string& id, TimeNs begin,
                         Samples* out) {
  ontology::PoseQuery q;
  q.entity_id = id;
  q.begin = begin;
  q.limit = 10000;
  while (true) {
    auto page = store.ListPoses(q);
    if (!page.ok()) return page.status();
    for (const auto& s : page->samples) out->push_back({s.valid_time, ToGeometryPose(s.pose)});
    if (!page->next_begin) return absl::OkStatus();
    q.begin = *page->next_begin;
  }
}

}  // namespace

void KnowledgeBase::Log(absl::string_view message) const {
  if (options_.log) options_.log(message);
}

absl::Status KnowledgeBase::LoadMonitor(bool from_history) {
  const absl::Time started = absl::Now();
  {
    absl::ReaderMutexLock lock(&mutex_);
    monitor_ = std::make_unique<Monitor>(&current_, MonitorOptions{});
  }
  occlusion_ = OcclusionModel();
  updates_since_checkpoint_ = 0;
  if (auto s = LoadAttachments(); !s.ok()) return s;
  if (!options_.monitor) return absl::OkStatus();
  absl::flat_hash_map<std::string, AttachmentInfo> attachments;
  {
    absl::MutexLock lock(&attachments_mutex_);
    attachments = attachments_;
  }
  ontology::EntityQuery query;
  query.limit = 1000;
  std::vector<std::string> followed;
  std::vector<std::string> cameras;  // whose views to compute once all are known
  while (true) {
    auto page = store_->ListEntities(query);
    if (!page.ok()) return page.status();
    for (const ontology::EntityVersion& v : page->entities) {
      auto solid = ToSolid(v.entity.shape);
      if (!solid.ok() || !*solid) continue;
      // A child whose parent is gone stays where the parent left it.
      geometry::Pose rest = geometry::Pose::Identity();
      if (attachments.contains(v.entity.id)) {
        auto motion = MotionOf(v.entity.id, ontology::kTimeMax, ontology::kTimeMax, {});
        if (!motion.ok()) return motion.status();
        rest = motion->trajectory().At(ontology::kTimeMax);
      }
      if (OcclusionCandidate(v.entity)) {
        // At rest: not attached and without samples (the monitor has none of them yet).
        bool at_rest = !attachments.contains(v.entity.id);
        if (at_rest) {
          auto samples = store_->GetPoseNeighbours(v.entity.id, ontology::kTimeMax, {});
          if (!samples.ok()) return samples.status();
          at_rest = !samples->at_or_before && !samples->after;
        }
        Occlude(v, **solid, at_rest, &cameras);
      }
      if (auto s = AddToMonitor(v, **std::move(solid), rest); !s.ok()) return s;
      followed.push_back(v.entity.id);
    }
    if (page->next_after_id.empty()) break;
    query.after_id = page->next_after_id;
  }
  if (occlusion_.cameras() > 0) {
    const absl::Time views_begun = absl::Now();
    RefreshViews(cameras);
    Log(absl::StrFormat("monitor: the views of %d cameras among %d occluders in %.3f s",
                        occlusion_.cameras(), occlusion_.occluders(),
                        absl::ToDoubleSeconds(absl::Now() - views_begun)));
  }

  // The newest checkpoint, unless the whole history is asked for (a correction reaching before
  // the horizon) or none can be read (then the history it would have saved is replayed).
  std::optional<MonitorCheckpoint> checkpoint;
  TimeNs checkpoint_time = ontology::kTimeMin;
  if (!from_history) {
    auto stored = store_->LatestCheckpoint();
    if (!stored.ok()) return stored.status();
    if (*stored) {
      auto decoded = DecodeCheckpoint((*stored)->state);
      if (decoded.ok()) {
        checkpoint = *std::move(decoded);
        checkpoint_time = (*stored)->record_time;
      } else {
        Log(absl::StrCat("the monitor's checkpoint is not readable (", decoded.status().message(),
                         "): replaying the whole history"));
      }
    }
  }
  absl::flat_hash_map<std::string, const MonitorCheckpoint::EntityState*> at_checkpoint;
  if (checkpoint) {
    for (const auto& e : checkpoint->entities) at_checkpoint[e.id] = &e;
  }

  // OPIs as they were observed (after the checkpoint), in the order the observations were
  // recorded: their pairs with what is at rest around them. Without a checkpoint, before the
  // samples (as they were then: the entities at rest).
  auto arrivals = [&]() -> absl::Status {
    struct Seen {
      TimeNs record_time;
      std::string id;
      TimeNs observed;
    };
    std::vector<Seen> seen;
    for (const std::string& id : followed) {
      auto observations = store_->ListObservations(id);
      if (!observations.ok()) return observations.status();
      for (const auto& o : *observations) {
        if (o.record_time > checkpoint_time) seen.push_back({o.record_time, id, o.observed});
      }
    }
    std::stable_sort(seen.begin(), seen.end(), [](const Seen& a, const Seen& b) {
      return a.record_time < b.record_time;
    });
    absl::ReaderMutexLock lock(&mutex_);
    for (const Seen& s : seen) {
      auto version = store_->GetEntity(s.id, s.observed, {});
      if (!version.ok()) continue;  // deleted since
      auto solid = ToSolid(version->entity.shape);
      if (!solid.ok() || !*solid) continue;
      if (auto u = monitor_->UpdateSolid(s.id, **std::move(solid)); !u.ok()) return u;
      if (auto a = monitor_->Arrive(s.id, s.observed); !a.ok()) return a.status();
    }
    // Each with its latest shape again.
    for (const Seen& s : seen) {
      auto latest = store_->GetEntity(s.id, ontology::kTimeMax, {});
      if (!latest.ok()) continue;
      auto solid = ToSolid(latest->entity.shape);
      if (solid.ok() && *solid) (void)monitor_->UpdateSolid(s.id, **std::move(solid));
    }
    return absl::OkStatus();
  };
  if (!checkpoint) {
    if (auto s = arrivals(); !s.ok()) return s;
  }

  // Attachments with their joints' values (those up to the checkpoint's; a parent the monitor
  // does not follow is gone: its child stays put).
  std::vector<std::pair<std::string, std::vector<std::pair<Instant, double>>>> joint_tail;
  for (const auto& [child, a] : attachments) {
    if (!monitor_->Contains(child) || !monitor_->Contains(a.parent)) continue;
    std::optional<Instant> up_to;
    if (checkpoint) {
      auto it = at_checkpoint.find(child);
      up_to = it != at_checkpoint.end() && it->second->has_joint_values
                  ? it->second->newest_joint_value
                  : std::numeric_limits<Instant>::min();
    }
    std::vector<std::pair<Instant, double>> tail;
    if (auto u = AttachInMonitor(a, /*follow=*/false, up_to, &tail); !u.ok()) return u.status();
    if (!tail.empty()) joint_tail.push_back({child, std::move(tail)});
  }

  // The samples: with a checkpoint, each entity's from the horizon up to its newest then go into
  // its motion as they were, and the rest (the tail) is followed; without, every sample is.
  absl::flat_hash_map<std::string, Samples> samples;
  int64_t tail_samples = 0;
  for (const std::string& id : followed) {
    Samples& all = samples[id];
    auto it = at_checkpoint.find(id);
    if (it != at_checkpoint.end() && it->second->sampled) {
      TimeNs begin = ontology::kTimeMin;
      if (checkpoint->horizon != std::numeric_limits<Instant>::min()) {
        auto around = store_->GetPoseNeighbours(id, checkpoint->horizon, {});
        if (!around.ok()) return around.status();
        if (around->at_or_before) begin = around->at_or_before->valid_time;
      }
      if (auto s = ReadSamples(*store_, id, begin, &all); !s.ok()) return s;
      auto tail = std::upper_bound(
          all.begin(), all.end(), it->second->newest_sample,
          [](Instant t, const auto& sample) { return t < sample.first; });
      if (auto s = monitor_->LoadMotion(id, Samples(all.begin(), tail)); !s.ok()) return s;
      all.erase(all.begin(), tail);
    } else if (auto s = ReadSamples(*store_, id, ontology::kTimeMin, &all); !s.ok()) {
      return s;
    }
    tail_samples += all.size();
  }
  if (checkpoint) {
    monitor_->Restore(*checkpoint);
    if (auto s = arrivals(); !s.ok()) return s;
    absl::ReaderMutexLock lock(&mutex_);
    for (const auto& [child, values] : joint_tail) {
      if (auto u = monitor_->AppendJointValues(child, values); !u.ok()) return u.status();
    }
  }
  Log(absl::StrFormat(
      "monitor: %d entities; %s; following %d samples", followed.size(),
      checkpoint ? absl::StrFormat("checkpoint of %s with %d pairs",
                                   ontology::FormatTime(checkpoint_time), checkpoint->pairs.size())
                 : std::string(from_history ? "the whole history" : "no checkpoint"),
      tail_samples));

  absl::ReaderMutexLock lock(&mutex_);
  // First each entity's first sample that has none in its motion yet: a pair is followed up to
  // the earlier of its entities' newest samples, so none may look static while the other
  // catches up.
  PoseCorrections firsts;
  // Entities (by id) with their next sample to follow.
  std::vector<std::pair<std::string, std::size_t>> next;
  for (const std::string& id : followed) {
    const Samples& s = samples[id];
    if (s.empty()) continue;
    const bool had = monitor_->Newest(id).has_value();
    if (!had) firsts.push_back({id, {s.front()}});
    next.push_back({id, had ? 0 : 1});
  }
  if (auto u = monitor_->Append(firsts); !u.ok()) return u.status();
  // The rest a slice of valid time at a time, as they came: a pair's candidates are the
  // entities within a motion's reach over the slice, not over the whole history (which would
  // pair every robot with every room it ever passed, over every sample).
  constexpr Instant kSlice = 1'000'000'000;  // 1 s
  std::erase_if(next, [&](const auto& n) { return n.second == samples[n.first].size(); });
  int64_t followed_samples = 0;
  absl::Time reported = absl::Now();
  while (!next.empty()) {
    Instant begin = std::numeric_limits<Instant>::max();
    for (const auto& [id, i] : next) begin = std::min(begin, samples[id][i].first);
    const Instant end = begin + kSlice;
    PoseCorrections slice;
    for (auto& [id, i] : next) {
      const Samples& all = samples[id];
      std::size_t j = i;
      while (j < all.size() && all[j].first < end) ++j;
      if (j > i) slice.push_back({id, {all.begin() + i, all.begin() + j}});
      followed_samples += j - i;
      i = j;
    }
    if (auto u = monitor_->Append(slice); !u.ok()) return u.status();
    std::erase_if(next, [&](const auto& n) { return n.second == samples[n.first].size(); });
    if (absl::Now() - reported > absl::Seconds(2)) {
      reported = absl::Now();
      Log(absl::StrFormat("monitor: followed %d of %d samples", followed_samples, tail_samples));
    }
  }
  updates_since_checkpoint_ = tail_samples;
  const Monitor::Footprint size = monitor_->Size();
  Log(absl::StrFormat("monitor: loaded in %.3f s (%d pairs; %d samples and %d pair states kept)",
                      absl::ToDoubleSeconds(absl::Now() - started), size.pairs, size.samples,
                      size.log_entries));
  return absl::OkStatus();
}

std::optional<std::string> KnowledgeBase::DueCheckpoint(bool rewound) {
  if (!options_.monitor || (!rewound && updates_since_checkpoint_ < options_.checkpoint_every)) {
    return std::nullopt;
  }
  // What corrections within the window behind the oldest newest sample need stays in memory.
  const Instant oldest = monitor_->OldestNewest();
  const Instant window = absl::ToInt64Nanoseconds(options_.correction_window);
  if (oldest != std::numeric_limits<Instant>::max() &&
      oldest > std::numeric_limits<Instant>::min() + window) {
    monitor_->Trim(oldest - window);
  }
  return EncodeCheckpoint(monitor_->Checkpoint());
}

absl::Status KnowledgeBase::CheckpointNow() {
  auto state = DueCheckpoint(/*rewound=*/true);
  if (!state) return absl::OkStatus();
  auto written = store_->WriteCheckpoint(*std::move(state));
  if (!written.ok()) return written.status();
  updates_since_checkpoint_ = 0;
  return absl::OkStatus();
}

}  // namespace qstrr::reasoner
