// The store interface the instance base and the ontology's extensions are kept behind.
// storage/ implements it (SQLite is the embedded default); nothing outside storage/ knows which
// implementation it holds.
//
// Contract of every implementation:
// - Append-only and bitemporal: nothing is overwritten. Every write is one transaction, stamped
//   with a record time that strictly increases from one transaction to the next; a write
//   returns only after its transaction committed (it is then durable), and a failed write
//   changes nothing.
// - Every read takes ReadOptions::as_of and answers what the store held at that record time.
// - The store checks what depends on stored state (an id that exists, a sample not older than
//   the entity's newest); the caller has checked the request itself (ids, numbers, ontology).
//
// Thread safety: every method may be called from any thread concurrently.
#ifndef QSTRR_ONTOLOGY_STORE_H_
#define QSTRR_ONTOLOGY_STORE_H_

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "ontology/instance.h"
#include "ontology/time.h"

namespace qstrr::ontology {

struct ReadOptions {
  TimeNs as_of = kTimeMax;  // kTimeMax: now
};

// One extension of the ontology: a definition line of the ontology file format.
struct OntologyChange {
  int64_t version = 0;
  TimeNs record_time = 0;
  std::string definition;
};

struct EntityQuery {
  std::vector<std::string> concepts;  // empty: any concept
  TimeNs valid_time = kTimeMax;       // the entity as it was then; kTimeMax: latest version
  ReadOptions read;
  std::string after_id;  // page after this id (ids are listed in ascending order)
  int limit = 100;
  bool without_shapes = false;
  // Only the entities of this building, and the building itself; unset: all.
  std::optional<std::string> building;
};

struct EntityPage {
  std::vector<EntityVersion> entities;
  std::string next_after_id;  // empty on the last page
};

// What the monitor derives from a pose batch, written in the batch's transaction (the batch's
// record time is its provenance). Subjects and objects are entity ids.
struct RelationChange {
  std::string subject;
  std::string object;
  std::string relation;  // an RCC-8 base relation: from valid_time on, subject to object
  TimeNs valid_time = 0;
  TimeNs record_time = 0;  // set by the store
  int64_t seq = 0;         // set by the store
};

struct Event {
  std::string type;
  std::string subject;
  std::string object;
  TimeNs valid_time = 0;
  TimeNs record_time = 0;  // set by the store: the record time of the samples that caused it
  int64_t seq = 0;         // set by the store: increasing over the store
  // Set by the store on a supersession record: the event of this seq no longer holds from the
  // record's record time on (a correction recomputed it); the record repeats its type, entities
  // and valid time.
  int64_t supersedes = 0;
  // The building it happened in (its two entities were of it then; '' the default building),
  // set by the monitor that derives it and stored with it.
  std::string scope;
};

// The relation changes and events of a pair (either order) with valid time after `after` that
// a correction's recomputed ones replace.
struct Supersession {
  std::string subject;
  std::string object;
  TimeNs after = kTimeMin;
};

// Supersessions are applied before the new changes and events are written. A superseded fact
// stays stored (reads as of an earlier record time see it) and is marked by a supersession
// record with its own sequence number.
struct DerivedFacts {
  std::vector<Supersession> superseded;
  std::vector<RelationChange> changes;
  std::vector<Event> events;
  // Set: the state of the monitor that derived these facts, after them (opaque bytes:
  // reasoner/monitor_checkpoint.h), kept as the store's newest checkpoint in the same
  // transaction.
  std::optional<std::string> checkpoint;
};

// The newest monitor checkpoint, with the record time of the transaction that wrote it.
struct Checkpoint {
  TimeNs record_time = 0;
  std::string state;
};

struct PoseBatch {
  std::vector<PoseSample> samples;
  bool correction = false;
  // What the monitor derived from the samples: written in the same transaction.
  DerivedFacts derived = {};
};

struct JointBatch {
  std::vector<JointValue> values;
  DerivedFacts derived = {};
};

struct JointQuery {
  std::string entity_id;
  TimeNs begin = kTimeMin;  // [begin, end)
  TimeNs end = kTimeMax;
  ReadOptions read;
  int limit = 1000;
  // Also the newest value before `begin` and the first at or after `end` (to interpolate
  // over the window); `limit` counts the values inside only.
  bool with_neighbours = false;
};

struct JointPage {
  std::vector<JointValue> values;
  std::optional<TimeNs> next_begin;  // where the next page starts; unset on the last page
};

// The stored samples around a valid time t: the newest at or before t, and the first after it.
struct PoseNeighbours {
  std::optional<PoseSample> at_or_before;
  std::optional<PoseSample> after;
};

struct PoseQuery {
  std::string entity_id;
  TimeNs begin = kTimeMin;  // [begin, end)
  TimeNs end = kTimeMax;
  ReadOptions read;
  int limit = 1000;
};

struct PosePage {
  std::vector<PoseSample> samples;
  std::optional<TimeNs> next_begin;  // where the next page starts; unset on the last page
};

struct EventQuery {
  Interval window;                 // events whose valid time is in it
  std::vector<std::string> types;  // empty: any
  std::string entity_id;           // subject or object; empty: any
  // Set: only events whose subject or object is one of these (a concept's entities).
  std::optional<std::vector<std::string>> among;
  // Set: only the events that happened in this building (Event::scope).
  std::optional<std::string> building;
  ReadOptions read;
  // Page after this (valid time, seq); unset: from the start of the window.
  std::optional<std::pair<TimeNs, int64_t>> after;
  // Set: the events with a greater sequence number, in sequence order (a watcher's catch-up),
  // supersession records and superseded events included; `after` is then ignored.
  std::optional<int64_t> after_seq;
  // Also the events superseded by corrections, and their supersession records.
  bool include_superseded = false;
  int limit = 100;
};

struct EventPage {
  std::vector<Event> events;  // by valid time, then sequence number
  // Where the next page starts (its first event's (valid time, seq) follows these); unset on
  // the last page.
  std::optional<std::pair<TimeNs, int64_t>> next;
};

struct RelationQuery {
  std::string entity_id;               // subject or object; empty: any
  std::vector<std::string> relations;  // empty: any
  Interval window;                     // assertions whose valid interval overlaps it
  ReadOptions read;
  bool include_retracted = false;
  std::string after_id;
  int limit = 100;
  // Only assertions whose subject or object belongs to (some version of) this building, or is
  // it; unset: all.
  std::optional<std::string> building;
};

struct RelationPage {
  std::vector<RelationAssertion> assertions;
  std::string next_after_id;
};

// Ingest (ingest/): mapping workers' sessions and the maps they upload in chunks.
struct WorkerSession {
  std::string id;
  std::string worker_id;
  std::string robot_id;
  std::string map_frame;
  int64_t last_seq = 0;  // the last sequence number applied (0 before the first)
  TimeNs registered = 0;
};

struct MapHeader {
  std::string frame_id;
  Pose sensor_pose;
  TimeNs acquisition_time = 0;
  int64_t point_count = 0;
  int32_t chunk_count = 0;
  bool has_normals = false;
  bool has_intensity = false;
  bool has_labels = false;
  uint32_t crc32 = 0;
  std::string label;
};

// A chunk as stored: the arrays as they came (packed little-endian), and what the upload holds
// with it (checked by ingest/).
struct MapChunkRecord {
  std::string session_id;
  int64_t seq = 0;
  std::string upload_id;
  int32_t index = 0;
  std::optional<MapHeader> header;  // chunk 0
  std::string xyz, normals, intensity, labels;
  int64_t points = 0;
  uint32_t crc32 = 0;          // of this chunk's arrays
  int64_t points_so_far = 0;   // with this chunk
  uint32_t crc_so_far = 0;     // CRC-32 of the upload's arrays up to this chunk
  std::string commit_map_id;   // set on the last chunk: the map it commits
};

// What a chunk did (also for a duplicate, which writes nothing).
struct ChunkResult {
  int64_t seq = 0;
  std::string upload_id;
  int32_t index = 0;
  int64_t points_received = 0;
  std::string map_id;  // set when the chunk committed the map
  TimeNs record_time = 0;
  bool duplicate = false;
};

struct UploadStatus {
  std::string upload_id;
  MapHeader header;
  int32_t chunks_received = 0;
  int64_t points_received = 0;
  uint32_t crc_so_far = 0;
  std::string map_id;  // set once committed
};

struct MapInfo {
  std::string id;
  std::string session_id;
  std::string worker_id;
  std::string robot_id;
  MapHeader header;
  TimeNs record_time = 0;
  std::vector<std::string> reference_of;  // areas it is the reference map of now
};

struct MapQuery {
  std::string session_id;  // empty: any
  ReadOptions read;
  int64_t after_key = 0;   // page after this (maps are listed in commit order)
  int limit = 100;
};

struct MapPage {
  std::vector<MapInfo> maps;
  int64_t next_after_key = 0;  // 0 on the last page
};

// An OPI report as the store keeps it: the entity it creates (or the new version of the one it
// is merged into), the observation, and what the monitor derived from its arrival.
struct OpiRecord {
  std::string session_id;
  int64_t seq = 0;
  Entity entity;           // with its shape: the convex hull of the points
  bool merged = false;     // entity.id exists: a new version valid from `observed`
  std::string label;
  float confidence = 0;
  TimeNs observed = 0;
  Pose sensor_pose;
  std::string xyz;         // the points, packed float32 (into the points file)
  std::string scan_map_id;
  uint32_t content_crc = 0;  // of label, observed and points: a retry must match it
  DerivedFacts derived;
};

struct OpiResult {
  int64_t seq = 0;
  std::string entity_id;
  bool merged = false;
  int32_t observations = 0;  // of the entity, with this one
  TimeNs record_time = 0;
  bool duplicate = false;    // applied before: nothing written
};

// One change of a ChangeSet to an entity.
struct EntityChange {
  enum class Kind { kCreate, kUpdate, kDelete };
  Kind kind = Kind::kCreate;
  // kCreate: the entity, as CreateEntity takes it. kUpdate: the new version's content (concept,
  // label, attributes, shape; the id names the entity, whose building_id it must repeat: the
  // building is fixed at creation). kDelete: only the id counts.
  Entity entity;
  // kUpdate, kDelete: refused with ABORTED unless the entity's newest version (record.version)
  // is this one, so that a change computed from a read does not overwrite a change made since.
  // 0: whatever version.
  int64_t expected_version = 0;
};

// Changes written together in one transaction: all or nothing. The order within: the
// retractions, the entities' changes in the order given, then the relations (they may name the
// created entities, and end when a deleted one ends); a deletion is checked last, against the
// facts as the set leaves them (as DeleteEntity: nothing after it, no members left).
struct ChangeSet {
  TimeNs valid_from = kTimeMax;  // of every entity change; kTimeMax: the record time
  std::vector<EntityChange> entities;
  std::vector<std::string> retractions;     // assertion ids, as RetractRelation takes them
  std::vector<RelationAssertion> relations;  // as AssertRelation (an attachment: offset set)
};

// What a ChangeSet wrote, in the order given.
struct ChangeSetResult {
  std::vector<EntityVersion> entities;  // the new versions (a tombstone for a deletion)
  std::vector<RelationAssertion> relations;
  TimeNs record_time = 0;
};

struct Observation {
  std::string session_id;
  int64_t seq = 0;
  std::string label;
  float confidence = 0;
  TimeNs observed = 0;
  Pose sensor_pose;
  int64_t points = 0;
  std::string scan_map_id;
  TimeNs record_time = 0;
};

class Store {
 public:
  virtual ~Store() = default;

