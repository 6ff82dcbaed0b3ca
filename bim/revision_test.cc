#include "bim/revision.h"

#include <string>
#include <utility>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace qstrr::bim {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

constexpr ontology::TimeNs kImported = 1'000;
constexpr ontology::TimeNs kRevised = 2'000;

// A unit cube as a mesh, its triangles in the order given.
ontology::MeshShape Cube(double x0) {
  ontology::MeshShape m;
  for (int i = 0; i < 8; ++i) {
    m.vertices.insert(m.vertices.end(), {x0 + (i & 1), double((i >> 1) & 1), double((i >> 2) & 1)});
  }
  m.indices = {0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4,
               2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};
  return m;
}

ontology::Entity Entity(const std::string& id, const std::string& concept_name,
                        const std::string& label, ontology::Shape shape = {}) {
  ontology::Entity e;
  e.id = id;
  e.concept_name = concept_name;
  e.label = label;
  e.shape = std::move(shape);
  if (concept_name != "Building") e.building_id = "house";
  return e;
}

ontology::RelationAssertion Relation(const std::string& subject, const std::string& relation,
                                     const std::string& object) {
  ontology::RelationAssertion a;
  a.subject_id = subject;
  a.relation = relation;
  a.object_id = object;
  a.source = "ifc";
  return a;
}

// The design of the first import: a building, a room, a wall bounding it, a door in the wall.
ImportPlan FirstDesign() {
  ImportPlan plan;
  plan.entities = {Entity("house", "Building", "House"), Entity("house:room", "Room", "Kitchen", Cube(0)),
                   Entity("house:wall", "Wall", "Wall", Cube(1)),
                   Entity("house:door", "Door", "Door", Cube(2))};
  plan.relations = {Relation("house:room", "bounded_by", "house:wall"),
                    Relation("house:door", "connected_via_joint", "house:wall")};
  return plan;
}

// The store after importing `plan` at kImported (the first versions), with a robot that is
// not the file's, and an ended relation of an earlier design.
StoredBuilding Stored(const ImportPlan& plan) {
  StoredBuilding stored;
  for (const ontology::Entity& e : plan.entities) stored.entities.push_back({e, kImported, {kImported, 1}});
  stored.entities.push_back({Entity("robot-1", "Robot", "Robot"), kImported, {kImported, 3}});
  int n = 0;
  for (ontology::RelationAssertion a : plan.relations) {
    a.id = absl::StrCat("r", n++);
    a.valid.begin = kImported;
    stored.relations.push_back(a);
  }
  ontology::RelationAssertion old = Relation("house:room", "bounded_by", "house:door");
  old.id = "old";
  old.valid = {0, kImported};
  stored.relations.push_back(old);
  return stored;
}

TEST(RevisionTest, TheSameDesignChangesNothing) {
  const ImportPlan plan = FirstDesign();
  auto revision = PlanRevision(plan, Stored(plan), "house", kRevised);
  ASSERT_TRUE(revision.ok()) << revision.status();
  EXPECT_TRUE(revision->empty());
}

TEST(RevisionTest, AMeshTriangulatedOtherwiseIsTheSameShape) {
  ontology::MeshShape turned = Cube(0);
  // The triangles in another order, one turned about (its orientation repaired by the store).
  std::rotate(turned.indices.begin(), turned.indices.begin() + 6, turned.indices.end());
  std::swap(turned.indices[1], turned.indices[2]);
  EXPECT_TRUE(SameShape(Cube(0), turned));
  // The same eight vertices listed in another order, the triangles renumbered.
  ontology::MeshShape renumbered = Cube(0);
  for (int k = 0; k < 3; ++k) std::swap(renumbered.vertices[k], renumbered.vertices[21 + k]);
  for (uint32_t& i : renumbered.indices) i = i == 0 ? 7 : i == 7 ? 0 : i;
  EXPECT_TRUE(SameShape(Cube(0), renumbered));
  EXPECT_FALSE(SameShape(Cube(0), Cube(0.01)));
  // The hull of the same points: the same element, whose mesh failed the check in one run.
  EXPECT_TRUE(SameShape(Cube(0), ontology::ConvexHullShape{Cube(0).vertices}));
  EXPECT_FALSE(SameShape(Cube(0), ontology::ConvexHullShape{Cube(0.5).vertices}));
  EXPECT_FALSE(SameShape(ontology::BoxShape{{0, 0, 0}, {1, 1, 1}}, Cube(0)));
}

