#include "geometry/shapes.h"

#include <cmath>
#include <random>
#include <map>
#include <tuple>

#include "geometry/mass_properties.h"
#include "geometry/test_meshes.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace qstrr::geometry {
namespace {

using ::testing::HasSubstr;
using testing::Merged;
using testing::Translated;

TriangleMesh Tetrahedron() {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return m;
}

TriangleMesh Flipped(TriangleMesh m) {
  for (auto& t : m.triangles) std::swap(t[1], t[2]);
  return m;
}

void ExpectInvalid(const absl::StatusOr<Solid>& s, absl::string_view what) {
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(s.status().message()), HasSubstr(std::string(what)));
}

TEST(SolidFromMesh, AcceptsAClosedOrientedMesh) {
  MeshRepairs repairs;
  auto s = SolidFromMesh(Tetrahedron(), &repairs);
  ASSERT_TRUE(s.ok()) << s.status();
  EXPECT_FALSE(repairs.reoriented);
  EXPECT_EQ(s->kind(), Solid::Kind::kMesh);
  EXPECT_EQ(s->component_vertices().size(), 1u);
}

TEST(SolidFromMesh, ReorientsAnInsideOutMesh) {
  MeshRepairs repairs;
  auto s = SolidFromMesh(Flipped(Tetrahedron()), &repairs);
  ASSERT_TRUE(s.ok()) << s.status();
  EXPECT_TRUE(repairs.reoriented);
  EXPECT_EQ(s->mesh().triangles, Tetrahedron().triangles);
}

TEST(SolidFromMesh, KeepsAnInnerShellFacingInwards) {
  // A hollow box: the cavity's shell faces into the cavity.
  auto outer = MakeBox({0, 0, 0}, {4, 4, 4});
  auto inner = MakeBox({1, 1, 1}, {3, 3, 3});
  ASSERT_TRUE(outer.ok() && inner.ok());
  MeshRepairs repairs;
  auto s = SolidFromMesh(Merged(outer->mesh(), Flipped(inner->mesh())), &repairs);
  ASSERT_TRUE(s.ok()) << s.status();
  EXPECT_FALSE(repairs.reoriented);
  EXPECT_EQ(s->component_vertices().size(), 2u);
  // Both shells given outward: the inner one is flipped.
  auto t = SolidFromMesh(Merged(outer->mesh(), inner->mesh()), &repairs);
  ASSERT_TRUE(t.ok()) << t.status();
  EXPECT_TRUE(repairs.reoriented);
}

// The orientation of each component is judged on its own vertices, whatever the numbering
// (review: vertex 0 on top of another component used to decide).
TEST(SolidFromMesh, OrientsEachComponentWhateverTheNumbering) {
  TriangleMesh outer = MakeBox({0, 0, 0}, {4, 4, 4})->mesh();
  // Renumber so that vertex 0 is the outer shell's top corner (4, 4, 4).
  TriangleMesh renumbered;
  for (int i = 7; i >= 0; --i) renumbered.vertices.push_back(outer.vertices[i]);
  for (auto t : outer.triangles) renumbered.triangles.push_back({7 - t[0], 7 - t[1], 7 - t[2]});
  const TriangleMesh cavity = Flipped(MakeBox({1, 1, 1}, {3, 3, 3})->mesh());
  MeshRepairs repairs;
  auto hollow = SolidFromMesh(Merged(renumbered, cavity), &repairs);
  ASSERT_TRUE(hollow.ok()) << hollow.status();
  EXPECT_FALSE(repairs.reoriented);
  // A component given inside out after one listed first and higher up.
  const TriangleMesh high = MakeBox({0, 0, 10}, {1, 1, 11})->mesh();
  const TriangleMesh low = Flipped(MakeBox({0, 0, 0}, {1, 1, 1})->mesh());
  auto two = SolidFromMesh(Merged(high, low), &repairs);
  ASSERT_TRUE(two.ok()) << two.status();
  EXPECT_TRUE(repairs.reoriented);
  EXPECT_DOUBLE_EQ(ComputeMassProperties(two->mesh(), 1).volume, 2);
  EXPECT_DOUBLE_EQ(ComputeMassProperties(hollow->mesh(), 1).volume, 64 - 8);
}

