#include "clients/cli/gltf_writer.h"

#include <cstdint>
#include <cstring>
#include <string>

#include "Eigen/Geometry"
#include "gmock/gmock.h"
#include "google/protobuf/struct.pb.h"
#include "google/protobuf/util/json_util.h"
#include "gtest/gtest.h"

namespace qstrr::cli {
namespace {

using google::protobuf::Struct;
using google::protobuf::Value;

uint32_t U32At(const std::string& bytes, size_t offset) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i)
    v |= static_cast<uint32_t>(static_cast<uint8_t>(bytes[offset + i])) << (8 * i);
  return v;
}

float F32At(const std::string& bytes, size_t offset) {
  const uint32_t bits = U32At(bytes, offset);
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

Struct Parse(const std::string& json) {
  Struct s;
  EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(json, &s).ok()) << json;
  return s;
}

const Value& Field(const Struct& s, const std::string& name) {
  static const Value kMissing;
  auto it = s.fields().find(name);
  EXPECT_NE(it, s.fields().end()) << name;
  return it == s.fields().end() ? kMissing : it->second;
}

const Struct& Item(const Struct& s, const std::string& array, int i) {
  return Field(s, array).list_value().values(i).struct_value();
}

std::vector<double> Numbers(const Value& v) {
  std::vector<double> out;
  for (const Value& x : v.list_value().values()) out.push_back(x.number_value());
  return out;
}

// A tetrahedron spanning the box [0, 1] x [0, 2] x [0, 3].
geometry::TriangleMesh Tetrahedron() {
  geometry::TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 2, 0}, {0, 0, 3}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return m;
}

ExportScene House() {
  ExportScene scene;
  scene.building_id = "house";
  scene.entities.push_back({"house:kitchen", "Room", "Küche", true, Tetrahedron(), std::nullopt});
  scene.entities.push_back({"house:wall-1", "Wall", "", false, Tetrahedron(), std::nullopt});
  scene.entities.push_back(
      {"house:wall-2", "Wall", "a \"quoted\" label", false, Tetrahedron(), std::nullopt});
  return scene;
}

TEST(PackGlb, HeaderAndChunksArePaddedTo4Bytes) {
  const std::string json = "{\"a\":1}";              // 7 bytes: one blank of padding
  const std::string bin("\x01\x02\x03\x04\x05", 5);  // 3 zero bytes of padding
  const absl::StatusOr<std::string> glb = PackGlb(json, bin);
  ASSERT_TRUE(glb.ok()) << glb.status();
  ASSERT_EQ(glb->size(), 12u + 8 + 8 + 8 + 8);
  EXPECT_EQ(glb->substr(0, 4), "glTF");
  EXPECT_EQ(U32At(*glb, 4), 2u);           // version
  EXPECT_EQ(U32At(*glb, 8), glb->size());  // total length
  EXPECT_EQ(U32At(*glb, 12), 8u);          // JSON chunk length, padded
  EXPECT_EQ(glb->substr(16, 4), "JSON");
  EXPECT_EQ(glb->substr(20, 8), json + " ");  // padded with a blank
  EXPECT_EQ(U32At(*glb, 28), 8u);             // BIN chunk length, padded
  EXPECT_EQ(glb->substr(32, 4), std::string("BIN\0", 4));
  EXPECT_EQ(glb->substr(36, 8), bin + std::string(3, '\0'));  // padded with zeros
}

TEST(PackGlb, AlignedChunksGetNoPaddingAndAnEmptyBufferNoBinChunk) {
  const absl::StatusOr<std::string> glb = PackGlb("{\"a\":12}", "");
  ASSERT_TRUE(glb.ok());
  EXPECT_EQ(glb->size(), 12u + 8 + 8);
  EXPECT_EQ(U32At(*glb, 12), 8u);
  EXPECT_EQ(U32At(*glb, 8), glb->size());
}

