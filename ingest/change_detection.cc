#include "ingest/change_detection.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "absl/strings/str_cat.h"

namespace qstrr::ingest {

uint64_t PointGrid::Key(int64_t x, int64_t y, int64_t z) {
  // 21 bits a coordinate: cells of 1 cm reach +-10 km.
  constexpr int64_t kOffset = int64_t{1} << 20;
  constexpr uint64_t kMask = (uint64_t{1} << 21) - 1;
  return (static_cast<uint64_t>(x + kOffset) & kMask) |
         ((static_cast<uint64_t>(y + kOffset) & kMask) << 21) |
         ((static_cast<uint64_t>(z + kOffset) & kMask) << 42);
}

PointGrid::PointGrid(const std::vector<float>& xyz, float cell) : cell_(cell) {
  const std::size_t n = xyz.size() / 3;
  // Counting sort by cell, one hash lookup a point: number the cells, count, place.
  std::vector<uint32_t> cell_of(n);
  std::vector<uint32_t> counts;
  absl::flat_hash_map<uint64_t, uint32_t> numbers;
  numbers.reserve(n / 8 + 16);
  for (std::size_t i = 0; i < n; ++i) {
    const uint64_t key = Key(CellOf(xyz[3 * i]), CellOf(xyz[3 * i + 1]), CellOf(xyz[3 * i + 2]));
    auto [it, added] = numbers.try_emplace(key, static_cast<uint32_t>(counts.size()));
    if (added) counts.push_back(0);
    ++counts[it->second];
    cell_of[i] = it->second;
  }
  starts_.resize(counts.size() + 1);
  for (std::size_t c = 0; c < counts.size(); ++c) starts_[c + 1] = starts_[c] + counts[c];
  std::vector<uint32_t> next(starts_.begin(), starts_.end() - 1);
  cells_ = std::move(numbers);
  xyz_.resize(3 * n);
  index_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const uint32_t slot = next[cell_of[i]]++;
    std::copy_n(&xyz[3 * i], 3, &xyz_[3 * slot]);
    index_[slot] = static_cast<uint32_t>(i);
  }
}

bool PointGrid::AnyWithin(const float* p, float r) const {
  const int64_t cx = CellOf(p[0]), cy = CellOf(p[1]), cz = CellOf(p[2]);
  const float r2 = r * r;
  auto near = [&](uint64_t key) {
    auto it = cells_.find(key);
    if (it == cells_.end()) return false;
    for (uint32_t i = starts_[it->second]; i < starts_[it->second + 1]; ++i) {
      const float* q = &xyz_[3 * i];
      const float ex = q[0] - p[0], ey = q[1] - p[1], ez = q[2] - p[2];
      if (ex * ex + ey * ey + ez * ez <= r2) return true;
    }
    return false;
  };
  if (near(Key(cx, cy, cz))) return true;  // most unchanged points stop here
  for (int64_t dx = -1; dx <= 1; ++dx) {
    for (int64_t dy = -1; dy <= 1; ++dy) {
      for (int64_t dz = -1; dz <= 1; ++dz) {
        if ((dx || dy || dz) && near(Key(cx + dx, cy + dy, cz + dz))) return true;
      }
    }
  }
  return false;
}

