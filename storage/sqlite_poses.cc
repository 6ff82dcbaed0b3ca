// SqliteStore: pose samples. A sample is keyed by (entity, valid time, record time); a
// correction of the past is a new row with a later record time, and a read as of record time r
// takes, for each valid time, the latest row recorded by r.
#include <optional>

#include "absl/container/flat_hash_map.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "storage/sqlite_connection.h"
#include "storage/sqlite_internal.h"
#include "storage/sqlite_store.h"

namespace qstrr::storage {

using ontology::FormatTime;
using ontology::kTimeMax;
using ontology::PoseSample;
using ontology::TimeNs;

namespace {

// What a batch needs to know of each entity it touches.
struct EntityState {
  int64_t key = 0;
  TimeNs exists_from = 0;
  std::optional<TimeNs> deleted_from;
  std::optional<TimeNs> newest;  // the newest valid time stored or added by this batch
};

// `table` holds the entity's timed values (pose_samples, joint_values).
absl::StatusOr<EntityState> LoadEntityState(Connection& db, const std::string& id,
                                            bool correction, absl::string_view table) {
  EntityState state;
  auto key = internal::EntityKey(db, id, kTimeMax);
  if (!key.ok()) return key.status();
  state.key = *key;
  auto deleted = internal::DeletedFrom(db, state.key, kTimeMax);
  if (!deleted.ok()) return deleted.status();
  state.deleted_from = *deleted;
  auto exists = internal::ExistsFrom(db, state.key, kTimeMax);
  if (!exists.ok()) return exists.status();
  state.exists_from = *exists;
  if (!correction) {
    // Prepare caches by the text's address: one constant per table.
    static constexpr const char* kPoses =
        "SELECT MAX(valid_time) FROM pose_samples WHERE entity_key = ?1";
    static constexpr const char* kJoints =
        "SELECT MAX(valid_time) FROM joint_values WHERE entity_key = ?1";
    auto stmt = db.Prepare(table == "joint_values" ? kJoints : kPoses);
    if (!stmt.ok()) return stmt.status();
    (*stmt)->Bind(1, state.key);
    auto row = (*stmt)->Step();
    if (!row.ok()) return row.status();
    if (!(*stmt)->IsNull(0)) state.newest = (*stmt)->Int(0);
  }
  return state;
}

// A value at `valid_time` of the entity in state: not after its deletion, newer than its newest
// (unless a correction); the newest moves on.
absl::Status CheckTime(EntityState& state, absl::string_view field, std::size_t i,
                       const std::string& id, TimeNs valid_time, bool correction) {
  if (valid_time < state.exists_from) {
    return absl::FailedPreconditionError(absl::StrCat(
        field, "[", i, "]: entity '", id, "' exists from ", FormatTime(state.exists_from),
        ", after the value's time ", FormatTime(valid_time),
        " (if it existed earlier, correct its valid_from: EntityService.CorrectValidFrom, "
        "qstrr entity correct-from)"));
  }
  if (state.deleted_from && valid_time >= *state.deleted_from) {
    return absl::FailedPreconditionError(absl::StrCat(
        field, "[", i, "]: entity '", id, "' was deleted at ", FormatTime(*state.deleted_from),
        ", before the value's time ", FormatTime(valid_time)));
  }
  if (correction) return absl::OkStatus();
  if (state.newest && valid_time <= *state.newest) {
    return absl::FailedPreconditionError(absl::StrCat(
        field, "[", i, "]: entity '", id, "' at ", FormatTime(valid_time),
        " is not newer than its newest stored value at ", FormatTime(*state.newest),
        field == "samples" ? " (send it as a correction to change the past)" : ""));
  }
  state.newest = valid_time;
  return absl::OkStatus();
}

absl::StatusOr<int64_t> FrameKey(Connection& db, const std::string& name) {
  auto find = db.Prepare("SELECT key FROM frames WHERE name = ?1");
  if (!find.ok()) return find.status();
  (*find)->Bind(1, name);
  auto row = (*find)->Step();
  if (!row.ok()) return row.status();
  if (*row) return (*find)->Int(0);
  auto insert = db.Prepare("INSERT INTO frames(name) VALUES (?1) RETURNING key");
  if (!insert.ok()) return insert.status();
  (*insert)->Bind(1, name);
  row = (*insert)->Step();
  if (!row.ok()) return row.status();
  int64_t key = (*insert)->Int(0);
  if (auto s = (*insert)->Run(); !s.ok()) return s;
  return key;
}

// Columns: valid_time, record_time, frame name, px, py, pz, qw, qx, qy, qz.
constexpr const char* kSampleColumns =
    "p.valid_time, p.record_time, f.name, p.px, p.py, p.pz, p.qw, p.qx, p.qy, p.qz";

PoseSample ReadSample(const Statement& row, const std::string& entity_id) {
  PoseSample s;
  s.entity_id = entity_id;
  s.valid_time = row.Int(0);
  s.record_time = row.Int(1);
  s.frame_id = row.Text(2);
  s.pose.position = {row.Double(3), row.Double(4), row.Double(5)};
  s.pose.orientation = {row.Double(6), row.Double(7), row.Double(8), row.Double(9)};
  return s;
}

}  // namespace

absl::StatusOr<TimeNs> SqliteStore::AppendPoses(const ontology::PoseBatch& batch) {
  TimeNs committed = 0;
  absl::Status s = Write([&](Connection& db, TimeNs record_time) -> absl::Status {
    absl::flat_hash_map<absl::string_view, EntityState> entities;
    absl::flat_hash_map<absl::string_view, int64_t> frames;
    // Within one record time a second correction of the same sample replaces the first.
    auto insert = db.Prepare(
        batch.correction
            ? "INSERT OR REPLACE INTO pose_samples(entity_key, valid_time, record_time, "
              "frame_key, px, py, pz, qw, qx, qy, qz) "
              "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11)"
            : "INSERT INTO pose_samples(entity_key, valid_time, record_time, frame_key, px, py, "
              "pz, qw, qx, qy, qz) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11)");
    if (!insert.ok()) return insert.status();
    for (size_t i = 0; i < batch.samples.size(); ++i) {
      const PoseSample& sample = batch.samples[i];
      auto it = entities.find(sample.entity_id);
      if (it == entities.end()) {
        auto state = LoadEntityState(db, sample.entity_id, batch.correction, "pose_samples");
        if (!state.ok()) {
          return absl::Status(state.status().code(),
                              absl::StrCat("samples[", i, "]: ", state.status().message()));
        }
        it = entities.emplace(sample.entity_id, *state).first;
      }
      EntityState& state = it->second;
      if (auto c = CheckTime(state, "samples", i, sample.entity_id, sample.valid_time,
                             batch.correction);
          !c.ok()) {
        return c;
      }
      auto frame = frames.find(sample.frame_id);
      if (frame == frames.end()) {
        auto key = FrameKey(db, sample.frame_id);
        if (!key.ok()) return key.status();
        frame = frames.emplace(sample.frame_id, *key).first;
      }
      const auto& p = sample.pose.position;
      const auto& q = sample.pose.orientation;
      Statement& row = **insert;
      row.Bind(1, state.key).Bind(2, sample.valid_time).Bind(3, record_time);
      row.Bind(4, frame->second).Bind(5, p.x).Bind(6, p.y).Bind(7, p.z);
      row.Bind(8, q.w).Bind(9, q.x).Bind(10, q.y).Bind(11, q.z);
      if (auto r = row.Run(); !r.ok()) return r;
      row.Reset();
    }
    if (auto d = internal::WriteDerived(db, batch.derived, record_time); !d.ok()) return d;
    committed = record_time;
    return absl::OkStatus();
  });
  if (!s.ok()) return s;
  return committed;
}

absl::StatusOr<TimeNs> SqliteStore::AppendJointValues(const ontology::JointBatch& batch) {
  TimeNs committed = 0;
  absl::Status s = Write([&](Connection& db, TimeNs record_time) -> absl::Status {
    absl::flat_hash_map<absl::string_view, EntityState> entities;
    auto insert = db.Prepare(
        "INSERT INTO joint_values(entity_key, valid_time, record_time, value) "
        "VALUES (?1, ?2, ?3, ?4)");
    if (!insert.ok()) return insert.status();
    for (size_t i = 0; i < batch.values.size(); ++i) {
      const ontology::JointValue& v = batch.values[i];
      auto it = entities.find(v.entity_id);
      if (it == entities.end()) {
        auto state = LoadEntityState(db, v.entity_id, false, "joint_values");
        if (!state.ok()) {
          return absl::Status(state.status().code(),
                              absl::StrCat("values[", i, "]: ", state.status().message()));
        }
        it = entities.emplace(v.entity_id, *state).first;
      }
      if (auto c = CheckTime(it->second, "values", i, v.entity_id, v.valid_time, false); !c.ok()) {
        return c;
      }
      Statement& row = **insert;
      row.Bind(1, it->second.key).Bind(2, v.valid_time).Bind(3, record_time).Bind(4, v.value);
      if (auto r = row.Run(); !r.ok()) return r;
      row.Reset();
    }
    if (auto d = internal::WriteDerived(db, batch.derived, record_time); !d.ok()) return d;
    committed = record_time;
    return absl::OkStatus();
  });
  if (!s.ok()) return s;
  return committed;
}

absl::StatusOr<ontology::JointPage> SqliteStore::ListJointValues(const ontology::JointQuery& q) {
  ontology::JointPage page;
  absl::Status s = Read([&](Connection& db) -> absl::Status {
    auto key = internal::EntityKey(db, q.entity_id, q.read.as_of);
    if (!key.ok()) return key.status();
    auto read = [&](const char* sql, bool inside) -> absl::Status {
      auto stmt = db.Prepare(sql);
      if (!stmt.ok()) return stmt.status();
      (*stmt)->Bind(1, *key).Bind(2, q.begin).Bind(3, q.end).Bind(4, q.read.as_of);
      return internal::ForEachRow(**stmt, [&](Statement& row) -> absl::StatusOr<bool> {
        if (inside && static_cast<int>(page.values.size()) == q.limit) {
          page.next_begin = row.Int(0);
          return false;
        }
        page.values.push_back({q.entity_id, row.Int(0), row.Double(2), row.Int(1)});
        return true;
      });
    };
    if (q.with_neighbours) {
      if (auto r = read("SELECT valid_time, record_time, value FROM joint_values "
                        "WHERE entity_key = ?1 AND valid_time < ?2 AND record_time <= ?4 "
                        "AND ?3 IS NOT NULL ORDER BY valid_time DESC LIMIT 1",
                        false);
          !r.ok()) {
        return r;
      }
    }
    if (auto r = read("SELECT valid_time, record_time, value FROM joint_values "
                      "WHERE entity_key = ?1 AND valid_time >= ?2 AND valid_time < ?3 "
                      "AND record_time <= ?4 ORDER BY valid_time",
                      true);
        !r.ok()) {
      return r;
    }
    if (q.with_neighbours && !page.next_begin) {
      return read("SELECT valid_time, record_time, value FROM joint_values "
                  "WHERE entity_key = ?1 AND valid_time >= ?3 AND record_time <= ?4 "
                  "AND ?2 IS NOT NULL ORDER BY valid_time LIMIT 1",
                  false);
    }
    return absl::OkStatus();
  });
  if (!s.ok()) return s;
  return page;
}

absl::StatusOr<ontology::PoseNeighbours> SqliteStore::GetPoseNeighbours(
    const std::string& entity_id, TimeNs t, ontology::ReadOptions read) {
  ontology::PoseNeighbours out;
  absl::Status s = Read([&](Connection& db) -> absl::Status {
    auto key = internal::EntityKey(db, entity_id, read.as_of);
    if (!key.ok()) return key.status();
    // The valid time of each neighbour first (an index seek), then its latest record.
    static const std::string before = absl::StrCat(
        "SELECT ", kSampleColumns,
        " FROM pose_samples p JOIN frames f ON f.key = p.frame_key "
        "WHERE p.entity_key = ?1 AND p.record_time <= ?3 AND p.valid_time = ("
        "  SELECT MAX(valid_time) FROM pose_samples WHERE entity_key = ?1 AND valid_time <= ?2 "
        "  AND record_time <= ?3) ORDER BY p.record_time DESC LIMIT 1");
    static const std::string after = absl::StrCat(
        "SELECT ", kSampleColumns,
        " FROM pose_samples p JOIN frames f ON f.key = p.frame_key "
        "WHERE p.entity_key = ?1 AND p.record_time <= ?3 AND p.valid_time = ("
        "  SELECT MIN(valid_time) FROM pose_samples WHERE entity_key = ?1 AND valid_time > ?2 "
        "  AND record_time <= ?3) ORDER BY p.record_time DESC LIMIT 1");
    for (auto [sql, slot] :
         {std::pair{&before, &out.at_or_before}, std::pair{&after, &out.after}}) {
      auto stmt = db.Prepare(sql->c_str());
      if (!stmt.ok()) return stmt.status();
      (*stmt)->Bind(1, *key).Bind(2, t).Bind(3, read.as_of);
      auto row = (*stmt)->Step();
      if (!row.ok()) return row.status();
      if (*row) *slot = ReadSample(**stmt, entity_id);
    }
    return absl::OkStatus();
  });
  if (!s.ok()) return s;
  return out;
}

absl::StatusOr<ontology::PosePage> SqliteStore::ListPoses(const ontology::PoseQuery& q) {
  ontology::PosePage page;
  absl::Status s = Read([&](Connection& db) -> absl::Status {
    auto key = internal::EntityKey(db, q.entity_id, q.read.as_of);
    if (!key.ok()) return key.status();
    static const std::string sql =
        absl::StrCat("SELECT ", kSampleColumns,
                     " FROM pose_samples p JOIN frames f ON f.key = p.frame_key "
                     "WHERE p.entity_key = ?1 AND p.valid_time >= ?2 AND p.valid_time < ?3 "
                     "AND p.record_time <= ?4 ORDER BY p.valid_time, p.record_time DESC");
    auto stmt = db.Prepare(sql.c_str());
    if (!stmt.ok()) return stmt.status();
    (*stmt)->Bind(1, *key).Bind(2, q.begin).Bind(3, q.end).Bind(4, q.read.as_of);
    return internal::ForEachRow(**stmt, [&](Statement& row) -> absl::StatusOr<bool> {
      TimeNs valid_time = row.Int(0);
      // Rows of one valid time come latest record first: keep only that one.
      if (!page.samples.empty() && page.samples.back().valid_time == valid_time) return true;
      if (static_cast<int>(page.samples.size()) == q.limit) {
        page.next_begin = valid_time;
        return false;
      }
      page.samples.push_back(ReadSample(row, q.entity_id));
      return true;
    });
  });
  if (!s.ok()) return s;
  return page;
}

}  // namespace qstrr::storage
