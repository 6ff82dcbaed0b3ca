#include "clients/cli/entity_jsonl.h"

#include <fstream>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace qstrr::cli {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

TEST(ParseEntityLineTest, EveryKey) {
  qstrr::v1::Entity e;
  absl::StatusOr<bool> parsed = ParseEntityLine(
      R"({"id": "chair-1", "concept": "Chair", "label": "red chair", "box": [0, 0, 0, 0.5, 0.5, 1],)"
      R"( "mass": 5, "center_of_mass": [0.25, 0.25, 0.5], "inertia": [1,0,0,0,1,0,0,0,1],)"
      R"( "material": "wood", "friction": 0.4, "restitution": 0.2})",
      "", &e);
  ASSERT_TRUE(parsed.ok()) << parsed.status();
  EXPECT_TRUE(*parsed);
  EXPECT_EQ(e.id(), "chair-1");
  EXPECT_EQ(e.concept_name(), "Chair");
  EXPECT_EQ(e.label(), "red chair");
  EXPECT_EQ(e.shape().box().max().x(), 0.5);
  EXPECT_EQ(e.shape().box().max().z(), 1);
  EXPECT_EQ(e.attributes().mass(), 5);
  EXPECT_EQ(e.attributes().center_of_mass().z(), 0.5);
  EXPECT_THAT(e.attributes().inertia(), ElementsAre(1, 0, 0, 0, 1, 0, 0, 0, 1));
  EXPECT_EQ(e.attributes().material(), "wood");
  EXPECT_EQ(e.attributes().friction(), 0.4);
  EXPECT_EQ(e.attributes().restitution(), 0.2);
}

TEST(ParseEntityLineTest, OnlyAConceptAndOtherShapes) {
  qstrr::v1::Entity e;
  ASSERT_TRUE(*ParseEntityLine(R"({"concept": "Room"})", "", &e));
  EXPECT_EQ(e.concept_name(), "Room");
  EXPECT_FALSE(e.has_shape());
  EXPECT_FALSE(e.has_attributes());
  ASSERT_TRUE(*ParseEntityLine(R"({"concept": "Box", "oriented_box": [1,2,3, 1,0,0,0, 0.5,0.5,1]})",
                               "", &e));
  EXPECT_EQ(e.shape().oriented_box().center().position().y(), 2);
  EXPECT_EQ(e.shape().oriented_box().half_extents().z(), 1);
  ASSERT_TRUE(*ParseEntityLine(
      R"({"concept": "Box", "shape": {"box": {"min": {"x": 1}, "max": {"x": 2, "y": 1, "z": 1}}}})",
      "", &e));
  EXPECT_EQ(e.shape().box().min().x(), 1);
}

TEST(ParseEntityLineTest, BlankAndCommentLinesAreSkipped) {
  qstrr::v1::Entity e;
  EXPECT_FALSE(*ParseEntityLine("", "", &e));
  EXPECT_FALSE(*ParseEntityLine("   ", "", &e));
  EXPECT_FALSE(*ParseEntityLine("# id, concept, box", "", &e));
}

TEST(ParseEntityLineTest, MeshPathsAreRelativeToTheFilesFolder) {
  const std::string dir = ::testing::TempDir();
  std::ofstream(dir + "/tet.off") << "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
                                     "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  qstrr::v1::Entity e;
  absl::StatusOr<bool> parsed = ParseEntityLine(R"({"concept": "Box", "mesh": "tet.off"})", dir, &e);
  ASSERT_TRUE(parsed.ok()) << parsed.status();
  EXPECT_EQ(e.shape().mesh().indices_size(), 12);
  EXPECT_THAT(ParseEntityLine(R"({"concept": "Box", "mesh": "missing.off"})", dir, &e)
                  .status()
                  .message(),
              HasSubstr("\"mesh\": "));
}

TEST(ParseEntityLineTest, RefusalsNameTheKey) {
  struct Case {
    const char* line;
    const char* message;
  };
  const Case cases[] = {
      {R"({"id": "a"})", "\"concept\" is missing"},
      {R"({"concept": 3})", "\"concept\": expected a string"},
      {R"({"concept": "Room", "box": [0, 0, 0, 1, 1]})", "\"box\": expected a list of 6 numbers"},
      {R"({"concept": "Room", "box": [0, 0, 0, 1, 1, "x"]})", "\"box\": expected a list of 6"},
      {R"({"concept": "Room", "mass": "heavy"})", "\"mass\": expected a number"},
      {R"({"concept": "Room", "colour": "red"})", "unknown key \"colour\""},
      {R"({"concept": "Room", "box": [0,0,0,1,1,1], "mesh": "a.off"})", "both give a shape"},
      {R"({"concept": "Room", "shape": {"cube": 1}})", "not a qstrr.v1.Shape"},
      {R"({"concept": "Room")", "not a JSON object"},
      {R"(["Room"])", "expected a JSON object"},
  };
  for (const Case& c : cases) {
    qstrr::v1::Entity e;
    absl::StatusOr<bool> parsed = ParseEntityLine(c.line, "", &e);
    ASSERT_FALSE(parsed.ok()) << c.line;
    EXPECT_EQ(parsed.status().code(), absl::StatusCode::kInvalidArgument) << c.line;
    EXPECT_THAT(parsed.status().message(), HasSubstr(c.message)) << c.line;
  }
}

}  // namespace
}  // namespace qstrr::cli