TEST(SolidFromMesh, RefusesNonFiniteCoordinates) {
  TriangleMesh m = Tetrahedron();
  m.vertices[2].y() = std::nan("");
  ExpectInvalid(SolidFromMesh(m), "not finite: vertex 2");
}

TEST(SolidFromMesh, RefusesIndexOutOfRange) {
  TriangleMesh m = Tetrahedron();
  m.triangles[3][1] = 7;
  ExpectInvalid(SolidFromMesh(m), "index out of range: face 3 vertex 1 is 7 (4 vertices)");
}

TEST(SolidFromMesh, RefusesRepeatedVertexInAFace) {
  TriangleMesh m = Tetrahedron();
  m.triangles[1] = {0, 1, 1};
  ExpectInvalid(SolidFromMesh(m), "degenerate face: face 1 repeats a vertex");
}

TEST(SolidFromMesh, RefusesCollinearFace) {
  TriangleMesh m = Tetrahedron();
  m.vertices[3] = {2, 0, 0};  // on the line of vertices 0 and 1
  ExpectInvalid(SolidFromMesh(m), "degenerate face: face 1 has collinear vertices");
}

TEST(SolidFromMesh, RefusesUnusedVertex) {
  TriangleMesh m = Tetrahedron();
  m.vertices.push_back({5, 5, 5});
  ExpectInvalid(SolidFromMesh(m), "unused vertex: vertex 4");
}

TEST(SolidFromMesh, RefusesOpenMesh) {
  TriangleMesh m = Tetrahedron();
  m.triangles.pop_back();
  ExpectInvalid(SolidFromMesh(m), "not closed: edge");
}

TEST(SolidFromMesh, RefusesEdgeWithThreeFaces) {
  // Two tetrahedra glued on face (0, 1, 2) plus that face again: edge (0, 1) has three faces.
  TriangleMesh m = Tetrahedron();
  m.vertices.push_back({0, 0, -1});
  m.triangles = {{0, 1, 3}, {0, 3, 2}, {1, 2, 3}, {0, 2, 1}, {0, 4, 1}, {1, 4, 2}, {0, 2, 4}};
  ExpectInvalid(SolidFromMesh(m), "not 2-manifold: edge");
}

TEST(SolidFromMesh, RefusesPinchVertex) {
  // Two tetrahedra sharing only vertex 0.
  TriangleMesh a = Tetrahedron();
  TriangleMesh b = Translated(Flipped(Tetrahedron()), {0, 0, 0});
  for (auto& v : b.vertices) v = -v;
  TriangleMesh m = a;
  m.vertices.push_back(b.vertices[1]);
  m.vertices.push_back(b.vertices[2]);
  m.vertices.push_back(b.vertices[3]);
  for (auto t : b.triangles) {
    std::array<std::uint32_t, 3> u;
    for (int k = 0; k < 3; ++k) u[k] = t[k] == 0 ? 0 : t[k] + 3;
    m.triangles.push_back(u);
  }
  ExpectInvalid(SolidFromMesh(m), "not 2-manifold: vertex 0");
}

TEST(SolidFromMesh, RefusesInconsistentOrientation) {
  TriangleMesh m = Tetrahedron();
  std::swap(m.triangles[2][1], m.triangles[2][2]);
  ExpectInvalid(SolidFromMesh(m), "not consistently oriented: faces");
}

TEST(SolidFromMesh, RefusesIntersectingComponents) {
  TriangleMesh m = Merged(Tetrahedron(), Translated(Tetrahedron(), {0.2, 0.2, 0.2}));
  ExpectInvalid(SolidFromMesh(m), "self-intersecting: faces");
}

