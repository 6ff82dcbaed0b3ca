// SqliteStore: mapping workers' sessions, map uploads in chunks, maps and reference maps
// (schema v6). Every message a session applies is a row of session_messages, written in the
// transaction of what it did: the session's last sequence number is the greatest there, and a
// retried message finds what it did.
#include <zlib.h>

#include <random>
#include <thread>

#include "absl/container/flat_hash_map.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "ontology/validate.h"
#include "storage/sqlite_connection.h"
#include "storage/sqlite_internal.h"
#include "storage/sqlite_store.h"

namespace qstrr::storage {

using ontology::ChunkResult;
using ontology::MapHeader;
using ontology::MapInfo;
using ontology::TimeNs;
using ontology::WorkerSession;

namespace {

uint32_t ChunkCrc(const ontology::MapChunkRecord& c) {
  uLong crc = crc32(0L, Z_NULL, 0);
  for (const std::string* part : {&c.xyz, &c.normals, &c.intensity, &c.labels}) {
    crc = crc32(crc, reinterpret_cast<const Bytef*>(part->data()),
                static_cast<uInt>(part->size()));
  }
  return static_cast<uint32_t>(crc);
}

// Columns: key, id, worker_id, robot_id, map_frame, record_time, last seq.
constexpr const char* kSessionColumns =
    "s.key, s.id, s.worker_id, s.robot_id, s.map_frame, s.record_time, "
    "(SELECT coalesce(max(seq), 0) FROM session_messages m WHERE m.session_key = s.key)";

WorkerSession ReadSession(const Statement& row) {
  return {row.Text(1), row.Text(2), row.Text(3), row.Text(4), row.Int(6), row.Int(5)};
}

// (key, session) of a session id.
absl::StatusOr<std::pair<int64_t, WorkerSession>> FindSession(Connection& db,
                                                              const std::string& id) {
  static const std::string sql =
      absl::StrCat("SELECT ", kSessionColumns, " FROM worker_sessions s WHERE s.id = ?1");
  auto stmt = db.Prepare(sql.c_str());
  if (!stmt.ok()) return stmt.status();
  (*stmt)->Bind(1, id);
  auto row = (*stmt)->Step();
  if (!row.ok()) return row.status();
  if (!*row) return absl::NotFoundError(absl::StrCat("unknown session '", id, "'"));
  return std::make_pair((*stmt)->Int(0), ReadSession(**stmt));
}

// Records that the session applied message `seq`, which wrote row `ref` (of kind's table).
absl::Status RecordMessage(Connection& db, int64_t session_key, int64_t seq, const char* kind,
                           int64_t ref, TimeNs record_time) {
  auto stmt = db.Prepare(
      "INSERT INTO session_messages(session_key, seq, kind, ref_key, record_time) "
      "VALUES (?1, ?2, ?3, ?4, ?5)");
  if (!stmt.ok()) return stmt.status();
  return (*stmt)
      ->Bind(1, session_key)
      .Bind(2, seq)
      .Bind(3, absl::string_view(kind))
      .Bind(4, ref)
      .Bind(5, record_time)
      .Run();
}

// Columns of map_uploads' header, from index `at`: frame_id, the pose (7), acquisition_time,
// point_count, chunk_count, flags, crc32, label.
constexpr const char* kHeaderColumns =
    "u.frame_id, u.px, u.py, u.pz, u.qw, u.qx, u.qy, u.qz, u.acquisition_time, u.point_count, "
    "u.chunk_count, u.flags, u.crc32, u.label";

MapHeader ReadHeader(const Statement& row, int at) {
  MapHeader h;
  h.frame_id = row.Text(at);
  h.sensor_pose.position = {row.Double(at + 1), row.Double(at + 2), row.Double(at + 3)};
  h.sensor_pose.orientation = {row.Double(at + 4), row.Double(at + 5), row.Double(at + 6),
                               row.Double(at + 7)};
  h.acquisition_time = row.Int(at + 8);
  h.point_count = row.Int(at + 9);
  h.chunk_count = static_cast<int32_t>(row.Int(at + 10));
  const int64_t flags = row.Int(at + 11);
  h.has_normals = flags & 1;
  h.has_intensity = flags & 2;
  h.has_labels = flags & 4;
  h.crc32 = static_cast<uint32_t>(row.Int(at + 12));
  h.label = row.Text(at + 13);
  return h;
}

struct Upload {
  int64_t key = 0;
  ontology::UploadStatus status;
};

absl::StatusOr<Upload> FindUpload(Connection& db, int64_t session_key,
                                  const std::string& upload_id) {
  static const std::string sql = absl::StrCat(
      "SELECT u.key, ", kHeaderColumns,
      ", (SELECT coalesce(max(c.idx) + 1, 0) FROM map_chunks c WHERE c.upload_key = u.key), "
      "(SELECT c.points_so_far FROM map_chunks c WHERE c.upload_key = u.key ORDER BY c.idx DESC "
      "LIMIT 1), (SELECT c.crc_so_far FROM map_chunks c WHERE c.upload_key = u.key ORDER BY "
      "c.idx DESC LIMIT 1), (SELECT m.id FROM maps m WHERE m.upload_key = u.key) "
      "FROM map_uploads u WHERE u.session_key = ?1 AND u.upload_id = ?2");
  auto stmt = db.Prepare(sql.c_str());
  if (!stmt.ok()) return stmt.status();
  (*stmt)->Bind(1, session_key).Bind(2, upload_id);
  auto row = (*stmt)->Step();
  if (!row.ok()) return row.status();
  if (!*row) return absl::NotFoundError(absl::StrCat("unknown upload '", upload_id, "'"));
  Upload u;
  u.key = (*stmt)->Int(0);
  u.status.upload_id = upload_id;
  u.status.header = ReadHeader(**stmt, 1);
  u.status.chunks_received = static_cast<int32_t>((*stmt)->Int(15));
  u.status.points_received = (*stmt)->IsNull(16) ? 0 : (*stmt)->Int(16);
  u.status.crc_so_far = (*stmt)->IsNull(17) ? 0 : static_cast<uint32_t>((*stmt)->Int(17));
  if (!(*stmt)->IsNull(18)) u.status.map_id = (*stmt)->Text(18);
  return u;
}

// What the session's message `seq` did, when it was a chunk of `upload_id`.
absl::StatusOr<ChunkResult> Replay(Connection& db, int64_t session_key, int64_t seq,
                                   const std::string& upload_id, int32_t index, uint32_t crc) {
  auto stmt = db.Prepare(
      "SELECT u.upload_id, c.idx, c.points_so_far, c.record_time, m.id, c.crc32 "
      "FROM session_messages s JOIN map_chunks c ON c.rowid = s.ref_key "
      "JOIN map_uploads u ON u.key = c.upload_key LEFT JOIN maps m ON m.upload_key = u.key "
      "AND m.last_chunk = c.rowid WHERE s.session_key = ?1 AND s.seq = ?2 AND s.kind = 'chunk'");
  if (!stmt.ok()) return stmt.status();
  (*stmt)->Bind(1, session_key).Bind(2, seq);
  auto row = (*stmt)->Step();
  if (!row.ok()) return row.status();
  if (!*row || (*stmt)->Text(0) != upload_id || (*stmt)->Int(1) != index ||
      static_cast<uint32_t>((*stmt)->Int(5)) != crc) {
    return absl::FailedPreconditionError(absl::StrCat(
        "seq ", seq, " was applied already to something else than chunk ", index,
        " of upload '", upload_id, "' (a retry must repeat the message)"));
  }
  ChunkResult r;
  r.seq = seq;
  r.upload_id = upload_id;
  r.index = index;
  r.points_received = (*stmt)->Int(2);
  r.record_time = (*stmt)->Int(3);
  if (!(*stmt)->IsNull(4)) r.map_id = (*stmt)->Text(4);
  r.duplicate = true;
  return r;
}

// Columns of a map: key, id, session id, worker, robot, record_time, then the header.
const std::string& MapSelect() {
  static const std::string sql = absl::StrCat(
      "SELECT m.key, m.id, s.id, s.worker_id, s.robot_id, m.record_time, ", kHeaderColumns,
      " FROM maps m JOIN map_uploads u ON u.key = m.upload_key "
      "JOIN worker_sessions s ON s.key = u.session_key ");
  return sql;
}

MapInfo ReadMap(const Statement& row) {
  MapInfo m;
  m.id = row.Text(1);
  m.session_id = row.Text(2);
  m.worker_id = row.Text(3);
  m.robot_id = row.Text(4);
  m.record_time = row.Int(5);
  m.header = ReadHeader(row, 6);
  return m;
}

// The areas the map (by key) is the reference of as of `as_of`: its latest mark per area is the
// area's latest mark.
absl::Status ReadReferences(Connection& db, int64_t map_key, TimeNs as_of, MapInfo* out) {
  auto stmt = db.Prepare(
      "SELECT e.id FROM map_references r JOIN entities e ON e.key = r.area_key "
      "WHERE r.map_key = ?1 AND r.record_time <= ?2 AND r.seq = (SELECT max(q.seq) FROM "
      "map_references q WHERE q.area_key = r.area_key AND q.record_time <= ?2) ORDER BY e.id");
  if (!stmt.ok()) return stmt.status();
  (*stmt)->Bind(1, map_key).Bind(2, as_of);
  return internal::ForEachRow(**stmt, [&](Statement& row) -> absl::StatusOr<bool> {
    out->reference_of.push_back(row.Text(0));
    return true;
  });
}

}  // namespace

absl::StatusOr<WorkerSession> SqliteStore::RegisterWorker(const std::string& worker_id,
                                                          const std::string& robot_id,
                                                          const std::string& map_frame) {
  WorkerSession out;
  absl::Status s = Write([&](Connection& db, TimeNs record_time) -> absl::Status {
    // The worker's session on this robot in this frame (also after one on another robot).
    static const std::string latest = absl::StrCat(
        "SELECT ", kSessionColumns,
        " FROM worker_sessions s WHERE s.worker_id = ?1 AND s.robot_id = ?2 AND "
        "s.map_frame = ?3 ORDER BY s.key DESC LIMIT 1");
    auto find = db.Prepare(latest.c_str());
    if (!find.ok()) return find.status();
    (*find)->Bind(1, worker_id).Bind(2, robot_id).Bind(3, map_frame);
    auto row = (*find)->Step();
    if (!row.ok()) return row.status();
    if (*row) {
      out = ReadSession(**find);  // resumed: nothing written
      return absl::OkStatus();
    }
    auto insert = db.Prepare(
        "INSERT INTO worker_sessions(id, worker_id, robot_id, map_frame, record_time) "
        "VALUES (?1, ?2, ?3, ?4, ?5)");
    if (!insert.ok()) return insert.status();
    out = {ontology::GenerateId("session"), worker_id, robot_id, map_frame, 0, record_time};
    return (*insert)
        ->Bind(1, out.id)
        .Bind(2, worker_id)
        .Bind(3, robot_id)
        .Bind(4, map_frame)
        .Bind(5, record_time)
        .Run();
  });
  if (!s.ok()) return s;
  return out;
}

absl::StatusOr<WorkerSession> SqliteStore::GetSession(const std::string& session_id) {
  WorkerSession out;
  absl::Status s = Read([&](Connection& db) -> absl::Status {
    auto found = FindSession(db, session_id);
    if (!found.ok()) return found.status();
    out = found->second;
    return absl::OkStatus();
  });
  if (!s.ok()) return s;
  return out;
}

absl::StatusOr<ChunkResult> SqliteStore::AppendMapChunk(const ontology::MapChunkRecord& c) {
  ChunkResult out;
  absl::Status s = Write([&](Connection& db, TimeNs record_time) -> absl::Status {
    auto session = FindSession(db, c.session_id);
    if (!session.ok()) return session.status();
    const auto& [session_key, info] = *session;
    if (c.seq <= info.last_seq) {
      auto replay = Replay(db, session_key, c.seq, c.upload_id, c.index, c.crc32);
      if (!replay.ok()) return replay.status();
      out = *replay;
      return absl::OkStatus();
    }
    if (c.seq != info.last_seq + 1) {
      return absl::FailedPreconditionError(
          absl::StrCat("seq ", c.seq, " of session '", c.session_id, "' leaves a gap: expected ",
                       info.last_seq + 1));
    }
    int64_t upload_key = 0;
    if (c.index == 0) {
      if (!c.header) return absl::InvalidArgumentError("chunk 0 has no header");
      if (FindUpload(db, session_key, c.upload_id).ok()) {
        return absl::AlreadyExistsError(absl::StrCat(
            "upload '", c.upload_id, "' exists already in session '", c.session_id, "'"));
      }
      auto insert = db.Prepare(
          "INSERT INTO map_uploads(session_key, upload_id, frame_id, px, py, pz, qw, qx, qy, qz, "
          "acquisition_time, point_count, chunk_count, flags, crc32, label, record_time) VALUES "
          "(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17) "
          "RETURNING key");
      if (!insert.ok()) return insert.status();
      const MapHeader& h = *c.header;
      const auto& p = h.sensor_pose.position;
      const auto& q = h.sensor_pose.orientation;
      Statement& row = **insert;
      row.Bind(1, session_key).Bind(2, c.upload_id).Bind(3, h.frame_id);
      row.Bind(4, p.x).Bind(5, p.y).Bind(6, p.z).Bind(7, q.w).Bind(8, q.x).Bind(9, q.y);
      row.Bind(10, q.z).Bind(11, h.acquisition_time).Bind(12, h.point_count);
      row.Bind(13, int64_t{h.chunk_count});
      row.Bind(14, int64_t{(h.has_normals ? 1 : 0) | (h.has_intensity ? 2 : 0) |
                           (h.has_labels ? 4 : 0)});
      row.Bind(15, int64_t{h.crc32}).Bind(16, h.label).Bind(17, record_time);
      auto key = row.Step();
      if (!key.ok()) return key.status();
      upload_key = row.Int(0);
      if (auto r = row.Run(); !r.ok()) return r;
    } else {
      auto upload = FindUpload(db, session_key, c.upload_id);
      if (!upload.ok()) return upload.status();
      if (!upload->status.map_id.empty()) {
        return absl::FailedPreconditionError(absl::StrCat(
            "upload '", c.upload_id, "' is committed already (map '", upload->status.map_id,
            "')"));
      }
      if (c.index != upload->status.chunks_received) {
        return absl::FailedPreconditionError(
            absl::StrCat("chunk ", c.index, " of upload '", c.upload_id, "' is out of order: ",
                         "expected chunk ", upload->status.chunks_received));
      }
      upload_key = upload->key;
    }
    // The points first, durable, then the row that refers to them.
    auto offset = AppendPoints({&c.xyz, &c.normals, &c.intensity, &c.labels});
    if (!offset.ok()) return offset.status();
    auto chunk = db.Prepare(
        "INSERT INTO map_chunks(upload_key, idx, points, points_so_far, crc_so_far, blob_offset, "
        "xyz_bytes, normals_bytes, intensity_bytes, labels_bytes, record_time, crc32) VALUES "
        "(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12)");
    if (!chunk.ok()) return chunk.status();
    Statement& row = **chunk;
    row.Bind(1, upload_key).Bind(2, int64_t{c.index}).Bind(3, c.points).Bind(4, c.points_so_far);
    row.Bind(5, int64_t{c.crc_so_far}).Bind(6, *offset);
    row.Bind(7, static_cast<int64_t>(c.xyz.size())).Bind(8, static_cast<int64_t>(c.normals.size()));
    row.Bind(9, static_cast<int64_t>(c.intensity.size()));
    row.Bind(10, static_cast<int64_t>(c.labels.size())).Bind(11, record_time);
    row.Bind(12, int64_t{c.crc32});
    if (auto r = row.Run(); !r.ok()) return r;
    const int64_t chunk_key = sqlite3_last_insert_rowid(db.raw());
    if (auto r = RecordMessage(db, session_key, c.seq, "chunk", chunk_key, record_time); !r.ok()) {
      return r;
    }
    if (!c.commit_map_id.empty()) {
      auto map = db.Prepare(
          "INSERT INTO maps(id, upload_key, last_chunk, record_time) VALUES (?1, ?2, ?3, ?4)");
      if (!map.ok()) return map.status();
      (*map)->Bind(1, c.commit_map_id).Bind(2, upload_key).Bind(3, chunk_key).Bind(4, record_time);
      if (auto r = (*map)->Run(); !r.ok()) return r;
    }
    out = {c.seq, c.upload_id, c.index, c.points_so_far, c.commit_map_id, record_time, false};
    return absl::OkStatus();
  });
  if (!s.ok()) return s;
  return out;
}

absl::StatusOr<ontology::UploadStatus> SqliteStore::GetUpload(const std::string& session_id,
                                                              const std::string& upload_id) {
  ontology::UploadStatus out;
  absl::Status s = Read([&](Connection& db) -> absl::Status {
    auto session = FindSession(db, session_id);
    if (!session.ok()) return session.status();
    auto upload = FindUpload(db, session->first, upload_id);
    if (!upload.ok()) return upload.status();
    out = upload->status;
    return absl::OkStatus();
  });
  if (!s.ok()) return s;
  return out;
}

absl::StatusOr<MapInfo> SqliteStore::GetMap(const std::string& map_id,
                                            ontology::ReadOptions read) {
  MapInfo out;
  absl::Status s = Read([&](Connection& db) -> absl::Status {
    static const std::string sql =
        absl::StrCat(MapSelect(), "WHERE m.id = ?1 AND m.record_time <= ?2");
    auto stmt = db.Prepare(sql.c_str());
    if (!stmt.ok()) return stmt.status();
    (*stmt)->Bind(1, map_id).Bind(2, read.as_of);
    auto row = (*stmt)->Step();
    if (!row.ok()) return row.status();
    if (!*row) return absl::NotFoundError(absl::StrCat("unknown map '", map_id, "'"));
    out = ReadMap(**stmt);
    return ReadReferences(db, (*stmt)->Int(0), read.as_of, &out);
  });
  if (!s.ok()) return s;
  return out;
}

absl::Status SqliteStore::ReadMapChunks(
    const std::string& map_id,
    const std::function<absl::Status(const ontology::MapChunkRecord&)>& chunk) {
  // Where the chunks are, in one short read transaction; then their points, outside it (a
  // committed chunk's bytes never change), so a slow reader holds no snapshot open.
  struct Where {
    ontology::MapChunkRecord record;
    int64_t offset = 0;
    int64_t sizes[4] = {0, 0, 0, 0};
  };
  std::vector<Where> chunks;
  absl::Status s = Read([&](Connection& db) -> absl::Status {
    auto stmt = db.Prepare(
        "SELECT c.idx, c.points, c.points_so_far, c.crc_so_far, c.blob_offset, c.xyz_bytes, "
        "c.normals_bytes, c.intensity_bytes, c.labels_bytes, u.upload_id, c.crc32 FROM maps m "
        "JOIN map_uploads u ON u.key = m.upload_key JOIN map_chunks c ON c.upload_key = u.key "
        "WHERE m.id = ?1 ORDER BY c.idx");
    if (!stmt.ok()) return stmt.status();
    (*stmt)->Bind(1, map_id);
    return internal::ForEachRow(**stmt, [&](Statement& row) -> absl::StatusOr<bool> {
      Where w;
      w.record.index = static_cast<int32_t>(row.Int(0));
      w.record.points = row.Int(1);
      w.record.points_so_far = row.Int(2);
      w.record.crc_so_far = static_cast<uint32_t>(row.Int(3));
      w.offset = row.Int(4);
      for (int k = 0; k < 4; ++k) w.sizes[k] = row.Int(5 + k);
      w.record.upload_id = row.Text(9);
      w.record.crc32 = static_cast<uint32_t>(row.Int(10));
      chunks.push_back(std::move(w));
      return true;
    });
  });
  if (!s.ok()) return s;
  if (chunks.empty()) return absl::NotFoundError(absl::StrCat("unknown map '", map_id, "'"));
  for (Where& w : chunks) {
    ontology::MapChunkRecord& c = w.record;
    int64_t at = w.offset;
    std::string* parts[4] = {&c.xyz, &c.normals, &c.intensity, &c.labels};
    for (int k = 0; k < 4; ++k) {
      std::string& part = *parts[k];
      part.resize(static_cast<std::size_t>(w.sizes[k]));
      auto n = points_->ReadAt(at, part.size(), part.data());
      if (!n.ok()) {
        return absl::Status(n.status().code(), absl::StrCat("map '", map_id, "' chunk ", c.index,
                                                            ": ", n.status().message()));
      }
      if (*n < part.size()) {
        return absl::DataLossError(absl::StrCat("map '", map_id, "' chunk ", c.index,
                                                ": the points file ends before byte ", at + *n));
      }
      at += static_cast<int64_t>(part.size());
    }
    if (ChunkCrc(c) != c.crc32) {
      return absl::DataLossError(absl::StrCat(
          "map '", map_id, "' chunk ", c.index, ": its points in the points file do not match "
          "their checksum (the file was damaged or replaced)"));
    }
    if (auto r = chunk(c); !r.ok()) return r;
  }
  return absl::OkStatus();
}

absl::StatusOr<ontology::MapPage> SqliteStore::ListMaps(const ontology::MapQuery& q) {
  ontology::MapPage page;
  absl::Status s = Read([&](Connection& db) -> absl::Status {
    static const std::string sql = absl::StrCat(
        MapSelect(), "WHERE m.record_time <= ?1 AND m.key > ?2 AND (?3 = '' OR s.id = ?3) ",
        "ORDER BY m.key LIMIT ?4");
    auto stmt = db.Prepare(sql.c_str());
    if (!stmt.ok()) return stmt.status();
    (*stmt)->Bind(1, q.read.as_of).Bind(2, q.after_key).Bind(3, q.session_id);
    (*stmt)->Bind(4, int64_t{q.limit} + 1);
    std::vector<int64_t> keys;
    auto r = internal::ForEachRow(**stmt, [&](Statement& row) -> absl::StatusOr<bool> {
      if (static_cast<int>(page.maps.size()) == q.limit) {
        page.next_after_key = keys.back();
        return false;
      }
      keys.push_back(row.Int(0));
      page.maps.push_back(ReadMap(row));
      return true;
    });
    if (!r.ok()) return r;
    for (std::size_t i = 0; i < keys.size(); ++i) {
      if (auto e = ReadReferences(db, keys[i], q.read.as_of, &page.maps[i]); !e.ok()) return e;
    }
    return absl::OkStatus();
  });
  if (!s.ok()) return s;
  return page;
}

absl::StatusOr<MapInfo> SqliteStore::SetReferenceMap(const std::string& map_id,
                                                     const std::string& area_id) {
  absl::Status s = Write([&](Connection& db, TimeNs record_time) -> absl::Status {
    auto map = db.Prepare("SELECT key FROM maps WHERE id = ?1");
    if (!map.ok()) return map.status();
    (*map)->Bind(1, map_id);
    auto row = (*map)->Step();
    if (!row.ok()) return row.status();
    if (!*row) return absl::NotFoundError(absl::StrCat("unknown map '", map_id, "'"));
    const int64_t map_key = (*map)->Int(0);
    auto area = internal::EntityKey(db, area_id, ontology::kTimeMax);
    if (!area.ok()) return absl::NotFoundError(absl::StrCat("area: ", area.status().message()));
    auto insert = db.Prepare(
        "INSERT INTO map_references(map_key, area_key, record_time) VALUES (?1, ?2, ?3)");
    if (!insert.ok()) return insert.status();
    return (*insert)->Bind(1, map_key).Bind(2, *area).Bind(3, record_time).Run();
  });
  if (!s.ok()) return s;
  return GetMap(map_id, {});
}

absl::StatusOr<MapInfo> SqliteStore::GetReferenceMap(const std::string& area_id,
                                                     ontology::ReadOptions read) {
  std::string map_id;
  absl::Status s = Read([&](Connection& db) -> absl::Status {
    auto area = internal::EntityKey(db, area_id, read.as_of);
    if (!area.ok()) return area.status();
    auto stmt = db.Prepare(
        "SELECT m.id FROM map_references r JOIN maps m ON m.key = r.map_key "
        "WHERE r.area_key = ?1 AND r.record_time <= ?2 ORDER BY r.seq DESC LIMIT 1");
    if (!stmt.ok()) return stmt.status();
    (*stmt)->Bind(1, *area).Bind(2, read.as_of);
    auto row = (*stmt)->Step();
    if (!row.ok()) return row.status();
    if (!*row) {
      return absl::NotFoundError(absl::StrCat("area '", area_id, "' has no reference map"));
    }
    map_id = (*stmt)->Text(0);
    return absl::OkStatus();
  });
  if (!s.ok()) return s;
  return GetMap(map_id, read);
}

absl::StatusOr<std::vector<ontology::OpiResult>> SqliteStore::AppendOpiReports(
    const std::vector<ontology::OpiRecord>& reports) {
  std::vector<ontology::OpiResult> out;
  absl::Status s = Write([&](Connection& db, TimeNs record_time) -> absl::Status {
    out.clear();
    // The points of the new reports first (not of retries: their points are there; not past a
    // gap, which refuses the batch), then the rows while another thread makes the points
    // durable; the rows commit only after that.
    std::vector<int64_t> offsets(reports.size(), -1);
    absl::flat_hash_map<std::string, int64_t> next_seq;
    for (std::size_t i = 0; i < reports.size(); ++i) {
      const ontology::OpiRecord& r = reports[i];
      auto next = next_seq.find(r.session_id);
      if (next == next_seq.end()) {
        auto session = FindSession(db, r.session_id);
        if (!session.ok()) break;  // refused below
        next = next_seq.emplace(r.session_id, session->second.last_seq + 1).first;
      }
      if (r.seq < next->second) continue;  // a retry
      if (r.seq > next->second) break;     // a gap: refused below
      ++next->second;
      auto offset = AppendPoints({&r.xyz}, /*sync=*/false);
      if (!offset.ok()) return offset.status();
      offsets[i] = *offset;
    }
    // The sync is joined on every return (the jthread), before a refused row returns too.
    absl::Status synced;
    std::jthread sync([&] { synced = SyncPoints(); });
    for (std::size_t i = 0; i < reports.size(); ++i) {
      const ontology::OpiRecord& r = reports[i];
      const std::string where = absl::StrCat("reports[", i, "]: ");
      auto session = FindSession(db, r.session_id);
      if (!session.ok()) {
        return absl::Status(session.status().code(),
                            absl::StrCat(where, session.status().message()));
      }
      const auto& [session_key, info] = *session;
      if (r.seq <= info.last_seq) {
        // A retry: what that message did.
        auto stmt = db.Prepare(
            "SELECT e.id, o.merged, o.record_time, (SELECT count(*) FROM opi_observations p "
            "WHERE p.entity_key = o.entity_key AND p.key <= o.key), o.content_crc "
            "FROM session_messages m "
            "JOIN opi_observations o ON o.key = m.ref_key JOIN entities e ON e.key = o.entity_key "
            "WHERE m.session_key = ?1 AND m.seq = ?2 AND m.kind = 'opi'");
        if (!stmt.ok()) return stmt.status();
        (*stmt)->Bind(1, session_key).Bind(2, r.seq);
        auto row = (*stmt)->Step();
        if (!row.ok()) return row.status();
        if (!*row || static_cast<uint32_t>((*stmt)->Int(4)) != r.content_crc) {
          return absl::FailedPreconditionError(absl::StrCat(
              where, "seq ", r.seq, " was applied already to another message (a retry must ",
              "repeat the message)"));
        }
        out.push_back({r.seq, (*stmt)->Text(0), (*stmt)->Int(1) != 0,
                       static_cast<int32_t>((*stmt)->Int(3)), (*stmt)->Int(2), true});
        continue;
      }
      if (r.seq != info.last_seq + 1) {
        return absl::FailedPreconditionError(
            absl::StrCat(where, "seq ", r.seq, " of session '", r.session_id,
                         "' leaves a gap: expected ", info.last_seq + 1));
      }
      if (r.merged) {
        auto v = internal::AppendVersion(db, r.entity.id, r.observed, record_time,
                                         [&](ontology::EntityVersion& v) {
                                           v.entity.shape = r.entity.shape;
                                           return absl::OkStatus();
                                         });
        if (!v.ok()) {
          return absl::Status(v.status().code(), absl::StrCat(where, v.status().message()));
        }
      } else {
        auto v = internal::InsertEntity(db, r.entity, r.observed, record_time);
        if (!v.ok()) {
          return absl::Status(v.status().code(), absl::StrCat(where, v.status().message()));
        }
        if (auto b = internal::CheckBuilding(db, *v); !b.ok()) {
          return absl::Status(b.code(), absl::StrCat(where, b.message()));
        }
      }
      auto entity_key = internal::EntityKey(db, r.entity.id, ontology::kTimeMax);
      if (!entity_key.ok()) return entity_key.status();
      if (offsets[i] < 0) return absl::InternalError(absl::StrCat(where, "its points unwritten"));
      auto insert = db.Prepare(
          "INSERT INTO opi_observations(entity_key, session_key, seq, label, confidence, "
          "observed, px, py, pz, qw, qx, qy, qz, points, blob_offset, scan_map_id, merged, "
          "record_time, content_crc) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, "
          "?13, ?14, ?15, ?16, ?17, ?18, ?19)");
      if (!insert.ok()) return insert.status();
      const auto& p = r.sensor_pose.position;
      const auto& q = r.sensor_pose.orientation;
      Statement& row = **insert;
      row.Bind(1, *entity_key).Bind(2, session_key).Bind(3, r.seq).Bind(4, r.label);
      row.Bind(5, double{r.confidence}).Bind(6, r.observed).Bind(7, p.x).Bind(8, p.y);
      row.Bind(9, p.z).Bind(10, q.w).Bind(11, q.x).Bind(12, q.y).Bind(13, q.z);
      row.Bind(14, static_cast<int64_t>(r.xyz.size() / 12)).Bind(15, offsets[i]);
      row.Bind(16, r.scan_map_id).Bind(17, int64_t{r.merged}).Bind(18, record_time);
      row.Bind(19, int64_t{r.content_crc});
      if (auto e = row.Run(); !e.ok()) return e;
      const int64_t observation = sqlite3_last_insert_rowid(db.raw());
      if (auto e = RecordMessage(db, session_key, r.seq, "opi", observation, record_time);
          !e.ok()) {
        return e;
      }
      if (auto d = internal::WriteDerived(db, r.derived, record_time); !d.ok()) return d;
      auto count = db.Prepare("SELECT count(*) FROM opi_observations WHERE entity_key = ?1");
      if (!count.ok()) return count.status();
      (*count)->Bind(1, *entity_key);
      auto c = (*count)->Step();
      if (!c.ok()) return c.status();
      out.push_back({r.seq, r.entity.id, r.merged, static_cast<int32_t>((*count)->Int(0)),
                     record_time, false});
    }
    sync.join();  // the points are durable before the rows that refer to them
    return synced;
  });
  if (!s.ok()) return s;
  return out;
}

absl::StatusOr<std::vector<ontology::Observation>> SqliteStore::ListObservations(
    const std::string& entity_id) {
  std::vector<ontology::Observation> out;
  absl::Status s = Read([&](Connection& db) -> absl::Status {
    auto key = internal::EntityKey(db, entity_id, ontology::kTimeMax);
    if (!key.ok()) return key.status();
    auto stmt = db.Prepare(
        "SELECT s.id, o.seq, o.label, o.confidence, o.observed, o.px, o.py, o.pz, o.qw, o.qx, "
        "o.qy, o.qz, o.points, o.scan_map_id, o.record_time FROM opi_observations o "
        "JOIN worker_sessions s ON s.key = o.session_key WHERE o.entity_key = ?1 ORDER BY o.key");
    if (!stmt.ok()) return stmt.status();
    (*stmt)->Bind(1, *key);
    return internal::ForEachRow(**stmt, [&](Statement& row) -> absl::StatusOr<bool> {
      ontology::Observation o;
      o.session_id = row.Text(0);
      o.seq = row.Int(1);
      o.label = row.Text(2);
      o.confidence = static_cast<float>(row.Double(3));
      o.observed = row.Int(4);
      o.sensor_pose.position = {row.Double(5), row.Double(6), row.Double(7)};
      o.sensor_pose.orientation = {row.Double(8), row.Double(9), row.Double(10), row.Double(11)};
      o.points = row.Int(12);
      o.scan_map_id = row.Text(13);
      o.record_time = row.Int(14);
      out.push_back(std::move(o));
      return true;
    });
  });
  if (!s.ok()) return s;
  return out;
}

}  // namespace qstrr::storage
