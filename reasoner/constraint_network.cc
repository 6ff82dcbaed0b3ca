#include "reasoner/constraint_network.h"

#include <queue>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"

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

namespace {

// Closure revising first the pairs of `seeds` (all non-universal pairs when empty): after one
// pair of a closed network changed, only what follows from it needs revising.
std::optional<Clash> Close(ConstraintNetwork* network,
                           const std::vector<std::pair<int, int>>& seeds) {
  ConstraintNetwork& net = *network;
  const int n = net.size();
  // Pairs (i < j) to revise, most constraining first; `queued` avoids duplicates.
  using Entry = std::pair<int, std::pair<int, int>>;  // (size, (i, j))
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  for (int i = 0; i < n; ++i) {
    if (net.Get(i, i).empty()) return Clash{i, i, i, Rcc8::kEQ, Rcc8::kEQ, Rcc8Set()};
  }
  std::vector<bool> queued(static_cast<std::size_t>(n) * n, false);
  auto push = [&](int i, int j) {
    if (i > j) std::swap(i, j);
    if (i == j || queued[static_cast<std::size_t>(i) * n + j]) return;
    queued[static_cast<std::size_t>(i) * n + j] = true;
    queue.push({net.Get(i, j).size(), {i, j}});
  };
  if (seeds.empty()) {
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        if (!net.Get(i, j).universal()) push(i, j);
      }
    }
  }
  for (const auto& [i, j] : seeds) push(i, j);
  while (!queue.empty()) {
    const auto [i, j] = queue.top().second;
    queue.pop();
    queued[static_cast<std::size_t>(i) * n + j] = false;
    const Rcc8Set ij = net.Get(i, j);
    for (int k = 0; k < n; ++k) {
      if (k == i || k == j) continue;
      // i-j-k: refine i-to-k; k-i-j: refine k-to-j. Rows i and j only (k-to-i and k-to-j are
      // the converses of i-to-k and j-to-k), so that the scan stays in two rows of memory.
      const Rcc8Set ik = net.Get(i, k);
      const Rcc8Set jk = net.Get(j, k);
      const Rcc8Set new_ik = ik & Compose(ij, jk);
      if (new_ik != ik) {
        if (new_ik.empty()) return Clash{i, j, k, ij, jk, ik};
        net.Set(i, k, new_ik);
        push(i, k);
      }
      const Rcc8Set kj = Converse(jk);
      const Rcc8Set new_kj = kj & Compose(Converse(net.Get(i, k)), ij);
      if (new_kj != kj) {
        if (new_kj.empty()) return Clash{k, i, j, net.Get(k, i), ij, kj};
        net.Set(k, j, new_kj);
        push(k, j);
      }
    }
  }
  return std::nullopt;
}

}  // namespace

std::optional<Clash> AlgebraicClosure(ConstraintNetwork* network) { return Close(network, {}); }

namespace {

bool SolveClosed(ConstraintNetwork* network) {
  ConstraintNetwork& net = *network;
  // The pair with the fewest relations above one.
  int bi = -1, bj = -1, best = 9;
  for (int i = 0; i < net.size(); ++i) {
    for (int j = i + 1; j < net.size(); ++j) {
      const int s = net.Get(i, j).size();
      if (s > 1 && s < best) {
        best = s;
        bi = i;
        bj = j;
      }
    }
  }
  if (bi < 0) return true;  // atomic and closed: a consistent scenario
  const Rcc8Set choices = net.Get(bi, bj);
  for (Rcc8 r : choices.relations()) {
    ConstraintNetwork trial = net;
    trial.Set(bi, bj, r);
    if (Close(&trial, {{bi, bj}})) continue;
    if (SolveClosed(&trial)) {
      net = std::move(trial);
      return true;
    }
  }
  return false;
}

bool IsNameChar(char c) {
  return absl::ascii_isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
}

}  // namespace

bool Solve(ConstraintNetwork* network) {
  if (AlgebraicClosure(network)) return false;
  return SolveClosed(network);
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
