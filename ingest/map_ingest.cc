#include "ingest/map_ingest.h"

#include <zlib.h>

#include <cmath>
#include <cstring>
#include <optional>
#include <random>
#include <thread>
#include <variant>

#include "absl/container/flat_hash_map.h"
#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "geometry/shapes.h"
#include "ontology/validate.h"
#include "reasoner/shape_solid.h"

namespace qstrr::ingest {

using ontology::WithField;

namespace {

uint32_t Crc(uint32_t crc, absl::string_view bytes) {
  // zlib takes lengths as uInt: feed large arrays in pieces.
  while (!bytes.empty()) {
    const std::size_t n = std::min<std::size_t>(bytes.size(), 1u << 30);
    crc = static_cast<uint32_t>(
        crc32(crc, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(n)));
    bytes.remove_prefix(n);
  }
  return crc;
}

// The first float of `bytes` (packed little-endian, `per` a point) that is not finite: its
// point and component.
std::optional<std::pair<int64_t, int>> FirstNonFinite(absl::string_view bytes, int per) {
  const std::size_t n = bytes.size() / 4;
  for (std::size_t i = 0; i < n; ++i) {
    float v;
    std::memcpy(&v, bytes.data() + 4 * i, 4);  // little-endian hosts (x86-64, arm64)
    if (!std::isfinite(v)) return std::make_pair(static_cast<int64_t>(i / per), int(i % per));
  }
  return std::nullopt;
}

}  // namespace

uint32_t ChunkCrc32(absl::string_view xyz, absl::string_view normals,
                    absl::string_view intensity, absl::string_view labels) {
  uint32_t crc = 0;
  for (absl::string_view part : {xyz, normals, intensity, labels}) crc = Crc(crc, part);
  return crc;
}

absl::StatusOr<ontology::WorkerSession> MapIngest::RegisterWorker(const std::string& worker_id,
                                                                  const std::string& robot_id,
                                                                  const std::string& map_frame) {
  if (auto s = ontology::ValidateId(worker_id); !s.ok()) return WithField("worker_id", s);
  if (auto s = ontology::ValidateId(robot_id); !s.ok()) return WithField("robot_id", s);
  if (auto s = ontology::ValidateFrameId(map_frame); !s.ok()) return WithField("map_frame", s);
  return store_->RegisterWorker(worker_id, robot_id, map_frame);
}

absl::StatusOr<ontology::WorkerSession> MapIngest::GetSession(const std::string& session_id) {
  if (auto s = ontology::ValidateId(session_id); !s.ok()) return WithField("session_id", s);
  return store_->GetSession(session_id);
}

absl::Status MapIngest::CheckHeader(const ontology::MapHeader& h) const {
  if (auto s = ontology::ValidateFrameId(h.frame_id); !s.ok()) {
    return WithField("header.frame_id", s);
  }
  if (h.point_count < 1) {
    return absl::InvalidArgumentError(absl::StrCat(
        "header.point_count: a map needs at least one point (", h.point_count, " given)"));
  }
  if (h.point_count > options_.max_map_points) {
    return absl::ResourceExhaustedError(
        absl::StrCat("header.point_count: ", h.point_count, " points is over this server's limit of ",
                     options_.max_map_points, " a map"));
  }
  if (h.chunk_count < 1 || h.chunk_count > h.point_count) {
    return absl::InvalidArgumentError(absl::StrCat(
        "header.chunk_count: ", h.chunk_count, " chunks for ", h.point_count,
        " points (at least one, at most one a point)"));
  }
  return absl::OkStatus();
}

absl::StatusOr<ontology::ChunkResult> MapIngest::AppendChunk(ontology::MapChunkRecord c,
                                                             uint32_t crc32) {
  if (auto s = ontology::ValidateId(c.session_id); !s.ok()) return WithField("session_id", s);
  if (auto s = ontology::ValidateId(c.upload_id); !s.ok()) return WithField("upload_id", s);
  if (c.seq < 1) {
    return absl::InvalidArgumentError(absl::StrCat("seq: must be 1 or more, not ", c.seq));
  }
  if (c.index < 0) {
    return absl::InvalidArgumentError(absl::StrCat("index: must be 0 or more, not ", c.index));
  }
  const std::string where = absl::StrCat("chunk ", c.index, " of upload '", c.upload_id, "'");
  auto session = store_->GetSession(c.session_id);
  if (!session.ok()) return session.status();
  c.crc32 = crc32;  // a retry must carry the same arrays
  if (c.seq <= session->last_seq) return store_->AppendMapChunk(c);  // a retry: what it did
  // What the upload holds so far.
  ontology::MapHeader header;
  int64_t points_before = 0;
  uint32_t crc_before = 0;
  if (c.index == 0) {
    if (!c.header) return absl::InvalidArgumentError(absl::StrCat(where, ": needs the header"));
    if (auto s = CheckHeader(*c.header); !s.ok()) {
      return absl::Status(s.code(), absl::StrCat(where, ": ", s.message()));
    }
    header = *c.header;
  } else {
    if (c.header) {
      return absl::InvalidArgumentError(
          absl::StrCat(where, ": only chunk 0 carries the header"));
    }
    auto upload = store_->GetUpload(c.session_id, c.upload_id);
    if (!upload.ok()) return upload.status();
    if (!upload->map_id.empty()) {
      return absl::FailedPreconditionError(absl::StrCat(
          where, ": the upload is committed already (map '", upload->map_id, "')"));
    }
    if (c.index != upload->chunks_received) {
      // The store checks it again in its transaction (two streams of one upload).
      return absl::FailedPreconditionError(absl::StrCat(
          where, " is out of order: expected chunk ", upload->chunks_received));
    }
    header = upload->header;
    points_before = upload->points_received;
    crc_before = upload->crc_so_far;
  }
  // The arrays.
  if (c.xyz.size() % 12 != 0 || c.xyz.empty()) {
    return absl::InvalidArgumentError(absl::StrCat(
        where, ": xyz holds ", c.xyz.size(), " bytes; it needs 12 (three float32) a point and "
        "at least one point"));
  }
  const int64_t n = static_cast<int64_t>(c.xyz.size() / 12);
  auto check_length = [&](absl::string_view name, const std::string& bytes, bool present,
                          std::size_t per) -> absl::Status {
    const std::size_t want = present ? per * n : 0;
    if (bytes.size() == want) return absl::OkStatus();
    return absl::InvalidArgumentError(absl::StrCat(
        where, ": ", name, " holds ", bytes.size(), " bytes; ", n, " points ",
        present ? absl::StrCat("need ", want) : std::string("need none (the header has none)")));
  };
  if (auto s = check_length("normals", c.normals, header.has_normals, 12); !s.ok()) return s;
  if (auto s = check_length("intensity", c.intensity, header.has_intensity, 4); !s.ok()) return s;
  if (auto s = check_length("labels", c.labels, header.has_labels, 4); !s.ok()) return s;
  for (auto [name, bytes, per] : {std::tuple{"xyz", &c.xyz, 3}, std::tuple{"normals", &c.normals, 3},
                                  std::tuple{"intensity", &c.intensity, 1}}) {
    if (auto bad = FirstNonFinite(*bytes, per)) {
      static constexpr const char* kAxis[] = {"x", "y", "z"};
      return absl::InvalidArgumentError(absl::StrCat(
          where, ": point ", bad->first, " (", points_before + bad->first, " of the map): ", name,
          per == 3 ? absl::StrCat(" ", kAxis[bad->second]) : "", " is not a finite number"));
    }
  }
  const uint32_t crc = ChunkCrc32(c.xyz, c.normals, c.intensity, c.labels);
  if (crc != crc32) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "%s: checksum 0x%08x does not match its arrays (0x%08x): the chunk was damaged", where,
        crc32, crc));
  }
  c.points = n;
  c.points_so_far = points_before + n;
  const std::size_t length = c.xyz.size() + c.normals.size() + c.intensity.size() + c.labels.size();
  c.crc_so_far = static_cast<uint32_t>(crc32_combine(crc_before, crc, static_cast<z_off_t>(length)));
  if (c.index < header.chunk_count - 1 && c.points_so_far >= header.point_count) {
    return absl::InvalidArgumentError(absl::StrCat(
        where, ": the upload would hold all ", header.point_count, " points before its last ",
        "chunk (", header.chunk_count, " chunks)"));
  }
  if (c.points_so_far > header.point_count) {
    return absl::InvalidArgumentError(absl::StrCat(
        where, ": the upload would hold ", c.points_so_far, " points, more than the header's ",
        header.point_count));
  }
  if (c.index == header.chunk_count - 1) {
    if (c.points_so_far != header.point_count) {
      return absl::InvalidArgumentError(absl::StrCat(
          where, " is the last: the chunks hold ", c.points_so_far, " points, the header says ",
          header.point_count));
    }
    if (c.crc_so_far != header.crc32) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "%s is the last: the upload's checksum 0x%08x does not match the header's 0x%08x",
          where, c.crc_so_far, header.crc32));
    }
    c.commit_map_id = ontology::GenerateId("map");
  } else if (c.index >= header.chunk_count) {
    return absl::InvalidArgumentError(
        absl::StrCat(where, ": the header says ", header.chunk_count, " chunks"));
  }
  return store_->AppendMapChunk(c);
}

