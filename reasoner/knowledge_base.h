// The knowledge base: the semantic model SM = <O, IB> behind one object. It keeps the current
// ontology in memory (the ontology file's definitions plus the extensions recorded in the
// store), checks every request against the ontology and the instance-data rules, and applies it
// to the store. The gRPC handlers of server/ and the tests call it; it knows nothing of gRPC.
//
// Errors: INVALID_ARGUMENT for a request that is wrong whatever the state (the message names
// the field), and the store's NOT_FOUND / ALREADY_EXISTS / FAILED_PRECONDITION for state; a
// rejected request changes nothing.
//
// Thread safety: thread-safe.
#ifndef QSTRR_REASONER_KNOWLEDGE_BASE_H_
#define QSTRR_REASONER_KNOWLEDGE_BASE_H_

#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/container/flat_hash_map.h"
#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"
#include "ontology/instance.h"
#include "ontology/ontology.h"
#include "ontology/store.h"
#include "reasoner/event_hub.h"
#include "reasoner/monitor.h"
#include "reasoner/occlusion.h"

namespace qstrr::reasoner {

// Which parts of an entity an update replaces.
struct EntityFields {
  bool concept_name = false;
  bool label = false;
  bool attributes = false;
  bool shape = false;
  bool placement = false;  // a Building's placement on the site
  bool building = false;   // the building it belongs to: it moves there at the valid time

  static EntityFields All() { return {true, true, true, true, true, true}; }
};

struct PoseAt {
  ontology::PoseSample sample;
  bool interpolated = false;
};

struct KnowledgeBaseOptions {
  // Derive relation changes and events from pose samples (off only to measure what it costs).
  bool monitor = true;
  EventHubOptions watchers;
  // A checkpoint of the monitor every this many samples (and joint values) followed, and after
  // every update that went back in time: reopening replays at most about this many.
  int64_t checkpoint_every = 50'000;
  // How far behind the oldest entity's newest sample corrections stay cheap: the monitor keeps
  // the samples and pair states of this span in memory; a correction reaching further back
  // replays the whole history from the store first.
  absl::Duration correction_window = absl::Minutes(2);
  // A camera at rest is followed with what it can see (its visible volume among the opaque
  // entities at rest of its building: reasoner/occlusion.h), not its whole frustum. Off by
  // default while it costs what bench/monitor_bench's BM_AmongCameras measures (docs/events.md).
  bool occlusion = false;
  // Progress while opening (and what a reload costs); unset: silent.
  std::function<void(absl::string_view)> log;
};

class KnowledgeBase {
 public:
  // Builds the ontology from `base` (the ontology file's definitions) and replays the
  // extensions recorded in `store`. FAILED_PRECONDITION when a recorded extension no longer
  // fits the file (the message names the version and both definitions). `store` is borrowed and
  // must outlive the knowledge base.
  static absl::StatusOr<std::unique_ptr<KnowledgeBase>> Open(ontology::Definitions base,
                                                             ontology::Store* store,
                                                             KnowledgeBaseOptions options = {});

  // The ontology as of a record time (a copy; the current one when as_of is now).
  absl::StatusOr<ontology::Ontology> GetOntology(ontology::ReadOptions read) const;

  // The qualitative type of a concept of the current ontology; nullopt for an unknown one.
  std::optional<ontology::QualitativeType> QualitativeTypeOf(const std::string& concept_name) const;

  // Extensions; each is checked against the current ontology, recorded, and returned with the
  // version it created. ALREADY_EXISTS for a name already defined, INVALID_ARGUMENT for the
  // other errors of Ontology::Build.
  absl::StatusOr<ontology::OntologyChange> AddConcept(ontology::Concept concept_def);
  absl::StatusOr<ontology::OntologyChange> AddRelationType(ontology::RelationType relation_type);
  absl::StatusOr<ontology::OntologyChange> AddEventType(ontology::EventType event_type);