  // The ontology's extensions, oldest first (versions 1, 2, ...).
  virtual absl::StatusOr<std::vector<OntologyChange>> ListOntologyChanges(ReadOptions read) = 0;
  // Appends one extension; returns it with its version and record time.
  virtual absl::StatusOr<OntologyChange> AppendOntologyChange(std::string definition) = 0;

  // Creates an entity valid from `valid_from` (kTimeMax: the record time). ALREADY_EXISTS when
  // the id was ever used (ids are not reused after a delete).
  virtual absl::StatusOr<EntityVersion> CreateEntity(const Entity& entity, TimeNs valid_from) = 0;

  // Appends a new version of an entity: `update` is applied to a copy of the version holding at
  // `valid_from` (kTimeMax: the record time) and may refuse with a status. NOT_FOUND for an
  // unknown id or one deleted then; FAILED_PRECONDITION for a valid_from before the entity's
  // creation.
  virtual absl::StatusOr<EntityVersion> UpdateEntity(
      const std::string& id, TimeNs valid_from,
      const std::function<absl::Status(Entity&)>& update) = 0;
  // UpdateEntity with what the monitor derived from the change, in the same transaction (an
  // entity that moves to another building: its relations with the entities of the one it
  // leaves end, those with the one it enters begin).
  virtual absl::StatusOr<EntityVersion> UpdateEntity(
      const std::string& id, TimeNs valid_from,
      const std::function<absl::Status(Entity&)>& update, const DerivedFacts& derived) = 0;

