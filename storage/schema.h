// The SQLite schema and its migrations. The schema version is PRAGMA user_version; each
// migration takes the database from version N-1 to N in one transaction. Private to storage/.
#ifndef QSTRR_STORAGE_SCHEMA_H_
#define QSTRR_STORAGE_SCHEMA_H_

#include "absl/status/status.h"
#include "storage/sqlite_connection.h"

namespace qstrr::storage {

// The version this build writes.
inline constexpr int kSchemaVersion = 11;

// Brings the database up to `target` (default: kSchemaVersion), one migration at a time, each in
// its own transaction. FAILED_PRECONDITION for a database newer than this build knows.
absl::Status Migrate(Connection& connection, int target = kSchemaVersion);

}  // namespace qstrr::storage

#endif  // QSTRR_STORAGE_SCHEMA_H_
