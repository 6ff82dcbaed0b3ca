// qstrr map ...: maps from mapping workers (IngestService): upload from PLY, PCD or XYZ files in
// resumable chunks, get back into a file, list, and reference maps of areas.
#include <zlib.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "clients/cli/command.h"
#include "clients/cli/output.h"
#include "clients/cli/point_cloud_io.h"
#include "clients/cli/shape_flags.h"
#include "clients/cli/values.h"
#include "qstrr/v1/ingest.grpc.pb.h"

namespace qstrr::cli {
namespace {

using qstrr::v1::IngestService;

std::unique_ptr<IngestService::Stub> Stub(Context& ctx) {
  return IngestService::NewStub(ctx.channel());
}

template <typename T>
std::string Bytes(const std::vector<T>& v, std::size_t first, std::size_t count) {
  if (v.empty()) return {};
  std::string out(count * sizeof(T), '\0');
  std::memcpy(out.data(), v.data() + first, out.size());
  return out;
}

uint32_t Crc(uint32_t crc, const std::string& bytes) {
  return static_cast<uint32_t>(
      crc32(crc, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(bytes.size())));
}

// Chunk `index` of the cloud: points [index * per, ...), its arrays and their CRC-32.
qstrr::v1::MapChunk MakeChunk(const PointCloud& cloud, int index, int64_t per) {
  const std::size_t first = static_cast<std::size_t>(index * per);
  const std::size_t n = std::min<std::size_t>(per, cloud.size() - first);
  qstrr::v1::MapChunk c;
  c.set_index(index);
  c.set_xyz(Bytes(cloud.xyz, 3 * first, 3 * n));
  if (!cloud.normals.empty()) c.set_normals(Bytes(cloud.normals, 3 * first, 3 * n));
  if (!cloud.intensity.empty()) c.set_intensity(Bytes(cloud.intensity, first, n));
  if (!cloud.labels.empty()) c.set_labels(Bytes(cloud.labels, first, n));
  uint32_t crc = 0;
  for (const std::string* part : {&c.xyz(), &c.normals(), &c.intensity(), &c.labels()}) {
    crc = Crc(crc, *part);
  }
  c.set_crc32(crc);
  return c;
}

absl::StatusOr<std::string> ReadWholeFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::InvalidArgumentError(absl::StrCat("cannot open ", path));
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (in.bad()) return absl::InvalidArgumentError(absl::StrCat("cannot read ", path));
  return bytes.str();
}

int RunUpload(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  const std::string path = r.Positional(0);
  const std::string worker = r.NonEmpty("--worker").value_or("");
  const std::string robot = r.NonEmpty("--robot").value_or("");
  const std::string frame = r.NonEmpty("--frame").value_or("");
  std::string upload_id = r.String("--upload-id");
  int64_t per = r.Int("--chunk-points", 1, 4'000'000).value_or(1'000'000);
  std::optional<google::protobuf::Timestamp> time = r.Time("--time");
  std::vector<double> position = r.Numbers("--sensor-position", 3);
  std::vector<double> orientation = r.Numbers("--sensor-orientation", 4);
  const std::string format_name = r.String("--format");
  if (!r.ok()) return ctx.UsageError(r.status());
  auto format = CloudFormatOf(path, format_name);
  if (!format.ok()) return ctx.UsageError(format.status());
  auto bytes = ReadWholeFile(path);
  if (!bytes.ok()) return ctx.UsageError(bytes.status());
  auto cloud = ReadCloud(*bytes, *format, path);
  if (!cloud.ok()) {
    std::cerr << "qstrr: " << cloud.status().message() << "\n";
    return kExitUsage;
  }
  if (cloud->size() == 0) {
    std::cerr << "qstrr: " << path << " holds no points\n";
    return kExitUsage;
  }
  // A chunk is one message: its arrays stay under 60 MiB.
  const int64_t bytes_per_point = 12 + (cloud->normals.empty() ? 0 : 12) +
                                  (cloud->intensity.empty() ? 0 : 4) +
                                  (cloud->labels.empty() ? 0 : 4);
  const int64_t most = (int64_t{60} << 20) / bytes_per_point;
  if (per > most) {
    std::cerr << "qstrr: --chunk-points " << per << ": this file's chunks hold " << bytes_per_point
              << " bytes a point and must stay under 60 MiB: at most " << most << "\n";
    return kExitUsage;
  }
  if (upload_id.empty()) {
    // The same file again resumes the same upload.
    const std::size_t slash = path.rfind('/');
    upload_id = absl::StrCat(path.substr(slash == std::string::npos ? 0 : slash + 1), "-",
                             absl::Hex(Crc(0, *bytes)));
    for (char& ch : upload_id) {
      if (!absl::ascii_isalnum(ch) && ch != '_' && ch != '.' && ch != '-') ch = '_';
    }
  }
  auto stub = Stub(ctx);
  qstrr::v1::RegisterWorkerRequest reg;
  reg.set_worker_id(worker);
  reg.set_robot_id(robot);
  reg.set_map_frame(frame);
  qstrr::v1::WorkerSession session;
  if (auto s = Call(ctx, *stub, &IngestService::Stub::RegisterWorker, reg, &session); !s.ok()) {
    return ctx.RpcError(s);
  }
  // Where an earlier, interrupted upload of the same id stopped: it goes on in its chunks
  // (all of one size but the last, as the chunks received say).
  int next = 0;
  std::string map_id;
  {
    qstrr::v1::GetUploadRequest q;
    q.set_session_id(session.session_id());
    q.set_upload_id(upload_id);
    qstrr::v1::UploadStatus status;
    grpc::Status s = Call(ctx, *stub, &IngestService::Stub::GetUpload, q, &status);
    if (s.ok()) {
      next = status.chunks_received();
      map_id = status.map_id();
      if (map_id.empty() && next > 0) per = status.points_received() / next;
    } else if (s.error_code() != grpc::StatusCode::NOT_FOUND) {
      return ctx.RpcError(s);
    }
  }
  const int chunks = static_cast<int>((static_cast<int64_t>(cloud->size()) + per - 1) / per);
  int64_t seq = session.last_seq();
  int sent = 0;
  if (map_id.empty()) {
    grpc::ClientContext call;
    ctx.SetStreamDeadline(&call);
    auto stream = stub->UploadMap(&call);
    uint32_t total = 0;
    for (int i = 0; i < chunks; ++i) {
      qstrr::v1::MapChunk c = MakeChunk(*cloud, i, per);
      const std::string joined = c.xyz() + c.normals() + c.intensity() + c.labels();
      total = static_cast<uint32_t>(crc32_combine(total, c.crc32(),
                                                  static_cast<z_off_t>(joined.size())));
    }
    for (int i = next; i < chunks; ++i) {
      qstrr::v1::MapChunk c = MakeChunk(*cloud, i, per);
      c.set_session_id(session.session_id());
      c.set_seq(++seq);
      c.set_upload_id(upload_id);
      if (i == 0) {
        qstrr::v1::MapHeader* h = c.mutable_header();
        h->set_frame_id(frame);
        *h->mutable_acquisition_time() =
            time ? *time : *ToTimestamp(absl::Now());
        h->set_point_count(static_cast<int64_t>(cloud->size()));
        h->set_chunk_count(chunks);
        h->set_has_normals(!cloud->normals.empty());
        h->set_has_intensity(!cloud->intensity.empty());
        h->set_has_labels(!cloud->labels.empty());
        h->set_crc32(total);
        h->set_label(path);
        if (!position.empty()) SetVector(position, 0, h->mutable_sensor_pose()->mutable_position());
        if (!orientation.empty()) {
          SetQuaternion(orientation, 0, h->mutable_sensor_pose()->mutable_orientation());
        }
      }
      qstrr::v1::MapChunkAck ack;
      if (!stream->Write(c) || !stream->Read(&ack)) break;
      ++sent;
      if (!ack.map_id().empty()) map_id = ack.map_id();
    }
    stream->WritesDone();
    if (grpc::Status s = stream->Finish(); !s.ok()) return ctx.RpcError(s);
  }
  if (map_id.empty()) {
    std::cerr << "qstrr: the upload stopped before its last chunk; run the command again to "
                 "resume it\n";
    return kExitRpcError;
  }
  if (ctx.json()) {
    qstrr::v1::GetMapRequest q;
    std::cout << "{\"mapId\": \"" << map_id << "\", \"sessionId\": \"" << session.session_id()
              << "\", \"uploadId\": \"" << upload_id << "\", \"points\": " << cloud->size()
              << ", \"chunksSent\": " << sent << "}\n";
  } else {
    std::cout << "map " << map_id << ": " << cloud->size() << " points in " << chunks
              << " chunks (" << sent << " sent now, upload " << upload_id << ", session "
              << session.session_id() << ")\n";
  }
  return kExitOk;
}

int RunGet(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  qstrr::v1::GetMapRequest req;
  req.set_map_id(r.Positional(0));
  const std::string out_path = r.NonEmpty("--out").value_or("");
  const std::string format_name = r.String("--format");
  const bool ascii = r.Has("--ascii");
  if (!r.ok()) return ctx.UsageError(r.status());
  auto format = CloudFormatOf(out_path, format_name);
  if (!format.ok()) return ctx.UsageError(format.status());
  auto stub = Stub(ctx);
  grpc::ClientContext call;
  ctx.SetStreamDeadline(&call);
  auto reader = stub->GetMap(&call, req);
  PointCloud cloud;
  qstrr::v1::MapChunk c;
  auto append = [](const std::string& bytes, auto* v) {
    const std::size_t n = bytes.size() / sizeof((*v)[0]);
    const std::size_t at = v->size();
    v->resize(at + n);
    std::memcpy(v->data() + at, bytes.data(), n * sizeof((*v)[0]));
  };
  while (reader->Read(&c)) {
    append(c.xyz(), &cloud.xyz);
    append(c.normals(), &cloud.normals);
    append(c.intensity(), &cloud.intensity);
    append(c.labels(), &cloud.labels);
  }
  if (grpc::Status s = reader->Finish(); !s.ok()) return ctx.RpcError(s);
  std::ofstream out(out_path, std::ios::binary);
  out << WriteCloud(cloud, *format, ascii || *format == CloudFormat::kXyz);
  if (!out) {
    std::cerr << "qstrr: cannot write " << out_path << "\n";
    return kExitUsage;
  }
  if (!ctx.json()) std::cout << "wrote " << cloud.size() << " points to " << out_path << "\n";
  return kExitOk;
}

int RunList(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  qstrr::v1::ListMapsRequest req;
  req.set_session_id(r.String("--session"));
  if (auto t = r.Time("--as-of")) *req.mutable_read()->mutable_as_of() = *t;
  std::optional<int64_t> limit = r.Int("--limit", 1, INT64_MAX);
  if (!r.ok()) return ctx.UsageError(r.status());
  auto stub = Stub(ctx);
  qstrr::v1::ListMapsResponse all;
  grpc::Status s = FetchAll(
      limit, 1000, r.String("--page-token"),
      [&](int32_t page_size, const std::string& token, qstrr::v1::ListMapsResponse* page) {
        req.set_page_size(page_size);
        req.set_page_token(token);
        return Call(ctx, *stub, &IngestService::Stub::ListMaps, req, page);
      },
      [](qstrr::v1::ListMapsResponse& resp) { return resp.mutable_maps(); }, &all);
  if (!s.ok()) return ctx.RpcError(s);
  if (ctx.json()) {
    PrintJson(all, std::cout);
    return kExitOk;
  }
  Table table({"MAP", "POINTS", "FRAME", "ACQUIRED", "WORKER", "ROBOT", "REFERENCE OF"});
  for (const qstrr::v1::MapInfo& m : all.maps()) {
    std::string refs;
    for (const std::string& a : m.reference_of()) absl::StrAppend(&refs, refs.empty() ? "" : ",", a);
    table.Add({m.map_id(), absl::StrCat(m.header().point_count()), m.header().frame_id(),
               TimeOrDash(m.header().has_acquisition_time(), m.header().acquisition_time()),
               m.worker_id(), m.robot_id(), refs.empty() ? "-" : refs});
  }
  table.Print(std::cout);
  return kExitOk;
}

int RunReference(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  const std::string area = r.Positional(0);
  const std::string map = r.String("--set");
  if (!r.ok()) return ctx.UsageError(r.status());
  auto stub = Stub(ctx);
  qstrr::v1::MapInfo info;
  grpc::Status s;
  if (!map.empty()) {
    qstrr::v1::SetReferenceMapRequest req;
    req.set_map_id(map);
    req.set_area_id(area);
    s = Call(ctx, *stub, &IngestService::Stub::SetReferenceMap, req, &info);
  } else {
    qstrr::v1::GetReferenceMapRequest req;
    req.set_area_id(area);
    s = Call(ctx, *stub, &IngestService::Stub::GetReferenceMap, req, &info);
  }
  if (!s.ok()) return ctx.RpcError(s);
  if (ctx.json()) {
    PrintJson(info, std::cout);
  } else {
    std::cout << "the reference map of " << area << " is " << info.map_id() << " ("
              << info.header().point_count() << " points, acquired "
              << TimeOrDash(info.header().has_acquisition_time(), info.header().acquisition_time())
              << ")\n";
  }
  return kExitOk;
}

int RunDiff(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  qstrr::v1::DetectChangesRequest req;
  req.set_scan_map_id(r.Positional(0));
  req.set_reference_map_id(r.String("--reference"));
  req.set_area_id(r.String("--area"));
  if (auto v = r.Double("--radius")) req.set_radius(*v);
  if (auto v = r.Double("--cluster-radius")) req.set_cluster_radius(*v);
  if (auto v = r.Int("--min-points", 1, 1'000'000'000)) req.set_min_cluster_points(*v);
  req.set_detect_missing(r.Has("--missing"));
  if (auto v = r.Double("--coverage-radius")) req.set_coverage_radius(*v);
  const std::string out_dir = r.String("--out-dir");
  if (!r.ok()) return ctx.UsageError(r.status());
  if (req.reference_map_id().empty() == req.area_id().empty()) {
    return ctx.UsageError(absl::InvalidArgumentError("give --reference MAP or --area AREA"));
  }
  if (!out_dir.empty()) {
    // Made (or found unusable) before anything is sent: exit 2 means nothing was.
    std::error_code error;
    std::filesystem::create_directories(out_dir, error);
    if (error || !std::filesystem::is_directory(out_dir)) {
      return ctx.UsageError(
          absl::InvalidArgumentError(absl::StrCat("--out-dir: cannot make the folder ", out_dir,
                                                  ": ", error ? error.message() : "not a folder")));
    }
  }
  auto stub = Stub(ctx);
  qstrr::v1::DetectChangesResponse resp;
  if (auto s = Call(ctx, *stub, &IngestService::Stub::DetectChanges, req, &resp); !s.ok()) {
    return ctx.RpcError(s);
  }
  // Each candidate's points as a PLY file, for a look or the classifier.
  int written = 0;
  auto save = [&](const qstrr::v1::ChangeCandidate& c, const std::string& kind, int i) -> bool {
    if (out_dir.empty()) return true;
    PointCloud cloud;
    cloud.xyz.resize(c.xyz().size() / 4);
    std::memcpy(cloud.xyz.data(), c.xyz().data(), 4 * cloud.xyz.size());
    std::ofstream out(absl::StrCat(out_dir, "/", kind, "-", i, ".ply"), std::ios::binary);
    out << WriteCloud(cloud, CloudFormat::kPly, false);
    ++written;
    return static_cast<bool>(out);
  };
  if (ctx.json()) {
    for (auto* list : {resp.mutable_appeared(), resp.mutable_disappeared()}) {
      int i = 0;
      for (auto& c : *list) {
        if (!save(c, list == resp.mutable_appeared() ? "appeared" : "disappeared", i++)) {
          std::cerr << "qstrr: cannot write to " << out_dir << "\n";
          return kExitRpcError;  // sent already: not a usage error
        }
        c.clear_xyz();  // the points go to files, not to the terminal
      }
    }
    PrintJson(resp, std::cout);
    return kExitOk;
  }
  std::cout << resp.opi_points() << " points of the scan have no reference point near (against "
            << resp.reference_map_id() << ")";
  if (req.detect_missing()) std::cout << ", " << resp.missing_points() << " reference points are gone";
  std::cout << "\n";
  Table table({"CHANGE", "POINTS", "MIN", "MAX", "CENTROID", "HULL"});
  for (const auto* list : {&resp.appeared(), &resp.disappeared()}) {
    const std::string kind = list == &resp.appeared() ? "appeared" : "disappeared";
    int i = 0;
    for (const qstrr::v1::ChangeCandidate& c : *list) {
      if (!save(c, kind, i)) {
        std::cerr << "qstrr: cannot write to " << out_dir << "\n";
        return kExitRpcError;  // sent already: not a usage error
      }
      table.Add({absl::StrCat(kind, " ", i++), absl::StrCat(c.point_count()),
                 FormatVector(c.min()), FormatVector(c.max()), FormatVector(c.centroid()),
                 c.hull_size() ? absl::StrCat(c.hull_size(), " vertices") : "-"});
    }
  }
  table.Print(std::cout);
  if (written) std::cout << "wrote " << written << " PLY files to " << out_dir << "\n";
  return kExitOk;
}

int RunSegment(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  qstrr::v1::SegmentMapRequest req;
  req.set_map_id(r.Positional(0));
  if (auto v = r.Double("--max-distance")) req.set_max_distance(*v);
  if (auto v = r.Double("--max-angle")) req.set_max_angle(*v);
  if (auto v = r.Int("--min-points", 3, 1'000'000'000)) req.set_min_region_points(*v);
  if (auto v = r.Int("--neighbours", 3, 1000)) req.set_neighbours(*v);
  req.set_commit(r.Has("--commit"));
  if (!r.ok()) return ctx.UsageError(r.status());
  auto stub = Stub(ctx);
  qstrr::v1::SegmentMapResponse resp;
  if (auto s = Call(ctx, *stub, &IngestService::Stub::SegmentMap, req, &resp); !s.ok()) {
    return ctx.RpcError(s);
  }
  if (ctx.json()) {
    PrintJson(resp, std::cout);
    return kExitOk;
  }
  std::cout << resp.planes() << " planes, " << resp.segments_size()
            << " of them a floor, a ceiling or a wall\n";
  Table table({"#", "CONCEPT", "ENTITY", "POINTS", "NORMAL", "CENTROID"});
  for (int i = 0; i < resp.segments_size(); ++i) {
    const qstrr::v1::MapSegment& s = resp.segments(i);
    table.Add({absl::StrCat(i), s.concept_name(), s.entity_id().empty() ? "-" : s.entity_id(),
               absl::StrCat(s.point_count()), FormatVector(s.normal()), FormatVector(s.centroid())});
  }
  table.Print(std::cout);
  if (resp.relations_size() > 0) {
    Table relations({"SUBJECT", "RELATION", "OBJECT"});
    for (const auto& x : resp.relations()) {
      relations.Add({absl::StrCat(x.subject()), x.relation(), absl::StrCat(x.object())});
    }
    std::cout << "\n";
    relations.Print(std::cout);
  }
  return kExitOk;
}

}  // namespace

std::vector<CommandSpec> MapCommands() {
  // clang-format off
  return {
      {"map", "upload", "FILE", 1, 1,
       {{"--worker", "W", "the mapping worker sending it", true},
        {"--robot", "R", "the robot it runs on", true},
        {"--frame", "F", "the map frame of the points", true},
        {"--format", "ply|pcd|xyz", "the file's format (default: its extension)"},
        {"--time", "T", "the acquisition time (default: now)"},
        {"--sensor-position", "x,y,z", "where the sensor was"},
        {"--sensor-orientation", "w,x,y,z", "its orientation"},
        {"--chunk-points", "N", "points a chunk (default 1,000,000)"},
        {"--upload-id", "ID", "the upload's id (default: from the file's name and checksum)"}},
       "upload a point cloud as a map, in chunks, resuming an interrupted upload of the file",
       "Reads PLY (ASCII or binary), PCD (ASCII or binary) or XYZ; keeps x, y, z, normals, "
       "intensity and labels. The worker's session is registered (or resumed); chunks are "
       "acknowledged once durable, and the map is committed with the last. Run the same "
       "command again after an interruption: it goes on from the last acknowledged chunk.",
       RunUpload},
      {"map", "get", "MAP", 1, 1,
       {{"--out", "FILE", "the file to write", true},
        {"--format", "ply|pcd|xyz", "its format (default: its extension)"},
        {"--ascii", "", "ASCII PLY or PCD (default binary)"}},
       "write a map's points to a PLY, PCD or XYZ file", "", RunGet},
      {"map", "list", "", 0, 0,
       {{"--session", "S", "only the maps of this session"}, AsOfFlag(), LimitFlag(),
        PageTokenFlag()},
       "list the maps, in the order they were committed", "", RunList},
      {"map", "diff", "SCAN", 1, 1,
       {{"--reference", "MAP", "the reference map"},
        {"--area", "AREA", "or the reference map of this area"},
        {"--radius", "M", "a scan point with a reference point this close is unchanged (0.1)"},
        {"--cluster-radius", "M", "points this close belong to one object (2 x radius)"},
        {"--min-points", "N", "smaller clusters are noise (10)"},
        {"--missing", "", "also what was taken away (needs a scan as dense as the reference)"},
        {"--coverage-radius", "M", "with --missing: reference points farther from the scan were "
                                   "not seen (2)"},
        {"--out-dir", "DIR", "write each candidate's points to DIR/appeared-N.ply"}},
       "the objects of potential interest of an aligned scan: what the reference map lacks",
       "", RunDiff},
      {"map", "segment", "MAP", 1, 1,
       {{"--max-distance", "M", "a plane's points are this close to it (0.05)"},
        {"--max-angle", "DEG", "their normals this close to its (20)"},
        {"--min-points", "N", "smaller planes are left out (200)"},
        {"--neighbours", "K", "the neighbourhoods of region growing (12)"},
        {"--commit", "", "create the planes as Floor, Ceiling and Wall entities with their "
                         "relations"}},
       "the floor, ceiling and walls of a map: its planes, labelled, with the relations between "
       "them", "", RunSegment},
      {"map", "reference", "AREA", 1, 1,
       {{"--set", "MAP", "make MAP the reference map of AREA"}},
       "print (or, with --set, mark) the reference map of an area",
       "The history of maps and marks stays; the latest mark holds.", RunReference},
  };
  // clang-format on
}

}  // namespace qstrr::cli
