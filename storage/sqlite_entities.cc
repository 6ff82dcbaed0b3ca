// SqliteStore: entities and their versions. Each version holds from its valid_from until the
// next version's; corrections of the past are versions with a later record time, and the
// version holding at valid time t as of record time r is the one with the greatest
// (valid_from, record_time) among those with valid_from <= t and record_time <= r.
#include <string_view>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "storage/codec.h"
#include "storage/sqlite_connection.h"
#include "storage/sqlite_internal.h"
#include "storage/sqlite_store.h"

namespace qstrr::storage {

using ontology::Entity;
using ontology::EntityVersion;
using ontology::FormatTime;
using ontology::RelationAssertion;
using ontology::kTimeMax;
using ontology::TimeNs;

namespace internal {

std::string JsonNames(const std::vector<std::string>& names) {
  if (names.empty()) return "[]";
  return absl::StrCat("[\"", absl::StrJoin(names, "\",\""), "\"]");
}

absl::StatusOr<int64_t> EntityKey(Connection& db, const std::string& id, TimeNs as_of) {
  auto stmt = db.Prepare("SELECT key FROM entities WHERE id = ?1 AND record_time <= ?2");
  if (!stmt.ok()) return stmt.status();
  (*stmt)->Bind(1, id).Bind(2, as_of);
  auto row = (*stmt)->Step();
  if (!row.ok()) return row.status();
  if (!*row) return absl::NotFoundError(absl::StrCat("entity '", id, "' does not exist"));
  return (*stmt)->Int(0);
}

absl::StatusOr<std::optional<TimeNs>> DeletedFrom(Connection& db, int64_t key, TimeNs as_of) {
  auto stmt = db.Prepare(
      "SELECT MIN(valid_from) FROM entity_versions "
      "WHERE entity_key = ?1 AND deleted = 1 AND record_time <= ?2");
  if (!stmt.ok()) return stmt.status();
  (*stmt)->Bind(1, key).Bind(2, as_of);
  auto row = (*stmt)->Step();
  if (!row.ok()) return row.status();
  if ((*stmt)->IsNull(0)) return std::optional<TimeNs>();
  return std::optional<TimeNs>((*stmt)->Int(0));
}

absl::StatusOr<TimeNs> ExistsFrom(Connection& db, int64_t key, TimeNs as_of) {
  auto stmt = db.Prepare(
      "SELECT MIN(valid_from) FROM entity_versions "
      "WHERE entity_key = ?1 AND deleted = 0 AND record_time <= ?2");
  if (!stmt.ok()) return stmt.status();
  (*stmt)->Bind(1, key).Bind(2, as_of);
  auto row = (*stmt)->Step();
  if (!row.ok()) return row.status();
  if ((*stmt)->IsNull(0)) return ontology::kTimeMax;
  return (*stmt)->Int(0);
}

}  // namespace internal

namespace {

constexpr const char* kVersionAt =
    "SELECT version, valid_from, record_time, deleted, concept, label, attributes, shape, "
    "building, placement FROM entity_versions WHERE entity_key = ?1 AND record_time <= ?2 "
    "AND valid_from <= ?3 "
    "ORDER BY valid_from DESC, record_time DESC LIMIT 1";

// Reads columns [first, first + 10) of a version row: version, valid_from, record_time, deleted,
// concept, label, attributes, shape (the shape may be NULL: left out), building, placement
// (NULL: none).
absl::StatusOr<EntityVersion> ReadVersion(Statement& stmt, int first, std::string id) {
  EntityVersion v;
  v.entity.id = std::move(id);
  v.record.version = stmt.Int(first);
  v.valid_from = stmt.Int(first + 1);
  v.record.record_time = stmt.Int(first + 2);
  v.deleted = stmt.Int(first + 3) != 0;
  v.entity.concept_name = stmt.Text(first + 4);
  v.entity.label = stmt.Text(first + 5);
  auto attributes = DecodeAttributes(stmt.Blob(first + 6));
  if (!attributes.ok()) return attributes.status();
  v.entity.attributes = *std::move(attributes);
  if (!stmt.IsNull(first + 7)) {
    auto shape = DecodeShape(stmt.Blob(first + 7));
    if (!shape.ok()) return shape.status();
    v.entity.shape = *std::move(shape);
  }
  v.entity.building_id = stmt.Text(first + 8);
  if (!stmt.IsNull(first + 9)) {
    auto placement = DecodePose(stmt.Blob(first + 9));
    if (!placement.ok()) return placement.status();
    v.entity.placement = *placement;
  }
  return v;
}

// The version of entity `key` holding at valid time t as of record time `as_of`, if any.
absl::StatusOr<std::optional<EntityVersion>> VersionAt(Connection& db, int64_t key,
                                                       const std::string& id, TimeNs t,
                                                       TimeNs as_of) {
  auto stmt = db.Prepare(kVersionAt);
  if (!stmt.ok()) return stmt.status();
  (*stmt)->Bind(1, key).Bind(2, as_of).Bind(3, t);
  auto row = (*stmt)->Step();
  if (!row.ok()) return row.status();
  if (!*row) return std::optional<EntityVersion>();
  auto v = ReadVersion(**stmt, 0, id);
  if (!v.ok()) return v.status();
  return std::optional<EntityVersion>(*std::move(v));
}

absl::Status InsertVersion(Connection& db, int64_t key, const EntityVersion& v) {
  auto stmt = db.Prepare(
      "INSERT INTO entity_versions(entity_key, version, valid_from, record_time, deleted, "
      "concept, label, attributes, shape, building, placement) "
      "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11)");
  if (!stmt.ok()) return stmt.status();
  (*stmt)
      ->Bind(1, key)
      .Bind(2, v.record.version)
      .Bind(3, v.valid_from)
      .Bind(4, v.record.record_time)
      .Bind(5, int64_t{v.deleted})
      .Bind(6, v.entity.concept_name)
      .Bind(7, v.entity.label)
      .BindBlob(8, EncodeAttributes(v.entity.attributes))
      .BindBlob(9, EncodeShape(v.entity.shape))
      .Bind(10, v.entity.building_id);
  if (v.entity.placement) {
    (*stmt)->BindBlob(11, EncodePose(*v.entity.placement));
  } else {
    (*stmt)->BindNull(11);
  }
  return (*stmt)->Run();
}

// The version a change at valid time `valid_from` builds on, with the checks of UpdateEntity and
// DeleteEntity; `next_version` is set to the number the new version gets.
absl::StatusOr<EntityVersion> CurrentForChange(Connection& db, int64_t key, const std::string& id,
                                               TimeNs valid_from, int64_t& next_version) {
  auto stmt = db.Prepare("SELECT MAX(version) FROM entity_versions WHERE entity_key = ?1");
  if (!stmt.ok()) return stmt.status();
  (*stmt)->Bind(1, key);
  auto row = (*stmt)->Step();
  if (!row.ok()) return row.status();
  next_version = (*stmt)->Int(0) + 1;
  auto created = internal::ExistsFrom(db, key, kTimeMax);
  if (!created.ok()) return created.status();
  if (valid_from < *created) {
    return absl::FailedPreconditionError(
        absl::StrCat("valid_time ", FormatTime(valid_from), " is before entity '", id,
                     "' was created (it exists from ", FormatTime(*created), ")"));
  }
  auto current = VersionAt(db, key, id, valid_from, kTimeMax);
  if (!current.ok()) return current.status();
  if ((*current)->deleted) {
    return absl::NotFoundError(
        absl::StrCat("entity '", id, "' was deleted at ", FormatTime((*current)->valid_from)));
  }
  return **std::move(current);
}

}  // namespace

namespace internal {

absl::Status CheckBuilding(Connection& db, const EntityVersion& v) {
  const std::string& building = v.entity.building_id;
  if (v.deleted || building.empty()) return absl::OkStatus();
  if (building == v.entity.id) {
    return absl::InvalidArgumentError(absl::StrCat(
        "entity.building_id: entity '", v.entity.id, "' cannot belong to itself (a Building "
        "is its own scope: leave its building_id empty)"));
  }
  auto key = EntityKey(db, building, kTimeMax);
  if (absl::IsNotFound(key.status())) {
    return absl::NotFoundError(
        absl::StrCat("entity.building_id: no building '", building, "' (entity '",
                     v.entity.id, "')"));
  }
  if (!key.ok()) return key.status();
  auto at = VersionAt(db, *key, building, v.valid_from, kTimeMax);
  if (!at.ok()) return at.status();
  if (!*at || (*at)->deleted) {
    auto from = ExistsFrom(db, *key, kTimeMax);
    return absl::FailedPreconditionError(absl::StrCat(
        "entity.building_id: building '", building, "' does not exist at ",
        FormatTime(v.valid_from), " (entity '", v.entity.id, "'",
        from.ok() && !(*at) ? absl::StrCat("; the building exists from ", FormatTime(*from))
                            : std::string(),
        ")"));
  }
  return absl::OkStatus();
}

absl::StatusOr<EntityVersion> InsertEntity(Connection& db, const Entity& entity,
                                           TimeNs valid_from, TimeNs record_time) {
  EntityVersion created{entity, valid_from, {0, 1}, false};
  auto existing = EntityKey(db, entity.id, kTimeMax);
  if (existing.ok()) {
    return absl::AlreadyExistsError(absl::StrCat(
        "entity '", entity.id, "' already exists (ids are never reused, also after a delete)"));
  }
  if (!absl::IsNotFound(existing.status())) return existing.status();
  auto stmt = db.Prepare("INSERT INTO entities(id, record_time) VALUES (?1, ?2) RETURNING key");
  if (!stmt.ok()) return stmt.status();
  (*stmt)->Bind(1, entity.id).Bind(2, record_time);
  auto row = (*stmt)->Step();
  if (!row.ok()) return row.status();
  int64_t key = (*stmt)->Int(0);
  if (auto done = (*stmt)->Run(); !done.ok()) return done;
  created.record.record_time = record_time;
  if (valid_from == kTimeMax) created.valid_from = record_time;
  if (auto s = InsertVersion(db, key, created); !s.ok()) return s;
  return created;
}

absl::StatusOr<EntityVersion> AppendVersion(
    Connection& db, const std::string& id, TimeNs valid_from, TimeNs record_time,
    const std::function<absl::Status(EntityVersion&)>& change) {
  auto key = EntityKey(db, id, kTimeMax);
  if (!key.ok()) return key.status();
  TimeNs from = valid_from == kTimeMax ? record_time : valid_from;
  int64_t version = 0;
  auto next = CurrentForChange(db, *key, id, from, version);
  if (!next.ok()) return next.status();
  if (auto s = change(*next); !s.ok()) return s;
  next->entity.id = id;
  next->valid_from = from;
  next->record = {record_time, version};
  if (auto s = CheckBuilding(db, *next); !s.ok()) return s;
  if (auto s = InsertVersion(db, *key, *next); !s.ok()) return s;
  return next;
}

}  // namespace internal

absl::StatusOr<EntityVersion> SqliteStore::CreateEntity(const Entity& entity, TimeNs valid_from) {
  absl::StatusOr<EntityVersion> created;
  absl::Status s = Write([&](Connection& db, TimeNs record_time) -> absl::Status {
    created = internal::InsertEntity(db, entity, valid_from, record_time);
    if (!created.ok()) return created.status();
    return internal::CheckBuilding(db, *created);
  });
  if (!s.ok()) return s;
  return created;
}

absl::StatusOr<EntityVersion> SqliteStore::UpdateEntity(
    const std::string& id, TimeNs valid_from, const std::function<absl::Status(Entity&)>& update) {
  return UpdateEntity(id, valid_from, update, ontology::DerivedFacts{});
}

absl::StatusOr<EntityVersion> SqliteStore::UpdateEntity(
    const std::string& id, TimeNs valid_from, const std::function<absl::Status(Entity&)>& update,
    const ontology::DerivedFacts& derived) {
  absl::StatusOr<EntityVersion> next;
  absl::Status s = Write([&](Connection& db, TimeNs record_time) -> absl::Status {
    next = internal::AppendVersion(db, id, valid_from, record_time,
                                   [&](EntityVersion& v) { return update(v.entity); });
    if (!next.ok()) return next.status();
    return internal::WriteDerived(db, derived, record_time);
  });
  if (!s.ok()) return s;
  return next;
}

namespace {

// FAILED_PRECONDITION when a fact of the entity lies at or after `end` (its deletion): a pose
// sample, a joint value, or a live relation assertion that begins then or ends after it.
absl::Status CheckNothingAfter(Connection& db, const std::string& id, TimeNs end) {
  auto key = internal::EntityKey(db, id, kTimeMax);
  if (!key.ok()) return key.status();
  struct Check {
    const char* sql;
    const char* what;
  };
  static constexpr Check kChecks[] = {
      {"SELECT MAX(valid_time) FROM pose_samples WHERE entity_key = ?1 AND valid_time >= ?2",
       "a pose sample"},
      {"SELECT MAX(valid_time) FROM joint_values WHERE entity_key = ?1 AND valid_time >= ?2",
       "a joint value"},
      {"SELECT MAX(MAX(valid_begin, coalesce(valid_end, valid_begin))) FROM relation_assertions "
       "a WHERE (subject_key = ?1 OR object_key = ?1) AND (valid_begin >= ?2 OR valid_end > ?2) "
       "AND NOT EXISTS (SELECT 1 FROM relation_retractions r WHERE r.assertion_key = a.key)",
       "a relation assertion"},
  };
  for (const Check& c : kChecks) {
    auto stmt = db.Prepare(c.sql);
    if (!stmt.ok()) return stmt.status();
    (*stmt)->Bind(1, *key).Bind(2, end);
    auto row = (*stmt)->Step();
    if (!row.ok()) return row.status();
    if (!(*stmt)->IsNull(0)) {
      return absl::FailedPreconditionError(absl::StrCat(
          "entity '", id, "' has ", c.what, " at ", FormatTime((*stmt)->Int(0)),
          ", not before the deletion's time ", FormatTime(end),
          ": facts exist only within their entities' lifetimes"));
    }
  }
  return absl::OkStatus();
}

// FAILED_PRECONDITION when an entity not deleted belongs to building `id` (in its newest
// version): a building is deleted after what it holds.
absl::Status CheckNoMembers(Connection& db, const std::string& id) {
  auto stmt = db.Prepare(
      "SELECT e.id FROM entities e "
      "WHERE e.key IN (SELECT entity_key FROM entity_versions WHERE building = ?1) "
      "AND (SELECT deleted = 0 AND building = ?1 FROM entity_versions WHERE entity_key = e.key "
      "     ORDER BY valid_from DESC, record_time DESC LIMIT 1) "
      "ORDER BY e.id LIMIT 1");
  if (!stmt.ok()) return stmt.status();
  (*stmt)->Bind(1, id);
  auto row = (*stmt)->Step();
  if (!row.ok()) return row.status();
  if (!*row) return absl::OkStatus();
  return absl::FailedPreconditionError(absl::StrCat(
      "building '", id, "' still holds entities (first '", (*stmt)->Text(0),
      "'): delete them, or move them to another building, first"));
}

}  // namespace

absl::StatusOr<EntityVersion> SqliteStore::CorrectValidFrom(
    const std::string& id, TimeNs valid_from, const ontology::DerivedFacts& derived) {
  absl::StatusOr<EntityVersion> earlier;
  absl::Status s = Write([&](Connection& db, TimeNs record_time) -> absl::Status {
    auto key = internal::EntityKey(db, id, kTimeMax);
    if (!key.ok()) return key.status();
    auto exists = internal::ExistsFrom(db, *key, kTimeMax);
    if (!exists.ok()) return exists.status();
    if (valid_from >= *exists) {
      return absl::FailedPreconditionError(absl::StrCat(
          "entity '", id, "' exists from ", FormatTime(*exists), ", not after ",
          FormatTime(valid_from), ": its valid_from can only be corrected to an earlier time"));
    }
    int64_t version = 0;
    earlier = CurrentForChange(db, *key, id, *exists, version);
    if (!earlier.ok()) return earlier.status();
    earlier->valid_from = valid_from;
    earlier->record = {record_time, version};
    if (auto r = internal::CheckBuilding(db, *earlier); !r.ok()) return r;
    if (auto r = InsertVersion(db, *key, *earlier); !r.ok()) return r;
    return internal::WriteDerived(db, derived, record_time);
  });
  if (!s.ok()) return s;
  return earlier;
}

absl::StatusOr<EntityVersion> SqliteStore::DeleteEntity(const std::string& id, TimeNs valid_from) {
  absl::StatusOr<EntityVersion> tombstone;
  absl::Status s = Write([&](Connection& db, TimeNs record_time) -> absl::Status {
    tombstone = internal::AppendVersion(db, id, valid_from, record_time, [](EntityVersion& v) {
      v.deleted = true;
      return absl::OkStatus();
    });
    if (!tombstone.ok()) return tombstone.status();
    if (auto r = CheckNoMembers(db, id); !r.ok()) return r;
    return CheckNothingAfter(db, id, tombstone->valid_from);
  });
  if (!s.ok()) return s;
  return tombstone;
}

namespace {

// Prefixes a status with the place of the change it comes from ("entities[3]: ").
absl::Status At(absl::string_view list, std::size_t i, const absl::Status& s) {
  return absl::Status(s.code(), absl::StrCat(list, "[", i, "]: ", s.message()));
}

absl::Status CheckExpectedVersion(const EntityVersion& written, int64_t expected) {
  const int64_t newest = written.record.version - 1;  // the one the change was appended to
  if (expected == 0 || expected == newest) return absl::OkStatus();
  return absl::AbortedError(absl::StrCat(
      "entity '", written.entity.id, "' is at version ", newest, ", not ", expected,
      " as the change expects: it changed since it was read (read it again)"));
}

// One entity change of a ChangeSet, within its transaction.
absl::StatusOr<EntityVersion> ApplyEntityChange(Connection& db, const ontology::EntityChange& c,
                                                TimeNs valid_from, TimeNs record_time) {
  using Kind = ontology::EntityChange::Kind;
  if (c.kind == Kind::kCreate) {
    return internal::InsertEntity(db, c.entity, valid_from, record_time);
  }
  auto written = internal::AppendVersion(
      db, c.entity.id, valid_from, record_time, [&](EntityVersion& v) -> absl::Status {
        if (c.kind == Kind::kDelete) {
          v.deleted = true;
          return absl::OkStatus();
        }
        if (c.entity.building_id != v.entity.building_id) {
          return absl::InvalidArgumentError(absl::StrCat(
              "entity.building_id: entity '", c.entity.id, "' belongs to ",
              v.entity.building_id.empty() ? std::string("the default building")
                                           : absl::StrCat("building '", v.entity.building_id, "'"),
              ", not '", c.entity.building_id,
              "' (a revision does not move entities between buildings: UpdateEntity with the "
              "path building_id does)"));
        }
        v.entity = c.entity;
        return absl::OkStatus();
      });
  if (!written.ok()) return written.status();
  if (auto s = CheckExpectedVersion(*written, c.expected_version); !s.ok()) return s;
  return written;
}

}  // namespace

absl::StatusOr<ontology::ChangeSetResult> SqliteStore::ApplyChanges(
    const ontology::ChangeSet& changes) {
  using Kind = ontology::EntityChange::Kind;
  ontology::ChangeSetResult out;
  absl::Status s = Write([&](Connection& db, TimeNs record_time) -> absl::Status {
    out = {};
    out.record_time = record_time;
    for (std::size_t i = 0; i < changes.retractions.size(); ++i) {
      if (auto r = internal::Retract(db, changes.retractions[i], record_time); !r.ok()) {
        return At("retractions", i, r);
      }
    }
    for (std::size_t i = 0; i < changes.entities.size(); ++i) {
      auto v = ApplyEntityChange(db, changes.entities[i], changes.valid_from, record_time);
      if (!v.ok()) return At("entities", i, v.status());
      out.entities.push_back(*std::move(v));
    }
    // Buildings are checked once all are in: a set may hold a building and its contents.
    for (std::size_t i = 0; i < out.entities.size(); ++i) {
      if (auto r = internal::CheckBuilding(db, out.entities[i]); !r.ok()) {
        return At("entities", i, r);
      }
    }
    for (std::size_t i = 0; i < changes.relations.size(); ++i) {
      RelationAssertion asserted;
      if (auto r = internal::InsertAssertion(db, changes.relations[i], record_time, &asserted);
          !r.ok()) {
        return At("relations", i, r);
      }
      out.relations.push_back(std::move(asserted));
    }
    for (std::size_t i = 0; i < out.entities.size(); ++i) {
      if (changes.entities[i].kind != Kind::kDelete) continue;
      const EntityVersion& tombstone = out.entities[i];
      if (auto r = CheckNoMembers(db, tombstone.entity.id); !r.ok()) return At("entities", i, r);
      if (auto r = CheckNothingAfter(db, tombstone.entity.id, tombstone.valid_from); !r.ok()) {
        return At("entities", i, r);
      }
    }
    return absl::OkStatus();
  });
  if (!s.ok()) return s;
  return out;
}

absl::StatusOr<EntityVersion> SqliteStore::GetEntity(const std::string& id, TimeNs valid_time,
                                                     ontology::ReadOptions read) {
  EntityVersion out;
  absl::Status s = Read([&](Connection& db) -> absl::Status {
    auto key = internal::EntityKey(db, id, read.as_of);
    if (!key.ok()) return key.status();
    auto v = VersionAt(db, *key, id, valid_time, read.as_of);
    if (!v.ok()) return v.status();
    if (!v->has_value()) {
      return absl::NotFoundError(
          absl::StrCat("entity '", id, "' did not exist yet at ", FormatTime(valid_time)));
    }
    if ((*v)->deleted) {
      return absl::NotFoundError(
          absl::StrCat("entity '", id, "' was deleted at ", FormatTime((*v)->valid_from)));
    }
    out = **std::move(v);
    return absl::OkStatus();
  });
  if (!s.ok()) return s;
  return out;
}

absl::StatusOr<ontology::EntityPage> SqliteStore::ListEntities(const ontology::EntityQuery& q) {
  ontology::EntityPage page;
  absl::Status s = Read([&](Connection& db) -> absl::Status {
    auto stmt = db.Prepare(
        "SELECT e.id, v.version, v.valid_from, v.record_time, v.deleted, v.concept, v.label, "
        "v.attributes, CASE WHEN ?5 THEN NULL ELSE v.shape END, v.building, v.placement "
        "FROM entities e JOIN entity_versions v ON v.entity_key = e.key AND v.version = ("
        "  SELECT version FROM entity_versions WHERE entity_key = e.key AND record_time <= ?1 "
        "  AND valid_from <= ?2 ORDER BY valid_from DESC, record_time DESC LIMIT 1) "
        "WHERE e.id > ?3 AND e.record_time <= ?1 AND v.deleted = 0 "
        "AND (?4 IS NULL OR v.concept IN (SELECT value FROM json_each(?4))) "
        "AND (?7 IS NULL OR v.building = ?7 OR e.id = ?7) "
        "ORDER BY e.id LIMIT ?6");
    if (!stmt.ok()) return stmt.status();
    (*stmt)->Bind(1, q.read.as_of).Bind(2, q.valid_time).Bind(3, q.after_id);
    if (q.concepts.empty()) {
      (*stmt)->BindNull(4);
    } else {
      (*stmt)->Bind(4, internal::JsonNames(q.concepts));
    }
    (*stmt)->Bind(5, int64_t{q.without_shapes}).Bind(6, int64_t{q.limit} + 1);
    if (q.building) {
      (*stmt)->Bind(7, *q.building);
    } else {
      (*stmt)->BindNull(7);
    }
    return internal::ForEachRow(**stmt, [&](Statement& row) -> absl::StatusOr<bool> {
      if (static_cast<int>(page.entities.size()) == q.limit) {
        page.next_after_id = page.entities.back().entity.id;
        return false;
      }
      auto v = ReadVersion(row, 1, row.Text(0));
      if (!v.ok()) return v.status();
      page.entities.push_back(*std::move(v));
      return true;
    });
  });
  if (!s.ok()) return s;
  return page;
}

absl::StatusOr<std::vector<EntityVersion>> SqliteStore::EntityHistory(const std::string& id,
                                                                      ontology::ReadOptions read) {
  std::vector<EntityVersion> versions;
  absl::Status s = Read([&](Connection& db) -> absl::Status {
    auto key = internal::EntityKey(db, id, read.as_of);
    if (!key.ok()) return key.status();
    auto stmt = db.Prepare(
        "SELECT version, valid_from, record_time, deleted, concept, label, attributes, shape, "
        "building, placement FROM entity_versions WHERE entity_key = ?1 AND record_time <= ?2 "
        "ORDER BY version");
    if (!stmt.ok()) return stmt.status();
    (*stmt)->Bind(1, *key).Bind(2, read.as_of);
    return internal::ForEachRow(**stmt, [&](Statement& row) -> absl::StatusOr<bool> {
      auto v = ReadVersion(row, 0, id);
      if (!v.ok()) return v.status();
      versions.push_back(*std::move(v));
      return true;
    });
  });
  if (!s.ok()) return s;
  return versions;
}

}  // namespace qstrr::storage