  // Creates an entity; an empty id gets a generated one ("<concept>-<12 hex digits>").
  // valid_from kTimeMax means the record time.
  absl::StatusOr<ontology::EntityVersion> CreateEntity(ontology::Entity entity,
                                                       ontology::TimeNs valid_from);
  // Creates entities and asserts relations (an attachment only of a created entity) in one
  // transaction: all or nothing, each checked as CreateEntity and AssertRelation check it;
  // errors name the entity or relation by its index (a map's segmentation,
  // MapIngest::SegmentMap).
  absl::StatusOr<ontology::ChangeSetResult> CreateEntitiesAndRelations(
      std::vector<ontology::Entity> entities, ontology::TimeNs valid_from,
      std::vector<ontology::RelationAssertion> relations);
  // Creates, updates (every field but the building: UpdateEntity moves entities) and deletes entities,
  // retracts and asserts relations (attachments only of entities it creates: a door on its
  // wall), in one transaction (Store::ChangeSet): all or nothing, each change checked as its own
  // method checks it; errors name the change by its place ("entities[i]: ", "retractions[i]: ",
  // "relations[i]: "). A revision of a design.
  absl::StatusOr<ontology::ChangeSetResult> ApplyChanges(ontology::ChangeSet changes);
  // Replaces `fields` of the entity `entity.id` with those of `entity`. A new building moves the
  // entity there from `valid_from` on (MoveEntity).
  absl::StatusOr<ontology::EntityVersion> UpdateEntity(ontology::Entity entity, EntityFields fields,
                                                       ontology::TimeNs valid_from);
  absl::StatusOr<ontology::EntityVersion> DeleteEntity(const std::string& id,
                                                       ontology::TimeNs valid_from);
  // The entity existed from `valid_from`, earlier than recorded (Store::CorrectValidFrom): what
  // the monitor derives for it from then on is written with the new version, and the facts it
  // replaces are superseded. FAILED_PRECONDITION for a time not before its beginning now.
  absl::StatusOr<ontology::EntityVersion> CorrectValidFrom(const std::string& id,
                                                           ontology::TimeNs valid_from);
  absl::StatusOr<ontology::EntityVersion> GetEntity(const std::string& id,
                                                    ontology::TimeNs valid_time,
                                                    ontology::ReadOptions read);
  // `query.concepts` holds at most one concept: it is expanded to its subconcepts here.
  absl::StatusOr<ontology::EntityPage> ListEntities(ontology::EntityQuery query);
  // The ids of every entity of `concept_name` and its subconcepts (any when empty) as of
  // `valid_time` (kTimeMax: the latest versions), of `building` when given (EntityQuery), every
  // page. Errors as ListEntities.
  absl::StatusOr<std::vector<std::string>> EntityIds(
      const std::string& concept_name, ontology::TimeNs valid_time, ontology::ReadOptions read,
      std::optional<std::string> building = std::nullopt);
  absl::StatusOr<std::vector<ontology::EntityVersion>> EntityHistory(const std::string& id,
                                                                     ontology::ReadOptions read);
  // The entity's scopes over time (Monitor::SetScopes) from its `history`: the scope of the
  // version holding from each valid_from on (the newest record of it), tombstones left out;
  // with `written` (a version about to be written) in its place.
  std::vector<std::pair<geometry::Instant, std::string>> ScopesOverTime(
      const std::vector<ontology::EntityVersion>& history,
      const ontology::EntityVersion* written = nullptr) const ABSL_LOCKS_EXCLUDED(mutex_);
  // A listing's building filter ("" the default building): NOT_FOUND for no entity of that id
  // (as of `read`), INVALID_ARGUMENT for one that is not a Building.
  absl::Status CheckBuildingFilter(const std::string& building, ontology::ReadOptions read) const;

  // Checks and normalises the samples (ids, frames, finite positions, unit quaternions,
  // increasing valid times per entity) and appends them atomically, with the relation changes
  // and events the monitor derives from them (reasoner/monitor.h) in the same transaction.
  // Returns the record time. (A correction is stored without recomputing what it changes.)
  absl::StatusOr<ontology::TimeNs> AppendPoses(ontology::PoseBatch batch);
  // The pose at valid time t: interpolated between the samples around t, held after the
  // newest; OUT_OF_RANGE before the first sample.
  absl::StatusOr<PoseAt> GetPose(const std::string& entity_id, ontology::TimeNs t,
                                 ontology::ReadOptions read);
  absl::StatusOr<ontology::PosePage> ListPoses(const ontology::PoseQuery& query);

