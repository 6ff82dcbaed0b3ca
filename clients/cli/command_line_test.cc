#include "clients/cli/command_line.h"

#include "clients/cli/pose_csv.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace qstrr::cli {
namespace {

using ::testing::HasSubstr;

const std::vector<FlagSpec> kFlags = {{"--concept", "C", "", true},
                                      {"--strict", "", ""},
                                      {"--limit", "N", ""},
                                      {"--at", "T", ""},
                                      {"--box", "...", ""}};

absl::StatusOr<ParsedArgs> Parse(std::vector<std::string> args, int min = 0, int max = 2) {
  return ParseArgs(args, kFlags, min, max);
}

TEST(ParseArgsTest, FlagsInBothSpellingsAndPositionals) {
  absl::StatusOr<ParsedArgs> p = Parse({"a", "--concept", "Chair", "--strict", "--limit=5", "-"});
  ASSERT_TRUE(p.ok()) << p.status();
  EXPECT_EQ(p->positional, (std::vector<std::string>{"a", "-"}));
  EXPECT_EQ(p->flags.at("--concept"), "Chair");
  EXPECT_EQ(p->flags.at("--limit"), "5");
  EXPECT_TRUE(p->flags.contains("--strict"));
}

TEST(ParseArgsTest, ValuesMayLookLikeNumbersOrFlags) {
  absl::StatusOr<ParsedArgs> p = Parse({"--concept", "C", "--box", "-1,-2,-3", "--", "--x"});
  ASSERT_TRUE(p.ok()) << p.status();
  EXPECT_EQ(p->flags.at("--box"), "-1,-2,-3");
  EXPECT_EQ(p->positional, (std::vector<std::string>{"--x"}));
}

TEST(ParseArgsTest, Refusals) {
  struct Case {
    std::vector<std::string> args;
    const char* message;
  };
  for (const Case& c : std::vector<Case>{
           {{"--concept", "C", "--nope"}, "unknown flag --nope"},
           {{"--concept"}, "--concept needs a value"},
           {{"--concept", "C", "--concept", "D"}, "given twice"},
           {{"--concept", "C", "--strict=1"}, "takes no value"},
           {{"--limit", "3"}, "--concept is required"},
           {{"--concept", "C", "a", "b", "c"}, "unexpected argument \"c\""},
       }) {
    absl::StatusOr<ParsedArgs> p = Parse(c.args);
    ASSERT_FALSE(p.ok()) << c.message;
    EXPECT_THAT(p.status().message(), HasSubstr(c.message));
  }
  EXPECT_THAT(Parse({"--concept", "C"}, 1, 1).status().message(), HasSubstr("missing argument"));
}

TEST(ArgReaderTest, KeepsTheFirstError) {
  ParsedArgs p = *Parse({"--concept", "C", "--limit", "x", "--at", "nonsense"});
  ArgReader r(&p);
  EXPECT_FALSE(r.Int("--limit", 1, 10).has_value());
  EXPECT_FALSE(r.Time("--at").has_value());
  EXPECT_FALSE(r.ok());
  EXPECT_THAT(r.status().message(), HasSubstr("--limit"));
}

TEST(ArgReaderTest, TypedValues) {
  ParsedArgs p = *Parse({"--concept", "A, B", "--limit", "7", "--at", "@5", "--box", "1,2,3"});
  ArgReader r(&p);
  EXPECT_EQ(r.List("--concept"), (std::vector<std::string>{"A", "B"}));
  EXPECT_EQ(r.Int("--limit", 1, 10), 7);
  EXPECT_EQ(r.Time("--at")->seconds(), 5);
  EXPECT_EQ(r.Numbers("--box", 3), (std::vector<double>{1, 2, 3}));
  EXPECT_TRUE(r.ok()) << r.status();
  EXPECT_TRUE(r.Numbers("--box", 6).empty());
  EXPECT_THAT(r.status().message(), HasSubstr("expected 6 comma-separated numbers, got 3"));
}

TEST(PoseCsvTest, Lines) {
  qstrr::v1::PoseSample s;
  absl::Time now = absl::FromUnixSeconds(100);
  EXPECT_FALSE(*ParsePoseCsvLine("  # a comment", now, &s));
  EXPECT_FALSE(*ParsePoseCsvLine("   ", now, &s));
  ASSERT_TRUE(*ParsePoseCsvLine("robot, @1.5, map, 1, 2, 3, 1, 0, 0, 0", now, &s));
  EXPECT_EQ(s.entity_id(), "robot");
  EXPECT_EQ(s.valid_time().nanos(), 500000000);
  EXPECT_EQ(s.frame_id(), "map");
  EXPECT_EQ(s.pose().position().z(), 3);
  EXPECT_TRUE(s.pose().has_orientation());
  ASSERT_TRUE(*ParsePoseCsvLine("robot,now,map,1,2,3", now, &s));
  EXPECT_FALSE(s.pose().has_orientation());
  EXPECT_EQ(s.valid_time().seconds(), 100);
  EXPECT_THAT(ParsePoseCsvLine("robot,now,map,1,2", now, &s).status().message(),
              HasSubstr("got 5"));
  EXPECT_THAT(ParsePoseCsvLine("robot,later,map,1,2,3", now, &s).status().message(),
              HasSubstr("field 2 (time)"));
  EXPECT_THAT(ParsePoseCsvLine("robot,now,map,1,2,3,1,0,0,x", now, &s).status().message(),
              HasSubstr("field 10 (qz)"));
}

}  // namespace
}  // namespace qstrr::cli
