// qstrr event list|relation: what the monitor derived as things moved (EventService).
#include <iostream>

#include "absl/strings/str_cat.h"
#include "clients/cli/command.h"
#include "clients/cli/output.h"
#include "clients/cli/values.h"
#include "qstrr/v1/event.grpc.pb.h"

namespace qstrr::cli {
namespace {

using qstrr::v1::EventService;

std::unique_ptr<EventService::Stub> Stub(Context& ctx) {
  return EventService::NewStub(ctx.channel());
}

int RunList(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  qstrr::v1::ListEventsRequest req;
  req.set_event_type(r.String("--type"));
  req.set_entity_id(r.String("--entity"));
  req.set_concept_name(r.String("--concept"));
  req.set_building_id(r.String("--building"));
  const bool audit = r.Has("--include-superseded");
  req.set_include_superseded(audit);
  if (auto t = r.Time("--from")) *req.mutable_window()->mutable_begin() = *t;
  if (auto t = r.Time("--to")) *req.mutable_window()->mutable_end() = *t;
  if (auto t = r.Time("--as-of")) *req.mutable_read()->mutable_as_of() = *t;
  std::optional<int64_t> limit = r.Int("--limit", 1, INT64_MAX);
  if (!r.ok()) return ctx.UsageError(r.status());
  auto stub = Stub(ctx);
  qstrr::v1::ListEventsResponse all;
  grpc::Status s = FetchAll(
      limit, 1000, r.String("--page-token"),
      [&](int32_t page_size, const std::string& token, qstrr::v1::ListEventsResponse* page) {
        req.set_page_size(page_size);
        req.set_page_token(token);
        return Call(ctx, *stub, &EventService::Stub::ListEvents, req, page);
      },
      [](qstrr::v1::ListEventsResponse& resp) { return resp.mutable_events(); }, &all);
  if (!s.ok()) return ctx.RpcError(s);
  if (ctx.json()) {
    PrintJson(all, std::cout);
    return kExitOk;
  }
  std::vector<std::string> header = {"SEQ", "TIME", "EVENT", "SUBJECT", "OBJECT"};
  if (audit) header.push_back("SUPERSEDES");
  Table table(header);
  for (const qstrr::v1::Event& e : all.events()) {
    std::vector<std::string> row = {absl::StrCat(e.seq()),
                                    TimeOrDash(e.has_valid_time(), e.valid_time()), e.type(),
                                    e.subject_id(), e.object_id()};
    if (audit) row.push_back(e.supersedes_seq() == 0 ? "-" : absl::StrCat(e.supersedes_seq()));
    table.Add(row);
  }
  table.Print(std::cout);
  return kExitOk;
}

int RunRelation(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  qstrr::v1::GetRelationAtRequest req;
  req.set_subject_id(r.Positional(0));
  req.set_object_id(r.Positional(1));
  if (auto t = r.Time("--at")) *req.mutable_valid_time() = *t;
  if (auto t = r.Time("--as-of")) *req.mutable_read()->mutable_as_of() = *t;
  if (!r.ok()) return ctx.UsageError(r.status());
  qstrr::v1::GetRelationAtResponse resp;
  auto stub = Stub(ctx);
  if (auto s = Call(ctx, *stub, &EventService::Stub::GetRelationAt, req, &resp); !s.ok()) {
    return ctx.RpcError(s);
  }
  if (ctx.json()) {
    PrintJson(resp, std::cout);
  } else {
    std::cout << req.subject_id() << " " << resp.relation() << " " << req.object_id() << " (since "
              << TimeOrDash(resp.has_since(), resp.since()) << ")\n";
  }
  return kExitOk;
}

}  // namespace

std::vector<CommandSpec> EventCommands() {
  // clang-format off
  return {
      {"event", "list", "", 0, 0,
       {{"--from", "T", "only events at or after T"},
        {"--to", "T", "only events before T"},
        {"--type", "E", "only events of type E (onEnter, onLeave, ...)"},
        {"--entity", "ID", "only events whose subject or object is ID"},
        {"--concept", "C", "only events whose subject or object is of concept C (or below)"},
        {"--building", "ID", "only the events of building ID"},
        {"--include-superseded", "", "also the events corrections superseded, and the records "
                                     "that superseded them (SUPERSEDES names the event)"},
        AsOfFlag(),
        LimitFlag(),
        PageTokenFlag()},
       "list the events the monitor derived as things moved, by time", "", RunList},
      {"event", "relation", "SUBJECT OBJECT", 2, 2,
       {{"--at", "T", "the valid time (default: now)"}, AsOfFlag()},
       "the RCC-8 relation of SUBJECT to OBJECT at a time, as the monitor derived it, and since when",
       "", RunRelation},
  };
  // clang-format on
}

}  // namespace qstrr::cli
