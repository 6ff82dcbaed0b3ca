// The coverage chart (coverage_chart.cc), shared by `qstrr coverage` and `qstrr scenario run`.
#ifndef QSTRR_CLIENTS_CLI_COVERAGE_CHART_H_
#define QSTRR_CLIENTS_CLI_COVERAGE_CHART_H_

#include <string>

#include "clients/cli/command.h"
#include "qstrr/v1/event.pb.h"

namespace qstrr::cli {

// Prints the coverage of `req` (`resp`) as a Gantt chart of `width` columns, one row per range
// space and one for the blind spots, then every span in seconds from the window's begin; with
// --json, the response. Writes SVG to `svg_path` unless it is empty. Returns the exit code.
int PrintCoverage(Context& ctx, const qstrr::v1::GetCoverageRequest& req,
                  const qstrr::v1::GetCoverageResponse& resp, const std::string& svg_path,
                  int width);

}  // namespace qstrr::cli

#endif  // QSTRR_CLIENTS_CLI_COVERAGE_CHART_H_
