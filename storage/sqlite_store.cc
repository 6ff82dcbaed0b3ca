// SqliteStore: opening, the lock file, the group-commit writer, the reader pool, and the
// ontology's extensions. The instance base lives in sqlite_entities.cc, sqlite_poses.cc and
// sqlite_relations.cc.
#include "storage/sqlite_store.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "absl/synchronization/notification.h"
#include "storage/schema.h"
#include "storage/sqlite_connection.h"

namespace qstrr::storage {

using ontology::TimeNs;

struct SqliteStore::WriteOp {
  WriteFn apply;
  absl::Status status;
  absl::Notification done;
};

namespace {

// Takes the lock file beside the database; its content is the holder's pid.
absl::StatusOr<int> LockDatabase(const std::string& path) {
  std::string lock_path = path + ".lock";
  int fd = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    return absl::FailedPreconditionError(
        absl::StrCat("cannot open lock file '", lock_path, "': ", std::strerror(errno)));
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    char buffer[32] = {};
    ssize_t n = ::pread(fd, buffer, sizeof(buffer) - 1, 0);
    ::close(fd);
    std::string holder = n > 0 ? absl::StrCat(" (pid ", absl::string_view(buffer, n), ")") : "";
    return absl::FailedPreconditionError(absl::StrCat("database '", path,
                                                      "' is in use by another qstrrd", holder,
                                                      "; stop it first or use another --db"));
  }
  std::string pid = absl::StrCat(::getpid());
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, pid.data(), pid.size(), 0) < 0) {
    // The lock holds without the pid; it only makes the message above less helpful.
  }
  return fd;
}

void UnlockDatabase(int fd) {
  ::flock(fd, LOCK_UN);
  ::close(fd);
}

