#include "reasoner/algebra/rcc8_horn.h"

#include <algorithm>
#include <array>
#include <vector>

namespace qstrr::reasoner {
namespace {

constexpr Rcc8 PO = Rcc8::kPO, EQ = Rcc8::kEQ, TPP = Rcc8::kTPP, TPPi = Rcc8::kTPPi,
               NTPP = Rcc8::kNTPP, NTPPi = Rcc8::kNTPPi;

// Renz and Nebel define Ĥ8 by the relations it leaves out. Equivalently, a set is outside Ĥ8
// when it holds EQ and NTPP but not TPP, or EQ and NTPPi but not TPPi, or, without PO, one of
// TPP and NTPP together with one of TPPi and NTPPi. (This gives the 148 sets GQR ships as
// data/rcc8/calculus/hornalg, and the tests check the closure properties.)
constexpr bool ComputeInH8(Rcc8Set s) {
  if (s.contains(EQ) && s.contains(NTPP) && !s.contains(TPP)) return false;
  if (s.contains(EQ) && s.contains(NTPPi) && !s.contains(TPPi)) return false;
  const bool part = s.contains(TPP) || s.contains(NTPP);
  const bool part_inverse = s.contains(TPPi) || s.contains(NTPPi);
  return s.contains(PO) || !part || !part_inverse;
}

struct Cover {
  int size = 0;
  std::array<Rcc8Set, 3> parts;
};

// The better of two covers of one set: fewer parts, then more relations in all (larger parts
// leave a search more room before it has to backtrack), then the first found.
bool Better(const Cover& a, const Cover& b) {
  if (a.size != b.size) return a.size < b.size;
  auto total = [](const Cover& c) {
    int t = 0;
    for (int p = 0; p < c.size; ++p) t += c.parts[p].size();
    return t;
  };
  return total(a) > total(b);
}

struct CoverTable {
  std::array<Cover, 256> covers;
  CoverTable() {
    for (int bits = 1; bits < 256; ++bits) {
      const Rcc8Set s(static_cast<std::uint8_t>(bits));
      Cover& best = covers[bits];
      if (ComputeInH8(s)) {
        best = {1, {s}};
        continue;
      }
      std::vector<Rcc8Set> subsets;  // the non-empty members of Ĥ8 inside s
      for (int sub = bits; sub > 0; sub = (sub - 1) & bits) {
        const Rcc8Set member(static_cast<std::uint8_t>(sub));
        if (ComputeInH8(member)) subsets.push_back(member);
      }
      const std::size_t m = subsets.size();
      for (std::size_t a = 0; a < m; ++a) {
        for (std::size_t b = a + 1; b < m; ++b) {
          if ((subsets[a] | subsets[b]) == s) {
            const Cover c{2, {subsets[a], subsets[b]}};
            if (best.size == 0 || Better(c, best)) best = c;
          }
        }
      }
      if (best.size > 0) continue;
      for (std::size_t a = 0; a < m; ++a) {
        for (std::size_t b = a + 1; b < m; ++b) {
          for (std::size_t c = b + 1; c < m; ++c) {
            if ((subsets[a] | subsets[b] | subsets[c]) == s) {
              const Cover cover{3, {subsets[a], subsets[b], subsets[c]}};
              if (best.size == 0 || Better(cover, best)) best = cover;
            }
          }
        }
      }
    }
    for (Cover& c : covers) {
      std::stable_sort(c.parts.begin(), c.parts.begin() + c.size,
                       [](Rcc8Set x, Rcc8Set y) { return x.size() > y.size(); });
    }
  }
};

const CoverTable& Covers() {
  static const CoverTable* table = new CoverTable;
  return *table;
}

}  // namespace

bool InH8(Rcc8Set s) {
  static constexpr std::array<bool, 256> kTable = [] {
    std::array<bool, 256> t{};
    for (int bits = 0; bits < 256; ++bits) t[bits] = ComputeInH8(Rcc8Set(std::uint8_t(bits)));
    return t;
  }();
  return kTable[s.bits()];
}

std::span<const Rcc8Set> H8Cover(Rcc8Set s) {
  const Cover& c = Covers().covers[s.bits()];
  return std::span<const Rcc8Set>(c.parts.data(), c.size);
}

}  // namespace qstrr::reasoner
