#include "storage/sqlite_vfs.h"

#include <sqlite3.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>

#include "absl/strings/str_cat.h"

namespace qstrr::storage {

struct EnvVfs::State {
  sqlite3_vfs vfs;  // pAppData points back here
  sqlite3_vfs* real = nullptr;
  Env* env = nullptr;
  std::string name;
};

namespace {

thread_local std::optional<absl::Status> last_error;

// Returns `rc` (a failure) after keeping `status` for SqliteError.
int Fail(const absl::Status& status, int rc) {
  last_error = status;
  return status.code() == absl::StatusCode::kResourceExhausted ? SQLITE_FULL : rc;
}

// A file the unix VFS opened, as a File: what Env::Adopt receives.
class SqliteFile final : public File {
 public:
  SqliteFile(std::string path, sqlite3_file* real) : path_(std::move(path)), real_(real) {}

  const std::string& path() const override { return path_; }

  absl::StatusOr<std::size_t> ReadAt(int64_t offset, std::size_t n, char* dst) override {
    const int rc = real_->pMethods->xRead(real_, dst, static_cast<int>(n), offset);
    if (rc == SQLITE_OK) return n;
    if (rc == SQLITE_IOERR_SHORT_READ) {
      auto size = Size();
      if (!size.ok()) return size.status();
      return static_cast<std::size_t>(std::clamp<int64_t>(*size - offset, 0, n));
    }
    return Error(absl::StrCat("reading ", n, " bytes at ", offset, " of"), rc);
  }

  absl::Status WriteAt(int64_t offset, absl::string_view data) override {
    const int rc =
        real_->pMethods->xWrite(real_, data.data(), static_cast<int>(data.size()), offset);
    if (rc == SQLITE_OK) return absl::OkStatus();
    return Error(absl::StrCat("writing ", data.size(), " bytes at ", offset, " of"), rc);
  }

  absl::Status Sync(bool data_only) override {
    // SQLITE_SYNC_FULL (F_FULLFSYNC) would only matter on macOS.
    const int flags = SQLITE_SYNC_NORMAL | (data_only ? SQLITE_SYNC_DATAONLY : 0);
    const int rc = real_->pMethods->xSync(real_, flags);
    if (rc == SQLITE_OK) return absl::OkStatus();
    return Error("syncing", rc);
  }

  absl::Status Truncate(int64_t size) override {
    const int rc = real_->pMethods->xTruncate(real_, size);
    if (rc == SQLITE_OK) return absl::OkStatus();
    return Error(absl::StrCat("truncating to ", size, " bytes"), rc);
  }

  absl::StatusOr<int64_t> Size() override {
    sqlite3_int64 size = 0;
    const int rc = real_->pMethods->xFileSize(real_, &size);
    if (rc != SQLITE_OK) return Error("reading the size of", rc);
    return static_cast<int64_t>(size);
  }

 private:
  absl::Status Error(absl::string_view op, int rc) const {
    const int error = errno;
    return IoError(op, path_, (rc & 0xff) == SQLITE_FULL ? ENOSPC : error != 0 ? error : EIO);
  }

