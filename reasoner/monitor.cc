#include "reasoner/monitor.h"

#include <algorithm>
#include <limits>
#include <optional>
#include <tuple>

#include "absl/container/flat_hash_map.h"
#include "absl/container/flat_hash_set.h"
#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "geometry/relate.h"
#include "reasoner/algebra/rcc8_algebra.h"

namespace qstrr::reasoner {

using geometry::Pose;
using geometry::Rcc8;

namespace {
constexpr Instant kForever = std::numeric_limits<Instant>::max();
constexpr Instant kAlways = std::numeric_limits<Instant>::min();

using Scopes = std::vector<std::pair<Instant, std::string>>;

// The scope in force at t: the last entry from t or before (the first holds from always).
const std::string& ScopeIn(const Scopes& scopes, Instant t) {
  auto it = std::upper_bound(scopes.begin() + 1, scopes.end(), t,
                             [](Instant x, const auto& s) { return x < s.first; });
  return (it - 1)->second;
}
}  // namespace

struct Monitor::Entity {
  Entity(std::string id, std::string concept_name, geometry::Solid solid, Pose rest, Instant begin,
         std::string scope)
      : id(std::move(id)),
        concept_name(std::move(concept_name)),
        scopes{{kAlways, std::move(scope)}},
        solid(std::move(solid)),
        radius(geometry::Radius(this->solid.bounds())),
        rest(rest),
        motion(rest),
        begin(begin) {}

