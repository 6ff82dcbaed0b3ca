#include "clients/cli/values.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace qstrr::cli {
namespace {

using ::testing::HasSubstr;

const absl::Time kNow = absl::FromUnixSeconds(1800000000);

TEST(ParseTimeTest, Rfc3339) {
  absl::StatusOr<absl::Time> t = ParseTime("2026-12-12T08:00:00.5Z", kNow);
  ASSERT_TRUE(t.ok()) << t.status();
  EXPECT_EQ(FormatUtc(*t), "2026-12-12T08:00:00.5Z");
  t = ParseTime("2026-12-12T09:00:00+01:00", kNow);
  ASSERT_TRUE(t.ok()) << t.status();
  EXPECT_EQ(FormatUtc(*t), "2026-12-12T08:00:00Z");
}

TEST(ParseTimeTest, NowAndUnixSeconds) {
  EXPECT_EQ(*ParseTime("now", kNow), kNow);
  EXPECT_EQ(*ParseTime("@1800000000", kNow), kNow);
  EXPECT_EQ(*ParseTime("@1.000000001", kNow), absl::UnixEpoch() + absl::Nanoseconds(1000000001));
  EXPECT_EQ(*ParseTime("@-1.5", kNow), absl::UnixEpoch() - absl::Milliseconds(1500));
  EXPECT_EQ(FormatUtc(*ParseTime("@0.25", kNow)), "1970-01-01T00:00:00.25Z");
}

TEST(ParseTimeTest, Refusals) {
  for (const char* bad : {"", "yesterday", "2026-12-12", "2026-12-12T08:00:00", "@", "@1.",
                          "@1.1234567891", "@x", "@1e3", "2026-13-12T08:00:00Z"}) {
    absl::StatusOr<absl::Time> t = ParseTime(bad, kNow);
    EXPECT_FALSE(t.ok()) << bad;
    EXPECT_THAT(t.status().message(), HasSubstr("as a time")) << bad;
  }
}

TEST(TimestampTest, RoundTripsBeforeAndAfterTheEpoch) {
  for (absl::Time t : {absl::UnixEpoch() - absl::Nanoseconds(1), absl::UnixEpoch(),
                       absl::UnixEpoch() + absl::Nanoseconds(999999999), kNow}) {
    absl::StatusOr<google::protobuf::Timestamp> ts = ToTimestamp(t);
    ASSERT_TRUE(ts.ok());
    EXPECT_GE(ts->nanos(), 0);
    EXPECT_LT(ts->nanos(), 1000000000);
    EXPECT_EQ(FromTimestamp(*ts), t);
  }
  EXPECT_FALSE(
      ToTimestamp(absl::FromCivil(absl::CivilSecond(10000, 1, 1), absl::UTCTimeZone())).ok());
}

TEST(ParseDoubleTest, AcceptsFiniteNumbersOnly) {
  EXPECT_EQ(*ParseDouble(" 1.5 "), 1.5);
  EXPECT_EQ(*ParseDouble("+2"), 2);
  EXPECT_EQ(*ParseDouble("-1e-3"), -1e-3);
  for (const char* bad : {"", "x", "1x", "nan", "inf", "1e999", "1,2"}) {
    EXPECT_FALSE(ParseDouble(bad).ok()) << bad;
  }
}

TEST(ParseDoubleListTest, NamesTheBadItem) {
  EXPECT_EQ(*ParseDoubleList("1, 2,3"), (std::vector<double>{1, 2, 3}));
  absl::StatusOr<std::vector<double>> v = ParseDoubleList("1,,3");
  ASSERT_FALSE(v.ok());
  EXPECT_THAT(v.status().message(), HasSubstr("item 2"));
}

TEST(FormatDoubleTest, ShortestRoundTrip) {
  EXPECT_EQ(FormatDouble(0.1), "0.1");
  EXPECT_EQ(FormatDouble(3), "3");
  EXPECT_EQ(FormatDouble(-0.0), "0");
  EXPECT_EQ(FormatDouble(1234.5678), "1234.5678");
}

TEST(EnumTest, NamesBothWays) {
  EXPECT_EQ(*ParseQualitativeType("range_space"), qstrr::v1::RANGE_SPACE);
  EXPECT_EQ(*ParseQualitativeType("RANGE_SPACE"), qstrr::v1::RANGE_SPACE);
  EXPECT_EQ(QualitativeTypeName(qstrr::v1::EMPTY_SPACE), "empty_space");
  EXPECT_THAT(ParseQualitativeType("space").status().message(), HasSubstr("functional_space"));
  EXPECT_EQ(*ParseRelationFamily("semantic"), qstrr::v1::SEMANTIC);
  EXPECT_FALSE(ParseRelationFamily("other").ok());
}

}  // namespace
}  // namespace qstrr::cli
