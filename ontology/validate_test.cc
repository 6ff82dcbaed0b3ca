#include "ontology/validate.h"

#include <cmath>
#include <iterator>
#include <limits>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "absl/status/status.h"
#include "gtest/gtest.h"

namespace qstrr::ontology {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

void ExpectInvalid(const absl::Status& status, const std::string& message,
                   const std::string& context) {
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << context;
  EXPECT_EQ(std::string(status.message()), message) << context;
}

// ---------------------------------------------------------------------------------------------
// Ids.

TEST(ValidateIdTest, Accepts) {
  for (const std::string& id : std::vector<std::string>{"a", "robot-1", "site:floor_2.room-3", "0",
                                                        std::string(128, 'x')}) {
    EXPECT_TRUE(ValidateId(id).ok()) << id << ": " << ValidateId(id);
  }
}

TEST(ValidateIdTest, Rejects) {
  struct Case {
    std::string id;
    std::string message;
  };
  const Case cases[] = {
      {"", "id is empty"},
      {std::string(129, 'x'), "id is 129 characters; at most 128"},
      {"a b", "id 'a b' has ' ' at position 1 (allowed: letters, digits, _ . : -)"},
      {"room/1", "id 'room/1' has '/' at position 4 (allowed: letters, digits, _ . : -)"},
      {"x\ty", "id 'x\\ty' has '\t' at position 1 (allowed: letters, digits, _ . : -)"},
  };
  for (const Case& c : cases) ExpectInvalid(ValidateId(c.id), c.message, c.id);
}

TEST(ValidateFrameIdTest, Accepts) {
  for (const std::string& frame : std::vector<std::string>{
           "map", "base_link", "/odom", "robot1/camera_optical", std::string(256, 'f')}) {
    EXPECT_TRUE(ValidateFrameId(frame).ok()) << frame;
  }
}

TEST(ValidateFrameIdTest, Rejects) {
  struct Case {
    std::string frame;
    std::string message;
  };
  const Case cases[] = {
      {"", "frame_id is empty (every pose names its frame)"},
      {std::string(257, 'f'), "frame_id is longer than 256 characters"},
      {"base link", "frame_id 'base link' has a space or non-printable character"},
      {"map\n", "frame_id 'map\\n' has a space or non-printable character"},
      {"caf\xc3\xa9", "frame_id 'caf\\xc3\\xa9' has a space or non-printable character"},
      {"del\x7f", "frame_id 'del\\x7f' has a space or non-printable character"},
  };
  for (const Case& c : cases) ExpectInvalid(ValidateFrameId(c.frame), c.message, c.message);
}

// ---------------------------------------------------------------------------------------------
// Poses.

Pose MakePose(Vec3 p, Quat q) {
  Pose pose;
  pose.position = p;
  pose.orientation = q;
  return pose;
}

TEST(ValidatePoseTest, AcceptsAndNormalises) {
  Pose identity;
  EXPECT_TRUE(ValidatePose(identity).ok());
  EXPECT_EQ(identity, Pose());

  // A norm within 1e-6 of 1 is accepted and normalised in place.
  Pose almost = MakePose({1, 2, 3}, {1 + 5e-7, 0, 0, 0});
  ASSERT_TRUE(ValidatePose(almost).ok());
  EXPECT_DOUBLE_EQ(almost.orientation.w, 1.0);
  EXPECT_EQ(almost.position, (Vec3{1, 2, 3}));

  const double h = std::sqrt(0.5);
  Pose turned = MakePose({0, 0, 0}, {h, 0, 0, h});
  ASSERT_TRUE(ValidatePose(turned).ok());
  const Quat& q = turned.orientation;
  EXPECT_NEAR(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z, 1.0, 1e-15);
}

TEST(ValidatePoseTest, Rejects) {
  struct Case {
    Pose pose;
    std::string message;
  };
  const Case cases[] = {
      {MakePose({kNaN, 0, 0}, {}), "position.x is NaN"},
      {MakePose({0, kNaN, 0}, {}), "position.y is NaN"},
      {MakePose({0, 0, -kInf}, {}), "position.z is infinite"},
      {MakePose({}, {kNaN, 0, 0, 0}), "orientation.w is NaN"},
      {MakePose({}, {1, 0, kInf, 0}), "orientation.y is infinite"},
      {MakePose({}, {1, 0, 0, kNaN}), "orientation.z is NaN"},
      {MakePose({}, {2, 0, 0, 0}), "orientation is not a unit quaternion (norm 2)"},
      {MakePose({}, {0, 0, 0, 0}), "orientation is not a unit quaternion (norm 0)"},
      {MakePose({}, {1 + 2e-6, 0, 0, 0}), "orientation is not a unit quaternion (norm 1.000002)"},
  };
  for (const Case& c : cases) {
    Pose pose = c.pose;
    ExpectInvalid(ValidatePose(pose), c.message, c.message);
  }
}

// ---------------------------------------------------------------------------------------------
// Shapes.

// A tetrahedron, closed and consistently oriented.
MeshShape Tetrahedron() {
  MeshShape m;
  m.vertices = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  m.indices = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  return m;
}

BoxShape MakeBox(Vec3 min, Vec3 max) {
  BoxShape b;
  b.min = min;
  b.max = max;
  return b;
}

OrientedBoxShape MakeOrientedBox(Pose center, Vec3 half_extents) {
  OrientedBoxShape b;
  b.center = center;
  b.half_extents = half_extents;
  return b;
}

Ring Square(double size = 1) { return Ring{{0, 0, size, 0, size, size, 0, size}}; }

ExtrudedPolygonShape MakeExtruded(std::vector<PolygonWithHoles> polygons, double z_min,
                                  double z_max) {
  ExtrudedPolygonShape e;
  e.polygons = std::move(polygons);
  e.z_min = z_min;
  e.z_max = z_max;
  return e;
}

FrustumShape MakeFrustum(Pose apex, double hfov, double vfov, double near, double far) {
  FrustumShape f;
  f.apex = apex;
  f.horizontal_fov = hfov;
  f.vertical_fov = vfov;
  f.near = near;
  f.far = far;
  return f;
}

TEST(ValidateShapeTest, AcceptsWellFormedShapes) {
  const Shape shapes[] = {
      std::monostate{},
      Tetrahedron(),
      MakeBox({0, 0, 0}, {1, 2, 3}),
      MakeOrientedBox(Pose(), {0.5, 0.5, 1}),
      ConvexHullShape{{0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1}},
      MakeExtruded({PolygonWithHoles{Square(4), {Square(1)}}}, 0, 3),
      MakeFrustum(Pose(), 1.0, 0.75, 0.1, 10),
      MakeFrustum(Pose(), 3.1, 3.1, 0, 0.5),
  };
  for (size_t i = 0; i < std::size(shapes); ++i) {
    EXPECT_TRUE(ValidateShape(shapes[i]).ok()) << "shape " << i << ": " << ValidateShape(shapes[i]);
  }
}

TEST(ValidateShapeTest, RejectsBadShapes) {
  MeshShape nan_vertex = Tetrahedron();
  nan_vertex.vertices[4] = kNaN;  // vertex 1, y
  MeshShape inf_vertex = Tetrahedron();
  inf_vertex.vertices[11] = -kInf;  // vertex 3, z
  MeshShape ragged_vertices = Tetrahedron();
  ragged_vertices.vertices.push_back(1);
  MeshShape ragged_indices = Tetrahedron();
  ragged_indices.indices.push_back(0);
  MeshShape no_triangles = Tetrahedron();
  no_triangles.indices.clear();
  MeshShape out_of_range = Tetrahedron();
  out_of_range.indices[5] = 4;  // triangle 1, there are vertices 0..3
  MeshShape far_out = Tetrahedron();
  far_out.indices[11] = 4294967295u;
  MeshShape no_vertices;
  no_vertices.indices = {0, 1, 2};

  const Pose bad_rotation = MakePose({}, {2, 0, 0, 0});
  struct Case {
    Shape shape;
    std::string message;
  };
  const Case cases[] = {
      {nan_vertex, "mesh vertices: vertex 1 has y NaN"},
      {inf_vertex, "mesh vertices: vertex 3 has z infinite"},
      {ragged_vertices, "mesh vertices has 13 numbers, not a multiple of 3"},
      {ragged_indices, "mesh indices: 13 indices, not a multiple of 3"},
      {no_triangles, "mesh has no triangles"},
      {out_of_range,
       "mesh indices: triangle 1 (index 5) refers to vertex 4, but there are 4 vertices"},
      {far_out,
       "mesh indices: triangle 3 (index 11) refers to vertex 4294967295, but there are 4 "
       "vertices"},
      {no_vertices,
       "mesh indices: triangle 0 (index 0) refers to vertex 0, but there are 0 vertices"},

      {MakeBox({kNaN, 0, 0}, {1, 1, 1}), "box min.x is NaN"},
      {MakeBox({0, 0, 0}, {1, 1, kInf}), "box max.z is infinite"},
      {MakeBox({0, 0, 0}, {1, 0, 1}),
       "box: min must be below max on every axis (a box has volume)"},
      {MakeBox({0, 0, 2}, {1, 1, 1}),
       "box: min must be below max on every axis (a box has volume)"},

      {MakeOrientedBox(bad_rotation, {1, 1, 1}),
       "oriented box center: orientation is not a unit quaternion (norm 2)"},
      {MakeOrientedBox(MakePose({kNaN, 0, 0}, {}), {1, 1, 1}),
       "oriented box center: position.x is NaN"},
      {MakeOrientedBox(Pose(), {1, kNaN, 1}), "oriented box half_extents.y is NaN"},
      {MakeOrientedBox(Pose(), {1, 1, 0}),
       "oriented box: half_extents must be positive on every axis"},
      {MakeOrientedBox(Pose(), {-1, 1, 1}),
       "oriented box: half_extents must be positive on every axis"},

      {ConvexHullShape{{kNaN, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1}},
       "convex hull points: point 0 has x NaN"},
      {ConvexHullShape{{0, 0, 0, 1, 0, 0, 0, 1, 0}},
       "convex hull has 3 points; a hull with volume needs at least 4"},
      {ConvexHullShape{{0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 5}},
       "convex hull points has 13 numbers, not a multiple of 3"},

      {MakeExtruded({PolygonWithHoles{Square(), {}}}, kNaN, 1), "extruded polygon z_min is NaN"},
      {MakeExtruded({PolygonWithHoles{Square(), {}}}, 0, kInf),
       "extruded polygon z_max is infinite"},
      {MakeExtruded({PolygonWithHoles{Square(), {}}}, 1, 1),
       "extruded polygon: z_min must be below z_max"},
      {MakeExtruded({}, 0, 1), "extruded polygon has no polygon"},
      {MakeExtruded({PolygonWithHoles{Ring{{0, 0, 1, 0}}, {}}}, 0, 1),
       "polygon 0 outer ring has 2 points; a ring needs at least 3"},
      {MakeExtruded({PolygonWithHoles{Ring{{0, 0, 1, kNaN, 1, 1}}, {}}}, 0, 1),
       "polygon 0 outer ring: point 1 has y NaN"},
      {MakeExtruded({PolygonWithHoles{Ring{{0, 0, 1, 0, 1}}, {}}}, 0, 1),
       "polygon 0 outer ring has 5 numbers, not a multiple of 2"},
      {MakeExtruded({PolygonWithHoles{Square(), {}},
                     PolygonWithHoles{Square(4), {Square(1), Ring{{0, 0, 1, 1}}}}},
                    0, 1),
       "polygon 1 hole 1 has 2 points; a ring needs at least 3"},

      {MakeFrustum(bad_rotation, 1, 1, 0.1, 10),
       "frustum apex: orientation is not a unit quaternion (norm 2)"},
      {MakeFrustum(Pose(), kNaN, 1, 0.1, 10), "frustum horizontal_fov is NaN"},
      {MakeFrustum(Pose(), 1, 1, 0.1, kInf), "frustum far is infinite"},
      {MakeFrustum(Pose(), 0, 1, 0.1, 10),
       "frustum: horizontal_fov 0 and vertical_fov 1 must be in (0, pi) radians"},
      {MakeFrustum(Pose(), 1, M_PI, 0.1, 10),
       "frustum: horizontal_fov 1 and vertical_fov 3.14159 must be in (0, pi) radians"},
      {MakeFrustum(Pose(), 1, 1, -0.1, 10), "frustum: needs 0 <= near < far"},
      {MakeFrustum(Pose(), 1, 1, 10, 10), "frustum: needs 0 <= near < far"},
  };
  for (const Case& c : cases) ExpectInvalid(ValidateShape(c.shape), c.message, c.message);
}

// ---------------------------------------------------------------------------------------------
// Physical attributes.

TEST(ValidateAttributesTest, Accepts) {
  EXPECT_TRUE(ValidateAttributes(PhysicalAttributes()).ok());
  PhysicalAttributes a;
  a.mass = 7.5;
  a.center_of_mass = Vec3{0, 0, 0.4};
  a.inertia = {1, 0.1, 0, 0.1, 2, 0, 0, 0, 3};
  a.material = "oak";
  a.friction = 0.6;
  a.restitution = 1;
  EXPECT_TRUE(ValidateAttributes(a).ok()) << ValidateAttributes(a);
  a.mass = 0;
  a.restitution = 0;
  a.friction = 0;
  EXPECT_TRUE(ValidateAttributes(a).ok()) << ValidateAttributes(a);
}

TEST(ValidateAttributesTest, Rejects) {
  struct Case {
    PhysicalAttributes attributes;
    std::string message;
  };
  std::vector<Case> cases;
  auto add = [&](auto set, std::string message) {
    PhysicalAttributes a;
    set(a);
    cases.push_back({a, std::move(message)});
  };
  add([](auto& a) { a.mass = kNaN; }, "mass is NaN");
  add([](auto& a) { a.mass = -1; }, "mass is negative");
  add([](auto& a) { a.center_of_mass = Vec3{kInf, 0, 0}; }, "center_of_mass.x is infinite");
  add([](auto& a) { a.inertia = {1, 0, 0, 0, 1, 0, 0, 0}; },
      "inertia has 8 numbers; a 3x3 tensor has 9 (row-major)");
  add([](auto& a) { a.inertia = {1, 0, 0, 0, kNaN, 0, 0, 0, 1}; }, "inertia[4] is NaN");
  add([](auto& a) { a.inertia = {1, 1, 0, 2, 1, 0, 0, 0, 1}; },
      "inertia is not symmetric: [0][1]=1 but [1][0]=2");
  add([](auto& a) { a.inertia = {1, 0, 0, 0, 1, 0.5, 0, -0.5, 1}; },
      "inertia is not symmetric: [1][2]=0.5 but [2][1]=-0.5");
  add([](auto& a) { a.friction = -0.1; }, "friction is negative");
  add([](auto& a) { a.friction = kNaN; }, "friction is NaN");
  add([](auto& a) { a.restitution = 1.5; }, "restitution must be in [0, 1]");
  add([](auto& a) { a.restitution = -0.01; }, "restitution must be in [0, 1]");
  add([](auto& a) { a.restitution = kInf; }, "restitution is infinite");
  for (const Case& c : cases) ExpectInvalid(ValidateAttributes(c.attributes), c.message, c.message);
}

}  // namespace
}  // namespace qstrr::ontology