  std::string id;
  std::string concept_name;
  // Its building over time, (from, scope) in increasing instants, the first from always: only
  // entities of one scope are paired.
  Scopes scopes;
  const std::string& ScopeAt(Instant t) const { return ScopeIn(scopes, t); }
  const std::string& latest_scope() const { return scopes.back().second; }
  bool ChangesScopeAt(Instant t) const {
    return std::any_of(scopes.begin() + 1, scopes.end(),
                       [t](const auto& s) { return s.first == t; });
  }
  geometry::Solid solid;
  double radius = 0;
  Pose rest;
  geometry::Trajectory motion;  // stable address: children point to it
  Instant begin;                // it exists from then: no relation of it before
  Entity* parent = nullptr;
  std::vector<Entity*> children;
  Pose offset;
  std::uint64_t handle = 0;
  bool indexed = false;
  // The entities it has a pair with, and the latest frontier of those pairs.
  absl::flat_hash_set<std::string> partners;
  Instant followed_to = kAlways;
  bool trimmed = false;  // samples before its first were dropped (Trim)
};

struct Monitor::Pair {
  Instant frontier = kAlways;
  Rcc8 current = Rcc8::kDC;
  // Every state since the pair was first followed: (from when, relation), the first at that
  // instant; a correction takes the pair back along it.
  std::vector<std::pair<Instant, Rcc8>> log;
  PairHistory forward;   // subject = the smaller id
  PairHistory backward;  // subject = the larger id
};

Monitor::Monitor(const ontology::Ontology* ontology, MonitorOptions options)
    : ontology_(ontology), options_(options) {}

Monitor::~Monitor() = default;

absl::Status Monitor::AddEntity(const std::string& id, const std::string& concept_name,
                                geometry::Solid solid, Pose pose, Instant begin,
                                std::string scope) {
  if (entities_.contains(id)) {
    return absl::AlreadyExistsError(absl::StrCat("the monitor follows '", id, "' already"));
  }
  auto e = std::make_unique<Entity>(id, concept_name, std::move(solid), pose, begin,
                                    std::move(scope));
  e->handle = by_handle_.size();
  if (auto s = static_index_.Insert(e->handle, geometry::Transformed(e->solid.bounds(), pose));
      !s.ok()) {
    return s;
  }
  e->indexed = true;
  by_handle_.push_back(e.get());
  entities_.emplace(id, std::move(e));
  return absl::OkStatus();
}

bool Monitor::Contains(const std::string& id) const { return entities_.contains(id); }

std::optional<std::string> Monitor::ScopeOf(const std::string& id) const {
  auto it = entities_.find(id);
  if (it == entities_.end()) return std::nullopt;
  return it->second->latest_scope();
}

std::optional<std::string> Monitor::ScopeOf(const std::string& id, Instant t) const {
  auto it = entities_.find(id);
  if (it == entities_.end()) return std::nullopt;
  return it->second->ScopeAt(t);
}

std::optional<std::string> Monitor::PairScope(const std::string& a, const std::string& b,
                                              Instant t) const {
  auto x = entities_.find(a);
  auto y = entities_.find(b);
  if (x == entities_.end() || y == entities_.end()) return std::nullopt;
  if (x->second->ScopeAt(t) == y->second->ScopeAt(t)) return x->second->ScopeAt(t);
  if (t != kAlways && x->second->ScopeAt(t - 1) == y->second->ScopeAt(t - 1)) {
    return x->second->ScopeAt(t - 1);
  }
  return std::nullopt;
}

namespace {

// Whether `a` and `b` share a scope at some instant of [from, to].
template <typename E>
bool ShareScope(const E& a, const E& b, Instant from, Instant to) {
  if (a.scopes.size() == 1 && b.scopes.size() == 1) return a.latest_scope() == b.latest_scope();
  if (a.ScopeAt(from) == b.ScopeAt(from)) return true;
  for (const E* e : {&a, &b}) {
    for (std::size_t i = 1; i < e->scopes.size(); ++i) {
      const Instant t = e->scopes[i].first;
      if (t > from && t <= to && a.ScopeAt(t) == b.ScopeAt(t)) return true;
    }
  }
  return false;
}

// The instant of the first own sample of `motion` at or after t (kForever when none), and of
// the last at or before t (kAlways when none).
Instant FirstSampleFrom(const geometry::Trajectory& motion, Instant t) {
  const auto& samples = motion.samples();
  auto it = std::lower_bound(samples.begin(), samples.end(), t,
                             [](const auto& s, Instant x) { return s.first < x; });
  return it == samples.end() ? kForever : it->first;
}

Instant LastSampleUpTo(const geometry::Trajectory& motion, Instant t) {
  const auto& samples = motion.samples();
  auto it = std::upper_bound(samples.begin(), samples.end(), t,
                             [](Instant x, const auto& s) { return x < s.first; });
  return it == samples.begin() ? kAlways : (it - 1)->first;
}

}  // namespace

absl::StatusOr<MonitorUpdate> Monitor::SetScopes(
    const std::string& id, std::vector<std::pair<Instant, std::string>> scopes, bool follow) {
  auto it = entities_.find(id);
  if (it == entities_.end()) {
    return absl::NotFoundError(absl::StrCat("the monitor does not follow '", id, "'"));
  }
  if (scopes.empty()) {
    return absl::InvalidArgumentError(absl::StrCat("no scope for '", id, "'"));
  }
  // The first entry's instant does not count: it holds from always.
  for (std::size_t i = 2; i < scopes.size(); ++i) {
    if (scopes[i].first <= scopes[i - 1].first) {
      return absl::InvalidArgumentError(absl::StrCat("scopes[", i, "] of '", id, "' at ",
                                                     scopes[i].first, " ns is not after ",
                                                     scopes[i - 1].first, " ns"));
    }
  }
  scopes.front().first = kAlways;
  // Consecutive entries of one scope are one.
  Scopes merged;
  for (auto& s : scopes) {
    if (merged.empty() || merged.back().second != s.second) merged.push_back(std::move(s));
  }
  Entity& e = *it->second;
  // The first instant where the new scopes differ from the old: always, or an instant of a change.
  std::optional<Instant> differ;
  std::vector<Instant> instants = {kAlways};
  for (const auto& s : e.scopes) instants.push_back(s.first);
  for (const auto& s : merged) instants.push_back(s.first);
  std::sort(instants.begin(), instants.end());
  for (Instant t : instants) {
    if (e.ScopeAt(t) != ScopeIn(merged, t)) {
      differ = t;
      break;
    }
  }
  if (!differ) return MonitorUpdate{};
  // An entity at rest is related to those at rest when it arrives: again at the change, if it
  // had (and only then: one never seen is related to none of them).
  const bool arrived = e.indexed && std::any_of(e.partners.begin(), e.partners.end(),
                                                [this](const std::string& p) {
                                                  return entities_.at(p)->indexed;
                                                });
  e.scopes = std::move(merged);
  MonitorUpdate update;
  if (follow && *differ < e.followed_to) {
    // Followed past it: the pairs go back to just before the change (what was derived at the
    // change itself no longer holds either) and are followed again.
    const Instant since = *differ == kAlways ? kAlways : *differ - 1;
    auto refollowed = Refollow({{&e, since}}, {&e});
    if (!refollowed.ok()) return refollowed.status();
    update = *std::move(refollowed);
  }
  if (!follow || !arrived) return update;
  auto arrival = Arrive(id, *differ);
  if (!arrival.ok()) return arrival.status();
  for (auto& c : arrival->update.changes) update.changes.push_back(std::move(c));
  for (auto& ev : arrival->update.events) update.events.push_back(std::move(ev));
  std::stable_sort(update.events.begin(), update.events.end(),
                   [](const MonitorEvent& x, const MonitorEvent& y) { return x.time < y.time; });
  update.pairs_tracked += arrival->update.pairs_tracked;
  return update;
}

std::optional<Instant> Monitor::Newest(const std::string& id) const {
  auto it = entities_.find(id);
  if (it == entities_.end()) return std::nullopt;
  const Instant n = Newest(*it->second);
  if (n == kForever) return std::nullopt;
  return n;
}

absl::Status Monitor::UpdateSolid(const std::string& id, geometry::Solid solid) {
  auto it = entities_.find(id);
  if (it == entities_.end()) {
    return absl::NotFoundError(absl::StrCat("the monitor does not follow '", id, "'"));
  }
  Entity& e = *it->second;
  e.solid = std::move(solid);
  e.radius = geometry::Radius(e.solid.bounds());
  if (e.indexed) {
    return static_index_.Update(e.handle, geometry::Transformed(e.solid.bounds(), e.rest));
  }
  return absl::OkStatus();
}

absl::Status Monitor::Remove(const std::string& id) {
  auto it = entities_.find(id);
  if (it == entities_.end()) {
    return absl::NotFoundError(absl::StrCat("the monitor does not follow '", id, "'"));
  }
  Entity& e = *it->second;
  const Instant newest = Newest(e);
  for (Entity* c : e.children) {
    // Left where it is: at rest at its pose at the parent's newest instant.
    c->rest = c->motion.At(newest == kForever ? 0 : newest);
    c->parent = nullptr;
    c->motion = geometry::Trajectory(c->rest);  // in place: its children's pointer stays valid
    if (auto s = static_index_.Insert(c->handle, geometry::Transformed(c->solid.bounds(), c->rest));
        !s.ok()) {
      return s;
    }
    c->indexed = true;
    moving_.erase(c);
  }
  if (e.parent != nullptr) std::erase(e.parent->children, &e);
  if (e.indexed) {
    if (auto s = static_index_.Remove(e.handle); !s.ok()) return s;
  }
  by_handle_[e.handle] = nullptr;
  moving_.erase(&e);
  for (const std::string& other : e.partners) {
    entities_.at(other)->partners.erase(id);
    pairs_.erase(id < other ? std::make_pair(id, other) : std::make_pair(other, id));
  }
  entities_.erase(it);
  return absl::OkStatus();
}

absl::StatusOr<MonitorUpdate> Monitor::Attach(const std::string& child,
                                              const std::string& parent, Pose offset,
                                              geometry::Joint joint, Instant since, bool follow) {
  auto c = entities_.find(child);
  auto p = entities_.find(parent);
  if (c == entities_.end() || p == entities_.end()) {
    return absl::NotFoundError(
        absl::StrCat("the monitor does not follow '", c == entities_.end() ? child : parent, "'"));
  }
  Entity& ce = *c->second;
  if (ce.motion.sampled() || ce.parent != nullptr) {
    return absl::FailedPreconditionError(absl::StrCat(
        "'", child, "' ", ce.parent != nullptr ? "is attached already" : "has pose samples"));
  }
  for (const Entity* up = p->second.get(); up != nullptr; up = up->parent) {
    if (up == &ce) {
      return absl::FailedPreconditionError(absl::StrCat("attaching '", child, "' to '", parent,
                                                        "' would close a cycle of attachments"));
    }
  }
  auto motion =
      geometry::Trajectory::Attached(&p->second->motion, offset, std::move(joint), since, ce.rest);
  if (!motion.ok()) return motion.status();
  ce.parent = p->second.get();
  ce.offset = offset;
  ce.motion = *std::move(motion);  // in place: its children's pointer stays valid
  p->second->children.push_back(&ce);
  if (ce.indexed) {
    if (auto s = static_index_.Remove(ce.handle); !s.ok()) return s;
    ce.indexed = false;
    moving_.insert(&ce);
  }
  if (!follow) return MonitorUpdate{};
  // From `since` on the child (and what hangs on it) moves otherwise: its pairs go back there.
  absl::flat_hash_map<const Entity*, Instant> changed;
  std::vector<Entity*> order;
  for (Entity* m : Subtree(ce)) {
    changed[m] = since;
    order.push_back(m);
  }
  return Refollow(changed, order);
}

Instant Monitor::Newest(const Entity& e) const {
  if (e.parent != nullptr) {
    Instant n = Newest(*e.parent);
    const auto& values = e.motion.joint().values;
    if (e.motion.joint().kind != geometry::Joint::Kind::kFixed && !values.empty()) {
      n = std::min(n, values.back().first);
    }
    return n;
  }
  return e.motion.sampled() ? e.motion.samples().back().first : kForever;
}

Instant Monitor::Start(const Entity& e) const {
  if (e.parent != nullptr) return Start(*e.parent);
  return e.motion.sampled() ? e.motion.samples().front().first : kAlways;
}

absl::Status Monitor::CheckSamples(const std::string& id,
                                   const std::vector<std::pair<Instant, Pose>>& samples) const {
  auto it = entities_.find(id);
  if (it == entities_.end()) {
    return absl::NotFoundError(absl::StrCat("the monitor does not follow '", id, "'"));
  }
  const Entity& e = *it->second;
  if (e.parent != nullptr) {
    return absl::FailedPreconditionError(
        absl::StrCat("'", id, "' is attached to '", e.parent->id, "': it moves with it"));
  }
  const Instant newest = e.motion.sampled() ? e.motion.samples().back().first : kAlways;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Instant before = i == 0 ? newest : samples[i - 1].first;
    if (samples[i].first <= before) {
      return absl::InvalidArgumentError(absl::StrCat("samples[", i, "] of '", id, "' at ",
                                                     samples[i].first, " ns is not after ", before,
                                                     " ns"));
    }
  }
  return absl::OkStatus();
}

