#include "reasoner/algebra/network_closure.h"

#include <immintrin.h>

#include <utility>

namespace qstrr::reasoner::internal {
namespace {

// Compose(r, s) = lo[s & 15] | hi[s >> 4] for each r, composition distributing over union: the
// two 16-entry tables that pshufb indexes with the nibbles of 32 labels at once.
struct Nibbles {
  std::array<std::uint8_t, 16> lo, hi;
};

struct Tables {
  std::array<Nibbles, 256> compose;
  std::array<std::uint8_t, 256> converse;
  Tables() {
    for (int r = 0; r < 256; ++r) {
      const Rcc8Set rs(static_cast<std::uint8_t>(r));
      for (int x = 0; x < 16; ++x) {
        compose[r].lo[x] = Compose(rs, Rcc8Set(static_cast<std::uint8_t>(x))).bits();
        compose[r].hi[x] = Compose(rs, Rcc8Set(static_cast<std::uint8_t>(x << 4))).bits();
      }
      converse[r] = Converse(rs).bits();
    }
  }
};

const Tables& T() {
  static const Tables* tables = new Tables;
  return *tables;
}

}  // namespace

bool Avx2Supported() {
  static const bool supported = [] {
    __builtin_cpu_init();  // in case this runs before the constructors that would have
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return supported;
}

void SetTrailed(ConstraintNetwork* network, int i, int j, Rcc8Set s,
                std::vector<TrailEntry>* trail) {
  trail->push_back({i, j, network->Get(i, j).bits()});
  network->Set(i, j, s);
}

void Undo(ConstraintNetwork* network, std::vector<TrailEntry>* trail, std::size_t mark) {
  while (trail->size() > mark) {
    const TrailEntry& e = trail->back();
    network->Set(e.i, e.k, Rcc8Set(e.old));
    trail->pop_back();
  }
}

// Revises row a against row b for a pair whose label a-to-b is `rel`: a-k &= rel o b-k for every
// k but a and b, in increasing k. For a popped pair (i, j) this runs for row i (rel = i-j), then
// for row j (rel = j-i, reading the refined row i): j-k &= (j-i) o (i-k) is the converse of the
// k-j &= (k-i) o (i-j) that the triangle k-i-j gives. Changed labels are written with their
// converses into the columns and queued one at a time, whichever kernel found them.
struct ClosureWorkspace::Pass {
  ClosureWorkspace* ws;
  std::vector<TrailEntry>* trail;
  std::uint8_t* m;
  std::size_t stride;
  int n;
  int a, b;
  std::uint8_t rel;
  bool second;  // the row-j pass, whose clashes are reported as the triangle k-i-j
  std::optional<Clash> clash;

  std::uint8_t* Row(int r) const { return m + static_cast<std::size_t>(r) * stride; }

  // a-k becomes v (a strict subset of it); false on a clash, which is then recorded.
  bool Change(int k, std::uint8_t v) {
    std::uint8_t* ak = Row(a) + k;
    if (v == 0) {
      const Rcc8Set bk(Row(b)[k]), old(*ak);
      if (!second) {
        clash = Clash{a, b, k, Rcc8Set(rel), bk, old};  // a-b o b-k leaves nothing of a-k
      } else {
        // k-b o b-a leaves nothing of k-a.
        const Rcc8Set kb(T().converse[bk.bits()]), ba(T().converse[rel]),
            ka(T().converse[old.bits()]);
        clash = Clash{k, b, a, kb, ba, ka};
      }
      return false;
    }
    if (trail != nullptr) trail->push_back({a, k, *ak});
    *ak = v;
    Row(k)[a] = T().converse[v];
    ws->Push(a, k, __builtin_popcount(v));
    return true;
  }

  bool Scalar() {
    const Nibbles& c = T().compose[rel];
    const std::uint8_t* ra = Row(a);
    const std::uint8_t* rb = Row(b);
    for (int k = 0; k < n; ++k) {
      if (k == a || k == b) continue;
      const std::uint8_t old = ra[k];
      const std::uint8_t v = old & (c.lo[rb[k] & 15] | c.hi[rb[k] >> 4]);
      if (v != old && !Change(k, v)) return false;
    }
    return true;
  }

  // Blocks of 32 from the start of the rows; needs a stride that is a multiple of 32, so that
  // the last block (its lanes from n on masked) stays inside the rows.
  __attribute__((target("avx2"))) bool Avx2() {
    const Nibbles& c = T().compose[rel];
    const __m256i lo =
        _mm256_broadcastsi128_si256(_mm_loadu_si128(reinterpret_cast<const __m128i*>(c.lo.data())));
    const __m256i hi =
        _mm256_broadcastsi128_si256(_mm_loadu_si128(reinterpret_cast<const __m128i*>(c.hi.data())));
    const __m256i nibble = _mm256_set1_epi8(0x0f);
    const std::uint8_t* ra = Row(a);
    const std::uint8_t* rb = Row(b);
    alignas(32) std::uint8_t values[32];
    for (int base = 0; base < n; base += 32) {
      const __m256i ak = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(ra + base));
      const __m256i bk = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(rb + base));
      const __m256i composed = _mm256_or_si256(
          _mm256_shuffle_epi8(lo, _mm256_and_si256(bk, nibble)),
          _mm256_shuffle_epi8(hi, _mm256_and_si256(_mm256_srli_epi16(bk, 4), nibble)));
      const __m256i refined = _mm256_and_si256(ak, composed);
      std::uint32_t changed =
          ~static_cast<std::uint32_t>(_mm256_movemask_epi8(_mm256_cmpeq_epi8(refined, ak)));
      if (changed == 0) continue;
      if (n - base < 32) changed &= (std::uint32_t{1} << (n - base)) - 1;
      if (a >= base && a < base + 32) changed &= ~(std::uint32_t{1} << (a - base));
      if (b >= base && b < base + 32) changed &= ~(std::uint32_t{1} << (b - base));
      if (changed == 0) continue;
      _mm256_store_si256(reinterpret_cast<__m256i*>(values), refined);
      for (; changed != 0; changed &= changed - 1) {
        const int lane = __builtin_ctz(changed);
        if (!Change(base + lane, values[lane])) return false;
      }
    }
    return true;
  }

