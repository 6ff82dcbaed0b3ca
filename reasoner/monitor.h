// The temporal monitor (../shared/DESIGN.md, "Over time"): it follows entities as they move and
// derives, for every pair, the RCC-8 relation over time (as changes: "from t on, a is R to b")
// and the events of the ontology's event types (onEnter at the instant the subject begins to
// overlap the object). Entities are static (placed as given) until their first pose sample;
// attached ones move with their parent through a joint (geometry/motion.h). A pair is followed
// up to its frontier, the earlier of its two entities' newest samples (a static entity's is
// +infinity): past it one of them has no motion yet. In memory; the knowledge base persists
// what it derives.
//
// Thread safety: not thread-safe.
#ifndef QSTRR_REASONER_MONITOR_H_
#define QSTRR_REASONER_MONITOR_H_

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/container/flat_hash_set.h"
#include "absl/status/statusor.h"
#include "geometry/motion.h"
#include "geometry/solid.h"
#include "geometry/spatial_index.h"
#include "ontology/ontology.h"
#include "reasoner/events.h"
#include "reasoner/monitor_checkpoint.h"
#include "reasoner/transitions.h"

namespace qstrr::reasoner {

// From `time` on, the relation of `subject` to `object` is `relation` (subject < object).
struct RelationChange {
  std::string subject;
  std::string object;
  Instant time;
  geometry::Rcc8 relation;
};

struct MonitorEvent {
  std::string type;
  std::string subject;
  std::string object;
  Instant time;
};

// A pair (subject < object) whose relation changes and events after `after` no longer hold: a
// correction changed the motion of one of them after that instant, and the update's changes and
// events of the pair replace them.
struct Rewind {
  std::string subject;
  std::string object;
  Instant after;
};

struct MonitorUpdate {
  std::vector<RelationChange> changes;  // in time order per pair
  std::vector<MonitorEvent> events;     // in time order
  std::vector<Rewind> rewound;          // by subject, then object (Correct only)
  int pairs_tracked = 0;                // pairs whose frontier moved
  // Pairs were taken back and followed again (a correction, an attachment in the past): what
  // the monitor held before no longer holds.
  bool went_back = false;
};

// Corrections of the past: per entity, samples in increasing instants.
using PoseCorrections =
    std::vector<std::pair<std::string, std::vector<std::pair<Instant, geometry::Pose>>>>;

struct MonitorOptions {
  TrackOptions track;
};

class Monitor {
 public:
  // `ontology` is borrowed (its event types are read on each update) and must outlive the
  // monitor.
  Monitor(const ontology::Ontology* ontology, MonitorOptions options);
  ~Monitor();

  // Adds an entity with its solid, static at `pose` until samples come, existing from `begin`
  // (no relation of it is derived before), in `scope` (its building: entities of different
  // scopes are never paired). ALREADY_EXISTS for a known id. Its relations to the others start
  // at the first update that involves it.
  absl::Status AddEntity(const std::string& id, const std::string& concept_name,
                         geometry::Solid solid, geometry::Pose pose = geometry::Pose::Identity(),
                         Instant begin = std::numeric_limits<Instant>::min(),
                         std::string scope = {});
  // The entity existed from `begin` after all, before what the monitor was told (its
  // valid_from was corrected): its pairs are followed again from there (`rewound` names those
  // whose facts after it the update's replace). NOT_FOUND for an unknown id;
  // FAILED_PRECONDITION for a begin after the one known (existence is only moved back).
  absl::StatusOr<MonitorUpdate> ExistedFrom(const std::string& id, Instant begin);
  bool Contains(const std::string& id) const;
  // The scope (building) of a followed entity: its latest, or the one it is in at instant t;
  // nullopt for an unknown id.
  std::optional<std::string> ScopeOf(const std::string& id) const;
  std::optional<std::string> ScopeOf(const std::string& id, Instant t) const;
  // The scope in which `a` and `b` are related at t: the one they share then, else the one they
  // shared just before (the pair parted at t: one of them changed building then); nullopt for an
  // unknown id or a pair apart at both.
  std::optional<std::string> PairScope(const std::string& a, const std::string& b,
                                       Instant t) const;