absl::StatusOr<MonitorUpdate> Monitor::AppendSamples(
    const std::string& id, const std::vector<std::pair<Instant, Pose>>& samples) {
  return Append({{id, samples}});
}

absl::StatusOr<MonitorUpdate> Monitor::Append(const PoseCorrections& batch) {
  absl::flat_hash_set<std::string> named;
  for (const auto& [id, samples] : batch) {
    if (!named.insert(id).second) {
      return absl::InvalidArgumentError(absl::StrCat("'", id, "' is named twice"));
    }
    if (auto s = CheckSamples(id, samples); !s.ok()) return s;
  }
  // An entity at rest whose pairs were followed past its first sample moved otherwise than the
  // monitor assumed: the samples correct the past.
  for (const auto& [id, samples] : batch) {
    const Entity& e = *entities_.at(id);
    if (!samples.empty() && !e.motion.sampled() && e.followed_to > samples.front().first) {
      return Correct(batch);
    }
  }
  std::vector<std::pair<Entity*, Instant>> moved;
  for (const auto& [id, samples] : batch) {
    if (samples.empty()) continue;
    Entity& e = *entities_.at(id);
    for (Entity* m : Subtree(e)) {
      // An entity that starts moving now has been followed up to its first sample.
      const Instant prev = Newest(*m);
      moved.push_back({m, prev == kForever ? samples.front().first : prev});
    }
  }
  for (const auto& [id, samples] : batch) {
    if (samples.empty()) continue;
    Entity& e = *entities_.at(id);
    if (auto s = e.motion.Append(samples); !s.ok()) return s;
    if (e.indexed) {
      if (auto s = static_index_.Remove(e.handle); !s.ok()) return s;
      e.indexed = false;
      moving_.insert(&e);
    }
  }
  return FollowMoved(moved, {});
}

absl::Status Monitor::CheckJointValues(const std::string& id,
                                       const std::vector<std::pair<Instant, double>>& values) const {
  auto it = entities_.find(id);
  if (it == entities_.end()) {
    return absl::NotFoundError(absl::StrCat("the monitor does not follow '", id, "'"));
  }
  const Entity& e = *it->second;
  if (e.parent == nullptr || e.motion.joint().kind == geometry::Joint::Kind::kFixed) {
    return absl::FailedPreconditionError(absl::StrCat("'", id, "' has no hinge or slider to move"));
  }
  const auto& own = e.motion.joint().values;
  const Instant newest = own.empty() ? kAlways : own.back().first;
  for (std::size_t i = 0; i < values.size(); ++i) {
    const Instant before = i == 0 ? newest : values[i - 1].first;
    if (values[i].first <= before) {
      return absl::InvalidArgumentError(absl::StrCat("values[", i, "] of '", id, "' at ",
                                                     values[i].first, " ns is not after ", before,
                                                     " ns"));
    }
  }
  return absl::OkStatus();
}

absl::StatusOr<MonitorUpdate> Monitor::AppendJointValues(
    const std::string& id, const std::vector<std::pair<Instant, double>>& values) {
  if (auto s = CheckJointValues(id, values); !s.ok()) return s;
  if (values.empty()) return MonitorUpdate{};
  Entity& e = *entities_.at(id);
  std::vector<std::pair<Entity*, Instant>> moved;
  for (Entity* m : Subtree(e)) {
    const Instant prev = Newest(*m);
    moved.push_back({m, prev == kForever ? values.front().first : prev});
  }
  if (auto s = e.motion.AppendJointValues(values); !s.ok()) return s;
  return FollowMoved(moved, {});
}

std::vector<Monitor::Entity*> Monitor::Subtree(Entity& root) {
  std::vector<Entity*> subtree = {&root};
  for (std::size_t i = 0; i < subtree.size(); ++i) {
    for (Entity* c : subtree[i]->children) subtree.push_back(c);
  }
  return subtree;
}

