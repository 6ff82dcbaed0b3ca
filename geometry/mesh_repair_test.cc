#include "geometry/mesh_repair.h"

#include <algorithm>
#include <utility>
#include <vector>

#include "geometry/mass_properties.h"
#include "geometry/shapes.h"
#include "geometry/test_meshes.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace qstrr::geometry {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

using testing::Merged;
using testing::Translated;

// The box [lo, hi] as 12 outward triangles.
TriangleMesh Box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  return MakeBox(lo, hi)->mesh();
}

double Volume(const TriangleMesh& m) { return ComputeMassProperties(m, 1.0).volume; }

// The solid of `mesh` repaired, after checking that the repair's log reads `log`.
absl::StatusOr<Solid> RepairedSolid(const TriangleMesh& mesh, absl::string_view log,
                                    const MeshRepairOptions& options = {}) {
  auto r = RepairMesh(mesh, options);
  if (!r.ok()) return r.status();
  EXPECT_EQ(r->log.ToString(), log);
  return SolidFromMesh(r->mesh);
}

// The unit cube with vertex 8 at `m` on (or near) its top front edge from corner 4 (0, 0, 1) to
// corner 5 (1, 0, 1), as a triangulator leaves a T-junction: the front face uses vertex 8, and
// the top face closes the gap with the sliver (4, 8, 5).
TriangleMesh CubeWithTJunction(const Eigen::Vector3d& m) {
  TriangleMesh c;
  c.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 0, 1},
                {1, 0, 1}, {0, 1, 1}, {1, 1, 1}, m};
  c.triangles = {
      {0, 2, 3}, {0, 3, 1},             // bottom
      {0, 1, 5}, {0, 5, 8}, {0, 8, 4},  // front (y = 0) through vertex 8
      {4, 8, 5}, {4, 5, 7}, {4, 7, 6},  // top, with the sliver
      {2, 6, 7}, {2, 7, 3},             // back
      {0, 4, 6}, {0, 6, 2},             // left
      {1, 3, 7}, {1, 7, 5},             // right
  };
  return c;
}

TEST(RepairMesh, FlipsTheZeroAreaTriangleOfATJunction) {
  const TriangleMesh cube = CubeWithTJunction({0.5, 0, 1});
  ASSERT_THAT(std::string(SolidFromMesh(cube).status().message()),
              StartsWith("degenerate face: face 5"));
  auto r = RepairMesh(cube);
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->log.removed_slivers, 1);
  EXPECT_EQ(r->log.ToString(), "removed 1 sliver");
  // A flip moves no vertex: the same vertices, the same number of faces.
  EXPECT_EQ(r->mesh.vertices, cube.vertices);
  EXPECT_EQ(r->mesh.triangles.size(), cube.triangles.size());
  auto s = SolidFromMesh(r->mesh);
  ASSERT_TRUE(s.ok()) << s.status();
  EXPECT_DOUBLE_EQ(Volume(s->mesh()), 1.0);
}

TEST(RepairMesh, FlipsASliverThatARoundingErrorFolded) {
  // Vertex 8 a rounding error above the edge: the sliver (4, 8, 5) faces into the cube and
  // overlaps the front face.
  const TriangleMesh cube = CubeWithTJunction({0.5, 0, 1 + 1e-15});
  ASSERT_THAT(std::string(SolidFromMesh(cube).status().message()), StartsWith("self-intersecting"));
  auto s = RepairedSolid(cube, "removed 1 sliver");
  ASSERT_TRUE(s.ok()) << s.status();
  EXPECT_NEAR(Volume(s->mesh()), 1.0, 1e-14);
}

TEST(RepairMesh, LeavesATriangleTallerThanTheSliverHeight) {
  // One micrometre and a half above the edge: a real (if small) ridge, not a sliver.
  const TriangleMesh cube = CubeWithTJunction({0.5, 0, 1 + 1.5e-6});
  auto r = RepairMesh(cube);
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->log.removed_slivers, 0);
  EXPECT_THAT(std::string(SolidFromMesh(r->mesh).status().message()),
              StartsWith("self-intersecting"));
  // With a bound above it, it is one.
  auto coarse = RepairMesh(cube, {.sliver_height = 2e-6});
  ASSERT_TRUE(coarse.ok()) << coarse.status();
  EXPECT_EQ(coarse->log.removed_slivers, 1);
  EXPECT_TRUE(SolidFromMesh(coarse->mesh).ok());
}

