#include "geometry/relate.h"

#include <cmath>
#include <limits>
#include <random>

#include "geometry/internal/relate_internal.h"
#include "geometry/shapes.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace qstrr::geometry {

void PrintTo(Rcc8 r, std::ostream* os) { *os << Rcc8Name(r); }
void PrintTo(RelatePath p, std::ostream* os) { *os << RelatePathName(p); }

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
double Up(double x) { return std::nextafter(x, kInf); }
double Down(double x) { return std::nextafter(x, -kInf); }

Solid Box(Eigen::Vector3d lo, Eigen::Vector3d hi) { return *MakeBox(lo, hi); }

// The same box as a general mesh, each face split into four triangles around its centre, so
// that it shares no triangulation with Box().
Solid FineBox(Eigen::Vector3d lo, Eigen::Vector3d hi) {
  TriangleMesh coarse = Box(lo, hi).mesh();
  TriangleMesh m;
  m.vertices = coarse.vertices;
  for (std::size_t q = 0; q < coarse.triangles.size(); q += 2) {
    const auto& t = coarse.triangles[q];
    const std::uint32_t d = coarse.triangles[q + 1][2];
    const std::uint32_t ring[4] = {t[0], t[1], t[2], d};
    const Eigen::Vector3d c = (m.vertices[t[0]] + m.vertices[t[2]]) / 2;
    const std::uint32_t ci = static_cast<std::uint32_t>(m.vertices.size());
    m.vertices.push_back(c);
    for (int k = 0; k < 4; ++k) m.triangles.push_back({ring[k], ring[(k + 1) % 4], ci});
  }
  auto s = SolidFromMesh(std::move(m));
  EXPECT_TRUE(s.ok()) << s.status();
  return *std::move(s);
}

Rcc8 R(const Solid& a, const Solid& b, bool general_only = false, RelatePath* path = nullptr) {
  RelateOptions o;
  o.general_only = general_only;
  auto r = Relate(a, b, o, path);
  EXPECT_TRUE(r.ok()) << r.status();
  return r.ok() ? *r : Rcc8::kDC;
}

struct BoxCase {
  const char* name;
  Eigen::Vector3d b_lo, b_hi;  // A is [0, 2]^3
  Rcc8 expected;               // of B to A
};

class BoxPairs : public ::testing::TestWithParam<BoxCase> {};

TEST_P(BoxPairs, EveryPathAgrees) {
  const BoxCase& c = GetParam();
  const Eigen::Vector3d lo(0, 0, 0), hi(2, 2, 2);
  const Solid a = Box(lo, hi), b = Box(c.b_lo, c.b_hi);
  EXPECT_EQ(R(b, a), c.expected) << "aligned boxes";
  EXPECT_EQ(R(a, b), Converse(c.expected)) << "aligned boxes, converse";
  EXPECT_EQ(R(b, a, true), c.expected) << "general path";
  EXPECT_EQ(R(a, b, true), Converse(c.expected)) << "general path, converse";
  const Solid fa = FineBox(lo, hi), fb = FineBox(c.b_lo, c.b_hi);
  EXPECT_EQ(R(b, fa), c.expected) << "box against fine mesh";
  EXPECT_EQ(R(fb, a), c.expected) << "fine mesh against box";
  EXPECT_EQ(R(fa, fb), Converse(c.expected)) << "fine meshes, converse";
}

