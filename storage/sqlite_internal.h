// Queries shared by the parts of SqliteStore (entities, poses, relations). Private to storage/.
#ifndef QSTRR_STORAGE_SQLITE_INTERNAL_H_
#define QSTRR_STORAGE_SQLITE_INTERNAL_H_

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "ontology/instance.h"
#include "ontology/store.h"
#include "ontology/time.h"
#include "storage/sqlite_connection.h"

namespace qstrr::storage::internal {

// The row key of an entity id recorded by `as_of`; NOT_FOUND naming the id otherwise.
absl::StatusOr<int64_t> EntityKey(Connection& db, const std::string& id, ontology::TimeNs as_of);

// Writes what the monitor derived from a pose batch (sqlite_events.cc), in the caller's
// transaction. NOT_FOUND for an entity that does not exist.
absl::Status WriteDerived(Connection& db, const ontology::DerivedFacts& derived,
                          ontology::TimeNs record_time);
// Keeps `state` as the newest monitor checkpoint and drops the older ones, in the caller's
// transaction (sqlite_events.cc).
absl::Status WriteCheckpoint(Connection& db, absl::string_view state, ontology::TimeNs record_time);

// Creates an entity within the caller's write transaction (sqlite_entities.cc): ALREADY_EXISTS
// for an id ever used.
absl::StatusOr<ontology::EntityVersion> InsertEntity(Connection& db,
                                                     const ontology::Entity& entity,
                                                     ontology::TimeNs valid_from,
                                                     ontology::TimeNs record_time);
// Within the caller's transaction (sqlite_entities.cc): OK unless `v` (not a tombstone) names a
// building that is unknown (NOT_FOUND), itself (INVALID_ARGUMENT) or does not exist at its
// valid_from (FAILED_PRECONDITION). Whether the building is of a Building concept is the
// knowledge base's check: the store does not know the ontology.
absl::Status CheckBuilding(Connection& db, const ontology::EntityVersion& v);
// Records an assertion (and its attachment) within the caller's write transaction
// (sqlite_relations.cc): ALREADY_EXISTS for a used id, NOT_FOUND for an unknown subject or
// object, FAILED_PRECONDITION for one deleted before the assertion begins. `out` is the
// assertion as recorded.
absl::Status InsertAssertion(Connection& db, const ontology::RelationAssertion& a,
                             ontology::TimeNs record_time, ontology::RelationAssertion* out);
// Retracts assertion `id` within the caller's write transaction (sqlite_relations.cc):
// NOT_FOUND for an unknown id, FAILED_PRECONDITION for one retracted already.
absl::Status Retract(Connection& db, const std::string& id, ontology::TimeNs record_time);
// Appends the version `change` makes of the one holding at `valid_from` (kTimeMax: the record
// time), within the caller's write transaction.
absl::StatusOr<ontology::EntityVersion> AppendVersion(
    Connection& db, const std::string& id, ontology::TimeNs valid_from,
    ontology::TimeNs record_time,
    const std::function<absl::Status(ontology::EntityVersion&)>& change);

// The valid time from which the entity is deleted (its newest tombstone as of `as_of`), if any.
absl::StatusOr<std::optional<ontology::TimeNs>> DeletedFrom(Connection& db, int64_t key,
                                                            ontology::TimeNs as_of);
// The valid time from which the entity exists (its earliest version as of `as_of`; a corrected
// valid_from is a version before the others).
absl::StatusOr<ontology::TimeNs> ExistsFrom(Connection& db, int64_t key, ontology::TimeNs as_of);

// A JSON array of the names, for `IN (SELECT value FROM json_each(?))`. Ontology names are
// identifiers and entity ids are validated ([A-Za-z0-9_.:-]): none needs JSON escaping.
std::string JsonNames(const std::vector<std::string>& names);

// Runs `stmt` and calls `row` for each result row until it returns false or rows run out.
template <typename RowFn>
absl::Status ForEachRow(Statement& stmt, RowFn&& row) {
  while (true) {
    auto has_row = stmt.Step();
    if (!has_row.ok()) return has_row.status();
    if (!*has_row) return absl::OkStatus();
    absl::StatusOr<bool> more = row(stmt);
    if (!more.ok()) return more.status();
    if (!*more) return absl::OkStatus();
  }
}

}  // namespace qstrr::storage::internal

#endif  // QSTRR_STORAGE_SQLITE_INTERNAL_H_
