#include "bim/import_plan.h"

#include <algorithm>
#include <set>
#include <string>

#include "absl/strings/str_cat.h"
#include "bim/read_ifc.h"
#include "bim/revision.h"
#include "geometry/mass_properties.h"
#include "geometry/shapes.h"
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
    model_ = new IfcModel(*std::move(model));
    plan_ = new ImportPlan(*std::move(plan));
  }
  static void TearDownTestSuite() {
    delete plan_;
    delete model_;
  }
  static const ontology::Entity& Entity(const std::string& global_id) {
    const std::string id = EntityIdOf("fzk-haus", global_id);
    for (const auto& e : plan_->entities) {
      if (e.id == id) return e;
    }
    ADD_FAILURE() << "no entity " << id;
    return plan_->entities[0];
  }
  static const IfcElement& Element(const std::string& global_id) {
    for (const auto& e : model_->elements) {
      if (e.object.global_id == global_id) return e;
    }
    ADD_FAILURE() << "no element " << global_id;
    return model_->elements[0];
  }
  static IfcModel* model_;
  static ImportPlan* plan_;
};
IfcModel* ImportPlanTest::model_ = nullptr;
ImportPlan* ImportPlanTest::plan_ = nullptr;

// The volume of a mesh shape (0 for another kind).
double VolumeOf(const ontology::Shape& shape) {
  const auto* m = std::get_if<ontology::MeshShape>(&shape);
  if (m == nullptr) return 0;
  geometry::TriangleMesh mesh;
  for (std::size_t i = 0; i + 2 < m->vertices.size(); i += 3) {
    mesh.vertices.emplace_back(m->vertices[i], m->vertices[i + 1], m->vertices[i + 2]);
  }
  for (std::size_t i = 0; i + 2 < m->indices.size(); i += 3) {
    mesh.triangles.push_back({m->indices[i], m->indices[i + 1], m->indices[i + 2]});
  }
  return geometry::ComputeMassProperties(mesh, 1.0).volume;
}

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
    EXPECT_EQ(
        std::count(plan_->report.without_shape.begin(), plan_->report.without_shape.end(), e.id),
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
      // Spaces and walls are closed meshes (one failing the mesh check and its repair would be
      // listed).
      const bool hulled = std::any_of(plan_->report.hulls.begin(), plan_->report.hulls.end(),
                                      [&](const auto& h) { return h.entity_id == e.id; });
      EXPECT_TRUE(std::holds_alternative<ontology::MeshShape>(e.shape) || hulled) << e.id;
    }
    if (e.concept_name == "Storey") {
      EXPECT_TRUE(std::holds_alternative<ontology::BoxShape>(e.shape)) << e.id;
    }
  }
}