INSTANTIATE_TEST_SUITE_P(
    Relate, BoxPairs,
    ::testing::Values(
        BoxCase{"apart", {3, 0, 0}, {4, 2, 2}, Rcc8::kDC},
        BoxCase{"apart_by_one_step", {Up(2), 0, 0}, {3, 2, 2}, Rcc8::kDC},
        BoxCase{"face_contact", {2, 0, 0}, {3, 2, 2}, Rcc8::kEC},
        BoxCase{"partial_face_contact", {2, 0.5, 0.5}, {3, 1, 1}, Rcc8::kEC},
        BoxCase{"edge_contact", {2, 2, 0}, {3, 3, 2}, Rcc8::kEC},
        BoxCase{"vertex_contact", {2, 2, 2}, {3, 3, 3}, Rcc8::kEC},
        BoxCase{"overlap_by_one_step", {Down(2), 0, 0}, {3, 2, 2}, Rcc8::kPO},
        BoxCase{"overlap", {1, 1, 1}, {3, 3, 3}, Rcc8::kPO},
        BoxCase{"cross", {-1, 0.5, 0.5}, {3, 1.5, 1.5}, Rcc8::kPO},
        BoxCase{"equal", {0, 0, 0}, {2, 2, 2}, Rcc8::kEQ},
        BoxCase{"nested_in_corner", {0, 0, 0}, {1, 1, 1}, Rcc8::kTPP},
        BoxCase{"nested_on_face", {0.5, 0.5, 0}, {1.5, 1.5, 1}, Rcc8::kTPP},
        BoxCase{"nested_one_step_off_face", {0.5, 0.5, Up(0)}, {1.5, 1.5, 1}, Rcc8::kNTPP},
        BoxCase{"nested_one_step_through_face", {0.5, 0.5, Down(0)}, {1.5, 1.5, 1}, Rcc8::kPO},
        BoxCase{"nested", {0.5, 0.5, 0.5}, {1.5, 1.5, 1.5}, Rcc8::kNTPP},
        BoxCase{"slab_spanning", {0, 0, 0.5}, {2, 2, 1.5}, Rcc8::kTPP},
        BoxCase{"contains_on_face", {-1, -1, 0}, {3, 3, 3}, Rcc8::kTPPi},
        BoxCase{"contains", {-1, -1, -1}, {3, 3, 3}, Rcc8::kNTPPi},
        BoxCase{"contains_one_step_larger",
                {Down(0), Down(0), Down(0)},
                {Up(2), Up(2), Up(2)},
                Rcc8::kNTPPi}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(Relate, TakesTheFastPaths) {
  RelatePath path;
  R(Box({0, 0, 0}, {1, 1, 1}), Box({2, 0, 0}, {3, 1, 1}), false, &path);
  EXPECT_EQ(path, RelatePath::kBoundingBoxes);
  R(Box({0, 0, 0}, {1, 1, 1}), Box({1, 0, 0}, {3, 1, 1}), false, &path);
  EXPECT_EQ(path, RelatePath::kAlignedBoxes);
  R(FineBox({0, 0, 0}, {2, 2, 2}), FineBox({1, 1.3, 0.7}, {3, 3.1, 2.9}), false, &path);
  EXPECT_EQ(path, RelatePath::kCrossing);
  R(FineBox({0, 0, 0}, {2, 2, 2}), FineBox({0.5, 0.5, 0.5}, {1, 1, 1}), false, &path);
  EXPECT_EQ(path, RelatePath::kInsideTest);
  R(FineBox({0, 0, 0}, {2, 2, 2}), FineBox({2, 0, 0}, {3, 1, 1}), false, &path);
  EXPECT_EQ(path, RelatePath::kCorefinement);
}

Polygon2 Square(double x0, double y0, double x1, double y1) {
  return Polygon2{{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, {}};
}

TEST(Relate, PrismWithHole) {
  Polygon2 frame = Square(0, 0, 6, 6);
  frame.holes.push_back({{2, 2}, {4, 2}, {4, 4}, {2, 4}});
  const Solid ring = *MakeExtrudedPolygon({frame}, 0, 3);
  // In the hole: apart, touching the hole's walls, filling it.
  EXPECT_EQ(R(ring, Box({2.5, 2.5, 0}, {3.5, 3.5, 3})), Rcc8::kDC);
  EXPECT_EQ(R(ring, Box({2, 2.5, 0}, {3.5, 3.5, 3})), Rcc8::kEC);
  EXPECT_EQ(R(ring, Box({2, 2, 0}, {4, 4, 3})), Rcc8::kEC);
  EXPECT_EQ(R(ring, Box({2, 2, 1}, {4, 4, 2})), Rcc8::kEC);
  // Covering the hole and more: the box holds the ring's hole and parts of the frame.
  EXPECT_EQ(R(ring, Box({1, 1, 0}, {5, 5, 3})), Rcc8::kPO);
  // The ring and its hole filled make the square: equal only with the filled square.
  EXPECT_EQ(R(ring, Box({0, 0, 0}, {6, 6, 3})), Rcc8::kTPP);
  EXPECT_EQ(R(ring, *MakeExtrudedPolygon({frame}, 0, 3)), Rcc8::kEQ);
  // A small box inside the frame's material, touching the outer wall.
  EXPECT_EQ(R(Box({0, 0.5, 0.5}, {1, 1, 1}), ring), Rcc8::kTPP);
  EXPECT_EQ(R(Box({0.5, 0.5, 0.5}, {1, 1, 1}), ring), Rcc8::kNTPP);
}

TEST(Relate, BoxInAHollowBoxCavity) {
  TriangleMesh hollow = Box({0, 0, 0}, {6, 6, 6}).mesh();
  TriangleMesh inner = Box({1, 1, 1}, {5, 5, 5}).mesh();
  const std::uint32_t n = static_cast<std::uint32_t>(hollow.vertices.size());
  hollow.vertices.insert(hollow.vertices.end(), inner.vertices.begin(), inner.vertices.end());
  for (auto t : inner.triangles) hollow.triangles.push_back({t[0] + n, t[2] + n, t[1] + n});
  const Solid shell = *SolidFromMesh(hollow);
  EXPECT_EQ(R(shell, Box({2, 2, 2}, {3, 3, 3})), Rcc8::kDC);
  EXPECT_EQ(R(shell, Box({1, 2, 2}, {3, 3, 3})), Rcc8::kEC);
  EXPECT_EQ(R(shell, Box({1, 1, 1}, {5, 5, 5})), Rcc8::kEC);
  EXPECT_EQ(R(shell, Box({0.5, 2, 2}, {3, 3, 3})), Rcc8::kPO);
  EXPECT_EQ(R(shell, Box({-1, -1, -1}, {7, 7, 7})), Rcc8::kNTPP);
  EXPECT_EQ(R(shell, Box({0, 0, 0}, {6, 6, 6})), Rcc8::kTPP);
  EXPECT_EQ(R(shell, Box({0.2, 0.2, 0.2}, {0.8, 0.8, 0.8})), Rcc8::kNTPPi);
  EXPECT_EQ(R(shell, Box({0, 0.2, 0.2}, {0.8, 0.8, 0.8})), Rcc8::kTPPi);
}

TEST(Relate, TouchingWithoutSharedVertices) {
  // A tetrahedron standing on the top face of a box, its base inside the face: EC, although no
  // vertex of one is a vertex of the other.
  TriangleMesh t;
  t.vertices = {{0.5, 0.5, 2}, {1.5, 0.5, 2}, {0.5, 1.5, 2}, {0.7, 0.7, 3}};
  t.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  const Solid tet = *SolidFromMesh(t);
  const Solid box = Box({0, 0, 0}, {2, 2, 2});
  EXPECT_EQ(R(tet, box), Rcc8::kEC);
  // Its apex down into the face instead: vertex contact.
  TriangleMesh u = t;
  for (auto& v : u.vertices) v.z() = 5 - v.z();  // base at 3, apex at 2
  for (auto& f : u.triangles) std::swap(f[1], f[2]);
  EXPECT_EQ(R(*SolidFromMesh(u), box), Rcc8::kEC);
  // An edge of it lying in the face.
  TriangleMesh w;
  w.vertices = {{0.5, 0.5, 2}, {1.5, 0.5, 2}, {1, 1, 3}, {1, 0, 3}};
  w.triangles = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
  auto ws = SolidFromMesh(w);
  ASSERT_TRUE(ws.ok()) << ws.status();
  EXPECT_EQ(R(*ws, box), Rcc8::kEC);
  // Pushed one step down: PO.
  TriangleMesh d = t;
  for (int i = 0; i < 3; ++i) d.vertices[i].z() = Down(2);
  EXPECT_EQ(R(*SolidFromMesh(d), box), Rcc8::kPO);
}

TEST(Relate, RejectsBadTolerance) {
  const Solid a = Box({0, 0, 0}, {1, 1, 1});
  RelateOptions o;
  o.tolerance = -1;
  EXPECT_EQ(Relate(a, a, o).status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace qstrr::geometry

namespace qstrr::geometry {
namespace {

Rcc8 RT(const Solid& a, const Pose& pa, const Solid& b, const Pose& pb, double eps,
        bool general_only = true) {
  RelateOptions o;
  o.tolerance = eps;
  o.general_only = general_only;
  auto r = Relate(a, pa, b, pb, o);
  EXPECT_TRUE(r.ok()) << r.status();
  return r.ok() ? *r : Rcc8::kDC;
}

Pose RandomPose(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::Quaterniond q(u(rng), u(rng), u(rng), u(rng));
  q.normalize();
  return Pose{Eigen::Vector3d(100 * u(rng), 100 * u(rng), 10 * u(rng)), q};
}

class TolerantBoxPairs : public ::testing::TestWithParam<BoxCase> {};

// The exact relations of the box table hold with a small tolerance, also after one rigid motion
// of both boxes (which rounds their coordinates: the exact relation of the moved pair may differ).
TEST_P(TolerantBoxPairs, SmallToleranceGivesTheExactRelation) {
  const BoxCase& c = GetParam();
  if (std::string(c.name).find("one_step") != std::string::npos) {
    GTEST_SKIP() << "one-ulp cases are below any tolerance";
  }
  const Solid a = Box({0, 0, 0}, {2, 2, 2}), b = Box(c.b_lo, c.b_hi);
  const Pose id = Pose::Identity();
  EXPECT_EQ(RT(b, id, a, id, 1e-9), c.expected);
  EXPECT_EQ(RT(b, id, a, id, 1e-9, false), c.expected) << "aligned boxes";
  std::mt19937_64 rng(std::hash<std::string>{}(c.name));
  for (int i = 0; i < 5; ++i) {
    const Pose m = RandomPose(rng);
    EXPECT_EQ(RT(b, m, a, m, 1e-9), c.expected) << "moved " << i;
    EXPECT_EQ(RT(a, m, b, m, 1e-9), Converse(c.expected)) << "moved " << i << ", converse";
  }
}

INSTANTIATE_TEST_SUITE_P(
    Relate, TolerantBoxPairs,
    ::testing::Values(BoxCase{"apart", {3, 0, 0}, {4, 2, 2}, Rcc8::kDC},
                      BoxCase{"face_contact", {2, 0, 0}, {3, 2, 2}, Rcc8::kEC},
                      BoxCase{"partial_face_contact", {2, 0.5, 0.5}, {3, 1, 1}, Rcc8::kEC},
                      BoxCase{"edge_contact", {2, 2, 0}, {3, 3, 2}, Rcc8::kEC},
                      BoxCase{"vertex_contact", {2, 2, 2}, {3, 3, 3}, Rcc8::kEC},
                      BoxCase{"overlap", {1, 1, 1}, {3, 3, 3}, Rcc8::kPO},
                      BoxCase{"cross", {-1, 0.5, 0.5}, {3, 1.5, 1.5}, Rcc8::kPO},
                      BoxCase{"equal", {0, 0, 0}, {2, 2, 2}, Rcc8::kEQ},
                      BoxCase{"nested_in_corner", {0, 0, 0}, {1, 1, 1}, Rcc8::kTPP},
                      BoxCase{"nested_on_face", {0.5, 0.5, 0}, {1.5, 1.5, 1}, Rcc8::kTPP},
                      BoxCase{"nested", {0.5, 0.5, 0.5}, {1.5, 1.5, 1.5}, Rcc8::kNTPP},
                      BoxCase{"slab_spanning", {0, 0, 0.5}, {2, 2, 1.5}, Rcc8::kTPP},
                      BoxCase{"contains_on_face", {-1, -1, 0}, {3, 3, 3}, Rcc8::kTPPi},
                      BoxCase{"contains", {-1, -1, -1}, {3, 3, 3}, Rcc8::kNTPPi}),
    [](const auto& info) { return std::string(info.param.name); });

// Both sides of eps: gaps, overlaps and margins a bit under eps count as contact, a bit over
// do not. The general tolerance path and the aligned-box path agree.
TEST(RelateTolerance, BothSidesOfEps) {
  const double eps = 1e-3;
  const Solid a = Box({0, 0, 0}, {1, 1, 1});
  const Pose id = Pose::Identity();
  struct Case {
    Eigen::Vector3d lo, hi;
    Rcc8 expected;  // of B to A
  } cases[] = {
      {{1 + 0.5 * eps, 0, 0}, {2, 1, 1}, Rcc8::kEC},          // gap under eps
      {{1 + 2 * eps, 0, 0}, {2, 1, 1}, Rcc8::kDC},            // gap over eps
      {{1 - 0.5 * eps, 0, 0}, {2, 1, 1}, Rcc8::kEC},          // overlap under eps
      {{1 - 2 * eps, 0.2, 0.2}, {2, 0.8, 0.8}, Rcc8::kPO},    // overlap over eps
      {{0.5 * eps, 0.2, 0.2}, {0.5, 0.8, 0.8}, Rcc8::kTPP},   // margin under eps
      {{2 * eps, 0.2, 0.2}, {0.5, 0.8, 0.8}, Rcc8::kNTPP},    // margin over eps
      {{-0.5 * eps, 0.2, 0.2}, {0.5, 0.8, 0.8}, Rcc8::kTPP},  // sticks out under eps
      {{-2 * eps, 0.2, 0.2}, {0.5, 0.8, 0.8}, Rcc8::kPO},     // sticks out over eps
      {{0, 0, 0}, {1 + 0.5 * eps, 1, 1}, Rcc8::kEQ},          // bigger by under eps
      {{0, 0, 0}, {1 + 2 * eps, 1, 1}, Rcc8::kTPPi},          // bigger by over eps
  };
  for (const Case& c : cases) {
    const Solid b = Box(c.lo, c.hi);
    EXPECT_EQ(RT(b, id, a, id, eps), c.expected) << c.lo.transpose() << " " << c.hi.transpose();
    EXPECT_EQ(RT(a, id, b, id, eps), Converse(c.expected)) << "converse";
    EXPECT_EQ(RT(b, id, a, id, eps, false), c.expected) << "aligned boxes";
    std::mt19937_64 rng(7);
    const Pose m = RandomPose(rng);
    EXPECT_EQ(RT(b, m, a, m, eps), c.expected) << "moved";
  }
}

}  // namespace
}  // namespace qstrr::geometry

namespace qstrr::geometry {
namespace {

// The convex path against the exact general path on random oriented boxes, frusta and hulls,
// in random poses: whenever the convex path decides, it agrees.
TEST(RelateConvex, AgreesWithTheGeneralPath) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1, 1);
  auto random_solid = [&](int kind) -> Solid {
    Pose p = RandomPose(rng);
    p.translation *= 0.02;
    switch (kind) {
      case 0:
        return *MakeOrientedBox(p, Eigen::Vector3d(1 + u(rng), 1 + u(rng), 1 + u(rng)));
      case 1:
        return *MakeFrustum(p, 1.0 + 0.5 * u(rng), 0.8 + 0.3 * u(rng), 0.3, 3);
      default: {
        std::vector<Eigen::Vector3d> pts;
        for (int i = 0; i < 30; ++i)
          pts.push_back(p.translation + Eigen::Vector3d(u(rng), u(rng), u(rng)));
        return *MakeConvexHull(pts);
      }
    }
  };
  int decided = 0;
  for (int i = 0; i < 300; ++i) {
    const Solid a = random_solid(i % 3), b = random_solid((i / 3) % 3);
    RelatePath path;
    RelateOptions fast, general;
    general.general_only = true;
    const Rcc8 r = *Relate(a, b, fast, &path);
    EXPECT_EQ(r, *Relate(a, b, general)) << i;
    decided += path == RelatePath::kConvex;
  }
  EXPECT_GT(decided, 150);
}

TEST(RelateConvex, LeavesContactToTheExactPath) {
  const Solid a = *MakeBox({0, 0, 0}, {1, 1, 1});
  Pose p;
  p.translation = {1.5, 0.5, 0.5};
  p.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ()));
  // An oriented box whose corner edge... half extent 0.5*sqrt(2) along its diagonal reaches x=1
  // only approximately: whatever is decided must match the general path.
  const Solid b = *MakeOrientedBox(p, {0.5, 0.5, 0.5});
  RelateOptions general;
  general.general_only = true;
  EXPECT_EQ(*Relate(a, b), *Relate(a, b, general));
  // A box-frustum pair in exact contact: the frustum's apex on the box's face.
  Pose apex;
  apex.translation = {1, 0.5, 0.5};
  const Solid f = *MakeFrustum(apex, 1, 1, 0, 2);
  RelatePath path;
  EXPECT_EQ(*Relate(a, f, {}, &path), Rcc8::kEC);
  EXPECT_NE(path, RelatePath::kConvex);
}

}  // namespace
}  // namespace qstrr::geometry

namespace qstrr::geometry {
namespace {

// Prisms: the product path agrees with the general one over footprints that cross, nest, touch
// and are apart, and heights that meet, overlap and nest.
TEST(RelatePrisms, AgreesWithTheGeneralPath) {
  Polygon2 frame = Square(0, 0, 6, 6);
  frame.holes.push_back({{2, 2}, {4, 2}, {4, 4}, {2, 4}});
  const std::vector<Polygon2> plans[] = {
      {frame},
      {Square(2, 2, 4, 4)},
      {Square(1, 1, 5, 5)},
      {Square(6, 0, 8, 6)},
      {Square(0.5, 0.5, 1.5, 1.5), Square(2.5, 2.5, 3.5, 3.5)},
      {Polygon2{{{-1, 3}, {7, 3}, {3, 7}}, {}}},
      {Square(7, 7, 9, 9)},
  };
  const double heights[][2] = {{0, 3}, {3, 5}, {1, 2}, {0, 1}, {-1, 4}, {2, 6}};
  int fast = 0;
  for (const auto& pa : plans) {
    for (const auto& pb : plans) {
      for (const auto& ha : heights) {
        for (const auto& hb : heights) {
          const Solid a = *MakeExtrudedPolygon(pa, ha[0], ha[1]);
          const Solid b = *MakeExtrudedPolygon(pb, hb[0], hb[1]);
          RelatePath path;
          const Rcc8 r = R(a, b, false, &path);
          ASSERT_EQ(r, R(a, b, true))
              << &pa - plans << " " << &pb - plans << " " << ha[0] << " " << hb[0];
          fast += path == RelatePath::kPrisms;
        }
      }
    }
  }
  EXPECT_GT(fast, 500);
}

}  // namespace
}  // namespace qstrr::geometry

namespace qstrr::geometry {
namespace {

// Convex hulls of random points on a small integer grid touch, share faces, edges and vertices
// and nest often. Every path must agree with the plain pipeline (CGAL's intersection test, then
// the corefinement whenever the surfaces meet), which shares none of the shortcuts.
TEST(RelateProperties, IntegerHullsAgreeWithThePlainPipeline) {
  std::mt19937_64 rng(11);
  // Points in a random integer sub-box of [0, 6]^3, so that small hulls nest in large ones.
  auto points = [&](int lo_min, int hi_max) {
    std::vector<Eigen::Vector3d> pts;
    int lo[3], hi[3];
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::uniform_int_distribution<int>(lo_min, hi_max - 2)(rng);
      hi[k] = std::uniform_int_distribution<int>(lo[k] + 1, hi_max)(rng);
    }
    auto c = [&](int k) { return std::uniform_int_distribution<int>(lo[k], hi[k])(rng); };
    for (int i = 0; i < 8; ++i) pts.emplace_back(c(0), c(1), c(2));
    return pts;
  };
  auto hull_of = [](const std::vector<Eigen::Vector3d>& pts) { return MakeConvexHull(pts); };
  // Three kinds of pairs: independent (apart, touching, overlapping); B the hull of some of A's
  // points (inside A, sharing its boundary); A a box of the grid around B (B inside, on the
  // box's faces or not).
  auto pair = [&](int kind) -> std::pair<Solid, Solid> {
    for (;;) {
      std::vector<Eigen::Vector3d> pa = points(0, 6), pb;
      if (kind == 0) {
        pb = points(0, 6);
      } else if (kind == 1) {
        for (const auto& p : pa) {
          if (rng() % 3 != 0) pb.push_back(p);
        }
      } else {
        pb = points(0, 6);
        pa.clear();
        for (int i = 0; i < 8; ++i) pa.emplace_back(i & 1 ? 6 : 0, i & 2 ? 6 : 0, i & 4 ? 6 : 0);
      }
      absl::StatusOr<Solid> a = hull_of(pa), b = hull_of(pb);
      if (a.ok() && b.ok()) return {*std::move(a), *std::move(b)};
    }
  };
  std::map<Rcc8, int> seen;
  for (int i = 0; i < 600; ++i) {
    const auto [a, b] = pair(i % 3);
    const internal::Surface sa{&a.mesh(), &a.component_vertices(), a.bounds()};
    const internal::Surface sb{&b.mesh(), &b.component_vertices(), b.bounds()};
    const absl::StatusOr<Rcc8> plain = internal::RelateBaseline(sa, sb);
    ASSERT_TRUE(plain.ok()) << plain.status();
    EXPECT_EQ(R(a, b), *plain) << i;
    EXPECT_EQ(R(a, b, true), *plain) << i << " general";
    EXPECT_EQ(R(b, a), Converse(*plain)) << i << " converse";
    // As general meshes, so that neither the convex nor the aligned-box path applies.
    EXPECT_EQ(R(*SolidFromMesh(a.mesh()), *SolidFromMesh(b.mesh())), *plain) << i << " meshes";
    ++seen[*plain];
  }
  for (Rcc8 r : {Rcc8::kDC, Rcc8::kEC, Rcc8::kPO, Rcc8::kEQ, Rcc8::kTPPi, Rcc8::kNTPPi}) {
    EXPECT_GT(seen[r], 3) << Rcc8Name(r);
  }
}

}  // namespace
}  // namespace qstrr::geometry

