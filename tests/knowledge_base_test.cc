// The knowledge base on a real SQLite file with the default ontology: ontology extensions and
// their replay, concept and relation hierarchies in queries, pose interpolation, validation.
#include "reasoner/knowledge_base.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/kb_test_util.h"
#include "ontology/ontology_format.h"
#include "storage/sqlite_store.h"

namespace qstrr {
namespace {

using ontology::kTimeMax;
using ::testing::HasSubstr;

class KnowledgeBaseTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing_util::FreshTestDir("qstrr_kb_test_");
    Open();
  }
  void TearDown() override {
    kb_.reset();
    store_.reset();
    std::filesystem::remove_all(dir_);
  }
  void Open() { testing_util::OpenTestKb(dir_, {}, &store_, &kb_); }
  ontology::Entity Entity(const std::string& id, const std::string& concept_name) {
    ontology::Entity e;
    e.id = id;
    e.concept_name = concept_name;
    e.shape = ontology::BoxShape{{0, 0, 0}, {1, 1, 1}};
    return e;
  }

  std::filesystem::path dir_;
  std::unique_ptr<storage::SqliteStore> store_;
  std::unique_ptr<reasoner::KnowledgeBase> kb_;
};

TEST_F(KnowledgeBaseTest, ExtensionIsVersionedAndReplayedAfterRestart) {
  auto before = kb_->GetOntology({});
  ASSERT_TRUE(before.ok());
  EXPECT_EQ(before->version(), 0);
  ontology::Concept kiosk;
  kiosk.name = "Kiosk";
  kiosk.parents = {"Furniture"};
  auto change = kb_->AddConcept(kiosk);
  ASSERT_TRUE(change.ok()) << change.status();
  EXPECT_EQ(change->version, 1);
  EXPECT_TRUE(kb_->GetOntology({})->IsA("Kiosk", "PhysicalObject"));
  // A duplicate is refused and records nothing.
  auto dup = kb_->AddConcept(kiosk);
  EXPECT_EQ(dup.status().code(), absl::StatusCode::kAlreadyExists);
  EXPECT_THAT(dup.status().message(), HasSubstr("concept 'Kiosk' already exists"));
  // Another error of the ontology (an unknown parent) is INVALID_ARGUMENT, also recording nothing.
  ontology::Concept orphan_def;
  orphan_def.name = "Orphan";
  orphan_def.parents = {"Nowhere"};
  auto orphan = kb_->AddConcept(orphan_def);
  EXPECT_EQ(orphan.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(orphan.status().message(), HasSubstr("unknown parent 'Nowhere'"));
  Open();
  auto after = kb_->GetOntology({});
  EXPECT_EQ(after->version(), 1);
  EXPECT_NE(after->FindConcept("Kiosk"), nullptr);
  // As of before the extension, the ontology did not have it.
  auto then = kb_->GetOntology({change->record_time - 1});
  ASSERT_TRUE(then.ok());
  EXPECT_EQ(then->FindConcept("Kiosk"), nullptr);
}

TEST_F(KnowledgeBaseTest, ListEntitiesExpandsSubconcepts) {
  ASSERT_TRUE(kb_->CreateEntity(Entity("chair-1", "Chair"), kTimeMax).ok());
  ASSERT_TRUE(kb_->CreateEntity(Entity("table-1", "Table"), kTimeMax).ok());
  ASSERT_TRUE(kb_->CreateEntity(Entity("cam-1", "Camera"), kTimeMax).ok());
  ontology::EntityQuery q;
  q.concepts = {"Furniture"};
  auto page = kb_->ListEntities(q);
  ASSERT_TRUE(page.ok()) << page.status();
  ASSERT_EQ(page->entities.size(), 2u);
  EXPECT_EQ(page->entities[0].entity.id, "chair-1");
  q.concepts = {"NoSuchConcept"};
  EXPECT_EQ(kb_->ListEntities(q).status().code(), absl::StatusCode::kInvalidArgument);
}

TEST_F(KnowledgeBaseTest, CreateRefusesUnknownConceptAndBadShapes) {
  auto unknown = kb_->CreateEntity(Entity("x", "Unicorn"), kTimeMax);
  EXPECT_EQ(unknown.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(unknown.status().message(), HasSubstr("unknown concept 'Unicorn'"));
  auto e = Entity("m", "Box");
  e.shape = ontology::MeshShape{{0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 7}, false};
  auto bad = kb_->CreateEntity(e, kTimeMax);
  EXPECT_EQ(bad.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(bad.status().message(), HasSubstr("refers to vertex 7"));
  e.shape = ontology::BoxShape{{0, 0, NAN}, {1, 1, 1}};
  EXPECT_THAT(kb_->CreateEntity(e, kTimeMax).status().message(), HasSubstr("NaN"));
  EXPECT_EQ(kb_->ListEntities({})->entities.size(), 0u);
}

TEST_F(KnowledgeBaseTest, GeneratedIdsAreUniqueAndNamedAfterTheConcept) {
  auto a = kb_->CreateEntity(Entity("", "Backpack"), kTimeMax);
  auto b = kb_->CreateEntity(Entity("", "Backpack"), kTimeMax);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_THAT(a->entity.id, ::testing::StartsWith("backpack-"));
  EXPECT_NE(a->entity.id, b->entity.id);
}

TEST_F(KnowledgeBaseTest, PoseIsInterpolatedBetweenSamples) {
  ASSERT_TRUE(kb_->CreateEntity(Entity("robot", "Robot"), 0).ok());
  ontology::PoseSample a{"robot", 1000, "map", {{0, 0, 0}, {1, 0, 0, 0}}};
  const double s = std::sqrt(0.5);
  ontology::PoseSample b{"robot", 3000, "map", {{10, 4, 0}, {s, 0, 0, s}}};  // 90 deg about z
  ASSERT_TRUE(kb_->AppendPoses({{a, b}}).ok());
  auto mid = kb_->GetPose("robot", 2000, {});
  ASSERT_TRUE(mid.ok()) << mid.status();
  EXPECT_TRUE(mid->interpolated);
  EXPECT_DOUBLE_EQ(mid->sample.pose.position.x, 5);
  EXPECT_DOUBLE_EQ(mid->sample.pose.position.y, 2);
  EXPECT_NEAR(mid->sample.pose.orientation.w, std::cos(M_PI / 8), 1e-12);
  EXPECT_NEAR(mid->sample.pose.orientation.z, std::sin(M_PI / 8), 1e-12);
  auto held = kb_->GetPose("robot", 9000, {});
  EXPECT_FALSE(held->interpolated);
  EXPECT_EQ(held->sample.pose.position.x, 10);
  auto early = kb_->GetPose("robot", 999, {});
  EXPECT_EQ(early.status().code(), absl::StatusCode::kOutOfRange);
  EXPECT_THAT(early.status().message(), HasSubstr("first sample"));
}

TEST_F(KnowledgeBaseTest, BatchIsCheckedWholeBeforeAnythingIsWritten) {
  ASSERT_TRUE(kb_->CreateEntity(Entity("robot", "Robot"), 0).ok());
  ontology::PoseSample good{"robot", 1000, "map", {}};
  ontology::PoseSample bad{"robot", 2000, "map", {{0, 0, 0}, {2, 0, 0, 0}}};
  auto refused = kb_->AppendPoses({{good, bad}});
  EXPECT_EQ(refused.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(refused.status().message(), HasSubstr("samples[1].pose"));
  EXPECT_THAT(refused.status().message(), HasSubstr("unit quaternion"));
  EXPECT_EQ(kb_->GetPose("robot", 5000, {}).status().code(), absl::StatusCode::kOutOfRange);
  ontology::PoseSample same{"robot", 1000, "map", {}};
  EXPECT_THAT(kb_->AppendPoses({{good, same}}).status().message(), HasSubstr("must increase"));
}

TEST_F(KnowledgeBaseTest, RelationsUseTheRelationHierarchyAndAxioms) {
  ASSERT_TRUE(kb_->CreateEntity(Entity("room", "Room"), 0).ok());
  ASSERT_TRUE(kb_->CreateEntity(Entity("chair", "Chair"), 0).ok());
  ontology::RelationAssertion a;
  a.subject_id = "chair";
  a.relation = "NTPP";
  a.object_id = "room";
  a.valid = {100, std::nullopt};
  auto stored = kb_->AssertRelation(a);
  ASSERT_TRUE(stored.ok()) << stored.status();
  ontology::RelationQuery q;
  q.relations = {"P"};
  auto page = kb_->ListRelations(q);
  ASSERT_EQ(page->assertions.size(), 1u);
  EXPECT_EQ(page->assertions[0].relation, "NTPP");
  q.relations = {"EC"};
  EXPECT_EQ(kb_->ListRelations(q)->assertions.size(), 0u);

  a.relation = "NTPP";
  a.object_id = "chair";
  auto self = kb_->AssertRelation(a);
  EXPECT_EQ(self.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(self.status().message(), HasSubstr("irreflexive"));
  a.relation = "inside_of_nothing";
  EXPECT_THAT(kb_->AssertRelation(a).status().message(), HasSubstr("unknown relation type"));
  a.relation = "EC";
  a.object_id = "room";
  a.valid = {100, 100};
  EXPECT_EQ(kb_->AssertRelation(a).status().code(), absl::StatusCode::kInvalidArgument);
}

TEST_F(KnowledgeBaseTest, EntitiesAndRelationsAreCheckedWholeAndWrittenTogether) {
  ontology::RelationAssertion in_room;
  in_room.subject_id = "chair";
  in_room.relation = "NTPP";
  in_room.object_id = "room";
  in_room.valid = {100, std::nullopt};
  // An unknown concept at index 1: named, and nothing written.
  auto refused = kb_->CreateEntitiesAndRelations(
      {Entity("room", "Room"), Entity("chair", "Unicorn")}, 100, {in_room});
  EXPECT_EQ(refused.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(refused.status().message(), HasSubstr("entities[1]: "));
  // A batch attaches only what it creates: a stored entity is attached with AssertRelation.
  ASSERT_TRUE(kb_->CreateEntity(Entity("lamp", "Light"), 100).ok());
  ontology::RelationAssertion locked = in_room;
  locked.subject_id = "lamp";
  locked.relation = "origins_locked";
  refused = kb_->CreateEntitiesAndRelations({Entity("room", "Room"), Entity("chair", "Chair")},
                                            100, {in_room, locked});
  EXPECT_EQ(refused.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(refused.status().message(), HasSubstr("relations[1]: 'origins_locked' attaches"));
  EXPECT_THAT(refused.status().message(), HasSubstr("'lamp' is not one"));
  EXPECT_EQ(kb_->ListEntities({})->entities.size(), 1u);

  locked.subject_id = "chair";  // one it creates: attached with it, where it is
  auto done = kb_->CreateEntitiesAndRelations(
      {Entity("room", "Room"), Entity("chair", "Chair")}, 100, {in_room, locked});
  ASSERT_TRUE(done.ok()) << done.status();
  ASSERT_EQ(done->relations.size(), 2u);
  EXPECT_THAT(done->relations[0].id, ::testing::StartsWith("ntpp-"));  // generated
  ASSERT_TRUE(done->relations[1].attachment.has_value());
  EXPECT_EQ(done->relations[1].attachment->offset, ontology::Pose{});
  EXPECT_EQ(kb_->ListEntities({})->entities.size(), 3u);
  ontology::RelationQuery q;
  q.relations = {"P"};
  EXPECT_EQ(kb_->ListRelations(q)->assertions.size(), 1u);
}

}  // namespace
}  // namespace qstrr
