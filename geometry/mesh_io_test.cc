#include "geometry/mesh_io.h"

#include <sys/stat.h>

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "Eigen/Core"
#include "Eigen/Geometry"
#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace qstrr::geometry {
namespace {

using ::testing::HasSubstr;

constexpr double kPi = 3.14159265358979323846;

// The unit cube, with coordinates that a short decimal would not round-trip.
TriangleMesh AwkwardCube() {
  TriangleMesh mesh;
  for (int i = 0; i < 8; ++i) {
    mesh.vertices.push_back(
        Eigen::Vector3d((i & 1) + 0.1, ((i >> 1) & 1) / 3.0, ((i >> 2) & 1) * 1e300 - 5e-324));
  }
  mesh.vertices[7] = Eigen::Vector3d(123456789.123456789, -1e-300, 2.0 / 7);
  mesh.triangles = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                    {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  return mesh;
}

void ExpectSameMesh(const TriangleMesh& got, const TriangleMesh& want) {
  ASSERT_EQ(got.vertices.size(), want.vertices.size());
  for (std::size_t i = 0; i < want.vertices.size(); ++i) {
    EXPECT_EQ(got.vertices[i], want.vertices[i]) << "vertex " << i;
  }
  EXPECT_EQ(got.triangles, want.triangles);
}

absl::StatusOr<TriangleMesh> Ok(absl::StatusOr<TriangleMesh> mesh) {
  EXPECT_TRUE(mesh.ok()) << mesh.status();
  return mesh;
}

Eigen::Vector3d AreaVector(const TriangleMesh& mesh, const std::array<std::uint32_t, 3>& t) {
  const Eigen::Vector3d& a = mesh.vertices[t[0]];
  return 0.5 * (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a);
}

// ---------------------------------------------------------------------------------------------
// Round trips.

TEST(MeshIoTest, OffRoundTrip) {
  const TriangleMesh cube = AwkwardCube();
  absl::StatusOr<TriangleMesh> read = Ok(ParseOff(WriteOff(cube), "c.off"));
  ASSERT_TRUE(read.ok());
  ExpectSameMesh(*read, cube);
}

TEST(MeshIoTest, ObjRoundTrip) {
  const TriangleMesh cube = AwkwardCube();
  absl::StatusOr<TriangleMesh> read = Ok(ParseObj(WriteObj(cube), "c.obj"));
  ASSERT_TRUE(read.ok());
  ExpectSameMesh(*read, cube);
}

TEST(MeshIoTest, PlyRoundTrips) {
  const TriangleMesh cube = AwkwardCube();
  for (bool binary : {false, true}) {
    const std::string bytes = WritePly(cube, binary);
    EXPECT_THAT(bytes, HasSubstr(binary ? "format binary_little_endian 1.0\n" : "format ascii"));
    absl::StatusOr<TriangleMesh> read = Ok(ParsePly(bytes, "c.ply"));
    ASSERT_TRUE(read.ok());
    ExpectSameMesh(*read, cube);
  }
  // Binary: header, 8 * 3 doubles, 12 * (uchar + 3 uint).
  const std::string binary = WritePly(cube, true);
  EXPECT_EQ(binary.size() - binary.find("end_header\n") - 11, 8 * 24 + 12 * 13);
}

TEST(MeshIoTest, EmptyMeshRoundTrips) {
  EXPECT_TRUE(Ok(ParseOff(WriteOff({}), "e.off"))->vertices.empty());
  EXPECT_TRUE(Ok(ParseObj(WriteObj({}), "e.obj"))->vertices.empty());
  EXPECT_TRUE(Ok(ParsePly(WritePly({}, true), "e.ply"))->vertices.empty());
}

// ---------------------------------------------------------------------------------------------
// OFF.

TEST(MeshIoTest, OffVariantsAndComments) {
  const char* const kTexts[] = {
      // No header, counts without edges.
      "4 1\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n",
      // Header and counts on one line, comments, blank lines, CRLF.
      "OFF 4 1 0 # counts\r\n\r\n# vertices\r\n0 0 0\r\n1 0 0\r\n0 1 0\r\n0 0 1\r\n3 0 1 2\r\n",
      // Colours on vertices and faces.
      "COFF\n4 1 0\n0 0 0 1 0 0 1\n1 0 0 0 1 0 1\n0 1 0 0 0 1 1\n0 0 1 1 1 1 1\n3 0 1 2 0.5 0.5 "
      "0.5 1\n",
      // Normals.
      "NOFF\n4 1 6\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n0 0 1 0 0 1\n3 0 1 2\n",
      "STCNOFF\n4 1 0\n0 0 0 0 0 1 1 0 0 1\n1 0 0 0 0 1 0 1 0 1 1 1\n0 1 0 0 0 1 0 0 1 1 0 1\n"
      "0 0 1 0 0 1 1 1 1 1 0 0\n3 0 1 2 255 0 0\n",
  };
  for (const char* text : kTexts) {
    absl::StatusOr<TriangleMesh> mesh = Ok(ParseOff(text, "v.off"));
    ASSERT_TRUE(mesh.ok()) << text;
    ASSERT_EQ(mesh->vertices.size(), 4) << text;
    EXPECT_EQ(mesh->vertices[3], Eigen::Vector3d(0, 0, 1)) << text;
    EXPECT_EQ(mesh->triangles, (std::vector<std::array<std::uint32_t, 3>>{{0, 1, 2}})) << text;
  }
}

TEST(MeshIoTest, QuadBecomesTwoTriangles) {
  absl::StatusOr<TriangleMesh> mesh =
      Ok(ParseOff("OFF\n4 1 0\n0 0 0\n2 0 0\n2 1 0\n0 1 0\n4 0 1 2 3\n", "q.off"));
  ASSERT_TRUE(mesh.ok());
  EXPECT_EQ(mesh->triangles, (std::vector<std::array<std::uint32_t, 3>>{{0, 1, 2}, {0, 2, 3}}));
}

// Embeds the 2-D polygon in a tilted plane far from the origin, reads it as one OFF face and
// checks that its triangles are n - 2, face the polygon's way and cover exactly its area.
void ExpectTriangulatedExactly(const std::vector<Eigen::Vector2d>& polygon) {
  SCOPED_TRACE(::testing::Message() << polygon.size() << "-gon");
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(1.1, Eigen::Vector3d(0.3, -1, 0.6).normalized()).toRotationMatrix();
  const Eigen::Vector3d offset(1000, -250, 40);
  double area = 0;  // shoelace
  std::string off = absl::StrCat("OFF\n", polygon.size(), " 1 0\n");
  std::string face = absl::StrCat(polygon.size());
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d& p = polygon[i];
    const Eigen::Vector2d& q = polygon[(i + 1) % polygon.size()];
    area += 0.5 * (p.x() * q.y() - q.x() * p.y());
    const Eigen::Vector3d v = r * Eigen::Vector3d(p.x(), p.y(), 0) + offset;
    absl::StrAppendFormat(&off, "%.17g %.17g %.17g\n", v.x(), v.y(), v.z());
    absl::StrAppend(&face, " ", i);
  }
  ASSERT_GT(area, 0);
  absl::StatusOr<TriangleMesh> mesh = Ok(ParseOff(absl::StrCat(off, face, "\n"), "p.off"));
  ASSERT_TRUE(mesh.ok());
  ASSERT_EQ(mesh->triangles.size(), polygon.size() - 2);
  const Eigen::Vector3d normal = r.col(2);
  double sum = 0;
  for (const auto& t : mesh->triangles) {
    const Eigen::Vector3d a = AreaVector(*mesh, t);
    EXPECT_GT(a.dot(normal), 1e-9) << t[0] << " " << t[1] << " " << t[2];
    sum += a.norm();
  }
  EXPECT_NEAR(sum, area, 1e-9 * area);
}

TEST(MeshIoTest, NonConvexPolygonsTriangulateExactly) {
  // An L starting at (2, 1), where the fan from the first vertex would leave the polygon.
  ExpectTriangulatedExactly({{2, 1}, {1, 1}, {1, 2}, {0, 2}, {0, 0}, {2, 0}});
  // A five-pointed star.
  std::vector<Eigen::Vector2d> star;
  for (int i = 0; i < 10; ++i) {
    const double angle = kPi / 2 + i * kPi / 5;
    const double radius = i % 2 == 0 ? 1 : 0.38;
    star.push_back(radius * Eigen::Vector2d(std::cos(angle), std::sin(angle)));
  }
  ExpectTriangulatedExactly(star);
  // A comb: teeth up from a base, every other vertex reflex.
  ExpectTriangulatedExactly({{0, 0},
                             {7, 0},
                             {7, 3},
                             {6, 3},
                             {6, 1},
                             {5, 1},
                             {5, 3},
                             {4, 3},
                             {4, 1},
                             {3, 1},
                             {3, 3},
                             {2, 3},
                             {2, 1},
                             {1, 1},
                             {1, 3},
                             {0, 3}});
  // A square with a vertex in the middle of each side (collinear corners).
  ExpectTriangulatedExactly({{0, 0}, {1, 0}, {2, 0}, {2, 1}, {2, 2}, {1, 2}, {0, 2}, {0, 1}});
  // A dart, where the fan from the first vertex would again leave the polygon.
  ExpectTriangulatedExactly({{0, 0}, {3, 1}, {0, 2}, {1, 1}});
}

// ---------------------------------------------------------------------------------------------
// OBJ.

TEST(MeshIoTest, ObjSlashFormsAndSkippedStatements) {
  const char* const kText =
      "# a square pyramid\n"
      "mtllib pyramid.mtl\n"
      "o pyramid\n"
      "v 0 0 0\nv 1 0 0 1.0\nv 1 1 0\nv 0 1 0 0.5 0.5 0.5\nv 0.5 0.5 1\n"
      "vt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 -1\nvn 0 -1 1\n"
      "g base\nusemtl stone\ns off\n"
      "f 1/1/1 4/2/1 3/3/1 2//1\n"
      "g sides\ns 1\n"
      "f 1/1 2/2 5/3\n"
      "f 2//2 3//2 5//2\n"
      "f 3 4 \\\n 5\n"  // continued on the next line
      "fo 4/1/2 1/2/2 5/3/2\n"
      "l 1 2 3\n";
  absl::StatusOr<TriangleMesh> mesh = Ok(ParseObj(kText, "p.obj"));
  ASSERT_TRUE(mesh.ok());
  EXPECT_EQ(mesh->vertices.size(), 5);
  EXPECT_EQ(mesh->vertices[1], Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(mesh->triangles,
            (std::vector<std::array<std::uint32_t, 3>>{
                {0, 3, 2}, {0, 2, 1}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}}));
}

TEST(MeshIoTest, ObjNegativeAndForwardIndices) {
  absl::StatusOr<TriangleMesh> mesh =
      Ok(ParseObj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n"  // the three vertices just defined
                  "v 0 0 1\nf -4/-1 -2//-1 -1/-2/-3\n"       // -1 is now vertex 4
                  "f 1 6 5\nv 5 5 5\nv 6 6 6\n",             // forward references
                  "n.obj"));
  ASSERT_TRUE(mesh.ok());
  EXPECT_EQ(mesh->triangles,
            (std::vector<std::array<std::uint32_t, 3>>{{0, 1, 2}, {0, 2, 3}, {0, 5, 4}}));
}

