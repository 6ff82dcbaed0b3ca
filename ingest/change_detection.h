// Change detection against a reference map (the seed's algorithm, docs/ingest.md): after the
// worker's alignment, every point of a new scan without a reference point within `radius` is
// an OPI point (something appeared). With `detect_missing`, the other way round too: every
// reference point the scan saw the surroundings of (a scan point within `coverage_radius`) but
// without a scan point within `radius` is a missing point (something was taken away); that
// needs a scan about as dense as the reference. Each set is clustered (points within
// `cluster_radius` of each other belong together) into candidate objects; clusters smaller than
// `min_cluster_points` are noise.
//
// Thread safety: PointGrid is immutable after construction; DetectChanges is reentrant.
#ifndef QSTRR_INGEST_CHANGE_DETECTION_H_
#define QSTRR_INGEST_CHANGE_DETECTION_H_

#include <cstdint>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/status/statusor.h"

namespace qstrr::ingest {

// Points (packed x, y, z) bucketed in cubic cells, for radius queries up to the cell size.
class PointGrid {
 public:
  // `cell` > 0; the points are copied in cell order.
  PointGrid(const std::vector<float>& xyz, float cell);

  std::size_t size() const { return xyz_.size() / 3; }
  float cell() const { return cell_; }
  // Whether some point lies within `r` (<= cell) of p.
  bool AnyWithin(const float* p, float r) const;
  // Calls f(index) for each point within `r` (<= cell) of p; `index` is the point's position
  // in the input.
  template <typename F>
  void ForEachWithin(const float* p, float r, F&& f) const;

 private:
  static uint64_t Key(int64_t x, int64_t y, int64_t z);
  int64_t CellOf(float v) const { return static_cast<int64_t>(std::floor(v / cell_)); }

  float cell_;
  std::vector<float> xyz_;               // in cell order
  std::vector<uint32_t> index_;          // input position of each point, in cell order
  absl::flat_hash_map<uint64_t, uint32_t> cells_;  // cell key -> its number
  std::vector<uint32_t> starts_;                    // cell c holds [starts_[c], starts_[c + 1])
};

struct ChangeOptions {
  double radius = 0.1;             // m: a point with a counterpart this close is unchanged
  double cluster_radius = 0.2;     // m
  int min_cluster_points = 10;
  bool detect_missing = false;
  // More changed points than this are RESOURCE_EXHAUSTED, before any clustering (0: no limit).
  int64_t max_changed_points = 0;
  double coverage_radius = 2.0;    // m: reference points farther from every scan point were not seen
};

struct ChangeCluster {
  std::vector<uint32_t> points;  // indices into the scan (appeared) or the reference (missing)
  float min[3], max[3], centroid[3];
};

struct ChangeReport {
  std::vector<ChangeCluster> appeared;
  std::vector<ChangeCluster> disappeared;
  int64_t opi_points = 0;      // scan points without a reference neighbour
  int64_t missing_points = 0;  // seen reference points without a scan neighbour
};

// INVALID_ARGUMENT for radii that are not positive finite numbers (cluster and coverage radii
// at least `radius`) or min_cluster_points < 1. Clusters are sorted by size, largest first.
absl::StatusOr<ChangeReport> DetectChanges(const PointGrid& reference,
                                           const std::vector<float>& reference_xyz,
                                           const std::vector<float>& scan,
                                           const ChangeOptions& options);

// The clusters of the points `which` of `xyz` (single linkage within `radius`), at least
// `min_points` each, largest first.
std::vector<ChangeCluster> Cluster(const std::vector<float>& xyz,
                                   const std::vector<uint32_t>& which, float radius,
                                   int min_points);

template <typename F>
void PointGrid::ForEachWithin(const float* p, float r, F&& f) const {
  const int64_t cx = CellOf(p[0]), cy = CellOf(p[1]), cz = CellOf(p[2]);
  const float r2 = r * r;
  for (int64_t dx = -1; dx <= 1; ++dx) {
    for (int64_t dy = -1; dy <= 1; ++dy) {
      for (int64_t dz = -1; dz <= 1; ++dz) {
        auto it = cells_.find(Key(cx + dx, cy + dy, cz + dz));
        if (it == cells_.end()) continue;
        for (uint32_t i = starts_[it->second]; i < starts_[it->second + 1]; ++i) {
          const float* q = &xyz_[3 * i];
          const float ex = q[0] - p[0], ey = q[1] - p[1], ez = q[2] - p[2];
          if (ex * ex + ey * ey + ez * ez <= r2) f(index_[i]);
        }
      }
    }
  }
}

}  // namespace qstrr::ingest

#endif  // QSTRR_INGEST_CHANGE_DETECTION_H_
