#include "ingest/change_detection.h"

#include <random>

#include "gtest/gtest.h"

namespace qstrr::ingest {
namespace {

// A floor of 10 x 10 m sampled every 5 cm, with a little noise.
std::vector<float> Floor(std::mt19937& rng, float noise) {
  std::uniform_real_distribution<float> jitter(-noise, noise);
  std::vector<float> xyz;
  for (int i = 0; i < 200; ++i) {
    for (int j = 0; j < 200; ++j) xyz.insert(xyz.end(), {i * 0.05f + jitter(rng), j * 0.05f + jitter(rng), jitter(rng)});
  }
  return xyz;
}

// The surface of a box [x, x + s] x [y, y + s] x [0, s], sampled every 5 cm (its five faces
// above the floor).
void AddBox(std::vector<float>* xyz, float x, float y, float s) {
  const int n = static_cast<int>(s / 0.05f);
  for (int a = 0; a <= n; ++a) {
    for (int b = 0; b <= n; ++b) {
      const float u = a * 0.05f, v = b * 0.05f;
      for (const auto& p : {std::array<float, 3>{x + u, y + v, s}, {x, y + u, v + 0.05f},
                            {x + s, y + u, v + 0.05f}, {x + u, y, v + 0.05f}, {x + u, y + s, v + 0.05f}}) {
        xyz->insert(xyz->end(), p.begin(), p.end());
      }
    }
  }
}

TEST(ChangeDetection, FindsWhatWasPutDownAndWhatWasTakenAway) {
  std::mt19937 rng(7);
  std::vector<float> reference = Floor(rng, 0.01f);
  AddBox(&reference, 7, 7, 0.4f);  // a crate that is gone in the scan
  std::vector<float> scan = Floor(rng, 0.01f);
  AddBox(&scan, 2, 3, 0.5f);  // a backpack-sized box put down
  const PointGrid grid(reference, 0.1f);
  ChangeOptions options;
  options.detect_missing = true;
  auto report = DetectChanges(grid, reference, scan, options);
  ASSERT_TRUE(report.ok()) << report.status();
  ASSERT_EQ(report->appeared.size(), 1u);
  const ChangeCluster& box = report->appeared[0];
  EXPECT_NEAR(box.min[0], 2, 0.06);
  EXPECT_NEAR(box.max[0], 2.5, 0.06);
  EXPECT_NEAR(box.max[2], 0.5, 0.06);
  EXPECT_GT(box.min[2], 0.09);  // its bottom row is within 10 cm of the floor: unchanged
  ASSERT_EQ(report->disappeared.size(), 1u);
  EXPECT_NEAR(report->disappeared[0].centroid[0], 7.2, 0.1);
  EXPECT_NEAR(report->disappeared[0].centroid[1], 7.2, 0.1);
  // Without detect_missing only what appeared.
  options.detect_missing = false;
  EXPECT_TRUE(DetectChanges(grid, reference, scan, options)->disappeared.empty());
}

TEST(ChangeDetection, ClustersAreSeparatedAndNoiseDropped) {
  std::vector<float> xyz;
  std::vector<uint32_t> all;
  auto add = [&](float x, float y, float z) {
    all.push_back(static_cast<uint32_t>(xyz.size() / 3));
    xyz.insert(xyz.end(), {x, y, z});
  };
  for (int i = 0; i < 20; ++i) add(i * 0.05f, 0, 0);   // a line of 20 points, 5 cm apart
  for (int i = 0; i < 15; ++i) add(5 + i * 0.05f, 0, 0);  // another, 4 m away
  add(10, 10, 10);  // a stray point
  auto clusters = Cluster(xyz, all, 0.1f, 10);
  ASSERT_EQ(clusters.size(), 2u);
  EXPECT_EQ(clusters[0].points.size(), 20u);
  EXPECT_EQ(clusters[1].points.size(), 15u);
}

TEST(ChangeDetection, BadOptionsAreRefused) {
  const std::vector<float> xyz = {0, 0, 0};
  const PointGrid grid(xyz, 0.1f);
  ChangeOptions o;
  o.radius = -1;
  EXPECT_EQ(DetectChanges(grid, xyz, xyz, o).status().code(), absl::StatusCode::kInvalidArgument);
  o = {};
  o.min_cluster_points = 0;
  EXPECT_EQ(DetectChanges(grid, xyz, xyz, o).status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace qstrr::ingest
