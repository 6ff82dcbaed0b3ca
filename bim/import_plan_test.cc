#include "bim/import_plan.h"

#include <algorithm>
#include <set>
#include <string>

#include "absl/strings/str_cat.h"
#include "bim/read_ifc.h"
#include "bim/revision.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "ontology/validate.h"

namespace qstrr::bim {
namespace {

using ::testing::HasSubstr;

class ImportPlanTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto model = ReadIfc(QSTRR_FZK_HAUS);
    ASSERT_TRUE(model.ok()) << model.status();
    auto plan = PlanImport(*model, "fzk-haus");
    ASSERT_TRUE(plan.ok()) << plan.status();
    plan_ = new ImportPlan(*std::move(plan));
  }
  static void TearDownTestSuite() { delete plan_; }
  static ImportPlan* plan_;
};
ImportPlan* ImportPlanTest::plan_ = nullptr;

TEST_F(ImportPlanTest, TheHouseBecomesTheEntitiesOfOneBuilding) {
  const auto& by = plan_->report.entities_by_concept;
  EXPECT_EQ(by.at("Building"), 1);
  EXPECT_EQ(by.at("Storey"), 2);
  EXPECT_EQ(by.at("Room"), 7);
  EXPECT_EQ(by.at("Wall"), 13);
  EXPECT_EQ(by.at("Floor"), 4);
  EXPECT_EQ(by.at("Door"), 5);
  EXPECT_EQ(by.at("Window"), 11);
  EXPECT_EQ(by.at("Furniture"), 21);
  // The three virtual space boundaries: openings without a body, and none reported missing.
  EXPECT_EQ(by.at("Opening"), 3);
  for (const ontology::Entity& e : plan_->entities) {
    if (e.concept_name != "Opening") continue;
    EXPECT_TRUE(std::holds_alternative<std::monostate>(e.shape)) << e.id;
    EXPECT_EQ(e.label, "opening");
    EXPECT_EQ(std::count(plan_->report.without_shape.begin(), plan_->report.without_shape.end(),
                         e.id),
              0);
  }
  EXPECT_TRUE(plan_->report.skipped_by_class.contains("IfcOpeningElement"));
  ASSERT_FALSE(plan_->entities.empty());
  EXPECT_EQ(plan_->entities[0].id, "fzk-haus");
  EXPECT_EQ(plan_->entities[0].concept_name, "Building");
  std::set<std::string> ids;
  for (const auto& e : plan_->entities) {
    EXPECT_TRUE(ontology::ValidateId(e.id).ok()) << e.id;
    EXPECT_TRUE(ids.insert(e.id).second) << "twice: " << e.id;
    EXPECT_EQ(e.building_id, e.concept_name == "Building" ? "" : "fzk-haus") << e.id;
    if (e.concept_name != "Building") {
      const std::string gid = ExternalId("fzk-haus", e.id);
      EXPECT_EQ(gid.size(), 22u) << e.id;
      EXPECT_EQ(EntityIdOf("fzk-haus", gid), e.id);
    }
  }
  // The kitchen keeps its decoded name as its label.
  EXPECT_TRUE(std::any_of(plan_->entities.begin(), plan_->entities.end(), [](const auto& e) {
    return e.concept_name == "Room" && e.label == "Küche";
  }));
}

TEST_F(ImportPlanTest, OpenShellsGetTheirHullAndTheReportSaysSo) {
  int furniture_hulls = 0;
  for (const auto& h : plan_->report.hulls) {
    if (h.reason == "open shell") ++furniture_hulls;
  }
  EXPECT_GE(furniture_hulls, 18);
  for (const auto& e : plan_->entities) {
    if (e.concept_name == "Room" || e.concept_name == "Wall") {
      // Spaces and walls are closed meshes (a wall failing the mesh check would be listed).
      const bool hulled = std::any_of(plan_->report.hulls.begin(), plan_->report.hulls.end(),
                                      [&](const auto& h) { return h.entity_id == e.id; });
      EXPECT_TRUE(std::holds_alternative<ontology::MeshShape>(e.shape) || hulled) << e.id;
    }
    if (e.concept_name == "Storey") {
      EXPECT_TRUE(std::holds_alternative<ontology::BoxShape>(e.shape)) << e.id;
    }
  }
}

TEST_F(ImportPlanTest, RelationsComeFromTheFilesRelationships) {
  int part_of = 0, joints = 0, bounded = 0;
  std::set<std::string> ids;
  for (const auto& e : plan_->entities) ids.insert(e.id);
  for (const auto& r : plan_->relations) {
    EXPECT_TRUE(ids.contains(r.subject_id)) << r.subject_id;
    EXPECT_TRUE(ids.contains(r.object_id)) << r.object_id;
    EXPECT_EQ(r.source, "ifc");
    if (r.relation == "contained_in") ++part_of;
    EXPECT_NE(r.relation, "P");  // the spatial structure is not a topological claim
    if (r.relation == "connected_via_joint") ++joints;
    if (r.relation == "bounded_by") ++bounded;
  }
  EXPECT_EQ(joints, 16);  // 5 doors and 11 windows, each in its wall
  // Every imported element is part of a storey or the building, every storey of the building.
  EXPECT_GE(part_of, plan_->entities.size() - 1 - plan_->report.entities_by_concept.at("Room"));
  EXPECT_GT(bounded, 0);
  EXPECT_LE(bounded, 92);
  EXPECT_GT(plan_->report.boundaries_checked, 0);
  EXPECT_EQ(plan_->report.relations, static_cast<int>(plan_->relations.size()));
}

TEST(ImportPlanErrors, ABadBuildingIdIsRefused) {
  IfcModel model;
  EXPECT_THAT(PlanImport(model, "no spaces").status().message(), HasSubstr("building id"));
  EXPECT_THAT(PlanImport(model, std::string(101, 'b')).status().message(), HasSubstr("at most 100"));
  EXPECT_EQ(ExternalId("b", "other:thing"), "");
}

TEST_F(ImportPlanTest, TheHouseReadAgainIsNoRevision) {
  auto model = ReadIfc(QSTRR_FZK_HAUS);
  ASSERT_TRUE(model.ok()) << model.status();
  auto again = PlanImport(*model, "fzk-haus");
  ASSERT_TRUE(again.ok()) << again.status();
  StoredBuilding stored;
  for (const ontology::Entity& e : plan_->entities) stored.entities.push_back({e, 10, {10, 1}});
  for (ontology::RelationAssertion a : plan_->relations) {
    a.id = absl::StrCat("r", stored.relations.size());
    a.valid.begin = 10;
    stored.relations.push_back(std::move(a));
  }
  auto revision = PlanRevision(*again, stored, "fzk-haus", 20);
  ASSERT_TRUE(revision.ok()) << revision.status();
  EXPECT_TRUE(revision->empty()) << revision->updates.size() << " updates, "
                                 << revision->creates.size() << " creations";
}

}  // namespace
}  // namespace qstrr::bim
