#include "reasoner/cctv/coverage.h"

#include <algorithm>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"

namespace qstrr::reasoner::cctv {
namespace {

bool Overlaps(geometry::Rcc8 r) { return r != geometry::Rcc8::kDC && r != geometry::Rcc8::kEC; }

// The spans of [begin, end) in which the subject's interior overlaps `other`'s.
absl::StatusOr<std::vector<TimeSpan>> OverlapSpans(const MovingSolid& subject,
                                                   const MovingSolid& other, Instant begin,
                                                   Instant end, const TrackOptions& options) {
  auto track =
      TrackRelation(*subject.solid, *subject.motion, *other.solid, *other.motion, begin, end,
                    options);
  if (!track.ok()) return track.status();
  std::vector<TimeSpan> spans;
  bool inside = Overlaps(track->initial);
  Instant since = begin;
  for (const Transition& t : track->transitions) {
    const bool now = Overlaps(t.to);
    if (now == inside) continue;
    if (inside && t.time > since) spans.push_back({since, t.time});
    inside = now;
    since = t.time;
  }
  if (inside && end > since) spans.push_back({since, end});
  return spans;
}

}  // namespace

absl::StatusOr<Coverage> ComputeCoverage(const MovingSolid& subject,
                                         const std::vector<MovingSolid>& range_spaces,
                                         Instant begin, Instant end, const TrackOptions& options,
                                         const MovingSolid* area) {
  if (end <= begin) {
    return absl::InvalidArgumentError(
        absl::StrCat("the window is empty: end ", end, " ns is not after begin ", begin, " ns"));
  }
  Coverage out;
  std::vector<TimeSpan> all;
  for (const MovingSolid& r : range_spaces) {
    auto spans = OverlapSpans(subject, r, begin, end, options);
    if (!spans.ok()) {
      return absl::Status(spans.status().code(),
                          absl::StrCat("coverage of '", subject.id, "' by '", r.id,
                                       "': ", spans.status().message()));
    }
    all.insert(all.end(), spans->begin(), spans->end());
    out.per_range_space.push_back({r.id, *std::move(spans)});
  }
  if (area != nullptr) {
    auto spans = OverlapSpans(subject, *area, begin, end, options);
    if (!spans.ok()) {
      return absl::Status(spans.status().code(),
                          absl::StrCat("'", subject.id, "' in the area '", area->id,
                                       "': ", spans.status().message()));
    }
    out.in_area = *std::move(spans);
  } else {
    out.in_area = {{begin, end}};
  }
  // Blind spots: the spans in the area minus the union of what any range space sees.
  std::sort(all.begin(), all.end(),
            [](const TimeSpan& a, const TimeSpan& b) { return a.begin < b.begin; });
  std::vector<TimeSpan> seen;  // the union, disjoint and sorted
  for (const TimeSpan& s : all) {
    if (!seen.empty() && s.begin <= seen.back().end) {
      seen.back().end = std::max(seen.back().end, s.end);
    } else {
      seen.push_back(s);
    }
  }
  std::size_t k = 0;
  for (const TimeSpan& in : out.in_area) {
    Instant from = in.begin;
    while (k < seen.size() && seen[k].end <= from) ++k;
    for (std::size_t j = k; j < seen.size() && seen[j].begin < in.end; ++j) {
      if (seen[j].begin > from) out.blind.push_back({from, seen[j].begin});
      from = std::max(from, seen[j].end);
    }
    if (from < in.end) out.blind.push_back({from, in.end});
  }
  return out;
}

}  // namespace qstrr::reasoner::cctv
