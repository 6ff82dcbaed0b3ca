#include "ingest/segment.h"

#include <random>

#include "gtest/gtest.h"

namespace qstrr::ingest {
namespace {

// A room of 6 x 4 x 3 m sampled every 5 cm on its floor, ceiling and four walls, with 5 mm of
// noise; the sensor in the middle at 1.5 m.
std::vector<float> Room() {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> noise(-0.005f, 0.005f);
  std::vector<float> xyz;
  auto add = [&](float x, float y, float z) {
    xyz.insert(xyz.end(), {x + noise(rng), y + noise(rng), z + noise(rng)});
  };
  for (float x = 0; x <= 6; x += 0.05f) {
    for (float y = 0; y <= 4; y += 0.05f) {
      add(x, y, 0);
      add(x, y, 3);
    }
    for (float z = 0.05f; z < 3; z += 0.05f) {
      add(x, 0, z);
      add(x, 4, z);
    }
  }
  for (float y = 0.05f; y < 4; y += 0.05f) {
    for (float z = 0.05f; z < 3; z += 0.05f) {
      add(0, y, z);
      add(6, y, z);
    }
  }
  return xyz;
}

TEST(Segment, ARoomHasItsFloorCeilingAndFourWalls) {
  auto seg = SegmentCloud(Room(), {}, {3, 2, 1.5}, {});
  ASSERT_TRUE(seg.ok()) << seg.status();
  std::vector<std::string> kinds;
  for (const Segment& s : seg->segments) kinds.push_back(s.concept_name);
  EXPECT_EQ(kinds, (std::vector<std::string>{"Floor", "Ceiling", "Wall", "Wall", "Wall", "Wall"}));
  EXPECT_GT(seg->segments[0].normal.z(), 0.99);   // up
  EXPECT_LT(seg->segments[1].normal.z(), -0.99);  // down
  auto has = [&](int a, int b, const std::string& r) {
    for (const auto& x : seg->relations) {
      if (x.relation == r && ((x.a == a && x.b == b) || (r != "above" && x.a == b && x.b == a))) {
        return true;
      }
    }
    return false;
  };
  EXPECT_TRUE(has(0, 1, "parallel"));
  EXPECT_TRUE(has(1, 0, "above"));  // the ceiling above the floor
  for (int w = 2; w < 6; ++w) {
    EXPECT_TRUE(has(0, w, "orthogonal")) << w;
    EXPECT_TRUE(has(1, w, "orthogonal")) << w;
  }
}

TEST(Segment, NormalsOfZeroLengthAreEstimated) {
  const std::vector<float> xyz = Room();
  const std::vector<float> zero(xyz.size(), 0.0f);
  auto seg = SegmentCloud(xyz, zero, {3, 2, 1.5}, {});
  ASSERT_TRUE(seg.ok()) << seg.status();
  EXPECT_EQ(seg->segments.size(), 6u);
}

TEST(Segment, BadOptionsAreRefused) {
  SegmentOptions o;
  o.planes.max_distance = 0;
  EXPECT_EQ(SegmentCloud(Room(), {}, {3, 2, 1.5}, o).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(SegmentCloud({0, 0, 0, 1, 1, 1}, {}, {0, 0, 0}, {}).status().code(),
            absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace qstrr::ingest
