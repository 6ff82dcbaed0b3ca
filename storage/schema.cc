#include "storage/schema.h"

#include "absl/strings/str_cat.h"

namespace qstrr::storage {
namespace {

// Migration i takes the schema from version i to version i + 1. Never edit one that has
// shipped: append a new one.
//
// Every table is append-only. Times are int64 nanoseconds since the Unix epoch (UTC).
constexpr const char* kMigrations[] = {
    // 0 -> 1: the instance base and the ontology's extensions.
    R"sql(
CREATE TABLE store_meta(
  key TEXT PRIMARY KEY,
  value INTEGER NOT NULL) WITHOUT ROWID;
INSERT INTO store_meta(key, value) VALUES ('last_record_time', 0);

CREATE TABLE ontology_changes(
  version INTEGER PRIMARY KEY,
  record_time INTEGER NOT NULL,
  definition TEXT NOT NULL);

CREATE TABLE entities(
  key INTEGER PRIMARY KEY,
  id TEXT NOT NULL UNIQUE,
  record_time INTEGER NOT NULL);

CREATE TABLE entity_versions(
  entity_key INTEGER NOT NULL REFERENCES entities(key),
  version INTEGER NOT NULL,
  valid_from INTEGER NOT NULL,
  record_time INTEGER NOT NULL,
  deleted INTEGER NOT NULL,
  concept TEXT NOT NULL,
  label TEXT NOT NULL,
  attributes BLOB NOT NULL,
  shape BLOB NOT NULL,
  PRIMARY KEY(entity_key, version)) WITHOUT ROWID;

CREATE TABLE frames(
  key INTEGER PRIMARY KEY,
  name TEXT NOT NULL UNIQUE);

CREATE TABLE pose_samples(
  entity_key INTEGER NOT NULL REFERENCES entities(key),
  valid_time INTEGER NOT NULL,
  record_time INTEGER NOT NULL,
  frame_key INTEGER NOT NULL REFERENCES frames(key),
  px REAL NOT NULL, py REAL NOT NULL, pz REAL NOT NULL,
  qw REAL NOT NULL, qx REAL NOT NULL, qy REAL NOT NULL, qz REAL NOT NULL,
  PRIMARY KEY(entity_key, valid_time, record_time)) WITHOUT ROWID;

CREATE TABLE relation_assertions(
  key INTEGER PRIMARY KEY,
  id TEXT NOT NULL UNIQUE,
  subject_key INTEGER NOT NULL REFERENCES entities(key),
  relation TEXT NOT NULL,
  object_key INTEGER NOT NULL REFERENCES entities(key),
  valid_begin INTEGER NOT NULL,
  valid_end INTEGER,
  source TEXT NOT NULL,
  record_time INTEGER NOT NULL);

CREATE TABLE relation_retractions(
  assertion_key INTEGER PRIMARY KEY REFERENCES relation_assertions(key),
  record_time INTEGER NOT NULL);
)sql",
    // 1 -> 2: relation assertions by entity, for ListRelations filtered by an entity.
    R"sql(
CREATE INDEX relation_assertions_by_subject ON relation_assertions(subject_key);
CREATE INDEX relation_assertions_by_object ON relation_assertions(object_key);
)sql",
    // 2 -> 3: what the monitor derives from pose samples, written in the samples' transaction
    // (their record time is the provenance): relation changes ("from valid_time on, subject is
    // relation to object") and events, each with a store-wide sequence number.
    R"sql(
CREATE TABLE relation_changes(
  seq INTEGER PRIMARY KEY,
  subject_key INTEGER NOT NULL REFERENCES entities(key),
  object_key INTEGER NOT NULL REFERENCES entities(key),
  relation TEXT NOT NULL,
  valid_time INTEGER NOT NULL,
  record_time INTEGER NOT NULL);
CREATE INDEX relation_changes_by_pair ON relation_changes(subject_key, object_key, valid_time);

CREATE TABLE events(
  seq INTEGER PRIMARY KEY,
  type TEXT NOT NULL,
  subject_key INTEGER NOT NULL REFERENCES entities(key),
  object_key INTEGER NOT NULL REFERENCES entities(key),
  valid_time INTEGER NOT NULL,
  record_time INTEGER NOT NULL);
CREATE INDEX events_by_valid_time ON events(valid_time);
CREATE INDEX events_by_subject ON events(subject_key, valid_time);
CREATE INDEX events_by_object ON events(object_key, valid_time);
)sql",
    // 3 -> 4: corrections of past samples supersede derived facts: a supersession record is a
    // row that repeats the superseded one and names its seq.
    R"sql(