  // The entity existed from `valid_from` after all, earlier than recorded: appends a version
  // from then with the content of its first version (reads as of before see the old
  // beginning), with what the monitor derived from the change. FAILED_PRECONDITION for a time
  // not before it exists now (its beginning is only moved back); NOT_FOUND for an unknown id.
  virtual absl::StatusOr<EntityVersion> CorrectValidFrom(const std::string& id,
                                                         TimeNs valid_from,
                                                         const DerivedFacts& derived) = 0;

  // Appends a tombstone valid from `valid_from`. NOT_FOUND as for UpdateEntity.
  virtual absl::StatusOr<EntityVersion> DeleteEntity(const std::string& id, TimeNs valid_from) = 0;

  // The version holding at valid time `valid_time` as of `read`. NOT_FOUND for an unknown id, a
  // time before its creation, or a tombstone (the message says which).
  virtual absl::StatusOr<EntityVersion> GetEntity(const std::string& id, TimeNs valid_time,
                                                  ReadOptions read) = 0;

  virtual absl::StatusOr<EntityPage> ListEntities(const EntityQuery& query) = 0;

  // Every version of an entity as of `read`, in record order, tombstones included.
  virtual absl::StatusOr<std::vector<EntityVersion>> EntityHistory(const std::string& id,
                                                                   ReadOptions read) = 0;