geometry::Aabb Monitor::Reach(const Entity& e, Instant from, Instant to) const {
  return geometry::Transformed(e.solid.bounds(), e.motion.At(from))
      .Inflated(e.motion.MaxDisplacement(from, to, e.radius));
}

absl::StatusOr<MonitorUpdate> Monitor::FollowMoved(
    const std::vector<std::pair<Entity*, Instant>>& moved, const Restarts& restarts) {
  MonitorUpdate update;
  absl::flat_hash_set<std::pair<Entity*, Entity*>> done;
  absl::flat_hash_map<Entity*, Instant> before;  // newest before this update
  for (const auto& [m, prev] : moved) before[m] = prev;
  auto previous = [&](Entity* e) {
    auto it = before.find(e);
    return it != before.end() ? it->second : Newest(*e);
  };
  // The moving entities by id: the same input gives the same output, in the same order.
  std::vector<Entity*> moving(moving_.begin(), moving_.end());
  std::sort(moving.begin(), moving.end(),
            [](const Entity* x, const Entity* y) { return x->id < y->id; });
  // Not every moving entity for every moved one (quadratic in the robots): a pair never
  // followed begins at or after `earliest` (the earliest newest instant before the update) and
  // ends by the newest instant of both, so its reach boxes lie within the boxes `swept` holds
  // for each unattached sampled entity, and when those are apart the pair is DC all along (the
  // test below) and is skipped here. Pairs followed before (partners), attached entities and
  // corrections (restarts) go on to the test as before.
  Instant earliest = kForever;
  for (const auto& [m, prev] : moved) earliest = std::min(earliest, prev);
  const bool prefilter = restarts.empty() && earliest != kAlways && earliest != kForever;
  absl::flat_hash_map<const Entity*, geometry::Aabb> swept;
  if (prefilter) {
    for (Entity* e : moving) {
      const Instant newest = Newest(*e);
      if (e->parent != nullptr || !e->motion.sampled() || newest == kForever) continue;
      if (newest <= earliest) {
        swept[e] = geometry::Aabb{};  // empty: no pair of it without a frontier moves on
        continue;
      }
      // A millimetre more for rounding: the boxes only pick the pairs to test.
      swept[e] = Reach(*e, earliest, newest).Inflated(options_.track.tolerance + 1e-3);
    }
  }
  // The swept boxes in an index whose handles are positions in `moving`: a moved entity's moving
  // candidates come from one query (and its partners, and those without a box), not from a
  // pass over every moving entity. Without the prefilter, or for a moved entity without a box,
  // every moving entity is a candidate.
  std::vector<std::size_t> unboxed;  // positions of moving entities without a swept box
  std::optional<geometry::SpatialIndex> swept_index;
  absl::flat_hash_map<absl::string_view, std::size_t> position_of;
  if (prefilter) {
    std::vector<std::pair<geometry::SpatialIndex::Handle, geometry::Aabb>> entries;
    for (std::size_t i = 0; i < moving.size(); ++i) {
      position_of[moving[i]->id] = i;
      auto it = swept.find(moving[i]);
      if (it == swept.end()) {
        unboxed.push_back(i);
      } else if (!it->second.Empty()) {
        entries.push_back({i, it->second});  // an empty box meets nothing
      }
    }
    auto built = geometry::SpatialIndex::Build(std::move(entries));
    if (built.ok()) swept_index = *std::move(built);  // else (a box not finite): every pair
  }
  auto moving_candidates = [&](Entity* m, std::vector<Entity*>* out) {
    auto box = swept.find(m);
    if (!swept_index || box == swept.end()) {
      for (Entity* other : moving) {
        if (other != m) out->push_back(other);
      }
      return;
    }
    std::vector<geometry::SpatialIndex::Handle> picked(unboxed.begin(), unboxed.end());
    swept_index->Query(box->second, &picked);
    if (m->partners.size() < moving.size()) {
      for (const std::string& id : m->partners) {
        if (auto p = position_of.find(id); p != position_of.end()) picked.push_back(p->second);
      }
    } else {
      for (std::size_t i = 0; i < moving.size(); ++i) {
        if (m->partners.contains(moving[i]->id)) picked.push_back(i);
      }
    }
    // In `moving`'s order (by id), as a pass over it would give them.
    std::sort(picked.begin(), picked.end());
    picked.erase(std::unique(picked.begin(), picked.end()), picked.end());
    for (auto i : picked) {
      if (moving[i] != m) out->push_back(moving[i]);
    }
  };
  // Motions are up to date: own samples were appended in place, and an attached motion reads
  // its parent's through a pointer.
  for (const auto& [m, prev] : moved) {
    const Instant to_m = Newest(*m);
    // Candidates: the moving entities it may meet, and the static entities within the motion's
    // reach since its previous newest sample (before that every pair with them was followed).
    std::vector<Entity*> candidates;
    moving_candidates(m, &candidates);
    if (to_m != kForever) {
      std::vector<geometry::SpatialIndex::Handle> near;
      static_index_.Query(Reach(*m, prev, to_m).Inflated(options_.track.tolerance), &near);
      for (auto h : near) candidates.push_back(by_handle_[h]);
    }
    for (Entity* other : candidates) {
      Entity* a = m->id < other->id ? m : other;
      Entity* b = a == m ? other : m;
      if (!done.insert({a, b}).second) continue;
      auto p = pairs_.find(std::make_pair(a->id, b->id));
      // A pair never followed was DC up to where both its entities had been followed; one
      // taken back to before it was first followed begins again where it began.
      Instant from = p != pairs_.end() ? p->second->frontier : std::min(previous(a), previous(b));
      if (p == pairs_.end()) {
        if (auto r = restarts.find(std::make_pair(a, b)); r != restarts.end()) {
          from = from == kAlways ? r->second : std::min(from, r->second);
        }
      }
      const Instant to = std::min(Newest(*a), Newest(*b));
      // Nothing is derived before both exist.
      from = std::max({from, a->begin, b->begin});
      if (to == kForever || from == kAlways || from >= to) continue;
      // Of another building all along: never paired.
      if (p == pairs_.end() && !ShareScope(*a, *b, from, to)) continue;
      // Apart at the start and too far for the motion of either to close the gap: DC all along.
      if (p == pairs_.end() || p->second->current == Rcc8::kDC) {
        if (!Reach(*a, from, to)
                 .Inflated(options_.track.tolerance)
                 .Intersects(Reach(*b, from, to))) {
          if (p != pairs_.end()) {
            p->second->frontier = to;
            a->followed_to = std::max(a->followed_to, to);
            b->followed_to = std::max(b->followed_to, to);
          }
          continue;
        }
      }
      if (auto s = Follow(*a, *b, from, to, &update); !s.ok()) return s;
    }
  }
  std::stable_sort(update.events.begin(), update.events.end(),
                   [](const MonitorEvent& x, const MonitorEvent& y) { return x.time < y.time; });
  return update;
}