namespace qstrr::geometry {
namespace {

// Review findings: the convex path decided PO where the exact answer is EC or DC, because its
// margin ignored the rounding of a large translation and the direction error of cross-product
// axes. Whatever path decides must agree with the general one.
TEST(RelateConvex, MarginCoversLargeTranslationsAndIllConditionedAxes) {
  RelateOptions general;
  general.general_only = true;
  for (int k = 0; k < 50; ++k) {
    const double o = 1e6 + 37.25 * k;
    const Solid a = *MakeConvexHull({{o, o, o}, {o + 1, o, o}, {o, o + 1, o}, {o, o, o + 1}});
    const Solid b =
        *MakeConvexHull({{0.25, 0.25, 0.5}, {1, 1, 1}, {2, 1, 1}, {1, 2, 1}, {1, 1, 2}});
    const Pose pa{Eigen::Vector3d(-o, -o, -o), Eigen::Quaterniond::Identity()};
    const Pose id = Pose::Identity();
    EXPECT_EQ(*Relate(a, pa, b, id), *Relate(a, pa, b, id, general)) << o;
  }
  const Eigen::Quaterniond q(0.41839245322635066, -0.34163105697385471, -0.020576599168689303,
                             0.84131598080674408);
  const Solid a = *MakeConvexHull({{-1, 0, 0}, {3, 0, 0}, {1, -1, -1}, {1.2, 1, -1.1}});
  const Solid b =
      *MakeConvexHull({{0, -2e-6, 1e-11}, {2, 2e-6, 1e-11}, {0.5, -1, 1}, {1.5, 1.2, 1.3}});
  const Pose m{Eigen::Vector3d::Zero(), q.normalized()};
  EXPECT_EQ(*Relate(a, m, b, m), *Relate(a, m, b, m, general));
}

}  // namespace
}  // namespace qstrr::geometry

