#include "clients/cli/shape_flags.h"

#include <fstream>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace qstrr::cli {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

TEST(ParseExtrusionTest, PolygonsHolesAndHeights) {
  absl::StatusOr<qstrr::v1::ExtrudedPolygon> e =
      ParseExtrusion("0 0, 4 0, 4 3, 0 3; 1 1, 2 1, 2 2 | 5 0, 6 0, 6 1, 5 0", "0, 2.5");
  ASSERT_TRUE(e.ok()) << e.status();
  ASSERT_EQ(e->polygons_size(), 2);
  EXPECT_THAT(e->polygons(0).outer().xy(), ElementsAre(0, 0, 4, 0, 4, 3, 0, 3));
  ASSERT_EQ(e->polygons(0).holes_size(), 1);
  EXPECT_THAT(e->polygons(0).holes(0).xy(), ElementsAre(1, 1, 2, 1, 2, 2));
  // The closing point that repeats the first is dropped.
  EXPECT_THAT(e->polygons(1).outer().xy(), ElementsAre(5, 0, 6, 0, 6, 1));
  EXPECT_EQ(e->z_min(), 0);
  EXPECT_EQ(e->z_max(), 2.5);
}

TEST(ParseExtrusionTest, RefusalsNameWhere) {
  EXPECT_THAT(ParseExtrusion("0 0, 1 0, 1 1 | 0 0, 1", "0,1").status().message(),
              HasSubstr("polygon 2 outer ring point 2"));
  EXPECT_THAT(ParseExtrusion("0 0, 1 0, 1 1; 0 0, 1 0", "0,1").status().message(),
              HasSubstr("polygon 1 hole 1: a ring needs at least 3"));
  EXPECT_THAT(ParseExtrusion("0 0, 1 0, 1 1", "1").status().message(), HasSubstr("--z"));
  EXPECT_THAT(ParseExtrusion("0 0 0, 1 0, 1 1", "0,1").status().message(), HasSubstr("point 1"));
}

// --mesh reads what `shape check` reads: OFF, PLY and OBJ (issue 13: it read only ASCII OFF).
class ReadMeshFileTest : public ::testing::Test {
 protected:
  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = ::testing::TempDir() + "/" + name;
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }
};

TEST_F(ReadMeshFileTest, OffPlyAndObj) {
  const std::string off =
      "OFF\n# a tetrahedron\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
      "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3  255 0 0\n";
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  const std::string obj =
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  for (const std::string& path : {Write("t.off", off), Write("t.ply", ply), Write("t.obj", obj)}) {
    absl::StatusOr<qstrr::v1::Mesh> m = ReadMeshFile(path);
    ASSERT_TRUE(m.ok()) << path << ": " << m.status();
    EXPECT_EQ(m->vertices_f64_size(), 12) << path;
    EXPECT_THAT(m->indices(), ElementsAre(0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3)) << path;
  }
}

TEST_F(ReadMeshFileTest, ErrorsNameTheFileAndLine) {
  const std::string path = Write("q.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n1 1 0\n3 0 1 3\n");
  EXPECT_THAT(ReadMeshFile(path).status().message(), HasSubstr("q.off:6"));
  EXPECT_THAT(ReadMeshFile(Write("q.stl", "solid")).status().message(), HasSubstr("q.stl"));
}

TEST(ParseShapeJsonTest, ProtobufJson) {
  absl::StatusOr<qstrr::v1::Shape> s =
      ParseShapeJson(R"({"box": {"min": {"x": -1}, "max": {"x": 1, "y": 2, "z": 3}}})", "s.json");
  ASSERT_TRUE(s.ok()) << s.status();
  EXPECT_EQ(s->box().min().x(), -1);
  EXPECT_EQ(s->box().max().z(), 3);
  EXPECT_THAT(ParseShapeJson(R"({"sphere": {}})", "s.json").status().message(),
              HasSubstr("s.json: not a qstrr.v1.Shape"));
}

TEST(ShapeFlagsTest, OneShapeAtATime) {
  ParsedArgs p;
  p.flags = {{"--box", "0,0,0,1,1,1"}, {"--hull", "0,0,0"}};
  ArgReader r(&p);
  qstrr::v1::Shape shape;
  EXPECT_FALSE(ReadShapeFlags(r, &shape));
  EXPECT_THAT(r.status().message(), HasSubstr("--box and --hull both give a shape"));

  ParsedArgs q;
  q.flags = {{"--frustum", "0,0,0,1,0,0,0,1.2,0.9,0.1,10"}, {"--mass", "2"}};
  ArgReader r2(&q);
  EXPECT_TRUE(ReadShapeFlags(r2, &shape));
  EXPECT_EQ(shape.frustum().far(), 10);
  qstrr::v1::PhysicalAttributes attrs;
  attrs.set_material("wood");
  EXPECT_TRUE(ReadAttributeFlags(r2, &attrs));
  EXPECT_EQ(attrs.mass(), 2);
  EXPECT_EQ(attrs.material(), "wood");  // kept: not on the command line
}

}  // namespace
}  // namespace qstrr::cli
