#include "server/ingest_service.h"

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "ontology/validate.h"
#include "server/convert.h"
#include "server/request_limits.h"
#include "server/status.h"

namespace qstrr::server {

namespace {

void ToProto(const ontology::WorkerSession& s, v1::WorkerSession* out) {
  out->set_session_id(s.id);
  out->set_worker_id(s.worker_id);
  out->set_robot_id(s.robot_id);
  out->set_map_frame(s.map_frame);
  out->set_last_seq(s.last_seq);
  *out->mutable_registered() = server::ToProto(s.registered);
}

absl::StatusOr<ontology::MapHeader> FromProto(const v1::MapHeader& h) {
  ontology::MapHeader out;
  out.frame_id = h.frame_id();
  out.sensor_pose = server::FromProto(h.sensor_pose());
  if (auto s = ontology::ValidatePose(out.sensor_pose); !s.ok()) {
    return ontology::WithField("header.sensor_pose", s);
  }
  if (!h.has_acquisition_time()) {
    return absl::InvalidArgumentError("header.acquisition_time: required");
  }
  auto t = server::FromProto(h.acquisition_time(), "header.acquisition_time");
  if (!t.ok()) return t.status();
  out.acquisition_time = *t;
  out.point_count = h.point_count();
  out.chunk_count = h.chunk_count();
  out.has_normals = h.has_normals();
  out.has_intensity = h.has_intensity();
  out.has_labels = h.has_labels();
  out.crc32 = h.crc32();
  out.label = h.label();
  return out;
}

void ToProto(const ontology::MapHeader& h, v1::MapHeader* out) {
  out->set_frame_id(h.frame_id);
  server::ToProto(h.sensor_pose, out->mutable_sensor_pose());
  *out->mutable_acquisition_time() = server::ToProto(h.acquisition_time);
  out->set_point_count(h.point_count);
  out->set_chunk_count(h.chunk_count);
  out->set_has_normals(h.has_normals);
  out->set_has_intensity(h.has_intensity);
  out->set_has_labels(h.has_labels);
  out->set_crc32(h.crc32);
  out->set_label(h.label);
}

void ToProto(const ontology::MapInfo& m, v1::MapInfo* out) {
  out->set_map_id(m.id);
  out->set_session_id(m.session_id);
  out->set_worker_id(m.worker_id);
  out->set_robot_id(m.robot_id);
  ToProto(m.header, out->mutable_header());
  *out->mutable_record_time() = server::ToProto(m.record_time);
  for (const std::string& a : m.reference_of) out->add_reference_of(a);
}

}  // namespace

grpc::Status IngestService::RegisterWorker(grpc::ServerContext*,
                                           const v1::RegisterWorkerRequest* r,
                                           v1::WorkerSession* out) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  auto session = ingest_->RegisterWorker(r->worker_id(), r->robot_id(), r->map_frame());
  if (!session.ok()) return ToGrpcStatus(session.status());
  ToProto(*session, out);
  return grpc::Status::OK;
}

grpc::Status IngestService::GetSession(grpc::ServerContext*, const v1::GetSessionRequest* r,
                                       v1::WorkerSession* out) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  auto session = ingest_->GetSession(r->session_id());
  if (!session.ok()) return ToGrpcStatus(session.status());
  ToProto(*session, out);
  return grpc::Status::OK;
}

grpc::Status IngestService::UploadMap(
    grpc::ServerContext* context, grpc::ServerReaderWriter<v1::MapChunkAck, v1::MapChunk>* stream) {
  v1::MapChunk chunk;
  while (stream->Read(&chunk)) {
    if (grpc::Status s = CheckRequest(chunk); !s.ok()) return s;
    ontology::MapChunkRecord c;
    c.session_id = chunk.session_id();
    c.seq = chunk.seq();
    c.upload_id = chunk.upload_id();
    c.index = chunk.index();
    if (chunk.has_header()) {
      auto header = FromProto(chunk.header());
      if (!header.ok()) {
        return ToGrpcStatus(absl::Status(
            header.status().code(),
            absl::StrCat("chunk ", c.index, " (seq ", c.seq, "): ", header.status().message())));
      }
      c.header = *std::move(header);
    }
    c.xyz = std::move(*chunk.mutable_xyz());
    c.normals = std::move(*chunk.mutable_normals());
    c.intensity = std::move(*chunk.mutable_intensity());
    c.labels = std::move(*chunk.mutable_labels());
    auto result = ingest_->AppendChunk(std::move(c), chunk.crc32());
    if (!result.ok()) return ToGrpcStatus(result.status());
    v1::MapChunkAck ack;
    ack.set_seq(result->seq);
    ack.set_upload_id(result->upload_id);
    ack.set_index(result->index);
    ack.set_points_received(result->points_received);
    ack.set_map_id(result->map_id);
    *ack.mutable_record_time() = ToProto(result->record_time);
    if (!stream->Write(ack)) {
      // The client went away; what was committed stays, it just was not acknowledged.
      return grpc::Status(grpc::StatusCode::CANCELLED, "the client closed the stream");
    }
  }
  if (context->IsCancelled()) {
    return grpc::Status(grpc::StatusCode::CANCELLED, "the stream was cancelled");
  }
  return grpc::Status::OK;
}

