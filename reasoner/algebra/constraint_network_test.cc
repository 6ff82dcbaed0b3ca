#include "reasoner/algebra/constraint_network.h"

#include <random>
#include <set>

#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "reasoner/algebra/network_closure.h"
#include "reasoner/algebra/rcc8_horn.h"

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

TEST(AlgebraicClosure, ConstraintsWithNothingInCommonClash) {
  // Was a write before the queue's first bucket (a label of no relations was queued).
  for (const char* text : {"a b TPP\na b DC\nc d DC\n", "c d DC\nb a TPPi\na b DC\n"}) {
    ConstraintNetwork net = Parse(text);
    std::optional<Clash> clash = AlgebraicClosure(&net);
    ASSERT_TRUE(clash.has_value()) << text;
    EXPECT_EQ(std::set<std::string>({net.name(clash->i), net.name(clash->j)}),
              std::set<std::string>({"a", "b"}));
    EXPECT_TRUE(clash->ij.empty());
    ConstraintNetwork again = Parse(text);
    EXPECT_FALSE(Consistent(&again));
    ConstraintNetwork solve = Parse(text);
    EXPECT_FALSE(Solve(&solve));
  }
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

// Random networks of n variables: each pair constrained with probability `density`, to a label
// of `bits_and` random bytes and-ed together (more and-ed, fewer relations).
ConstraintNetwork RandomNetwork(std::mt19937_64& rng, int n, double density, int bits_and) {
  ConstraintNetwork net;
  for (int i = 0; i < n; ++i) net.Variable(absl::StrCat("v", i));
  std::bernoulli_distribution edge(density);
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if (!edge(rng)) continue;
      std::uint8_t bits = 0;
      while (bits == 0) {
        bits = 0xff;
        for (int b = 0; b < bits_and; ++b) bits &= static_cast<std::uint8_t>(rng());
      }
      net.Set(i, j, Rcc8Set(bits));
    }
  }
  return net;
}

void ExpectSameNetwork(const ConstraintNetwork& a, const ConstraintNetwork& b) {
  ASSERT_EQ(a.size(), b.size());
  for (int i = 0; i < a.size(); ++i) {
    for (int j = 0; j < a.size(); ++j) {
      ASSERT_EQ(a.Get(i, j), b.Get(i, j)) << i << " " << j;
    }
  }
}

void ExpectSameClash(const std::optional<Clash>& a, const std::optional<Clash>& b) {
  ASSERT_EQ(a.has_value(), b.has_value());
  if (!a) return;
  EXPECT_EQ(std::make_tuple(a->i, a->k, a->j), std::make_tuple(b->i, b->k, b->j));
  EXPECT_EQ(a->ik, b->ik);
  EXPECT_EQ(a->kj, b->kj);
  EXPECT_EQ(a->ij, b->ij);
}

// A clash names three constraints of the network as it was left whose composition is empty.
void ExpectValidClash(const ConstraintNetwork& net, const Clash& c) {
  EXPECT_TRUE((Compose(c.ik, c.kj) & c.ij).empty());
  if (c.i == c.k && c.k == c.j) return;  // a variable not EQ to itself
  EXPECT_EQ(net.Get(c.i, c.k), c.ik);
  EXPECT_EQ(net.Get(c.k, c.j), c.kj);
  EXPECT_EQ(net.Get(c.i, c.j), c.ij);
}

// Closure and search written as plainly as possible, to check the real ones against: revise
// every triangle until nothing changes; false on an empty label.
bool ReferenceClose(ConstraintNetwork* net) {
  const int n = net->size();
  for (bool changed = true; changed;) {
    changed = false;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        for (int k = 0; k < n; ++k) {
          if (i == j || j == k || i == k) continue;
          const Rcc8Set r = net->Get(i, j) & Compose(net->Get(i, k), net->Get(k, j));
          if (r == net->Get(i, j)) continue;
          if (r.empty()) return false;
          net->Set(i, j, r);
          changed = true;
        }
      }
    }
  }
  return true;
}

bool ReferenceSolve(ConstraintNetwork net) {
  if (!ReferenceClose(&net)) return false;
  for (int i = 0; i < net.size(); ++i) {
    for (int j = i + 1; j < net.size(); ++j) {
      if (net.Get(i, j).atomic()) continue;
      for (Rcc8 r : net.Get(i, j).relations()) {
        ConstraintNetwork trial = net;
        trial.Set(i, j, r);
        if (ReferenceSolve(trial)) return true;
      }
      return false;
    }
  }
  return true;
}

