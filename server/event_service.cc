#include "server/event_service.h"

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "ontology/limits.h"
#include "ontology/validate.h"
#include "reasoner/cctv/floor_coverage.h"
#include "server/convert.h"
#include "server/request_limits.h"
#include "server/status.h"
#include "server/watch_stream.h"

namespace qstrr::server {

namespace {

absl::StatusOr<std::optional<reasoner::cctv::DoriLevel>> LevelFromProto(v1::DoriLevel level) {
  switch (level) {
    case v1::DORI_DETECTION:
      return reasoner::cctv::DoriLevel::kDetection;
    case v1::DORI_OBSERVATION:
      return reasoner::cctv::DoriLevel::kObservation;
    case v1::DORI_RECOGNITION:
      return reasoner::cctv::DoriLevel::kRecognition;
    case v1::DORI_IDENTIFICATION:
      return reasoner::cctv::DoriLevel::kIdentification;
    case v1::DORI_LEVEL_UNSPECIFIED:
      return std::nullopt;
    default:
      return absl::InvalidArgumentError(
          absl::StrCat("level: unknown DORI level ", static_cast<int>(level)));
  }
}

void ToProto(const geometry::Ring2& ring, v1::Ring* out) {
  for (const auto& p : ring) {
    out->add_xy(p.x());
    out->add_xy(p.y());
  }
}

void ToProto(const geometry::Region2& region,
             google::protobuf::RepeatedPtrField<v1::Polygon>* out) {
  for (const geometry::Polygon2& p : region) {
    v1::Polygon* polygon = out->Add();
    ToProto(p.outer, polygon->mutable_outer());
    for (const auto& h : p.holes) ToProto(h, polygon->add_holes());
  }
}

}  // namespace

grpc::Status EventService::ListEvents(grpc::ServerContext*, const v1::ListEventsRequest* r,
                                      v1::ListEventsResponse* out) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  ontology::EventQuery query;
  auto window = FromProto(r->window(), r->has_window(), /*begin_required=*/false, "window");
  if (!window.ok()) return ToGrpcStatus(window.status());
  query.window = *window;
  if (!r->event_type().empty()) query.types.push_back(r->event_type());
  query.entity_id = r->entity_id();
  query.include_superseded = r->include_superseded();
  auto read = FromProto(r->read(), r->has_read());
  if (!read.ok()) return ToGrpcStatus(read.status());
  query.read = *read;
  auto limit = PageSize(r->page_size(), 100, 1000);
  if (!limit.ok()) return ToGrpcStatus(limit.status());
  query.limit = *limit;
  if (!r->page_token().empty()) {
    auto after = tokens_->Decode("events", r->page_token());
    if (!after.ok()) return ToGrpcStatus(after.status());
    std::vector<std::string> parts = absl::StrSplit(*after, ':');
    int64_t t = 0, seq = 0;
    if (parts.size() != 2 || !absl::SimpleAtoi(parts[0], &t) || !absl::SimpleAtoi(parts[1], &seq)) {
      return ToGrpcStatus(absl::InvalidArgumentError("page_token: not a token of ListEvents"));
    }
    query.after = std::make_pair(t, seq);
  }
  auto page = kb_->ListEvents(std::move(query), r->concept_name(), r->building_id());
  if (!page.ok()) return ToGrpcStatus(page.status());
  for (const ontology::Event& e : page->events) ToProto(e, out->add_events());
  if (page->next) {
    out->set_next_page_token(
        tokens_->Encode("events", absl::StrCat(page->next->first, ":", page->next->second)));
  }
  return grpc::Status::OK;
}

grpc::Status EventService::GetRelationAt(grpc::ServerContext*, const v1::GetRelationAtRequest* r,
                                         v1::GetRelationAtResponse* out) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  ontology::TimeNs t = ontology::Now();
  if (r->has_valid_time()) {
    auto v = FromProto(r->valid_time(), "valid_time");
    if (!v.ok()) return ToGrpcStatus(v.status());
    t = *v;
  }
  auto read = FromProto(r->read(), r->has_read());
  if (!read.ok()) return ToGrpcStatus(read.status());
  auto at = kb_->GetRelationAt(r->subject_id(), r->object_id(), t, *read);
  if (!at.ok()) return ToGrpcStatus(at.status());
  out->set_relation(std::string(geometry::Rcc8Name(at->relation)));
  if (at->since) *out->mutable_since() = ToProto(*at->since);
  return grpc::Status::OK;
}

