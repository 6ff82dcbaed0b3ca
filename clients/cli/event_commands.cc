// qstrr event list|watch|relation: what the monitor derived as things moved (EventService).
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
  std::vector<std::string> header = {"SEQ", "TIME", "EVENT", "SUBJECT", "OBJECT", "BUILDING"};
  if (audit) header.push_back("SUPERSEDES");
  Table table(header);
  for (const qstrr::v1::Event& e : all.events()) {
    std::vector<std::string> row = {absl::StrCat(e.seq()),
                                    TimeOrDash(e.has_valid_time(), e.valid_time()),
                                    e.type(),
                                    e.subject_id(),
                                    e.object_id(),
                                    e.building_id().empty() ? "-" : e.building_id()};
    if (audit) row.push_back(e.supersedes_seq() == 0 ? "-" : absl::StrCat(e.supersedes_seq()));
    table.Add(row);
  }
  table.Print(std::cout);
  return kExitOk;
}

// The stored events after --after-seq, then the new ones as they are stored, one line each
// (--json: one JSON object a line) flushed as it comes, until --count events were printed, the
// --timeout passes, or the user stops it.
int RunWatch(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  qstrr::v1::WatchEventsRequest req;
  req.set_event_type(r.String("--type"));
  req.set_entity_id(r.String("--entity"));
  req.set_building_id(r.String("--building"));
  req.set_after_seq(r.Int("--after-seq", 0, INT64_MAX).value_or(0));
  const std::optional<int64_t> count = r.Int("--count", 1, INT64_MAX);
  if (!r.ok()) return ctx.UsageError(r.status());
  auto stub = Stub(ctx);
  grpc::ClientContext call;
  ctx.SetStreamDeadline(&call);
  auto stream = stub->WatchEvents(&call, req);
  if (!ctx.json()) {
    std::cout << "SEQ\tTIME\tEVENT\tSUBJECT\tOBJECT\tBUILDING\tSUPERSEDES" << std::endl;
  }
  int64_t printed = 0;
  qstrr::v1::WatchEventsResponse resp;
  while ((!count || printed < *count) && stream->Read(&resp)) {
    for (const qstrr::v1::Event& e : resp.events()) {
      if (ctx.json()) {
        PrintJson(e, std::cout);
      } else {
        std::cout << e.seq() << "\t" << TimeOrDash(e.has_valid_time(), e.valid_time()) << "\t"
                  << e.type() << "\t" << e.subject_id() << "\t" << e.object_id() << "\t"
                  << (e.building_id().empty() ? "-" : e.building_id()) << "\t"
                  << (e.supersedes_seq() == 0 ? "-" : absl::StrCat(e.supersedes_seq())) << "\n";
      }
      if (count && ++printed == *count) break;
    }
    std::cout.flush();
  }
  if (count && printed == *count) {
    call.TryCancel();  // done: the stream's end is ours
    return kExitOk;
  }
  grpc::Status s = stream->Finish();
  // The deadline of --timeout ends a watch as asked.
  if (s.error_code() == grpc::StatusCode::DEADLINE_EXCEEDED) return kExitOk;
  if (!s.ok()) return ctx.RpcError(s);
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
      {"event", "watch", "", 0, 0,
       {{"--type", "E", "only events of type E (onEnter, onLeave, ...)"},
        {"--entity", "ID", "only events whose subject or object is ID"},
        {"--building", "ID", "only the events that happened in building ID"},
        {"--after-seq", "N", "the stored events after sequence number N first (default 0: all "
                             "of them); to resume, the SEQ of the last event printed"},
        {"--count", "N", "stop after N events"}},
       "print the stored events, then the new ones as the monitor derives them",
       "One line an event, tab-separated, as it comes: SEQ, TIME, EVENT, SUBJECT, OBJECT, "
       "BUILDING (the building it happened in, - the default one) and SUPERSEDES (the event a "
       "correction's supersession record supersedes, else -); --json prints one "
       "qstrr.v1.Event a line. Runs until --count events were printed, the --timeout passes "
       "(exit 0), or it is stopped (Ctrl-C).",
       RunWatch},
      {"event", "relation", "SUBJECT OBJECT", 2, 2,
       {{"--at", "T", "the valid time (default: now)"}, AsOfFlag()},
       "the RCC-8 relation of SUBJECT to OBJECT at a time, as the monitor derived it, and since when",
       "", RunRelation},
  };
  // clang-format on
}

}  // namespace qstrr::cli
