#include "clients/cli/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "absl/strings/str_cat.h"

namespace qstrr::cli {
namespace {

absl::Status Failed(const std::string& path, int error) {
  return absl::FailedPreconditionError(
      absl::StrCat("cannot write ", path, ": ", std::strerror(error)));
}

}  // namespace

absl::StatusOr<AtomicFile> AtomicFile::Create(std::string path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    return absl::FailedPreconditionError(absl::StrCat("cannot write ", path, ": it is a folder"));
  }
  const std::filesystem::path target(path);
  const std::filesystem::path folder = target.parent_path();
  const std::string prefix =
      (folder / absl::StrCat(".", target.filename().string(), ".tmp-", ::getpid())).string();
  // O_EXCL: never write into a file someone else made; a left-over one gets the next suffix.
  for (int attempt = 0; attempt < 100; ++attempt) {
    std::string temp = attempt == 0 ? prefix : absl::StrCat(prefix, "-", attempt);
    const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) return AtomicFile(std::move(path), std::move(temp), fd);
    if (errno != EEXIST) return Failed(path, errno);
  }
  return absl::FailedPreconditionError(
      absl::StrCat("cannot write ", path, ": no free temporary name beside it (", prefix, ")"));
}

AtomicFile::AtomicFile(AtomicFile&& other) noexcept
    : path_(std::move(other.path_)),
      temp_path_(std::move(other.temp_path_)),
      fd_(other.fd_),
      committed_(other.committed_) {
  other.fd_ = -1;
  other.committed_ = true;  // nothing left for the moved-from one to remove
}

AtomicFile::~AtomicFile() {
  if (!committed_) Discard();
}

void AtomicFile::Discard() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  ::unlink(temp_path_.c_str());
}

absl::Status AtomicFile::Commit(absl::string_view data) {
  if (fd_ < 0) return absl::FailedPreconditionError(absl::StrCat(path_, ": written already"));
  const char* p = data.data();
  size_t left = data.size();
  while (left > 0) {
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int error = errno;
      Discard();
      return Failed(path_, error);
    }
    p += n;
    left -= static_cast<size_t>(n);
  }
  // Synced before the rename: after a crash the target is the old file or the whole new one.
  int error = ::fsync(fd_) == 0 ? 0 : errno;
  if (::close(fd_) != 0 && error == 0) error = errno;
  fd_ = -1;
  if (error != 0) {
    Discard();
    return Failed(path_, error);
  }
  if (::rename(temp_path_.c_str(), path_.c_str()) != 0) {
    const int error = errno;
    Discard();
    return Failed(path_, error);
  }
  committed_ = true;
  return absl::OkStatus();
}

}  // namespace qstrr::cli
