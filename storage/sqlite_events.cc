// What the monitor derives from pose samples: relation changes and events (schema v3), written
// in the samples' transaction (sqlite_poses.cc calls WriteDerived) and read by window and pair.
#include "absl/container/flat_hash_map.h"
#include "absl/strings/str_cat.h"
#include "storage/sqlite_internal.h"
#include "storage/sqlite_store.h"

namespace qstrr::storage {

using ontology::TimeNs;

namespace internal {

absl::Status WriteCheckpoint(Connection& db, absl::string_view state, TimeNs record_time) {
  auto drop = db.Prepare("DELETE FROM monitor_checkpoints WHERE record_time < ?1");
  if (!drop.ok()) return drop.status();
  (*drop)->Bind(1, record_time);
  if (auto s = (*drop)->Run(); !s.ok()) return s;
  auto insert = db.Prepare(
      "INSERT OR REPLACE INTO monitor_checkpoints(record_time, state) VALUES (?1, ?2)");
  if (!insert.ok()) return insert.status();
  (*insert)->Bind(1, record_time).BindBlob(2, state);
  return (*insert)->Run();
}

absl::Status WriteDerived(Connection& db, const ontology::DerivedFacts& derived,
                          TimeNs record_time) {
  absl::flat_hash_map<std::string, int64_t> keys;
  auto key_of = [&](const std::string& id) -> absl::StatusOr<int64_t> {
    auto it = keys.find(id);
    if (it != keys.end()) return it->second;
    auto key = EntityKey(db, id, ontology::kTimeMax);
    if (!key.ok()) return key.status();
    keys.emplace(id, *key);
    return *key;
  };
  if (!derived.superseded.empty()) {
    // The live facts of the pair after the instant, each marked by a record of its own.
    auto changes = db.Prepare(
        "INSERT INTO relation_changes(subject_key, object_key, relation, valid_time, "
        "record_time, supersedes) "
        "SELECT c.subject_key, c.object_key, c.relation, c.valid_time, ?4, c.seq "
        "FROM relation_changes c WHERE ((c.subject_key = ?1 AND c.object_key = ?2) OR "
        "(c.subject_key = ?2 AND c.object_key = ?1)) AND c.valid_time > ?3 "
        "AND c.supersedes IS NULL AND NOT EXISTS ("
        "  SELECT 1 FROM relation_changes r WHERE r.supersedes = c.seq) ORDER BY c.seq");
    if (!changes.ok()) return changes.status();
    auto events = db.Prepare(
        "INSERT INTO events(type, subject_key, object_key, valid_time, record_time, supersedes, "
        "building) "
        "SELECT e.type, e.subject_key, e.object_key, e.valid_time, ?4, e.seq, e.building "
        "FROM events e WHERE ((e.subject_key = ?1 AND e.object_key = ?2) OR "
        "(e.subject_key = ?2 AND e.object_key = ?1)) AND e.valid_time > ?3 "
        "AND e.supersedes IS NULL AND NOT EXISTS ("
        "  SELECT 1 FROM events r WHERE r.supersedes = e.seq) ORDER BY e.valid_time, e.seq");
    if (!events.ok()) return events.status();
    for (const ontology::Supersession& p : derived.superseded) {
      auto s = key_of(p.subject);
      if (!s.ok()) return s.status();
      auto o = key_of(p.object);
      if (!o.ok()) return o.status();
      for (Statement* stmt : {changes->get(), events->get()}) {
        stmt->Bind(1, *s).Bind(2, *o).Bind(3, p.after).Bind(4, record_time);
        if (auto r = stmt->Run(); !r.ok()) return r;
        stmt->Reset();
      }
    }
  }
  if (!derived.changes.empty()) {
    auto insert = db.Prepare(
        "INSERT INTO relation_changes(subject_key, object_key, relation, valid_time, "
        "record_time) VALUES (?1, ?2, ?3, ?4, ?5)");
    if (!insert.ok()) return insert.status();
    for (const ontology::RelationChange& c : derived.changes) {
      auto s = key_of(c.subject);
      if (!s.ok()) return s.status();
      auto o = key_of(c.object);
      if (!o.ok()) return o.status();
      (*insert)->Bind(1, *s).Bind(2, *o).Bind(3, c.relation).Bind(4, c.valid_time);
      (*insert)->Bind(5, record_time);
      if (auto r = (*insert)->Run(); !r.ok()) return r;
      (*insert)->Reset();
    }
  }
  if (derived.checkpoint) {
    if (auto s = WriteCheckpoint(db, *derived.checkpoint, record_time); !s.ok()) return s;
  }
  if (!derived.events.empty()) {
    auto insert = db.Prepare(
        "INSERT INTO events(type, subject_key, object_key, valid_time, record_time, building) "
        "VALUES (?1, ?2, ?3, ?4, ?5, ?6)");
    if (!insert.ok()) return insert.status();
    for (const ontology::Event& e : derived.events) {
      auto s = key_of(e.subject);
      if (!s.ok()) return s.status();
      auto o = key_of(e.object);
      if (!o.ok()) return o.status();
      (*insert)->Bind(1, e.type).Bind(2, *s).Bind(3, *o).Bind(4, e.valid_time);
      (*insert)->Bind(5, record_time).Bind(6, e.scope);
      if (auto r = (*insert)->Run(); !r.ok()) return r;
      (*insert)->Reset();
    }
  }
  return absl::OkStatus();
}

}  // namespace internal

absl::StatusOr<ontology::EventPage> SqliteStore::ListEvents(const ontology::EventQuery& q) {
  ontology::EventPage page;
  absl::Status s = Read([&](Connection& db) -> absl::Status {
    std::optional<int64_t> entity_key;
    if (!q.entity_id.empty()) {
      auto key = internal::EntityKey(db, q.entity_id, q.read.as_of);
      if (!key.ok()) return key.status();
      entity_key = *key;
    }
    // Two orders, two statements, so that each walks an index in its order and stops at the
    // page's end (one statement ordering by a CASE sorted every event of the window each page):
    // by seq for a watcher's catch-up, by (valid time, seq) from the page's cursor otherwise.
#define QSTRR_EVENT_FILTERS                                                                   \
  "SELECT e.seq, e.type, s.id, o.id, e.valid_time, e.record_time, e.supersedes, e.building " \
  "FROM events e JOIN entities s ON s.key = e.subject_key "                                   \
  "JOIN entities o ON o.key = e.object_key "                                                  \
  "WHERE e.record_time <= ?1 "                                                                \
  "AND (?11 OR (e.supersedes IS NULL AND NOT EXISTS ("                                        \
  "  SELECT 1 FROM events r WHERE r.supersedes = e.seq AND r.record_time <= ?1))) "           \
  "AND (?4 IS NULL OR e.subject_key = ?4 OR e.object_key = ?4) "                              \
  "AND (?5 IS NULL OR e.type IN (SELECT value FROM json_each(?5))) "                          \
  "AND (?10 IS NULL OR s.id IN (SELECT value FROM json_each(?10)) "                           \
  "     OR o.id IN (SELECT value FROM json_each(?10))) "                                   \
  "AND (?12 IS NULL OR e.building = ?12) "
    // (`+`: the window is checked, not walked, when walking by seq.)
    static constexpr const char* kBySeq =
        QSTRR_EVENT_FILTERS "AND +e.valid_time >= ?2 AND +e.valid_time < ?3 "
                            "AND e.seq > ?9 ORDER BY e.seq LIMIT ?8";
    static constexpr const char* kByValidTime =
        QSTRR_EVENT_FILTERS "AND e.valid_time >= ?2 AND e.valid_time < ?3 "
                            "AND (e.valid_time, e.seq) > (?6, ?7) "
                            "ORDER BY e.valid_time, e.seq LIMIT ?8";
#undef QSTRR_EVENT_FILTERS
    auto stmt = db.Prepare(q.after_seq ? kBySeq : kByValidTime);
    if (!stmt.ok()) return stmt.status();
    (*stmt)->Bind(1, q.read.as_of).Bind(2, q.window.begin).Bind(3, q.window.EndOrMax());
    (*stmt)->Bind(4, entity_key);
    if (q.types.empty()) {
      (*stmt)->BindNull(5);
    } else {
      (*stmt)->Bind(5, internal::JsonNames(q.types));
    }
    (*stmt)->Bind(6, q.after ? q.after->first : ontology::kTimeMin);
    (*stmt)->Bind(7, q.after ? q.after->second : int64_t{-1});
    (*stmt)->Bind(8, int64_t{q.limit} + 1);
    (*stmt)->Bind(9, q.after_seq);
    if (q.among) {
      (*stmt)->Bind(10, internal::JsonNames(*q.among));
    } else {
      (*stmt)->BindNull(10);
    }
    (*stmt)->Bind(11, int64_t{q.include_superseded || q.after_seq.has_value()});
    if (q.building) {
      (*stmt)->Bind(12, *q.building);
    } else {
      (*stmt)->BindNull(12);
    }
    return internal::ForEachRow(**stmt, [&](Statement& row) -> absl::StatusOr<bool> {
      if (static_cast<int>(page.events.size()) == q.limit) {
        page.next = std::make_pair(page.events.back().valid_time, page.events.back().seq);
        return false;
      }
      ontology::Event e;
      e.seq = row.Int(0);
      e.type = row.Text(1);
      e.subject = row.Text(2);
      e.object = row.Text(3);
      e.valid_time = row.Int(4);
      e.record_time = row.Int(5);
      if (!row.IsNull(6)) e.supersedes = row.Int(6);
      e.scope = row.Text(7);
      page.events.push_back(std::move(e));
      return true;
    });
  });
  if (!s.ok()) return s;
  return page;
}

absl::StatusOr<std::optional<ontology::Checkpoint>> SqliteStore::LatestCheckpoint() {
  std::optional<ontology::Checkpoint> out;
  absl::Status s = Read([&](Connection& db) -> absl::Status {
    auto stmt = db.Prepare(
        "SELECT record_time, state FROM monitor_checkpoints ORDER BY record_time DESC LIMIT 1");
    if (!stmt.ok()) return stmt.status();
    return internal::ForEachRow(**stmt, [&](Statement& row) -> absl::StatusOr<bool> {
      out = ontology::Checkpoint{row.Int(0), std::string(row.Blob(1))};
      return false;
    });
  });
  if (!s.ok()) return s;
  return out;
}

absl::StatusOr<TimeNs> SqliteStore::WriteCheckpoint(std::string state) {
  TimeNs written = 0;
  absl::Status s = Write([&](Connection& db, TimeNs record_time) -> absl::Status {
    written = record_time;
    return internal::WriteCheckpoint(db, state, record_time);
  });
  if (!s.ok()) return s;
  return written;
}

absl::StatusOr<int64_t> SqliteStore::LatestEventSeq() {
  int64_t seq = 0;
  absl::Status s = Read([&](Connection& db) -> absl::Status {
    auto stmt = db.Prepare("SELECT coalesce(max(seq), 0) FROM events");
    if (!stmt.ok()) return stmt.status();
    return internal::ForEachRow(**stmt, [&](Statement& row) -> absl::StatusOr<bool> {
      seq = row.Int(0);
      return false;
    });
  });
  if (!s.ok()) return s;
  return seq;
}

namespace {

// The relation changes of entity key `a` with `b` (any partner when b is unset).
absl::Status ReadChanges(Connection& db, int64_t a, std::optional<int64_t> b, TimeNs until,
                         TimeNs as_of, std::vector<ontology::RelationChange>* out) {
  auto stmt = db.Prepare(
      "SELECT c.seq, s.id, o.id, c.relation, c.valid_time, c.record_time "
      "FROM relation_changes c JOIN entities s ON s.key = c.subject_key "
      "JOIN entities o ON o.key = c.object_key "
      "WHERE c.record_time <= ?1 AND c.valid_time < ?4 AND c.supersedes IS NULL "
      "AND NOT EXISTS (SELECT 1 FROM relation_changes r WHERE r.supersedes = c.seq "
      "  AND r.record_time <= ?1) AND "
      "((c.subject_key = ?2 AND (?3 IS NULL OR c.object_key = ?3)) OR "
      " (c.object_key = ?2 AND (?3 IS NULL OR c.subject_key = ?3))) "
      "ORDER BY c.valid_time, c.seq");
  if (!stmt.ok()) return stmt.status();
  (*stmt)->Bind(1, as_of).Bind(2, a).Bind(3, b).Bind(4, until);
  return internal::ForEachRow(**stmt, [&](Statement& row) -> absl::StatusOr<bool> {
    ontology::RelationChange c;
    c.seq = row.Int(0);
    c.subject = row.Text(1);
    c.object = row.Text(2);
    c.relation = row.Text(3);
    c.valid_time = row.Int(4);
    c.record_time = row.Int(5);
    out->push_back(std::move(c));
    return true;
  });
}

}  // namespace

absl::StatusOr<std::vector<ontology::RelationChange>> SqliteStore::RelationChanges(
    const std::string& a, const std::string& b, TimeNs until, ontology::ReadOptions read) {
  std::vector<ontology::RelationChange> out;
  absl::Status s = Read([&](Connection& db) -> absl::Status {
    auto ka = internal::EntityKey(db, a, read.as_of);
    if (!ka.ok()) return ka.status();
    auto kb = internal::EntityKey(db, b, read.as_of);
    if (!kb.ok()) return kb.status();
    return ReadChanges(db, *ka, *kb, until, read.as_of, &out);
  });
  if (!s.ok()) return s;
  return out;
}

absl::StatusOr<std::vector<ontology::RelationChange>> SqliteStore::RelationChangesOf(
    const std::string& entity, TimeNs until, ontology::ReadOptions read) {
  std::vector<ontology::RelationChange> out;
  absl::Status s = Read([&](Connection& db) -> absl::Status {
    auto key = internal::EntityKey(db, entity, read.as_of);
    if (!key.ok()) return key.status();
    return ReadChanges(db, *key, std::nullopt, until, read.as_of, &out);
  });
  if (!s.ok()) return s;
  return out;
}

}  // namespace qstrr::storage
