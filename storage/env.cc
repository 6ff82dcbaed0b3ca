// The POSIX Env: the real file system, with the system calls retried on EINTR and short counts.
#include "storage/env.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "absl/strings/str_cat.h"

namespace qstrr::storage {
namespace {

class PosixFile final : public File {
 public:
  PosixFile(std::string path, int fd) : path_(std::move(path)), fd_(fd) {}
  ~PosixFile() override { ::close(fd_); }  // also releases a LockFile's lock

  const std::string& path() const override { return path_; }
  int fd() const { return fd_; }

  absl::StatusOr<std::size_t> ReadAt(int64_t offset, std::size_t n, char* dst) override {
    std::size_t done = 0;
    while (done < n) {
      const ssize_t got = ::pread(fd_, dst + done, n - done, offset + done);
      if (got < 0) {
        if (errno == EINTR) continue;
        return IoError(absl::StrCat("reading ", n, " bytes at ", offset, " of"), path_, errno);
      }
      if (got == 0) break;  // the end of the file
      done += static_cast<std::size_t>(got);
    }
    return done;
  }

  absl::Status WriteAt(int64_t offset, absl::string_view data) override {
    std::size_t done = 0;
    while (done < data.size()) {
      const ssize_t put = ::pwrite(fd_, data.data() + done, data.size() - done, offset + done);
      if (put < 0 && errno == EINTR) continue;
      if (put <= 0) {
        // pwrite writes nothing without an error only when no space is left.
        return IoError(absl::StrCat("writing ", data.size(), " bytes at ", offset, " of"), path_,
                       put < 0 ? errno : ENOSPC);
      }
      done += static_cast<std::size_t>(put);
    }
    return absl::OkStatus();
  }

  absl::Status Sync(bool data_only) override {
    if ((data_only ? ::fdatasync(fd_) : ::fsync(fd_)) != 0) {
      return IoError("syncing", path_, errno);
    }
    return absl::OkStatus();
  }

  absl::Status Truncate(int64_t size) override {
    if (::ftruncate(fd_, size) != 0) {
      return IoError(absl::StrCat("truncating to ", size, " bytes"), path_, errno);
    }
    return absl::OkStatus();
  }

  absl::StatusOr<int64_t> Size() override {
    struct stat st;
    if (::fstat(fd_, &st) != 0) return IoError("reading the size of", path_, errno);
    return static_cast<int64_t>(st.st_size);
  }

 private:
  const std::string path_;
  const int fd_;
};

class PosixEnv final : public Env {
 public:
  absl::StatusOr<std::unique_ptr<File>> OpenFile(const std::string& path, OpenMode mode) override {
    int flags = O_CLOEXEC;
    switch (mode) {
      case OpenMode::kReadOnly:
        flags |= O_RDONLY;
        break;
      case OpenMode::kReadWrite:
        flags |= O_RDWR;
        break;
      case OpenMode::kCreate:
        flags |= O_RDWR | O_CREAT;
        break;
    }
    const int fd = ::open(path.c_str(), flags, 0644);
    if (fd < 0) return IoError("opening", path, errno);
    return std::make_unique<PosixFile>(path, fd);
  }

  absl::StatusOr<std::unique_ptr<File>> LockFile(const std::string& path) override {
    auto file = OpenFile(path, OpenMode::kCreate);
    if (!file.ok()) return file.status();
    const int fd = static_cast<PosixFile&>(**file).fd();
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      if (errno == EWOULDBLOCK) {
        return absl::AbortedError(absl::StrCat("'", path, "' is locked by another process"));
      }
      return IoError("locking", path, errno);
    }
    return file;
  }

  absl::Status RenameFile(const std::string& from, const std::string& to) override {
    if (::rename(from.c_str(), to.c_str()) != 0) {
      return IoError(absl::StrCat("renaming '", from, "' to"), to, errno);
    }
    return absl::OkStatus();
  }

  absl::Status RemoveFile(const std::string& path) override {
    if (::unlink(path.c_str()) != 0) return IoError("removing", path, errno);
    return absl::OkStatus();
  }

  absl::Status SyncDir(const std::string& dir) override {
    const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return IoError("opening the folder", dir, errno);
    const int rc = ::fsync(fd);
    const int error = errno;
    ::close(fd);
    if (rc != 0) return IoError("syncing the folder", dir, error);
    return absl::OkStatus();
  }
};

}  // namespace

Env* Env::Default() {
  static Env* const env = new PosixEnv;
  return env;
}

absl::Status IoError(absl::string_view op, absl::string_view path, int error) {
  std::string message = absl::StrCat(op, " '", path, "': ", std::strerror(error));
  switch (error) {
    case ENOSPC:
    case EDQUOT:
      return absl::ResourceExhaustedError(
          absl::StrCat(message, error == ENOSPC ? " (the disk is full" : " (the quota is used up",
                       ": free space, then retry)"));
    case EACCES:
    case EPERM:
    case EROFS:
    case ENOENT:
    case ENOTDIR:
    case EISDIR:
    case ENAMETOOLONG:
    case ELOOP:
      return absl::FailedPreconditionError(message);
    default:
      return absl::UnavailableError(message);
  }
}

int ErrnoOf(const absl::Status& status) {
  switch (status.code()) {
    case absl::StatusCode::kOk:
      return 0;
    case absl::StatusCode::kResourceExhausted:
      return ENOSPC;
    case absl::StatusCode::kFailedPrecondition:
      return EACCES;
    default:
      return EIO;
  }
}

std::string DirName(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

}  // namespace qstrr::storage