grpc::Status IngestService::GetUpload(grpc::ServerContext*, const v1::GetUploadRequest* r,
                                      v1::UploadStatus* out) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  auto status = ingest_->GetUpload(r->session_id(), r->upload_id());
  if (!status.ok()) return ToGrpcStatus(status.status());
  out->set_upload_id(status->upload_id);
  ToProto(status->header, out->mutable_header());
  out->set_chunks_received(status->chunks_received);
  out->set_points_received(status->points_received);
  out->set_map_id(status->map_id);
  return grpc::Status::OK;
}

grpc::Status IngestService::GetMap(grpc::ServerContext* context, const v1::GetMapRequest* r,
                                   grpc::ServerWriter<v1::MapChunk>* writer) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  if (auto s = ontology::ValidateId(r->map_id()); !s.ok()) {
    return ToGrpcStatus(ontology::WithField("map_id", s));
  }
  auto info = store_->GetMap(r->map_id(), {});
  if (!info.ok()) return ToGrpcStatus(info.status());
  absl::Status s = store_->ReadMapChunks(r->map_id(), [&](const ontology::MapChunkRecord& c) {
    if (context->IsCancelled()) return absl::CancelledError("the client cancelled");
    v1::MapChunk out;
    out.set_upload_id(c.upload_id);
    out.set_index(c.index);
    if (c.index == 0) ToProto(info->header, out.mutable_header());
    out.set_xyz(c.xyz);
    out.set_normals(c.normals);
    out.set_intensity(c.intensity);
    out.set_labels(c.labels);
    out.set_crc32(c.crc32);  // checked against the points as the store read them
    if (!writer->Write(out)) return absl::CancelledError("the client went away");
    return absl::OkStatus();
  });
  return ToGrpcStatus(s);
}

grpc::Status IngestService::DescribeMap(grpc::ServerContext*, const v1::GetMapRequest* r,
                                        v1::MapInfo* out) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  if (auto s = ontology::ValidateId(r->map_id()); !s.ok()) {
    return ToGrpcStatus(ontology::WithField("map_id", s));
  }
  auto info = store_->GetMap(r->map_id(), {});
  if (!info.ok()) return ToGrpcStatus(info.status());
  ToProto(*info, out);
  return grpc::Status::OK;
}

grpc::Status IngestService::ListMaps(grpc::ServerContext*, const v1::ListMapsRequest* r,
                                     v1::ListMapsResponse* out) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  ontology::MapQuery q;
  q.session_id = r->session_id();
  auto read = server::FromProto(r->read(), r->has_read());
  if (!read.ok()) return ToGrpcStatus(read.status());
  q.read = *read;
  auto limit = PageSize(r->page_size(), 100, 1000);
  if (!limit.ok()) return ToGrpcStatus(limit.status());
  q.limit = *limit;
  if (!r->page_token().empty()) {
    auto after = tokens_->Decode("maps", r->page_token());
    if (after.ok() && !absl::SimpleAtoi(*after, &q.after_key)) {
      after = absl::InvalidArgumentError("page_token: malformed");
    }
    if (!after.ok()) return ToGrpcStatus(after.status());
  }
  auto page = store_->ListMaps(q);
  if (!page.ok()) return ToGrpcStatus(page.status());
  for (const auto& m : page->maps) ToProto(m, out->add_maps());
  if (page->next_after_key != 0) {
    out->set_next_page_token(tokens_->Encode("maps", absl::StrCat(page->next_after_key)));
  }
  return grpc::Status::OK;
}

