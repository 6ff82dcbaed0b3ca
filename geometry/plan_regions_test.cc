#include "geometry/plan_regions.h"

#include <map>
#include <vector>

#include "gtest/gtest.h"

namespace qstrr::geometry {
namespace {

Polygon2 Rect(double x0, double y0, double x1, double y1) {
  return {{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, {}};
}

TEST(PlanRegions, SubtractIntersectUnite) {
  const Region2 floor{Rect(0, 0, 10, 10)};
  auto left = Subtract(floor, {Rect(2, 2, 4, 4).outer, Rect(3, 3, 5, 5).outer});
  ASSERT_TRUE(left.ok()) << left.status();
  EXPECT_NEAR(Area(*left), 100 - 7, 1e-12);
  auto both = Intersect(floor, {Rect(8, 8, 12, 12)});
  ASSERT_TRUE(both.ok()) << both.status();
  EXPECT_NEAR(Area(*both), 4, 1e-12);
  // Two rooms that share a wall face are one region.
  auto rooms = Unite({{Rect(0, 0, 1, 1)}, {Rect(1, 0, 2, 1)}});
  ASSERT_TRUE(rooms.ok()) << rooms.status();
  ASSERT_EQ(rooms->size(), 1u);
  EXPECT_NEAR(Area(*rooms), 2, 1e-12);
  // A hole stays a hole.
  auto ring = Subtract(floor, {Rect(4, 4, 6, 6).outer});
  ASSERT_TRUE(ring.ok());
  ASSERT_EQ(ring->size(), 1u);
  EXPECT_EQ((*ring)[0].holes.size(), 1u);
}

// A bow tie winds once around its counter-clockwise lobe and once the other way around the
// other: only the first is taken.
TEST(PlanRegions, ARingThatCrossesItselfIsTakenByItsWinding) {
  auto cut = Subtract({Rect(0, 0, 1, 1)}, {{{0, 0}, {1, 1}, {1, 0}, {0, 1}}});
  ASSERT_TRUE(cut.ok()) << cut.status();
  EXPECT_NEAR(Area(*cut), 0.75, 1e-12);
  // A hair's fold in the outer ring of a square changes nothing measurable.
  auto folded =
      Unite({{{{{0, 0}, {2, 0}, {2, 1}, {2 + 1e-12, 1.5}, {2, 1.5 - 1e-12}, {2, 2}, {0, 2}}, {}}}});
  ASSERT_TRUE(folded.ok()) << folded.status();
  EXPECT_NEAR(Area(*folded), 4, 1e-9);
}

// A polygon set's result may come back with a ring that touches itself where a hole meets its
// outer boundary: a square whose ring runs round a diamond hole from a point of its bottom edge.
TEST(PlanRegions, ARingThatTouchesItselfIsSplitWhereItTouches) {
  const Ring2 keyhole{{0, 0}, {2, 0}, {1, 1}, {2, 2}, {3, 1}, {2, 0}, {4, 0}, {4, 4}, {0, 4}};
  auto region = Unite({{{keyhole, {}}}});
  ASSERT_TRUE(region.ok()) << region.status();
  EXPECT_NEAR(Area(*region), 16 - 2, 1e-12);
  auto less = Difference({Rect(-1, -1, 5, 5)}, {{keyhole, {}}});
  ASSERT_TRUE(less.ok()) << less.status();
  EXPECT_NEAR(Area(*less), 36 - 14, 1e-12);
}

TEST(PlanRegions, OverlayLabelsEachFaceWithItsRegions) {
  // Region 2 is region 0 again; region 3 is two halves sharing an edge; region 4 has a hole.
  const std::vector<Region2> regions{
      {Rect(0, 0, 2, 2)},
      {Rect(1, 1, 3, 3)},
      {Rect(0, 0, 2, 2)},
      {Rect(10, 0, 11, 1), Rect(11, 0, 12, 1)},
      {{{{20, 0}, {23, 0}, {23, 3}, {20, 3}}, {{{21, 1}, {22, 1}, {22, 2}, {21, 2}}}}}};
  auto faces = Overlay(regions);
  ASSERT_TRUE(faces.ok()) << faces.status();
  std::map<std::vector<int>, double> area;
  for (const OverlayFace& f : *faces) area[f.regions] += f.area;
  EXPECT_NEAR(area[(std::vector<int>{0, 2})], 3, 1e-12);
  EXPECT_NEAR(area[(std::vector<int>{0, 1, 2})], 1, 1e-12);
  EXPECT_NEAR(area[(std::vector<int>{1})], 3, 1e-12);
  EXPECT_NEAR(area[(std::vector<int>{3})], 2, 1e-12);
  EXPECT_NEAR(area[(std::vector<int>{4})], 8, 1e-12);
  EXPECT_EQ(area.size(), 5u);
}

}  // namespace
}  // namespace qstrr::geometry
