#include "geometry/section.h"

#include <cmath>
#include <vector>

#include "geometry/plan_regions.h"
#include "geometry/shapes.h"
#include "gtest/gtest.h"

namespace qstrr::geometry {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

bool InRing(const Ring2& ring, const Vector2d& p) {
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Vector2d a = ring[i], b = ring[(i + 1) % ring.size()];
    if ((b - a).x() * (p - a).y() - (b - a).y() * (p - a).x() < 0) return false;  // convex, ccw
  }
  return true;
}

TEST(Section, ABoxIsItsRectangleBetweenItsFaces) {
  const Solid box = *MakeBox({0, 0, 0}, {2, 3, 4});
  auto mid = Section(box, 1.5);
  ASSERT_TRUE(mid.ok()) << mid.status();
  ASSERT_EQ(mid->size(), 1u);
  EXPECT_NEAR(Area(*mid), 6, 1e-12);
  EXPECT_GT(SignedArea((*mid)[0].outer), 0);
  EXPECT_TRUE(Section(box, 0)->empty());  // its bottom face: only touches
  EXPECT_TRUE(Section(box, 4)->empty());
  EXPECT_TRUE(Section(box, -1)->empty());
}

// The general path (triangles cut one by one) against a prism's footprint: a 3 x 3 square with
// a 1 x 1 hole gives one polygon with one hole, of area 8, at any height between its faces.
TEST(Section, AMeshIsCutIntoRingsWithTheirHoles) {
  Polygon2 square{{{0, 0}, {3, 0}, {3, 3}, {0, 3}}, {{{1, 1}, {1, 2}, {2, 2}, {2, 1}}}};
  const Solid prism = *MakeExtrudedPolygon({square}, 0, 2);
  for (double z : {0.5, 1.0, 1.999}) {
    auto cut = SectionOfMesh(prism.mesh(), z);
    ASSERT_TRUE(cut.ok()) << cut.status();
    ASSERT_EQ(cut->size(), 1u) << z;
    EXPECT_EQ((*cut)[0].holes.size(), 1u);
    EXPECT_NEAR(Area(*cut), 8, 1e-9);
    EXPECT_NEAR(Area(*Section(prism, z)), 8, 1e-12);
  }
  EXPECT_TRUE(SectionOfMesh(prism.mesh(), 2)->empty());
  EXPECT_TRUE(SectionOfMesh(prism.mesh(), 0)->empty());
}

// A regular tetrahedron-like pyramid: a square base 2 x 2 at z = 0 and its apex at z = 2; at
// height z its section is a square of side 2 (1 - z / 2).
TEST(Section, AConvexSolidNarrowsAsItRises) {
  const std::vector<Vector3d> pts{{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}, {0, 0, 2}};
  const Solid pyramid = *MakeConvexHull(pts);
  for (double z : {0.25, 1.0, 1.75}) {
    const double side = 2 * (1 - z / 2);
    EXPECT_NEAR(std::abs(SignedArea(ConvexSection(pts, z))), side * side, 1e-12) << z;
    auto general = SectionOfMesh(pyramid.mesh(), z);
    ASSERT_TRUE(general.ok()) << general.status();
    EXPECT_NEAR(Area(*general), side * side, 1e-12) << z;
  }
  EXPECT_TRUE(ConvexSection(pts, 2).empty());
  EXPECT_TRUE(ConvexSection(pts, 0).empty());
}

// A camera at 3 m over a box 1..2 x -0.5..0.5 up to 2 m: on the plane z = 1 the box hides its
// own section and, behind it, what rays through its part above 1 m project to: the box's top
// (at half the way down) lands at twice its distance, [2, 4] x [-1, 1].
TEST(ShadowOnPlane, ABoxBelowTheCameraCastsAFiniteShadow) {
  const Solid box = *MakeBox({1, -0.5, 0}, {2, 0.5, 2});
  const Ring2 shadow = ShadowOnPlane({0, 0, 3}, box.mesh().vertices, 1);
  ASSERT_GE(shadow.size(), 3u);
  EXPECT_GT(SignedArea(shadow), 0);
  EXPECT_NEAR(SignedArea(shadow), 4 + 1.5, 1e-12);  // [2,4]x[-1,1] and the trapezoid before it
  EXPECT_TRUE(InRing(shadow, {3.9, 0.9}));
  EXPECT_FALSE(InRing(shadow, {4.1, 0}));
  EXPECT_FALSE(InRing(shadow, {0.9, 0}));
}

// A pillar up past the camera's height: its shadow goes off to (nearly) infinity. A point of the
// plane is in it exactly when the segment from the camera to it crosses the pillar.
TEST(ShadowOnPlane, APillarUpToTheCeilingHidesAllBehindIt) {
  const Solid pillar = *MakeBox({1, -0.5, 0}, {2, 0.5, 3.5});
  const Vector3d camera(0, 0, 3);
  const Ring2 shadow = ShadowOnPlane(camera, pillar.mesh().vertices, 1);
  ASSERT_GE(shadow.size(), 3u);
  auto crosses = [&](const Vector2d& p) {
    const Vector3d q(p.x(), p.y(), 1);
    for (int i = 1; i < 10000; ++i) {
      const Vector3d x = camera + (q - camera) * (i / 10000.0);
      if (x.x() > 1 && x.x() < 2 && std::abs(x.y()) < 0.5 && x.z() < 3.5) return true;
    }
    return false;
  };
  for (const Vector2d& p : {Vector2d(10, 0), Vector2d(10, 3), Vector2d(10, 6), Vector2d(1.5, 0),
                            Vector2d(0.5, 0), Vector2d(100, 40), Vector2d(100, 60)}) {
    EXPECT_EQ(InRing(shadow, p), crosses(p)) << p.transpose();
  }
}

TEST(ShadowOnPlane, WhatIsAboveTheCameraOrBelowThePlaneHidesNothing) {
  const Vector3d camera(0, 0, 3);
  EXPECT_TRUE(ShadowOnPlane(camera, MakeBox({1, -1, 3.1}, {2, 1, 4})->mesh().vertices, 1).empty());
  EXPECT_TRUE(ShadowOnPlane(camera, MakeBox({1, -1, 0}, {2, 1, 0.9})->mesh().vertices, 1).empty());
}

// The plane through the camera's centre: the occluder's section and its projection far off.
TEST(ShadowOnPlane, ThePlaneThroughTheCentre) {
  const Ring2 shadow =
      ShadowOnPlane({0, 0, 1}, MakeBox({1, -0.5, 0}, {2, 0.5, 2})->mesh().vertices, 1);
  EXPECT_TRUE(InRing(shadow, {50, 0}));
  EXPECT_TRUE(InRing(shadow, {50, 12}));  // within the wedge y <= x / 2 behind the box
  EXPECT_FALSE(InRing(shadow, {50, 26}));
  EXPECT_FALSE(InRing(shadow, {0.5, 0}));
}

TEST(ConvexHull2, DropsInnerAndCollinearPoints) {
  const Ring2 hull = ConvexHull2({{0, 0}, {1, 0}, {2, 0}, {2, 2}, {0, 2}, {1, 1}, {0, 1}});
  EXPECT_EQ(hull.size(), 4u);
  EXPECT_NEAR(SignedArea(hull), 4, 1e-15);
}

}  // namespace
}  // namespace qstrr::geometry