TEST(SolidFromMesh, RefusesTouchingComponents) {
  auto a = MakeBox({0, 0, 0}, {1, 1, 1});
  auto b = MakeBox({1, 0, 0}, {2, 1, 1});
  ExpectInvalid(SolidFromMesh(Merged(a->mesh(), b->mesh())), "self-intersecting");
}

TEST(MakeBox, RefusesEmptyBox) {
  ExpectInvalid(MakeBox({0, 0, 0}, {1, 0, 1}), "empty box: min.y = 0 is not below max.y = 0");
}

TEST(MakeBox, IsAValidClosedMesh) {
  auto b = MakeBox({0, 0, 0}, {1, 2, 3});
  ASSERT_TRUE(b.ok());
  MeshRepairs repairs;
  auto s = SolidFromMesh(b->mesh(), &repairs);
  ASSERT_TRUE(s.ok()) << s.status();
  EXPECT_FALSE(repairs.reoriented);
}

TEST(MakeConvexHull, RefusesDegenerateInput) {
  ExpectInvalid(MakeConvexHull({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}), "degenerate hull: 3 points");
  ExpectInvalid(MakeConvexHull({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}, {4, 0, 0}}),
                "all 5 points lie in one plane");
  ExpectInvalid(MakeConvexHull({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}), "one plane");
}

TEST(MakeConvexHull, HullOfACubeAndInnerPoints) {
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 8; ++i) pts.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  pts.emplace_back(0.5, 0.5, 0.5);
  auto h = MakeConvexHull(pts);
  ASSERT_TRUE(h.ok()) << h.status();
  EXPECT_EQ(h->mesh().vertices.size(), 8u);
  EXPECT_EQ(h->mesh().triangles.size(), 12u);
  EXPECT_TRUE(SolidFromMesh(h->mesh()).ok());
}

TEST(MakeConvexHull, ManyPointsKeepEveryHullVertex) {
  // Thousands of points inside a cube and on its faces, and its corners: the hull is the cube,
  // whatever is dropped before the hull is computed. A sphere's points are all on its hull.
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 5000; ++i) pts.emplace_back(u(rng), u(rng), u(rng));
  for (int i = 0; i < 500; ++i) pts.emplace_back(u(rng), u(rng), 1);  // on the top face
  for (int i = 0; i < 8; ++i) pts.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  auto cube = MakeConvexHull(pts);
  ASSERT_TRUE(cube.ok()) << cube.status();
  EXPECT_EQ(cube->mesh().vertices.size(), 8u);
  std::vector<Eigen::Vector3d> sphere;
  for (int i = 0; i < 400; ++i) {
    const Eigen::Vector3d d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
    sphere.push_back(d.normalized());
  }
  auto ball = MakeConvexHull(sphere);
  ASSERT_TRUE(ball.ok()) << ball.status();
  EXPECT_EQ(ball->mesh().vertices.size(), 400u);
}

