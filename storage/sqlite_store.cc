// SqliteStore: opening, the lock file, the group-commit writer, the reader pool, and the
// ontology's extensions. The instance base lives in sqlite_entities.cc, sqlite_poses.cc and
// sqlite_relations.cc.
#include "storage/sqlite_store.h"

#include <unistd.h>

#include <algorithm>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "absl/synchronization/notification.h"
#include "storage/schema.h"
#include "storage/sqlite_connection.h"
#include "storage/sqlite_vfs.h"

namespace qstrr::storage {

using ontology::TimeNs;

struct SqliteStore::WriteOp {
  WriteFn apply;
  absl::Status status;
  absl::Notification done;
};

namespace {

// Takes the lock file beside the database; its content is the holder's pid.
absl::StatusOr<std::unique_ptr<File>> LockDatabase(Env& env, const std::string& path) {
  const std::string lock_path = path + ".lock";
  auto lock = env.LockFile(lock_path);
  if (absl::IsAborted(lock.status())) {
    std::string holder;
    if (auto file = env.OpenFile(lock_path, OpenMode::kReadOnly); file.ok()) {
      char buffer[32] = {};
      auto n = (*file)->ReadAt(0, sizeof(buffer) - 1, buffer);
      if (n.ok() && *n > 0) holder = absl::StrCat(" (pid ", absl::string_view(buffer, *n), ")");
    }
    return absl::FailedPreconditionError(absl::StrCat("database '", path,
                                                      "' is in use by another qstrrd", holder,
                                                      "; stop it first or use another --db"));
  }
  if (!lock.ok()) {
    return absl::Status(lock.status().code(),
                        absl::StrCat("cannot take the lock file: ", lock.status().message()));
  }
  // The lock holds without the pid; it only makes the message above less helpful.
  if ((*lock)->Truncate(0).ok()) (void)(*lock)->WriteAt(0, absl::StrCat(::getpid()));
  return lock;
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
  if (options.env == nullptr) options.env = Env::Default();
  if (options.max_readers < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("max_readers: must be at least 1, not ", options.max_readers));
  }
  Env& env = *options.env;
  // Destroyed in reverse order on failure: the connection before the VFS it uses.
  auto lock = LockDatabase(env, path);
  if (!lock.ok()) return lock.status();
  auto vfs = EnvVfs::Register(&env);
  if (!vfs.ok()) return vfs.status();
  auto writer =
      Connection::Open(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, (*vfs)->name());
  if (!writer.ok()) return writer.status();
  if (auto s = ConfigureWriter(**writer); !s.ok()) return s;
  if (auto s = Migrate(**writer); !s.ok()) return s;
  TimeNs last_record_time = 0;
  {
    auto stmt = (*writer)->Prepare("SELECT value FROM store_meta WHERE key = 'last_record_time'");
    if (!stmt.ok()) return stmt.status();
    auto row = (*stmt)->Step();
    if (!row.ok()) return row.status();
    if (*row) last_record_time = (*stmt)->Int(0);
  }
  const std::string points_path = path + "-points";
  auto points = env.OpenFile(points_path, OpenMode::kCreate);
  if (!points.ok()) {
    return absl::Status(points.status().code(), absl::StrCat("cannot open the points file: ",
                                                             points.status().message()));
  }
  // The points file may be new: its entry in the folder must be durable before rows refer to
  // it (SQLite syncs the folder for its own files).
  if (auto s = env.SyncDir(DirName(path)); !s.ok()) return s;
  auto points_end = (*points)->Size();
  if (!points_end.ok()) return points_end.status();
  {
    // The rows' points must be in the file: one restored without it, or cut short, would have
    // new chunks written over points old rows refer to. Bytes past what rows refer to are
    // left from a write that failed or was cut off by a crash: nothing refers to them, and new
    // points are written after them.
    auto stmt = (*writer)->Prepare(
        "SELECT max(e) FROM (SELECT max(blob_offset + xyz_bytes + normals_bytes + "
        "intensity_bytes + labels_bytes) AS e FROM map_chunks UNION ALL SELECT "
        "max(blob_offset + 12 * points) FROM opi_observations)");
    if (!stmt.ok()) return stmt.status();
    auto row = (*stmt)->Step();
    if (!row.ok()) return row.status();
    if (*row && !(*stmt)->IsNull(0) && (*stmt)->Int(0) > *points_end) {
      return absl::DataLossError(absl::StrCat(
          "the points file '", points_path, "' holds ", *points_end,
          " bytes, the database refers to ", (*stmt)->Int(0),
          ": restore it together with the database"));
    }
  }
  return std::unique_ptr<SqliteStore>(
      new SqliteStore(path, options, *std::move(lock), *std::move(vfs), *std::move(writer),
                      last_record_time, *std::move(points), *points_end));
}

SqliteStore::SqliteStore(std::string path, SqliteOptions options, std::unique_ptr<File> lock,
                         std::unique_ptr<EnvVfs> vfs, std::unique_ptr<Connection> writer,
                         TimeNs last_record_time, std::unique_ptr<File> points,
                         int64_t points_end)
    : path_(std::move(path)),
      options_(options),
      lock_(std::move(lock)),
      vfs_(std::move(vfs)),
      writer_(std::move(writer)),
      last_record_time_(last_record_time),
      points_(std::move(points)),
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
  vfs_.reset();
  // The points file, then the lock, as the members go.
}