absl::Status Monitor::Follow(Entity& a, Entity& b, Instant from, Instant to,
                             MonitorUpdate* update) {
  if (a.scopes.size() == 1 && b.scopes.size() == 1) {
    return FollowTogether(a, b, from, to, /*entered_at=*/std::nullopt, update);
  }
  // Stretches between the scope changes of either, each followed together or apart.
  std::vector<Instant> cuts;
  for (const Entity* e : {&a, &b}) {
    for (std::size_t i = 1; i < e->scopes.size(); ++i) {
      const Instant t = e->scopes[i].first;
      if (t > from && t <= to) cuts.push_back(t);
    }
  }
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
  Instant begin = from;
  for (std::size_t i = 0; i <= cuts.size(); ++i) {
    const Instant end = i < cuts.size() ? cuts[i] : to;
    if (a.ScopeAt(begin) != b.ScopeAt(begin)) {
      Part(a, b, begin, update);
    } else {
      // Neither motion is interpolated across its change: the stretch begins at the first
      // sample at or after the change of one that entered, and ends at the last sample at or
      // before the change of one that leaves (it holds its pose there until the change).
      // Entered at a change, or at `from` when one changed then (a pair followed from a
      // change onwards, as a late change takes it back there).
      const bool entered =
          i > 0 || (begin != kAlways && (a.ChangesScopeAt(begin) || b.ChangesScopeAt(begin)) &&
                    a.ScopeAt(begin - 1) != b.ScopeAt(begin - 1));
      Instant first = begin, last = end;
      for (const Entity* e : {&a, &b}) {
        if (!e->motion.sampled()) continue;
        if (entered && e->ChangesScopeAt(begin)) first = std::max(first, FirstSampleFrom(e->motion, begin));
        if (i < cuts.size() && e->ChangesScopeAt(end)) last = std::min(last, LastSampleUpTo(e->motion, end));
      }
      if (first <= last) {
        // Entered: the state found at `first` holds from the change on.
        auto s = FollowTogether(a, b, first, last,
                                entered ? std::optional<Instant>(begin) : std::nullopt, update);
        if (!s.ok()) return s;
      }
    }
    begin = end;
  }
  if (auto it = pairs_.find(std::make_pair(a.id, b.id)); it != pairs_.end()) {
    it->second->frontier = to;
    a.followed_to = std::max(a.followed_to, to);
    b.followed_to = std::max(b.followed_to, to);
  }
  return absl::OkStatus();
}

void Monitor::Part(const Entity& a, const Entity& b, Instant t, MonitorUpdate* update) {
  auto it = pairs_.find(std::make_pair(a.id, b.id));
  if (it == pairs_.end() || it->second->current == Rcc8::kDC) return;
  std::vector<Transition> transitions;
  RecordChange(it->second->current, Rcc8::kDC, t, &transitions);
  Apply(a, b, transitions, *it->second, update);
  ++update->pairs_tracked;
}

absl::Status Monitor::FollowTogether(Entity& a, Entity& b, Instant from, Instant to,
                                     std::optional<Instant> entered_at, MonitorUpdate* update) {
  auto track = TrackRelation(a.solid, a.motion, b.solid, b.motion, from, to, options_.track);
  if (!track.ok()) {
    return absl::Status(track.status().code(), absl::StrCat("relating '", a.id, "' to '", b.id,
                                                            "': ", track.status().message()));
  }
  ++update->pairs_tracked;
  auto [it, added] = pairs_.try_emplace(std::make_pair(a.id, b.id));
  if (added) {
    a.partners.insert(b.id);
    b.partners.insert(a.id);
    it->second = std::make_unique<Pair>();
    // A pair followed from its beginning starts in the state found there; one whose entities
    // came to share a scope starts apart, at the change.
    const Rcc8 start = entered_at ? Rcc8::kDC : track->initial;
    const Instant since = entered_at ? *entered_at : from;
    it->second->current = start;
    it->second->forward = PairHistory(start);
    it->second->backward = PairHistory(geometry::Converse(start));
    it->second->log.push_back({since, start});
    if (start != Rcc8::kDC) update->changes.push_back({a.id, b.id, since, start});
  }
  Pair& pair = *it->second;
  if (track->initial != pair.current) {
    std::vector<Transition> jump;
    if (entered_at) {
      // One came in at the change: through the states skipped, then.
      RecordChange(pair.current, track->initial, *entered_at, &jump);
    } else {
      // The pair's state at the frontier is what it was; a different start means the motion
      // before the frontier changed (a correction): begin again from here.
      jump.push_back(Transition{from, pair.current, track->initial});
    }
    track->transitions.insert(track->transitions.begin(), jump.begin(), jump.end());
  }
  Apply(a, b, track->transitions, pair, update);
  if (track->transitions.empty()) pair.current = track->initial;
  pair.frontier = to;
  a.followed_to = std::max(a.followed_to, to);
  b.followed_to = std::max(b.followed_to, to);
  return absl::OkStatus();
}

void Monitor::Apply(const Entity& a, const Entity& b, const std::vector<Transition>& transitions,
                    Pair& pair, MonitorUpdate* update) {
  std::vector<Transition> converse;
  for (const Transition& t : transitions) {
    update->changes.push_back({a.id, b.id, t.time, t.to});
    pair.log.push_back({t.time, t.to});
    converse.push_back({t.time, geometry::Converse(t.from), geometry::Converse(t.to)});
  }
  // One pattern list at a time: the cache may move its entries when it grows.
  for (const DerivedEvent& e :
       pair.forward.Advance(transitions, Patterns(a.concept_name, b.concept_name))) {
    update->events.push_back({e.type, a.id, b.id, e.time});
  }
  for (const DerivedEvent& e :
       pair.backward.Advance(converse, Patterns(b.concept_name, a.concept_name))) {
    update->events.push_back({e.type, b.id, a.id, e.time});
  }
  if (!transitions.empty()) pair.current = transitions.back().to;
}

