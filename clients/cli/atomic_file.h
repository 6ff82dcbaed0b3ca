// Output files that appear whole or not at all: written under a temporary name beside the
// target and renamed over it (rename(2) is atomic within a folder), so that a failed or
// interrupted export leaves the target as it was, never half a file.
#ifndef QSTRR_CLIENTS_CLI_ATOMIC_FILE_H_
#define QSTRR_CLIENTS_CLI_ATOMIC_FILE_H_

#include <string>
#include <utility>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace qstrr::cli {

// One file to write. Not thread-safe. A process killed between Create and Commit leaves the
// temporary file (".NAME.tmp-PID") behind; every other way out removes it.
class AtomicFile {
 public:
  // Creates the temporary file in the folder of `path` (with the permissions a new file gets
  // there), so that a target that cannot be written is found before any work is done.
  // Errors (FAILED_PRECONDITION) name `path` and say why: no such folder, permission denied, a
  // folder in the way.
  static absl::StatusOr<AtomicFile> Create(std::string path);

  AtomicFile(AtomicFile&& other) noexcept;
  AtomicFile& operator=(AtomicFile&&) = delete;
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  // Removes the temporary file unless Commit succeeded.
  ~AtomicFile();

  const std::string& path() const { return path_; }

  // Writes all of `data`, flushes it to disk and renames the file to its target, replacing
  // what was there. Errors name the target; the temporary file is removed then. Call once.
  absl::Status Commit(absl::string_view data);

 private:
  AtomicFile(std::string path, std::string temp_path, int fd)
      : path_(std::move(path)), temp_path_(std::move(temp_path)), fd_(fd) {}
  void Discard();

  std::string path_;
  std::string temp_path_;
  int fd_ = -1;  // -1 once closed
  bool committed_ = false;
};

}  // namespace qstrr::cli

#endif  // QSTRR_CLIENTS_CLI_ATOMIC_FILE_H_
