// A SQLite VFS that puts the store's Env under SQLite's own file I/O, so that faults injected
// into an Env reach the database and its WAL too. Private to storage/.
//
// It is a shim over SQLite's built-in "unix" VFS (as SQLite's vfstrace and Chromium's
// vfs_wrapper are): the unix VFS opens, locks and maps every file (the WAL index in PATH-shm
// included), and each file it opens is handed to Env::Adopt as a File whose calls go to the
// unix VFS. SQLite's xRead, xWrite, xTruncate, xSync and xFileSize then go through what Adopt
// returned: with the default Env the file itself, with a FaultEnv a wrapper that may fail.
// Locks, the shared memory, xDelete and xAccess go straight to the unix VFS. Memory-mapped
// reads are off (the io_methods are version 2), so every read passes through the Env.
//
// A failure is returned to SQLite as SQLITE_FULL (RESOURCE_EXHAUSTED: no space) or the
// matching SQLITE_IOERR_*, and its absl::Status, which names the file and the operation, is
// kept for SqliteError on the same thread (TakeLastVfsError).
//
// Thread safety: thread-safe; each SQLite file is used by one connection at a time.
#ifndef QSTRR_STORAGE_SQLITE_VFS_H_
#define QSTRR_STORAGE_SQLITE_VFS_H_

#include <memory>
#include <optional>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "storage/env.h"

namespace qstrr::storage {

class EnvVfs {
 public:
  // Registers a VFS over `env` (borrowed: it must outlive this object) under a name of its
  // own; it is not made the default. INTERNAL when SQLite has no "unix" VFS or refuses it.
  static absl::StatusOr<std::unique_ptr<EnvVfs>> Register(Env* env);
  // Unregisters it. \pre every connection opened with it is closed.
  ~EnvVfs();
  EnvVfs(const EnvVfs&) = delete;
  EnvVfs& operator=(const EnvVfs&) = delete;

  // The name to pass to sqlite3_open_v2.
  const char* name() const;

  struct State;

 private:
  explicit EnvVfs(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

// The status of the last I/O failure the VFS reported to SQLite on this thread, if any since
// ClearLastVfsError; taking it clears it.
std::optional<absl::Status> TakeLastVfsError();
void ClearLastVfsError();

}  // namespace qstrr::storage

#endif  // QSTRR_STORAGE_SQLITE_VFS_H_
