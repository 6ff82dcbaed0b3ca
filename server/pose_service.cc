#include "server/pose_service.h"

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "server/convert.h"
#include "server/request_limits.h"
#include "server/status.h"

namespace qstrr::server {

namespace {

// The read options, the window [begin, end), the page size and the page token of a listing of
// timed values (ListPoses, ListJointValues) into its query; tokens of `kind` hold the next
// valid time.
template <typename Request, typename Query>
absl::Status ReadWindowPage(const PageTokens& tokens, const Request& r, absl::string_view kind,
                            Query* query) {
  auto read = FromProto(r.read(), r.has_read());
  if (!read.ok()) return read.status();
  query->read = *read;
  auto window = FromProto(r.window(), r.has_window(), /*begin_required=*/false, "window");
  if (!window.ok()) return window.status();
  query->begin = window->begin;
  query->end = window->EndOrMax();
  auto limit = PageSize(r.page_size(), 1000, 100000);
  if (!limit.ok()) return limit.status();
  query->limit = *limit;
  if (!r.page_token().empty()) {
    auto position = tokens.Decode(kind, r.page_token());
    int64_t begin = 0;
    if (position.ok() && !absl::SimpleAtoi(*position, &begin)) {
      position = absl::InvalidArgumentError("page_token: malformed");
    }
    if (!position.ok()) return position.status();
    query->begin = std::max(query->begin, begin);
  }
  return absl::OkStatus();
}

}  // namespace

grpc::Status PoseService::AppendPoses(grpc::ServerContext*, const v1::AppendPosesRequest* r,
                                      v1::AppendPosesResponse* out) {
  auto batch = ToPoseBatch(*r);
  if (!batch.ok()) return ToGrpcStatus(batch.status());
  auto record_time = kb_->AppendPoses(*std::move(batch));
  if (!record_time.ok()) return ToGrpcStatus(record_time.status());
  out->set_batch_id(r->batch_id());
  out->set_accepted(r->samples_size());
  *out->mutable_record_time() = ToProto(*record_time);
  return grpc::Status::OK;
}

grpc::ServerBidiReactor<v1::AppendPosesRequest, v1::AppendPosesResponse>*
PoseService::StreamPoses(grpc::CallbackServerContext* context) {
  return NewPoseStream(context, kb_, stream_options_);
}

grpc::Status PoseService::GetPose(grpc::ServerContext*, const v1::GetPoseRequest* r,
                                  v1::GetPoseResponse* out) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  auto read = FromProto(r->read(), r->has_read());
  if (!read.ok()) return ToGrpcStatus(read.status());
  if (!r->has_time()) return ToGrpcStatus(absl::InvalidArgumentError("time is required"));
  auto t = FromProto(r->time(), "time");
  if (!t.ok()) return ToGrpcStatus(t.status());
  auto pose = kb_->GetPose(r->entity_id(), *t, *read);
  if (!pose.ok()) return ToGrpcStatus(pose.status());
  ToProto(pose->sample, out->mutable_sample());
  out->set_interpolated(pose->interpolated);
  return grpc::Status::OK;
}

grpc::Status PoseService::ListPoses(grpc::ServerContext*, const v1::ListPosesRequest* r,
                                    v1::ListPosesResponse* out) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  ontology::PoseQuery query;
  query.entity_id = r->entity_id();
  if (auto st = ReadWindowPage(*tokens_, *r, "poses", &query); !st.ok()) return ToGrpcStatus(st);
  auto page = kb_->ListPoses(query);
  if (!page.ok()) return ToGrpcStatus(page.status());
  for (const auto& s : page->samples) ToProto(s, out->add_samples());
  if (page->next_begin) {
    out->set_next_page_token(tokens_->Encode("poses", absl::StrCat(*page->next_begin)));
  }
  return grpc::Status::OK;
}

grpc::Status PoseService::AppendPath(grpc::ServerContext*, const v1::AppendPathRequest* r,
                                     v1::AppendPosesResponse* out) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  if (!r->has_start()) return ToGrpcStatus(absl::InvalidArgumentError("start: required"));
  auto start = FromProto(r->start(), "start");
  if (!start.ok()) return ToGrpcStatus(start.status());
  if (r->waypoints_size() > kMaxSamplesPerBatch) {
    return ToGrpcStatus(absl::ResourceExhaustedError(absl::StrCat(
        "path has ", r->waypoints_size(), " waypoints; at most ", kMaxSamplesPerBatch)));
  }
  std::vector<ontology::Pose> waypoints;
  for (const v1::Pose& p : r->waypoints()) waypoints.push_back(FromProto(p));
  auto record_time = kb_->AppendPath(r->entity_id(), r->frame_id(), *start, std::move(waypoints),
                                     r->speed(), r->correction());
  if (!record_time.ok()) return ToGrpcStatus(record_time.status());
  out->set_accepted(r->waypoints_size());
  *out->mutable_record_time() = ToProto(*record_time);
  return grpc::Status::OK;
}

grpc::Status PoseService::AppendJointValues(grpc::ServerContext*,
                                            const v1::AppendJointValuesRequest* r,
                                            v1::AppendJointValuesResponse* out) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  if (r->values_size() > kMaxSamplesPerBatch) {
    return ToGrpcStatus(absl::ResourceExhaustedError(
        absl::StrCat("batch has ", r->values_size(), " values; at most ", kMaxSamplesPerBatch)));
  }
  ontology::JointBatch batch;
  for (int i = 0; i < r->values_size(); ++i) {
    auto v = FromProto(r->values(i), absl::StrCat("values[", i, "]"));
    if (!v.ok()) return ToGrpcStatus(v.status());
    batch.values.push_back(*std::move(v));
  }
  auto record_time = kb_->AppendJointValues(std::move(batch));
  if (!record_time.ok()) return ToGrpcStatus(record_time.status());
  out->set_batch_id(r->batch_id());
  out->set_accepted(r->values_size());
  *out->mutable_record_time() = ToProto(*record_time);
  return grpc::Status::OK;
}

grpc::Status PoseService::ListJointValues(grpc::ServerContext*,
                                          const v1::ListJointValuesRequest* r,
                                          v1::ListJointValuesResponse* out) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  ontology::JointQuery query;
  query.entity_id = r->entity_id();
  if (auto st = ReadWindowPage(*tokens_, *r, "joints", &query); !st.ok()) return ToGrpcStatus(st);
  auto page = kb_->ListJointValues(query);
  if (!page.ok()) return ToGrpcStatus(page.status());
  for (const auto& v : page->values) ToProto(v, out->add_values());
  if (page->next_begin) {
    out->set_next_page_token(tokens_->Encode("joints", absl::StrCat(*page->next_begin)));
  }
  return grpc::Status::OK;
}

}  // namespace qstrr::server
