#include "ontology/limits.h"

#include <string>

#include "gtest/gtest.h"

namespace qstrr::ontology {
namespace {

TEST(QuoteTest, ShortStringsWhole) {
  EXPECT_EQ(Quote("chair-1"), "'chair-1'");
  EXPECT_EQ(Quote(""), "''");
  EXPECT_EQ(Quote(std::string(kQuotedPrefixLength, 'a')),
            "'" + std::string(kQuotedPrefixLength, 'a') + "'");
}

TEST(QuoteTest, LongStringsByTheirPrefixAndLength) {
  const std::string s(kQuotedPrefixLength + 1, 'a');
  EXPECT_EQ(Quote(s), "'" + std::string(kQuotedPrefixLength, 'a') + "...' (65 bytes)");
  const std::string huge(20'000'000, 'x');
  EXPECT_LT(Quote(huge).size(), 4 * kQuotedPrefixLength + 32);
  EXPECT_NE(Quote(huge).find("(20000000 bytes)"), std::string::npos);
}

TEST(QuoteTest, EscapesControlsAndKeepsUtf8Whole) {
  EXPECT_EQ(Quote("a'b\n"), "'a\\'b\\n'");
  EXPECT_EQ(Quote("Küche"), "'Küche'");
  // A two-byte character across the cut: the prefix stops before it.
  const std::string s = std::string(kQuotedPrefixLength - 1, 'a') + "ü" + "tail";
  EXPECT_EQ(Quote(s), "'" + std::string(kQuotedPrefixLength - 1, 'a') + "...' (" +
                          std::to_string(s.size()) + " bytes)");
}

TEST(CheckLengthTest, OneByteEitherSideOfTheLimit) {
  EXPECT_TRUE(CheckLength("label", std::string(10, 'l'), 10).ok());
  const absl::Status s = CheckLength("entity.label", std::string(11, 'l'), 10);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(s.message(), "entity.label: 11 bytes, at most 10 ('lllllllllll')");
}

}  // namespace
}  // namespace qstrr::ontology