TEST(RepairMesh, WeldsTheDuplicateVerticesOfATriangleSoup) {
  // Each triangle with vertices of its own, as STL writes a mesh.
  const TriangleMesh box = Box({0, 0, 0}, {1, 2, 3});
  TriangleMesh soup;
  for (const auto& t : box.triangles) {
    const std::uint32_t n = static_cast<std::uint32_t>(soup.vertices.size());
    for (std::uint32_t v : t) soup.vertices.push_back(box.vertices[v]);
    soup.triangles.push_back({n, n + 1, n + 2});
  }
  ASSERT_THAT(std::string(SolidFromMesh(soup).status().message()), StartsWith("not closed"));
  auto r = RepairMesh(soup);
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->log.welded_vertices, 36 - 8);
  EXPECT_EQ(r->log.ToString(), "welded 28 vertices");
  EXPECT_EQ(r->mesh.vertices.size(), 8u);
  auto s = SolidFromMesh(r->mesh);
  ASSERT_TRUE(s.ok()) << s.status();
  EXPECT_DOUBLE_EQ(Volume(s->mesh()), 6.0);
}

TEST(RepairMesh, UnitesRatherThanWeldsBodiesThatShareCornerPositions) {
  // Closed bodies sharing the positions (not the indices) of the face x = 1: welding them would
  // pinch them together along its edges; their union joins them.
  const TriangleMesh two = Merged(Box({0, 0, 0}, {1, 1, 1}), Box({1, 0, 0}, {2, 1, 1}));
  auto s = RepairedSolid(two, "united 2 bodies into 1");
  ASSERT_TRUE(s.ok()) << s.status();
  EXPECT_DOUBLE_EQ(Volume(s->mesh()), 2.0);
}

TEST(RepairMesh, KeepsOneCopyOfADuplicatedTriangle) {
  TriangleMesh box = Box({0, 0, 0}, {1, 1, 1});
  box.triangles.push_back(box.triangles[3]);
  ASSERT_FALSE(SolidFromMesh(box).ok());
  auto s = RepairedSolid(box, "removed 1 duplicate face");
  ASSERT_TRUE(s.ok()) << s.status();
  EXPECT_DOUBLE_EQ(Volume(s->mesh()), 1.0);
}

TEST(RepairMesh, RemovesTheFacesWhereTwoBodiesAreGlued) {
  // Two boxes that share the four vertices and the two triangles of the face x = 1, each box
  // with its own copy of them, in its own orientation (a sweep made in two pieces).
  TriangleMesh glued = Box({0, 0, 0}, {1, 1, 1});
  const TriangleMesh right = Box({1, 0, 0}, {2, 1, 1});
  // right's vertices at the positions of glued's are glued's.
  std::vector<std::uint32_t> index;
  for (const auto& v : right.vertices) {
    auto at = std::find(glued.vertices.begin(), glued.vertices.end(), v);
    index.push_back(static_cast<std::uint32_t>(at - glued.vertices.begin()));
    if (at == glued.vertices.end()) glued.vertices.push_back(v);
  }
  for (const auto& t : right.triangles) {
    glued.triangles.push_back({index[t[0]], index[t[1]], index[t[2]]});
  }
  ASSERT_THAT(std::string(SolidFromMesh(glued).status().message()), StartsWith("not 2-manifold"));
  auto s = RepairedSolid(glued, "removed 4 faces glued to their reverses");
  ASSERT_TRUE(s.ok()) << s.status();
  EXPECT_DOUBLE_EQ(Volume(s->mesh()), 2.0);
}

TEST(RepairMesh, TurnsAFaceToAgreeWithItsNeighbours) {
  TriangleMesh box = Box({0, 0, 0}, {1, 1, 1});
  std::swap(box.triangles[7][1], box.triangles[7][2]);
  ASSERT_THAT(std::string(SolidFromMesh(box).status().message()),
              StartsWith("not consistently oriented"));
  auto s = RepairedSolid(box, "reoriented 1 face");
  ASSERT_TRUE(s.ok()) << s.status();
  EXPECT_DOUBLE_EQ(Volume(s->mesh()), 1.0);
}

