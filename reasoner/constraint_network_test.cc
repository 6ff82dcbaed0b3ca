#include "reasoner/constraint_network.h"

#include <random>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace qstrr::reasoner {
namespace {

using ::testing::HasSubstr;

constexpr Rcc8 DC = Rcc8::kDC, EC = Rcc8::kEC, PO = Rcc8::kPO, EQ = Rcc8::kEQ, TPP = Rcc8::kTPP,
               TPPi = Rcc8::kTPPi, NTPP = Rcc8::kNTPP, NTPPi = Rcc8::kNTPPi;

ConstraintNetwork Parse(absl::string_view text) {
  absl::StatusOr<ConstraintNetwork> net = ParseNetwork(text, "net.txt");
  EXPECT_TRUE(net.ok()) << net.status();
  return net.ok() ? *std::move(net) : ConstraintNetwork();
}

TEST(ParseNetwork, ReadsConstraintsInEitherOrderAndIntersectsThem) {
  ConstraintNetwork net = Parse(
      "# a server room in the basement\n"
      "server_room basement NTPP TPP\n"
      "basement server_room tppi ntppi po   # the same pair, reversed\n"
      "\n"
      "camera-1.range corridor PO\n");
  ASSERT_EQ(net.size(), 4);
  EXPECT_EQ(net.Get(0, 1), (Rcc8Set{TPP, NTPP}));
  EXPECT_EQ(net.Get(1, 0), (Rcc8Set{TPPi, NTPPi}));
  EXPECT_EQ(net.Get(2, 3), Rcc8Set(PO));
  EXPECT_EQ(net.Get(0, 2), Rcc8Set::All());
  EXPECT_EQ(net.Get(3, 3), Rcc8Set(EQ));
}

TEST(ParseNetwork, ErrorsNameTheLine) {
  auto error = [](absl::string_view text) {
    absl::StatusOr<ConstraintNetwork> net = ParseNetwork(text, "net.txt");
    EXPECT_FALSE(net.ok());
    return std::string(net.status().message());
  };
  EXPECT_THAT(error("a b DC\na b\n"), HasSubstr("net.txt:2: expected 'A B REL [REL ...]'"));
  EXPECT_THAT(error("a b XX\n"), HasSubstr("net.txt:1: unknown relation 'XX'"));
  EXPECT_THAT(error("a b DC\n\na/b c DC\n"), HasSubstr("net.txt:3: bad name 'a/b'"));
}

TEST(AlgebraicClosure, RefinesByComposition) {
  // A inside B, B inside C: A is inside C; C apart from D: A is apart from D.
  ConstraintNetwork net = Parse("A B NTPP\nB C TPP\nC D DC\n");
  EXPECT_FALSE(AlgebraicClosure(&net).has_value());
  EXPECT_EQ(net.Get(0, 2), Rcc8Set(NTPP));
  EXPECT_EQ(net.Get(0, 3), Rcc8Set(DC));
  EXPECT_EQ(net.Get(1, 3), Rcc8Set(DC));
  EXPECT_EQ(net.Get(3, 0), Rcc8Set(DC));
}

TEST(AlgebraicClosure, ReportsTheClash) {
  // The server room must be inside the basement, the basement apart from the escape route,
  // yet the server room must touch the escape route.
  ConstraintNetwork net = Parse("room basement NTPP TPP\nbasement route DC\nroom route EC\n");
  std::optional<Clash> clash = AlgebraicClosure(&net);
  ASSERT_TRUE(clash.has_value());
  EXPECT_TRUE(Compose(clash->ik, clash->kj).SubsetOf(Rcc8Set::All()));
  EXPECT_TRUE((Compose(clash->ik, clash->kj) & clash->ij).empty());
  ConstraintNetwork self = Parse("a a DC\n");
  EXPECT_TRUE(AlgebraicClosure(&self).has_value());
}

// Random networks: closure is idempotent and never loses a relation that a solution uses;
// Solve's scenario refines the input, is atomic and closed.
TEST(Networks, RandomNetworksKeepTheirProperties) {
  std::mt19937_64 rng(3);
  int consistent = 0, inconsistent = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 6 + trial % 6;
    ConstraintNetwork input;
    for (int i = 0; i < n; ++i) input.Variable(absl::StrCat("v", i));
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        if (rng() % 3 != 0) continue;
        std::uint8_t bits = 0;
        while (bits == 0) bits = static_cast<std::uint8_t>(rng() & rng() & 0xff);
        input.Constrain(i, j, Rcc8Set(bits));
      }
    }
    ConstraintNetwork closed = input;
    const bool clash = AlgebraicClosure(&closed).has_value();
    ConstraintNetwork solved = input;
    const bool ok = Solve(&solved);
    if (ok) {
      ++consistent;
      EXPECT_FALSE(clash) << "closure found a clash in a consistent network";
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          EXPECT_TRUE(solved.Get(i, j).atomic());
          EXPECT_TRUE(solved.Get(i, j).SubsetOf(input.Get(i, j)));
          EXPECT_TRUE(solved.Get(i, j).SubsetOf(closed.Get(i, j)))
              << "closure lost a relation the solution uses";
        }
      }
      ConstraintNetwork again = solved;
      EXPECT_FALSE(AlgebraicClosure(&again).has_value());
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) EXPECT_EQ(again.Get(i, j), solved.Get(i, j));
      }
    } else {
      ++inconsistent;
    }
    if (!clash) {
      ConstraintNetwork twice = closed;
      EXPECT_FALSE(AlgebraicClosure(&twice).has_value());
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) EXPECT_EQ(twice.Get(i, j), closed.Get(i, j)) << "idempotent";
      }
    }
  }
  EXPECT_GT(consistent, 20);
  EXPECT_GT(inconsistent, 5);
}

}  // namespace
}  // namespace qstrr::reasoner
