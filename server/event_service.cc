#include "server/event_service.h"

#include <string>
#include <utility>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "server/convert.h"
#include "server/status.h"

namespace qstrr::server {

grpc::Status EventService::ListEvents(grpc::ServerContext*, const v1::ListEventsRequest* r,
                                      v1::ListEventsResponse* out) {
  ontology::EventQuery query;
  auto window = FromProto(r->window(), r->has_window(), /*begin_required=*/false, "window");
  if (!window.ok()) return ToGrpcStatus(window.status());
  query.window = *window;
  if (!r->event_type().empty()) query.types.push_back(r->event_type());
  query.entity_id = r->entity_id();
  auto read = FromProto(r->read(), r->has_read());
  if (!read.ok()) return ToGrpcStatus(read.status());
  query.read = *read;
  auto limit = PageSize(r->page_size(), 100, 1000);
  if (!limit.ok()) return ToGrpcStatus(limit.status());
  query.limit = *limit;
  if (!r->page_token().empty()) {
    auto after = DecodePageToken("events", r->page_token());
    if (!after.ok()) return ToGrpcStatus(after.status());
    std::vector<std::string> parts = absl::StrSplit(*after, ':');
    int64_t t = 0, seq = 0;
    if (parts.size() != 2 || !absl::SimpleAtoi(parts[0], &t) || !absl::SimpleAtoi(parts[1], &seq)) {
      return ToGrpcStatus(absl::InvalidArgumentError("page_token: not a token of ListEvents"));
    }
    query.after = std::make_pair(t, seq);
  }
  auto page = kb_->ListEvents(std::move(query));
  if (!page.ok()) return ToGrpcStatus(page.status());
  for (const ontology::Event& e : page->events) {
    v1::Event* p = out->add_events();
    p->set_seq(e.seq);
    p->set_type(e.type);
    p->set_subject_id(e.subject);
    p->set_object_id(e.object);
    *p->mutable_valid_time() = ToProto(e.valid_time);
    *p->mutable_record_time() = ToProto(e.record_time);
  }
  if (page->next) {
    out->set_next_page_token(
        EncodePageToken("events", absl::StrCat(page->next->first, ":", page->next->second)));
  }
  return grpc::Status::OK;
}

grpc::Status EventService::GetRelationAt(grpc::ServerContext*, const v1::GetRelationAtRequest* r,
                                         v1::GetRelationAtResponse* out) {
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

}  // namespace qstrr::server
