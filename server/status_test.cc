#include "server/status.h"

#include <string>

#include "gtest/gtest.h"

namespace qstrr::server {
namespace {

const std::string kKey(32, 'k');

TEST(PageTokensTest, RoundTrips) {
  PageTokens tokens(kKey);
  const std::string token = tokens.Encode("entities", "chair-7");
  auto position = tokens.Decode("entities", token);
  ASSERT_TRUE(position.ok()) << position.status();
  EXPECT_EQ(*position, "chair-7");
  EXPECT_EQ(PageTokens(kKey).Decode("entities", token).value_or(""), "chair-7");  // a restart
}

TEST(PageTokensTest, RefusesEditedTruncatedAndForeignTokens) {
  PageTokens tokens(kKey);
  const std::string token = tokens.Encode("events", "42:0");
  auto refused = [&](const std::string& t, const PageTokens& by) {
    absl::StatusOr<std::string> p = by.Decode("events", t);
    return !p.ok() && p.status().code() == absl::StatusCode::kInvalidArgument &&
           p.status().message() == "page_token: not a token this server issued";
  };
  for (std::size_t i = 0; i < token.size(); ++i) {
    std::string edited = token;
    edited[i] = edited[i] == 'A' ? 'B' : 'A';
    if (edited[i] == token[i]) continue;
    EXPECT_TRUE(refused(edited, tokens)) << "edited at " << i << ": " << edited;
  }
  EXPECT_TRUE(refused(token.substr(0, token.size() - 1), tokens));
  EXPECT_TRUE(refused(token.substr(0, token.find('.')), tokens));
  EXPECT_TRUE(refused("", tokens));
  EXPECT_TRUE(refused(token, PageTokens(std::string(32, 'o'))));  // another store's key
}

TEST(PageTokensTest, RefusesATokenOfAnotherListing) {
  PageTokens tokens(kKey);
  auto p = tokens.Decode("poses", tokens.Encode("joints", "5"));
  EXPECT_EQ(p.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(p.status().message(), "page_token: not a token from a previous page of this listing");
}

}  // namespace
}  // namespace qstrr::server
