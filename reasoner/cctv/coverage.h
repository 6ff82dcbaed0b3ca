// Coverage, the CCTV evaluation (../shared/DESIGN.md): for a subject moving over a window and a
// set of range spaces, the intervals during which the subject's interior overlaps each range
// space ("visible if any of its parts is in the camera's range space"), and the blind spots,
// the intervals when it overlaps none.
#ifndef QSTRR_REASONER_CCTV_COVERAGE_H_
#define QSTRR_REASONER_CCTV_COVERAGE_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "geometry/motion.h"
#include "geometry/solid.h"
#include "reasoner/transitions.h"

namespace qstrr::reasoner::cctv {

// [begin, end) in ns.
struct TimeSpan {
  Instant begin;
  Instant end;
  bool operator==(const TimeSpan&) const = default;
};

struct MovingSolid {
  std::string id;
  const geometry::Solid* solid;        // borrowed
  const geometry::Trajectory* motion;  // borrowed
};

struct Coverage {
  struct Seen {
    std::string range_space;
    std::vector<TimeSpan> visible;  // sorted, disjoint
  };
  std::vector<Seen> per_range_space;  // in the order given
  // The spans in the area watched less every visible span (the window with no area).
  std::vector<TimeSpan> blind;
  // The spans in which the subject is in the area watched (its interior overlaps it); the
  // window with no area.
  std::vector<TimeSpan> in_area;
};

// The coverage of `subject` by `range_spaces` over [begin, end): a span is visible while the
// relation of the subject to the range space is one of O's (PO, EQ, TPP, TPPi, NTPP, NTPPi),
// with its ends found as TrackRelation finds transitions (to within options.time_tolerance).
// With `area` (the garage, a storey: what the cameras watch), a blind spot is a span in which
// the subject is in the area (its relation to it one of O's) and no range space sees it: a car
// outside the garage is not a blind spot. INVALID_ARGUMENT for an empty window; errors of
// TrackRelation otherwise.
absl::StatusOr<Coverage> ComputeCoverage(const MovingSolid& subject,
                                         const std::vector<MovingSolid>& range_spaces,
                                         Instant begin, Instant end,
                                         const TrackOptions& options = {},
                                         const MovingSolid* area = nullptr);

}  // namespace qstrr::reasoner::cctv

#endif  // QSTRR_REASONER_CCTV_COVERAGE_H_
