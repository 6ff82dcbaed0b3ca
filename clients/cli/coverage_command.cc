// qstrr coverage: the CCTV evaluation (EventService.GetCoverage) as a Gantt chart in the
// terminal, one row per range space and one for the blind spots, and optionally as SVG.

#include <iostream>
#include <optional>

#include "absl/strings/str_cat.h"
#include "clients/cli/command.h"
#include "clients/cli/atomic_file.h"
#include "clients/cli/coverage_chart.h"
#include "clients/cli/floor_plan.h"
#include "clients/cli/output.h"
#include "clients/cli/values.h"
#include "qstrr/v1/event.grpc.pb.h"

namespace qstrr::cli {
namespace {

using qstrr::v1::EventService;

// --level as the API's DoriLevel; nullopt when absent (or wrong: the reader fails then).
std::optional<qstrr::v1::DoriLevel> Level(ArgReader& r) {
  if (!r.Has("--level")) return std::nullopt;
  auto level = ParseDoriLevel(r.String("--level"));
  if (level.ok()) return *level;
  r.Fail(absl::StrCat("--level: ", level.status().message()));
  return std::nullopt;
}

FlagSpec LevelFlag(const char* what) {
  return {"--level", "L",
          absl::StrCat("a DORI level: detection (25 px/m), observation (62), recognition (125), "
                       "identification (250): each camera's zone at that level (default: ",
                       what, ")")};
}

int RunFloorCoverage(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  qstrr::v1::GetFloorCoverageRequest req;
  const std::string storey = r.String("--storey"), region = r.String("--region");
  if (storey.empty() == region.empty()) {
    r.Fail("give the floor as --storey ID or as --region ID (one of them)");
  }
  req.set_region_id(storey.empty() ? region : storey);
  if (auto h = r.Double("--height")) req.set_height(*h);
  if (auto level = Level(r)) req.set_level(*level);
  for (const std::string& id : r.List("--range-spaces")) req.add_range_space_ids(id);
  req.set_ignore_occlusion(r.Has("--no-occlusion"));
  if (auto t = r.Time("--at")) *req.mutable_valid_time() = *t;
  if (auto t = r.Time("--as-of")) *req.mutable_read()->mutable_as_of() = *t;
  const std::string svg_path = r.String("--svg");
  if (!r.ok()) return ctx.UsageError(r.status());
  std::optional<AtomicFile> svg;
  if (!svg_path.empty()) {
    auto file = AtomicFile::Create(svg_path);
    if (!file.ok()) {
      return ctx.UsageError(
          absl::InvalidArgumentError(absl::StrCat("--svg: ", file.status().message())));
    }
    svg.emplace(*std::move(file));
  }
  qstrr::v1::GetFloorCoverageResponse resp;
  auto stub = EventService::NewStub(ctx.channel());
  if (auto s = Call(ctx, *stub, &EventService::Stub::GetFloorCoverage, req, &resp); !s.ok()) {
    return ctx.RpcError(s);
  }
  if (svg) {
    if (auto s = svg->Commit(FloorPlanSvg(req, resp)); !s.ok()) {
      std::cerr << "qstrr: " << s.message() << "\n";
      return kExitRpcError;
    }
  }
  if (ctx.json()) {
    PrintJson(resp, std::cout);
  } else {
    PrintFloorCoverage(req, resp, std::cout);
  }
  return kExitOk;
}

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
  if (auto level = Level(r)) req.set_level(*level);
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
        LevelFlag("the whole range spaces"),
        {"--svg", "FILE", "also write the chart as SVG to FILE"},
        {"--width", "N", "columns of the terminal chart (default 60)"},
        AsOfFlag()},
       "when is SUBJECT seen by the cameras' range spaces, and when by none (a Gantt chart)",
       "Prints one row per range space and one for the blind spots, a column marked where the "
       "subject's interior overlaps the range space, with the total time, then every span in "
       "seconds from --from.\n"
       "  qstrr coverage car-1 --from 2026-12-12T02:00:00Z --to 2026-12-12T02:01:00Z --svg "
       "cov.svg\n"
       "Which parts of a floor the cameras see: qstrr coverage area --help.",
       RunCoverage},
      {"coverage", "area", "", 0, 0,
       {{"--storey", "ID", "the storey whose floor is watched (the floors of its rooms)"},
        {"--region", "ID", "or a room, or any entity with a shape"},
        {"--height", "M", "metres above the floor (default 1.0: a person's torso)"},
        LevelFlag("the whole frusta"),
        {"--range-spaces", "A,B,...",
         "the cameras' range spaces (default: every RangeSpace frustum of the building)"},
        {"--no-occlusion", "", "the cameras' whole frusta, as though nothing were opaque"},
        {"--at", "T", "the valid time (default: now)"},
        {"--svg", "FILE", "also write the floor plan as SVG to FILE"},
        AsOfFlag()},
       "which parts of a floor the cameras see at a height, and which none sees",
       "Slices each camera's view (past the walls, pillars, doors: the opaque entities) at the "
       "height above the floor and prints the floor's area, the seen, blind and redundant "
       "(seen by two or more) areas, what each camera sees, each room's share and the floor "
       "each set of cameras shares. With --svg, the plan: the floor, each camera's view, the "
       "blind areas in red, the obstacles in black.\n"
       "  qstrr coverage area --storey fzk-haus:0yBEy76WYo3DwzauJBQBOE --height 1.0 "
       "--level recognition --svg plan.svg",
       RunFloorCoverage},
  };
  // clang-format on
}

}  // namespace qstrr::cli