  bool Run(bool avx2) { return avx2 ? Avx2() : Scalar(); }
};

ClosureWorkspace::ClosureWorkspace(Kernel kernel)
    : avx2_(kernel == Kernel::kAvx2 && Avx2Supported()) {}

void ClosureWorkspace::Prepare(int n) {
  if (n != n_) {
    // Between calls no bit is set, so only the size changes.
    queued_.assign((static_cast<std::size_t>(n) * n + 63) / 64, 0);
    n_ = n;
  }
}

void ClosureWorkspace::Push(int i, int j, int size) {
  if (i > j) std::swap(i, j);
  const std::size_t bit = static_cast<std::size_t>(i) * n_ + j;
  std::uint64_t& word = queued_[bit >> 6];
  const std::uint64_t mask = std::uint64_t{1} << (bit & 63);
  if (i == j || (word & mask) != 0) return;
  word |= mask;
  buckets_[size - 1].push_back({i, j});
  nonempty_ |= 1u << (size - 1);
}

void ClosureWorkspace::ClearQueue() {
  for (int s = 0; s < 8; ++s) {
    for (std::size_t e = heads_[s]; e < buckets_[s].size(); ++e) {
      const std::size_t bit = static_cast<std::size_t>(buckets_[s][e].i) * n_ + buckets_[s][e].j;
      queued_[bit >> 6] &= ~(std::uint64_t{1} << (bit & 63));
    }
    buckets_[s].clear();
    heads_[s] = 0;
  }
  nonempty_ = 0;
}

std::optional<Clash> ClosureWorkspace::CloseAll(ConstraintNetwork* network) {
  const ConstraintNetwork& net = *network;
  const int n = net.size();
  for (int i = 0; i < n; ++i) {
    if (net.Get(i, i).empty()) return Clash{i, i, i, Rcc8::kEQ, Rcc8::kEQ, Rcc8Set()};
  }
  Prepare(n);
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const Rcc8Set s = net.Get(i, j);
      // Constraints that intersect to nothing (A B TPP, A B DC) are a clash of their own.
      if (s.empty()) return Clash{i, j, j, s, Rcc8::kEQ, s};
      if (!s.universal()) Push(i, j, s.size());
    }
  }
  return Run(network, nullptr);
}

std::optional<Clash> ClosureWorkspace::CloseFrom(ConstraintNetwork* network, int i, int j,
                                                 std::vector<TrailEntry>* trail) {
  Prepare(network->size());
  const Rcc8Set s = network->Get(i, j);
  if (s.empty()) return Clash{i, j, j, s, Rcc8::kEQ, s};
  Push(i, j, s.size());
  return Run(network, trail);
}

std::optional<Clash> ClosureWorkspace::Run(ConstraintNetwork* network,
                                           std::vector<TrailEntry>* trail) {
  Pass pass{this, trail, network->m_.data(), network->stride_, network->size(), 0, 0,
            0,    false, std::nullopt};
  const bool avx2 = avx2_ && pass.stride % 32 == 0;
  while (nonempty_ != 0) {
    const int s = __builtin_ctz(nonempty_);
    const Pair p = buckets_[s][heads_[s]++];
    if (heads_[s] == buckets_[s].size()) {
      buckets_[s].clear();
      heads_[s] = 0;
      nonempty_ &= ~(1u << s);
    }
    const std::size_t bit = static_cast<std::size_t>(p.i) * n_ + p.j;
    queued_[bit >> 6] &= ~(std::uint64_t{1} << (bit & 63));
    pass.a = p.i;
    pass.b = p.j;
    pass.rel = network->Get(p.i, p.j).bits();
    pass.second = false;
    if (!pass.Run(avx2)) break;
    pass.a = p.j;
    pass.b = p.i;
    pass.rel = T().converse[pass.rel];
    pass.second = true;
    if (!pass.Run(avx2)) break;
  }
  if (pass.clash) ClearQueue();
  return pass.clash;
}

}  // namespace qstrr::reasoner::internal
