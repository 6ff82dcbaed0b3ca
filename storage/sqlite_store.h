// The embedded SQLite implementation of ontology::Store: one database file in WAL mode, one
// writer thread that commits the queued writes of many callers together (group commit), and
// readers on connections of their own. A write returns after its transaction committed with
// synchronous=FULL, so an acknowledged write survives the process being killed.
//
// A lock file beside the database (PATH.lock, holding the owner's pid) keeps a second process
// from opening the same database.
//
// Every file and disk call goes through an Env (env.h), SQLite's through a VFS over it
// (sqlite_vfs.h). A write that fails on the disk returns RESOURCE_EXHAUSTED (no space left) or
// UNAVAILABLE (an I/O error), naming the file and the operation, and is not acknowledged; the
// store stays usable and what it acknowledged before is kept. See docs/storage.md.
//
// Thread safety: thread-safe; see ontology::Store.
#ifndef QSTRR_STORAGE_SQLITE_STORE_H_
#define QSTRR_STORAGE_SQLITE_STORE_H_

#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "ontology/store.h"
#include "storage/env.h"

namespace qstrr::storage {

class Connection;
class EnvVfs;

struct SqliteOptions {
  // The file system; borrowed, it must outlive the store. nullptr: Env::Default().
  Env* env = nullptr;
  // Most writes committed in one transaction.
  int max_group = 512;
  // Most reads that run at once, each on a reader connection of its own (kept open between
  // reads); more wait for one to be free. Reads are short (a page, a pose, one answer's rows):
  // on a machine of a few cores more of them at once only take the CPU from the writer, and a
  // connection opened per read beyond the pool would parse the schema every time.
  int max_readers = 4;
};

class SqliteStore final : public ontology::Store {
 public:
  // Opens (creating if missing) and migrates the database at `path`. FAILED_PRECONDITION when
  // another process holds it, or its schema is newer than this build; DATA_LOSS when the
  // points file is shorter than the rows say; the SQLite or I/O error otherwise.
  static absl::StatusOr<std::unique_ptr<SqliteStore>> Open(const std::string& path,
                                                           SqliteOptions options = {});

  // Finishes the queued writes, then closes every connection and releases the lock.
  ~SqliteStore() override;

  absl::StatusOr<std::vector<ontology::OntologyChange>> ListOntologyChanges(
      ontology::ReadOptions read) override;
  absl::StatusOr<ontology::OntologyChange> AppendOntologyChange(std::string definition) override;

  absl::StatusOr<ontology::EntityVersion> CreateEntity(const ontology::Entity& entity,
                                                       ontology::TimeNs valid_from) override;
  absl::StatusOr<ontology::EntityVersion> CorrectValidFrom(
      const std::string& id, ontology::TimeNs valid_from,
      const ontology::DerivedFacts& derived) override;
  absl::StatusOr<ontology::EntityVersion> UpdateEntity(
      const std::string& id, ontology::TimeNs valid_from,
      const std::function<absl::Status(ontology::Entity&)>& update) override;
  absl::StatusOr<ontology::EntityVersion> UpdateEntity(
      const std::string& id, ontology::TimeNs valid_from,
      const std::function<absl::Status(ontology::Entity&)>& update,
      const ontology::DerivedFacts& derived) override;
  absl::StatusOr<ontology::EntityVersion> DeleteEntity(const std::string& id,
                                                       ontology::TimeNs valid_from) override;
  absl::StatusOr<ontology::EntityVersion> GetEntity(const std::string& id,
                                                    ontology::TimeNs valid_time,
                                                    ontology::ReadOptions read) override;
  absl::StatusOr<ontology::EntityPage> ListEntities(const ontology::EntityQuery& query) override;
  absl::StatusOr<std::vector<ontology::EntityVersion>> EntityHistory(
      const std::string& id, ontology::ReadOptions read) override;

  absl::StatusOr<ontology::TimeNs> AppendPoses(const ontology::PoseBatch& batch) override;
  absl::StatusOr<ontology::PoseNeighbours> GetPoseNeighbours(const std::string& entity_id,
                                                             ontology::TimeNs t,
                                                             ontology::ReadOptions read) override;
  absl::StatusOr<ontology::PosePage> ListPoses(const ontology::PoseQuery& query) override;
  absl::StatusOr<ontology::TimeNs> AppendJointValues(const ontology::JointBatch& batch) override;
  absl::StatusOr<ontology::JointPage> ListJointValues(const ontology::JointQuery& query) override;
  absl::StatusOr<ontology::EventPage> ListEvents(const ontology::EventQuery& query) override;
  absl::StatusOr<int64_t> LatestEventSeq() override;
  absl::StatusOr<std::optional<ontology::Checkpoint>> LatestCheckpoint() override;
  absl::StatusOr<ontology::TimeNs> WriteCheckpoint(std::string state) override;
  absl::StatusOr<std::vector<ontology::RelationChange>> RelationChangesOf(
      const std::string& entity, ontology::TimeNs until, ontology::ReadOptions read) override;
  absl::StatusOr<std::vector<ontology::RelationChange>> RelationChanges(
      const std::string& a, const std::string& b, ontology::TimeNs until,
      ontology::ReadOptions read) override;