// ---------------------------------------------------------------------------------------------
// PLY.

// PLY bytes built by hand, in either byte order.
class PlyBytes {
 public:
  PlyBytes(bool big_endian, absl::string_view header) : big_endian_(big_endian), bytes_(header) {}
  template <typename T>
  PlyBytes& Put(T value) {
    char b[sizeof(T)];
    std::memcpy(b, &value, sizeof(T));
    if (big_endian_ != (std::endian::native == std::endian::big)) std::reverse(b, b + sizeof(T));
    bytes_.append(b, sizeof(T));
    return *this;
  }
  const std::string& bytes() const { return bytes_; }

 private:
  bool big_endian_;
  std::string bytes_;
};

TEST(MeshIoTest, BinaryPlyWithOtherTypesPropertiesAndElements) {
  for (bool big : {true, false}) {
    SCOPED_TRACE(big ? "big endian" : "little endian");
    PlyBytes ply(big,
                 absl::StrCat("ply\nformat ", big ? "binary_big_endian" : "binary_little_endian",
                              " 1.0\n"
                              "comment made by hand\n"
                              "obj_info for the test\n"
                              "element vertex 5\n"
                              "property float x\n"
                              "property uchar red\n"
                              "property float64 y\n"
                              "property list uint8 int16 neighbours\n"
                              "property short z\n"
                              "element edge 2\n"
                              "property int vertex1\n"
                              "property list uchar float weights\n"
                              "element face 2\n"
                              "property uint8 flags\n"
                              "property list int32 uint16 vertex_index\n"
                              "property float32 quality\n"
                              "end_header\n"));
    const double xs[] = {0, 1, 1, 0, 0.5}, ys[] = {0, 0, 1, 1, 0.5};
    const std::int16_t zs[] = {0, 0, 0, 0, -2};
    for (int i = 0; i < 5; ++i) {
      ply.Put(static_cast<float>(xs[i])).Put(std::uint8_t{200}).Put(ys[i]);
      ply.Put(std::uint8_t(i % 3));
      for (int k = 0; k < i % 3; ++k) ply.Put(std::int16_t(-k));
      ply.Put(zs[i]);
    }
    ply.Put(std::int32_t{7}).Put(std::uint8_t{2}).Put(1.5f).Put(2.5f);
    ply.Put(std::int32_t{8}).Put(std::uint8_t{0});
    ply.Put(std::uint8_t{1}).Put(std::int32_t{4});
    for (std::uint16_t i : {0, 1, 2, 3}) ply.Put(i);
    ply.Put(0.25f);
    ply.Put(std::uint8_t{1}).Put(std::int32_t{3}).Put(std::uint16_t{0}).Put(std::uint16_t{4});
    ply.Put(std::uint16_t{1}).Put(0.75f);

    absl::StatusOr<TriangleMesh> mesh = Ok(ParsePly(ply.bytes(), "b.ply"));
    ASSERT_TRUE(mesh.ok());
    ASSERT_EQ(mesh->vertices.size(), 5);
    EXPECT_EQ(mesh->vertices[2], Eigen::Vector3d(1, 1, 0));
    EXPECT_EQ(mesh->vertices[4], Eigen::Vector3d(0.5, 0.5, -2));
    EXPECT_EQ(mesh->triangles,
              (std::vector<std::array<std::uint32_t, 3>>{{0, 1, 2}, {0, 2, 3}, {0, 4, 1}}));
    // Cut anywhere inside the data, the file is refused.
    const std::size_t body = ply.bytes().find("end_header\n") + 11;
    for (std::size_t cut = body; cut < ply.bytes().size(); ++cut) {
      EXPECT_THAT(ParsePly(ply.bytes().substr(0, cut), "b.ply").status().message(),
                  HasSubstr("unexpected end of data"))
          << cut;
    }
  }
}

