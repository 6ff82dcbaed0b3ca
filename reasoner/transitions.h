// The relation of two moving solids over a time window: its value at the start and every change
// after it, each at the instant the new relation begins (to within a time tolerance), with the
// states a sampled jump skipped filled in along RCC-8's conceptual neighbourhood. This is what
// the monitor records as relation intervals and matches event types against (events.h).
#ifndef QSTRR_REASONER_TRANSITIONS_H_
#define QSTRR_REASONER_TRANSITIONS_H_

#include <vector>

#include "absl/status/statusor.h"
#include "geometry/motion.h"
#include "geometry/rcc8.h"
#include "geometry/solid.h"

namespace qstrr::reasoner {

using geometry::Instant;

struct Transition {
  Instant time;  // the first probed instant at which `to` holds
  geometry::Rcc8 from;
  geometry::Rcc8 to;
};

struct TrackOptions {
  double tolerance = 0;                // metres, for Relate (0: exact)
  Instant time_tolerance = 1'000'000;  // ns: how close a change's time is to its true instant
};

struct RelationTrack {
  geometry::Rcc8 initial = geometry::Rcc8::kDC;  // at t0
  std::vector<Transition> transitions;           // in time order
  int probes = 0;                                // how many times the relation was computed
};

// Appends the change from `from` to `to` at `t` through the states it skips (the shortest path
// of the conceptual neighbourhood), each a transition at `t`.
void RecordChange(geometry::Rcc8 from, geometry::Rcc8 to, Instant t,
                  std::vector<Transition>* out);

// The relation of `a` moving along `ta` to `b` moving along `tb` over [t0, t1].
// - Probes: t0, t1, every sample instant of either trajectory between them, and enough instants
//   in between that no point of either solid moves more than half the smallest extent of the
//   two solids' bounding boxes from one probe to the next (so an object that passes right
//   through the other between two samples is seen inside it). Pairs whose boxes are apart are
//   DC without the exact test.
// - Where two probes differ, bisection finds the change to within options.time_tolerance: the
//   change's true instant lies in (time - time_tolerance, time].
// - A change to a relation that is not a conceptual neighbour of the previous one (DC -> PO)
//   passed through the shortest path between them (DC -> EC -> PO): those states held for less
//   than the tolerance, and their transitions get the same instant.
// \pre t0 <= t1. Errors: Relate's (INVALID_ARGUMENT for a bad tolerance, UNIMPLEMENTED for pairs
// it cannot decide exactly).
absl::StatusOr<RelationTrack> TrackRelation(const geometry::Solid& a,
                                            const geometry::Trajectory& ta,
                                            const geometry::Solid& b,
                                            const geometry::Trajectory& tb, Instant t0, Instant t1,
                                            const TrackOptions& options = {});

}  // namespace qstrr::reasoner

#endif  // QSTRR_REASONER_TRANSITIONS_H_
