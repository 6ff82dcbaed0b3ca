#include "storage/fault_env.h"

#include <algorithm>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"

namespace qstrr::storage {

namespace {

const char* OpName(FileOp op) {
  switch (op) {
    case FileOp::kOpen:
      return "opening";
    case FileOp::kRead:
      return "reading";
    case FileOp::kWrite:
      return "writing";
    case FileOp::kSync:
      return "syncing";
    case FileOp::kTruncate:
      return "truncating";
    case FileOp::kRename:
      return "renaming";
    case FileOp::kRemove:
      return "removing";
    case FileOp::kSyncDir:
      return "syncing the folder";
  }
  return "?";
}

absl::Status Injected(FileOp op, const std::string& path, int error) {
  return IoError(absl::StrCat(OpName(op), " (injected fault)"), path, error);
}

}  // namespace

class FaultEnv::FaultFile final : public File {
 public:
  FaultFile(FaultEnv* env, std::unique_ptr<File> base) : env_(env), base_(std::move(base)) {}

  const std::string& path() const override { return base_->path(); }

  absl::StatusOr<std::size_t> ReadAt(int64_t offset, std::size_t n, char* dst) override {
    if (int e = env_->Decide(FileOp::kRead, path(), 0).error) {
      return Injected(FileOp::kRead, path(), e);
    }
    return base_->ReadAt(offset, n, dst);
  }

  absl::Status WriteAt(int64_t offset, absl::string_view data) override {
    const Decision d = env_->Decide(FileOp::kWrite, path(), static_cast<int64_t>(data.size()));
    if (d.error == 0) return base_->WriteAt(offset, data);
    if (d.allowed_bytes > 0) {
      // A short write: what fits reaches the file, then the call fails.
      const auto n = static_cast<std::size_t>(
          std::min<int64_t>(d.allowed_bytes, static_cast<int64_t>(data.size())));
      if (auto s = base_->WriteAt(offset, data.substr(0, n)); !s.ok()) return s;
    }
    return Injected(FileOp::kWrite, path(), d.error);
  }

  absl::Status Sync(bool data_only) override {
    if (int e = env_->Decide(FileOp::kSync, path(), 0).error) {
      return Injected(FileOp::kSync, path(), e);
    }
    return base_->Sync(data_only);
  }

  absl::Status Truncate(int64_t size) override {
    if (int e = env_->Decide(FileOp::kTruncate, path(), 0).error) {
      return Injected(FileOp::kTruncate, path(), e);
    }
    return base_->Truncate(size);
  }

  absl::StatusOr<int64_t> Size() override { return base_->Size(); }

 private:
  FaultEnv* const env_;
  const std::unique_ptr<File> base_;
};

void FaultEnv::Inject(Fault fault) {
  absl::MutexLock lock(&mutex_);
  faults_.push_back({std::move(fault), 0});
}

void FaultEnv::LimitSpace(int64_t bytes) {
  absl::MutexLock lock(&mutex_);
  space_left_ = bytes;
}

void FaultEnv::Clear() {
  absl::MutexLock lock(&mutex_);
  faults_.clear();
  space_left_ = -1;
}

int64_t FaultEnv::Calls(FileOp op, absl::string_view path_contains) const {
  absl::MutexLock lock(&mutex_);
  return std::count_if(calls_.begin(), calls_.end(), [&](const auto& call) {
    return call.first == op && absl::StrContains(call.second, path_contains);
  });
}

int64_t FaultEnv::fired() const {
  absl::MutexLock lock(&mutex_);
  return fired_;
}

FaultEnv::Decision FaultEnv::Decide(FileOp op, const std::string& path, int64_t bytes) {
  absl::MutexLock lock(&mutex_);
  calls_.emplace_back(op, path);
  // Every fault counts the call, whichever fires.
  const Fault* firing = nullptr;
  for (Armed& armed : faults_) {
    const Fault& f = armed.fault;
    if (f.op != op || !absl::StrContains(path, f.path_contains)) continue;
    const int seen = armed.seen++;
    const bool due = seen >= f.skip && (f.count == Fault::kForever || seen < f.skip + f.count);
    if (due && firing == nullptr) firing = &f;
  }
  if (firing != nullptr) {
    ++fired_;
    Decision d{firing->error, -1};
    if (op == FileOp::kWrite) {
      d.allowed_bytes = firing->short_bytes == Fault::kHalf ? bytes / 2 : firing->short_bytes;
    }
    return d;
  }
  if (op == FileOp::kWrite && space_left_ >= 0) {
    if (bytes > space_left_) {
      ++fired_;
      Decision d{ENOSPC, space_left_};
      space_left_ = 0;
      return d;
    }
    space_left_ -= bytes;
  }
  return {};
}

std::unique_ptr<File> FaultEnv::Wrap(std::unique_ptr<File> file) {
  return std::make_unique<FaultFile>(this, std::move(file));
}

absl::StatusOr<std::unique_ptr<File>> FaultEnv::OpenFile(const std::string& path, OpenMode mode) {
  if (int e = Decide(FileOp::kOpen, path, 0).error) return Injected(FileOp::kOpen, path, e);
  auto file = base_->OpenFile(path, mode);
  if (!file.ok()) return file.status();
  return Wrap(*std::move(file));
}

absl::StatusOr<std::unique_ptr<File>> FaultEnv::LockFile(const std::string& path) {
  if (int e = Decide(FileOp::kOpen, path, 0).error) return Injected(FileOp::kOpen, path, e);
  auto file = base_->LockFile(path);
  if (!file.ok()) return file.status();
  return Wrap(*std::move(file));
}

absl::Status FaultEnv::RenameFile(const std::string& from, const std::string& to) {
  if (int e = Decide(FileOp::kRename, to, 0).error) return Injected(FileOp::kRename, to, e);
  return base_->RenameFile(from, to);
}

absl::Status FaultEnv::RemoveFile(const std::string& path) {
  if (int e = Decide(FileOp::kRemove, path, 0).error) return Injected(FileOp::kRemove, path, e);
  return base_->RemoveFile(path);
}

absl::Status FaultEnv::SyncDir(const std::string& dir) {
  if (int e = Decide(FileOp::kSyncDir, dir, 0).error) return Injected(FileOp::kSyncDir, dir, e);
  return base_->SyncDir(dir);
}

std::unique_ptr<File> FaultEnv::Adopt(std::unique_ptr<File> file) {
  return Wrap(base_->Adopt(std::move(file)));
}

}  // namespace qstrr::storage
