// A fault-injecting Env for tests: it wraps another Env (usually Env::Default()) and makes
// chosen calls fail as a failing disk would (EIO, ENOSPC), writes only part of a write before
// failing (a short write), or runs out of space after a number of bytes. Files SQLite opens
// through the store's VFS pass through it too (Env::Adopt), so the database's writes and syncs
// fail as well as the points file's.
//
// A test arms faults, runs a store operation and checks what the store answered and kept;
// Calls() tells how many calls of a kind an operation made, to sweep a fault over each of them.
//
// Thread safety: thread-safe.
#ifndef QSTRR_STORAGE_FAULT_ENV_H_
#define QSTRR_STORAGE_FAULT_ENV_H_

#include <cerrno>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/synchronization/mutex.h"
#include "storage/env.h"

namespace qstrr::storage {

enum class FileOp { kOpen, kRead, kWrite, kSync, kTruncate, kRename, kRemove, kSyncDir };

// Makes calls fail: of those of `op` on a path containing `path_contains`, the first `skip`
// pass, the next `count` fail with `error`, the rest pass again. Built as
// Fault::On(FileOp::kWrite, ENOSPC).Files("-points").Skip(2).Short(Fault::kHalf).
struct Fault {
  static constexpr int kForever = -1;
  static constexpr int64_t kHalf = -1;

  static Fault On(FileOp op, int error = EIO) {
    Fault f;
    f.op = op;
    f.error = error;
    return f;
  }
  Fault& Files(std::string contains) {
    path_contains = std::move(contains);
    return *this;
  }
  Fault& Skip(int n) {
    skip = n;
    return *this;
  }
  Fault& Times(int n) {
    count = n;
    return *this;
  }
  Fault& Short(int64_t bytes) {
    short_bytes = bytes;
    return *this;
  }

  FileOp op = FileOp::kWrite;
  std::string path_contains;  // empty: every file; e.g. "-points", "-wal", ".db"
  int skip = 0;
  int count = 1;  // or kForever
  int error = EIO;
  // kWrite only: how many bytes of a failing write reach the file before it fails (a short
  // write); kHalf: half of them.
  int64_t short_bytes = 0;
};

class FaultEnv final : public Env {
 public:
  // `base` is borrowed and must outlive this Env and its files.
  explicit FaultEnv(Env* base) : base_(base) {}

  void Inject(Fault fault);
  // From now on writes may add `bytes` in all; the write that would pass it writes what fits
  // and fails with ENOSPC, and so does every write after it. -1: no limit.
  void LimitSpace(int64_t bytes);
  // Removes every fault and the space limit.
  void Clear();

  // Calls of `op` seen so far on paths containing `path_contains` (failed ones included).
  int64_t Calls(FileOp op, absl::string_view path_contains = "") const;
  // Faults fired so far.
  int64_t fired() const;

  absl::StatusOr<std::unique_ptr<File>> OpenFile(const std::string& path, OpenMode mode) override;
  absl::StatusOr<std::unique_ptr<File>> LockFile(const std::string& path) override;
  absl::Status RenameFile(const std::string& from, const std::string& to) override;
  absl::Status RemoveFile(const std::string& path) override;
  absl::Status SyncDir(const std::string& dir) override;
  std::unique_ptr<File> Adopt(std::unique_ptr<File> file) override;

 private:
  class FaultFile;
  struct Armed {
    Fault fault;
    int seen = 0;  // matching calls so far
  };
  struct Decision {
    int error = 0;               // 0: the call goes ahead
    int64_t allowed_bytes = -1;  // kWrite with an error: bytes written before it (-1: none)
  };

  // Records the call and decides whether it fails; `bytes` is a write's size.
  Decision Decide(FileOp op, const std::string& path, int64_t bytes);
  std::unique_ptr<File> Wrap(std::unique_ptr<File> file);

  Env* const base_;
  mutable absl::Mutex mutex_;
  std::vector<Armed> faults_ ABSL_GUARDED_BY(mutex_);
  int64_t space_left_ ABSL_GUARDED_BY(mutex_) = -1;
  std::vector<std::pair<FileOp, std::string>> calls_ ABSL_GUARDED_BY(mutex_);
  int64_t fired_ ABSL_GUARDED_BY(mutex_) = 0;
};

}  // namespace qstrr::storage

#endif  // QSTRR_STORAGE_FAULT_ENV_H_