  // The samples of a planned path (geometry::PlannedPath: the waypoints at a constant speed
  // from `start`), appended as one batch by AppendPoses.
  absl::StatusOr<ontology::TimeNs> AppendPath(const std::string& entity_id,
                                              const std::string& frame_id, ontology::TimeNs start,
                                              std::vector<ontology::Pose> waypoints, double speed,
                                              bool correction);

  // Joint values of attached entities with a hinge or a slider (knowledge_base_motion.cc):
  // FAILED_PRECONDITION for an entity that is not attached so, or a value not newer than its
  // newest; what the monitor derives is written with them.
  absl::StatusOr<ontology::TimeNs> AppendJointValues(ontology::JointBatch batch);
  absl::StatusOr<ontology::JointPage> ListJointValues(const ontology::JointQuery& query);

  // The concept a classifier's label names: a concept below PhysicalObject whose name equals it
  // with case and separators (' ', '_', '-') aside. INVALID_ARGUMENT naming the label otherwise.
  absl::StatusOr<std::string> ConceptOfLabel(const std::string& label) const;

  // OPI reports (ingest/): each record's entity (shape set, id empty) is merged into the
  // entity at rest of its concept it overlaps, or created with a generated id; its arrival is
  // derived by the monitor; all is written atomically by Store::AppendOpiReports.
  // \pre solids[i] is the solid of records[i].entity.shape (ToSolid), built by the caller
  // outside the monitor's lock.
  struct OpiOutcome {
    ontology::OpiResult result;
    std::string concept_name;
    std::vector<std::pair<std::string, std::string>> relations;  // (entity, RCC-8 of the OPI)
    std::vector<ontology::Event> events;
  };
  absl::StatusOr<std::vector<OpiOutcome>> IngestOpis(std::vector<ontology::OpiRecord> records,
                                                     std::vector<geometry::Solid> solids);

  // The motion of an entity around [begin, end]: its samples there (with the one before and the
  // one after), at rest without samples, or, attached, its parent's motion through its joint.
  // `chain` owns the trajectories from the root down (an attached one reads its parent's).
  struct Motion {
    std::vector<std::unique_ptr<geometry::Trajectory>> chain;
    std::string root;        // the entity at the top of the chain (the entity itself unattached)
    std::string frame_id;    // the root's frame; empty for a root at rest
    ontology::TimeNs record_time = 0;  // the latest record time of what it was made of
    bool sampled = false;    // the root has samples
    const geometry::Trajectory& trajectory() const { return *chain.back(); }
  };
  absl::StatusOr<Motion> MotionOf(const std::string& entity_id, ontology::TimeNs begin,
                                  ontology::TimeNs end, ontology::ReadOptions read);

  // Events the monitor derived, by valid time: `query.types` holds at most one event type;
  // `concept_name` (unless empty) keeps the events whose subject or object is of that concept or
  // a subconcept; `building` (unless empty) those of that building (the monitor pairs only
  // within one, so an event whose subject or object is in it is the building's).
  absl::StatusOr<ontology::EventPage> ListEvents(ontology::EventQuery query,
                                                 const std::string& concept_name = "",
                                                 const std::string& building = "");

  // The relation of a to b over `window` as the monitor derived it: consecutive spans, the first
  // clipped to the window's begin, the last open (it holds as far as the pair was followed).
  // DC where nothing was derived.
  struct RelationSpan {
    geometry::Rcc8 relation;
    ontology::Interval valid;
  };
  absl::StatusOr<std::vector<RelationSpan>> RelationHistory(const std::string& a,
                                                            const std::string& b,
                                                            ontology::Interval window,
                                                            ontology::ReadOptions read);

  // Allen's relations between two intervals, and "intersects" (they share an instant).
  enum class Allen {
    kIntersects,
    kBefore,
    kMeets,
    kOverlaps,
    kStarts,
    kDuring,
    kFinishes,
    kEquals,
    kFinishedBy,
    kContains,
    kStartedBy,
    kOverlappedBy,
    kMetBy,
    kAfter
  };
  // The entities x (of `concept_name` and its subconcepts; any when empty) whose relation to
  // `entity`, as the monitor derived it, was one of `relation`'s base relations (its
  // specialisations: P finds TPP and NTPP) over a span that stands in `allen` to `window`: the
  // spans of each x, consecutive ones of the relation merged, sorted by begin then id.
  // INVALID_ARGUMENT for an unknown or non-topological relation or concept; NOT_FOUND for an
  // unknown entity.
  struct RelatedSpan {
    std::string entity_id;
    std::vector<geometry::Rcc8> relations;  // the base relations that held in the span
    ontology::Interval valid;
  };
  absl::StatusOr<std::vector<RelatedSpan>> ListRelatedOverTime(
      const std::string& entity, const std::string& relation, const std::string& concept_name,
      ontology::Interval window, Allen allen, ontology::ReadOptions read);

