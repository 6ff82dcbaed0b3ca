#include "reasoner/algebra/rcc8_algebra.h"

#include <algorithm>
#include <array>
#include <queue>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "boost/graph/adjacency_list.hpp"

namespace qstrr::reasoner {
namespace {

constexpr Rcc8 DC = Rcc8::kDC, EC = Rcc8::kEC, PO = Rcc8::kPO, EQ = Rcc8::kEQ, TPP = Rcc8::kTPP,
               TPPi = Rcc8::kTPPi, NTPP = Rcc8::kNTPP, NTPPi = Rcc8::kNTPPi;
constexpr Rcc8Set kAll = Rcc8Set::All();

// The composition table of base relations, rows A to B, columns B to C, in the order of
// geometry::Rcc8 (DC EC PO EQ TPP TPPi NTPP NTPPi); Randell, Cui and Cohn (1992).
constexpr std::array<std::array<Rcc8Set, 8>, 8> kTable = {{
    // DC o ...
    {{kAll,
      {DC, EC, PO, TPP, NTPP},
      {DC, EC, PO, TPP, NTPP},
      {DC},
      {DC, EC, PO, TPP, NTPP},
      {DC},
      {DC, EC, PO, TPP, NTPP},
      {DC}}},
    // EC o ...
    {{{DC, EC, PO, TPPi, NTPPi},
      {DC, EC, PO, TPP, TPPi, EQ},
      {DC, EC, PO, TPP, NTPP},
      {EC},
      {EC, PO, TPP, NTPP},
      {DC, EC},
      {PO, TPP, NTPP},
      {DC}}},
    // PO o ...
    {{{DC, EC, PO, TPPi, NTPPi},
      {DC, EC, PO, TPPi, NTPPi},
      kAll,
      {PO},
      {PO, TPP, NTPP},
      {DC, EC, PO, TPPi, NTPPi},
      {PO, TPP, NTPP},
      {DC, EC, PO, TPPi, NTPPi}}},
    // EQ o ...
    {{{DC}, {EC}, {PO}, {EQ}, {TPP}, {TPPi}, {NTPP}, {NTPPi}}},
    // TPP o ...
    {{{DC},
      {DC, EC},
      {DC, EC, PO, TPP, NTPP},
      {TPP},
      {TPP, NTPP},
      {DC, EC, PO, TPP, TPPi, EQ},
      {NTPP},
      {DC, EC, PO, TPPi, NTPPi}}},
    // TPPi o ...
    {{{DC, EC, PO, TPPi, NTPPi},
      {EC, PO, TPPi, NTPPi},
      {PO, TPPi, NTPPi},
      {TPPi},
      {PO, TPP, TPPi, EQ},
      {TPPi, NTPPi},
      {PO, TPP, NTPP},
      {NTPPi}}},
    // NTPP o ...
    {{{DC}, {DC}, {DC, EC, PO, TPP, NTPP}, {NTPP}, {NTPP}, {DC, EC, PO, TPP, NTPP}, {NTPP}, kAll}},
    // NTPPi o ...
    {{{DC, EC, PO, TPPi, NTPPi},
      {PO, TPPi, NTPPi},
      {PO, TPPi, NTPPi},
      {NTPPi},
      {PO, TPPi, NTPPi},
      {NTPPi},
      {PO, TPP, TPPi, NTPP, NTPPi, EQ},
      {NTPPi}}},
}};

// Compositions of all pairs of sets, built once from the table: 64 KiB, one lookup per pair.
struct ComposeCache {
  std::array<std::array<Rcc8Set, 256>, 256> sets;
  ComposeCache() {
    for (int r = 0; r < 256; ++r) {
      for (int s = 0; s < 256; ++s) {
        std::uint8_t out = 0;
        for (int i = 0; i < 8; ++i) {
          if (!(r & (1 << i))) continue;
          for (int j = 0; j < 8; ++j) {
            if (s & (1 << j)) out |= kTable[i][j].bits();
          }
        }
        sets[r][s] = Rcc8Set(out);
      }
    }
  }
};

const ComposeCache& Cache() {
  static const ComposeCache* cache = new ComposeCache;
  return *cache;
}

// DESIGN.md: DC-EC, EC-PO, PO-TPP, PO-TPPi, PO-EQ, TPP-NTPP, TPP-EQ, TPPi-NTPPi, TPPi-EQ, NTPP-EQ,
// NTPPi-EQ.
constexpr std::array<std::pair<Rcc8, Rcc8>, 11> kNeighbourhood = {{{DC, EC},
                                                                   {EC, PO},
                                                                   {PO, TPP},
                                                                   {PO, TPPi},
                                                                   {PO, EQ},
                                                                   {TPP, NTPP},
                                                                   {TPP, EQ},
                                                                   {TPPi, NTPPi},
                                                                   {TPPi, EQ},
                                                                   {NTPP, EQ},
                                                                   {NTPPi, EQ}}};

using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS>;

const Graph& NeighbourhoodGraph() {
  static const Graph* graph = [] {
    auto* g = new Graph(8);
    for (const auto& [a, b] : kNeighbourhood) {
      boost::add_edge(static_cast<int>(a), static_cast<int>(b), *g);
    }
    return g;
  }();
  return *graph;
}

}  // namespace

std::vector<Rcc8> Rcc8Set::relations() const {
  std::vector<Rcc8> out;
  for (Rcc8 r : geometry::kAllRcc8) {
    if (contains(r)) out.push_back(r);
  }
  return out;
}

Rcc8Set Converse(Rcc8Set s) {
  static const std::array<std::uint8_t, 256>* table = [] {
    auto* t = new std::array<std::uint8_t, 256>;
    for (int bits = 0; bits < 256; ++bits) {
      std::uint8_t out = 0;
      for (Rcc8 r : Rcc8Set(static_cast<std::uint8_t>(bits)).relations()) {
        out |= Rcc8Set::Bit(geometry::Converse(r));
      }
      (*t)[bits] = out;
    }
    return t;
  }();
  return Rcc8Set((*table)[s.bits()]);
}

Rcc8Set Compose(Rcc8Set r, Rcc8Set s) { return Cache().sets[r.bits()][s.bits()]; }

std::string ToString(Rcc8Set s) {
  return absl::StrCat(
      "{",
      absl::StrJoin(s.relations(), ", ",
                    [](std::string* out, Rcc8 r) { absl::StrAppend(out, geometry::Rcc8Name(r)); }),
      "}");
}

absl::StatusOr<Rcc8Set> NamedRcc8Set(const ontology::Ontology& ontology, absl::string_view name) {
  const ontology::RelationType* type = ontology.FindRelationType(name);
  if (type == nullptr) {
    return absl::InvalidArgumentError(absl::StrCat("unknown relation '", name, "'"));
  }
  Rcc8Set set;
  for (Rcc8 r : geometry::kAllRcc8) {
    if (ontology.Specializes(geometry::Rcc8Name(r), name)) set = set | r;
  }
  if (set.empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat("'", name, "' is not a topological relation (no RCC-8 relation is one)"));
  }
  return set;
}