ALTER TABLE relation_changes ADD COLUMN supersedes INTEGER REFERENCES relation_changes(seq);
ALTER TABLE events ADD COLUMN supersedes INTEGER REFERENCES events(seq);
CREATE INDEX relation_changes_superseded ON relation_changes(supersedes)
  WHERE supersedes IS NOT NULL;
CREATE INDEX events_superseded ON events(supersedes) WHERE supersedes IS NOT NULL;
)sql",
    // 4 -> 5: attachments (the offset and axis of an attachment relation's assertion) and the
    // values of their joints over time.
    R"sql(
CREATE TABLE attachments(
  assertion_key INTEGER PRIMARY KEY REFERENCES relation_assertions(key),
  px REAL NOT NULL, py REAL NOT NULL, pz REAL NOT NULL,
  qw REAL NOT NULL, qx REAL NOT NULL, qy REAL NOT NULL, qz REAL NOT NULL,
  ax REAL, ay REAL, az REAL);

CREATE TABLE joint_values(
  entity_key INTEGER NOT NULL REFERENCES entities(key),
  valid_time INTEGER NOT NULL,
  record_time INTEGER NOT NULL,
  value REAL NOT NULL,
  PRIMARY KEY(entity_key, valid_time, record_time)) WITHOUT ROWID;
)sql",
    // 5 -> 6: ingest from mapping workers: sessions and the messages they applied (by per-session
    // sequence number), map uploads with their chunks (the points in the points file, see
    // sqlite_ingest.cc), committed maps and the reference maps of areas.
    R"sql(
CREATE TABLE worker_sessions(
  key INTEGER PRIMARY KEY,
  id TEXT NOT NULL UNIQUE,
  worker_id TEXT NOT NULL,
  robot_id TEXT NOT NULL,
  map_frame TEXT NOT NULL,
  record_time INTEGER NOT NULL);
CREATE INDEX worker_sessions_by_worker ON worker_sessions(worker_id, key);

CREATE TABLE session_messages(
  session_key INTEGER NOT NULL REFERENCES worker_sessions(key),
  seq INTEGER NOT NULL,
  kind TEXT NOT NULL,
  ref_key INTEGER NOT NULL,
  record_time INTEGER NOT NULL,
  PRIMARY KEY(session_key, seq)) WITHOUT ROWID;

CREATE TABLE map_uploads(
  key INTEGER PRIMARY KEY,
  session_key INTEGER NOT NULL REFERENCES worker_sessions(key),
  upload_id TEXT NOT NULL,
  frame_id TEXT NOT NULL,
  px REAL NOT NULL, py REAL NOT NULL, pz REAL NOT NULL,
  qw REAL NOT NULL, qx REAL NOT NULL, qy REAL NOT NULL, qz REAL NOT NULL,
  acquisition_time INTEGER NOT NULL,
  point_count INTEGER NOT NULL,
  chunk_count INTEGER NOT NULL,
  flags INTEGER NOT NULL,
  crc32 INTEGER NOT NULL,
  label TEXT NOT NULL,
  record_time INTEGER NOT NULL,
  UNIQUE(session_key, upload_id));

CREATE TABLE map_chunks(
  upload_key INTEGER NOT NULL REFERENCES map_uploads(key),
  idx INTEGER NOT NULL,
  points INTEGER NOT NULL,
  points_so_far INTEGER NOT NULL,
  crc32 INTEGER NOT NULL,
  crc_so_far INTEGER NOT NULL,
  -- The arrays, one after the other, at blob_offset in the points file beside the database.
  blob_offset INTEGER NOT NULL,
  xyz_bytes INTEGER NOT NULL,
  normals_bytes INTEGER NOT NULL,
  intensity_bytes INTEGER NOT NULL,
  labels_bytes INTEGER NOT NULL,
  record_time INTEGER NOT NULL,
  UNIQUE(upload_key, idx));

CREATE TABLE maps(
  key INTEGER PRIMARY KEY,
  id TEXT NOT NULL UNIQUE,
  upload_key INTEGER NOT NULL UNIQUE REFERENCES map_uploads(key),
  last_chunk INTEGER NOT NULL,
  record_time INTEGER NOT NULL);

CREATE TABLE map_references(
  seq INTEGER PRIMARY KEY,
  map_key INTEGER NOT NULL REFERENCES maps(key),
  area_key INTEGER NOT NULL REFERENCES entities(key),
  record_time INTEGER NOT NULL);
