// SqliteStore: asserted relations. An assertion is immutable once recorded; a retraction is a
// row of its own, so a read as of an earlier record time still sees the assertion.
#include "absl/strings/str_cat.h"
#include "storage/sqlite_connection.h"
#include "storage/sqlite_internal.h"
#include "storage/sqlite_store.h"

namespace qstrr::storage {

using ontology::FormatTime;
using ontology::kTimeMax;
using ontology::RelationAssertion;
using ontology::TimeNs;

namespace internal {

absl::Status InsertAssertion(Connection& db, const RelationAssertion& a, TimeNs record_time,
                             RelationAssertion* out) {
  *out = a;
  auto find = db.Prepare("SELECT 1 FROM relation_assertions WHERE id = ?1");
  if (!find.ok()) return find.status();
  (*find)->Bind(1, a.id);
  auto row = (*find)->Step();
  if (!row.ok()) return row.status();
  if (*row) {
    return absl::AlreadyExistsError(
        absl::StrCat("relation assertion '", a.id, "' already exists"));
  }
  int64_t keys[2];
  const std::string* ids[2] = {&a.subject_id, &a.object_id};
  for (int i = 0; i < 2; ++i) {
    auto key = internal::EntityKey(db, *ids[i], kTimeMax);
    if (!key.ok()) {
      return absl::NotFoundError(
          absl::StrCat(i == 0 ? "subject: " : "object: ", key.status().message()));
    }
    auto deleted = internal::DeletedFrom(db, *key, kTimeMax);
    if (!deleted.ok()) return deleted.status();
    const char* role = i == 0 ? "subject" : "object";
    if (*deleted && **deleted <= a.valid.begin) {
      return absl::FailedPreconditionError(absl::StrCat(
          role, " '", *ids[i], "' was deleted at ", FormatTime(**deleted),
          ", before the relation begins at ", FormatTime(a.valid.begin)));
    }
    if (*deleted && a.valid.end && *a.valid.end > **deleted) {
      return absl::FailedPreconditionError(absl::StrCat(
          role, " '", *ids[i], "' was deleted at ", FormatTime(**deleted),
          ", before the relation ends at ", FormatTime(*a.valid.end)));
    }
    auto exists = internal::ExistsFrom(db, *key, kTimeMax);
    if (!exists.ok()) return exists.status();
    if (a.valid.begin < *exists) {
      return absl::FailedPreconditionError(absl::StrCat(
          role, " '", *ids[i], "' exists from ", FormatTime(*exists),
          ", after the relation begins at ", FormatTime(a.valid.begin)));
    }
    keys[i] = *key;
  }
  auto insert = db.Prepare(
      "INSERT INTO relation_assertions(id, subject_key, relation, object_key, valid_begin, "
      "valid_end, source, record_time) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)");
  if (!insert.ok()) return insert.status();
  out->record = {record_time, 1};
  out->retracted_at.reset();
  if (auto r = (*insert)
                   ->Bind(1, a.id)
                   .Bind(2, keys[0])
                   .Bind(3, a.relation)
                   .Bind(4, keys[1])
                   .Bind(5, a.valid.begin)
                   .Bind(6, a.valid.end)
                   .Bind(7, a.source)
                   .Bind(8, record_time)
                   .Run();
      !r.ok()) {
    return r;
  }
  if (a.attachment) {
    auto attach = db.Prepare(
        "INSERT INTO attachments(assertion_key, px, py, pz, qw, qx, qy, qz, ax, ay, az) "
        "VALUES (last_insert_rowid(), ?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10)");
    if (!attach.ok()) return attach.status();
    if (!a.attachment->offset) return absl::InvalidArgumentError("attachment: no offset");
    const ontology::Pose& o = *a.attachment->offset;
    Statement& row = **attach;
    row.Bind(1, o.position.x).Bind(2, o.position.y).Bind(3, o.position.z);
    row.Bind(4, o.orientation.w).Bind(5, o.orientation.x).Bind(6, o.orientation.y);
    row.Bind(7, o.orientation.z);
    if (const auto& axis = a.attachment->axis) {
      row.Bind(8, axis->x).Bind(9, axis->y).Bind(10, axis->z);
    } else {
      row.BindNull(8).BindNull(9).BindNull(10);
    }
    if (auto r = row.Run(); !r.ok()) return r;
  }
  return absl::OkStatus();
}

}  // namespace internal

absl::StatusOr<RelationAssertion> SqliteStore::AssertRelation(
    const RelationAssertion& a, const ontology::DerivedFacts& derived) {
  RelationAssertion out;
  absl::Status s = Write([&](Connection& db, TimeNs record_time) -> absl::Status {
    if (auto r = internal::InsertAssertion(db, a, record_time, &out); !r.ok()) return r;
    return internal::WriteDerived(db, derived, record_time);
  });
  if (!s.ok()) return s;
  return out;
}

namespace internal {

absl::Status Retract(Connection& db, const std::string& id, TimeNs record_time) {
  auto find = db.Prepare(
      "SELECT a.key, r.record_time FROM relation_assertions a "
      "LEFT JOIN relation_retractions r ON r.assertion_key = a.key WHERE a.id = ?1");
  if (!find.ok()) return find.status();
  (*find)->Bind(1, id);
  auto row = (*find)->Step();
  if (!row.ok()) return row.status();
  if (!*row) {
    return absl::NotFoundError(absl::StrCat("relation assertion '", id, "' does not exist"));
  }
  if (!(*find)->IsNull(1)) {
    return absl::FailedPreconditionError(absl::StrCat(
        "relation assertion '", id, "' was already retracted at ", FormatTime((*find)->Int(1))));
  }
  int64_t key = (*find)->Int(0);
  auto insert =
      db.Prepare("INSERT INTO relation_retractions(assertion_key, record_time) VALUES (?1, ?2)");
  if (!insert.ok()) return insert.status();
  return (*insert)->Bind(1, key).Bind(2, record_time).Run();
}

}  // namespace internal

absl::StatusOr<TimeNs> SqliteStore::RetractRelation(const std::string& id) {
  TimeNs retracted = 0;
  absl::Status s = Write([&](Connection& db, TimeNs record_time) -> absl::Status {
    retracted = record_time;
    return internal::Retract(db, id, record_time);
  });
  if (!s.ok()) return s;
  return retracted;
}

absl::StatusOr<ontology::RelationPage> SqliteStore::ListRelations(
    const ontology::RelationQuery& q) {
  ontology::RelationPage page;
  absl::Status s = Read([&](Connection& db) -> absl::Status {
    std::optional<int64_t> entity_key;
    if (!q.entity_id.empty()) {
      auto key = internal::EntityKey(db, q.entity_id, q.read.as_of);
      if (!key.ok()) return key.status();
      entity_key = *key;
    }
    auto stmt = db.Prepare(
        "SELECT a.id, s.id, a.relation, o.id, a.valid_begin, a.valid_end, a.source, "
        "a.record_time, r.record_time, t.px, t.py, t.pz, t.qw, t.qx, t.qy, t.qz, t.ax, t.ay, "
        "t.az FROM relation_assertions a JOIN entities s ON s.key = a.subject_key "
        "JOIN entities o ON o.key = a.object_key "
        "LEFT JOIN relation_retractions r ON r.assertion_key = a.key AND r.record_time <= ?1 "
        "LEFT JOIN attachments t ON t.assertion_key = a.key "
        "WHERE a.record_time <= ?1 AND a.id > ?2 "
        "AND (?3 IS NULL OR a.subject_key = ?3 OR a.object_key = ?3) "
        "AND (?4 IS NULL OR a.relation IN (SELECT value FROM json_each(?4))) "
        "AND a.valid_begin < ?6 AND (a.valid_end IS NULL OR a.valid_end > ?5) "
        "AND (?7 OR r.record_time IS NULL) "
        "AND (?9 IS NULL OR s.id = ?9 OR o.id = ?9 OR EXISTS (SELECT 1 FROM entity_versions v "
        "     WHERE v.building = ?9 AND v.entity_key IN (a.subject_key, a.object_key))) "
        "ORDER BY a.id LIMIT ?8");
    if (!stmt.ok()) return stmt.status();
    (*stmt)->Bind(1, q.read.as_of).Bind(2, q.after_id).Bind(3, entity_key);
    if (q.relations.empty()) {
      (*stmt)->BindNull(4);
    } else {
      (*stmt)->Bind(4, internal::JsonNames(q.relations));
    }
    (*stmt)->Bind(5, q.window.begin).Bind(6, q.window.EndOrMax());
    (*stmt)->Bind(7, int64_t{q.include_retracted}).Bind(8, int64_t{q.limit} + 1);
    if (q.building) {
      (*stmt)->Bind(9, *q.building);
    } else {
      (*stmt)->BindNull(9);
    }
    return internal::ForEachRow(**stmt, [&](Statement& row) -> absl::StatusOr<bool> {
      if (static_cast<int>(page.assertions.size()) == q.limit) {
        page.next_after_id = page.assertions.back().id;
        return false;
      }
      RelationAssertion a;
      a.id = row.Text(0);
      a.subject_id = row.Text(1);
      a.relation = row.Text(2);
      a.object_id = row.Text(3);
      a.valid.begin = row.Int(4);
      if (!row.IsNull(5)) a.valid.end = row.Int(5);
      a.source = row.Text(6);
      a.record = {row.Int(7), 1};
      if (!row.IsNull(8)) a.retracted_at = row.Int(8);
      if (!row.IsNull(9)) {
        ontology::Attachment& t = a.attachment.emplace();
        ontology::Pose& o = t.offset.emplace();
        o.position = {row.Double(9), row.Double(10), row.Double(11)};
        o.orientation = {row.Double(12), row.Double(13), row.Double(14), row.Double(15)};
        if (!row.IsNull(16)) t.axis = ontology::Vec3{row.Double(16), row.Double(17), row.Double(18)};
      }
      page.assertions.push_back(std::move(a));
      return true;
    });
  });
  if (!s.ok()) return s;
  return page;
}

}  // namespace qstrr::storage