  // The entity's scopes over time (an entity that moves from one building to another at a valid
  // time): (from, scope) in increasing instants, the first holding from -infinity whatever its
  // instant. Its pairs are followed only while both entities share a scope: at an instant where
  // it leaves the other's, the pair goes to DC through the states skipped (onLeave, ...); where
  // it enters, the pair goes from DC to what it is through the states skipped (onEnter, ...).
  // Its motion is not interpolated across a change: in the scope it leaves it stays at its last
  // pose at or before the change, in the one it enters it is at its first pose at or after it
  // (poses are in their building's frame). With `follow`, pairs followed past the first instant
  // where the scopes differ from those before go back there and are followed again
  // (`rewound`), and an entity at rest arrives (Arrive) there; without, nothing is followed
  // (loading). NOT_FOUND for an unknown id; INVALID_ARGUMENT for no scopes or instants that do
  // not increase; nothing changes on error.
  absl::StatusOr<MonitorUpdate> SetScopes(const std::string& id,
                                          std::vector<std::pair<Instant, std::string>> scopes,
                                          bool follow = true);
  // The newest instant of its motion (its own samples, or its parent's); nullopt for an
  // unknown id or an entity at rest.
  std::optional<Instant> Newest(const std::string& id) const;

  // Replaces the solid of a followed entity (its shape was updated); its pairs go on from their
  // frontiers with the new shape. NOT_FOUND for an unknown id.
  absl::Status UpdateSolid(const std::string& id, geometry::Solid solid);

  // Stops following an entity (it was deleted): its pairs are dropped, and entities attached to
  // it stay where they are at their newest instant, at rest. NOT_FOUND for an unknown id.
  absl::Status Remove(const std::string& id);

  // Attaches `child` to `parent` at `offset` through `joint` from instant `since` on (before
  // it, the child stays at rest where it is): it moves with its parent and has no samples of
  // its own. With `follow`, the child's pairs followed past `since` go back there and are
  // followed again (`rewound` names them); without, they go on from their frontiers (loading,
  // or a child the monitor has just been given). NOT_FOUND for an unknown id;
  // FAILED_PRECONDITION when the child has samples, is attached already, or the attachment
  // would close a cycle; INVALID_ARGUMENT for a bad joint.
  absl::StatusOr<MonitorUpdate> Attach(const std::string& child, const std::string& parent,
                                       geometry::Pose offset, geometry::Joint joint,
                                       Instant since = std::numeric_limits<Instant>::min(),
                                       bool follow = false);

  // Appends pose samples of `id` (increasing instants, after its newest) and follows every pair
  // whose frontier moves: that entity's (and its attached descendants') pairs with every other
  // entity that comes near. NOT_FOUND, INVALID_ARGUMENT (instants), FAILED_PRECONDITION (an
  // attached entity); nothing changes on error.
  absl::StatusOr<MonitorUpdate> AppendSamples(
      const std::string& id, const std::vector<std::pair<Instant, geometry::Pose>>& samples);
  // AppendSamples of several entities at once: every motion is updated before any pair is
  // followed, so the order of the entities does not matter. Samples of an entity at rest that
  // reach back before where its pairs were followed correct the past (as Correct).
  absl::StatusOr<MonitorUpdate> Append(const PoseCorrections& batch);
  // The checks of AppendSamples alone: OK when it would take the samples.
  absl::Status CheckSamples(const std::string& id,
                            const std::vector<std::pair<Instant, geometry::Pose>>& samples) const;

