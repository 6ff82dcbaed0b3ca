#include "geometry/spatial_index.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <random>
#include <utility>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace qstrr::geometry {
namespace {

using Handle = SpatialIndex::Handle;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::UnorderedElementsAre;

Aabb Box(double x0, double y0, double z0, double x1, double y1, double z1) {
  return Aabb{Eigen::Vector3d(x0, y0, z0), Eigen::Vector3d(x1, y1, z1)};
}

std::vector<Handle> Sorted(std::vector<Handle> v) {
  std::sort(v.begin(), v.end());
  return v;
}

// The reference: every box checked against the query, closed boxes.
std::vector<Handle> BruteForce(const std::map<Handle, Aabb>& boxes, const Aabb& query,
                               Handle skip = std::numeric_limits<Handle>::max()) {
  std::vector<Handle> out;
  for (const auto& [h, b] : boxes) {
    if (h != skip && b.Intersects(query)) out.push_back(h);
  }
  return out;
}

// Random boxes in a 50 m cube. On a grid of 0.5 m (exactly representable) many boxes touch on
// faces, edges and corners, and some are flat or points; off the grid, the general case.
class RandomBoxes {
 public:
  RandomBoxes(std::uint64_t seed, bool on_grid) : rng_(seed), on_grid_(on_grid) {}

  Aabb Next() {
    Eigen::Vector3d lo, size;
    for (int i = 0; i < 3; ++i) {
      if (on_grid_) {
        lo[i] = 0.5 * std::uniform_int_distribution<int>(0, 100)(rng_);
        size[i] = 0.5 * std::uniform_int_distribution<int>(0, 6)(rng_);
      } else {
        lo[i] = std::uniform_real_distribution<double>(0, 50)(rng_);
        size[i] = std::uniform_real_distribution<double>(0, 3)(rng_);
      }
    }
    return Aabb{lo, lo + size};
  }
  Handle NextHandle() { return std::uniform_int_distribution<Handle>()(rng_); }
  double Margin() { return on_grid_ ? 0.5 * std::uniform_int_distribution<int>(0, 2)(rng_) : 0.3; }
  std::mt19937_64& rng() { return rng_; }