grpc::Status IngestService::SetReferenceMap(grpc::ServerContext*,
                                            const v1::SetReferenceMapRequest* r,
                                            v1::MapInfo* out) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  for (const auto& [field, id] : {std::pair{"map_id", &r->map_id()},
                                  std::pair{"area_id", &r->area_id()}}) {
    if (auto s = ontology::ValidateId(*id); !s.ok()) {
      return ToGrpcStatus(ontology::WithField(field, s));
    }
  }
  auto info = store_->SetReferenceMap(r->map_id(), r->area_id());
  if (!info.ok()) return ToGrpcStatus(info.status());
  ToProto(*info, out);
  return grpc::Status::OK;
}

grpc::Status IngestService::GetReferenceMap(grpc::ServerContext*,
                                            const v1::GetReferenceMapRequest* r,
                                            v1::MapInfo* out) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  if (auto s = ontology::ValidateId(r->area_id()); !s.ok()) {
    return ToGrpcStatus(ontology::WithField("area_id", s));
  }
  auto read = server::FromProto(r->read(), r->has_read());
  if (!read.ok()) return ToGrpcStatus(read.status());
  auto info = store_->GetReferenceMap(r->area_id(), *read);
  if (!info.ok()) return ToGrpcStatus(info.status());
  ToProto(*info, out);
  return grpc::Status::OK;
}

namespace {

void ToProto(const ingest::ChangeCandidate& c, v1::ChangeCandidate* out) {
  out->set_point_count(c.point_count);
  auto vec = [](const float* v, v1::Vector3* o) {
    o->set_x(v[0]);
    o->set_y(v[1]);
    o->set_z(v[2]);
  };
  vec(c.min, out->mutable_min());
  vec(c.max, out->mutable_max());
  vec(c.centroid, out->mutable_centroid());
  for (std::size_t i = 0; i + 2 < c.hull.size(); i += 3) vec(&c.hull[i], out->add_hull());
  out->set_xyz(std::string(reinterpret_cast<const char*>(c.xyz.data()), 4 * c.xyz.size()));
}

}  // namespace

grpc::Status IngestService::DetectChanges(grpc::ServerContext*,
                                          const v1::DetectChangesRequest* r,
                                          v1::DetectChangesResponse* out) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  ingest::ChangeOptions options;
  if (r->radius() != 0) options.radius = r->radius();
  options.cluster_radius = r->cluster_radius() != 0 ? r->cluster_radius() : 2 * options.radius;
  if (r->min_cluster_points() != 0) options.min_cluster_points = r->min_cluster_points();
  options.detect_missing = r->detect_missing();
  if (r->coverage_radius() != 0) options.coverage_radius = r->coverage_radius();
  auto changes = ingest_->DetectChanges(r->scan_map_id(), r->reference_map_id(), r->area_id(),
                                        options);
  if (!changes.ok()) return ToGrpcStatus(changes.status());
  out->set_reference_map_id(changes->reference_map_id);
  out->set_opi_points(changes->opi_points);
  out->set_missing_points(changes->missing_points);
  for (const auto& c : changes->appeared) ToProto(c, out->add_appeared());
  for (const auto& c : changes->disappeared) ToProto(c, out->add_disappeared());
  return grpc::Status::OK;
}