Rcc8Set Neighbours(Rcc8 r) {
  Rcc8Set out;
  for (const auto& [a, b] : kNeighbourhood) {
    if (a == r) out = out | b;
    if (b == r) out = out | a;
  }
  return out;
}

std::vector<Rcc8> TransitionPath(Rcc8 from, Rcc8 to) {
  const Graph& g = NeighbourhoodGraph();
  std::vector<int> predecessor(8, -1);
  predecessor[static_cast<int>(from)] = static_cast<int>(from);
  // Breadth-first search, recording the tree; neighbours in the order of kAllRcc8 but EQ last,
  // so that ties avoid passing through equality, then go to the earlier relation.
  std::queue<int> queue;
  queue.push(static_cast<int>(from));
  while (!queue.empty()) {
    const int v = queue.front();
    queue.pop();
    std::vector<int> next;
    for (auto [e, end] = boost::out_edges(v, g); e != end; ++e) {
      next.push_back(static_cast<int>(boost::target(*e, g)));
    }
    std::sort(next.begin(), next.end(), [](int x, int y) {
      const int eq = static_cast<int>(Rcc8::kEQ);
      return std::make_pair(x == eq, x) < std::make_pair(y == eq, y);
    });
    for (int w : next) {
      if (predecessor[w] >= 0) continue;
      predecessor[w] = v;
      queue.push(w);
    }
  }
  std::vector<Rcc8> path{to};
  for (int v = static_cast<int>(to); v != static_cast<int>(from); v = predecessor[v]) {
    path.push_back(static_cast<Rcc8>(predecessor[v]));
  }
  std::reverse(path.begin(), path.end());
  return path;
}

}  // namespace qstrr::reasoner