 private:
  std::mt19937_64 rng_;
  bool on_grid_;
};

void ExpectMatchesBruteForce(const SpatialIndex& index, const std::map<Handle, Aabb>& boxes,
                             RandomBoxes& gen) {
  ASSERT_EQ(index.size(), boxes.size());
  for (int q = 0; q < 200; ++q) {
    Aabb query = gen.Next();
    std::vector<Handle> got;
    index.Query(query, &got);
    ASSERT_EQ(Sorted(got), BruteForce(boxes, query));
  }
  std::uniform_int_distribution<std::size_t> pick(0, boxes.size() - 1);
  for (int q = 0; q < 200; ++q) {
    auto it = std::next(boxes.begin(), pick(gen.rng()));
    double margin = gen.Margin();
    std::vector<Handle> got;
    ASSERT_TRUE(index.Candidates(it->first, margin, &got).ok());
    ASSERT_EQ(Sorted(got), BruteForce(boxes, it->second.Inflated(margin), it->first));
  }
}

class SpatialIndexRandomTest : public ::testing::TestWithParam<std::pair<std::uint64_t, bool>> {};

TEST_P(SpatialIndexRandomTest, AgreesWithBruteForceThroughInsertUpdateRemove) {
  const auto [seed, on_grid] = GetParam();
  RandomBoxes gen(seed, on_grid);
  std::map<Handle, Aabb> boxes;
  std::vector<std::pair<Handle, Aabb>> bulk;
  while (boxes.size() < 2500) {
    Handle h = gen.NextHandle();
    Aabb b = gen.Next();
    if (boxes.emplace(h, b).second) bulk.emplace_back(h, b);
  }
  absl::StatusOr<SpatialIndex> built = SpatialIndex::Build(bulk);
  ASSERT_TRUE(built.ok()) << built.status();
  SpatialIndex index = std::move(*built);
  while (boxes.size() < 5000) {
    Handle h = gen.NextHandle();
    Aabb b = gen.Next();
    if (boxes.emplace(h, b).second) {
      ASSERT_TRUE(index.Insert(h, b).ok());
    }
  }
  ExpectMatchesBruteForce(index, boxes, gen);

  std::vector<Handle> handles;
  for (const auto& [h, b] : boxes) handles.push_back(h);
  std::shuffle(handles.begin(), handles.end(), gen.rng());
  for (std::size_t i = 0; i < 2000; ++i) {  // Move 2000, one of them twice to the same box.
    Aabb b = gen.Next();
    ASSERT_TRUE(index.Update(handles[i], b).ok());
    boxes[handles[i]] = b;
  }
  ASSERT_TRUE(index.Update(handles[0], boxes[handles[0]]).ok());
  for (std::size_t i = 2000; i < 3000; ++i) {
    ASSERT_TRUE(index.Remove(handles[i]).ok());
    EXPECT_FALSE(index.Contains(handles[i]));
    boxes.erase(handles[i]);
  }
  for (std::size_t i = 2000; i < 2500; ++i) {  // Some come back with new boxes.
    Aabb b = gen.Next();
    ASSERT_TRUE(index.Insert(handles[i], b).ok());
    boxes[handles[i]] = b;
  }
  for (const auto& [h, b] : boxes) ASSERT_TRUE(index.Contains(h));
  ExpectMatchesBruteForce(index, boxes, gen);
}

INSTANTIATE_TEST_SUITE_P(Seeds, SpatialIndexRandomTest,
                         ::testing::Values(std::pair<std::uint64_t, bool>{1, false},
                                           std::pair<std::uint64_t, bool>{2, false},
                                           std::pair<std::uint64_t, bool>{3, false},
                                           std::pair<std::uint64_t, bool>{4, true},
                                           std::pair<std::uint64_t, bool>{5, true},
                                           std::pair<std::uint64_t, bool>{6, true}));

TEST(SpatialIndexTest, TouchingBoxesIntersect) {
  SpatialIndex index;
  ASSERT_TRUE(index.Insert(1, Box(0, 0, 0, 1, 1, 1)).ok());
  ASSERT_TRUE(index.Insert(2, Box(1, 0, 0, 2, 1, 1)).ok());  // shares a face
  ASSERT_TRUE(index.Insert(3, Box(1, 1, 0, 2, 2, 1)).ok());  // shares an edge
  ASSERT_TRUE(index.Insert(4, Box(1, 1, 1, 2, 2, 2)).ok());  // shares a corner
  ASSERT_TRUE(index.Insert(5, Box(std::nextafter(1.0, 2.0), 0, 0, 2, 1, 1)).ok());  // just apart
  std::vector<Handle> got;
  ASSERT_TRUE(index.Candidates(1, 0, &got).ok());
  EXPECT_THAT(got, UnorderedElementsAre(2, 3, 4));
  got.clear();
  index.Query(Box(1, 1, 1, 1, 1, 1), &got);  // a point query at the shared corner
  EXPECT_THAT(got, UnorderedElementsAre(1, 2, 3, 4));
}

TEST(SpatialIndexTest, MarginInflatesTheHandlesBoxOnly) {
  SpatialIndex index;
  ASSERT_TRUE(index.Insert(1, Box(0, 0, 0, 1, 1, 1)).ok());
  ASSERT_TRUE(index.Insert(2, Box(1.5, 0, 0, 2, 1, 1)).ok());   // 0.5 m apart in x
  ASSERT_TRUE(index.Insert(3, Box(0, 0, 1.25, 1, 1, 2)).ok());  // 0.25 m apart in z
  std::vector<Handle> got;
  ASSERT_TRUE(index.Candidates(1, 0.25 - 1e-9, &got).ok());
  EXPECT_THAT(got, IsEmpty());
  ASSERT_TRUE(index.Candidates(1, 0.25, &got).ok());  // touching after inflation counts
  EXPECT_THAT(got, ElementsAre(3));
  got.clear();
  ASSERT_TRUE(index.Candidates(1, 0.5 - 1e-9, &got).ok());
  EXPECT_THAT(got, ElementsAre(3));
  got.clear();
  ASSERT_TRUE(index.Candidates(1, 0.5, &got).ok());
  EXPECT_THAT(got, UnorderedElementsAre(2, 3));
}

TEST(SpatialIndexTest, QueryAndCandidatesAppend) {
  SpatialIndex index;
  ASSERT_TRUE(index.Insert(7, Box(0, 0, 0, 1, 1, 1)).ok());
  ASSERT_TRUE(index.Insert(8, Box(0, 0, 0, 1, 1, 1)).ok());
  std::vector<Handle> got = {42};
  index.Query(Box(0.5, 0.5, 0.5, 0.6, 0.6, 0.6), &got);
  EXPECT_THAT(got, UnorderedElementsAre(42, 7, 8));
  ASSERT_TRUE(index.Candidates(7, 0, &got).ok());
  EXPECT_THAT(got, UnorderedElementsAre(42, 7, 8, 8));
}

TEST(SpatialIndexTest, UpdateMovesTheBox) {
  SpatialIndex index;
  ASSERT_TRUE(index.Insert(1, Box(0, 0, 0, 1, 1, 1)).ok());
  ASSERT_TRUE(index.Update(1, Box(10, 10, 10, 11, 11, 11)).ok());
  std::vector<Handle> got;
  index.Query(Box(0, 0, 0, 1, 1, 1), &got);
  EXPECT_THAT(got, IsEmpty());
  index.Query(Box(10.5, 10.5, 10.5, 10.5, 10.5, 10.5), &got);
  EXPECT_THAT(got, ElementsAre(1));
  EXPECT_EQ(index.size(), 1);
}

TEST(SpatialIndexTest, EmptyOrNonFiniteQueryMatchesNothing) {
  SpatialIndex index;
  ASSERT_TRUE(index.Insert(1, Box(0, 0, 0, 1, 1, 1)).ok());
  std::vector<Handle> got;
  index.Query(Aabb{}, &got);
  index.Query(Box(0, 0, std::nan(""), 1, 1, 1), &got);
  EXPECT_THAT(got, IsEmpty());
}

TEST(SpatialIndexTest, Errors) {
  SpatialIndex index;
  ASSERT_TRUE(index.Insert(1, Box(0, 0, 0, 1, 1, 1)).ok());
  EXPECT_EQ(index.Insert(1, Box(5, 5, 5, 6, 6, 6)).code(), absl::StatusCode::kAlreadyExists);
  EXPECT_EQ(index.Update(2, Box(5, 5, 5, 6, 6, 6)).code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(index.Remove(2).code(), absl::StatusCode::kNotFound);
  std::vector<Handle> got = {9};
  EXPECT_EQ(index.Candidates(2, 0, &got).code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(index.Candidates(1, -0.1, &got).code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(index.Candidates(1, std::nan(""), &got).code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(got, ElementsAre(9));

  const double inf = std::numeric_limits<double>::infinity();
  absl::Status empty = index.Insert(3, Box(0, 2, 0, 1, 1, 1));
  EXPECT_EQ(empty.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(empty.message(), HasSubstr("handle 3"));
  EXPECT_EQ(index.Insert(3, Box(0, 0, 0, inf, 1, 1)).code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(index.Update(1, Aabb{}).code(), absl::StatusCode::kInvalidArgument);
  EXPECT_FALSE(index.Contains(3));
  EXPECT_EQ(index.size(), 1);
  got.clear();
  index.Query(Box(0, 0, 0, 1, 1, 1), &got);  // the failed Update left the box where it was
  EXPECT_THAT(got, ElementsAre(1));

  ASSERT_TRUE(index.Remove(1).ok());
  EXPECT_FALSE(index.Contains(1));
  EXPECT_EQ(index.size(), 0);
}

TEST(SpatialIndexTest, BuildRefusesDuplicatesAndInvalidBoxes) {
  absl::StatusOr<SpatialIndex> dup =
      SpatialIndex::Build({{1, Box(0, 0, 0, 1, 1, 1)}, {1, Box(2, 2, 2, 3, 3, 3)}});
  EXPECT_EQ(dup.status().code(), absl::StatusCode::kAlreadyExists);
  absl::StatusOr<SpatialIndex> bad = SpatialIndex::Build({{1, Box(0, 0, 0, 1, 1, 1)}, {2, {}}});
  EXPECT_EQ(bad.status().code(), absl::StatusCode::kInvalidArgument);
  absl::StatusOr<SpatialIndex> none = SpatialIndex::Build({});
  ASSERT_TRUE(none.ok());
  EXPECT_EQ(none->size(), 0);
}

TEST(SpatialIndexTest, PointAndFlatBoxes) {
  SpatialIndex index;
  ASSERT_TRUE(index.Insert(1, Box(1, 1, 1, 1, 1, 1)).ok());  // a point
  ASSERT_TRUE(index.Insert(2, Box(0, 0, 1, 2, 2, 1)).ok());  // a floor-like flat box
  std::vector<Handle> got;
  ASSERT_TRUE(index.Candidates(1, 0, &got).ok());
  EXPECT_THAT(got, ElementsAre(2));
}

}  // namespace
}  // namespace qstrr::geometry