absl::Status ConfigureWriter(Connection& c) {
  // WAL: readers see a snapshot while the writer appends. synchronous=FULL: a commit is on
  // disk before the write is acknowledged.
  for (const char* pragma :
       {"PRAGMA journal_mode = WAL", "PRAGMA synchronous = FULL", "PRAGMA foreign_keys = ON",
        "PRAGMA busy_timeout = 5000", "PRAGMA wal_autocheckpoint = 4000"}) {
    if (auto s = c.Exec(pragma); !s.ok()) return s;
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<std::unique_ptr<SqliteStore>> SqliteStore::Open(const std::string& path,
                                                               SqliteOptions options) {
  auto lock_fd = LockDatabase(path);
  if (!lock_fd.ok()) return lock_fd.status();
  auto fail = [&](absl::Status s) {
    UnlockDatabase(*lock_fd);
    return s;
  };
  auto writer = Connection::Open(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  if (!writer.ok()) return fail(writer.status());
  if (auto s = ConfigureWriter(**writer); !s.ok()) return fail(s);
  if (auto s = Migrate(**writer); !s.ok()) return fail(s);
  TimeNs last_record_time = 0;
  {
    auto stmt = (*writer)->Prepare("SELECT value FROM store_meta WHERE key = 'last_record_time'");
    if (!stmt.ok()) return fail(stmt.status());
    auto row = (*stmt)->Step();
    if (!row.ok()) return fail(row.status());
    if (*row) last_record_time = (*stmt)->Int(0);
  }
  const std::string points = path + "-points";
  const int points_fd = ::open(points.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (points_fd < 0) {
    return fail(absl::FailedPreconditionError(
        absl::StrCat("cannot open the points file '", points, "': ", std::strerror(errno))));
  }
  const off_t points_end = ::lseek(points_fd, 0, SEEK_END);
  {
    // The rows' points must be in the file: one restored without it, or cut short, would have
    // new chunks written over points old rows refer to.
    auto stmt = (*writer)->Prepare(
        "SELECT max(e) FROM (SELECT max(blob_offset + xyz_bytes + normals_bytes + "
        "intensity_bytes + labels_bytes) AS e FROM map_chunks UNION ALL SELECT "
        "max(blob_offset + 12 * points) FROM opi_observations)");
    if (!stmt.ok()) return fail(stmt.status());
    auto row = (*stmt)->Step();
    if (!row.ok()) return fail(row.status());
    if (*row && !(*stmt)->IsNull(0) && (*stmt)->Int(0) > points_end) {
      ::close(points_fd);
      return fail(absl::DataLossError(absl::StrCat(
          "the points file '", points, "' holds ", points_end, " bytes, the database refers to ",
          (*stmt)->Int(0), ": restore it together with the database")));
    }
  }
  return std::unique_ptr<SqliteStore>(new SqliteStore(path, options, *lock_fd, *std::move(writer),
                                                      last_record_time, points_fd, points_end));
}

SqliteStore::SqliteStore(std::string path, SqliteOptions options, int lock_fd,
                         std::unique_ptr<Connection> writer, TimeNs last_record_time,
                         int points_fd, int64_t points_end)
    : path_(std::move(path)),
      options_(options),
      lock_fd_(lock_fd),
      writer_(std::move(writer)),
      last_record_time_(last_record_time),
      points_fd_(points_fd),
      points_end_(points_end) {
  writer_thread_ = std::thread([this] { WriterLoop(); });
}

SqliteStore::~SqliteStore() {
  {
    absl::MutexLock lock(&queue_mutex_);
    stopping_ = true;
  }
  writer_thread_.join();
  {
    absl::MutexLock lock(&readers_mutex_);
    idle_readers_.clear();
  }
  writer_.reset();
  ::close(points_fd_);
  UnlockDatabase(lock_fd_);
}

absl::Status SqliteStore::SyncPoints() {
  if (::fdatasync(points_fd_) != 0) {
    return absl::InternalError(absl::StrCat("syncing the points file: ", std::strerror(errno)));
  }
  return absl::OkStatus();
}

absl::StatusOr<int64_t> SqliteStore::AppendPoints(
    std::initializer_list<const std::string*> parts, bool sync) {
  const int64_t begin = points_end_;
  int64_t at = begin;
  for (const std::string* part : parts) {
    std::size_t done = 0;
    while (done < part->size()) {
      const ssize_t n = ::pwrite(points_fd_, part->data() + done, part->size() - done, at);
      if (n < 0) {
        if (errno == EINTR) continue;
        return absl::InternalError(absl::StrCat("writing the points file: ", std::strerror(errno)));
      }
      done += static_cast<std::size_t>(n);
      at += n;
    }
  }
  points_end_ = at;
  if (sync && at > begin) {
    if (auto s = SyncPoints(); !s.ok()) return s;
  }
  return begin;
}

absl::Status SqliteStore::Write(WriteFn apply) {
  WriteOp op{std::move(apply), absl::OkStatus(), {}};
  {
    absl::MutexLock lock(&queue_mutex_);
    if (stopping_) return absl::UnavailableError("the store is shutting down");
    queue_.push_back(&op);
  }
  op.done.WaitForNotification();
  return op.status;
}

void SqliteStore::WriterLoop() {
  std::vector<WriteOp*> group;
  while (true) {
    {
      absl::MutexLock lock(&queue_mutex_);
      queue_mutex_.Await(absl::Condition(
          +[](SqliteStore* s) ABSL_EXCLUSIVE_LOCKS_REQUIRED(s->queue_mutex_) {
            return s->stopping_ || !s->queue_.empty();
          },
          this));
      if (queue_.empty()) return;  // stopping, and every queued write is done
      while (!queue_.empty() && static_cast<int>(group.size()) < options_.max_group) {
        group.push_back(queue_.front());
        queue_.pop_front();
      }
    }
    CommitGroup(group);
    for (WriteOp* op : group) op->done.Notify();
    group.clear();
  }
}

void SqliteStore::CommitGroup(std::vector<WriteOp*>& group) {
  Connection& db = *writer_;
  // Record times strictly increase from one transaction to the next, even if the clock steps
  // back.
  TimeNs record_time = std::max(ontology::Now(), last_record_time_ + 1);
  if (absl::Status s = db.Exec("BEGIN IMMEDIATE"); !s.ok()) {
    for (WriteOp* op : group) op->status = s;
    return;
  }
  for (WriteOp* op : group) {
    absl::Status s = db.Exec("SAVEPOINT op");
    if (s.ok()) s = op->apply(db, record_time);
    if (!db.InTransaction()) {
      // SQLite rolled the whole transaction back (e.g. disk full): nothing of the group stays.
      absl::Status lost = s.ok() ? absl::InternalError("the transaction was rolled back") : s;
      for (WriteOp* other : group) other->status = lost;
      return;
    }
    if (s.ok()) {
      s = db.Exec("RELEASE op");
    } else {
      (void)db.Exec("ROLLBACK TO op");
      (void)db.Exec("RELEASE op");
    }
    op->status = s;
  }
  absl::Status s;
  {
    auto meta = db.Prepare("UPDATE store_meta SET value = ?1 WHERE key = 'last_record_time'");
    s = meta.ok() ? (*meta)->Bind(1, record_time).Run() : meta.status();
  }
  if (s.ok()) s = db.Exec("COMMIT");
  if (!s.ok()) {
    (void)db.Exec("ROLLBACK");
    for (WriteOp* op : group) {
      if (op->status.ok()) op->status = s;
    }
    return;
  }
  last_record_time_ = record_time;
}

absl::StatusOr<std::unique_ptr<Connection>> SqliteStore::AcquireReader() {
  {
    absl::MutexLock lock(&readers_mutex_);
    if (!idle_readers_.empty()) {
      auto reader = std::move(idle_readers_.back());
      idle_readers_.pop_back();
      return reader;
    }
  }
  auto reader = Connection::Open(path_, SQLITE_OPEN_READONLY);
  if (!reader.ok()) return reader.status();
  if (auto s = (*reader)->Exec("PRAGMA busy_timeout = 5000"); !s.ok()) return s;
  return reader;
}

void SqliteStore::ReleaseReader(std::unique_ptr<Connection> reader) {
  absl::MutexLock lock(&readers_mutex_);
  if (static_cast<int>(idle_readers_.size()) < options_.max_readers) {
    idle_readers_.push_back(std::move(reader));
  }
}

absl::Status SqliteStore::Read(const std::function<absl::Status(Connection&)>& read) {
  auto reader = AcquireReader();
  if (!reader.ok()) return reader.status();
  absl::Status s = ReadTransaction(**reader, [&] { return read(**reader); });
  ReleaseReader(*std::move(reader));
  return s;
}

absl::StatusOr<std::vector<ontology::OntologyChange>> SqliteStore::ListOntologyChanges(
    ontology::ReadOptions read) {
  std::vector<ontology::OntologyChange> changes;
  absl::Status s = Read([&](Connection& db) -> absl::Status {
    auto stmt = db.Prepare(
        "SELECT version, record_time, definition FROM ontology_changes "
        "WHERE record_time <= ?1 ORDER BY version");
    if (!stmt.ok()) return stmt.status();
    (*stmt)->Bind(1, read.as_of);
    while (true) {
      auto row = (*stmt)->Step();
      if (!row.ok()) return row.status();
      if (!*row) return absl::OkStatus();
      changes.push_back({(*stmt)->Int(0), (*stmt)->Int(1), (*stmt)->Text(2)});
    }
  });
  if (!s.ok()) return s;
  return changes;
}

absl::StatusOr<ontology::OntologyChange> SqliteStore::AppendOntologyChange(std::string definition) {
  ontology::OntologyChange change;
  change.definition = std::move(definition);
  absl::Status s = Write([&](Connection& db, TimeNs record_time) -> absl::Status {
    auto stmt = db.Prepare(
        "INSERT INTO ontology_changes(version, record_time, definition) "
        "SELECT COALESCE(MAX(version), 0) + 1, ?1, ?2 FROM ontology_changes RETURNING version");
    if (!stmt.ok()) return stmt.status();
    (*stmt)->Bind(1, record_time).Bind(2, change.definition);
    auto row = (*stmt)->Step();
    if (!row.ok()) return row.status();
    change.version = (*stmt)->Int(0);
    change.record_time = record_time;
    return (*stmt)->Run();
  });
  if (!s.ok()) return s;
  return change;
}

}  // namespace qstrr::storage