namespace qstrr::geometry {
namespace {

// Review findings on the tolerance path: parts that coincide (a shared component) overlap, and
// an interval shorter than eps lies inside rather than meets.
TEST(RelateTolerance, CoincidingPartsOverlapAndThinBoxesNest) {
  auto two_boxes = [](const Eigen::Vector3d& far_lo) {
    TriangleMesh m = MakeBox({0, 0, 0}, {1, 1, 1})->mesh();
    const TriangleMesh far = MakeBox(far_lo, far_lo + Eigen::Vector3d(1, 1, 1))->mesh();
    const std::uint32_t n = static_cast<std::uint32_t>(m.vertices.size());
    m.vertices.insert(m.vertices.end(), far.vertices.begin(), far.vertices.end());
    for (auto t : far.triangles) m.triangles.push_back({t[0] + n, t[1] + n, t[2] + n});
    return *SolidFromMesh(m);
  };
  const Solid a = two_boxes({3, 0, 0}), b = two_boxes({0, 3, 0});
  const Pose id = Pose::Identity();
  EXPECT_EQ(R(a, b), Rcc8::kPO);
  for (double eps : {1e-9, 1e-6, 1e-3}) EXPECT_EQ(RT(a, id, b, id, eps), Rcc8::kPO) << eps;
  const Solid thin = *MakeBox({0, 0, 0}, {1, 1, 0.001}), cube = *MakeBox({0, 0, 0}, {1, 1, 1});
  EXPECT_EQ(RT(thin, id, cube, id, 0.01, false), Rcc8::kTPP) << "aligned boxes";
  EXPECT_EQ(RT(thin, id, cube, id, 0.01, true), Rcc8::kTPP) << "general";
}

// A solid that fills another's cavity (a unit cube in the void of a hollow 3 x 3 x 3 cube) is
// outside it, touching: EC at every tolerance, not TPP; and the family around it (smaller,
// larger, within and beyond eps), also after one rigid motion of both.
TEST(RelateTolerance, ASolidFillingACavityTouchesIt) {
  TriangleMesh hollow = MakeBox({0, 0, 0}, {3, 3, 3})->mesh();
  const TriangleMesh cavity = MakeBox({1, 1, 1}, {2, 2, 2})->mesh();
  const std::uint32_t n = static_cast<std::uint32_t>(hollow.vertices.size());
  hollow.vertices.insert(hollow.vertices.end(), cavity.vertices.begin(), cavity.vertices.end());
  for (auto t : cavity.triangles) hollow.triangles.push_back({t[0] + n, t[2] + n, t[1] + n});
  const Solid shell = *SolidFromMesh(hollow);
  auto cube = [](double grow) {
    return *MakeBox(Eigen::Vector3d::Constant(1 - grow), Eigen::Vector3d::Constant(2 + grow));
  };
  struct Case {
    double grow;  // of the cube filling the cavity, per side, in units of eps
    Rcc8 exact, tolerant;
  };
  const Case cases[] = {
      {0, Rcc8::kEC, Rcc8::kEC},     // fills it exactly
      {-0.5, Rcc8::kDC, Rcc8::kEC},  // a gap within eps
      {0.5, Rcc8::kPO, Rcc8::kEC},   // into the walls by less than eps
      {-20, Rcc8::kDC, Rcc8::kDC},   // well inside the void
      {20, Rcc8::kPO, Rcc8::kPO},    // well into the walls
  };
  std::mt19937_64 rng(14);
  const Pose id = Pose::Identity();
  for (double eps : {1e-3, 1e-2}) {
    for (const Case& c : cases) {
      const Solid filler = cube(c.grow * eps);
      EXPECT_EQ(R(filler, shell), c.exact) << c.grow << " exact";
      for (bool general : {true, false}) {
        EXPECT_EQ(RT(filler, id, shell, id, eps, general), c.tolerant)
            << c.grow << " eps " << eps << (general ? " general" : "");
        EXPECT_EQ(RT(shell, id, filler, id, eps, general), Converse(c.tolerant))
            << c.grow << " eps " << eps << " converse";
      }
      const Pose moved = RandomPose(rng);
      EXPECT_EQ(RT(filler, moved, shell, moved, eps), c.tolerant) << c.grow << " moved";
    }
  }
  // Parthood still holds where the solids are on the same side: a box in the shell's material
  // against its outer face, and the shell in the box that fits it.
  EXPECT_EQ(RT(*MakeBox({0, 0.5, 0.5}, {0.5, 1, 1}), id, shell, id, 0.01), Rcc8::kTPP);
  EXPECT_EQ(RT(shell, id, *MakeBox({0, 0, 0}, {3, 3, 3}), id, 0.01), Rcc8::kTPP);
}

}  // namespace
}  // namespace qstrr::geometry