  absl::StatusOr<ontology::RelationAssertion> AssertRelation(
      const ontology::RelationAssertion& assertion,
      const ontology::DerivedFacts& derived) override;
  absl::StatusOr<ontology::ChangeSetResult> ApplyChanges(
      const ontology::ChangeSet& changes) override;
  absl::StatusOr<ontology::TimeNs> RetractRelation(const std::string& id) override;
  absl::StatusOr<ontology::RelationPage> ListRelations(
      const ontology::RelationQuery& query) override;

  absl::StatusOr<ontology::WorkerSession> RegisterWorker(const std::string& worker_id,
                                                         const std::string& robot_id,
                                                         const std::string& map_frame) override;
  absl::StatusOr<ontology::WorkerSession> GetSession(const std::string& session_id) override;
  absl::StatusOr<ontology::ChunkResult> AppendMapChunk(
      const ontology::MapChunkRecord& chunk) override;
  absl::StatusOr<ontology::UploadStatus> GetUpload(const std::string& session_id,
                                                   const std::string& upload_id) override;
  absl::StatusOr<ontology::MapInfo> GetMap(const std::string& map_id,
                                           ontology::ReadOptions read) override;
  absl::Status ReadMapChunks(
      const std::string& map_id,
      const std::function<absl::Status(const ontology::MapChunkRecord&)>& chunk) override;
  absl::StatusOr<ontology::MapPage> ListMaps(const ontology::MapQuery& query) override;
  absl::StatusOr<ontology::MapInfo> SetReferenceMap(const std::string& map_id,
                                                    const std::string& area_id) override;
  absl::StatusOr<ontology::MapInfo> GetReferenceMap(const std::string& area_id,
                                                    ontology::ReadOptions read) override;
  absl::StatusOr<std::vector<ontology::OpiResult>> AppendOpiReports(
      const std::vector<ontology::OpiRecord>& reports) override;
  absl::StatusOr<std::vector<ontology::Observation>> ListObservations(
      const std::string& entity_id) override;

  absl::StatusOr<std::string> PageTokenKey() override;

 private:
  // One queued write: `apply` runs inside the group's transaction (in a savepoint of its own)
  // on the writer thread, with the group's record time.
  struct WriteOp;
  using WriteFn = std::function<absl::Status(Connection&, ontology::TimeNs record_time)>;

  SqliteStore(std::string path, SqliteOptions options, std::unique_ptr<File> lock,
              std::unique_ptr<EnvVfs> vfs, std::unique_ptr<Connection> writer,
              ontology::TimeNs last_record_time, std::unique_ptr<File> points,
              int64_t points_end);

  // Appends `parts` to the points file and (with `sync`) makes them durable; returns where
  // they begin. On failure the end of the points file stays where it was. Writer thread only.
  absl::StatusOr<int64_t> AppendPoints(std::initializer_list<const std::string*> parts,
                                       bool sync = true);
  // Makes what AppendPoints wrote durable.
  absl::Status SyncPoints();
  // After a write that did not commit: the points file ends at `end` again (its size too).
  void RewindPoints(int64_t end);

  // Queues `apply` and waits until its group committed (or failed). On failure nothing of it
  // is kept.
  absl::Status Write(WriteFn apply);
  void WriterLoop();
  // Commits one group; fills in each op's status.
  void CommitGroup(std::vector<WriteOp*>& group);

  // Runs `read` on a reader connection inside a read transaction (one snapshot).
  absl::Status Read(const std::function<absl::Status(Connection&)>& read);
  absl::StatusOr<std::unique_ptr<Connection>> AcquireReader();
  void ReleaseReader(std::unique_ptr<Connection> reader);

  const std::string path_;
  const SqliteOptions options_;  // env set
  const std::unique_ptr<File> lock_;
  // The VFS of every connection (writer and readers); unregistered after they are closed.
  std::unique_ptr<EnvVfs> vfs_;

  // Used only on the writer thread once it runs.
  std::unique_ptr<Connection> writer_;
  ontology::TimeNs last_record_time_;

  // The points of map chunks: an append-only file beside the database (PATH-points), large
  // arrays written at raw disk speed instead of through SQLite's pages; rows hold offsets.
  // Bytes of a write that failed after being appended are never referenced: the end moves
  // back over them and they are cut off (RewindPoints).
  const std::unique_ptr<File> points_;
  int64_t points_end_;  // writer thread only

  absl::Mutex queue_mutex_;
  std::deque<WriteOp*> queue_ ABSL_GUARDED_BY(queue_mutex_);
  bool stopping_ ABSL_GUARDED_BY(queue_mutex_) = false;

  absl::Mutex readers_mutex_;
  std::vector<std::unique_ptr<Connection>> idle_readers_ ABSL_GUARDED_BY(readers_mutex_);
  int open_readers_ ABSL_GUARDED_BY(readers_mutex_) = 0;  // idle or in use, at most max_readers
  bool ReaderAvailableLocked() const ABSL_EXCLUSIVE_LOCKS_REQUIRED(readers_mutex_) {
    return !idle_readers_.empty() || open_readers_ < options_.max_readers;
  }

  std::thread writer_thread_;
};

}  // namespace qstrr::storage

#endif  // QSTRR_STORAGE_SQLITE_STORE_H_