TEST(MeshIoTest, AsciiPlyWithFacesFirstAndExtras) {
  const char* const kText =
      "ply\r\n"
      "format ascii 1.0\r\n"
      "comment faces before vertices, a list in the vertices, an element in between\r\n"
      "element face 1\r\n"
      "property list char int vertex_indices\r\n"
      "property uchar intensity\r\n"
      "element material 2\r\n"
      "property list ushort double coefficients\r\n"
      "element vertex 4\r\n"
      "property int8 x\r\n"
      "property list uchar uint tags\r\n"
      "property double y\r\n"
      "property float nz\r\n"
      "property int z\r\n"
      "end_header\r\n"
      "4 0 1 2 3 255\r\n"
      "3 0.5 1e3 nan\r\n"
      "0\r\n"
      "0 0 0 0.1 -7\r\n"
      "2 2 5 6 0 0 -7\r\n"
      "2 1\r\n1 2.5 0.5 -7\r\n"  // a vertex need not be on one line
      "-1 0 2 1 -7\r\n";
  absl::StatusOr<TriangleMesh> mesh = Ok(ParsePly(kText, "a.ply"));
  ASSERT_TRUE(mesh.ok());
  ASSERT_EQ(mesh->vertices.size(), 4);
  EXPECT_EQ(mesh->vertices[1], Eigen::Vector3d(2, 0, -7));
  EXPECT_EQ(mesh->vertices[2], Eigen::Vector3d(2, 2.5, -7));
  EXPECT_EQ(mesh->vertices[3], Eigen::Vector3d(-1, 2, -7));
  EXPECT_EQ(mesh->triangles, (std::vector<std::array<std::uint32_t, 3>>{{0, 1, 2}, {0, 2, 3}}));
}