absl::StatusOr<ontology::UploadStatus> MapIngest::GetUpload(const std::string& session_id,
                                                            const std::string& upload_id) {
  if (auto s = ontology::ValidateId(session_id); !s.ok()) return WithField("session_id", s);
  if (auto s = ontology::ValidateId(upload_id); !s.ok()) return WithField("upload_id", s);
  return store_->GetUpload(session_id, upload_id);
}

absl::StatusOr<std::vector<float>> MapIngest::Points(const std::string& map_id,
                                                     std::vector<float>* normals) {
  std::vector<float> xyz;
  auto append = [](const std::string& bytes, std::vector<float>* to) {
    const std::size_t at = to->size();
    to->resize(at + bytes.size() / 4);
    std::memcpy(to->data() + at, bytes.data(), bytes.size());
  };
  absl::Status s = store_->ReadMapChunks(map_id, [&](const ontology::MapChunkRecord& c) {
    append(c.xyz, &xyz);
    if (normals != nullptr) append(c.normals, normals);
    return absl::OkStatus();
  });
  if (!s.ok()) return s;
  return xyz;
}

namespace {

ChangeCandidate Candidate(const ChangeCluster& c, const std::vector<float>& xyz) {
  ChangeCandidate out;
  out.point_count = static_cast<int64_t>(c.points.size());
  std::copy_n(c.min, 3, out.min);
  std::copy_n(c.max, 3, out.max);
  std::copy_n(c.centroid, 3, out.centroid);
  std::vector<Eigen::Vector3d> points;
  out.xyz.reserve(3 * c.points.size());
  for (uint32_t i : c.points) {
    out.xyz.insert(out.xyz.end(), &xyz[3 * i], &xyz[3 * i] + 3);
    points.emplace_back(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
  }
  if (auto hull = geometry::MakeConvexHull(points); hull.ok()) {
    for (const auto& v : hull->mesh().vertices) {
      out.hull.insert(out.hull.end(), {float(v.x()), float(v.y()), float(v.z())});
    }
  }
  return out;
}

}  // namespace

absl::StatusOr<Changes> MapIngest::DetectChanges(const std::string& scan_map_id,
                                                 const std::string& reference_map_id,
                                                 const std::string& area_id,
                                                 const ChangeOptions& options) {
  if (auto s = ontology::ValidateId(scan_map_id); !s.ok()) return WithField("scan_map_id", s);
  auto scan_info = store_->GetMap(scan_map_id, {});
  if (!scan_info.ok()) return WithField("scan_map_id", scan_info.status());
  std::string ref_id = reference_map_id;
  if (ref_id.empty()) {
    if (auto s = ontology::ValidateId(area_id); !s.ok()) {
      return WithField("area_id (or reference_map_id)", s);
    }
    auto ref = store_->GetReferenceMap(area_id, {});
    if (!ref.ok()) return WithField("area_id", ref.status());
    ref_id = ref->id;
  }
  auto ref_info = store_->GetMap(ref_id, {});
  if (!ref_info.ok()) return WithField("reference_map_id", ref_info.status());
  if (ref_info->header.frame_id != scan_info->header.frame_id) {
    return absl::FailedPreconditionError(absl::StrCat(
        "the scan '", scan_map_id, "' is in frame '", scan_info->header.frame_id,
        "', the reference '", ref_id, "' in '", ref_info->header.frame_id,
        "': align the scan first"));
  }
  std::shared_ptr<const Reference> reference;
  {
    absl::MutexLock lock(&mutex_);
    if (reference_ && reference_->map_id == ref_id && reference_->radius == options.radius) {
      reference = reference_;
    }
  }
  if (!reference) {
    if (!(std::isfinite(options.radius) && options.radius > 0)) {
      return absl::InvalidArgumentError(
          absl::StrCat("radius: must be a positive number of metres, not ", options.radius));
    }
    auto built = std::make_shared<Reference>();
    built->map_id = ref_id;
    built->radius = options.radius;
    auto xyz = Points(ref_id);
    if (!xyz.ok()) return xyz.status();
    built->xyz = *std::move(xyz);
    built->grid = std::make_unique<PointGrid>(built->xyz, static_cast<float>(options.radius));
    reference = built;
    absl::MutexLock lock(&mutex_);
    reference_ = reference;
  }
  auto scan = Points(scan_map_id);
  if (!scan.ok()) return scan.status();
  ChangeOptions limited = options;
  limited.max_changed_points = kMaxChangedPoints;
  auto report = ingest::DetectChanges(*reference->grid, reference->xyz, *scan, limited);
  if (!report.ok()) return report.status();
  Changes out;
  out.reference_map_id = ref_id;
  out.opi_points = report->opi_points;
  out.missing_points = report->missing_points;
  for (const ChangeCluster& c : report->appeared) out.appeared.push_back(Candidate(c, *scan));
  for (const ChangeCluster& c : report->disappeared) {
    out.disappeared.push_back(Candidate(c, reference->xyz));
  }
  return out;
}

absl::StatusOr<std::vector<reasoner::KnowledgeBase::OpiOutcome>> MapIngest::ReportOpis(
    std::vector<OpiReport> reports) {
  if (reports.empty()) return absl::InvalidArgumentError("reports is empty");
  std::vector<ontology::OpiRecord> records(reports.size());
  // The solids too, outside the monitor's lock: each report on its own (the hulls are most of
  // the work), on two threads for a batch.
  std::vector<std::optional<geometry::Solid>> solids(reports.size());
  auto one = [&](std::size_t i) -> absl::Status {
    OpiReport& in = reports[i];
    const std::string where = absl::StrCat("reports[", i, "]");
    auto field = [&](absl::string_view name, const absl::Status& s) {
      return WithField(absl::StrCat(where, ".", name), s);
    };
    if (auto s = ontology::ValidateId(in.session_id); !s.ok()) return field("session_id", s);
    if (in.seq < 1) {
      return absl::InvalidArgumentError(absl::StrCat(where, ".seq: must be 1 or more"));
    }
    auto concept_name = kb_->ConceptOfLabel(in.label);
    if (!concept_name.ok()) return WithField(where, concept_name.status());
    if (!(in.confidence >= 0 && in.confidence <= 1)) {
      return absl::InvalidArgumentError(
          absl::StrCat(where, ".confidence: ", in.confidence, " is not in [0, 1]"));
    }
    ontology::ConvexHullShape shape;
    if (in.mesh) {
      if (!in.xyz.empty()) {
        return absl::InvalidArgumentError(absl::StrCat(where, ": give xyz or mesh, not both"));
      }
      if (!std::holds_alternative<ontology::MeshShape>(*in.mesh)) {
        return absl::InvalidArgumentError(absl::StrCat(where, ".mesh: must be a mesh"));
      }
      auto solid = reasoner::ToSolid(*in.mesh);
      if (!solid.ok()) return WithField(absl::StrCat(where, ".mesh"), solid.status());
      if (!*solid) return absl::InvalidArgumentError(absl::StrCat(where, ".mesh: no solid"));
      solids[i] = **std::move(solid);
      // The observation keeps the mesh's vertices as its points.
      const auto& m = std::get<ontology::MeshShape>(*in.mesh);
      std::vector<float> v(m.vertices.begin(), m.vertices.end());
      in.xyz.assign(reinterpret_cast<const char*>(v.data()), 4 * v.size());
    } else {
      if (in.xyz.size() % 12 != 0) {
        return absl::InvalidArgumentError(absl::StrCat(
            where, ".xyz: ", in.xyz.size(), " bytes; it needs 12 (three float32) a point"));
      }
      if (auto bad = FirstNonFinite(in.xyz, 3)) {
        static constexpr const char* kAxis[] = {"x", "y", "z"};
        return absl::InvalidArgumentError(absl::StrCat(
            where, ".xyz: point ", bad->first, " ", kAxis[bad->second], " is not a finite number"));
      }
      const std::size_t n = in.xyz.size() / 12;
      std::vector<Eigen::Vector3d> points(n);
      for (std::size_t k = 0; k < n; ++k) {
        float v[3];
        std::memcpy(v, in.xyz.data() + 12 * k, 12);
        points[k] = {v[0], v[1], v[2]};
      }
      auto hull = geometry::MakeConvexHull(points);
      if (!hull.ok()) {
        return absl::InvalidArgumentError(absl::StrCat(
            where,
            ".xyz: an OPI's shape is the convex hull of its points, which needs at least 4 "
            "points not all in one plane (",
            n, " given): ", hull.status().message()));
      }
      for (const auto& v : hull->mesh().vertices) {
        shape.points.insert(shape.points.end(), {v.x(), v.y(), v.z()});
      }
      solids[i] = *std::move(hull);
    }
    if (auto s = ontology::ValidatePose(in.sensor_pose); !s.ok()) return field("sensor_pose", s);
    if (!in.scan_map_id.empty()) {
      if (auto scan = store_->GetMap(in.scan_map_id, {}); !scan.ok()) {
        return field("scan_map_id", scan.status());
      }
    }
    ontology::OpiRecord& r = records[i];
    r.session_id = in.session_id;
    r.seq = in.seq;
    r.entity.concept_name = *concept_name;
    r.entity.label = in.label;
    if (in.mesh) {
      r.entity.shape = *std::move(in.mesh);
    } else {
      r.entity.shape = std::move(shape);
    }
    r.label = in.label;
    r.confidence = in.confidence;
    r.observed = in.observed;
    r.sensor_pose = in.sensor_pose;
    r.xyz = std::move(in.xyz);
    r.scan_map_id = in.scan_map_id;
    // What a retry must repeat: the label, the time, the points.
    r.content_crc =
        Crc(Crc(Crc(0, r.label),
                absl::string_view(reinterpret_cast<const char*>(&r.observed), sizeof r.observed)),
            r.xyz);
    return absl::OkStatus();
  };
  absl::flat_hash_map<std::string, int64_t> previous;
  for (std::size_t i = 0; i < reports.size(); ++i) {
    auto [it, added] = previous.try_emplace(reports[i].session_id, reports[i].seq);
    if (!added && reports[i].seq <= it->second) {
      return absl::InvalidArgumentError(absl::StrCat("reports[", i, "].seq: ", reports[i].seq,
                                                     " is not after the batch's previous report "
                                                     "of its session (",
                                                     it->second, ")"));
    }
    it->second = reports[i].seq;
  }
  std::vector<absl::Status> status(reports.size());
  auto run = [&](std::size_t first, std::size_t step) {
    for (std::size_t i = first; i < reports.size(); i += step) status[i] = one(i);
  };
  if (reports.size() >= 8) {
    std::thread other(run, 1, 2);
    run(0, 2);
    other.join();
  } else {
    run(0, 1);
  }
  for (const absl::Status& s : status) {
    if (!s.ok()) return s;  // the first report refused, in order
  }
  // An OPI belongs to the building the robot that saw it was in then: the entity whose id is
  // its session's robot_id (the default building when there is none).
  absl::flat_hash_map<std::string, std::string> robot_of_session;
  absl::flat_hash_map<std::pair<std::string, ontology::TimeNs>, std::string> building_at;
  for (ontology::OpiRecord& r : records) {
    auto [robot, added] = robot_of_session.try_emplace(r.session_id);
    if (added) {
      auto session = store_->GetSession(r.session_id);
      if (!session.ok()) return session.status();
      robot->second = session->robot_id;
    }
    auto [it, fresh] = building_at.try_emplace(std::make_pair(robot->second, r.observed));
    if (fresh) it->second = BuildingOfRobot(robot->second, r.observed);
    r.entity.building_id = it->second;
  }
  std::vector<geometry::Solid> built;
  built.reserve(solids.size());
  for (auto& solid : solids) built.push_back(*std::move(solid));
  return kb_->IngestOpis(std::move(records), std::move(built));
}

std::string MapIngest::BuildingOfRobot(const std::string& robot_id, ontology::TimeNs at) {
  auto robot = kb_->GetEntity(robot_id, at, {});
  if (!robot.ok() || robot->deleted) robot = kb_->GetEntity(robot_id, ontology::kTimeMax, {});
  if (!robot.ok() || robot->deleted) return {};
  return robot->entity.building_id;
}

absl::StatusOr<MapIngest::SegmentResult> MapIngest::SegmentMap(const std::string& map_id,
                                                               const SegmentOptions& options,
                                                               bool commit) {
  if (auto s = ontology::ValidateId(map_id); !s.ok()) return WithField("map_id", s);
  auto info = store_->GetMap(map_id, {});
  if (!info.ok()) return info.status();
  std::vector<float> normals;
  auto xyz = Points(map_id, &normals);
  if (!xyz.ok()) return xyz.status();
  // Where the sensor was; a header without a sensor pose (the identity) means the middle of the
  // cloud, which is inside the room it scanned.
  const auto& p = info->header.sensor_pose.position;
  Eigen::Vector3d sensor(p.x, p.y, p.z);
  if (info->header.sensor_pose == ontology::Pose{} && !xyz->empty()) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i + 2 < xyz->size(); i += 3) {
      sum += Eigen::Vector3d((*xyz)[i], (*xyz)[i + 1], (*xyz)[i + 2]);
    }
    sensor = sum / static_cast<double>(xyz->size() / 3);
  }
  auto segmentation = SegmentCloud(*xyz, normals, sensor, options);
  if (!segmentation.ok()) return segmentation.status();
  SegmentResult out;
  out.segmentation = *std::move(segmentation);
  if (!commit) return out;
  // All of it or nothing, under ids made from the map's (a map's segmentation is committed
  // once: again, whatever the options, its first segment's id exists and nothing is written).
  const ontology::TimeNs from = info->header.acquisition_time;
  // Where the robot mapped, when it did.
  const std::string building = BuildingOfRobot(
      info->robot_id,
      info->header.acquisition_time != 0 ? info->header.acquisition_time : ontology::kTimeMax);
  std::vector<ontology::Entity> entities;
  for (std::size_t k = 0; k < out.segmentation.segments.size(); ++k) {
    const Segment& seg = out.segmentation.segments[k];
    ontology::Entity e;
    e.id = absl::StrCat(map_id, ":segment-", k);
    e.concept_name = seg.concept_name;
    e.label = absl::StrCat(absl::AsciiStrToLower(seg.concept_name), " of map ", map_id);
    e.building_id = building;
    ontology::ConvexHullShape shape;
    for (const auto& v : seg.mesh.vertices) {
      shape.points.insert(shape.points.end(), {v.x(), v.y(), v.z()});
    }
    e.shape = std::move(shape);
    entities.push_back(std::move(e));
  }
  std::vector<ontology::RelationAssertion> relations;
  for (std::size_t k = 0; k < out.segmentation.relations.size(); ++k) {
    const SegmentRelation& r = out.segmentation.relations[k];
    ontology::RelationAssertion a;
    a.id = absl::StrCat(map_id, ":relation-", k);
    a.subject_id = entities[r.a].id;
    a.relation = r.relation;
    a.object_id = entities[r.b].id;
    a.valid.begin = from;
    a.source = absl::StrCat("map segment ", map_id);
    relations.push_back(std::move(a));
  }
  auto done = kb_->CreateEntitiesAndRelations(std::move(entities), from, std::move(relations));
  if (absl::IsAlreadyExists(done.status())) {
    return absl::AlreadyExistsError(absl::StrCat("map '", map_id,
                                                 "' was segmented and committed already (",
                                                 done.status().message(), ")"));
  }
  if (!done.ok()) return done.status();
  for (const auto& v : done->entities) out.entity_ids.push_back(v.entity.id);
  for (const auto& a : done->relations) out.assertion_ids.push_back(a.id);
  return out;
}

}  // namespace qstrr::ingest
