// A checkpoint of the temporal monitor (reasoner/monitor.h): the part of its state that the
// store's facts do not give back cheaply: per entity how far its motion and its pairs were
// followed, per pair its frontier, its relation there and the tail of its log (what a
// correction needs to go back, and what the event patterns in progress need). The entities,
// their shapes, attachments and samples stay in the store; reopening restores a checkpoint and
// replays only what came after it (KnowledgeBase::LoadMonitor).
//
// The encoding is the project's own, versioned: a checkpoint of another version is not read
// (the monitor is then replayed from the history).
#ifndef QSTRR_REASONER_MONITOR_CHECKPOINT_H_
#define QSTRR_REASONER_MONITOR_CHECKPOINT_H_

#include <string>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "geometry/motion.h"
#include "geometry/rcc8.h"

namespace qstrr::reasoner {

using geometry::Instant;

struct MonitorCheckpoint {
  struct EntityState {
    std::string id;
    // The newest instant of its own samples and of its joint's values when it had any (else
    // the minimum instant): what the monitor held when the checkpoint was taken.
    bool sampled = false;
    Instant newest_sample = 0;
    bool has_joint_values = false;
    Instant newest_joint_value = 0;
    Instant followed_to = 0;  // the latest frontier of its pairs
  };
  struct PairState {
    std::string a, b;  // a < b
    Instant frontier = 0;
    geometry::Rcc8 current = geometry::Rcc8::kDC;
    // (from when, relation of a to b): the states kept since the horizon, and enough before it
    // for the event patterns; the first is where the pair began when nothing was trimmed.
    std::vector<std::pair<Instant, geometry::Rcc8>> log;
  };
  // A correction may reach back to here without the history (samples before it were dropped).
  Instant horizon = 0;
  std::vector<EntityState> entities;
  std::vector<PairState> pairs;
};

std::string EncodeCheckpoint(const MonitorCheckpoint& checkpoint);
// INVALID_ARGUMENT for bytes that are not a checkpoint of this version (the message says what
// was wrong where).
absl::StatusOr<MonitorCheckpoint> DecodeCheckpoint(absl::string_view bytes);

}  // namespace qstrr::reasoner

#endif  // QSTRR_REASONER_MONITOR_CHECKPOINT_H_