Polygon2 Square(double x0, double y0, double x1, double y1) {
  return Polygon2{{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, {}};
}

TEST(MakeExtrudedPolygon, SquareWithHole) {
  Polygon2 p;
  p.outer = {{0, 0}, {0, 4}, {4, 4}, {4, 0}};  // clockwise: normalized
  p.holes = {{{1, 1}, {3, 1}, {3, 3}, {1, 3}}};
  auto s = MakeExtrudedPolygon({p}, 0, 2);
  ASSERT_TRUE(s.ok()) << s.status();
  EXPECT_EQ(s->kind(), Solid::Kind::kPrism);
  MeshRepairs repairs;
  auto v = SolidFromMesh(s->mesh(), &repairs);
  ASSERT_TRUE(v.ok()) << v.status();
  EXPECT_FALSE(repairs.reoriented);
  EXPECT_EQ(v->component_vertices().size(), 1u);
}

TEST(MakeExtrudedPolygon, RefusesBadFootprints) {
  Polygon2 bowtie;
  bowtie.outer = {{0, 0}, {2, 2}, {2, 0}, {0, 2}};
  ExpectInvalid(MakeExtrudedPolygon({bowtie}, 0, 1), "outer ring is not simple: edges 0 and 2");
  Polygon2 outside;
  outside.outer = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  outside.holes = {{{2, 2}, {3, 2}, {3, 3}}};
  ExpectInvalid(MakeExtrudedPolygon({outside}, 0, 1),
                "hole 0 point 0 is not inside its outer ring");
  Polygon2 two_points;
  two_points.outer = {{0, 0}, {1, 0}};
  ExpectInvalid(MakeExtrudedPolygon({two_points}, 0, 1), "has 2 points");
  Polygon2 a;
  a.outer = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  Polygon2 b;
  b.outer = {{1, 1}, {3, 1}, {3, 3}, {1, 3}};
  ExpectInvalid(MakeExtrudedPolygon({a, b}, 0, 1), "cross (rings may touch at points only)");
  Polygon2 c;
  c.outer = {{2, 0}, {3, 0}, {3, 2}, {2, 2}};  // shares an edge with a
  ExpectInvalid(MakeExtrudedPolygon({a, c}, 0, 1), "overlap (rings may touch at points only)");
  ExpectInvalid(MakeExtrudedPolygon({a}, 1, 1), "empty extrusion");
}

TEST(MakeExtrudedPolygon, RingsTouchingAtPoints) {
  // Two squares meeting at a corner, and a hole touching its shell at a vertex and at a point in
  // the middle of an edge: regular regions whose prisms are pinched along vertical edges.
  Polygon2 a = Square(0, 0, 2, 2), b = Square(2, 2, 4, 4);
  auto corner = MakeExtrudedPolygon({a, b}, 0, 1);
  ASSERT_TRUE(corner.ok()) << corner.status();
  Polygon2 h = Square(0, 0, 4, 4);
  h.holes.push_back({{0, 0}, {1, 2}, {2, 1}});
  h.holes.push_back({{3, 1}, {4, 2}, {3, 3}});
  auto touching = MakeExtrudedPolygon({h}, 0, 1);
  ASSERT_TRUE(touching.ok()) << touching.status();
  // As mesh files hold them: with the pinch's vertices duplicated (the mesh touches itself) or
  // shared (edges of four faces). Either is recognized as a prism and rebuilt from its footprint.
  for (const Solid* s : {&*corner, &*touching}) {
    TriangleMesh merged;
    std::map<std::tuple<double, double, double>, std::uint32_t> index;
    std::vector<std::uint32_t> remap;
    for (const auto& v : s->mesh().vertices) {
      auto [it, added] = index.emplace(std::make_tuple(v.x(), v.y(), v.z()),
                                       static_cast<std::uint32_t>(merged.vertices.size()));
      if (added) merged.vertices.push_back(v);
      remap.push_back(it->second);
    }
    for (const auto& t : s->mesh().triangles) {
      merged.triangles.push_back({remap[t[0]], remap[t[1]], remap[t[2]]});
    }
    for (const TriangleMesh* m : {&s->mesh(), static_cast<const TriangleMesh*>(&merged)}) {
      MeshRepairs repairs;
      auto v = SolidFromMesh(*m, &repairs);
      ASSERT_TRUE(v.ok()) << v.status();
      EXPECT_TRUE(repairs.rebuilt_as_prism);
      EXPECT_EQ(v->kind(), Solid::Kind::kPrism);
      EXPECT_TRUE(v->pinched());
    }
  }
}

// Rings that touch only at vertices, yet cross or nest wrongly (review findings).
TEST(MakeExtrudedPolygon, RefusesRingsCrossingAtVertices) {
  Polygon2 square{{{0, 0}, {2, 0}, {2, 2}, {0, 2}}, {}};
  Polygon2 diamond{{{1, -1}, {3, 1}, {1, 3}, {-1, 1}}, {}};
  ExpectInvalid(MakeExtrudedPolygon({square, diamond}, 0, 1), "polygons 0 and 1 overlap");
  Polygon2 u{{{0, 0}, {3, 0}, {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}}, {}};
  u.holes.push_back({{1, 2}, {2, 2}, {1.5, 1}});
  ExpectInvalid(MakeExtrudedPolygon({u}, 0, 1), "hole 0 is not inside its outer ring");
  Polygon2 notch{{{0, 0}, {4, 0}, {4, 4}, {3, 4}, {3, 2}, {2, 1}, {1, 2}, {1, 4}, {0, 4}}, {}};
  notch.holes.push_back({{0.5, 2}, {0.5, 0.5}, {3.5, 0.5}, {3.5, 2}});
  ExpectInvalid(MakeExtrudedPolygon({notch}, 0, 1), "hole 0 is not inside its outer ring");
  Polygon2 nested{{{0, 0}, {6, 0}, {6, 6}, {0, 6}}, {}};
  nested.holes.push_back({{1, 1}, {5, 1}, {5, 5}, {1, 5}});
  nested.holes.push_back({{3, 1}, {5, 3}, {3, 5}, {1, 3}});
  ExpectInvalid(MakeExtrudedPolygon({nested}, 0, 1), "holes 0 and 1 overlap");
}

TEST(SolidFromMesh, PinchedMeshesThatAreNotPrismsAreStillRefused) {
  // Two tetrahedra sharing an edge: not 2-manifold, not a prism.
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 1}, {0, -1, 1}, {0, 1, -1}, {0, -1, -1}};
  m.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 2, 3}, {1, 3, 2},
                 {0, 4, 1}, {1, 5, 0}, {0, 5, 4}, {1, 4, 5}};
  auto v = SolidFromMesh(m);
  ASSERT_FALSE(v.ok());
  EXPECT_THAT(std::string(v.status().message()), HasSubstr("not"));
}

