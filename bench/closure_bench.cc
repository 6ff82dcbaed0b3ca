// Algebraic closure and consistency of RCC-8 networks (issue 4), on the workloads whose figures
// for GQR on this machine the issue gives: a complete atomic network of 1,000 entities from
// random 3D boxes (GQR: 1.5 s), random networks of 1,000 entities with average degree 9.5 and 4
// relations a label (GQR: about 37 ms each), full consistency of such networks with 200 entities
// (GQR: about 160 ms each). GQR cannot be built here (no network), so its figures are quoted.
//
// Measured in the same run, to compare with:
//   *_Previous  the implementation this one replaced, reproduced below: closure one pair at a
//               time with a std::priority_queue and an n x n bitmap allocated per call; Solve by
//               backtracking over base relations, copying the network for every choice.
//   *_Scalar    the current closure with its scalar kernel (what a CPU without AVX2 runs).
// BM_Consistent is the decision alone (search over Ĥ8); BM_Solve adds the atomic scenario.
// Random workloads cycle over fixed seeds (8 for closure, 4 for solving), the same for every
// variant; BM_Solve_Previous takes seconds an instance, hence its fixed 4 iterations.
//
//   build/bin/closure_bench [--benchmark_repetitions=3]
#include <map>
#include <queue>
#include <random>

#include "absl/strings/str_cat.h"
#include "benchmark/benchmark.h"
#include "geometry/relate.h"
#include "geometry/shapes.h"
#include "reasoner/algebra/constraint_network.h"
#include "reasoner/algebra/network_closure.h"

namespace qstrr::reasoner {
namespace {

ConstraintNetwork BoxNetwork(int n) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0, 100), size(1, 20);
  std::vector<geometry::Solid> boxes;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d lo(u(rng), u(rng), u(rng));
    boxes.push_back(*geometry::MakeBox(lo, lo + Eigen::Vector3d(size(rng), size(rng), size(rng))));
  }
  ConstraintNetwork net;
  for (int i = 0; i < n; ++i) net.Variable(absl::StrCat("b", i));
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) net.Set(i, j, *geometry::Relate(boxes[i], boxes[j]));
  }
  return net;
}

ConstraintNetwork RandomNetwork(int n, double degree, int labels, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  ConstraintNetwork net;
  for (int i = 0; i < n; ++i) net.Variable(absl::StrCat("v", i));
  const double p = degree / (n - 1);
  std::bernoulli_distribution edge(p);
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if (!edge(rng)) continue;
      std::uint8_t bits = 0;
      while (__builtin_popcount(bits) < labels) bits |= std::uint8_t(1u << (rng() % 8));
      net.Set(i, j, Rcc8Set(bits));
    }
  }
  return net;
}

// The networks of seeds 1..count, built once for each size.
const std::vector<ConstraintNetwork>& RandomNetworks(int n, int count) {
  static auto* cache = new std::map<std::pair<int, int>, std::vector<ConstraintNetwork>>;
  std::vector<ConstraintNetwork>& nets = (*cache)[{n, count}];
  for (int seed = static_cast<int>(nets.size()) + 1; seed <= count; ++seed) {
    nets.push_back(RandomNetwork(n, 9.5, 4, seed));
  }
  return nets;
}

const ConstraintNetwork& Boxes(int n) {
  static auto* cache = new std::map<int, ConstraintNetwork>;
  auto it = cache->find(n);
  if (it == cache->end()) it = cache->emplace(n, BoxNetwork(n)).first;
  return it->second;
}

// The previous implementation, kept as the baseline.
namespace previous {

std::optional<Clash> Close(ConstraintNetwork* network,
                           const std::vector<std::pair<int, int>>& seeds) {
  ConstraintNetwork& net = *network;
  const int n = net.size();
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

bool SolveClosed(ConstraintNetwork* network) {
  ConstraintNetwork& net = *network;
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
  if (bi < 0) return true;
  for (Rcc8 r : net.Get(bi, bj).relations()) {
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

bool Solve(ConstraintNetwork* network) {
  if (Close(network, {})) return false;
  return SolveClosed(network);
}

}  // namespace previous

enum class Impl { kCurrent, kScalar, kPrevious };

std::optional<Clash> Close(Impl impl, ConstraintNetwork* net) {
  switch (impl) {
    case Impl::kCurrent:
      return AlgebraicClosure(net);
    case Impl::kScalar:
      return internal::ClosureWorkspace(internal::Kernel::kScalar).CloseAll(net);
    case Impl::kPrevious:
      return previous::Close(net, {});
  }
  return std::nullopt;
}

void ClosureAtomicBoxes(benchmark::State& state, Impl impl) {
  const ConstraintNetwork& base = Boxes(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    state.PauseTiming();
    ConstraintNetwork net = base;
    state.ResumeTiming();
    benchmark::DoNotOptimize(Close(impl, &net));
  }
}
void BM_ClosureAtomicBoxes(benchmark::State& state) { ClosureAtomicBoxes(state, Impl::kCurrent); }
void BM_ClosureAtomicBoxes_Scalar(benchmark::State& state) {
  ClosureAtomicBoxes(state, Impl::kScalar);
}
void BM_ClosureAtomicBoxes_Previous(benchmark::State& state) {
  ClosureAtomicBoxes(state, Impl::kPrevious);
}
BENCHMARK(BM_ClosureAtomicBoxes)->Arg(200)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ClosureAtomicBoxes_Scalar)->Arg(200)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ClosureAtomicBoxes_Previous)->Arg(200)->Arg(1000)->Unit(benchmark::kMillisecond);

void ClosureRandom(benchmark::State& state, Impl impl) {
  const std::vector<ConstraintNetwork>& nets = RandomNetworks(static_cast<int>(state.range(0)), 8);
  int closed = 0, total = 0;
  for (auto _ : state) {
    state.PauseTiming();
    ConstraintNetwork net = nets[total % nets.size()];
    state.ResumeTiming();
    closed += !Close(impl, &net).has_value();
    ++total;
  }
  state.counters["closed"] = static_cast<double>(closed) / total;
}
void BM_ClosureRandom(benchmark::State& state) { ClosureRandom(state, Impl::kCurrent); }
void BM_ClosureRandom_Scalar(benchmark::State& state) { ClosureRandom(state, Impl::kScalar); }
void BM_ClosureRandom_Previous(benchmark::State& state) { ClosureRandom(state, Impl::kPrevious); }
BENCHMARK(BM_ClosureRandom)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ClosureRandom_Scalar)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ClosureRandom_Previous)->Arg(1000)->Unit(benchmark::kMillisecond);

void Decide(benchmark::State& state, bool (*decide)(ConstraintNetwork*)) {
  const std::vector<ConstraintNetwork>& nets = RandomNetworks(static_cast<int>(state.range(0)), 4);
  int consistent = 0, total = 0;
  for (auto _ : state) {
    state.PauseTiming();
    ConstraintNetwork net = nets[total % nets.size()];
    state.ResumeTiming();
    consistent += decide(&net);
    ++total;
  }
  state.counters["consistent"] = static_cast<double>(consistent) / total;
}
void BM_Consistent(benchmark::State& state) { Decide(state, Consistent); }
void BM_Solve(benchmark::State& state) { Decide(state, Solve); }
void BM_Solve_Previous(benchmark::State& state) { Decide(state, previous::Solve); }
BENCHMARK(BM_Consistent)->Arg(200)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Solve)->Arg(200)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Solve_Previous)->Arg(200)->Iterations(4)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace qstrr::reasoner

BENCHMARK_MAIN();