  const std::string path_;
  sqlite3_file* const real_;
};

// What SQLite allocates for each file (szOsFile): this, then the unix VFS's own file.
struct ShimFile {
  sqlite3_file base;
  File* file;          // owned; deleted in Close
  sqlite3_file* real;  // just after this struct
};
constexpr int kShimSize = (sizeof(ShimFile) + 15) & ~15;

ShimFile* Shim(sqlite3_file* f) { return reinterpret_cast<ShimFile*>(f); }
sqlite3_file* Real(sqlite3_file* f) { return Shim(f)->real; }
EnvVfs::State* StateOf(sqlite3_vfs* vfs) { return static_cast<EnvVfs::State*>(vfs->pAppData); }
sqlite3_vfs* RealVfs(sqlite3_vfs* vfs) { return StateOf(vfs)->real; }

int Close(sqlite3_file* f) {
  ShimFile* shim = Shim(f);
  delete shim->file;
  shim->file = nullptr;
  return shim->real->pMethods->xClose(shim->real);
}

int Read(sqlite3_file* f, void* buffer, int amount, sqlite3_int64 offset) {
  auto got =
      Shim(f)->file->ReadAt(offset, static_cast<std::size_t>(amount), static_cast<char*>(buffer));
  if (!got.ok()) return Fail(got.status(), SQLITE_IOERR_READ);
  if (*got < static_cast<std::size_t>(amount)) {
    // SQLite requires the rest zeroed.
    std::memset(static_cast<char*>(buffer) + *got, 0, amount - *got);
    return SQLITE_IOERR_SHORT_READ;
  }
  return SQLITE_OK;
}

int Write(sqlite3_file* f, const void* data, int amount, sqlite3_int64 offset) {
  absl::Status s =
      Shim(f)->file->WriteAt(offset, absl::string_view(static_cast<const char*>(data), amount));
  return s.ok() ? SQLITE_OK : Fail(s, SQLITE_IOERR_WRITE);
}

int Truncate(sqlite3_file* f, sqlite3_int64 size) {
  absl::Status s = Shim(f)->file->Truncate(size);
  return s.ok() ? SQLITE_OK : Fail(s, SQLITE_IOERR_TRUNCATE);
}

int Sync(sqlite3_file* f, int flags) {
  absl::Status s = Shim(f)->file->Sync((flags & SQLITE_SYNC_DATAONLY) != 0);
  return s.ok() ? SQLITE_OK : Fail(s, SQLITE_IOERR_FSYNC);
}

int FileSize(sqlite3_file* f, sqlite3_int64* size) {
  auto got = Shim(f)->file->Size();
  if (!got.ok()) return Fail(got.status(), SQLITE_IOERR_FSTAT);
  *size = *got;
  return SQLITE_OK;
}

// The rest goes to the unix VFS's file as it is.
int Lock(sqlite3_file* f, int level) { return Real(f)->pMethods->xLock(Real(f), level); }
int Unlock(sqlite3_file* f, int level) { return Real(f)->pMethods->xUnlock(Real(f), level); }
int CheckReservedLock(sqlite3_file* f, int* out) {
  return Real(f)->pMethods->xCheckReservedLock(Real(f), out);
}
int FileControl(sqlite3_file* f, int op, void* arg) {
  return Real(f)->pMethods->xFileControl(Real(f), op, arg);
}
int SectorSize(sqlite3_file* f) { return Real(f)->pMethods->xSectorSize(Real(f)); }
int DeviceCharacteristics(sqlite3_file* f) {
  return Real(f)->pMethods->xDeviceCharacteristics(Real(f));
}
int ShmMap(sqlite3_file* f, int page, int page_size, int extend, void volatile** out) {
  return Real(f)->pMethods->xShmMap(Real(f), page, page_size, extend, out);
}
int ShmLock(sqlite3_file* f, int offset, int n, int flags) {
  return Real(f)->pMethods->xShmLock(Real(f), offset, n, flags);
}
void ShmBarrier(sqlite3_file* f) { Real(f)->pMethods->xShmBarrier(Real(f)); }
int ShmUnmap(sqlite3_file* f, int delete_flag) {
  return Real(f)->pMethods->xShmUnmap(Real(f), delete_flag);
}

// Version 2: shared memory (WAL) but no xFetch, so SQLite does not map the database into
// memory and reads it through Read.
const sqlite3_io_methods kMethods = {2,
                                     Close,
                                     Read,
                                     Write,
                                     Truncate,
                                     Sync,
                                     FileSize,
                                     Lock,
                                     Unlock,
                                     CheckReservedLock,
                                     FileControl,
                                     SectorSize,
                                     DeviceCharacteristics,
                                     ShmMap,
                                     ShmLock,
                                     ShmBarrier,
                                     ShmUnmap,
                                     nullptr,
                                     nullptr};

int Open(sqlite3_vfs* vfs, sqlite3_filename name, sqlite3_file* f, int flags, int* out_flags) {
  ShimFile* shim = Shim(f);
  shim->base.pMethods = nullptr;  // SQLite calls Close only once this is set
  shim->file = nullptr;
  shim->real = reinterpret_cast<sqlite3_file*>(reinterpret_cast<char*>(f) + kShimSize);
  sqlite3_vfs* real = RealVfs(vfs);
  const int rc = real->xOpen(real, name, shim->real, flags, out_flags);
  if (rc != SQLITE_OK) {
    if (shim->real->pMethods != nullptr) shim->real->pMethods->xClose(shim->real);
    return rc;
  }
  if (shim->real->pMethods->iVersion < 2) {
    // Not the unix VFS's files: nothing here could forward their shared memory.
    shim->real->pMethods->xClose(shim->real);
    return SQLITE_CANTOPEN;
  }
  std::string path = name != nullptr ? name : "(a temporary file of SQLite)";
  shim->file =
      StateOf(vfs)->env->Adopt(std::make_unique<SqliteFile>(std::move(path), shim->real)).release();
  shim->base.pMethods = &kMethods;
  return SQLITE_OK;
}

int Delete(sqlite3_vfs* vfs, const char* name, int sync_dir) {
  return RealVfs(vfs)->xDelete(RealVfs(vfs), name, sync_dir);
}
int Access(sqlite3_vfs* vfs, const char* name, int flags, int* out) {
  return RealVfs(vfs)->xAccess(RealVfs(vfs), name, flags, out);
}
int FullPathname(sqlite3_vfs* vfs, const char* name, int n, char* out) {
  return RealVfs(vfs)->xFullPathname(RealVfs(vfs), name, n, out);
}
void* DlOpen(sqlite3_vfs* vfs, const char* name) {
  return RealVfs(vfs)->xDlOpen(RealVfs(vfs), name);
}
void DlError(sqlite3_vfs* vfs, int n, char* out) { RealVfs(vfs)->xDlError(RealVfs(vfs), n, out); }
void (*DlSym(sqlite3_vfs* vfs, void* handle, const char* symbol))(void) {
  return RealVfs(vfs)->xDlSym(RealVfs(vfs), handle, symbol);
}
void DlClose(sqlite3_vfs* vfs, void* handle) { RealVfs(vfs)->xDlClose(RealVfs(vfs), handle); }
int Randomness(sqlite3_vfs* vfs, int n, char* out) {
  return RealVfs(vfs)->xRandomness(RealVfs(vfs), n, out);
}
int Sleep(sqlite3_vfs* vfs, int micros) { return RealVfs(vfs)->xSleep(RealVfs(vfs), micros); }
int CurrentTime(sqlite3_vfs* vfs, double* out) {
  return RealVfs(vfs)->xCurrentTime(RealVfs(vfs), out);
}
int GetLastError(sqlite3_vfs* vfs, int n, char* out) {
  return RealVfs(vfs)->xGetLastError(RealVfs(vfs), n, out);
}
int CurrentTimeInt64(sqlite3_vfs* vfs, sqlite3_int64* out) {
  return RealVfs(vfs)->xCurrentTimeInt64(RealVfs(vfs), out);
}
int SetSystemCall(sqlite3_vfs* vfs, const char* name, sqlite3_syscall_ptr call) {
  return RealVfs(vfs)->xSetSystemCall(RealVfs(vfs), name, call);
}
sqlite3_syscall_ptr GetSystemCall(sqlite3_vfs* vfs, const char* name) {
  return RealVfs(vfs)->xGetSystemCall(RealVfs(vfs), name);
}
const char* NextSystemCall(sqlite3_vfs* vfs, const char* name) {
  return RealVfs(vfs)->xNextSystemCall(RealVfs(vfs), name);
}

}  // namespace

absl::StatusOr<std::unique_ptr<EnvVfs>> EnvVfs::Register(Env* env) {
  static std::atomic<int> next{0};
  sqlite3_vfs* real = sqlite3_vfs_find("unix");
  if (real == nullptr) return absl::InternalError("SQLite has no \"unix\" VFS");
  auto state = std::make_unique<State>();
  state->real = real;
  state->env = env;
  state->name = absl::StrCat("qstrr-env-", next++);
  sqlite3_vfs& v = state->vfs;
  std::memset(&v, 0, sizeof(v));
  v.iVersion = std::min(real->iVersion, 3);
  v.szOsFile = kShimSize + real->szOsFile;
  v.mxPathname = real->mxPathname;
  v.zName = state->name.c_str();
  v.pAppData = state.get();
  v.xOpen = Open;
  v.xDelete = Delete;
  v.xAccess = Access;
  v.xFullPathname = FullPathname;
  v.xDlOpen = DlOpen;
  v.xDlError = DlError;
  v.xDlSym = DlSym;
  v.xDlClose = DlClose;
  v.xRandomness = Randomness;
  v.xSleep = Sleep;
  v.xCurrentTime = CurrentTime;
  v.xGetLastError = GetLastError;
  if (v.iVersion >= 2) v.xCurrentTimeInt64 = CurrentTimeInt64;
  if (v.iVersion >= 3) {
    v.xSetSystemCall = SetSystemCall;
    v.xGetSystemCall = GetSystemCall;
    v.xNextSystemCall = NextSystemCall;
  }
  if (int rc = sqlite3_vfs_register(&v, /*makeDflt=*/0); rc != SQLITE_OK) {
    return absl::InternalError(absl::StrCat("registering the VFS: ", sqlite3_errstr(rc)));
  }
  return std::unique_ptr<EnvVfs>(new EnvVfs(std::move(state)));
}

EnvVfs::EnvVfs(std::unique_ptr<State> state) : state_(std::move(state)) {}

EnvVfs::~EnvVfs() { sqlite3_vfs_unregister(&state_->vfs); }

const char* EnvVfs::name() const { return state_->name.c_str(); }

std::optional<absl::Status> TakeLastVfsError() {
  std::optional<absl::Status> error = std::move(last_error);
  last_error.reset();
  return error;
}

void ClearLastVfsError() { last_error.reset(); }

}  // namespace qstrr::storage
