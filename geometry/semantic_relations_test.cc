#include "geometry/semantic_relations.h"

#include <cmath>

#include "Eigen/Geometry"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace qstrr::geometry {
namespace {

using ::testing::HasSubstr;

constexpr double kPi = 3.14159265358979323846;
constexpr double kTol = kDefaultLengthTolerance;
constexpr double kAngleTol = kDefaultAngleTolerance;
// How far each case sits from its boundary: well below either tolerance, well above rounding.
constexpr double kEps = 1e-6;

// A closed cuboid [lo, hi], then moved by `pose` (rotation about the cuboid's centre, then
// translation).
TriangleMesh Cuboid(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                    const Eigen::Matrix3d& rotation = Eigen::Matrix3d::Identity(),
                    const Eigen::Vector3d& translation = Eigen::Vector3d::Zero()) {
  TriangleMesh m;
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  for (int i = 0; i < 8; ++i) {
    Eigen::Vector3d p((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(),
                      (i & 4) ? hi.z() : lo.z());
    m.vertices.push_back(rotation * (p - centre) + centre + translation);
  }
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

TriangleMesh Cuboid(double x0, double y0, double z0, double x1, double y1, double z1) {
  return Cuboid(Eigen::Vector3d(x0, y0, z0), Eigen::Vector3d(x1, y1, z1));
}

Eigen::Matrix3d About(const Eigen::Vector3d& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

// A wall 4 m long, 0.2 m thick, 3 m high, turned `angle` about z, its normal then at `angle`
// from the y axis.
TriangleMesh Wall(double angle, const Eigen::Vector3d& at = Eigen::Vector3d::Zero()) {
  return Cuboid(Eigen::Vector3d(-2, -0.1, 0), Eigen::Vector3d(2, 0.1, 3),
                About(Eigen::Vector3d::UnitZ(), angle), at);
}

// B: a 2 m x 2 m x 1 m table-like block; A above it, as far down as `a_bottom`, overlapping
// B's footprint by `overlap_x` and `overlap_y`.
struct AboveCase {
  double a_bottom;
  double overlap_x;
  double overlap_y;
  bool above;
};

class AboveTest : public ::testing::TestWithParam<AboveCase> {};

TEST_P(AboveTest, BothSidesOfEachBoundary) {
  const AboveCase& c = GetParam();
  TriangleMesh b = Cuboid(0, 0, 0, 2, 2, 1);
  TriangleMesh a = Cuboid(2 - c.overlap_x, 2 - c.overlap_y, c.a_bottom, 3, 3, c.a_bottom + 0.5);
  EXPECT_EQ(Above(a, b, kTol), c.above);
  EXPECT_EQ(Under(b, a, kTol), c.above);
  EXPECT_FALSE(Above(b, a, kTol));
  EXPECT_FALSE(Under(a, b, kTol));
}

INSTANTIATE_TEST_SUITE_P(
    Boundaries, AboveTest,
    ::testing::Values(AboveCase{1, 1, 1, true},                 // resting on B
                      AboveCase{5, 1, 1, true},                 // far above still counts
                      AboveCase{1 - kTol + kEps, 1, 1, true},   // sunk just under tol into B
                      AboveCase{1 - kTol - kEps, 1, 1, false},  // sunk just over tol
                      AboveCase{1, kTol + kEps, 1, true},       // x overlap just over tol
                      AboveCase{1, kTol - kEps, 1, false},      // x overlap just under tol
                      AboveCase{1, 0, 1, false},                // touching in x only
                      AboveCase{1, -0.5, 1, false},             // beside, not above
                      AboveCase{1, 1, kTol + kEps, true},       // y overlap just over tol
                      AboveCase{1, 1, kTol - kEps, false}));    // y overlap just under tol

TEST(AboveTest, FalseForAPartWithoutVertices) {
  TriangleMesh b = Cuboid(0, 0, 0, 2, 2, 1);
  EXPECT_FALSE(Above(TriangleMesh{}, b, kTol));
  EXPECT_FALSE(Above(b, TriangleMesh{}, kTol));
  EXPECT_FALSE(Under(TriangleMesh{}, b, kTol));
}

TEST(EqualHeightTest, BothSidesOfEachBoundary) {
  TriangleMesh a = Cuboid(0, 0, 0, 1, 1, 3);
  auto b = [](double z0, double z1) { return Cuboid(5, 5, z0, 6, 6, z1); };
  EXPECT_TRUE(EqualHeight(a, b(0, 3), kTol));
  EXPECT_TRUE(EqualHeight(a, b(kTol - kEps, 3), kTol));
  EXPECT_FALSE(EqualHeight(a, b(kTol + kEps, 3), kTol));
  EXPECT_TRUE(EqualHeight(a, b(-kTol + kEps, 3), kTol));
  EXPECT_FALSE(EqualHeight(a, b(-kTol - kEps, 3), kTol));
  EXPECT_TRUE(EqualHeight(a, b(0, 3 + kTol - kEps), kTol));
  EXPECT_FALSE(EqualHeight(a, b(0, 3 + kTol + kEps), kTol));
  EXPECT_TRUE(EqualHeight(a, b(0, 3 - kTol + kEps), kTol));
  EXPECT_FALSE(EqualHeight(a, b(0, 3 - kTol - kEps), kTol));
  EXPECT_TRUE(EqualHeight(b(kTol - kEps, 3 - kTol + kEps), a, kTol));  // symmetric
  EXPECT_FALSE(EqualHeight(a, TriangleMesh{}, kTol));
}

TEST(FitPlaneTest, WallSlab) {
  // Far from the origin: the fit is taken about the part, not about the frame's origin.
  absl::StatusOr<PlaneFit> fit = FitPlane(Wall(0.3, Eigen::Vector3d(1000, -2000, 30)));
  ASSERT_TRUE(fit.ok()) << fit.status();
  Eigen::Vector3d expected = About(Eigen::Vector3d::UnitZ(), 0.3) * Eigen::Vector3d::UnitY();
  EXPECT_LT((fit->normal - expected).norm(), 1e-9);  // largest component positive
  EXPECT_LT((fit->centroid - Eigen::Vector3d(1000, -2000, 31.5)).norm(), 1e-9);
  EXPECT_NEAR(fit->thickness, 0.2, 1e-9);
  EXPECT_NEAR(fit->extent, 3, 1e-9);
}

TEST(FitPlaneTest, OpenQuadHasZeroThickness) {
  Eigen::Matrix3d r = About(Eigen::Vector3d(1, 2, 3), 0.7);
  TriangleMesh quad;
  quad.vertices = {r * Eigen::Vector3d(0, 0, 0), r * Eigen::Vector3d(2, 0, 0),
                   r * Eigen::Vector3d(2, 1, 0), r * Eigen::Vector3d(0, 1, 0)};
  quad.triangles = {{0, 1, 2}, {0, 2, 3}};
  absl::StatusOr<PlaneFit> fit = FitPlane(quad);
  ASSERT_TRUE(fit.ok()) << fit.status();
  EXPECT_NEAR(std::abs(fit->normal.dot(r * Eigen::Vector3d::UnitZ())), 1, 1e-12);
  EXPECT_NEAR(fit->thickness, 0, 1e-12);
  EXPECT_NEAR(fit->extent, 1, 1e-12);
  EXPECT_LT((fit->centroid - r * Eigen::Vector3d(1, 0.5, 0)).norm(), 1e-12);
}

TEST(FitPlaneTest, RefusesAThickPartWithTheFigures) {
  // 1 m thick, 2 m wide, 3 m long: ratio 0.5. (Distinct dimensions: with two equal, the axes
  // of equal spread, and so the spans along them, would be arbitrary.)
  TriangleMesh block = Cuboid(0, 0, 0, 3, 2, 1);
  absl::StatusOr<PlaneFit> fit = FitPlane(block);
  EXPECT_EQ(fit.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(fit.status().message(),
            "not planar: thickness 1 m is more than 0.25 of its extent 2 m");
  // The ratio is configurable, on both sides of 0.5.
  EXPECT_TRUE(FitPlane(block, 0.5).ok());
  EXPECT_FALSE(FitPlane(block, 0.5 - kEps).ok());
}

TEST(FitPlaneTest, RefusesABeam) {
  // One long axis only: the lesser in-plane dimension is as small as the thickness.
  absl::StatusOr<PlaneFit> fit = FitPlane(Cuboid(0, 0, 0, 4, 0.2, 0.2));
  EXPECT_EQ(fit.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(fit.status().message(), HasSubstr("not planar"));
}

TEST(FitPlaneTest, RefusesMalformedMeshes) {
  EXPECT_THAT(FitPlane(TriangleMesh{}).status().message(), HasSubstr("no area"));
  TriangleMesh line;
  line.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  line.triangles = {{0, 1, 2}};
  EXPECT_THAT(FitPlane(line).status().message(), HasSubstr("no area"));
  line.triangles = {{0, 1, 3}};
  EXPECT_THAT(FitPlane(line).status().message(), HasSubstr("triangle 0 refers to vertex 3"));
  line.vertices[1].y() = std::nan("");
  EXPECT_THAT(FitPlane(line).status().message(), HasSubstr("vertex 1 is not finite"));
}

TEST(ParallelTest, RotatedWallsBothSidesOfTheTolerance) {
  const double base = 0.3;
  TriangleMesh a = Wall(base);
  auto parallel = [&](double angle) {
    absl::StatusOr<bool> r = Parallel(a, Wall(angle, Eigen::Vector3d(7, 3, 0)), kAngleTol);
    EXPECT_TRUE(r.ok()) << r.status();
    return r.value_or(false);
  };
  EXPECT_TRUE(parallel(base));
  EXPECT_TRUE(parallel(base + kAngleTol - kEps));
  EXPECT_FALSE(parallel(base + kAngleTol + kEps));
  EXPECT_TRUE(parallel(base - kAngleTol + kEps));
  EXPECT_FALSE(parallel(base - kAngleTol - kEps));
  EXPECT_TRUE(parallel(base + kPi));  // normals compared unsigned
  EXPECT_TRUE(parallel(base + kPi + kAngleTol - kEps));
  EXPECT_FALSE(parallel(base + kPi / 2));
}

TEST(ParallelTest, TiltedWall) {
  // A wall leaning out of the vertical: its normal tilts by the lean.
  TriangleMesh a = Wall(0);
  auto leaning = [](double lean) {
    return Cuboid(Eigen::Vector3d(-2, -0.1, 0), Eigen::Vector3d(2, 0.1, 3),
                  About(Eigen::Vector3d::UnitX(), lean));
  };
  EXPECT_EQ(Parallel(a, leaning(kAngleTol - kEps), kAngleTol).value_or(false), true);
  EXPECT_EQ(Parallel(a, leaning(kAngleTol + kEps), kAngleTol).value_or(true), false);
}

TEST(OrthogonalTest, RotatedWallsBothSidesOfTheTolerance) {
  const double base = -1.1;
  TriangleMesh a = Wall(base);
  auto orthogonal = [&](double angle) {
    absl::StatusOr<bool> r = Orthogonal(a, Wall(angle, Eigen::Vector3d(-4, 9, 3)), kAngleTol);
    EXPECT_TRUE(r.ok()) << r.status();
    return r.value_or(false);
  };
  EXPECT_TRUE(orthogonal(base + kPi / 2));
  EXPECT_TRUE(orthogonal(base - kPi / 2));
  EXPECT_TRUE(orthogonal(base + kPi / 2 + kAngleTol - kEps));
  EXPECT_FALSE(orthogonal(base + kPi / 2 + kAngleTol + kEps));
  EXPECT_TRUE(orthogonal(base + kPi / 2 - kAngleTol + kEps));
  EXPECT_FALSE(orthogonal(base + kPi / 2 - kAngleTol - kEps));
  EXPECT_FALSE(orthogonal(base));
}

TEST(OrthogonalTest, WallOnAFloorSlab) {
  TriangleMesh slab = Cuboid(-10, -10, -0.3, 10, 10, 0);
  absl::StatusOr<bool> r = Orthogonal(Wall(0.8), slab, kAngleTol);
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_TRUE(*r);
  EXPECT_FALSE(Parallel(Wall(0.8), slab, kAngleTol).value());
}

TEST(ParallelTest, RefusesANonPlanarPart) {
  TriangleMesh block = Cuboid(0, 0, 0, 3, 2, 1);
  absl::StatusOr<bool> p = Parallel(Wall(0), block, kAngleTol);
  EXPECT_EQ(p.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(p.status().message(),
              HasSubstr("not planar: thickness 1 m is more than 0.25 of its extent 2 m"));
  absl::StatusOr<bool> o = Orthogonal(block, Wall(0), kAngleTol);
  EXPECT_EQ(o.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(o.status().message(), HasSubstr("not planar"));
}

TEST(AngleBetweenPlanesTest, UnsignedAndAccurateNearZero) {
  PlaneFit a{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ()};
  PlaneFit b{Eigen::Vector3d::Zero(), -Eigen::Vector3d(std::sin(1e-9), 0, std::cos(1e-9))};
  EXPECT_NEAR(AngleBetweenPlanes(a, b), 1e-9, 1e-18);
  PlaneFit c{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX()};
  EXPECT_NEAR(AngleBetweenPlanes(a, c), kPi / 2, 1e-15);
}

}  // namespace
}  // namespace qstrr::geometry