namespace {

int Find(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

}  // namespace

std::vector<ChangeCluster> Cluster(const std::vector<float>& xyz,
                                   const std::vector<uint32_t>& which, float radius,
                                   int min_points) {
  std::vector<float> points;
  points.reserve(3 * which.size());
  for (uint32_t i : which) points.insert(points.end(), &xyz[3 * i], &xyz[3 * i] + 3);
  const PointGrid grid(points, radius);
  std::vector<int> parent(which.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (std::size_t i = 0; i < which.size(); ++i) {
    grid.ForEachWithin(&points[3 * i], radius, [&](uint32_t j) {
      const int a = Find(parent, static_cast<int>(i)), b = Find(parent, static_cast<int>(j));
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    });
  }
  absl::flat_hash_map<int, std::size_t> of_root;
  std::vector<ChangeCluster> clusters;
  for (std::size_t i = 0; i < which.size(); ++i) {
    const int root = Find(parent, static_cast<int>(i));
    auto [it, added] = of_root.try_emplace(root, clusters.size());
    if (added) clusters.emplace_back();
    clusters[it->second].points.push_back(which[i]);
  }
  std::erase_if(clusters, [&](const ChangeCluster& c) {
    return static_cast<int>(c.points.size()) < min_points;
  });
  for (ChangeCluster& c : clusters) {
    double sum[3] = {0, 0, 0};
    for (int k = 0; k < 3; ++k) {
      c.min[k] = std::numeric_limits<float>::max();
      c.max[k] = std::numeric_limits<float>::lowest();
    }
    for (uint32_t i : c.points) {
      for (int k = 0; k < 3; ++k) {
        const float v = xyz[3 * i + k];
        c.min[k] = std::min(c.min[k], v);
        c.max[k] = std::max(c.max[k], v);
        sum[k] += v;
      }
    }
    for (int k = 0; k < 3; ++k) c.centroid[k] = static_cast<float>(sum[k] / c.points.size());
  }
  std::stable_sort(clusters.begin(), clusters.end(),
                   [](const ChangeCluster& a, const ChangeCluster& b) {
                     return a.points.size() > b.points.size();
                   });
  return clusters;
}

absl::StatusOr<ChangeReport> DetectChanges(const PointGrid& reference,
                                           const std::vector<float>& reference_xyz,
                                           const std::vector<float>& scan,
                                           const ChangeOptions& o) {
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!positive(o.radius)) {
    return absl::InvalidArgumentError(absl::StrCat("radius: must be positive, not ", o.radius));
  }
  if (!positive(o.cluster_radius) || !positive(o.coverage_radius) ||
      o.coverage_radius < o.radius) {
    return absl::InvalidArgumentError(
        "cluster_radius and coverage_radius: must be positive, coverage_radius at least radius");
  }
  if (o.min_cluster_points < 1) {
    return absl::InvalidArgumentError("min_cluster_points: must be 1 or more");
  }
  if (reference.cell() < o.radius) {
    return absl::InvalidArgumentError("the reference grid's cells are smaller than the radius");
  }
  const float r = static_cast<float>(o.radius);
  ChangeReport report;
  std::vector<uint32_t> appeared;
  const std::size_t n = scan.size() / 3;
  for (std::size_t i = 0; i < n; ++i) {
    if (!reference.AnyWithin(&scan[3 * i], r)) appeared.push_back(static_cast<uint32_t>(i));
  }
  report.opi_points = static_cast<int64_t>(appeared.size());
  auto too_many = [&](int64_t n) {
    return absl::ResourceExhaustedError(absl::StrCat(
        n, " changed points, more than ", o.max_changed_points,
        ": is the scan aligned with the reference, and the radius right?"));
  };
  if (o.max_changed_points > 0 && report.opi_points > o.max_changed_points) {
    return too_many(report.opi_points);
  }
  report.appeared = Cluster(scan, appeared, static_cast<float>(o.cluster_radius),
                            o.min_cluster_points);
  if (!o.detect_missing) return report;
  // Missing: reference points near the scan's points (seen) but without one within r.
  const PointGrid coverage(scan, static_cast<float>(o.coverage_radius));
  const PointGrid close(scan, r);
  std::vector<uint32_t> missing;
  const std::size_t m = reference_xyz.size() / 3;
  for (std::size_t i = 0; i < m; ++i) {
    const float* p = &reference_xyz[3 * i];
    if (!coverage.AnyWithin(p, static_cast<float>(o.coverage_radius))) continue;  // not seen
    if (!close.AnyWithin(p, r)) missing.push_back(static_cast<uint32_t>(i));
  }
  report.missing_points = static_cast<int64_t>(missing.size());
  if (o.max_changed_points > 0 &&
      report.opi_points + report.missing_points > o.max_changed_points) {
    return too_many(report.opi_points + report.missing_points);
  }
  report.disappeared = Cluster(reference_xyz, missing, static_cast<float>(o.cluster_radius),
                               o.min_cluster_points);
  return report;
}

}  // namespace qstrr::ingest