  // Appends a batch of samples, with what was derived from them, atomically and returns its
  // record time. NOT_FOUND for an unknown entity (of a sample or a derived fact);
  // FAILED_PRECONDITION for a deleted one, or, without `correction`, for a sample not newer than
  // the entity's newest stored one. \pre valid times increase per entity in the batch.
  virtual absl::StatusOr<TimeNs> AppendPoses(const PoseBatch& batch) = 0;

  // Appends a batch of joint values, with what was derived from them, atomically and returns
  // its record time. NOT_FOUND for an unknown entity; FAILED_PRECONDITION for a deleted one or a
  // value not newer than the entity's newest stored one. \pre valid times increase per entity.
  virtual absl::StatusOr<TimeNs> AppendJointValues(const JointBatch& batch) = 0;

  // Values with valid time in [begin, end), ascending. NOT_FOUND for an unknown entity.
  virtual absl::StatusOr<JointPage> ListJointValues(const JointQuery& query) = 0;

  // The events of `query`, by valid time then sequence number (by sequence number with
  // after_seq).
  virtual absl::StatusOr<EventPage> ListEvents(const EventQuery& query) = 0;

  // The greatest event sequence number (0 when there are none).
  virtual absl::StatusOr<int64_t> LatestEventSeq() = 0;

  // The relation changes of the pair (either order given; subject and object as stored) with
  // valid time before `until`, oldest first, as of `read` (superseded ones left out).
  virtual absl::StatusOr<std::vector<RelationChange>> RelationChanges(const std::string& a,
                                                                      const std::string& b,
                                                                      TimeNs until,
                                                                      ReadOptions read) = 0;

  // Every relation change of the entity with any other (it as subject or object), with valid
  // time before `until`, oldest first, as of `read`. NOT_FOUND for an unknown entity.
  virtual absl::StatusOr<std::vector<RelationChange>> RelationChangesOf(const std::string& entity,
                                                                        TimeNs until,
                                                                        ReadOptions read) = 0;

  // The newest monitor checkpoint (DerivedFacts::checkpoint, WriteCheckpoint); nullopt when
  // none was written. Checkpoints are derived state, not facts: older ones are dropped.
  virtual absl::StatusOr<std::optional<Checkpoint>> LatestCheckpoint() = 0;
  // Writes a checkpoint in a transaction of its own and returns its record time.
  virtual absl::StatusOr<TimeNs> WriteCheckpoint(std::string state) = 0;

  // NOT_FOUND for an unknown entity.
  virtual absl::StatusOr<PoseNeighbours> GetPoseNeighbours(const std::string& entity_id, TimeNs t,
                                                           ReadOptions read) = 0;

  // Samples with valid time in [begin, end), ascending; the latest record of each valid time.
  virtual absl::StatusOr<PosePage> ListPoses(const PoseQuery& query) = 0;