TEST(MeshIoTest, PlyWithoutFacesIsAPointSet) {
  absl::StatusOr<TriangleMesh> mesh =
      Ok(ParsePly("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                  "property float z\nend_header\n1 2 3\n",
                  "p.ply"));
  ASSERT_TRUE(mesh.ok());
  EXPECT_EQ(mesh->vertices.size(), 1);
  EXPECT_TRUE(mesh->triangles.empty());
}

// ---------------------------------------------------------------------------------------------
// Refusals: each names the source, the line or element, and what was wrong.

struct ErrorCase {
  std::string text;
  std::string message;
};

void ExpectRefusals(absl::StatusOr<TriangleMesh> (*parse)(absl::string_view, absl::string_view),
                    absl::string_view source, const std::vector<ErrorCase>& cases) {
  for (const ErrorCase& c : cases) {
    absl::StatusOr<TriangleMesh> mesh = parse(c.text, source);
    ASSERT_FALSE(mesh.ok()) << c.message;
    EXPECT_EQ(mesh.status().code(), absl::StatusCode::kInvalidArgument) << c.message;
    EXPECT_THAT(mesh.status().message(), HasSubstr(c.message));
  }
}

constexpr char kCubeVertices[] = "0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 0 1\n1 0 1\n0 1 1\n1 1 1\n";
constexpr char kTriangle[] = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n";  // face on line 6

