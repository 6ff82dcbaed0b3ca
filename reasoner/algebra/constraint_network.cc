#include "reasoner/algebra/constraint_network.h"

#include <algorithm>
#include <cassert>
#include <span>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "reasoner/algebra/network_closure.h"
#include "reasoner/algebra/rcc8_horn.h"

namespace qstrr::reasoner {

int ConstraintNetwork::Variable(absl::string_view name) {
  auto it = index_.find(name);
  if (it != index_.end()) return it->second;
  const int i = size();
  names_.emplace_back(name);
  index_.emplace(std::string(name), i);
  Grow();
  return i;
}

std::optional<int> ConstraintNetwork::Find(absl::string_view name) const {
  auto it = index_.find(name);
  if (it == index_.end()) return std::nullopt;
  return it->second;
}

void ConstraintNetwork::Grow() {
  const std::size_t n = names_.size();
  if (n > stride_) {
    // Double the stride so that adding variables one by one stays linear overall.
    const std::size_t stride = std::max<std::size_t>(2 * stride_, 8);
    std::vector<std::uint8_t> m(stride * stride, Rcc8Set::All().bits());
    for (std::size_t i = 0; i + 1 < n; ++i) {
      for (std::size_t j = 0; j + 1 < n; ++j) m[i * stride + j] = m_[i * stride_ + j];
    }
    m_ = std::move(m);
    stride_ = stride;
  }
  m_[Index(static_cast<int>(n) - 1, static_cast<int>(n) - 1)] = Rcc8Set(Rcc8::kEQ).bits();
}

Rcc8Set ConstraintNetwork::Constrain(int i, int j, Rcc8Set s) {
  const Rcc8Set r = Get(i, j) & s;
  Set(i, j, r);
  return r;
}

void ConstraintNetwork::Set(int i, int j, Rcc8Set s) {
  m_[Index(i, j)] = s.bits();
  m_[Index(j, i)] = Converse(s).bits();
}

std::optional<Clash> AlgebraicClosure(ConstraintNetwork* network) {
  internal::ClosureWorkspace workspace;
  return workspace.CloseAll(network);
}

namespace {

using internal::ClosureWorkspace;
using internal::TrailEntry;

// What a search splits a label into: members of Ĥ8 (until every label is one), or base relations
// (until every label is atomic).
enum class Split { kH8, kBase };

// The index-th choice for a label, empty past the last.
Rcc8Set Choice(Split split, Rcc8Set label, int index) {
  if (split == Split::kH8) {
    const std::span<const Rcc8Set> cover = H8Cover(label);
    return index < static_cast<int>(cover.size()) ? cover[index] : Rcc8Set();
  }
  for (std::uint8_t bits = label.bits(); bits != 0; bits &= bits - 1) {
    if (index-- == 0) return Rcc8Set(static_cast<std::uint8_t>(bits & -bits));
  }
  return Rcc8Set();
}

// The pairs whose labels may be outside Ĥ8, so that picking one need not scan the network: those
// outside to start with, and those that a change on the trail took out of it or, undone, brings
// back (its old label). A search narrows few pairs out of Ĥ8, so the list stays short.
class H8Candidates {
 public:
  explicit H8Candidates(const ConstraintNetwork& net)
      : n_(net.size()), listed_(static_cast<std::size_t>(n_) * n_, false) {
    for (int i = 0; i < n_; ++i) {
      for (int j = i + 1; j < n_; ++j) {
        if (!InH8(net.Get(i, j))) Add(i, j);
      }
    }
  }

  // The pair outside Ĥ8 whose label has the fewest relations, then the smallest cover, then the
  // first listed; nullopt when every label is in Ĥ8. Lists what `trail` changed since last time.
  std::optional<std::pair<int, int>> Pick(const ConstraintNetwork& net,
                                          const std::vector<TrailEntry>& trail) {
    scanned_ = std::min(scanned_, trail.size());
    for (; scanned_ < trail.size(); ++scanned_) {
      const TrailEntry& e = trail[scanned_];
      if (!InH8(Rcc8Set(e.old)) || !InH8(net.Get(e.i, e.k))) Add(e.i, e.k);
    }
    std::optional<std::pair<int, int>> best;
    int best_key = 1 << 30;
    for (const auto& [i, j] : pairs_) {
      const Rcc8Set s = net.Get(i, j);
      if (InH8(s)) continue;
      const int key = s.size() * 4 + static_cast<int>(H8Cover(s).size());
      if (key < best_key) {
        best_key = key;
        best = {i, j};
      }
    }
    return best;
  }

 private:
  void Add(int i, int j) {
    if (i > j) std::swap(i, j);
    const std::size_t bit = static_cast<std::size_t>(i) * n_ + j;
    if (listed_[bit]) return;
    listed_[bit] = true;
    pairs_.push_back({i, j});
  }

