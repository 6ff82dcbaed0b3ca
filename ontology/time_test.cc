#include "ontology/time.h"

#include <string>

#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "gtest/gtest.h"

namespace qstrr::ontology {
namespace {

constexpr TimeNs kSecond = 1'000'000'000;

TEST(FormatTimeTest, Rfc3339InUtcWithTrailingZerosDropped) {
  struct Case {
    TimeNs t;
    const char* text;
  };
  const Case cases[] = {
      {0, "1970-01-01T00:00:00Z"},
      {1, "1970-01-01T00:00:00.000000001Z"},
      {kSecond + kSecond / 2, "1970-01-01T00:00:01.5Z"},
      {1797065156 * kSecond + 1, "2026-12-12T08:45:56.000000001Z"},
      {1797065156 * kSecond + 120'000'000, "2026-12-12T08:45:56.12Z"},
      {-1, "1969-12-31T23:59:59.999999999Z"},
      {-kSecond, "1969-12-31T23:59:59Z"},
      {-kSecond - 250'000'000, "1969-12-31T23:59:58.75Z"},
      {kTimeMin, "-inf"},
      {kTimeMax, "+inf"},
  };
  for (const Case& c : cases) EXPECT_EQ(FormatTime(c.t), c.text) << c.t;
}

TEST(NowTest, IsTheWallClockInNanoseconds) {
  const TimeNs before = absl::ToUnixNanos(absl::Now());
  const TimeNs now = Now();
  const TimeNs after = absl::ToUnixNanos(absl::Now());
  // Both clocks read the system clock; allow for a coarse one.
  EXPECT_GE(now, before - kSecond / 1000);
  EXPECT_LE(now, after + kSecond / 1000);
  EXPECT_GT(now, 1'600'000'000 * kSecond);  // after September 2020: really nanoseconds
}

TEST(IntervalTest, ContainsIsHalfOpen) {
  const Interval closed{10, 20};
  struct Case {
    TimeNs t;
    bool inside;
  };
  const Case cases[] = {{9, false}, {10, true}, {15, true}, {19, true}, {20, false}};
  for (const Case& c : cases) EXPECT_EQ(closed.Contains(c.t), c.inside) << c.t;

  const Interval open{10, std::nullopt};
  EXPECT_FALSE(open.Contains(9));
  EXPECT_TRUE(open.Contains(10));
  EXPECT_TRUE(open.Contains(kTimeMax - 1));
  EXPECT_EQ(open.EndOrMax(), kTimeMax);
  EXPECT_EQ(closed.EndOrMax(), 20);

  const Interval always;
  EXPECT_TRUE(always.Contains(kTimeMin));
  EXPECT_TRUE(always.Contains(0));
}

TEST(IntervalTest, Overlaps) {
  struct Case {
    Interval a, b;
    bool overlaps;
  };
  const Case cases[] = {
      {{0, 10}, {5, 15}, true},
      {{0, 10}, {10, 20}, false},  // touching: no shared instant
      {{0, 10}, {11, 20}, false},
      {{0, 10}, {2, 3}, true},  // nested
      {{0, 10}, {9, std::nullopt}, true},
      {{0, 10}, {10, std::nullopt}, false},
      {{5, std::nullopt}, {0, std::nullopt}, true},
      {{}, {0, 1}, true},  // the whole of time
  };
  for (const Case& c : cases) {
    EXPECT_EQ(c.a.Overlaps(c.b), c.overlaps) << c.a.begin << " " << c.b.begin;
    EXPECT_EQ(c.b.Overlaps(c.a), c.overlaps) << "symmetric: " << c.a.begin << " " << c.b.begin;
  }
}

}  // namespace
}  // namespace qstrr::ontology