bool Monitor::RewindPair(Pair& pair, const Entity& a, const Entity& b, Instant t) {
  auto kept = std::upper_bound(pair.log.begin(), pair.log.end(), t,
                               [](Instant x, const auto& entry) { return x < entry.first; });
  pair.log.erase(kept, pair.log.end());
  if (pair.log.empty()) return false;
  ResetHistories(pair, a, b);
  pair.current = pair.log.back().second;
  pair.frontier = t;
  return true;
}

std::size_t Monitor::LongestPattern(const Entity& a, const Entity& b) {
  std::size_t longest = 1;
  for (const EventPattern& p : Patterns(a.concept_name, b.concept_name)) {
    longest = std::max(longest, p.sequence.size());
  }
  for (const EventPattern& p : Patterns(b.concept_name, a.concept_name)) {
    longest = std::max(longest, p.sequence.size());
  }
  return longest;
}

void Monitor::ResetHistories(Pair& pair, const Entity& a, const Entity& b) {
  const std::size_t longest = LongestPattern(a, b);
  std::vector<Rcc8> forward;
  std::vector<Rcc8> backward;
  const std::size_t first = pair.log.size() > longest ? pair.log.size() - longest : 0;
  for (std::size_t i = first; i < pair.log.size(); ++i) {
    forward.push_back(pair.log[i].second);
    backward.push_back(geometry::Converse(pair.log[i].second));
  }
  pair.forward = PairHistory(std::move(forward));
  pair.backward = PairHistory(std::move(backward));
}

MonitorCheckpoint Monitor::Checkpoint() const {
  MonitorCheckpoint c;
  c.horizon = horizon_;
  for (const auto& [id, e] : entities_) {
    // One as it was added (no samples, no joint values, in no pair followed) is left out:
    // Restore and the loader take an entity the checkpoint does not name for one. A building's
    // walls and rooms mostly are, and the checkpoint grows with what moved, not with them.
    if (!e->motion.sampled() && e->motion.joint().values.empty() && e->followed_to == kAlways) {
      continue;
    }
    MonitorCheckpoint::EntityState s;
    s.id = id;
    s.sampled = e->motion.sampled();
    if (s.sampled) s.newest_sample = e->motion.samples().back().first;
    const auto& values = e->motion.joint().values;
    s.has_joint_values = e->parent != nullptr && !values.empty();
    if (s.has_joint_values) s.newest_joint_value = values.back().first;
    s.followed_to = e->followed_to;
    c.entities.push_back(std::move(s));
  }
  for (const auto& [key, p] : pairs_) {
    c.pairs.push_back({key.first, key.second, p->frontier, p->current, p->log});
  }
  // By id: the same state encodes to the same bytes.
  std::sort(c.entities.begin(), c.entities.end(),
            [](const auto& x, const auto& y) { return x.id < y.id; });
  std::sort(c.pairs.begin(), c.pairs.end(), [](const auto& x, const auto& y) {
    return std::tie(x.a, x.b) < std::tie(y.a, y.b);
  });
  return c;
}

absl::Status Monitor::LoadMotion(const std::string& id,
                                 std::vector<std::pair<Instant, Pose>> samples) {
  auto it = entities_.find(id);
  if (it == entities_.end()) {
    return absl::NotFoundError(absl::StrCat("the monitor does not follow '", id, "'"));
  }
  Entity& e = *it->second;
  if (e.parent != nullptr || e.motion.sampled()) {
    return absl::FailedPreconditionError(
        absl::StrCat("'", id, "' ", e.parent != nullptr ? "is attached" : "has samples already"));
  }
  if (samples.empty()) return absl::OkStatus();
  if (auto s = e.motion.Append(samples); !s.ok()) return s;
  if (e.indexed) {
    if (auto s = static_index_.Remove(e.handle); !s.ok()) return s;
    e.indexed = false;
    moving_.insert(&e);
  }
  return absl::OkStatus();
}

void Monitor::Restore(const MonitorCheckpoint& c) {
  horizon_ = c.horizon;
  for (const auto& s : c.entities) {
    auto it = entities_.find(s.id);
    if (it == entities_.end()) continue;
    it->second->followed_to = s.followed_to;
    // Its motion begins at the horizon: whether samples came before is not known here.
    if (horizon_ != kAlways && it->second->motion.sampled()) it->second->trimmed = true;
  }
  for (const auto& s : c.pairs) {
    auto a = entities_.find(s.a);
    auto b = entities_.find(s.b);
    if (a == entities_.end() || b == entities_.end() || s.log.empty()) continue;
    auto pair = std::make_unique<Pair>();
    pair->frontier = s.frontier;
    pair->current = s.current;
    pair->log = s.log;
    ResetHistories(*pair, *a->second, *b->second);
    a->second->partners.insert(s.b);
    b->second->partners.insert(s.a);
    pairs_[std::make_pair(s.a, s.b)] = std::move(pair);
  }
}

void Monitor::Trim(Instant keep_from) {
  if (keep_from <= horizon_) return;
  horizon_ = keep_from;
  for (auto& [id, e] : entities_) {
    if (e->motion.sampled() && e->motion.TrimBefore(keep_from)) e->trimmed = true;
  }
  for (auto& [key, p] : pairs_) {
    auto& log = p->log;
    // The entry in force at keep_from, and the pattern's length of entries before it.
    auto in_force = std::upper_bound(log.begin(), log.end(), keep_from,
                                     [](Instant x, const auto& entry) { return x < entry.first; });
    if (in_force == log.begin()) continue;
    --in_force;
    const std::size_t longest =
        LongestPattern(*entities_.at(key.first), *entities_.at(key.second));
    const auto drop = (in_force - log.begin()) - static_cast<std::ptrdiff_t>(longest);
    if (drop > 0) log.erase(log.begin(), log.begin() + drop);
  }
}