grpc::ServerWriteReactor<v1::WatchEventsResponse>* EventService::WatchEvents(
    grpc::CallbackServerContext* context, const v1::WatchEventsRequest* request) {
  return NewWatchStream(context, *request, kb_, watch_work_);
}

grpc::Status EventService::GetCoverage(grpc::ServerContext*, const v1::GetCoverageRequest* r,
                                       v1::GetCoverageResponse* out) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  if (auto s = ontology::ValidateId(r->subject_id()); !s.ok()) {
    return ToGrpcStatus(absl::Status(s.code(), absl::StrCat("subject_id: ", s.message())));
  }
  std::vector<std::string> ids;
  for (int i = 0; i < r->range_space_ids_size(); ++i) {
    if (auto s = ontology::ValidateId(r->range_space_ids(i)); !s.ok()) {
      return ToGrpcStatus(
          absl::Status(s.code(), absl::StrCat("range_space_ids[", i, "]: ", s.message())));
    }
    ids.push_back(r->range_space_ids(i));
  }
  if (!r->has_window() || !r->window().has_end()) {
    return ToGrpcStatus(absl::InvalidArgumentError("window: begin and end are required"));
  }
  auto window = FromProto(r->window(), true, /*begin_required=*/true, "window");
  if (!window.ok()) return ToGrpcStatus(window.status());
  auto read = FromProto(r->read(), r->has_read());
  if (!read.ok()) return ToGrpcStatus(read.status());
  if (!r->area_id().empty()) {
    if (auto s = ontology::ValidateId(r->area_id()); !s.ok()) {
      return ToGrpcStatus(ontology::WithField("area_id", s));
    }
  }
  auto level = LevelFromProto(r->level());
  if (!level.ok()) return ToGrpcStatus(level.status());
  auto report = coverage_.Evaluate(r->subject_id(), ids, window->begin, *window->end, *read,
                                   r->area_id(), *level, r->occlusion());
  if (!report.ok()) return ToGrpcStatus(report.status());
  for (const auto& span : report->in_area) server::ToProto(span, out->add_in_area());
  for (const auto& [id, spans] : report->visible) {
    v1::RangeSpaceCoverage* c = out->add_range_spaces();
    c->set_range_space_id(id);
    for (const auto& span : spans) server::ToProto(span, c->add_visible());
  }
  for (const auto& span : report->blind) server::ToProto(span, out->add_blind());
  return grpc::Status::OK;
}

grpc::Status EventService::GetFloorCoverage(grpc::ServerContext*,
                                            const v1::GetFloorCoverageRequest* r,
                                            v1::GetFloorCoverageResponse* out) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  reasoner::cctv::FloorCoverageQuery q;
  if (auto s = ontology::ValidateId(r->region_id()); !s.ok()) {
    return ToGrpcStatus(ontology::WithField("region_id", s));
  }
  q.region = r->region_id();
  if (r->has_height()) q.height = r->height();
  for (int i = 0; i < r->range_space_ids_size(); ++i) {
    if (auto s = ontology::ValidateId(r->range_space_ids(i)); !s.ok()) {
      return ToGrpcStatus(ontology::WithField(absl::StrCat("range_space_ids[", i, "]"), s));
    }
    q.range_spaces.push_back(r->range_space_ids(i));
  }
  auto level = LevelFromProto(r->level());
  if (!level.ok()) return ToGrpcStatus(level.status());
  q.level = *level;
  q.valid_time = ontology::Now();
  if (r->has_valid_time()) {
    auto v = FromProto(r->valid_time(), "valid_time");
    if (!v.ok()) return ToGrpcStatus(v.status());
    q.valid_time = *v;
  }
  auto read = FromProto(r->read(), r->has_read());
  if (!read.ok()) return ToGrpcStatus(read.status());
  q.read = *read;
  q.occlusion = !r->ignore_occlusion();
  auto cov = reasoner::cctv::ComputeFloorCoverage(kb_, q);
  if (!cov.ok()) return ToGrpcStatus(cov.status());
  out->set_z(cov->z);
  ToProto(cov->floor, out->mutable_floor());
  out->set_floor_area(cov->floor_area);
  ToProto(cov->seen, out->mutable_seen());
  out->set_seen_area(cov->seen_area);
  ToProto(cov->blind, out->mutable_blind());
  out->set_blind_area(cov->blind_area);
  ToProto(cov->redundant, out->mutable_redundant());
  out->set_redundant_area(cov->redundant_area);
  for (const auto& c : cov->cameras) {
    v1::CameraFloorCoverage* m = out->add_cameras();
    m->set_range_space_id(c.id);
    m->mutable_center()->set_x(c.center.x());
    m->mutable_center()->set_y(c.center.y());
    m->mutable_center()->set_z(c.center.z());
    ToProto(c.seen, m->mutable_seen());
    m->set_seen_area(c.area);
  }
  for (const auto& p : cov->parts) {
    v1::FloorPart* m = out->add_parts();
    for (const auto& id : p.cameras) m->add_range_space_ids(id);
    m->set_area(p.area);
    ToProto(p.region, m->mutable_region());
  }
  for (const auto& room : cov->rooms) {
    v1::RoomFloorCoverage* m = out->add_rooms();
    m->set_entity_id(room.id);
    m->set_label(room.label);
    m->set_area(room.area);
    m->set_seen_area(room.seen_area);
    m->set_redundant_area(room.redundant_area);
  }
  for (const auto& o : cov->obstacles) {
    v1::FloorObstacle* m = out->add_obstacles();
    m->set_entity_id(o.id);
    ToProto(o.section, m->mutable_section());
  }
  return grpc::Status::OK;
}