  // The greatest event sequence number stored and published to the watchers.
  int64_t LatestEventSeq() const { return events_->Latest(); }
  // The fan-out of committed events to watchers (reasoner/event_hub.h): each commit's events
  // are published there once durable, in sequence order. Borrowed for the knowledge base's life.
  EventHub& event_hub() const { return *events_; }

  // The relation of a to b at valid time t as the monitor derived it, and since when (unset:
  // since before anything was followed); DC when nothing was ever derived for the pair.
  struct RelationAt {
    geometry::Rcc8 relation = geometry::Rcc8::kDC;
    std::optional<ontology::TimeNs> since;
  };
  absl::StatusOr<RelationAt> GetRelationAt(const std::string& a, const std::string& b,
                                           ontology::TimeNs t, ontology::ReadOptions read);

  // Checks the relation type exists, the interval, and the relation's axioms (an irreflexive
  // relation of an entity to itself is refused); an empty id gets a generated one. An
  // attachment relation (proto Attachment) attaches its subject to its object: checked and
  // completed by PrepareAttachment, then followed by the monitor.
  absl::StatusOr<ontology::RelationAssertion> AssertRelation(ontology::RelationAssertion a);
  absl::StatusOr<ontology::TimeNs> RetractRelation(const std::string& id);
  // `query.relations` holds at most one relation type: it is expanded to its specialisations.
  absl::StatusOr<ontology::RelationPage> ListRelations(ontology::RelationQuery query);

  // The scope of `e` (the monitor pairs, and coverage sees, only within one): its building, itself for a Building, "" for the default
  // building.
  std::string ScopeOf(const ontology::Entity& e) const ABSL_LOCKS_EXCLUDED(mutex_);

 private:
  // ScopeOf for a caller that holds mutex_ (absl's reader locks are not reentrant).
  std::string ScopeOfLocked(const ontology::Entity& e) const ABSL_SHARED_LOCKS_REQUIRED(mutex_);
  KnowledgeBase(ontology::Definitions base, ontology::Ontology current, ontology::Store* store)
      : base_(std::move(base)), store_(store), current_(std::move(current)) {}

  // ALREADY_EXISTS when the current ontology has a definition of this kind and name.
  template <typename Def>
  absl::Status CheckNew(absl::string_view kind, const std::string& name,
                        const Def* (ontology::Ontology::*find)(absl::string_view) const) const;

  // Applies `add` to a copy of the current ontology, records `definition`, then installs it.
  absl::StatusOr<ontology::OntologyChange> Extend(
      const std::string& definition, const std::function<absl::Status(ontology::Ontology&)>& add);