Monitor::Footprint Monitor::Size() const {
  Footprint f;
  f.entities = entities_.size();
  f.pairs = pairs_.size();
  for (const auto& [id, e] : entities_) {
    if (e->motion.sampled()) f.samples += e->motion.samples().size();
  }
  for (const auto& [key, p] : pairs_) f.log_entries += p->log.size();
  return f;
}

Instant Monitor::OldestNewest() const {
  Instant oldest = kForever;
  for (const Entity* e : moving_) {
    if (e->motion.sampled()) oldest = std::min(oldest, e->motion.samples().back().first);
  }
  return oldest;
}

bool Monitor::NeedsHistory(const PoseCorrections& batch, bool correction) const {
  if (horizon_ == kAlways) return false;  // nothing was dropped
  for (const auto& [id, samples] : batch) {
    if (samples.empty()) continue;
    auto it = entities_.find(id);
    if (it == entities_.end()) continue;
    const Entity& e = *it->second;
    const Instant first = samples.front().first;
    if (!e.motion.sampled()) {
      // At rest: samples reaching back before its pairs' frontiers correct from the first.
      if (e.followed_to > first && first < horizon_) return true;
      continue;
    }
    if (!correction) continue;
    // Followed again from its newest sample kept before the first corrected one.
    const auto& kept = e.motion.samples();
    if (first <= kept.front().first) return e.trimmed;
    auto before = std::lower_bound(kept.begin(), kept.end(), first,
                                   [](const auto& s, Instant x) { return s.first < x; });
    if ((before - 1)->first < horizon_) return true;
  }
  return false;
}

absl::StatusOr<MonitorUpdate> Monitor::Correct(const PoseCorrections& corrections) {
  // Checked first, applied after: nothing changes on error.
  if (auto s = CheckCorrections(corrections); !s.ok()) return s;
  return CorrectChecked(corrections);
}

absl::Status Monitor::CheckCorrections(const PoseCorrections& corrections) const {
  absl::flat_hash_set<const Entity*> named;
  for (const auto& [id, samples] : corrections) {
    auto it = entities_.find(id);
    if (it == entities_.end()) {
      return absl::NotFoundError(absl::StrCat("the monitor does not follow '", id, "'"));
    }
    const Entity& e = *it->second;
    if (!named.insert(&e).second) {
      return absl::InvalidArgumentError(absl::StrCat("'", id, "' is corrected twice"));
    }
    if (e.parent != nullptr) {
      return absl::FailedPreconditionError(
          absl::StrCat("'", id, "' is attached to '", e.parent->id, "': it moves with it"));
    }
    for (std::size_t i = 1; i < samples.size(); ++i) {
      if (samples[i].first <= samples[i - 1].first) {
        return absl::InvalidArgumentError(absl::StrCat("samples[", i, "] of '", id, "' at ",
                                                       samples[i].first, " ns is not after ",
                                                       samples[i - 1].first, " ns"));
      }
    }
  }
  return absl::OkStatus();
}

// The new motions, and since when each entity's motion changed (its descendants' too): from its
// newest unchanged sample before the first corrected one (always, when none is before).
absl::StatusOr<MonitorUpdate> Monitor::CorrectChecked(const PoseCorrections& corrections) {
  absl::flat_hash_map<const Entity*, Instant> changed;
  std::vector<Entity*> order;  // parent first
  for (const auto& [id, samples] : corrections) {
    if (samples.empty()) continue;
    Entity& e = *entities_.at(id);
    Instant since = kAlways;
    if (e.motion.sampled()) {
      const auto& old = e.motion.samples();
      auto before = std::lower_bound(old.begin(), old.end(), samples.front().first,
                                     [](const auto& s, Instant x) { return s.first < x; });
      if (before != old.begin()) since = (before - 1)->first;
    }
    if (auto s = e.motion.Splice(samples); !s.ok()) return s;  // checked above: cannot fail
    if (e.indexed) {
      if (auto s = static_index_.Remove(e.handle); !s.ok()) return s;
      e.indexed = false;
      moving_.insert(&e);
    }
    for (Entity* m : Subtree(e)) {
      auto [it, added] = changed.try_emplace(m, since);
      if (added) {
        order.push_back(m);
      } else {
        it->second = std::min(it->second, since);
      }
    }
  }
  return Refollow(changed, order);
}

absl::StatusOr<MonitorUpdate> Monitor::Refollow(
    const absl::flat_hash_map<const Entity*, Instant>& changed, const std::vector<Entity*>& order) {
  std::vector<Rewind> rewound;
  Restarts restarts;
  absl::flat_hash_set<std::pair<std::string, std::string>> seen;
  for (Entity* m : order) {
    for (const std::string& other : std::vector<std::string>(m->partners.begin(),
                                                             m->partners.end())) {
      auto key = m->id < other ? std::make_pair(m->id, other) : std::make_pair(other, m->id);
      if (!seen.insert(key).second) continue;
      Entity& a = *entities_.at(key.first);
      Entity& b = *entities_.at(key.second);
      Instant t = kForever;
      if (auto c = changed.find(&a); c != changed.end()) t = std::min(t, c->second);
      if (auto c = changed.find(&b); c != changed.end()) t = std::min(t, c->second);
      auto it = pairs_.find(key);
      if (it == pairs_.end() || it->second->frontier <= t) continue;
      rewound.push_back({a.id, b.id, t});
      const Instant began = it->second->log.front().first;
      if (!RewindPair(*it->second, a, b, t)) {
        // Taken back to before it was first followed: it begins again where it began.
        restarts[std::make_pair(&a, &b)] = began;
        pairs_.erase(it);
        a.partners.erase(b.id);
        b.partners.erase(a.id);
      }
    }
  }
  std::sort(rewound.begin(), rewound.end(), [](const Rewind& x, const Rewind& y) {
    return std::tie(x.subject, x.object) < std::tie(y.subject, y.object);
  });
  std::vector<std::pair<Entity*, Instant>> moved;
  for (Entity* m : order) {
    const Instant since = changed.at(m);
    moved.push_back({m, since == kAlways ? Start(*m) : since});
  }
  auto update = FollowMoved(moved, restarts);
  if (!update.ok()) return update.status();
  update->rewound = std::move(rewound);
  update->went_back = true;
  return update;
}