TEST(H8, IsTheMaximalTractableSubclass) {
  std::vector<Rcc8Set> members;
  for (int bits = 0; bits < 256; ++bits) {
    if (InH8(Rcc8Set(static_cast<std::uint8_t>(bits)))) {
      members.push_back(Rcc8Set(static_cast<std::uint8_t>(bits)));
    }
  }
  EXPECT_EQ(members.size(), 148u);
  for (Rcc8 r : geometry::kAllRcc8) EXPECT_TRUE(InH8(r)) << geometry::Rcc8Name(r);
  EXPECT_TRUE(InH8(Rcc8Set::All()));
  // Renz and Nebel's examples of relations outside: EQ or NTPP without TPP, TPP or TPPi without
  // PO.
  EXPECT_FALSE(InH8(Rcc8Set{EQ, NTPP}));
  EXPECT_FALSE(InH8(Rcc8Set{TPP, TPPi}));
  EXPECT_TRUE(InH8(Rcc8Set{EQ, TPP, NTPP}));
  for (Rcc8Set a : members) {
    EXPECT_TRUE(InH8(Converse(a))) << ToString(a);
    for (Rcc8Set b : members) {
      EXPECT_TRUE(InH8(a & b)) << ToString(a) << " & " << ToString(b);
      EXPECT_TRUE(InH8(Compose(a, b))) << ToString(a) << " o " << ToString(b);
    }
  }
}

TEST(H8, CoversAreMinimal) {
  EXPECT_TRUE(H8Cover(Rcc8Set()).empty());
  for (int bits = 1; bits < 256; ++bits) {
    const Rcc8Set s(static_cast<std::uint8_t>(bits));
    const std::span<const Rcc8Set> cover = H8Cover(s);
    Rcc8Set all;
    for (Rcc8Set part : cover) {
      EXPECT_TRUE(InH8(part) && !part.empty() && part.SubsetOf(s)) << ToString(s);
      all = all | part;
    }
    EXPECT_EQ(all, s);
    ASSERT_GE(cover.size(), 1u);
    ASSERT_LE(cover.size(), 3u);
    EXPECT_EQ(cover.size() == 1, InH8(s)) << ToString(s);
    if (cover.size() < 3) continue;
    // No two members of Ĥ8 inside s make it up.
    for (int a = bits; a > 0; a = (a - 1) & bits) {
      for (int b = bits; b > 0; b = (b - 1) & bits) {
        const Rcc8Set x(static_cast<std::uint8_t>(a)), y(static_cast<std::uint8_t>(b));
        EXPECT_FALSE(InH8(x) && InH8(y) && (x | y) == s) << ToString(s);
      }
    }
  }
}

TEST(AlgebraicClosure, MatchesTheReferenceAndReportsValidClashes) {
  std::mt19937_64 rng(11);
  int clashes = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const ConstraintNetwork input = RandomNetwork(rng, 5 + trial % 20, 0.5, 1 + trial % 3);
    ConstraintNetwork net = input, reference = input;
    const std::optional<Clash> clash = AlgebraicClosure(&net);
    const bool closed = ReferenceClose(&reference);
    ASSERT_EQ(!clash.has_value(), closed);
    if (clash) {
      ++clashes;
      ExpectValidClash(net, *clash);
    } else {
      ExpectSameNetwork(net, reference);
    }
  }
  EXPECT_GT(clashes, 30);
  EXPECT_LT(clashes, 270);
}

