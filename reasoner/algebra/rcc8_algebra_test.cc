#include "reasoner/algebra/rcc8_algebra.h"

#include <random>

#include "geometry/relate.h"
#include "geometry/shapes.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "reasoner/test_ontology.h"

namespace qstrr::reasoner {
namespace {

using geometry::kAllRcc8;
using ::testing::ElementsAre;

constexpr Rcc8 DC = Rcc8::kDC, EC = Rcc8::kEC, PO = Rcc8::kPO, EQ = Rcc8::kEQ, TPP = Rcc8::kTPP,
               TPPi = Rcc8::kTPPi, NTPP = Rcc8::kNTPP, NTPPi = Rcc8::kNTPPi;

TEST(Rcc8Set, SetOperations) {
  const Rcc8Set dr{DC, EC};
  EXPECT_TRUE(dr.contains(DC));
  EXPECT_FALSE(dr.contains(PO));
  EXPECT_EQ(dr.size(), 2);
  EXPECT_FALSE(dr.atomic());
  EXPECT_TRUE(Rcc8Set(PO).atomic());
  EXPECT_EQ(dr | PO, (Rcc8Set{DC, EC, PO}));
  EXPECT_EQ(dr & (Rcc8Set{EC, PO}), Rcc8Set(EC));
  EXPECT_TRUE((dr & Rcc8Set(PO)).empty());
  EXPECT_TRUE(Rcc8Set::All().universal());
  EXPECT_TRUE(dr.SubsetOf(Rcc8Set::All()));
  EXPECT_EQ(ToString(dr), "{DC, EC}");
  EXPECT_EQ(ToString(Rcc8Set()), "{}");
  EXPECT_EQ(Converse(Rcc8Set{TPP, NTPPi, PO}), (Rcc8Set{TPPi, NTPP, PO}));
}

TEST(Composition, EqIsTheIdentity) {
  for (Rcc8 r : kAllRcc8) {
    EXPECT_EQ(Compose(EQ, r), Rcc8Set(r)) << geometry::Rcc8Name(r);
    EXPECT_EQ(Compose(r, EQ), Rcc8Set(r)) << geometry::Rcc8Name(r);
  }
}

TEST(Composition, ConverseOfACompositionIsTheReversedCompositionOfConverses) {
  for (int r = 0; r < 256; r += 7) {
    for (int s = 0; s < 256; s += 5) {
      EXPECT_EQ(Converse(Compose(Rcc8Set(r), Rcc8Set(s))),
                Compose(Converse(Rcc8Set(s)), Converse(Rcc8Set(r))))
          << r << " " << s;
    }
  }
}

TEST(Composition, DistributesOverUnionAndHoldsTheLiteratureEntries) {
  EXPECT_EQ(Compose(Rcc8Set{DC, EC}, Rcc8Set(TPPi)), (Rcc8Set{DC, EC}));
  EXPECT_EQ(Compose(TPP, TPP), (Rcc8Set{TPP, NTPP}));
  EXPECT_EQ(Compose(NTPP, NTPPi), Rcc8Set::All());
  EXPECT_EQ(Compose(NTPPi, NTPP), (Rcc8Set{PO, EQ, TPP, TPPi, NTPP, NTPPi}));
  EXPECT_EQ(Compose(EC, EC), (Rcc8Set{DC, EC, PO, EQ, TPP, TPPi}));
  EXPECT_EQ(Compose(EC, NTPP), (Rcc8Set{PO, TPP, NTPP}));
  EXPECT_EQ(Compose(TPPi, TPP), (Rcc8Set{PO, EQ, TPP, TPPi}));
  EXPECT_TRUE(Compose(Rcc8Set(), Rcc8Set::All()).empty());
  for (Rcc8 r : kAllRcc8) {
    for (Rcc8 s : kAllRcc8) EXPECT_FALSE(Compose(r, s).empty());
  }
}

// Real configurations never violate the table: three random boxes on a small grid, related
// exactly by geometry (touching cases included), R(a, c) is in R(a, b) o R(b, c). And many
// entries are met by some triple (boxes cannot realize every entry).
TEST(Composition, NeverViolatedByRandomBoxes) {
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<int> coord(0, 6);
  std::vector<geometry::Solid> boxes;
  for (int i = 0; i < 100; ++i) {
    Eigen::Vector3d lo, hi;
    for (int k = 0; k < 3; ++k) {
      int a = coord(rng), b = coord(rng);
      while (a == b) b = coord(rng);
      lo[k] = std::min(a, b);
      hi[k] = std::max(a, b);
    }
    boxes.push_back(*geometry::MakeBox(lo, hi));
  }
  std::vector<std::vector<Rcc8>> rel(boxes.size(), std::vector<Rcc8>(boxes.size()));
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    for (std::size_t j = 0; j < boxes.size(); ++j)
      rel[i][j] = *geometry::Relate(boxes[i], boxes[j]);
  }
  std::array<std::array<Rcc8Set, 8>, 8> met{};
  for (std::size_t a = 0; a < boxes.size(); ++a) {
    for (std::size_t b = 0; b < boxes.size(); ++b) {
      for (std::size_t c = 0; c < boxes.size(); ++c) {
        const Rcc8 r = rel[a][b], s = rel[b][c], t = rel[a][c];
        ASSERT_TRUE(Compose(r, s).contains(t))
            << geometry::Rcc8Name(r) << " o " << geometry::Rcc8Name(s) << " gave "
            << geometry::Rcc8Name(t) << " (boxes " << a << " " << b << " " << c << ")";
        auto& m = met[static_cast<int>(r)][static_cast<int>(s)];
        m = m | t;
      }
    }
  }
  int entries = 0, filled = 0;
  for (Rcc8 r : kAllRcc8) {
    for (Rcc8 s : kAllRcc8) {
      entries += Compose(r, s).size();
      filled += met[static_cast<int>(r)][static_cast<int>(s)].size();
    }
  }
  EXPECT_GT(filled, entries / 2) << filled << " of " << entries;
}

TEST(Neighbourhood, IsSymmetricAndPathsStepAlongIt) {
  for (Rcc8 r : kAllRcc8) {
    EXPECT_FALSE(Neighbours(r).contains(r));
    for (Rcc8 s : Neighbours(r).relations()) EXPECT_TRUE(Neighbours(s).contains(r));
    for (Rcc8 s : kAllRcc8) {
      const std::vector<Rcc8> path = TransitionPath(r, s);
      ASSERT_FALSE(path.empty());
      EXPECT_EQ(path.front(), r);
      EXPECT_EQ(path.back(), s);
      for (std::size_t k = 1; k < path.size(); ++k) {
        EXPECT_TRUE(Neighbours(path[k - 1]).contains(path[k]));
      }
      EXPECT_EQ(path.size(), TransitionPath(s, r).size());
    }
  }
  EXPECT_THAT(TransitionPath(DC, PO), ElementsAre(DC, EC, PO));
  EXPECT_THAT(TransitionPath(PO, DC), ElementsAre(PO, EC, DC));
  EXPECT_THAT(TransitionPath(DC, NTPP), ElementsAre(DC, EC, PO, TPP, NTPP));
  EXPECT_THAT(TransitionPath(NTPP, NTPPi), ElementsAre(NTPP, EQ, NTPPi));
  EXPECT_THAT(TransitionPath(EC, EC), ElementsAre(EC));
}

TEST(NamedRcc8Set, FollowsTheOntologysHierarchy) {
  const ontology::Ontology o = DefaultOntologyForTests();
  EXPECT_EQ(*NamedRcc8Set(o, "P"), (Rcc8Set{EQ, TPP, NTPP}));
  EXPECT_EQ(*NamedRcc8Set(o, "PP"), (Rcc8Set{TPP, NTPP}));
  EXPECT_EQ(*NamedRcc8Set(o, "Pi"), (Rcc8Set{EQ, TPPi, NTPPi}));
  EXPECT_EQ(*NamedRcc8Set(o, "O"), (Rcc8Set{PO, EQ, TPP, TPPi, NTPP, NTPPi}));
  EXPECT_EQ(*NamedRcc8Set(o, "C"), (Rcc8Set{EC, PO, EQ, TPP, TPPi, NTPP, NTPPi}));
  EXPECT_EQ(*NamedRcc8Set(o, "DR"), (Rcc8Set{DC, EC}));
  EXPECT_EQ(*NamedRcc8Set(o, "TPPi"), Rcc8Set(TPPi));
  EXPECT_FALSE(NamedRcc8Set(o, "Unicorn").ok());
  EXPECT_FALSE(NamedRcc8Set(o, "above").ok());
}

}  // namespace
}  // namespace qstrr::reasoner