TEST(RevisionTest, ChangesAreWrittenAsUpdatesCreationsDeletionsAndEndedRelations) {
  const ImportPlan first = FirstDesign();
  StoredBuilding stored = Stored(first);
  stored.entities[1].entity.attributes.material = "tiles";  // set by hand after the import
  stored.entities[1].record.version = 4;
  ImportPlan next = first;
  next.entities[1].label = "Kitchen and dining";  // renamed
  next.entities[2].shape = Cube(1.5);             // the wall moved
  next.entities.pop_back();                       // the door taken out
  next.entities.push_back(Entity("house:window", "Window", "Window", Cube(3)));
  next.relations.pop_back();
  next.relations.push_back(Relation("house:window", "connected_via_joint", "house:wall"));

  auto revision = PlanRevision(next, stored, "house", kRevised);
  ASSERT_TRUE(revision.ok()) << revision.status();
  ASSERT_EQ(revision->updates.size(), 2u);
  EXPECT_EQ(revision->updates[0].entity.id, "house:room");
  EXPECT_THAT(revision->updates[0].changed, ElementsAre("label"));
  EXPECT_EQ(revision->updates[0].expected_version, 4);
  EXPECT_EQ(revision->updates[0].entity.attributes.material, "tiles");  // kept
  EXPECT_THAT(revision->updates[1].changed, ElementsAre("shape"));
  ASSERT_EQ(revision->creates.size(), 1u);
  EXPECT_EQ(revision->creates[0].id, "house:window");
  ASSERT_EQ(revision->deletions.size(), 1u);  // the door; never the robot
  EXPECT_EQ(revision->deletions[0].id, "house:door");
  ASSERT_EQ(revision->ends.size(), 1u);
  EXPECT_EQ(revision->ends[0].id, "r1");
  ASSERT_EQ(revision->asserts.size(), 1u);
  EXPECT_EQ(revision->asserts[0].subject_id, "house:window");
}

TEST(RevisionTest, ARelationOfAnEarlierDesignComesBackAsANewAssertion) {
  ImportPlan next = FirstDesign();
  next.relations.push_back(Relation("house:room", "bounded_by", "house:door"));
  auto revision = PlanRevision(next, Stored(FirstDesign()), "house", kRevised);
  ASSERT_TRUE(revision.ok()) << revision.status();
  ASSERT_EQ(revision->asserts.size(), 1u);
  EXPECT_EQ(revision->asserts[0].object_id, "house:door");
  EXPECT_TRUE(revision->ends.empty());
}

TEST(RevisionTest, TheRelationsOfADeletedElementEndEvenWhereThePlanStillNamesThem) {
  ImportPlan next = FirstDesign();
  next.entities.pop_back();  // the door out; its relation left in the plan
  auto revision = PlanRevision(next, Stored(FirstDesign()), "house", kRevised);
  ASSERT_TRUE(revision.ok()) << revision.status();
  ASSERT_EQ(revision->deletions.size(), 1u);
  ASSERT_EQ(revision->ends.size(), 1u);
  EXPECT_EQ(revision->ends[0].subject_id, "house:door");
  EXPECT_TRUE(revision->asserts.empty());
}

TEST(RevisionTest, AHingeEndsOnlyWithItsDoor) {
  ImportPlan first = FirstDesign();
  ontology::RelationAssertion hinge = Relation("house:door", "free_rotation_around_axis",
                                               "house:wall");
  hinge.attachment.emplace().axis = ontology::Vec3{0, 0, 1};
  first.relations.push_back(hinge);
  const StoredBuilding stored = Stored(first);
  ImportPlan unhinged = first;
  unhinged.relations.pop_back();
  auto refused = PlanRevision(unhinged, stored, "house", kRevised);
  EXPECT_EQ(refused.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(refused.status().message(), HasSubstr("an attachment cannot be ended"));
  ImportPlan without_door = first;
  without_door.entities.pop_back();
  auto revision = PlanRevision(without_door, stored, "house", kRevised);
  ASSERT_TRUE(revision.ok()) << revision.status();
  ASSERT_EQ(revision->ends.size(), 1u);  // connected_via_joint; the hinge goes with the door
  EXPECT_EQ(revision->ends[0].relation, "connected_via_joint");
}

TEST(RevisionTest, ABuildingMovedOnItsSiteIsAChangeOfItsPlacement) {
  const ImportPlan first = FirstDesign();
  ImportPlan moved = first;
  moved.entities[0].placement = ontology::Pose{{0, 0, 0}, {-1, 0, 0, 0}};  // q and -q: the same
  auto same = PlanRevision(moved, Stored(first), "house", kRevised);
  ASSERT_TRUE(same.ok()) << same.status();
  EXPECT_TRUE(same->empty());
  moved.entities[0].placement = ontology::Pose{{12.5, 0, 0}, {}};
  auto revision = PlanRevision(moved, Stored(first), "house", kRevised);
  ASSERT_TRUE(revision.ok()) << revision.status();
  ASSERT_EQ(revision->updates.size(), 1u);
  EXPECT_EQ(revision->updates[0].entity.id, "house");
  EXPECT_THAT(revision->updates[0].changed, ElementsAre("placement"));
}

TEST(RevisionTest, ARevisionBeforeTheDesignItRevisesIsRefused) {
  const ImportPlan plan = FirstDesign();
  auto revision = PlanRevision(plan, Stored(plan), "house", kImported - 1);
  EXPECT_EQ(revision.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(revision.status().message(), HasSubstr("after the revision's valid time"));
}

}  // namespace
}  // namespace qstrr::bim