  // The monitor: loaded from the store on open (entities with shapes, then the newest
  // checkpoint and the samples after it, or with `from_history` or without a checkpoint every
  // sample: knowledge_base_load.cc), fed by AppendPoses, told of entities created, reshaped and
  // deleted (knowledge_base_monitor.cc).
  absl::Status LoadMonitor(bool from_history = false)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(monitor_mutex_);
  // The monitor's checkpoint to write with the next commit, when one is due (`rewound`: the
  // update went back in time, so the stored one no longer holds; else every
  // options_.checkpoint_every samples): trims the monitor to its correction window first.
  std::optional<std::string> DueCheckpoint(bool rewound)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(monitor_mutex_);
  // Writes a checkpoint now, in a transaction of its own (after a long replay).
  absl::Status CheckpointNow() ABSL_EXCLUSIVE_LOCKS_REQUIRED(monitor_mutex_);
  // Reloads the monitor from the whole history when `batch` reaches before its horizon.
  absl::Status HistoryFor(const PoseCorrections& batch, bool correction)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(monitor_mutex_);
  void Log(absl::string_view message) const;
  // When the entity begins to exist: its earliest version's valid_from (nullopt when unknown).
  std::optional<ontology::TimeNs> ExistsFrom(const std::string& id) const;
  // UpdateEntity of an entity that moves to another building at `valid_from` (`before` its
  // version then): FAILED_PRECONDITION for a Building (its own scope), an attached entity or
  // one with entities attached to it, and one with an asserted relation to an entity of
  // another building holding after `valid_from`. Its pairs in the monitor part from the
  // building it leaves and meet the one it enters then (Monitor::SetScopes), written with the
  // new version.
  absl::StatusOr<ontology::EntityVersion> MoveEntity(
      ontology::Entity entity, EntityFields fields, ontology::TimeNs valid_from,
      const ontology::EntityVersion& before, const std::string& checked_concept);
  void MonitorEntity(const ontology::EntityVersion& version);
  // Occlusion (knowledge_base_occlusion.cc): tells the model of a followed entity with its
  // solid (a camera's frustum, an occluder's shape), at rest or not, and appends the cameras
  // whose views to compute again; `Unocclude` takes an entity that starts to move out of it;
  // `RefreshViews` gives the monitor those cameras' visible volumes.
  void Occlude(const ontology::EntityVersion& version, const geometry::Solid& solid, bool at_rest,
               std::vector<std::string>* affected) ABSL_EXCLUSIVE_LOCKS_REQUIRED(monitor_mutex_);
  void Unocclude(const std::string& id) ABSL_EXCLUSIVE_LOCKS_REQUIRED(monitor_mutex_);
  void RefreshViews(const std::vector<std::string>& cameras)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(monitor_mutex_);
  // Whether the entity is a camera's range space (a RangeSpace with a Frustum) or opaque, with
  // occlusion on.
  bool OcclusionCandidate(const ontology::Entity& entity) const ABSL_LOCKS_EXCLUDED(mutex_);
  // Whether the entity is at rest for the monitor: not attached, without samples (also one the
  // monitor does not follow yet).
  bool AtRest(const std::string& id) const ABSL_EXCLUSIVE_LOCKS_REQUIRED(monitor_mutex_);
  // Follows the entity of `version` in the monitor with `solid`, at rest at `rest`, from when it
  // begins to exist and in the buildings its versions name (its history, when it has more than
  // one version: Monitor::SetScopes).
  absl::Status AddToMonitor(const ontology::EntityVersion& version, geometry::Solid solid,
                            geometry::Pose rest) ABSL_EXCLUSIVE_LOCKS_REQUIRED(monitor_mutex_);
  // CreateEntity's checks, and its id when none is given.
  // INVALID_ARGUMENT when an entity names as its building one (in `entities` or in the store at
  // `valid_from`) that is not of the concept Building or a subconcept.
  absl::Status CheckBuildingsAreBuildings(const std::vector<ontology::Entity>& entities,
                                          ontology::TimeNs valid_from) const;
  absl::Status PrepareNewEntity(ontology::Entity* entity) const;
  // The checks of an entity given whole (a creation, or an update replacing every field): its
  // content, building id and placement, and its shape validated (and repaired: orientation,
  // mass properties).
  absl::Status CheckWholeEntity(ontology::Entity* entity) const;
  // ListEntities' checks of a query (its building, at most one concept), the concept expanded
  // to its subconcepts.
  absl::Status PrepareEntityQuery(ontology::EntityQuery* query) const;
  // The checks of an update replacing every field of an entity at `valid_from`.
  absl::Status PrepareUpdate(ontology::Entity* entity, ontology::TimeNs valid_from) const;
  // FAILED_PRECONDITION when the entity `id` (as it is at `valid_from`) would become a Building
  // with `concept_name`, or stop being one: a building is a scope from its creation. Sets
  // `checked_concept` (when given) to its concept then. Checked before the store's write, whose
  // callbacks run on its writer thread and must not wait for mutex_ (Extend holds it while it
  // waits for the writer).
  absl::Status CheckStaysInScope(const std::string& id, const std::string& concept_name,
                                 ontology::TimeNs valid_from, std::string* checked_concept) const;
  // FAILED_PRECONDITION when a relation names entities of two buildings (entities of `batch`,
  // being written with them, or stored), unless both are Buildings (related on their site):
  // relations, asserted or derived, hold within one building.
  absl::Status CheckWithinOneBuilding(const std::vector<ontology::RelationAssertion>& relations,
                                      const std::vector<ontology::Entity>& batch) const;
  // RetractRelation's checks: a valid id, not of an attachment.
  absl::Status CheckRetractable(const std::string& id) const;
  // AssertRelation's checks, and its id when none is given; the kind of joint when the relation
  // attaches its subject.
  absl::StatusOr<std::optional<geometry::Joint::Kind>> PrepareAssertion(
      ontology::RelationAssertion* assertion) const;
  void ForgetEntity(const std::string& id);
  // An entity change for the monitor (MonitorEntity, ForgetEntity): applied at once when the
  // monitor is free, else queued for the holder of monitor_mutex_ to apply when it lets go, so
  // that creating an entity never waits for a long update.
  struct PendingEntity {
    ontology::EntityVersion version;
    std::optional<geometry::Solid> solid;  // unset: nothing to follow (no shape)
    bool forget = false;
  };
  void Queue(PendingEntity change) ABSL_LOCKS_EXCLUDED(monitor_mutex_, pending_mutex_);
  void ApplyPending() ABSL_EXCLUSIVE_LOCKS_REQUIRED(monitor_mutex_);
  void ApplyEntity(PendingEntity& change) ABSL_EXCLUSIVE_LOCKS_REQUIRED(monitor_mutex_);
  // Applies what was queued, then unlocks monitor_mutex_ (and takes in what came meanwhile).
  void ReleaseMonitor() ABSL_UNLOCK_FUNCTION(monitor_mutex_);
  // monitor_mutex_ held for a scope, with the queued entity changes applied on both ends.
  class ABSL_SCOPED_LOCKABLE MonitorLock {
   public:
    explicit MonitorLock(KnowledgeBase* kb) ABSL_EXCLUSIVE_LOCK_FUNCTION(kb->monitor_mutex_)
        : kb_(kb) {
      kb_->monitor_mutex_.Lock();
      kb_->ApplyPending();
    }
    ~MonitorLock() ABSL_UNLOCK_FUNCTION() { kb_->ReleaseMonitor(); }
    MonitorLock(const MonitorLock&) = delete;
    MonitorLock& operator=(const MonitorLock&) = delete;