  // Corrects the past: each entity's samples replace its samples at the same instants and are
  // inserted among the others. The pairs of a corrected entity (and of its attached
  // descendants) are followed again from its newest unchanged sample before its first corrected
  // one (from its first sample when none is before); `rewound` names the pairs whose changes and
  // events after that instant the update's replace. NOT_FOUND for an unknown id,
  // INVALID_ARGUMENT (instants, an entity named twice), FAILED_PRECONDITION (an attached
  // entity); nothing changes on error.
  absl::StatusOr<MonitorUpdate> Correct(const PoseCorrections& corrections);
  // The checks of Correct alone.
  absl::Status CheckCorrections(const PoseCorrections& corrections) const;

  // Appends joint values (angle or distance, increasing instants after the newest) of an
  // attached entity with a hinge or a slider, and follows its pairs as AppendSamples does.
  // NOT_FOUND, INVALID_ARGUMENT, FAILED_PRECONDITION (not attached, or a fixed joint).
  absl::StatusOr<MonitorUpdate> AppendJointValues(
      const std::string& id, const std::vector<std::pair<Instant, double>>& values);
  // The checks of AppendJointValues alone.
  absl::Status CheckJointValues(const std::string& id,
                                const std::vector<std::pair<Instant, double>>& values) const;

  // An entity at rest that is seen (first, or again with its new solid) at instant t: its
  // relations to the entities at rest there (those its box meets, and those it was related to)
  // go from what they were (DC for a new pair) to what they are, through the states skipped,
  // at t; the events follow. (Its pairs with moving entities are followed as they move.) `relations` lists
  // every relation of it that is not DC. NOT_FOUND for an unknown id; FAILED_PRECONDITION for
  // one that moves.
  struct Arrival {
    MonitorUpdate update;
    std::vector<std::pair<std::string, geometry::Rcc8>> relations;  // of it to each, by id
  };
  absl::StatusOr<Arrival> Arrive(const std::string& id, Instant t);

  // The entities at rest of the concept `concept_name` in `scope` (a building) whose solids
  // overlap `solid` (placed as given): a relation of O (PO, EQ, TPP, TPPi, NTPP, NTPPi). By id.
  absl::StatusOr<std::vector<std::string>> Overlapping(const geometry::Solid& solid,
                                                       const std::string& concept_name,
                                                       const std::string& scope = {}) const;

  // Checkpoints (reasoner/monitor_checkpoint.h). The state to restore later: every entity's
  // newest instants and every pair.
  MonitorCheckpoint Checkpoint() const;
  // Gives a followed entity at rest its samples (increasing instants) without following any
  // pair: restoring a checkpoint, its samples from before the horizon up to its newest then.
  // NOT_FOUND, FAILED_PRECONDITION (attached, or sampled already), INVALID_ARGUMENT (instants).
  absl::Status LoadMotion(const std::string& id, std::vector<std::pair<Instant, geometry::Pose>> samples);
  // Restores the pairs and the progress of a checkpoint, after the entities were added,
  // attached and given their motions as they were then (LoadMotion, joint values up to the
  // checkpoint's). Pairs of entities not followed now (deleted since) are left out.
  void Restore(const MonitorCheckpoint& checkpoint);
  // Drops what no correction reaching back to `keep_from` or later needs: samples before the
  // last one at or before it, and the pair log entries before the one in force then (keeping
  // enough for the event patterns). Memory then grows with the span followed since, not with
  // the history. The horizon moves to `keep_from` (it never moves back).
  void Trim(Instant keep_from);
  // Corrections, attachments and samples that reach before the horizon need the history: the
  // monitor is replayed from the store first (KnowledgeBase).
  Instant horizon() const { return horizon_; }
  // Whether Append (an entity at rest given samples in the past) or Correct with `batch` would
  // go back before the horizon.
  bool NeedsHistory(const PoseCorrections& batch, bool correction) const;
  // The earliest instant among the newest of the sampled entities (+infinity with none): pairs
  // with them are followed up to there at least.
  Instant OldestNewest() const;
  // What the monitor holds, for logs and to show that it stays bounded as history grows.
  struct Footprint {
    std::size_t entities = 0, pairs = 0;
    std::size_t samples = 0;      // own samples kept, all entities
    std::size_t log_entries = 0;  // pair log entries kept, all pairs
  };
  Footprint Size() const;