// Of the house's 42 elements that came out of IFC++ as an open shell or as a closed mesh that fails
// the mesh check, the 18 open shells (furniture) keep their hulls, and so do 4 closed meshes beyond
// repair: assemblies whose bodies touch along an edge or at a vertex (the spiral stair, the two
// upper-floor windows, the treadmill). The other closed meshes are repaired: walls with slivers
// where Carve cut their openings (which walls, and how many, changes from run to run), the
// gallery space clipped by the roof, and the windows, doors and furniture made of several bodies.
TEST_F(ImportPlanTest, ClosedMeshesThatFailTheCheckAreRepaired) {
  const ImportReport& report = plan_->report;
  EXPECT_EQ(report.hulls.size(), 22u);  // 42 before meshes were repaired
  std::set<std::string> beyond_repair;
  for (const auto& h : report.hulls) {
    if (h.reason == "open shell") continue;
    EXPECT_THAT(h.reason, HasSubstr("; not repaired: ")) << h.entity_id;
    beyond_repair.insert(h.entity_id);
  }
  EXPECT_EQ(beyond_repair,
            (std::set<std::string>{EntityIdOf("fzk-haus", "38a9vdh9bF5Qg28GWyHhlr"),
                                   EntityIdOf("fzk-haus", "2ACmFFQhT1Ouf0x4YRUh9m"),
                                   EntityIdOf("fzk-haus", "1zOBw0Gej5Wf0QAJfHnOc0"),
                                   EntityIdOf("fzk-haus", "1Q_VN7a91DpxA$Qth_NEOJ")}));
  EXPECT_GE(report.repaired.size(), 20u);
  for (const auto& r : report.repaired) {
    EXPECT_FALSE(r.problem.empty()) << r.entity_id;
    EXPECT_FALSE(r.repairs.empty()) << r.entity_id;
  }
  // Every wall, room and door keeps a mesh: a wall's door opening stays open.
  for (const auto& e : plan_->entities) {
    if (e.concept_name == "Wall" || e.concept_name == "Room" || e.concept_name == "Door") {
      EXPECT_TRUE(std::holds_alternative<ontology::MeshShape>(e.shape)) << e.id;
    }
  }
  // Each repaired mesh bounds a volume, less than its points' hull.
  for (const auto& r : report.repaired) {
    const ontology::Entity* e = nullptr;
    for (const auto& x : plan_->entities) {
      if (x.id == r.entity_id) e = &x;
    }
    ASSERT_NE(e, nullptr) << r.entity_id;
    const double volume = VolumeOf(e->shape);
    auto hull =
        geometry::MakeConvexHull(Element(ExternalId("fzk-haus", r.entity_id)).mesh.vertices);
    ASSERT_TRUE(hull.ok()) << hull.status();
    EXPECT_GT(volume, 0) << r.entity_id;
    EXPECT_LT(volume, geometry::ComputeMassProperties(hull->mesh(), 1.0).volume) << r.entity_id;
  }
}

// Both walls fail the mesh check as Carve triangulates them (slivers) in most runs, and the
// window always (its bodies touch): each keeps the volume its IFC geometry defines.
TEST_F(ImportPlanTest, RepairedMeshesKeepTheVolumesOfTheirIfcSolids) {
  // Wand-Ext-ERDG-2, three window openings: IfcExtrudedAreaSolid of the profile (0.3, -0.3),
  // (11.7, -0.3), (12, 0), (0, 0) (a trapezoid of area (12 + 11.4) / 2 * 0.3 = 3.51 m^2) by
  // 2.7 m, less three openings (IfcRectangleProfileDef 2 x 1.2 extruded 0.3 m through it).
  const double ground_floor = 3.51 * 2.7 - 3 * (2.0 * 1.2 * 0.3);
  EXPECT_NEAR(VolumeOf(Entity("1bzfVsJqn8De5PukCrqylz").shape), ground_floor, 1e-9);
  // Wand-Ext-OG-2: the same profile by 3.5 m, clipped by the roof's IfcHalfSpaceSolid through
  // (0, 0.21650635, 0.375) with normal (0, -0.5, -0.8660254): its height at y is
  // a - s y with s = 0.5 / 0.8660254 and a = 0.375 + 0.21650635 s, its length 12 + 2y, so its
  // volume is the integral of (12 + 2y)(a - s y) over y in [-0.3, 0]: 3.51 a + 0.522 s.
  const double s = 0.5 / 0.8660254, a = 0.375 + 0.21650635 * s;
  EXPECT_NEAR(VolumeOf(Entity("25OWQvmXj5BPgyergP43tY").shape), 3.51 * a + 0.522 * s, 1e-7);
  // EG-Fenster-1, seven bodies (frame, sashes, panes) that touch but do not overlap: their union
  // has the volume of the seven.
  const double bodies =
      geometry::ComputeMassProperties(Element("1TAI4ouKX4Xx4lBDZIu5qM").mesh, 1.0).volume;
  EXPECT_NEAR(VolumeOf(Entity("1TAI4ouKX4Xx4lBDZIu5qM").shape), bodies, 1e-12);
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
  EXPECT_THAT(PlanImport(model, std::string(101, 'b')).status().message(),
              HasSubstr("at most 100"));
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
