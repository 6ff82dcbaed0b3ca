#include "geometry/visibility.h"

#include <cmath>
#include <vector>

#include "geometry/mass_properties.h"
#include "geometry/relate.h"
#include "geometry/shapes.h"
#include "gtest/gtest.h"

namespace qstrr::geometry {
namespace {

double Volume(const Solid& s) { return ComputeMassProperties(s.mesh(), 1.0).volume; }

// Whether the point lies inside the solid (a tiny cube around it is NTPP).
bool Sees(const Solid& s, const Eigen::Vector3d& p) {
  const Eigen::Vector3d h = Eigen::Vector3d::Constant(1e-3);
  auto r = Relate(s, *MakeBox(p - h, p + h));
  return r.ok() && *r == Rcc8::kNTPPi;
}

// A camera at the origin looking along +x (90 degree fields of view, 0.1 to 10 m) at a wall
// 0.2 m thick at x = 2 with a doorway 1 m wide and 2 m high: it sees everything before the wall,
// the doorway, and beyond it the pyramid framed by the doorway's far edges.
TEST(VisibleVolume, ACameraSeesThroughADoorwayOnly) {
  const Solid frustum = *MakeFrustum(Pose::Identity(), M_PI / 2, M_PI / 2, 0.1, 10);
  const Solid left = *MakeBox({2, -12, -12}, {2.2, -0.5, 12});
  const Solid right = *MakeBox({2, 0.5, -12}, {2.2, 12, 12});
  const Solid top = *MakeBox({2, -0.5, 1}, {2.2, 0.5, 12});
  const Solid bottom = *MakeBox({2, -0.5, -12}, {2.2, 0.5, -1});
  VisibilityStats stats;
  auto visible = VisibleVolume(frustum, Eigen::Vector3d::Zero(), {&left, &right, &top, &bottom},
                               &stats);
  ASSERT_TRUE(visible.ok()) << visible.status();
  ASSERT_TRUE(visible->has_value());
  EXPECT_EQ(stats.occluders_near, 4);
  // Before the wall: the pyramid's cross-section at x is (2x)^2, from 0.1 to 2. In the wall: the
  // doorway's 0.2 x 1 x 2. Beyond: the pyramid through the doorway's far edges at x = 2.2, whose
  // cross-section at x is (x / 2.2)^2 * 1 * 2, to 10.
  const double before = 4.0 / 3 * (8 - 0.001);
  const double doorway = 0.2 * 1 * 2;
  const double beyond = 2 / (2.2 * 2.2) * (1000 - 2.2 * 2.2 * 2.2) / 3;
  EXPECT_NEAR(Volume(**visible), before + doorway + beyond, 1e-6);
  EXPECT_TRUE(Sees(**visible, {1.5, 1.2, 0}));   // before the wall
  EXPECT_TRUE(Sees(**visible, {2.1, 0.4, 0.9}));  // in the doorway
  EXPECT_TRUE(Sees(**visible, {8, 0, 0}));        // through it
  EXPECT_FALSE(Sees(**visible, {8, 3, 0}));       // behind the wall
  EXPECT_FALSE(Sees(**visible, {8, 0, 4}));       // behind the lintel
  // An occluder out of the frustum's box changes nothing; one that closes the doorway leaves
  // what is before the wall.
  const Solid far_away = *MakeBox({50, 50, 50}, {51, 51, 51});
  auto same = VisibleVolume(frustum, Eigen::Vector3d::Zero(), {&far_away});
  ASSERT_TRUE(same.ok() && same->has_value());
  EXPECT_NEAR(Volume(**same), Volume(frustum), 1e-9);
  const Solid door = *MakeBox({2, -0.5, -1}, {2.2, 0.5, 1});
  auto closed = VisibleVolume(frustum, Eigen::Vector3d::Zero(),
                              {&left, &right, &top, &bottom, &door});
  ASSERT_TRUE(closed.ok()) << closed.status();
  ASSERT_TRUE(closed->has_value());
  EXPECT_NEAR(Volume(**closed), before, 1e-6);
}

// A pillar in front of a camera casts its shadow: as a box (a convex occluder: one hull) and as
// a prism of the same footprint (the general path: the hulls of its faces turned to the camera),
// alike. A wall that fills the whole view leaves only what is before it.
TEST(VisibleVolume, APillarsShadowAndAWallThatHidesAll) {
  const Solid frustum = *MakeFrustum(Pose::Identity(), M_PI / 2, M_PI / 2, 0.1, 10);
  const Solid box = *MakeBox({4, -0.5, -20}, {5, 0.5, 20});
  const Solid prism =
      *MakeExtrudedPolygon({Polygon2{{{4, -0.5}, {5, -0.5}, {5, 0.5}, {4, 0.5}}, {}}}, -20, 20);
  for (const Solid* pillar : {&box, &prism}) {
    auto visible = VisibleVolume(frustum, Eigen::Vector3d::Zero(), {pillar});
    ASSERT_TRUE(visible.ok()) << visible.status();
    EXPECT_TRUE(Sees(**visible, {8, 3, 0}));
    EXPECT_FALSE(Sees(**visible, {8, 0, 0}));
    // The shadow's edges at x = 8, from the pillar's front corners (x = 4, y = +-0.5): +-1.
    EXPECT_TRUE(Sees(**visible, {8, 1.05, 0}));
    EXPECT_FALSE(Sees(**visible, {8, 0.95, 0}));
    // The frustum less the shadow (the pillar with it): the rays through its front face, whose
    // cross-section at x from 4 to 10 is x / 4 wide and, the pillar being taller than the view,
    // the frustum's 2x high: the integral of x^2 / 2, (1000 - 64) / 6 = 156.
    const double shadow = 156;
    EXPECT_NEAR(Volume(**visible), Volume(frustum) - shadow, 1e-6);
  }
  const Solid wall = *MakeBox({3, -20, -20}, {3.5, 20, 20});
  auto hidden = VisibleVolume(frustum, Eigen::Vector3d::Zero(), {&wall});
  ASSERT_TRUE(hidden.ok()) << hidden.status();
  EXPECT_NEAR(Volume(**hidden), 4.0 / 3 * (27 - 0.001), 1e-6);
}

}  // namespace
}  // namespace qstrr::geometry