   private:
    KnowledgeBase* const kb_;
  };
  // The monitor's update as facts for the store.
  void AddDerived(const MonitorUpdate& update, ontology::DerivedFacts* derived)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(monitor_mutex_);
  // Fills batch->derived; `moved` tells whether the monitor moved on (a batch refused then, by
  // the monitor or the store, has it reloaded from the store).
  absl::Status Derive(ontology::PoseBatch* batch, bool* moved)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(monitor_mutex_);

  // Attachments (knowledge_base_motion.cc).
  struct AttachmentInfo {
    std::string assertion_id;
    std::string child;
    std::string parent;
    ontology::Attachment attachment;  // offset set
    geometry::Joint::Kind kind = geometry::Joint::Kind::kFixed;
    ontology::TimeNs begin = 0;        // valid from
    ontology::TimeNs record_time = 0;
  };
  // Attaches in the monitor (with the joint's stored values; with `values_up_to`, those up to
  // it, the later ones going to `tail`); see Monitor::Attach.
  absl::StatusOr<MonitorUpdate> AttachInMonitor(
      const AttachmentInfo& a, bool follow,
      std::optional<geometry::Instant> values_up_to = std::nullopt,
      std::vector<std::pair<geometry::Instant, double>>* tail = nullptr)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(monitor_mutex_);
  // The attachment's joint with these values.
  static geometry::Joint JointOf(const AttachmentInfo& a,
                                 std::vector<std::pair<geometry::Instant, double>> values);
  // The joint of an attachment relation type (origins_locked, free_rotation_around_axis,
  // sliding and their subrelations); nullopt for any other relation.
  std::optional<geometry::Joint::Kind> AttachmentKind(const std::string& relation) const
      ABSL_SHARED_LOCKS_REQUIRED(mutex_);
  absl::Status LoadAttachments() ABSL_EXCLUSIVE_LOCKS_REQUIRED(monitor_mutex_);
  // Checks an attachment (the entities, its being the child's only one, no cycle, the axis)
  // and fills in its offset.
  absl::Status PrepareAttachment(ontology::RelationAssertion& a, geometry::Joint::Kind kind)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(monitor_mutex_);
  // An attachment in a batch (ApplyChanges): its child is one of `created` (the batch's new
  // entities, by id), its parent one of them or stored; no child twice, no cycle through the
  // batch's attachments (`parent_of`, child -> parent, which it extends) and the stored ones.
  // The offset defaults as PrepareAttachment's (the identity for a parent the batch creates).
  absl::Status PrepareBatchAttachment(
      ontology::RelationAssertion& a, geometry::Joint::Kind kind,
      const absl::flat_hash_map<std::string, const ontology::Entity*>& created,
      absl::flat_hash_map<std::string, std::string>* parent_of);
  // The checks of an attachment's own fields: no end, not to itself, the axis (normalised) as
  // its joint needs, a valid offset when given.
  static absl::Status CheckJointSpec(ontology::RelationAssertion& a, geometry::Joint::Kind kind);
  // FAILED_PRECONDITION when attaching a.subject_id to a.object_id would close a cycle, or nest
  // deeper than allowed, through `batch`'s attachments (child -> parent) and the stored ones.
  absl::Status CheckChain(const ontology::RelationAssertion& a,
                          const absl::flat_hash_map<std::string, std::string>& batch) const;
  // Sets an unset offset to where the child is: the parent's pose at the begin, inverted.
  absl::Status SetDefaultOffset(ontology::RelationAssertion& a);
  absl::StatusOr<ontology::RelationAssertion> Attach(ontology::RelationAssertion a,
                                                     geometry::Joint::Kind kind);
  std::optional<AttachmentInfo> AttachmentOf(const std::string& child,
                                             ontology::ReadOptions read) const;
  // Writes what `write` stores with the derived facts; a failure after the monitor moved
  // reloads it; stored events are published to the watchers.
  // A due checkpoint (DueCheckpoint) goes into `derived` before `write`, when
  // `may_checkpoint` (the write stores derived->checkpoint).
  absl::StatusOr<ontology::TimeNs> Commit(bool moved, ontology::DerivedFacts* derived,
                                          const std::function<absl::StatusOr<ontology::TimeNs>()>& write,
                                          bool may_checkpoint = true)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(monitor_mutex_);