absl::StatusOr<MonitorUpdate> Monitor::ExistedFrom(const std::string& id, Instant begin) {
  auto it = entities_.find(id);
  if (it == entities_.end()) {
    return absl::NotFoundError(absl::StrCat("the monitor does not follow '", id, "'"));
  }
  Entity& e = *it->second;
  if (begin > e.begin) {
    return absl::FailedPreconditionError(absl::StrCat(
        "'", id, "' exists from ", e.begin, " ns: its existence is only moved back"));
  }
  if (begin == e.begin) return MonitorUpdate{};
  e.begin = begin;
  absl::flat_hash_map<const Entity*, Instant> changed;
  std::vector<Entity*> order;
  for (Entity* m : Subtree(e)) {
    changed[m] = begin;
    order.push_back(m);
  }
  return Refollow(changed, order);
}

absl::StatusOr<Monitor::Arrival> Monitor::Arrive(const std::string& id, Instant t) {
  auto it = entities_.find(id);
  if (it == entities_.end()) {
    return absl::NotFoundError(absl::StrCat("the monitor does not follow '", id, "'"));
  }
  Entity& e = *it->second;
  if (!e.indexed) {
    return absl::FailedPreconditionError(absl::StrCat("'", id, "' moves: it does not arrive"));
  }
  const geometry::Aabb box =
      geometry::Transformed(e.solid.bounds(), e.rest).Inflated(options_.track.tolerance);
  std::vector<geometry::SpatialIndex::Handle> near;
  static_index_.Query(box, &near);
  // Static entities only: its pairs with moving ones are followed as they move, as any static
  // entity's.
  absl::flat_hash_set<Entity*> others;
  for (auto h : near) others.insert(by_handle_[h]);
  for (const std::string& p : e.partners) {
    Entity* other = entities_.at(p).get();
    if (other->indexed) others.insert(other);
  }
  others.erase(&e);
  // Of another building at t: near at the same coordinates, or a partner it parted from.
  absl::erase_if(others, [&e, t](const Entity* o) {
    return o->ScopeAt(t) != e.ScopeAt(t) && !e.partners.contains(o->id);
  });
  // Nothing is related to what does not exist yet.
  absl::erase_if(others, [t, &e](const Entity* o) { return o->begin > t || e.begin > t; });
  std::vector<Entity*> sorted(others.begin(), others.end());
  std::sort(sorted.begin(), sorted.end(),
            [](const Entity* x, const Entity* y) { return x->id < y->id; });
  Arrival out;
  for (Entity* other : sorted) {
    Entity& a = e.id < other->id ? e : *other;
    Entity& b = &a == &e ? *other : e;
    absl::StatusOr<Rcc8> r = Rcc8::kDC;  // apart in two buildings
    if (a.ScopeAt(t) == b.ScopeAt(t)) {
      r = geometry::Relate(a.solid, a.motion.At(t), b.solid, b.motion.At(t),
                           {.tolerance = options_.track.tolerance});
    }
    if (!r.ok()) {
      return absl::Status(r.status().code(), absl::StrCat("relating '", a.id, "' to '", b.id,
                                                          "': ", r.status().message()));
    }
    const Rcc8 of_e = &a == &e ? *r : geometry::Converse(*r);
    if (of_e != Rcc8::kDC) out.relations.push_back({other->id, of_e});
    const auto key = std::make_pair(a.id, b.id);
    auto p = pairs_.find(key);
    if (p == pairs_.end()) {
      if (*r == Rcc8::kDC) continue;  // nothing between them, as before
      auto pair = std::make_unique<Pair>();
      pair->frontier = t;
      pair->log.push_back({t, Rcc8::kDC});
      pair->forward = PairHistory(Rcc8::kDC);
      pair->backward = PairHistory(Rcc8::kDC);
      p = pairs_.emplace(key, std::move(pair)).first;
      a.partners.insert(b.id);
      b.partners.insert(a.id);
    }
    Pair& pair = *p->second;
    pair.frontier = std::max(pair.frontier, t);
    if (pair.current == *r) continue;
    std::vector<Transition> transitions;
    RecordChange(pair.current, *r, t, &transitions);
    Apply(a, b, transitions, pair, &out.update);
    ++out.update.pairs_tracked;
  }
  return out;
}

absl::StatusOr<std::vector<std::string>> Monitor::Overlapping(
    const geometry::Solid& solid, const std::string& concept_name,
    const std::string& scope) const {
  std::vector<geometry::SpatialIndex::Handle> near;
  static_index_.Query(solid.bounds(), &near);
  std::vector<std::string> out;
  for (auto h : near) {
    const Entity* other = by_handle_[h];
    if (other == nullptr || other->concept_name != concept_name) continue;
    if (other->latest_scope() != scope) continue;  // another building's, at the same coordinates
    auto r = geometry::Relate(solid, Pose::Identity(), other->solid, other->rest,
                              {.tolerance = options_.track.tolerance});
    if (!r.ok()) return r.status();
    if (*r != Rcc8::kDC && *r != Rcc8::kEC) out.push_back(other->id);
  }
  std::sort(out.begin(), out.end());
  return out;
}

const std::vector<EventPattern>& Monitor::Patterns(const std::string& subject,
                                                   const std::string& object) {
  if (patterns_version_ != ontology_->version() ||
      patterns_events_ != ontology_->event_types().size()) {
    patterns_.clear();  // the ontology was extended
    patterns_version_ = ontology_->version();
    patterns_events_ = ontology_->event_types().size();
  }
  auto [it, added] = patterns_.try_emplace(std::make_pair(subject, object));
  if (added) it->second = EventPatterns(*ontology_, subject, object);
  return it->second;
}

std::optional<std::pair<Rcc8, Instant>> Monitor::Current(const std::string& a,
                                                         const std::string& b) const {
  const bool ordered = a < b;
  auto it = pairs_.find(ordered ? std::make_pair(a, b) : std::make_pair(b, a));
  if (it == pairs_.end()) return std::nullopt;
  const Rcc8 r = it->second->current;
  return std::make_pair(ordered ? r : geometry::Converse(r), it->second->frontier);
}

}  // namespace qstrr::reasoner