grpc::Status IngestService::ReportOpis(grpc::ServerContext*, const v1::ReportOpisRequest* r,
                                       v1::ReportOpisResponse* out) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  if (r->reports_size() > 10000) {
    return ToGrpcStatus(absl::ResourceExhaustedError(
        absl::StrCat("a batch of ", r->reports_size(), " reports; at most 10000")));
  }
  std::vector<ingest::MapIngest::OpiReport> reports;
  for (int i = 0; i < r->reports_size(); ++i) {
    const v1::OpiReport& p = r->reports(i);
    ingest::MapIngest::OpiReport in;
    in.session_id = p.session_id();
    in.seq = p.seq();
    in.label = p.label();
    in.confidence = p.confidence();
    if (const int64_t points = static_cast<int64_t>(p.xyz().size() / 12);
        points > shape_limits_.max_points) {
      return ToGrpcStatus(absl::ResourceExhaustedError(
          absl::StrCat("reports[", i, "].xyz: ", points, " points; at most ",
                       shape_limits_.max_points, " (qstrrd --max_shape_points)")));
    }
    in.xyz = p.xyz();
    const std::string where = absl::StrCat("reports[", i, "].observed");
    if (!p.has_observed()) {
      return ToGrpcStatus(absl::InvalidArgumentError(absl::StrCat(where, ": required")));
    }
    auto t = server::FromProto(p.observed(), where);
    if (!t.ok()) return ToGrpcStatus(t.status());
    in.observed = *t;
    in.sensor_pose = server::FromProto(p.sensor_pose());
    in.scan_map_id = p.scan_map_id();
    if (p.has_mesh()) {
      if (auto s = CheckShapeSize(p.mesh(), shape_limits_, absl::StrCat("reports[", i, "].mesh"));
          !s.ok()) {
        return ToGrpcStatus(s);
      }
      auto shape = server::FromProto(p.mesh(), absl::StrCat("reports[", i, "].mesh"));
      if (!shape.ok()) return ToGrpcStatus(shape.status());
      in.mesh = *std::move(shape);
    }
    reports.push_back(std::move(in));
  }
  auto outcomes = ingest_->ReportOpis(std::move(reports));
  if (!outcomes.ok()) return ToGrpcStatus(outcomes.status());
  for (const auto& o : *outcomes) {
    v1::OpiOutcome* p = out->add_outcomes();
    p->set_seq(o.result.seq);
    p->set_entity_id(o.result.entity_id);
    p->set_concept_name(o.concept_name);
    p->set_merged(o.result.merged);
    p->set_observations(o.result.observations);
    for (const auto& [entity, relation] : o.relations) {
      v1::OpiRelation* rel = p->add_relations();
      rel->set_entity_id(entity);
      rel->set_relation(relation);
    }
    for (const ontology::Event& e : o.events) server::ToProto(e, p->add_events());
    *p->mutable_record_time() = server::ToProto(o.result.record_time);
  }
  return grpc::Status::OK;
}

grpc::Status IngestService::ListObservations(grpc::ServerContext*,
                                             const v1::ListObservationsRequest* r,
                                             v1::ListObservationsResponse* out) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  if (auto s = ontology::ValidateId(r->entity_id()); !s.ok()) {
    return ToGrpcStatus(ontology::WithField("entity_id", s));
  }
  auto observations = store_->ListObservations(r->entity_id());
  if (!observations.ok()) return ToGrpcStatus(observations.status());
  for (const ontology::Observation& o : *observations) {
    v1::Observation* p = out->add_observations();
    p->set_session_id(o.session_id);
    p->set_seq(o.seq);
    p->set_label(o.label);
    p->set_confidence(o.confidence);
    *p->mutable_observed() = server::ToProto(o.observed);
    server::ToProto(o.sensor_pose, p->mutable_sensor_pose());
    p->set_point_count(o.points);
    p->set_scan_map_id(o.scan_map_id);
    *p->mutable_record_time() = server::ToProto(o.record_time);
  }
  return grpc::Status::OK;
}

grpc::Status IngestService::SegmentMap(grpc::ServerContext*, const v1::SegmentMapRequest* r,
                                       v1::SegmentMapResponse* out) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  ingest::SegmentOptions options;
  if (r->max_distance() != 0) options.planes.max_distance = r->max_distance();
  if (r->max_angle() != 0) options.planes.max_angle = r->max_angle();
  if (r->min_region_points() != 0) options.planes.min_region_points = r->min_region_points();
  if (r->neighbours() != 0) options.planes.neighbours = r->neighbours();
  auto result = ingest_->SegmentMap(r->map_id(), options, r->commit());
  if (!result.ok()) return ToGrpcStatus(result.status());
  auto vec = [](const Eigen::Vector3d& v, v1::Vector3* o) {
    o->set_x(v.x());
    o->set_y(v.y());
    o->set_z(v.z());
  };
  const auto& segments = result->segmentation.segments;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    v1::MapSegment* s = out->add_segments();
    s->set_concept_name(segments[i].concept_name);
    if (i < result->entity_ids.size()) s->set_entity_id(result->entity_ids[i]);
    s->set_point_count(segments[i].point_count);
    vec(segments[i].normal, s->mutable_normal());
    vec(segments[i].centroid, s->mutable_centroid());
    for (const auto& v : segments[i].mesh.vertices) vec(v, s->add_hull());
  }
  const auto& relations = result->segmentation.relations;
  for (std::size_t i = 0; i < relations.size(); ++i) {
    v1::SegmentRelation* x = out->add_relations();
    x->set_subject(relations[i].a);
    x->set_relation(relations[i].relation);
    x->set_object(relations[i].b);
    if (i < result->assertion_ids.size()) x->set_assertion_id(result->assertion_ids[i]);
  }
  out->set_planes(result->segmentation.planes);
  return grpc::Status::OK;
}

}  // namespace qstrr::server