CREATE INDEX map_references_by_area ON map_references(area_key, seq);
CREATE INDEX map_references_by_map ON map_references(map_key);

CREATE TABLE opi_observations(
  key INTEGER PRIMARY KEY,
  entity_key INTEGER NOT NULL REFERENCES entities(key),
  session_key INTEGER NOT NULL REFERENCES worker_sessions(key),
  seq INTEGER NOT NULL,
  label TEXT NOT NULL,
  confidence REAL NOT NULL,
  observed INTEGER NOT NULL,
  px REAL NOT NULL, py REAL NOT NULL, pz REAL NOT NULL,
  qw REAL NOT NULL, qx REAL NOT NULL, qy REAL NOT NULL, qz REAL NOT NULL,
  points INTEGER NOT NULL,
  blob_offset INTEGER NOT NULL,
  scan_map_id TEXT NOT NULL,
  content_crc INTEGER NOT NULL,
  merged INTEGER NOT NULL,
  record_time INTEGER NOT NULL);
CREATE INDEX opi_observations_by_entity ON opi_observations(entity_key, key);
)sql",
    // 6 -> 7: the store's secrets (never shown to clients), made here, on the first open by a
    // qstrrd that knows of them: the key of the page tokens' HMAC (Store::PageTokenKey).
    // SQLite's randomblob is its ChaCha20 generator, seeded from the system's randomness.
    R"sql(
CREATE TABLE store_secrets(
  name TEXT PRIMARY KEY,
  value BLOB NOT NULL) WITHOUT ROWID;
INSERT INTO store_secrets(name, value) VALUES ('page_token_key', randomblob(32));
)sql",
    // 7 -> 8: the monitor's checkpoints (derived state: only the newest is kept).
    R"sql(
CREATE TABLE monitor_checkpoints(
  record_time INTEGER PRIMARY KEY,
  state BLOB NOT NULL);
)sql",
    // 8 -> 9: buildings as scopes. Every version names the building its entity belongs to
    // (the id of a Building entity; '' the default building, which existing data joins).
    R"sql(
ALTER TABLE entity_versions ADD COLUMN building TEXT NOT NULL DEFAULT '';
CREATE INDEX entity_versions_by_building ON entity_versions(building, entity_key)
  WHERE building <> '';
)sql",
    // 9 -> 10: a Building's placement on the site (its frame): a pose, NULL for none.
    R"sql(
ALTER TABLE entity_versions ADD COLUMN placement BLOB;
)sql",
    // 10 -> 11: the building an event happened in, which an entity that moves between
    // buildings no longer tells. Events before were of the building of their entities (their
    // newest versions: no entity changed building then), the one of the two that names one
    // (the other is that Building itself, or of it too).
    R"sql(
ALTER TABLE events ADD COLUMN building TEXT NOT NULL DEFAULT '';
UPDATE events SET building = coalesce(
  nullif((SELECT v.building FROM entity_versions v WHERE v.entity_key = events.subject_key
          ORDER BY v.valid_from DESC, v.record_time DESC LIMIT 1), ''),
  nullif((SELECT v.building FROM entity_versions v WHERE v.entity_key = events.object_key
          ORDER BY v.valid_from DESC, v.record_time DESC LIMIT 1), ''),
  '');
)sql",
};

static_assert(sizeof(kMigrations) / sizeof(kMigrations[0]) == kSchemaVersion);

}  // namespace

absl::Status Migrate(Connection& connection, int target) {
  auto version = connection.UserVersion();
  if (!version.ok()) return version.status();
  if (*version > kSchemaVersion) {
    return absl::FailedPreconditionError(absl::StrCat("database schema version ", *version,
                                                      " is newer than this qstrrd (",
                                                      kSchemaVersion, "); use a newer qstrrd"));
  }
  for (int v = *version; v < target; ++v) {
    if (auto s = connection.Exec("BEGIN IMMEDIATE"); !s.ok()) return s;
    absl::Status s = connection.Exec(kMigrations[v]);
    if (s.ok()) s = connection.Exec(absl::StrCat("PRAGMA user_version = ", v + 1));
    if (s.ok()) s = connection.Exec("COMMIT");
    if (!s.ok()) {
      (void)connection.Exec("ROLLBACK");
      return absl::Status(s.code(), absl::StrCat("migrating the schema from version ", v, " to ",
                                                 v + 1, ": ", s.message()));
    }
  }
  return absl::OkStatus();
}

}  // namespace qstrr::storage
