#include "reasoner/coverage.h"

#include <algorithm>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"

namespace qstrr::reasoner {
namespace {

bool Overlaps(geometry::Rcc8 r) { return r != geometry::Rcc8::kDC && r != geometry::Rcc8::kEC; }

}  // namespace

absl::StatusOr<Coverage> ComputeCoverage(const MovingSolid& subject,
                                         const std::vector<MovingSolid>& range_spaces,
                                         Instant begin, Instant end, const TrackOptions& options) {
  if (end <= begin) {
    return absl::InvalidArgumentError(
        absl::StrCat("the window is empty: end ", end, " ns is not after begin ", begin, " ns"));
  }
  Coverage out;
  std::vector<TimeSpan> all;
  for (const MovingSolid& r : range_spaces) {
    auto track =
        TrackRelation(*subject.solid, *subject.motion, *r.solid, *r.motion, begin, end, options);
    if (!track.ok()) {
      return absl::Status(track.status().code(),
                          absl::StrCat("coverage of '", subject.id, "' by '", r.id,
                                       "': ", track.status().message()));
    }
    Coverage::Seen seen{r.id, {}};
    bool inside = Overlaps(track->initial);
    Instant since = begin;
    for (const Transition& t : track->transitions) {
      const bool now = Overlaps(t.to);
      if (now == inside) continue;
      if (inside && t.time > since) seen.visible.push_back({since, t.time});
      inside = now;
      since = t.time;
    }
    if (inside && end > since) seen.visible.push_back({since, end});
    all.insert(all.end(), seen.visible.begin(), seen.visible.end());
    out.per_range_space.push_back(std::move(seen));
  }
  // Blind spots: the window minus the union of what any range space sees.
  std::sort(all.begin(), all.end(),
            [](const TimeSpan& a, const TimeSpan& b) { return a.begin < b.begin; });
  Instant covered_to = begin;
  for (const TimeSpan& s : all) {
    if (s.begin > covered_to) out.blind.push_back({covered_to, s.begin});
    covered_to = std::max(covered_to, s.end);
  }
  if (covered_to < end) out.blind.push_back({covered_to, end});
  return out;
}

}  // namespace qstrr::reasoner