grpc::Status EventService::GetRelationHistory(grpc::ServerContext*,
                                              const v1::GetRelationHistoryRequest* r,
                                              v1::GetRelationHistoryResponse* out) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  auto window = FromProto(r->window(), r->has_window(), /*begin_required=*/false, "window");
  if (!window.ok()) return ToGrpcStatus(window.status());
  auto read = FromProto(r->read(), r->has_read());
  if (!read.ok()) return ToGrpcStatus(read.status());
  auto spans = kb_->RelationHistory(r->subject_id(), r->object_id(), *window, *read);
  if (!spans.ok()) return ToGrpcStatus(spans.status());
  for (const auto& span : *spans) {
    v1::RelationSpan* p = out->add_spans();
    p->set_relation(std::string(geometry::Rcc8Name(span.relation)));
    server::ToProto(span.valid, p->mutable_valid());
  }
  return grpc::Status::OK;
}

grpc::Status EventService::ListRelated(grpc::ServerContext*, const v1::ListRelatedRequest* r,
                                       v1::ListRelatedResponse* out) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  using Allen = reasoner::KnowledgeBase::Allen;
  static const std::pair<const char*, Allen> kNames[] = {{"intersects", Allen::kIntersects},
                                                         {"before", Allen::kBefore},
                                                         {"meets", Allen::kMeets},
                                                         {"overlaps", Allen::kOverlaps},
                                                         {"starts", Allen::kStarts},
                                                         {"during", Allen::kDuring},
                                                         {"finishes", Allen::kFinishes},
                                                         {"equals", Allen::kEquals},
                                                         {"finished_by", Allen::kFinishedBy},
                                                         {"contains", Allen::kContains},
                                                         {"started_by", Allen::kStartedBy},
                                                         {"overlapped_by", Allen::kOverlappedBy},
                                                         {"met_by", Allen::kMetBy},
                                                         {"after", Allen::kAfter}};
  Allen allen = Allen::kIntersects;
  if (!r->allen().empty()) {
    auto it = std::find_if(std::begin(kNames), std::end(kNames),
                           [&](const auto& n) { return r->allen() == n.first; });
    if (it == std::end(kNames)) {
      return ToGrpcStatus(absl::InvalidArgumentError(
          absl::StrCat("allen: unknown relation ", ontology::Quote(r->allen()),
                       " (intersects, before, meets, overlaps, starts, during, finishes, equals, "
                       "finished_by, contains, started_by, overlapped_by, met_by, after)")));
    }
    allen = it->second;
  }
  if (r->relation().empty()) {
    return ToGrpcStatus(absl::InvalidArgumentError("relation: required (P, O, NTPP, ...)"));
  }
  auto window = FromProto(r->window(), r->has_window(), /*begin_required=*/false, "window");
  if (!window.ok()) return ToGrpcStatus(window.status());
  auto read = FromProto(r->read(), r->has_read());
  if (!read.ok()) return ToGrpcStatus(read.status());
  auto spans = kb_->ListRelatedOverTime(r->entity_id(), r->relation(), r->concept_name(), *window,
                                        allen, *read);
  if (!spans.ok()) return ToGrpcStatus(spans.status());
  for (const auto& span : *spans) {
    v1::RelatedSpan* p = out->add_spans();
    p->set_entity_id(span.entity_id);
    for (geometry::Rcc8 rel : span.relations)
      p->add_relations(std::string(geometry::Rcc8Name(rel)));
    server::ToProto(span.valid, p->mutable_valid());
  }
  return grpc::Status::OK;
}

}  // namespace qstrr::server
