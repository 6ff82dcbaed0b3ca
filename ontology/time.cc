#include "ontology/time.h"

#include <chrono>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/time/time.h"

namespace qstrr::ontology {

TimeNs Now() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::string FormatTime(TimeNs t) {
  if (t == kTimeMin) return "-inf";
  if (t == kTimeMax) return "+inf";
  absl::Time time = absl::FromUnixNanos(t);
  int64_t nanos = t % 1000000000;
  if (nanos < 0) nanos += 1000000000;
  std::string seconds = absl::FormatTime("%Y-%m-%dT%H:%M:%S", time, absl::UTCTimeZone());
  if (nanos == 0) return seconds + "Z";
  std::string frac = absl::StrFormat("%09d", nanos);
  while (!frac.empty() && frac.back() == '0') frac.pop_back();
  return absl::StrCat(seconds, ".", frac, "Z");
}

}  // namespace qstrr::ontology
