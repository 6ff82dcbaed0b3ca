// qstrr coverage: the CCTV evaluation (EventService.GetCoverage) as a Gantt chart in the
// terminal, one row per range space and one for the blind spots, and optionally as SVG.

#include "absl/strings/str_cat.h"
#include "clients/cli/command.h"
#include "clients/cli/coverage_chart.h"
#include "clients/cli/output.h"
#include "clients/cli/values.h"
#include "qstrr/v1/event.grpc.pb.h"

namespace qstrr::cli {
namespace {

using qstrr::v1::EventService;

int RunCoverage(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  qstrr::v1::GetCoverageRequest req;
  req.set_subject_id(r.Positional(0));
  if (auto t = r.Time("--from")) *req.mutable_window()->mutable_begin() = *t;
  if (auto t = r.Time("--to")) *req.mutable_window()->mutable_end() = *t;
  if (auto t = r.Time("--as-of")) *req.mutable_read()->mutable_as_of() = *t;
  for (const std::string& id : r.List("--range-spaces")) req.add_range_space_ids(id);
  req.set_area_id(r.String("--area"));
  req.set_occlusion(r.Has("--occlusion"));
  if (r.Has("--level")) {
    const std::string level = r.String("--level");
    if (level == "detection") {
      req.set_level(qstrr::v1::DORI_DETECTION);
    } else if (level == "observation") {
      req.set_level(qstrr::v1::DORI_OBSERVATION);
    } else if (level == "recognition") {
      req.set_level(qstrr::v1::DORI_RECOGNITION);
    } else if (level == "identification") {
      req.set_level(qstrr::v1::DORI_IDENTIFICATION);
    } else {
      r.Fail(absl::StrCat("--level: '", level,
                          "' is not a DORI level (detection, observation, recognition, "
                          "identification)"));
    }
  }
  const std::string svg_path = r.String("--svg");
  const int width = static_cast<int>(r.Int("--width", 10, 1000).value_or(60));
  if (!r.ok()) return ctx.UsageError(r.status());
  qstrr::v1::GetCoverageResponse resp;
  auto stub = EventService::NewStub(ctx.channel());
  if (auto s = Call(ctx, *stub, &EventService::Stub::GetCoverage, req, &resp); !s.ok()) {
    return ctx.RpcError(s);
  }
  return PrintCoverage(ctx, req, resp, svg_path, width);
}

}  // namespace

std::vector<CommandSpec> CoverageCommands() {
  // clang-format off
  return {
      {"coverage", "", "SUBJECT", 1, 1,
       {{"--from", "T", "the window's begin", true},
        {"--to", "T", "the window's end (exclusive)", true},
        {"--range-spaces", "A,B,...", "the range spaces (default: every RangeSpace entity)"},
        {"--area", "ID", "the area the cameras watch (the garage, a storey): blind only while "
                         "SUBJECT is in it (default: the whole window)"},
        {"--occlusion", "", "each camera sees only what its optical centre reaches past the "
                            "opaque entities (walls, pillars, doors): not through a wall"},
        {"--level", "L", "a DORI level: detection (25 px/m), observation (62), recognition "
                         "(125), identification (250): each camera's zone at that level "
                         "(default: the whole range spaces)"},
        {"--svg", "FILE", "also write the chart as SVG to FILE"},
        {"--width", "N", "columns of the terminal chart (default 60)"},
        AsOfFlag()},
       "when is SUBJECT seen by the cameras' range spaces, and when by none (a Gantt chart)",
       "Prints one row per range space and one for the blind spots, a column marked where the "
       "subject's interior overlaps the range space, with the total time, then every span in "
       "seconds from --from.\n"
       "  qstrr coverage car-1 --from 2026-12-12T02:00:00Z --to 2026-12-12T02:01:00Z --svg cov.svg",
       RunCoverage},
  };
  // clang-format on
}

}  // namespace qstrr::cli
