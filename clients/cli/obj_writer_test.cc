#include "clients/cli/obj_writer.h"

#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_split.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace qstrr::cli {
namespace {

geometry::TriangleMesh Triangle(double z) {
  geometry::TriangleMesh m;
  m.vertices = {{0, 0, z}, {1, 0, z}, {0, 1, z}};
  m.triangles = {{0, 1, 2}};
  return m;
}

std::vector<std::string> LinesStartingWith(const std::string& text, absl::string_view prefix) {
  std::vector<std::string> out;
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    if (absl::StartsWith(line, prefix)) out.emplace_back(line);
  }
  return out;
}

TEST(BuildObj, ObjectsFacesWithRunningOffsetsAndMaterials) {
  ExportScene scene;
  scene.building_id = "house";
  scene.entities.push_back({"house:kitchen", "Room", "Küche\nnew", true, Triangle(0), {}});
  geometry::Pose up;
  up.translation = {0, 0, 2.5};
  scene.entities.push_back({"house:wall", "Wall", "", false, Triangle(0), up});
  const ObjFiles files = BuildObj(scene, "house.mtl");
  EXPECT_THAT(LinesStartingWith(files.obj, "mtllib "), testing::ElementsAre("mtllib house.mtl"));
  EXPECT_THAT(LinesStartingWith(files.obj, "o "),
              testing::ElementsAre("o house:kitchen", "o house:wall"));
  EXPECT_THAT(LinesStartingWith(files.obj, "usemtl "),
              testing::ElementsAre("usemtl Room", "usemtl Wall"));
  EXPECT_THAT(
      LinesStartingWith(files.obj, "# concept "),
      testing::ElementsAre("# concept Room, label 'Küche new'", "# concept Wall, label ''"));
  EXPECT_THAT(LinesStartingWith(files.obj, "f "), testing::ElementsAre("f 1 2 3", "f 4 5 6"));
  // Z up as it is; the wall moved by its pose.
  EXPECT_THAT(
      LinesStartingWith(files.obj, "v "),
      testing::ElementsAre("v 0 0 0", "v 1 0 0", "v 0 1 0", "v 0 0 2.5", "v 1 0 2.5", "v 0 1 2.5"));
  EXPECT_THAT(LinesStartingWith(files.mtl, "newmtl "),
              testing::ElementsAre("newmtl Room", "newmtl Wall"));
  EXPECT_EQ(LinesStartingWith(files.mtl, "Kd ").size(), 2u);
  EXPECT_THAT(LinesStartingWith(files.mtl, "d "), testing::ElementsAre("d 0.25"));
}

TEST(ConceptColor, FixedForKnownConceptsAndStableForOthers) {
  EXPECT_EQ(ConceptColor("Wall", false), ConceptColor("Wall", false));
  EXPECT_NE(ConceptColor("Wall", false), ConceptColor("Room", false));
  EXPECT_EQ(ConceptColor("Gazebo", false), ConceptColor("Gazebo", false));
  EXPECT_EQ(ConceptColor("Room", true)[3], kSpaceAlpha);
  EXPECT_EQ(ConceptColor("Room", false)[3], 1.0);
}

}  // namespace
}  // namespace qstrr::cli
