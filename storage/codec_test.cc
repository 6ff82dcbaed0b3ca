#include "storage/codec.h"

#include "gtest/gtest.h"

namespace qstrr::storage {
namespace {

using namespace ontology;  // NOLINT

TEST(CodecTest, EveryShapeKindRoundTrips) {
  MeshShape mesh{{0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1}, {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3}, false};
  MeshShape mesh32 = mesh;
  mesh32.single_precision = true;
  Pose pose{{1, 2, 3}, {0.5, 0.5, 0.5, 0.5}};
  const std::vector<Shape> shapes = {
      std::monostate{},
      mesh,
      mesh32,
      BoxShape{{-1, -2, -3}, {4, 5, 6}},
      OrientedBoxShape{pose, {1, 2, 3}},
      ConvexHullShape{{0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1}},
      ExtrudedPolygonShape{
          {{{{0, 0, 4, 0, 4, 4}}, {{{1, 1, 2, 1, 1, 2}}}}, {{{5, 5, 6, 5, 6, 6}}, {}}}, 0.5, 3},
      FrustumShape{pose, 1.2, 0.8, 0.1, 12},
      FrustumShape{pose, 1.2, 0.8, 0.1, 12, 1920, 1080},  // with its sensor's resolution
  };
  for (const Shape& shape : shapes) {
    auto decoded = DecodeShape(EncodeShape(shape));
    ASSERT_TRUE(decoded.ok()) << decoded.status();
    EXPECT_EQ(*decoded, shape) << "kind " << shape.index();
  }
}

TEST(CodecTest, AttributesRoundTrip) {
  PhysicalAttributes a;
  a.mass = 12.5;
  a.center_of_mass = Vec3{0.1, 0.2, 0.3};
  a.inertia = {1, 0, 0, 0, 2, 0, 0, 0, 3};
  a.material = "oak";
  a.friction = 0.4;
  EXPECT_EQ(*DecodeAttributes(EncodeAttributes(a)), a);
  EXPECT_EQ(*DecodeAttributes(EncodeAttributes({})), PhysicalAttributes{});
  // Opacity is written after the rest, only when set: attributes stored before it existed
  // are the bytes written now without it, and read back without it.
  const std::string without = EncodeAttributes(a);
  a.opaque = false;
  const std::string with = EncodeAttributes(a);
  EXPECT_EQ(with.substr(0, without.size()), without);
  EXPECT_EQ(*DecodeAttributes(with), a);
  EXPECT_FALSE(DecodeAttributes(without)->opaque.has_value());
  EXPECT_EQ(DecodeAttributes(with + "x").status().code(), absl::StatusCode::kDataLoss);
}

TEST(CodecTest, TruncatedBytesAreDataLoss) {
  std::string bytes = EncodeShape(BoxShape{{0, 0, 0}, {1, 1, 1}});
  for (size_t n = 0; n < bytes.size(); ++n) {
    EXPECT_EQ(DecodeShape(bytes.substr(0, n)).status().code(), absl::StatusCode::kDataLoss);
  }
  EXPECT_EQ(DecodeShape(bytes + "x").status().code(), absl::StatusCode::kDataLoss);
  EXPECT_EQ(DecodeAttributes("").status().code(), absl::StatusCode::kDataLoss);
}

}  // namespace
}  // namespace qstrr::storage