TEST(MeshIoTest, OffRefusals) {
  ExpectRefusals(
      &ParseOff, "a.off",
      {
          {absl::StrCat("OFF\n8 4 0\n", kCubeVertices, "3 0 2 3\n3 0 3 1\n3 4 5 7\n3 4 7 9\n"),
           "a.off:14: face 3: vertex index 9 out of range (8 vertices)"},
          {absl::StrCat(kTriangle, "3 0 1 -1\n"),
           "a.off:6: face 0: vertex index -1 out of range (3 vertices)"},
          {absl::StrCat(kTriangle, "2 0 1\n"), "a.off:6: face 0: 2 vertices, at least 3 needed"},
          {absl::StrCat(kTriangle, "4 0 1 2 1\n"), "a.off:6: face 0: vertex index 1 appears twice"},
          {absl::StrCat(kTriangle, "4 0 1 2\n"),
           "a.off:6: face 0: expected 4 vertex indices, found 3"},
          {absl::StrCat(kTriangle, "3 0 1 x\n"), "a.off:6: face 0: bad vertex index 'x'"},
          {absl::StrCat(kTriangle, "three 0 1 2\n"), "a.off:6: face 0: bad vertex count 'three'"},
          {absl::StrCat(kTriangle, "3 0 1 2\n3 0 1 2\n"), "a.off:7: unexpected data after the 1"},
          {"OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n",
           "a.off:4: vertex 1: non-finite coordinate 'nan'"},
          {"OFF\n3 1 0\n0 0 0\n1 1e999 0\n0 1 0\n3 0 1 2\n",
           "a.off:4: vertex 1: non-finite coordinate '1e999'"},
          {"OFF\n3 1 0\n0 0 0\n1 0,5 0\n0 1 0\n3 0 1 2\n", "a.off:4: vertex 1: bad number '0,5'"},
          {"OFF\n3 1 0\n0 0 0\n1 0\n0 1 0\n3 0 1 2\n",
           "a.off:4: vertex 1: expected 'x y z', found 2 values"},
          {"OFF\n3 1 0\n0 0 0\n1 0 0\n", "a.off:4: the file ends after 2 of 3 vertices"},
          {"OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n# no more\n",
           "a.off:7: the file ends after 1 of 2 faces"},
          {"OFF\nthree 1\n", "a.off:2: expected the counts 'vertices faces [edges]'"},
          {"OFF\n3 -1 0\n", "a.off:2: expected the counts"},
          {"OFF\n", "a.off:1: the file ends before the counts"},
          {"# nothing\n\n", "a.off: empty file"},
          {"4OFF\n1 0 0\n0 0 0 0\n", "a.off:1: '4OFF' files are not supported, only 3-D OFF"},
          {"nOFF\n4\n1 0 0\n", "a.off:1: 'nOFF' files are not supported"},
          {"OFF BINARY\n", "a.off:1: binary OFF is not supported"},
          {"ply\nformat ascii 1.0\n",
           "a.off:1: expected the header 'OFF' or the counts, found 'ply'"},
      });
}