TEST(BuildGltf, AssetSceneAndOneNodeAndMeshPerEntity) {
  const GltfDocument doc = BuildGltf(House());
  const Struct gltf = Parse(doc.json);
  EXPECT_EQ(Field(Field(gltf, "asset").struct_value(), "version").string_value(), "2.0");
  EXPECT_EQ(Field(Field(gltf, "asset").struct_value(), "generator").string_value(), "qstrr");
  EXPECT_EQ(Field(gltf, "scene").number_value(), 0);
  EXPECT_THAT(Numbers(Field(Item(gltf, "scenes", 0), "nodes")), testing::ElementsAre(0, 1, 2));
  EXPECT_EQ(Field(gltf, "nodes").list_value().values_size(), 3);
  EXPECT_EQ(Field(gltf, "meshes").list_value().values_size(), 3);
  EXPECT_EQ(Field(gltf, "accessors").list_value().values_size(), 6);
  EXPECT_EQ(Field(gltf, "buffers").list_value().values_size(), 1);
  EXPECT_EQ(Field(Item(gltf, "buffers", 0), "byteLength").number_value(), doc.bin.size());
  // Per entity 4 vertices of 3 floats and 4 triangles of 3 uint32.
  EXPECT_EQ(doc.bin.size(), 3u * (4 * 12 + 4 * 12));
  const Struct& primitive =
      Field(Item(gltf, "meshes", 2), "primitives").list_value().values(0).struct_value();
  EXPECT_EQ(Field(primitive, "mode").number_value(), 4);  // TRIANGLES
  EXPECT_EQ(Field(Field(primitive, "attributes").struct_value(), "POSITION").number_value(), 4);
  EXPECT_EQ(Field(primitive, "indices").number_value(), 5);
}

TEST(BuildGltf, NodesCarryTheEntityInTheirNameAndExtras) {
  const Struct gltf = Parse(BuildGltf(House()).json);
  const Struct& kitchen = Item(gltf, "nodes", 0);
  EXPECT_EQ(Field(kitchen, "name").string_value(), "house:kitchen");
  const Struct& extras = Field(kitchen, "extras").struct_value();
  EXPECT_EQ(Field(extras, "id").string_value(), "house:kitchen");
  EXPECT_EQ(Field(extras, "concept").string_value(), "Room");
  EXPECT_EQ(Field(extras, "label").string_value(), "Küche");
  EXPECT_EQ(Field(extras, "building").string_value(), "house");
  const Struct& wall = Field(Item(gltf, "nodes", 2), "extras").struct_value();
  EXPECT_EQ(Field(wall, "label").string_value(), "a \"quoted\" label");
  EXPECT_FALSE(Item(gltf, "nodes", 0).fields().contains("translation"));
}

TEST(BuildGltf, PositionsAreYUpWithTheirExactMinAndMax) {
  const GltfDocument doc = BuildGltf(House());
  const Struct gltf = Parse(doc.json);
  const Struct& positions = Item(gltf, "accessors", 0);
  EXPECT_EQ(Field(positions, "componentType").number_value(), 5126);  // FLOAT
  EXPECT_EQ(Field(positions, "type").string_value(), "VEC3");
  EXPECT_EQ(Field(positions, "count").number_value(), 4);
  // (x, y, z) -> (x, z, -y): the box [0,1] x [0,2] x [0,3] becomes [0,1] x [0,3] x [-2,0].
  EXPECT_THAT(Numbers(Field(positions, "min")), testing::ElementsAre(0, 0, -2));
  EXPECT_THAT(Numbers(Field(positions, "max")), testing::ElementsAre(1, 3, 0));
  // The second vertex (0, 2, 0) -> (0, 0, -2), as float32 at byte 24.
  EXPECT_EQ(F32At(doc.bin, 24 + 0), 0.0f);
  EXPECT_EQ(F32At(doc.bin, 24 + 4), 0.0f);
  EXPECT_EQ(F32At(doc.bin, 24 + 8), -2.0f);
  const Struct& indices = Item(gltf, "accessors", 1);
  EXPECT_EQ(Field(indices, "componentType").number_value(), 5125);  // UNSIGNED_INT
  EXPECT_EQ(Field(indices, "type").string_value(), "SCALAR");
  EXPECT_EQ(Field(indices, "count").number_value(), 12);
  EXPECT_EQ(U32At(doc.bin, 48 + 4), 2u);  // the first triangle, 0 2 1
}

