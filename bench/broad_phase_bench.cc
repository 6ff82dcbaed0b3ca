// The broad phase after one pose update: 10,000 static entities (random boxes 0.2-3 m a side in a
// 200 m x 200 m x 20 m building), one of them moved per iteration (Update), then the others whose
// boxes come within a margin of its new box (Candidates). The baseline, in the same run: the
// same moves over a plain array of boxes, each answered by a linear scan over all of them.
//
//   build/bin/broad_phase_bench [--benchmark_filter=...]
//
// Target: under 20 us per iteration (Update + Candidates) for the moved entity.
#include <algorithm>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include "benchmark/benchmark.h"
#include "geometry/mesh.h"
#include "geometry/spatial_index.h"

namespace {

using qstrr::geometry::Aabb;
using qstrr::geometry::SpatialIndex;

constexpr int kEntities = 10000;
constexpr int kMoves = 1 << 14;  // replayed cyclically
const Eigen::Vector3d kVolume(200, 200, 20);

struct Move {
  SpatialIndex::Handle handle;
  Aabb box;  // the entity's box after the move
};

// The same scene for every benchmark: the static boxes, then a walk of moves, each of one random
// entity by up to 0.5 m per axis (a pose update), kept inside the volume.
struct Scene {
  std::vector<Aabb> boxes;
  std::vector<Move> moves;
};

const Scene& TheScene() {
  static const Scene* scene = [] {
    auto* s = new Scene;
    std::mt19937_64 rng(20240611);
    std::uniform_real_distribution<double> size(0.2, 3.0);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int i = 0; i < kEntities; ++i) {
      Eigen::Vector3d extent(size(rng), size(rng), size(rng));
      Eigen::Vector3d lo;
      for (int k = 0; k < 3; ++k) lo[k] = unit(rng) * (kVolume[k] - extent[k]);
      s->boxes.push_back(Aabb{lo, lo + extent});
    }
    std::vector<Aabb> now = s->boxes;
    std::uniform_int_distribution<int> pick(0, kEntities - 1);
    std::uniform_real_distribution<double> step(-0.5, 0.5);
    for (int m = 0; m < kMoves; ++m) {
      int i = pick(rng);
      Eigen::Vector3d d(step(rng), step(rng), step(rng));
      d = d.cwiseMax(-now[i].min).cwiseMin(kVolume - now[i].max);
      now[i] = Aabb{now[i].min + d, now[i].max + d};
      s->moves.push_back(Move{static_cast<SpatialIndex::Handle>(i), now[i]});
    }
    return s;
  }();
  return *scene;
}

std::vector<std::pair<SpatialIndex::Handle, Aabb>> Entries(const Scene& scene) {
  std::vector<std::pair<SpatialIndex::Handle, Aabb>> entries;
  for (int i = 0; i < kEntities; ++i) entries.emplace_back(i, scene.boxes[i]);
  return entries;
}

double MarginOf(const benchmark::State& state) { return state.range(0) / 100.0; }  // cm -> m

// Closed boxes a and b intersect; scalar, out at the first separating axis (most pairs are
// apart in x), which is what a hand-written scan would do.
bool Overlap(const Aabb& a, const Aabb& b) {
  return a.min.x() <= b.max.x() && b.min.x() <= a.max.x() && a.min.y() <= b.max.y() &&
         b.min.y() <= a.max.y() && a.min.z() <= b.max.z() && b.min.z() <= a.max.z();
}

// The baseline: the boxes in an array, the candidates by testing every one.
void BM_BruteForceUpdateCandidates(benchmark::State& state) {
  const Scene& scene = TheScene();
  const double margin = MarginOf(state);
  std::vector<Aabb> boxes = scene.boxes;
  std::vector<SpatialIndex::Handle> out;
  std::size_t m = 0;
  std::int64_t found = 0;
  for (auto _ : state) {
    const Move& move = scene.moves[m++ % kMoves];
    boxes[move.handle] = move.box;
    const Aabb query = move.box.Inflated(margin);
    out.clear();
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      if (i != move.handle && Overlap(boxes[i], query)) out.push_back(i);
    }
    found += out.size();
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["candidates"] = benchmark::Counter(found, benchmark::Counter::kAvgIterations);
}

void BM_IndexUpdateCandidates(benchmark::State& state) {
  const Scene& scene = TheScene();
  const double margin = MarginOf(state);
  SpatialIndex index = *SpatialIndex::Build(Entries(scene));
  std::vector<SpatialIndex::Handle> out;
  std::size_t m = 0;
  std::int64_t found = 0;
  for (auto _ : state) {
    const Move& move = scene.moves[m++ % kMoves];
    if (!index.Update(move.handle, move.box).ok()) state.SkipWithError("Update failed");
    out.clear();
    if (!index.Candidates(move.handle, margin, &out).ok()) state.SkipWithError("Candidates");
    found += out.size();
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["candidates"] = benchmark::Counter(found, benchmark::Counter::kAvgIterations);
}

// The query alone (no tree update), to show what each half costs.
void BM_IndexCandidatesOnly(benchmark::State& state) {
  const Scene& scene = TheScene();
  const double margin = MarginOf(state);
  SpatialIndex index = *SpatialIndex::Build(Entries(scene));
  std::vector<SpatialIndex::Handle> out;
  std::size_t m = 0;
  for (auto _ : state) {
    out.clear();
    if (!index.Candidates(scene.moves[m++ % kMoves].handle, margin, &out).ok()) {
      state.SkipWithError("Candidates");
    }
    benchmark::DoNotOptimize(out.data());
  }
}

// Building the index for all entities: bulk-loaded (packed), and one Insert at a time.
void BM_BuildPacked(benchmark::State& state) {
  const auto entries = Entries(TheScene());
  for (auto _ : state) {
    auto index = SpatialIndex::Build(entries);
    benchmark::DoNotOptimize(index->size());
  }
}

void BM_BuildByInsert(benchmark::State& state) {
  const auto entries = Entries(TheScene());
  for (auto _ : state) {
    SpatialIndex index;
    for (const auto& [h, b] : entries) {
      if (!index.Insert(h, b).ok()) state.SkipWithError("Insert failed");
    }
    benchmark::DoNotOptimize(index.size());
  }
}

// Margins in cm: 0, 10 and 100.
BENCHMARK(BM_BruteForceUpdateCandidates)->Arg(0)->Arg(10)->Arg(100)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_IndexUpdateCandidates)->Arg(0)->Arg(10)->Arg(100)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_IndexCandidatesOnly)->Arg(0)->Arg(10)->Arg(100)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BuildPacked)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BuildByInsert)->Unit(benchmark::kMillisecond);

}  // namespace