// The AVX2 kernel against the scalar one: the same networks, clashes and trails, with n around
// and across multiples of 32 (the last block's lanes from n on are masked).
TEST(ClosureKernels, Avx2MatchesScalar) {
  if (!internal::Avx2Supported()) GTEST_SKIP() << "no AVX2 on this CPU";
  internal::ClosureWorkspace scalar(internal::Kernel::kScalar), avx2(internal::Kernel::kAvx2);
  std::mt19937_64 rng(5);
  int clashes = 0, increments = 0;
  for (int trial = 0; trial < 120; ++trial) {
    const int n = std::vector<int>{31, 32, 33, 40, 63, 64, 65, 100, 129}[trial % 9];
    const double density = std::vector<double>{0.05, 0.15, 0.4}[trial % 3];
    const ConstraintNetwork input = RandomNetwork(rng, n, density, 1 + trial % 2);
    ConstraintNetwork a = input, b = input;
    const std::optional<Clash> ca = scalar.CloseAll(&a);
    const std::optional<Clash> cb = avx2.CloseAll(&b);
    ExpectSameClash(ca, cb);
    ExpectSameNetwork(a, b);
    if (ca) {
      ++clashes;
      ExpectValidClash(b, *cb);
      continue;
    }
    // Narrow some pairs of the closed network one by one, closing after each with a trail.
    const ConstraintNetwork closed = a;
    std::vector<internal::TrailEntry> ta, tb;
    for (int step = 0; step < 10; ++step) {
      const int i = static_cast<int>(rng() % n), j = static_cast<int>(rng() % n);
      const std::vector<Rcc8> relations = a.Get(i, j).relations();
      if (i == j || relations.size() < 2) continue;
      const Rcc8 r = relations[rng() % relations.size()];
      internal::SetTrailed(&a, i, j, r, &ta);
      internal::SetTrailed(&b, i, j, r, &tb);
      const std::optional<Clash> sa = scalar.CloseFrom(&a, i, j, &ta);
      const std::optional<Clash> sb = avx2.CloseFrom(&b, i, j, &tb);
      ExpectSameClash(sa, sb);
      ExpectSameNetwork(a, b);
      ++increments;
      if (sa) break;
    }
    ASSERT_EQ(ta.size(), tb.size());
    for (std::size_t e = 0; e < ta.size(); ++e) {
      EXPECT_EQ(std::make_tuple(ta[e].i, ta[e].k, ta[e].old),
                std::make_tuple(tb[e].i, tb[e].k, tb[e].old));
    }
    internal::Undo(&a, &ta, 0);
    ExpectSameNetwork(a, closed);
  }
  EXPECT_GT(clashes, 10);
  EXPECT_GT(increments, 100);
}

// Complete networks whose labels are all outside Ĥ8: now and then closed yet inconsistent.
ConstraintNetwork HardNetwork(std::mt19937_64& rng, int n) {
  std::vector<Rcc8Set> outside;
  for (int bits = 1; bits < 256; ++bits) {
    if (!InH8(Rcc8Set(static_cast<std::uint8_t>(bits)))) {
      outside.push_back(Rcc8Set(static_cast<std::uint8_t>(bits)));
    }
  }
  ConstraintNetwork net;
  for (int i = 0; i < n; ++i) net.Variable(absl::StrCat("v", i));
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) net.Set(i, j, outside[rng() % outside.size()]);
  }
  return net;
}

// Consistent and Solve against plain backtracking over base relations, on small networks of
// every kind of label, about half of them inconsistent, and on networks that closure alone does
// not refute.
TEST(Networks, ConsistentAndSolveAgreeWithPlainBacktracking) {
  std::mt19937_64 rng(7);
  int consistent = 0, inconsistent = 0, closed_but_inconsistent = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const int n = 6 + trial % 5;
    const ConstraintNetwork input =
        trial % 2 == 0 ? RandomNetwork(rng, n, 0.3 + 0.1 * (trial / 2 % 7), 1 + trial / 2 % 2)
                       : HardNetwork(rng, n);
    const bool expected = ReferenceSolve(input);
    ConstraintNetwork closed = input;
    const bool closes = !AlgebraicClosure(&closed).has_value();
    ConstraintNetwork decided = input;
    ASSERT_EQ(Consistent(&decided), expected) << "trial " << trial;
    if (closes) ExpectSameNetwork(decided, closed);  // left as its closure
    ConstraintNetwork solved = input;
    ASSERT_EQ(Solve(&solved), expected) << "trial " << trial;
    if (!expected) {
      ++inconsistent;
      closed_but_inconsistent += closes;
      if (closes) ExpectSameNetwork(solved, closed);
      continue;
    }
    ++consistent;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        ASSERT_TRUE(solved.Get(i, j).atomic());
        ASSERT_TRUE(solved.Get(i, j).SubsetOf(input.Get(i, j)));
      }
    }
    ConstraintNetwork again = solved;
    EXPECT_FALSE(AlgebraicClosure(&again).has_value());
    ExpectSameNetwork(again, solved);
  }
  EXPECT_GT(consistent, 1000);
  EXPECT_GT(inconsistent, 500);
  EXPECT_GT(closed_but_inconsistent, 5);
}

}  // namespace
}  // namespace qstrr::reasoner