  int n_;
  std::vector<bool> listed_;
  std::vector<std::pair<int, int>> pairs_;
  std::size_t scanned_ = 0;  // trail entries looked at
};

// The first pair from `from` on (i < j, row by row) that is not atomic; nullopt when none is.
// Labels only shrink as a search goes deeper, so pairs before the deepest choice stay atomic.
std::optional<std::pair<int, int>> PickBase(const ConstraintNetwork& net,
                                            std::pair<int, int> from) {
  for (int i = from.first; i < net.size(); ++i) {
    for (int j = i == from.first ? from.second : i + 1; j < net.size(); ++j) {
      if (!net.Get(i, j).atomic()) return std::make_pair(i, j);
    }
  }
  return std::nullopt;
}

// Depth-first search over the choices of `split`, closing after each; the network must be
// closed to start with. On success the network holds the closed refinement found (its changes
// on `trail`); on failure it is back as it was.
bool Search(ConstraintNetwork* network, ClosureWorkspace* workspace, std::vector<TrailEntry>* trail,
            Split split) {
  struct Frame {
    int i, j;
    Rcc8Set label;  // before the choice
    int next;       // the next choice to try
    std::size_t mark;
  };
  std::vector<Frame> stack;
  std::optional<H8Candidates> candidates;
  if (split == Split::kH8) candidates.emplace(*network);
  while (true) {
    const std::optional<std::pair<int, int>> pick =
        split == Split::kH8
            ? candidates->Pick(*network, *trail)
            : PickBase(*network, stack.empty() ? std::make_pair(0, 1)
                                               : std::make_pair(stack.back().i, stack.back().j));
    if (!pick) return true;
    const auto [i, j] = *pick;
    stack.push_back({i, j, network->Get(i, j), 0, trail->size()});
    // The next choice that closes, backtracking when a pair has none left.
    while (true) {
      if (stack.empty()) return false;
      Frame& f = stack.back();
      internal::Undo(network, trail, f.mark);
      const Rcc8Set choice = Choice(split, f.label, f.next++);
      if (choice.empty()) {
        stack.pop_back();
        continue;
      }
      internal::SetTrailed(network, f.i, f.j, choice, trail);
      if (!workspace->CloseFrom(network, f.i, f.j, trail)) break;
    }
  }
}

bool IsNameChar(char c) {
  return absl::ascii_isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
}

}  // namespace

bool Consistent(ConstraintNetwork* network) {
  ClosureWorkspace workspace;
  if (workspace.CloseAll(network)) return false;
  std::vector<TrailEntry> trail;
  const bool consistent = Search(network, &workspace, &trail, Split::kH8);
  internal::Undo(network, &trail, 0);
  return consistent;
}

bool Solve(ConstraintNetwork* network) {
  ClosureWorkspace workspace;
  if (workspace.CloseAll(network)) return false;
  std::vector<TrailEntry> trail;
  if (!Search(network, &workspace, &trail, Split::kH8)) return false;
  // Closed with every label in Ĥ8, the network is consistent. Narrowing one label to a base
  // relation leaves a network over Ĥ8, consistent when its closure does not clash (and the
  // relation a solution uses does not). So the search over base relations that follows never
  // goes back beyond the pair it is trying.
  if (Search(network, &workspace, &trail, Split::kBase)) return true;
  assert(false && "a closed network over H8 had no atomic refinement");
  internal::Undo(network, &trail, 0);
  return false;
}

absl::StatusOr<ConstraintNetwork> ParseNetwork(absl::string_view text, absl::string_view source) {
  ConstraintNetwork net;
  int line_number = 0;
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    ++line_number;
    if (const std::size_t hash = line.find('#'); hash != absl::string_view::npos) {
      line = line.substr(0, hash);
    }
    std::vector<absl::string_view> tokens =
        absl::StrSplit(line, absl::ByAnyChar(" \t\r"), absl::SkipEmpty());
    if (tokens.empty()) continue;
    auto error = [&](absl::string_view what) {
      return absl::InvalidArgumentError(absl::StrCat(source, ":", line_number, ": ", what));
    };
    if (tokens.size() < 3) {
      return error(absl::StrCat("expected 'A B REL [REL ...]', found ", tokens.size(),
                                tokens.size() == 1 ? " token" : " tokens"));
    }
    for (int k = 0; k < 2; ++k) {
      for (char c : tokens[k]) {
        if (!IsNameChar(c)) {
          return error(
              absl::StrCat("bad name '", tokens[k], "' (letters, digits, '_', '-' and '.' only)"));
        }
      }
    }
    Rcc8Set allowed;
    for (std::size_t k = 2; k < tokens.size(); ++k) {
      std::optional<Rcc8> r = geometry::Rcc8FromName(tokens[k]);
      if (!r) {
        return error(
            absl::StrCat("unknown relation '", tokens[k], "' (DC EC PO EQ TPP TPPi NTPP NTPPi)"));
      }
      allowed = allowed | *r;
    }
    const int a = net.Variable(tokens[0]);
    const int b = net.Variable(tokens[1]);
    // A region is EQ to itself: "A A DC" cannot hold, and closure reports it.
    net.Constrain(a, b, allowed);
  }
  return net;
}

}  // namespace qstrr::reasoner