TEST(BuildGltf, MinAndMaxAreTheFloatsWritten) {
  ExportScene scene;
  scene.building_id = "b";
  geometry::TriangleMesh m = Tetrahedron();
  m.vertices[1].x() = 0.1;  // not a float: min and max must be float(0.1), not 0.1
  scene.entities.push_back({"e", "Room", "", true, m, std::nullopt});
  const Struct gltf = Parse(BuildGltf(scene).json);
  EXPECT_EQ(Numbers(Field(Item(gltf, "accessors", 0), "max"))[0],
            static_cast<double>(static_cast<float>(0.1)));
}

TEST(BuildGltf, OneMaterialPerConceptSpacesBlended) {
  const Struct gltf = Parse(BuildGltf(House()).json);
  ASSERT_EQ(Field(gltf, "materials").list_value().values_size(), 2);
  const Struct& room = Item(gltf, "materials", 0);
  const Struct& wall = Item(gltf, "materials", 1);
  EXPECT_EQ(Field(room, "name").string_value(), "Room");
  EXPECT_EQ(Field(room, "alphaMode").string_value(), "BLEND");
  EXPECT_EQ(
      Numbers(Field(Field(room, "pbrMetallicRoughness").struct_value(), "baseColorFactor"))[3],
      kSpaceAlpha);
  EXPECT_EQ(Field(wall, "name").string_value(), "Wall");
  EXPECT_FALSE(wall.fields().contains("alphaMode"));
  auto material = [&](int mesh) {
    return Field(Field(Item(gltf, "meshes", mesh), "primitives")
                     .list_value()
                     .values(0)
                     .struct_value(),
                 "material")
        .number_value();
  };
  EXPECT_EQ(material(0), 0);
  EXPECT_EQ(material(1), 1);
  EXPECT_EQ(material(2), 1);
}

TEST(BuildGltf, APosedEntitysNodeGetsThePoseInYUp) {
  ExportScene scene;
  scene.building_id = "b";
  geometry::Pose pose;
  pose.translation = {1, 2, 3};
  pose.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  scene.entities.push_back({"robot", "Robot", "", false, Tetrahedron(), pose});
  const Struct gltf = Parse(BuildGltf(scene).json);
  const Struct& node = Item(gltf, "nodes", 0);
  EXPECT_THAT(Numbers(Field(node, "translation")), testing::ElementsAre(1, 3, -2));
  // A turn about qstrr's z (up) is a turn about glTF's y (up): x, y, z, w.
  const std::vector<double> r = Numbers(Field(node, "rotation"));
  ASSERT_EQ(r.size(), 4u);
  EXPECT_NEAR(r[0], 0, 1e-12);
  EXPECT_NEAR(r[1], std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(r[2], 0, 1e-12);
  EXPECT_NEAR(r[3], std::sqrt(0.5), 1e-12);
}

TEST(BuildGltf, AnEmptySceneHasNoBufferAndNoEmptyArrays) {
  ExportScene scene;
  scene.building_id = "b";
  const GltfDocument doc = BuildGltf(scene);
  const Struct gltf = Parse(doc.json);
  EXPECT_TRUE(doc.bin.empty());
  for (const char* name : {"nodes", "meshes", "materials", "accessors", "bufferViews", "buffers"}) {
    EXPECT_FALSE(gltf.fields().contains(name)) << name;
  }
}

}  // namespace
}  // namespace qstrr::cli
