// Scenario files (docs/scenarios.md): what is in a building, how things move and what to report,
// one statement a line, for `qstrr scenario run`. Parsing only; scenario_command.cc runs them.
#ifndef QSTRR_CLIENTS_CLI_SCENARIO_H_
#define QSTRR_CLIENTS_CLI_SCENARIO_H_

#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/time/time.h"
#include "qstrr/v1/entity.pb.h"
#include "qstrr/v1/pose.pb.h"

namespace qstrr::cli {

// The most pose samples a scenario may expand to (its paths and poses together): they are sent
// as one batch, and the server takes at most 100,000 samples a batch.
inline constexpr std::size_t kMaxScenarioSamples = 100'000;

struct Scenario {
  absl::Time start;
  std::vector<qstrr::v1::Entity> entities;  // ids as written (the runner prefixes them)
  std::vector<std::string> entity_lines;    // where each was declared: "FILE:LINE"
  // Pose samples per entity, in time order; times in seconds after `start`.
  struct Sample {
    std::string entity_id;
    double t;
    double x, y, z;
    double yaw;  // radians, about z
    std::string where;  // "FILE:LINE" of its statement
  };
  std::vector<Sample> samples;
  struct CoverageQuery {
    std::string subject;
    std::vector<std::string> range_spaces;  // empty: every range space of the scenario
    std::string area;                       // `in AREA`: blind only while the subject is in it
    std::string level;                      // `at LEVEL`: a DORI level's zones
    std::string where;                      // "FILE:LINE"
  };
  std::vector<CoverageQuery> coverage;
  // `floor AREA [height H] [at LEVEL]`: the floor coverage of AREA at the scenario's end.
  struct FloorQuery {
    std::string area;
    std::optional<double> height;  // metres above its floor (the server's 1.0 by default)
    std::string level;             // `at LEVEL`: a DORI level's zones
    std::string where;             // "FILE:LINE"
  };
  std::vector<FloorQuery> floors;
  // `attach CHILD PARENT [hinge AXIS PIVOT | slider AXIS]`: the child moves with its parent
  // from `start`, both where they are then; a hinge turns it about AXIS through PIVOT (the
  // child's shape is then kept relative to the pivot, its attachment frame's origin).
  struct Attachment {
    std::string child;
    std::string parent;
    std::string relation;        // origins_locked, free_rotation_around_axis or sliding
    std::vector<double> axis;    // three numbers for a hinge or a slider
    std::vector<double> pivot = {0, 0, 0};  // where the child's frame is at `start`
    std::string where;                      // "FILE:LINE"
  };
  std::vector<Attachment> attachments;
  // `joint ID SECONDS VALUE`: radians (given in degrees) or metres.
  struct JointSample {
    std::string entity_id;
    double t;
    double value;
    std::string where;  // "FILE:LINE"
  };
  std::vector<JointSample> joints;
  double end = 0;  // seconds: the last sample's time
};

// Where `entity` is at `start`: its first sample's pose (position, yaw), or nullopt for an
// entity without samples (at its shape as given).
std::optional<Scenario::Sample> FirstSample(const Scenario& scenario, const std::string& entity);

// Parses a scenario; INVALID_ARGUMENT naming `source`:line for a bad statement, an unknown
// entity, a sample out of time order, samples of an attached entity, an entity attached twice,
// joint values of an entity without a hinge or a slider, or a missing `start`.
absl::StatusOr<Scenario> ParseScenario(absl::string_view text, absl::string_view source);

}  // namespace qstrr::cli

#endif  // QSTRR_CLIENTS_CLI_SCENARIO_H_
