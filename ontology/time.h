// Time in qstrr: int64 nanoseconds since the Unix epoch, UTC. Intervals are half-open
// [begin, end); an open end means "still holds". Every module uses these, the API converts them
// to google.protobuf.Timestamp.
#ifndef QSTRR_ONTOLOGY_TIME_H_
#define QSTRR_ONTOLOGY_TIME_H_

#include <cstdint>
#include <limits>
#include <optional>
#include <string>

namespace qstrr::ontology {

using TimeNs = int64_t;

inline constexpr TimeNs kTimeMin = std::numeric_limits<int64_t>::min();
inline constexpr TimeNs kTimeMax = std::numeric_limits<int64_t>::max();

// The current wall-clock time.
TimeNs Now();

// RFC 3339 in UTC with nanoseconds, e.g. "2026-12-12T08:45:56.000000001Z"; "-inf"/"+inf" for
// the ends of time.
std::string FormatTime(TimeNs t);

// A half-open interval [begin, end); no end means it still holds.
struct Interval {
  TimeNs begin = kTimeMin;
  std::optional<TimeNs> end;

  TimeNs EndOrMax() const { return end.value_or(kTimeMax); }
  bool Contains(TimeNs t) const { return begin <= t && t < EndOrMax(); }
  // True when the two intervals share an instant.
  bool Overlaps(const Interval& other) const {
    return begin < other.EndOrMax() && other.begin < EndOrMax();
  }
};

}  // namespace qstrr::ontology

#endif  // QSTRR_ONTOLOGY_TIME_H_
