// Scenario files (docs/scenarios.md): what is in a building, how things move and what to report,
// one statement a line, for `qstrr scenario run`. Parsing only; scenario_command.cc runs them.
#ifndef QSTRR_CLIENTS_CLI_SCENARIO_H_
#define QSTRR_CLIENTS_CLI_SCENARIO_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/time/time.h"
#include "qstrr/v1/entity.pb.h"
#include "qstrr/v1/pose.pb.h"

namespace qstrr::cli {

struct Scenario {
  absl::Time start;
  std::vector<qstrr::v1::Entity> entities;  // ids as written (the runner prefixes them)
  // Pose samples per entity, in time order; times in seconds after `start`.
  struct Sample {
    std::string entity_id;
    double t;
    double x, y, z;
    double yaw;  // radians, about z
  };
  std::vector<Sample> samples;
  struct CoverageQuery {
    std::string subject;
    std::vector<std::string> range_spaces;  // empty: every range space of the scenario
  };
  std::vector<CoverageQuery> coverage;
  double end = 0;  // seconds: the last sample's time
};

// Parses a scenario; INVALID_ARGUMENT naming `source`:line for a bad statement, an unknown
// entity, a sample out of time order, or a missing `start`.
absl::StatusOr<Scenario> ParseScenario(absl::string_view text, absl::string_view source);

}  // namespace qstrr::cli

#endif  // QSTRR_CLIENTS_CLI_SCENARIO_H_