absl::Status SqliteStore::SyncPoints() { return points_->Sync(/*data_only=*/true); }

absl::StatusOr<int64_t> SqliteStore::AppendPoints(
    std::initializer_list<const std::string*> parts, bool sync) {
  const int64_t begin = points_end_;
  int64_t at = begin;
  for (const std::string* part : parts) {
    if (auto s = points_->WriteAt(at, *part); !s.ok()) return s;
    at += static_cast<int64_t>(part->size());
  }
  if (sync && at > begin) {
    if (auto s = SyncPoints(); !s.ok()) return s;
  }
  points_end_ = at;
  return begin;
}

void SqliteStore::RewindPoints(int64_t end) {
  points_end_ = end;
  // Cut off what the failed write appended (a short write too), so that its bytes do not take
  // the space of other writes on a full disk. If this fails they are overwritten later.
  auto size = points_->Size();
  if (size.ok() && *size > end) (void)points_->Truncate(end);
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
  // Points appended by a write that is not committed are referenced by no row: the end of the
  // points file moves back over them (RewindPoints).
  const int64_t group_points_end = points_end_;
  if (absl::Status s = db.Exec("BEGIN IMMEDIATE"); !s.ok()) {
    for (WriteOp* op : group) op->status = s;
    return;
  }
  for (WriteOp* op : group) {
    const int64_t op_points_end = points_end_;
    absl::Status s = db.Exec("SAVEPOINT op");
    if (s.ok()) s = op->apply(db, record_time);
    if (!db.InTransaction()) {
      // SQLite rolled the whole transaction back (e.g. disk full): nothing of the group stays.
      absl::Status lost = s.ok() ? absl::InternalError("the transaction was rolled back") : s;
      for (WriteOp* other : group) other->status = lost;
      RewindPoints(group_points_end);
      return;
    }
    if (s.ok()) {
      s = db.Exec("RELEASE op");
    } else {
      (void)db.Exec("ROLLBACK TO op");
      (void)db.Exec("RELEASE op");
      RewindPoints(op_points_end);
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
    RewindPoints(group_points_end);
    return;
  }
  last_record_time_ = record_time;
}

absl::StatusOr<std::unique_ptr<Connection>> SqliteStore::AcquireReader() {
  {
    absl::MutexLock lock(&readers_mutex_);
    readers_mutex_.Await(absl::Condition(this, &SqliteStore::ReaderAvailableLocked));
    if (!idle_readers_.empty()) {
      auto reader = std::move(idle_readers_.back());
      idle_readers_.pop_back();
      return reader;
    }
    ++open_readers_;  // opened below, outside the lock
  }
  absl::StatusOr<std::unique_ptr<Connection>> reader =
      Connection::Open(path_, SQLITE_OPEN_READONLY, vfs_->name());
  if (reader.ok()) {
    if (auto s = (*reader)->Exec("PRAGMA busy_timeout = 5000"); !s.ok()) reader = s;
  }
  if (!reader.ok()) {
    absl::MutexLock lock(&readers_mutex_);
    --open_readers_;
  }
  return reader;
}

void SqliteStore::ReleaseReader(std::unique_ptr<Connection> reader) {
  absl::MutexLock lock(&readers_mutex_);
  idle_readers_.push_back(std::move(reader));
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