TEST(MeshIoTest, ObjRefusals) {
  constexpr char kVertices[] = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";  // a face on line 4
  ExpectRefusals(
      &ParseObj, "a.obj",
      {
          {absl::StrCat(kVertices, "f 1 2 4\n"),
           "a.obj:4: face 0: vertex index 4 out of range (3 vertices)"},
          {absl::StrCat(kVertices, "f 1 2 3\nf -1 -2 -4\n"),
           "a.obj:5: face 1: vertex index -4 out of range (3 vertices defined before the face)"},
          {absl::StrCat(kVertices, "f 0 1 2\n"), "a.obj:4: face 0: vertex index 0 (OBJ counts"},
          {absl::StrCat(kVertices, "f 1 2\n"), "a.obj:4: face 0: 2 vertices, at least 3 needed"},
          {absl::StrCat(kVertices, "f 1 2 2\n"), "a.obj:4: face 0: vertex index 2 appears twice"},
          {absl::StrCat(kVertices, "f 1 2 -3\n"),
           "a.obj:4: face 0: vertex indices 1 and -3 are the same vertex"},
          {absl::StrCat(kVertices, "f 1 2 3/1/1/1\n"),
           "a.obj:4: face 0: bad vertex reference '3/1/1/1'"},
          {absl::StrCat(kVertices, "f 1 2 x/1\n"), "a.obj:4: face 0: bad vertex reference 'x/1'"},
          {absl::StrCat(kVertices, "f 1 2 3/a\n"), "a.obj:4: face 0: bad vertex reference '3/a'"},
          {"v 0 0 0\nv 1 0\n", "a.obj:2: vertex 1: expected 'x y z', found 2 values"},
          {"v 0 0 0\n\n# comment\nv 1 0 z\n", "a.obj:4: vertex 1: bad number 'z'"},
          {"v 0 0 0\nv 1 0 -inf\n", "a.obj:2: vertex 1: non-finite coordinate '-inf'"},
      });
}