  // The relation of a to b now known at its frontier, and that frontier; nullopt for unknown
  // ids or a pair not followed yet.
  std::optional<std::pair<geometry::Rcc8, Instant>> Current(const std::string& a,
                                                            const std::string& b) const;

 private:
  struct Entity;
  struct Pair;
  Instant Newest(const Entity& e) const;
  Instant Start(const Entity& e) const;
  static std::vector<Entity*> Subtree(Entity& root);
  // Where the entity's solid can be during [from, to]: its box at `from` grown by how far its
  // points can move.
  geometry::Aabb Reach(const Entity& e, Instant from, Instant to) const;
  // Rebuilds the motions of `moved` (entities with their newest instant before the update, in
  // parent-first order) and follows every pair of theirs whose frontier moves.
  absl::StatusOr<MonitorUpdate> CorrectChecked(const PoseCorrections& corrections);
  // Where pairs taken back to before they were first followed begin again.
  using Restarts = absl::flat_hash_map<std::pair<Entity*, Entity*>, Instant>;
  absl::StatusOr<MonitorUpdate> FollowMoved(const std::vector<std::pair<Entity*, Instant>>& moved,
                                            const Restarts& restarts);
  // Takes the pairs of the `changed` entities (since when each moved otherwise; `order` lists
  // them parent first) back to then and follows them again.
  absl::StatusOr<MonitorUpdate> Refollow(const absl::flat_hash_map<const Entity*, Instant>& changed,
                                         const std::vector<Entity*>& order);
  absl::Status Follow(Entity& a, Entity& b, Instant from, Instant to, MonitorUpdate* update);
  // Follow over [from, to] with no scope change inside, both in one scope; `entered_at`: one of
  // them entered the other's scope then (<= from; the pair was apart before, and goes to the
  // state found at `from` there).
  absl::Status FollowTogether(Entity& a, Entity& b, Instant from, Instant to,
                              std::optional<Instant> entered_at, MonitorUpdate* update);
  // The pair goes to DC at t (they no longer share a scope): through the states skipped.
  void Part(const Entity& a, const Entity& b, Instant t, MonitorUpdate* update);
  // Records the pair's transitions (a's relation to b, in time order): its changes, its log,
  // its states, the events they complete (both ways round), its current relation.
  void Apply(const Entity& a, const Entity& b, const std::vector<Transition>& transitions,
             Pair& pair, MonitorUpdate* update);
  // Takes a pair back to instant t (< its frontier): its state then, from its log. False when
  // it was not followed at t (it is to be dropped).
  bool RewindPair(Pair& pair, const Entity& a, const Entity& b, Instant t);
  // The pair's pattern progress from the last states of its log.
  void ResetHistories(Pair& pair, const Entity& a, const Entity& b);
  // The longest event pattern between the two entities' concepts, either way round.
  std::size_t LongestPattern(const Entity& a, const Entity& b);
  // The event patterns of a subject and an object concept, cached per ontology version.
  const std::vector<EventPattern>& Patterns(const std::string& subject, const std::string& object);

  const ontology::Ontology* ontology_;
  MonitorOptions options_;
  absl::flat_hash_map<std::string, std::unique_ptr<Entity>> entities_;
  absl::flat_hash_map<std::pair<std::string, std::string>, std::unique_ptr<Pair>> pairs_;
  geometry::SpatialIndex static_index_;  // entities without motion, by handle
  std::vector<Entity*> by_handle_;
  absl::flat_hash_set<Entity*> moving_;  // the others: moving or attached
  absl::flat_hash_map<std::pair<std::string, std::string>, std::vector<EventPattern>> patterns_;
  int64_t patterns_version_ = -1;
  Instant horizon_ = std::numeric_limits<Instant>::min();
  std::size_t patterns_events_ = 0;
};

}  // namespace qstrr::reasoner

#endif  // QSTRR_REASONER_MONITOR_H_
