// A thin, Status-returning layer over one SQLite connection: prepared statements cached by their
// SQL text, typed binding and reading, and transactions. Private to storage/.
//
// Thread safety: a Connection is used by one thread at a time (the store hands them out).
#ifndef QSTRR_STORAGE_SQLITE_CONNECTION_H_
#define QSTRR_STORAGE_SQLITE_CONNECTION_H_

#include <sqlite3.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "absl/container/flat_hash_map.h"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace qstrr::storage {

// A status for an SQLite result code, with what was being done. For an I/O error or a full
// disk it is the VFS's status (sqlite_vfs.h), naming the file and the operation, with `what`
// appended: RESOURCE_EXHAUSTED when no space is left, UNAVAILABLE for other I/O errors.
absl::Status SqliteError(sqlite3* db, int rc, absl::string_view what);

// A cached prepared statement in use. Binding indexes are 1-based (SQLite's ?1, ?2 ...);
// columns 0-based. The destructor resets the statement for its next use.
class Statement {
 public:
  Statement(sqlite3* db, sqlite3_stmt* stmt) : db_(db), stmt_(stmt) {}
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& Bind(int index, int64_t value);
  Statement& Bind(int index, double value);
  Statement& Bind(int index, absl::string_view text);
  Statement& BindBlob(int index, absl::string_view bytes);
  Statement& BindNull(int index);
  Statement& Bind(int index, const std::optional<int64_t>& value);

  // Steps once: true for a row, false when done; an error otherwise.
  absl::StatusOr<bool> Step();
  // Steps to completion, expecting no row.
  absl::Status Run();
  // Makes the statement ready to be bound and stepped again (bindings are kept).
  void Reset() { sqlite3_reset(stmt_); }

  int64_t Int(int column) const { return sqlite3_column_int64(stmt_, column); }
  double Double(int column) const { return sqlite3_column_double(stmt_, column); }
  bool IsNull(int column) const { return sqlite3_column_type(stmt_, column) == SQLITE_NULL; }
  std::string Text(int column) const;
  absl::string_view Blob(int column) const;

  // The extended result code of the last failed Step (e.g. SQLITE_CONSTRAINT_UNIQUE).
  int last_error() const { return last_error_; }

 private:
  sqlite3* db_;
  sqlite3_stmt* stmt_;
  int last_error_ = SQLITE_OK;
  absl::Status bind_status_;
};

class Connection {
 public:
  // Opens `path` with the given sqlite3_open_v2 flags, through the VFS named `vfs` (nullptr:
  // SQLite's default).
  static absl::StatusOr<std::unique_ptr<Connection>> Open(const std::string& path, int flags,
                                                          const char* vfs = nullptr);
  ~Connection();
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  // Runs one or more statements without results (PRAGMAs, DDL, BEGIN/COMMIT).
  absl::Status Exec(absl::string_view sql);

  // A statement for `sql`, prepared once per connection and reused. \pre `sql` outlives the
  // connection (it is a string literal) and holds one statement.
  absl::StatusOr<std::unique_ptr<Statement>> Prepare(const char* sql);

  // PRAGMA user_version.
  absl::StatusOr<int> UserVersion();

  bool InTransaction() const { return !sqlite3_get_autocommit(db_); }
  sqlite3* raw() const { return db_; }

 private:
  explicit Connection(sqlite3* db) : db_(db) {}

  sqlite3* db_;
  absl::flat_hash_map<const char*, sqlite3_stmt*> cache_;
};

// Runs a read transaction (BEGIN ... COMMIT) around `body`, so that every query in it sees the
// same snapshot.
template <typename Body>
auto ReadTransaction(Connection& connection, Body&& body) -> decltype(body()) {
  if (auto s = connection.Exec("BEGIN"); !s.ok()) return s;
  auto result = body();
  // A read-only transaction cannot fail to commit in a way that matters to the result.
  (void)connection.Exec("COMMIT");
  return result;
}

}  // namespace qstrr::storage

#endif  // QSTRR_STORAGE_SQLITE_CONNECTION_H_