std::string PlyHeader(absl::string_view format, absl::string_view rest = "") {
  return absl::StrCat("ply\nformat ", format,
                      " 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                      "property float z\nelement face 1\nproperty list uchar int vertex_indices\n",
                      rest, "end_header\n");  // 9 lines, or more with `rest`
}

TEST(MeshIoTest, PlyHeaderRefusals) {
  ExpectRefusals(
      &ParsePly, "a.ply",
      {
          {"OFF\n", "a.ply:1: not a PLY file (no 'ply' line)"},
          {"ply", "a.ply: not a PLY file"},
          {"ply\nformat ascii 1.0\nelement vertex 0\n", "a.ply: the header has no end_header"},
          {"ply\nformat binary_middle_endian 1.0\n", "a.ply:2: unknown format 'binary_middle"},
          {"ply\nformat ascii 2.0\n", "a.ply:2: unsupported version '2.0'"},
          {"ply\nelement vertex 1\nend_header\n", "a.ply:3: end_header before the format line"},
          {"ply\nformat ascii 1.0\nproperty float x\n", "a.ply:3: property before any element"},
          {"ply\nformat ascii 1.0\nelement vertex -1\n",
           "a.ply:3: expected 'element <name> <count>'"},
          {"ply\nformat ascii 1.0\nelement vertex 1\nproperty int65 x\n",
           "a.ply:4: unknown property type 'int65'"},
          {"ply\nformat ascii 1.0\nelement face 1\nproperty list float int vertex_indices\n",
           "a.ply:4: list length type 'float' is not an integer type"},
          {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float\n",
           "a.ply:4: expected 'property <type> <name>'"},
          {"ply\nformat ascii 1.0\nfoo bar\n", "a.ply:3: unknown header line 'foo'"},
          {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
           "end_header\n0 0\n",
           "a.ply:3: element vertex has no property 'z'"},
          {"ply\nformat ascii 1.0\nelement face 1\nproperty int vertex_indices\nend_header\n3\n",
           "a.ply:3: element face has no list property 'vertex_indices' or 'vertex_index'"},
          {"ply\nformat ascii 1.0\nelement face 1\nproperty list uchar float vertex_index\n"
           "end_header\n3\n",
           "a.ply:3: vertex indices of type 'float', not an integer type"},
      });
}

TEST(MeshIoTest, PlyDataRefusals) {
  const std::string ascii = PlyHeader("ascii");
  PlyBytes binary_ok(false, PlyHeader("binary_little_endian"));
  for (float c : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) binary_ok.Put(c);
  PlyBytes out_of_range = binary_ok;
  out_of_range.Put(std::uint8_t{3}).Put(0).Put(1).Put(7);
  PlyBytes truncated = binary_ok;
  truncated.Put(std::uint8_t{3}).Put(0).Put(1);
  PlyBytes nan(false, PlyHeader("binary_little_endian"));
  nan.Put(0.f).Put(0.f).Put(0.f).Put(1.f).Put(std::numeric_limits<float>::quiet_NaN()).Put(0.f);
  ExpectRefusals(
      &ParsePly, "a.ply",
      {
          {out_of_range.bytes(), "a.ply: face 0: vertex index 7 out of range (3 vertices)"},
          {truncated.bytes(), "a.ply: face 0: unexpected end of data"},
          {nan.bytes(), "a.ply: vertex 1: non-finite coordinate (1, nan, 0)"},
          {absl::StrCat(ascii, "0 0 0\n1 x 0\n0 1 0\n3 0 1 2\n"),
           "a.ply:11: vertex 1: bad number 'x'"},
          {absl::StrCat(ascii, "0 0 0\n1 0 0\n0 1 0\n3 0 1 2.5\n"),
           "a.ply:13: face 0: bad integer '2.5'"},
          {absl::StrCat(ascii, "0 0 0\n1 0 0\n0 1 0\n300 0 1 2\n"),
           "a.ply:13: face 0: value 300 out of range for uchar"},
          {absl::StrCat(ascii, "0 0 0\n1 0 0\n0 1 0\n3 0 1 1\n"),
           "a.ply:13: face 0: vertex index 1 appears twice"},
          {absl::StrCat(ascii, "0 0 0\n1 0 0\n0 1 inf\n3 0 1 1\n"),
           "a.ply:12: vertex 2: non-finite coordinate (0, 1, inf)"},
          {absl::StrCat(ascii, "0 0 0\n1 0 0\n0 1 0\n2 0 1\n"),
           "a.ply:13: face 0: 2 vertices, at least 3 needed"},
          {absl::StrCat(ascii, "0 0 0\n1 0 0\n0 1 0\n"),
           "a.ply:13: face 0: unexpected end of data"},
          {absl::StrCat(PlyHeader("ascii", "element extra 1\nproperty list char int stuff\n"),
                        "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n-1\n"),
           "a.ply:16: extra 0: negative list length -1"},
      });
}

