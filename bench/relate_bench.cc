// Relate throughput per shape class, beside the baseline measured in the same run: the plain
// pipeline that runs CGAL's surface intersection test and one exact corefinement on every pair
// whose surfaces meet (inside tests otherwise), with none of Relate's fast paths.
//
//   build/bin/relate_bench [--benchmark_filter=box]
//
// Each benchmark cycles over a fixed set of random pairs (seeded) and reports relations per
// second (items_per_second) on one thread. Targets (issue 3): >= 1,000,000/s for box-box and
// box-frustum; >= 5x the baseline for general meshes.
#include <cmath>
#include <random>
#include <vector>

#include "benchmark/benchmark.h"
#include "geometry/internal/relate_internal.h"
#include "geometry/relate.h"
#include "geometry/shapes.h"

namespace qstrr::geometry {
namespace {

std::mt19937_64& Rng() {
  static std::mt19937_64 rng(2026);
  return rng;
}
double U(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(Rng()); }

Eigen::Vector3d RandomPoint(double extent) {
  return {U(0, extent), U(0, extent), U(0, extent)};
}

Eigen::Quaterniond RandomRotation() {
  Eigen::Quaterniond q(U(-1, 1), U(-1, 1), U(-1, 1), U(-1, 1));
  return q.normalized();
}

// The pairs are placed close together (centres within a few metres) so that every class mixes
// apart, touching, overlapping and nested pairs rather than mostly distant ones.
Solid RandomBox() {
  const Eigen::Vector3d c = RandomPoint(3);
  const Eigen::Vector3d h(U(0.25, 1.5), U(0.25, 1.5), U(0.25, 1.5));
  return *MakeBox(c - h, c + h);
}

Solid RandomFrustum() {
  Pose apex{RandomPoint(3), RandomRotation()};
  return *MakeFrustum(apex, 1.0, 0.75, 0.1, 6);
}

Solid RandomPrism() {
  // An L-shaped room with a square pillar (a hole), on a 0.5 m grid, random storey heights.
  const double x = std::round(U(0, 8)) / 2, y = std::round(U(0, 8)) / 2;
  const double w = 3 + std::round(U(0, 8)) / 2, d = 3 + std::round(U(0, 8)) / 2;
  Polygon2 p;
  p.outer = {{x, y}, {x + w, y}, {x + w, y + d / 2}, {x + w / 2, y + d / 2}, {x + w / 2, y + d},
             {x, y + d}};
  p.holes = {{{x + 0.5, y + 0.5}, {x + 1, y + 0.5}, {x + 1, y + 1}, {x + 0.5, y + 1}}};
  const double z = std::round(U(0, 4)) * 1.5;
  return *MakeExtrudedPolygon({p}, z, z + 3);
}

Solid RandomHull(int n) {
  const Eigen::Vector3d c = RandomPoint(3);
  const double r = U(1, 2);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d d(U(-1, 1), U(-1, 1), U(-1, 1));
    pts.push_back(c + r * d.normalized());
  }
  return *MakeConvexHull(pts);
}

// A torus of 32 x 16 quads (1,024 triangles), randomly rotated and placed: non-convex.
Solid RandomTorus() {
  const int nu = 32, nv = 16;
  const double big = U(1, 1.5), small = U(0.3, 0.6);
  const Eigen::Quaterniond q = RandomRotation();
  const Eigen::Vector3d c = RandomPoint(2.5);
  TriangleMesh m;
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * M_PI * i / nu, v = 2 * M_PI * j / nv;
      const Eigen::Vector3d p((big + small * std::cos(v)) * std::cos(u),
                              (big + small * std::cos(v)) * std::sin(u), small * std::sin(v));
      m.vertices.push_back(q * p + c);
    }
  }
  auto id = [&](int i, int j) { return std::uint32_t(((i + nu) % nu) * nv + (j + nv) % nv); };
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  return *SolidFromMesh(std::move(m));
}

struct Pairs {
  std::vector<Solid> a, b;
};

template <typename MakeA, typename MakeB>
Pairs MakePairs(int n, MakeA make_a, MakeB make_b) {
  Pairs p;
  for (int i = 0; i < n; ++i) {
    p.a.push_back(make_a());
    p.b.push_back(make_b());
  }
  return p;
}

const Pairs& Class(int which) {
  static const std::vector<Pairs>* all = [] {
    auto* v = new std::vector<Pairs>;
    v->push_back(MakePairs(1024, RandomBox, RandomBox));
    v->push_back(MakePairs(1024, RandomBox, RandomFrustum));
    v->push_back(MakePairs(512, RandomPrism, RandomPrism));
    v->push_back(MakePairs(128, [] { return RandomHull(100); }, [] { return RandomHull(100); }));
    v->push_back(MakePairs(32, [] { return RandomHull(1000); }, [] { return RandomHull(1000); }));
    v->push_back(MakePairs(32, RandomTorus, RandomTorus));
    return v;
  }();
  return (*all)[which];
}

const char* const kClassNames[] = {"box_box",  "box_frustum", "prism_prism",
                                   "hull100", "hull1000",    "mesh1k"};

void Count(benchmark::State& state, const Pairs& p, const std::vector<int>& histogram) {
  state.SetItemsProcessed(state.iterations());
  for (Rcc8 r : kAllRcc8) state.counters[std::string(Rcc8Name(r))] = histogram[int(r)];
  (void)p;
}

void BM_Relate(benchmark::State& state) {
  const Pairs& p = Class(state.range(0));
  std::vector<int> histogram(8, 0);
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % p.a.size();
    absl::StatusOr<Rcc8> r = Relate(p.a[k], p.b[k]);
    benchmark::DoNotOptimize(r);
    if (i <= p.a.size()) ++histogram[int(*r)];
  }
  state.SetLabel(kClassNames[state.range(0)]);
  Count(state, p, histogram);
}

void BM_Baseline(benchmark::State& state) {
  const Pairs& p = Class(state.range(0));
  std::vector<int> histogram(8, 0);
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % p.a.size();
    const internal::Surface sa{&p.a[k].mesh(), &p.a[k].component_vertices(), p.a[k].bounds()};
    const internal::Surface sb{&p.b[k].mesh(), &p.b[k].component_vertices(), p.b[k].bounds()};
    absl::StatusOr<Rcc8> r = internal::RelateBaseline(sa, sb);
    benchmark::DoNotOptimize(r);
    if (i <= p.a.size()) ++histogram[int(*r)];
  }
  state.SetLabel(kClassNames[state.range(0)]);
  Count(state, p, histogram);
}

BENCHMARK(BM_Relate)->DenseRange(0, 5)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Baseline)->DenseRange(0, 5)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace qstrr::geometry

BENCHMARK_MAIN();
