// The store's access to the file system, after LevelDB's Env: every file and disk call of
// storage/ (the lock file, the points file, and through the VFS in sqlite_vfs.h SQLite's own
// reads, writes and syncs) goes through an Env, so that tests can put a fault-injecting one
// (fault_env.h) in front of the real one and reach the failure paths.
//
// Errors are absl::Status values that name the operation and the file (see IoError): the code
// says what a caller can do about it.
//
// Thread safety: an Env and its Files are thread-safe; reads and writes are positional, so one
// File may be read by some threads while another writes it.
#ifndef QSTRR_STORAGE_ENV_H_
#define QSTRR_STORAGE_ENV_H_

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace qstrr::storage {

// An open file; closed when destroyed.
class File {
 public:
  virtual ~File() = default;

  // The path it was opened with, for messages.
  virtual const std::string& path() const = 0;
  // Reads up to `n` bytes at `offset` into `dst`: the number read, fewer than `n` only at the
  // end of the file.
  virtual absl::StatusOr<std::size_t> ReadAt(int64_t offset, std::size_t n, char* dst) = 0;
  // Writes all of `data` at `offset` (short writes of the system are continued). On error a
  // prefix of `data` may have reached the file.
  virtual absl::Status WriteAt(int64_t offset, absl::string_view data) = 0;
  // Makes what was written durable: fdatasync with `data_only`, fsync otherwise. After a
  // failure what was written since the last successful sync may or may not be on disk.
  virtual absl::Status Sync(bool data_only) = 0;
  virtual absl::Status Truncate(int64_t size) = 0;
  virtual absl::StatusOr<int64_t> Size() = 0;
};

enum class OpenMode {
  kReadOnly,
  kReadWrite,  // the file must exist
  kCreate,     // read-write, created (empty) if missing
};

class Env {
 public:
  virtual ~Env() = default;

  // The real (POSIX) file system. Lives as long as the process; never delete it.
  static Env* Default();

  virtual absl::StatusOr<std::unique_ptr<File>> OpenFile(const std::string& path,
                                                         OpenMode mode) = 0;
  // Opens `path` (creating it) and takes an exclusive advisory lock (flock) on it, held until
  // the File is destroyed. ABORTED when another process holds the lock.
  virtual absl::StatusOr<std::unique_ptr<File>> LockFile(const std::string& path) = 0;
  // rename(2): atomically replaces `to`. Durable once the directory is synced.
  virtual absl::Status RenameFile(const std::string& from, const std::string& to) = 0;
  virtual absl::Status RemoveFile(const std::string& path) = 0;
  // fsync of the directory `dir`: makes the creation, renaming and removal of its entries
  // durable.
  virtual absl::Status SyncDir(const std::string& dir) = 0;

  // A file that another layer opened itself (SQLite's database and WAL, opened by SQLite's own
  // VFS, see sqlite_vfs.h) passes through here before it is used, so that an Env that wraps
  // another sees its reads, writes and syncs too. The default uses `file` as it is.
  virtual std::unique_ptr<File> Adopt(std::unique_ptr<File> file) { return file; }
};

// The status of a failed file operation: "`op` '`path`': strerror(`error`)", e.g. "writing
// '/var/qstrr.db-points' (4096 bytes at 81920): No space left on device". The code:
// - RESOURCE_EXHAUSTED for ENOSPC and EDQUOT (the disk or the quota is full);
// - FAILED_PRECONDITION for what an operator must fix first: EACCES, EPERM, EROFS, ENOENT,
//   ENOTDIR, EISDIR, ENAMETOOLONG, ELOOP;
// - UNAVAILABLE otherwise (EIO and the rest): the operation did not happen, or not wholly;
//   retrying may succeed.
absl::Status IoError(absl::string_view op, absl::string_view path, int error);

// The errno an I/O status most likely stands for: ENOSPC for RESOURCE_EXHAUSTED, EACCES for
// FAILED_PRECONDITION, EIO otherwise (0 for OK).
int ErrnoOf(const absl::Status& status);

// The folder of `path` ("." when it names none), for SyncDir.
std::string DirName(const std::string& path);

}  // namespace qstrr::storage

#endif  // QSTRR_STORAGE_ENV_H_