// ---------------------------------------------------------------------------------------------
// Files.

// Writes `bytes` to `name` in the test's directory (and its subdirectory dir.x).
std::string WriteTemp(absl::string_view name, absl::string_view bytes) {
  mkdir(absl::StrCat(::testing::TempDir(), "/dir.x").c_str(), 0755);
  const std::string path = absl::StrCat(::testing::TempDir(), "/", name);
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

TEST(MeshIoTest, ReadMeshFileByExtensionInAnyCase) {
  const TriangleMesh cube = AwkwardCube();
  const std::pair<const char*, std::string> kFiles[] = {
      {"cube.off", WriteOff(cube)},       {"cube.OBJ", WriteObj(cube)},
      {"cube.Ply", WritePly(cube, true)}, {"cube.v2.ply", WritePly(cube, false)},
      {"dir.x/cube.off", WriteOff(cube)},
  };
  for (const auto& [name, bytes] : kFiles) {
    absl::StatusOr<TriangleMesh> mesh = Ok(ReadMeshFile(WriteTemp(name, bytes)));
    ASSERT_TRUE(mesh.ok()) << name;
    ExpectSameMesh(*mesh, cube);
  }
}

TEST(MeshIoTest, ReadMeshFileRefusals) {
  const std::string stl = WriteTemp("cube.stl", "solid\n");
  absl::StatusOr<TriangleMesh> mesh = ReadMeshFile(stl);
  EXPECT_EQ(mesh.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(mesh.status().message(),
              HasSubstr(absl::StrCat(stl,
                                     ": unknown mesh format (the extension is '.stl'); "
                                     "accepted formats: .off, .ply, .obj")));
  mesh = ReadMeshFile(WriteTemp("dir.x/cube", "OFF\n0 0\n"));
  EXPECT_EQ(mesh.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(mesh.status().message(), HasSubstr("(the extension is '')"));

  const std::string missing = absl::StrCat(::testing::TempDir(), "/no such mesh.off");
  mesh = ReadMeshFile(missing);
  EXPECT_EQ(mesh.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(
      mesh.status().message(),
      HasSubstr(absl::StrCat(missing, ": cannot read the file: No such file or directory")));

  const std::string directory = absl::StrCat(::testing::TempDir(), "/folder.obj");
  mkdir(directory.c_str(), 0755);
  mesh = ReadMeshFile(directory);
  EXPECT_EQ(mesh.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(mesh.status().message(),
              HasSubstr(absl::StrCat(directory, ": cannot read the file: Is a directory")));

  // The parsers' messages name the path.
  const std::string broken = WriteTemp("broken.off", "OFF\n1 0 0\n1 2\n");
  EXPECT_THAT(ReadMeshFile(broken).status().message(),
              HasSubstr(absl::StrCat(broken, ":3: vertex 0: expected 'x y z'")));
}

}  // namespace
}  // namespace qstrr::geometry