  // Appends an assertion (with its attachment, when set) and what was derived from it (an
  // attachment moves its subject). ALREADY_EXISTS for a used id; NOT_FOUND for an unknown
  // subject or object; FAILED_PRECONDITION for one deleted before the interval begins.
  virtual absl::StatusOr<RelationAssertion> AssertRelation(const RelationAssertion& assertion,
                                                           const DerivedFacts& derived) = 0;

  // Applies a ChangeSet in one transaction: all or nothing. Each change fails as its own
  // method would (CreateEntity, UpdateEntity, DeleteEntity, RetractRelation, AssertRelation);
  // errors name the change by its place: "entities[i]: ", "retractions[i]: ",
  // "relations[i]: ".
  virtual absl::StatusOr<ChangeSetResult> ApplyChanges(const ChangeSet& changes) = 0;

  // Retracts an assertion (a tombstone; history keeps it). NOT_FOUND for an unknown id,
  // FAILED_PRECONDITION for one already retracted. Returns the record time.
  virtual absl::StatusOr<TimeNs> RetractRelation(const std::string& id) = 0;

  virtual absl::StatusOr<RelationPage> ListRelations(const RelationQuery& query) = 0;

  // Ingest. The open session of `worker_id` when `robot_id` and `map_frame` are the same, else
  // a new one (the record time stamps it).
  virtual absl::StatusOr<WorkerSession> RegisterWorker(const std::string& worker_id,
                                                       const std::string& robot_id,
                                                       const std::string& map_frame) = 0;
  // NOT_FOUND for an unknown session.
  virtual absl::StatusOr<WorkerSession> GetSession(const std::string& session_id) = 0;
  // Stores a chunk (and, with commit_map_id, commits its map) atomically with its session's
  // sequence number. A seq the session applied already writes nothing and returns what that
  // message did (duplicate set; FAILED_PRECONDITION when it was not a chunk of this upload).
  // NOT_FOUND for an unknown session or upload; FAILED_PRECONDITION for a gap in the sequence
  // (naming the expected number), a chunk out of order (naming the expected index), an upload
  // committed already; ALREADY_EXISTS for chunk 0 of an upload id the session used.
  virtual absl::StatusOr<ChunkResult> AppendMapChunk(const MapChunkRecord& chunk) = 0;
  // NOT_FOUND for an unknown session or upload.
  virtual absl::StatusOr<UploadStatus> GetUpload(const std::string& session_id,
                                                 const std::string& upload_id) = 0;
  // NOT_FOUND for an unknown map.
  virtual absl::StatusOr<MapInfo> GetMap(const std::string& map_id, ReadOptions read) = 0;
  // The map's chunks in order, each to `chunk`; stops at the first error `chunk` returns.
  virtual absl::Status ReadMapChunks(
      const std::string& map_id,
      const std::function<absl::Status(const MapChunkRecord&)>& chunk) = 0;
  virtual absl::StatusOr<MapPage> ListMaps(const MapQuery& query) = 0;
  // Marks the map as the reference of the area (an entity). NOT_FOUND for either.
  virtual absl::StatusOr<MapInfo> SetReferenceMap(const std::string& map_id,
                                                  const std::string& area_id) = 0;
  // The area's reference map as of `read`. NOT_FOUND for an unknown area or one without.
  virtual absl::StatusOr<MapInfo> GetReferenceMap(const std::string& area_id,
                                                  ReadOptions read) = 0;
  // Applies OPI reports atomically, in order, each with its session's sequence number (as
  // AppendMapChunk: a retry answers what it did, a gap is FAILED_PRECONDITION). ALREADY_EXISTS
  // for a new entity's id in use, NOT_FOUND for a merge into an unknown one.
  virtual absl::StatusOr<std::vector<OpiResult>> AppendOpiReports(
      const std::vector<OpiRecord>& reports) = 0;
  // The observations of an entity, oldest first. NOT_FOUND for an unknown entity.
  virtual absl::StatusOr<std::vector<Observation>> ListObservations(
      const std::string& entity_id) = 0;

  // A secret of this store: 32 random bytes made when the store was first opened and kept
  // with it, never shown to clients. The server authenticates its page tokens with it, so that
  // a token stays valid across restarts and one edited, or issued for another store, is not.
  virtual absl::StatusOr<std::string> PageTokenKey() = 0;
};

}  // namespace qstrr::ontology

#endif  // QSTRR_ONTOLOGY_STORE_H_