TEST(RepairMesh, UnitesTheBodiesOfAnAssembly) {
  // A frame and a pane set into it face to face (the pane's face lies inside the frame's, a
  // T-junction at each of its corners), and a handle that overlaps the frame; a body apart from
  // them all is kept as it is.
  const TriangleMesh frame = Box({0, 0, 0}, {1, 1, 1});
  const TriangleMesh pane = Box({1, 0.25, 0.25}, {2, 0.75, 0.75});
  const TriangleMesh handle = Box({0.5, 0.5, 0.9}, {0.75, 0.75, 1.5});
  const TriangleMesh apart = Box({5, 5, 5}, {6, 6, 6});
  const TriangleMesh assembly = Merged(Merged(Merged(frame, pane), apart), handle);
  ASSERT_THAT(std::string(SolidFromMesh(assembly).status().message()),
              StartsWith("self-intersecting"));
  auto s = RepairedSolid(assembly, "united 3 bodies into 1");
  ASSERT_TRUE(s.ok()) << s.status();
  EXPECT_EQ(FacesByComponent(s->mesh()).size(), 2u);
  // 1 + 0.25 (the pane) + 0.0625 * 0.5 (the handle above the frame) + 1 (apart).
  EXPECT_NEAR(Volume(s->mesh()), 1 + 0.25 + 0.03125 + 1, 1e-12);
}

TEST(RepairMesh, RefusesBodiesThatTouchAlongAnEdgeOnly) {
  const TriangleMesh two = Merged(Box({0, 0, 0}, {1, 1, 1}), Box({1, 1, 0}, {2, 2, 1}));
  auto r = RepairMesh(two);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(r.status().message(),
            "body 1 could not be united with the bodies it meets: the union is not 2-manifold "
            "(they touch along an edge)");
}

TEST(RepairMesh, RefusesToUniteAnOpenBody) {
  TriangleMesh open = Box({0.5, 0.5, 0.5}, {2, 2, 2});
  open.triangles.pop_back();
  auto r = RepairMesh(Merged(Box({0, 0, 0}, {1, 1, 1}), open));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message(), "body 1 is open");
}

TEST(RepairMesh, LeavesBodiesThatTouchAtAVertexOnlyToTheMeshCheck) {
  // Their union touches itself at the vertex (1, 1, 1): RepairMesh does not test the whole
  // union for self-intersections, SolidFromMesh does.
  auto r = RepairMesh(Merged(Box({0, 0, 0}, {1, 1, 1}), Box({1, 1, 1}, {2, 2, 2})));
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_THAT(std::string(SolidFromMesh(r->mesh).status().message()),
              StartsWith("self-intersecting"));
}

TEST(RepairMesh, IsDeterministic) {
  const TriangleMesh assembly =
      Merged(Merged(Box({0, 0, 0}, {1, 1, 1}), Box({0.3, 0.3, 0.3}, {1.7, 0.6, 0.6})),
             Translated(CubeWithTJunction({0.5, 0, 1}), {0.5, 0.5, 0.5}));
  auto a = RepairMesh(assembly);
  auto b = RepairMesh(assembly);
  ASSERT_TRUE(a.ok()) << a.status();
  ASSERT_TRUE(b.ok()) << b.status();
  EXPECT_EQ(a->log.ToString(), "removed 1 sliver, united 3 bodies into 1");
  EXPECT_TRUE(SolidFromMesh(a->mesh).ok());
  EXPECT_EQ(a->mesh.vertices, b->mesh.vertices);
  EXPECT_EQ(a->mesh.triangles, b->mesh.triangles);
}

TEST(RepairMesh, ChangesNothingInAValidMesh) {
  const TriangleMesh box = Box({0, 0, 0}, {1, 1, 1});
  auto r = RepairMesh(box);
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_TRUE(r->log.Empty());
  EXPECT_EQ(r->log.ToString(), "");
  EXPECT_EQ(r->mesh.vertices, box.vertices);
  EXPECT_EQ(r->mesh.triangles, box.triangles);
}

TEST(MeshRepairLog, SaysWhatWasDoneInOrder) {
  MeshRepairLog log;
  log.welded_vertices = 1;
  log.removed_duplicate_faces = 2;
  log.removed_glued_faces = 1;
  log.split_vertices = 2;
  log.reoriented_faces = 3;
  log.removed_slivers = 4;
  log.united_bodies = 7;
  log.bodies_after_union = 1;
  EXPECT_EQ(log.ToString(),
            "welded 1 vertex, removed 2 duplicate faces, removed 1 face glued to its reverse, "
            "split 2 pinched vertices, reoriented 3 faces, removed 4 slivers, united 7 bodies "
            "into 1");
}

}  // namespace
}  // namespace qstrr::geometry