TEST(MakeFrustum, IsConvexAndClosed) {
  Pose apex;
  apex.translation = {1, 2, 3};
  apex.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  auto f = MakeFrustum(apex, 1.0, 0.7, 0.5, 10);
  ASSERT_TRUE(f.ok()) << f.status();
  EXPECT_TRUE(f->convex());
  EXPECT_EQ(f->mesh().vertices.size(), 8u);
  EXPECT_TRUE(SolidFromMesh(f->mesh()).ok());
  auto pyramid = MakeFrustum(apex, 1.0, 0.7, 0, 10);
  ASSERT_TRUE(pyramid.ok());
  EXPECT_EQ(pyramid->mesh().vertices.size(), 5u);
  ExpectInvalid(MakeFrustum(apex, 4, 0.7, 0.5, 10), "field of view out of range");
  ExpectInvalid(MakeFrustum(apex, 1, 0.7, 5, 1), "distances out of range");
}

}  // namespace
}  // namespace qstrr::geometry

namespace qstrr::geometry {
namespace {

// A floor plan of 10,000 vertices: validation and extrusion are n log n (box intersection),
// not quadratic (a review found 2.7 s for this; it takes a fraction of a second now).
TEST(MakeExtrudedPolygon, LargeFootprint) {
  Polygon2 star;
  const int n = 10000;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n, r = i % 2 == 0 ? 100 : 90;
    star.outer.emplace_back(r * std::cos(a), r * std::sin(a));
  }
  auto s = MakeExtrudedPolygon({star}, 0, 3);
  ASSERT_TRUE(s.ok()) << s.status();
  EXPECT_EQ(s->mesh().vertices.size(), 2u * n);
}

}  // namespace
}  // namespace qstrr::geometry