  const ontology::Definitions base_;
  ontology::Store* const store_;
  KnowledgeBaseOptions options_;

  // Taken before mutex_ (the monitor reads the ontology's event types).
  absl::Mutex monitor_mutex_ ABSL_ACQUIRED_BEFORE(mutex_);
  std::unique_ptr<Monitor> monitor_ ABSL_GUARDED_BY(monitor_mutex_);
  // The cameras and occluders at rest of the monitor's entities (options_.occlusion).
  OcclusionModel occlusion_ ABSL_GUARDED_BY(monitor_mutex_);
  // Samples and joint values followed since the newest checkpoint.
  int64_t updates_since_checkpoint_ ABSL_GUARDED_BY(monitor_mutex_) = 0;
  // The update to commit went back in time (MonitorUpdate::went_back): the stored checkpoint
  // no longer holds, and the commit writes a new one.
  bool went_back_ ABSL_GUARDED_BY(monitor_mutex_) = false;

  mutable absl::Mutex mutex_;
  ontology::Ontology current_ ABSL_GUARDED_BY(mutex_);

  mutable absl::Mutex attachments_mutex_ ABSL_ACQUIRED_AFTER(monitor_mutex_);
  // By child id; loaded on open, extended by Attach.
  absl::flat_hash_map<std::string, AttachmentInfo> attachments_ ABSL_GUARDED_BY(attachments_mutex_);

  // Set on open; thread-safe itself.
  std::unique_ptr<EventHub> events_;

  // Entity changes waiting for the monitor (Queue), in the order they were committed.
  absl::Mutex pending_mutex_ ABSL_ACQUIRED_AFTER(monitor_mutex_);
  std::deque<PendingEntity> pending_ ABSL_GUARDED_BY(pending_mutex_);
};

}  // namespace qstrr::reasoner

#endif  // QSTRR_REASONER_KNOWLEDGE_BASE_H_
