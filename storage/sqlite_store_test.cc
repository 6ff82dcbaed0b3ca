#include "storage/sqlite_store.h"

#include <sqlite3.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <thread>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "storage/schema.h"
#include "storage/sqlite_connection.h"

namespace qstrr::storage {
namespace {

using ontology::BoxShape;
using ontology::Entity;
using ontology::kTimeMax;
using ontology::PoseBatch;
using ontology::PoseSample;
using ontology::RelationAssertion;
using ontology::TimeNs;
using ::testing::HasSubstr;

class SqliteStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("qstrr_store_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    path_ = (dir_ / "kb.db").string();
    Reopen();
  }
  void TearDown() override {
    store_.reset();
    std::filesystem::remove_all(dir_);
  }
  void Reopen() {
    store_.reset();
    auto store = SqliteStore::Open(path_);
    ASSERT_TRUE(store.ok()) << store.status();
    store_ = *std::move(store);
  }
  // A ChangeSet creating `entities` from `valid_from` and asserting `relations`.
  absl::StatusOr<ontology::ChangeSetResult> Create(const std::vector<Entity>& entities,
                                                   TimeNs valid_from,
                                                   const std::vector<RelationAssertion>& relations) {
    ontology::ChangeSet set;
    set.valid_from = valid_from;
    for (const Entity& e : entities) set.entities.push_back({ontology::EntityChange::Kind::kCreate, e});
    set.relations = relations;
    return store_->ApplyChanges(set);
  }
  static Entity MakeEntity(const std::string& id, const std::string& concept_name = "Chair") {
    Entity e;
    e.id = id;
    e.concept_name = concept_name;
    e.label = "a " + concept_name;
    e.attributes.mass = 4.5;
    e.shape = BoxShape{{0, 0, 0}, {1, 1, 1}};
    return e;
  }
  static PoseSample Sample(const std::string& id, TimeNs t, double x) {
    PoseSample s;
    s.entity_id = id;
    s.valid_time = t;
    s.frame_id = "map";
    s.pose.position = {x, 0, 0};
    return s;
  }

  std::filesystem::path dir_;
  std::string path_;
  std::unique_ptr<SqliteStore> store_;
};

TEST_F(SqliteStoreTest, EntitySurvivesReopen) {
  ASSERT_TRUE(store_->CreateEntity(MakeEntity("chair-1"), 100).ok());
  Reopen();
  auto v = store_->GetEntity("chair-1", kTimeMax, {});
  ASSERT_TRUE(v.ok()) << v.status();
  EXPECT_EQ(v->entity, MakeEntity("chair-1"));
  EXPECT_EQ(v->valid_from, 100);
  EXPECT_EQ(v->record.version, 1);
}

TEST_F(SqliteStoreTest, SecondOpenOfSameDatabaseIsRefused) {
  auto second = SqliteStore::Open(path_);
  ASSERT_FALSE(second.ok());
  EXPECT_EQ(second.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(second.status().message(), HasSubstr("in use by another qstrrd"));
  EXPECT_THAT(second.status().message(), HasSubstr(std::to_string(::getpid())));
}

TEST_F(SqliteStoreTest, DuplicateIdIsRefusedAlsoAfterDelete) {
  ASSERT_TRUE(store_->CreateEntity(MakeEntity("a"), kTimeMax).ok());
  EXPECT_EQ(store_->CreateEntity(MakeEntity("a"), kTimeMax).status().code(),
            absl::StatusCode::kAlreadyExists);
  ASSERT_TRUE(store_->DeleteEntity("a", kTimeMax).ok());
  EXPECT_EQ(store_->CreateEntity(MakeEntity("a"), kTimeMax).status().code(),
            absl::StatusCode::kAlreadyExists);
}

TEST_F(SqliteStoreTest, AsOfReadsSeeWhatWasBelievedThen) {
  auto created = store_->CreateEntity(MakeEntity("c"), 0);
  ASSERT_TRUE(created.ok());
  TimeNs first = created->record.record_time;
  auto updated = store_->UpdateEntity("c", 50, [](Entity& e) {
    e.label = "renamed";
    return absl::OkStatus();
  });
  ASSERT_TRUE(updated.ok()) << updated.status();
  EXPECT_EQ(updated->record.version, 2);
  auto deleted = store_->DeleteEntity("c", 80);
  ASSERT_TRUE(deleted.ok());

  // Now: deleted from valid time 80, renamed from 50.
  EXPECT_EQ(store_->GetEntity("c", kTimeMax, {}).status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(store_->GetEntity("c", kTimeMax, {}).status().message(), HasSubstr("deleted"));
  EXPECT_EQ(store_->GetEntity("c", 60, {})->entity.label, "renamed");
  EXPECT_EQ(store_->GetEntity("c", 10, {})->entity.label, "a Chair");
  // As of the first record time, the rename and the delete were unknown.
  auto then = store_->GetEntity("c", kTimeMax, {first});
  ASSERT_TRUE(then.ok()) << then.status();
  EXPECT_EQ(then->entity.label, "a Chair");
  // Before the entity was recorded at all, it does not exist.
  EXPECT_EQ(store_->GetEntity("c", kTimeMax, {first - 1}).status().code(),
            absl::StatusCode::kNotFound);
  // The history keeps every version, tombstone included.
  auto history = store_->EntityHistory("c", {});
  ASSERT_TRUE(history.ok());
  ASSERT_EQ(history->size(), 3u);
  EXPECT_TRUE((*history)[2].deleted);
  EXPECT_EQ(store_->EntityHistory("c", {first})->size(), 1u);
}

TEST_F(SqliteStoreTest, UpdateBeforeCreationOrAfterDeleteIsRefused) {
  ASSERT_TRUE(store_->CreateEntity(MakeEntity("u"), 100).ok());
  auto noop = [](Entity&) { return absl::OkStatus(); };
  auto early = store_->UpdateEntity("u", 99, noop);
  EXPECT_EQ(early.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(early.status().message(), HasSubstr("is before entity 'u' was created"));
  ASSERT_TRUE(store_->DeleteEntity("u", 200).ok());
  EXPECT_EQ(store_->UpdateEntity("u", 300, noop).status().code(), absl::StatusCode::kNotFound);
  EXPECT_TRUE(store_->UpdateEntity("u", 150, noop).ok());  // the past is still correctable
  EXPECT_EQ(store_->UpdateEntity("nobody", kTimeMax, noop).status().code(),
            absl::StatusCode::kNotFound);
}

TEST_F(SqliteStoreTest, RefusedUpdateChangesNothing) {
  ASSERT_TRUE(store_->CreateEntity(MakeEntity("r"), 0).ok());
  auto refused = store_->UpdateEntity("r", kTimeMax, [](Entity& e) {
    e.label = "half-written";
    return absl::InvalidArgumentError("no");
  });
  EXPECT_EQ(refused.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(store_->EntityHistory("r", {})->size(), 1u);
  EXPECT_EQ(store_->GetEntity("r", kTimeMax, {})->entity.label, "a Chair");
}

TEST_F(SqliteStoreTest, ListEntitiesFiltersAndPages) {
  for (int i = 0; i < 7; ++i) {
    ASSERT_TRUE(
        store_
            ->CreateEntity(MakeEntity("e" + std::to_string(i), i % 2 ? "Table" : "Chair"), kTimeMax)
            .ok());
  }
  ASSERT_TRUE(store_->DeleteEntity("e2", kTimeMax).ok());
  ontology::EntityQuery q;
  q.concepts = {"Chair"};
  q.limit = 2;
  std::vector<std::string> ids;
  while (true) {
    auto page = store_->ListEntities(q);
    ASSERT_TRUE(page.ok()) << page.status();
    for (const auto& v : page->entities) ids.push_back(v.entity.id);
    if (page->next_after_id.empty()) break;
    q.after_id = page->next_after_id;
  }
  EXPECT_EQ(ids, (std::vector<std::string>{"e0", "e4", "e6"}));
  q = {};
  q.without_shapes = true;
  auto all = store_->ListEntities(q);
  ASSERT_EQ(all->entities.size(), 6u);
  EXPECT_TRUE(std::holds_alternative<std::monostate>(all->entities[0].entity.shape));
}

TEST_F(SqliteStoreTest, DerivedFactsAreWrittenWithTheirSamples) {
  for (const char* id : {"car", "garage", "cam"}) {
    ASSERT_TRUE(store_->CreateEntity(MakeEntity(id), 0).ok());
  }
  ontology::PoseBatch batch{{Sample("car", 10, 1), Sample("car", 20, 2)}};
  batch.derived.changes = {
      {"car", "garage", "EC", 12}, {"car", "garage", "PO", 12}, {"car", "cam", "PO", 18}};
  batch.derived.events = {{"onEnter", "car", "garage", 12}, {"onEnter", "car", "cam", 18}};
  auto first = store_->AppendPoses(batch);
  ASSERT_TRUE(first.ok()) << first.status();
  ontology::PoseBatch later{{Sample("car", 30, 3)}};
  later.derived.events = {{"onLeave", "car", "cam", 25}};
  ASSERT_TRUE(store_->AppendPoses(later).ok());
  // A refused batch writes none of its facts: an unknown entity in a derived fact.
  ontology::PoseBatch bad{{Sample("car", 40, 4)}};
  bad.derived.events = {{"onEnter", "car", "ghost", 35}};
  EXPECT_EQ(store_->AppendPoses(bad).status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(store_->GetPoseNeighbours("car", 50, {})->at_or_before->valid_time, 30);

  ontology::EventQuery q;
  auto all = store_->ListEvents(q);
  ASSERT_TRUE(all.ok()) << all.status();
  ASSERT_EQ(all->events.size(), 3u);
  EXPECT_EQ(all->events[0].type, "onEnter");
  EXPECT_EQ(all->events[0].record_time, *first);  // provenance: the samples' record time
  EXPECT_LT(all->events[0].seq, all->events[1].seq);
  EXPECT_EQ(all->events[2].type, "onLeave");
  // Filters: window, type, entity, as of; and pages.
  q.window = {15, 26};
  EXPECT_EQ(store_->ListEvents(q)->events.size(), 2u);
  q.types = {"onLeave"};
  EXPECT_EQ(store_->ListEvents(q)->events.size(), 1u);
  q = {};
  q.entity_id = "garage";
  EXPECT_EQ(store_->ListEvents(q)->events.size(), 1u);
  q = {};
  q.read.as_of = *first;
  EXPECT_EQ(store_->ListEvents(q)->events.size(), 2u);
  q = {};
  q.limit = 2;
  auto page = store_->ListEvents(q);
  ASSERT_TRUE(page->next.has_value());
  q.after = page->next;
  auto rest = store_->ListEvents(q);
  ASSERT_EQ(rest->events.size(), 1u);
  EXPECT_EQ(rest->events[0].type, "onLeave");
  EXPECT_FALSE(rest->next.has_value());
  q = {};
  q.entity_id = "nobody";
  EXPECT_EQ(store_->ListEvents(q).status().code(), absl::StatusCode::kNotFound);
  // A watcher's catch-up: by sequence number after a given one.
  q = {};
  q.after_seq = all->events[0].seq;
  auto since = store_->ListEvents(q);
  ASSERT_EQ(since->events.size(), 2u);
  EXPECT_EQ(since->events[0].seq, all->events[1].seq);
  EXPECT_EQ(*store_->LatestEventSeq(), all->events[2].seq);

  auto changes = store_->RelationChanges("garage", "car", ontology::kTimeMax, {});
  ASSERT_TRUE(changes.ok()) << changes.status();
  ASSERT_EQ(changes->size(), 2u);
  EXPECT_EQ((*changes)[1].relation, "PO");
  EXPECT_EQ((*changes)[1].subject, "car");
  EXPECT_EQ(store_->RelationChanges("car", "garage", 12, {})->size(), 0u);  // before 12
}

TEST_F(SqliteStoreTest, ACorrectionSupersedesDerivedFactsAndKeepsThem) {
  for (const char* id : {"car", "garage", "cam"}) {
    ASSERT_TRUE(store_->CreateEntity(MakeEntity(id), 0).ok());
  }
  ontology::PoseBatch batch{{Sample("car", 10, 1), Sample("car", 20, 2)}};
  batch.derived.changes = {{"car", "garage", "EC", 12}, {"car", "garage", "PO", 13},
                           {"car", "cam", "PO", 18}};
  batch.derived.events = {{"onEnter", "car", "garage", 13}, {"onEnter", "car", "cam", 18}};
  auto first = store_->AppendPoses(batch);
  ASSERT_TRUE(first.ok());
  // The car was slower: it reached the garage at 15 and never the camera. The pair with the
  // garage is superseded after 10 (given in either order), the pair with the camera too.
  ontology::PoseBatch correction{{Sample("car", 20, 5)}, true};
  correction.derived.superseded = {{"garage", "car", 10}, {"car", "cam", 10}};
  correction.derived.changes = {{"car", "garage", "EC", 15}, {"car", "garage", "PO", 16}};
  correction.derived.events = {{"onEnter", "car", "garage", 16}};
  auto second = store_->AppendPoses(correction);
  ASSERT_TRUE(second.ok()) << second.status();

  ontology::EventQuery q;
  auto now = store_->ListEvents(q);
  ASSERT_EQ(now->events.size(), 1u);
  EXPECT_EQ(now->events[0].valid_time, 16);
  EXPECT_EQ(now->events[0].record_time, *second);
  q.read.as_of = *first;  // as it was before the correction
  auto before = store_->ListEvents(q);
  ASSERT_EQ(before->events.size(), 2u);
  EXPECT_EQ(before->events[0].valid_time, 13);
  // The audit trail: both originals, their supersession records, the new event.
  q = {};
  q.include_superseded = true;
  auto audit = store_->ListEvents(q);
  ASSERT_EQ(audit->events.size(), 5u);
  int records = 0;
  for (const auto& e : audit->events) {
    if (e.supersedes == 0) continue;
    ++records;
    EXPECT_EQ(e.record_time, *second);
    EXPECT_TRUE(e.supersedes == before->events[0].seq || e.supersedes == before->events[1].seq);
  }
  EXPECT_EQ(records, 2);
  // A watcher's catch-up sees the records in sequence order.
  q = {};
  q.after_seq = 0;
  EXPECT_EQ(store_->ListEvents(q)->events.size(), 5u);

  auto changes = store_->RelationChanges("car", "garage", ontology::kTimeMax, {});
  ASSERT_EQ(changes->size(), 2u);
  EXPECT_EQ((*changes)[0].valid_time, 15);
  EXPECT_EQ(store_->RelationChanges("car", "garage", ontology::kTimeMax, {*first})->size(), 2u);
  EXPECT_EQ((*store_->RelationChanges("car", "garage", ontology::kTimeMax, {*first}))[0].valid_time,
            12);
  EXPECT_TRUE(store_->RelationChanges("car", "cam", ontology::kTimeMax, {})->empty());
  EXPECT_EQ(store_->RelationChangesOf("car", ontology::kTimeMax, {})->size(), 2u);

  // Superseding again takes only what still holds: no second record for an old fact.
  ontology::PoseBatch again{{Sample("car", 20, 6)}, true};
  again.derived.superseded = {{"car", "garage", 14}};
  ASSERT_TRUE(store_->AppendPoses(again).ok());
  q = {};
  q.include_superseded = true;
  EXPECT_EQ(store_->ListEvents(q)->events.size(), 6u);
  EXPECT_TRUE(store_->ListEvents({})->events.empty());
  EXPECT_TRUE(store_->RelationChanges("car", "garage", ontology::kTimeMax, {})->empty());
}

TEST_F(SqliteStoreTest, PosesMustBeNewerUnlessCorrection) {
  ASSERT_TRUE(store_->CreateEntity(MakeEntity("robot"), 0).ok());
  ASSERT_TRUE(store_->AppendPoses({{Sample("robot", 10, 1), Sample("robot", 20, 2)}}).ok());
  auto stale = store_->AppendPoses({{Sample("robot", 20, 9)}});
  EXPECT_EQ(stale.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(stale.status().message(), HasSubstr("not newer"));
  // A batch refused halfway leaves none of its samples.
  auto half = store_->AppendPoses({{Sample("robot", 30, 3), Sample("ghost", 31, 3)}});
  EXPECT_EQ(half.status().code(), absl::StatusCode::kNotFound);
  EXPECT_FALSE(store_->GetPoseNeighbours("robot", 30, {})->at_or_before->valid_time == 30);

  auto before = store_->AppendPoses({{Sample("robot", 25, 2.5)}});
  ASSERT_TRUE(before.ok());
  auto correction = store_->AppendPoses({{Sample("robot", 10, 100)}, /*correction=*/true});
  ASSERT_TRUE(correction.ok()) << correction.status();
  auto now = store_->GetPoseNeighbours("robot", 15, {});
  EXPECT_EQ(now->at_or_before->pose.position.x, 100);
  EXPECT_EQ(now->after->valid_time, 20);
  // As of before the correction, the original sample.
  auto then = store_->GetPoseNeighbours("robot", 15, {*before});
  EXPECT_EQ(then->at_or_before->pose.position.x, 1);
  auto list = store_->ListPoses({"robot", ontology::kTimeMin, kTimeMax, {}, 1000});
  ASSERT_EQ(list->samples.size(), 3u);
  EXPECT_EQ(list->samples[0].pose.position.x, 100);
  auto paged = store_->ListPoses({"robot", ontology::kTimeMin, kTimeMax, {}, 2});
  ASSERT_EQ(paged->samples.size(), 2u);
  EXPECT_EQ(paged->next_begin, 25);
}

TEST_F(SqliteStoreTest, PosesOfDeletedEntityAreRefused) {
  ASSERT_TRUE(store_->CreateEntity(MakeEntity("gone"), 0).ok());
  ASSERT_TRUE(store_->DeleteEntity("gone", 100).ok());
  EXPECT_TRUE(store_->AppendPoses({{Sample("gone", 50, 1)}}).ok());
  auto late = store_->AppendPoses({{Sample("gone", 150, 1)}});
  EXPECT_EQ(late.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(late.status().message(), HasSubstr("deleted"));
}

TEST_F(SqliteStoreTest, ConcurrentWritersAreAllCommitted) {
  constexpr int kThreads = 8, kBatches = 50;
  for (int t = 0; t < kThreads; ++t) {
    ASSERT_TRUE(store_->CreateEntity(MakeEntity("w" + std::to_string(t)), 0).ok());
  }
  std::vector<std::thread> threads;
  std::atomic<int> failures = 0;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int b = 0; b < kBatches; ++b) {
        if (!store_->AppendPoses({{Sample("w" + std::to_string(t), b + 1, b)}}).ok()) ++failures;
      }
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_EQ(failures, 0);
  Reopen();
  for (int t = 0; t < kThreads; ++t) {
    auto list =
        store_->ListPoses({"w" + std::to_string(t), ontology::kTimeMin, kTimeMax, {}, 1000});
    EXPECT_EQ(list->samples.size(), static_cast<size_t>(kBatches));
  }
}

TEST_F(SqliteStoreTest, EntitiesBelongToBuildingsThatExist) {
  Entity house = MakeEntity("house", "Building");
  ASSERT_TRUE(store_->CreateEntity(house, 100).ok());
  Entity kitchen = MakeEntity("kitchen", "Room");
  kitchen.building_id = "house";
  ASSERT_TRUE(store_->CreateEntity(kitchen, 200).ok());
  ASSERT_TRUE(store_->CreateEntity(MakeEntity("yard", "Room"), 200).ok());  // the default one
  Reopen();
  EXPECT_EQ(store_->GetEntity("kitchen", kTimeMax, {})->entity.building_id, "house");
  EXPECT_EQ(store_->GetEntity("yard", kTimeMax, {})->entity.building_id, "");
  // A listing of the building: its entities and itself.
  ontology::EntityQuery q;
  q.building = "house";
  std::vector<std::string> ids;
  auto page = store_->ListEntities(q);
  ASSERT_TRUE(page.ok()) << page.status();
  for (const auto& v : page->entities) ids.push_back(v.entity.id);
  EXPECT_THAT(ids, ::testing::ElementsAre("house", "kitchen"));
  // Updates keep the building.
  ASSERT_TRUE(store_->UpdateEntity("kitchen", 300, [](Entity& e) {
                      e.label = "the kitchen";
                      return absl::OkStatus();
                    }).ok());
  EXPECT_EQ(store_->GetEntity("kitchen", kTimeMax, {})->entity.building_id, "house");

  // An unknown building, one that does not exist yet, and oneself are refused, writing nothing.
  Entity bad = MakeEntity("bath", "Room");
  bad.building_id = "castle";
  EXPECT_EQ(store_->CreateEntity(bad, 200).status().code(), absl::StatusCode::kNotFound);
  bad.building_id = "house";
  auto early = store_->CreateEntity(bad, 50);
  EXPECT_EQ(early.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(early.status().message(), HasSubstr("does not exist at"));
  Entity selfish = MakeEntity("shed", "Building");
  selfish.building_id = "shed";
  EXPECT_EQ(store_->CreateEntity(selfish, 200).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(store_->GetEntity("bath", kTimeMax, {}).status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(store_->GetEntity("shed", kTimeMax, {}).status().code(), absl::StatusCode::kNotFound);

  // A building is deleted after what it holds.
  auto refused = store_->DeleteEntity("house", 400);
  EXPECT_EQ(refused.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(refused.status().message(), HasSubstr("'kitchen'"));
  ASSERT_TRUE(store_->DeleteEntity("kitchen", 400).ok());
  EXPECT_TRUE(store_->DeleteEntity("house", 400).ok());
}

TEST_F(SqliteStoreTest, ABatchMayHoldABuildingAfterItsContents) {
  Entity hall = MakeEntity("hall", "Room");
  hall.building_id = "museum";
  auto done = Create({hall, MakeEntity("museum", "Building")}, 100,
                                                 {});
  ASSERT_TRUE(done.ok()) << done.status();
  Entity lost = MakeEntity("attic", "Room");
  lost.building_id = "nowhere";
  auto refused = Create({MakeEntity("cellar", "Room"), lost}, 100, {});
  EXPECT_EQ(refused.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(refused.status().message(), HasSubstr("entities[1]"));
  EXPECT_EQ(store_->GetEntity("cellar", kTimeMax, {}).status().code(),
            absl::StatusCode::kNotFound);  // all or nothing
}

TEST_F(SqliteStoreTest, ReadsBeyondTheReaderPoolWaitTheirTurn) {
  ASSERT_TRUE(store_->CreateEntity(MakeEntity("chair"), 0).ok());
  store_.reset();
  auto store = SqliteStore::Open(path_, {.max_readers = 2});
  ASSERT_TRUE(store.ok()) << store.status();
  store_ = *std::move(store);
  // Eight threads reading at once, beside a writer: every read answers (none is refused for
  // want of a connection), and the writes all commit.
  std::vector<std::thread> threads;
  std::atomic<int> failures = 0;
  for (int t = 0; t < 8; ++t) {
    threads.emplace_back([&] {
      for (int i = 0; i < 50; ++i) {
        auto v = store_->GetEntity("chair", kTimeMax, {});
        if (!v.ok()) ++failures;
      }
    });
  }
  for (int b = 0; b < 50; ++b) {
    if (!store_->AppendPoses({{Sample("chair", b + 1, b)}}).ok()) ++failures;
  }
  for (auto& th : threads) th.join();
  EXPECT_EQ(failures, 0);
}

TEST_F(SqliteStoreTest, AReaderPoolOfNoneIsRefused) {
  store_.reset();
  auto store = SqliteStore::Open(path_, {.max_readers = 0});
  EXPECT_EQ(store.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(store.status().message(), HasSubstr("max_readers"));
}

TEST_F(SqliteStoreTest, AttachmentsAndJointValues) {
  ASSERT_TRUE(store_->CreateEntity(MakeEntity("wall"), 0).ok());
  ASSERT_TRUE(store_->CreateEntity(MakeEntity("door"), 0).ok());
  RelationAssertion a;
  a.id = "hinge";
  a.subject_id = "door";
  a.relation = "free_rotation_around_axis";
  a.object_id = "wall";
  a.valid = {0, std::nullopt};
  ontology::Pose offset;
  offset.position = {1, 2, 3};
  a.attachment = ontology::Attachment{offset, ontology::Vec3{0, 0, 1}};
  ontology::DerivedFacts derived;
  derived.events = {{"onEnter", "door", "wall", 5}};
  ASSERT_TRUE(store_->AssertRelation(a, derived).ok());
  ontology::RelationQuery q;
  auto listed = store_->ListRelations(q);
  ASSERT_EQ(listed->assertions.size(), 1u);
  EXPECT_EQ(listed->assertions[0].attachment, a.attachment);
  EXPECT_EQ(store_->ListEvents({})->events.size(), 1u);  // written with the assertion

  ontology::JointBatch batch{{{"door", 10, 0.5}, {"door", 20, 1.0}}};
  ASSERT_TRUE(store_->AppendJointValues(batch).ok());
  auto old = store_->AppendJointValues({{{"door", 20, 2.0}}});
  EXPECT_EQ(old.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_NE(old.status().message().find("not newer"), std::string::npos);
  EXPECT_EQ(store_->AppendJointValues({{{"ghost", 30, 2.0}}}).status().code(),
            absl::StatusCode::kNotFound);
  ontology::JointQuery jq;
  jq.entity_id = "door";
  auto all = store_->ListJointValues(jq);
  ASSERT_EQ(all->values.size(), 2u);
  EXPECT_EQ(all->values[1].value, 1.0);
  // A window with its neighbours, and pages.
  jq.begin = 12;
  jq.end = 15;
  jq.with_neighbours = true;
  auto around = store_->ListJointValues(jq);
  ASSERT_EQ(around->values.size(), 2u);
  EXPECT_EQ(around->values[0].valid_time, 10);
  EXPECT_EQ(around->values[1].valid_time, 20);
  jq = {};
  jq.entity_id = "door";
  jq.limit = 1;
  auto page = store_->ListJointValues(jq);
  ASSERT_EQ(page->values.size(), 1u);
  EXPECT_EQ(page->next_begin, 20);
}

TEST_F(SqliteStoreTest, EntitiesAndRelationsAreCreatedTogetherOrNotAtAll) {
  ASSERT_TRUE(store_->CreateEntity(MakeEntity("room", "Room"), 0).ok());
  RelationAssertion in_room;
  in_room.id = "chair-in-room";
  in_room.subject_id = "chair";
  in_room.relation = "NTPP";
  in_room.object_id = "room";
  in_room.valid = {10, std::nullopt};
  RelationAssertion bad = in_room;
  bad.id = "table-in-nowhere";
  bad.subject_id = "table";
  bad.object_id = "nowhere";
  auto refused = Create({MakeEntity("chair"), MakeEntity("table")},
                                                    10, {in_room, bad});
  EXPECT_EQ(refused.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(refused.status().message(), ::testing::HasSubstr("relations[1]: object"));
  EXPECT_EQ(store_->GetEntity("chair", kTimeMax, {}).status().code(),
            absl::StatusCode::kNotFound);
  // A used id: the second entity is refused, the first is not written either.
  refused = Create({MakeEntity("chair"), MakeEntity("room")}, 10, {});
  EXPECT_EQ(refused.status().code(), absl::StatusCode::kAlreadyExists);
  EXPECT_THAT(refused.status().message(), ::testing::HasSubstr("entities[1]"));
  EXPECT_FALSE(store_->GetEntity("chair", kTimeMax, {}).ok());

  auto done = Create({MakeEntity("chair"), MakeEntity("table")}, 10,
                                                 {in_room});
  ASSERT_TRUE(done.ok()) << done.status();
  ASSERT_EQ(done->entities.size(), 2u);
  ASSERT_EQ(done->relations.size(), 1u);
  EXPECT_EQ(done->entities[1].entity.id, "table");
  EXPECT_EQ(done->relations[0].record.record_time, done->entities[0].record.record_time);
  ontology::RelationQuery q;
  q.entity_id = "room";
  EXPECT_EQ(store_->ListRelations(q)->assertions.size(), 1u);
}

TEST_F(SqliteStoreTest, AChangeSetUpdatesDeletesAndEndsRelationsInOneTransaction) {
  using Kind = ontology::EntityChange::Kind;
  ASSERT_TRUE(Create({MakeEntity("room", "Room"), MakeEntity("chair"), MakeEntity("lamp")}, 10,
                     {})
                  .ok());
  RelationAssertion lamp_in_room;
  lamp_in_room.id = "lamp-in-room";
  lamp_in_room.subject_id = "lamp";
  lamp_in_room.relation = "NTPP";
  lamp_in_room.object_id = "room";
  lamp_in_room.valid = {10, std::nullopt};
  auto asserted = store_->AssertRelation(lamp_in_room, {});
  ASSERT_TRUE(asserted.ok()) << asserted.status();
  const TimeNs before = asserted->record.record_time;

  // At 50: the chair relabelled, the lamp gone and its relation ended then, a table new.
  ontology::ChangeSet set;
  set.valid_from = 50;
  Entity chair = MakeEntity("chair");
  chair.label = "an armchair";
  set.entities.push_back({Kind::kUpdate, chair, 1});
  set.entities.push_back({Kind::kDelete, MakeEntity("lamp"), 1});
  set.entities.push_back({Kind::kCreate, MakeEntity("table")});
  set.retractions = {"lamp-in-room"};
  RelationAssertion ended = lamp_in_room;
  ended.id = "lamp-in-room-2";
  ended.valid.end = 50;
  set.relations = {ended};

  // A version expected that is not the newest: ABORTED, nothing written.
  ontology::ChangeSet stale = set;
  stale.entities[0].expected_version = 2;
  auto refused = store_->ApplyChanges(stale);
  EXPECT_EQ(refused.status().code(), absl::StatusCode::kAborted);
  EXPECT_THAT(refused.status().message(), HasSubstr("entities[0]: entity 'chair' is at version 1"));
  // A relation asserted past the lamp's deletion: refused, nothing written.
  ontology::ChangeSet late = set;
  late.relations[0].valid = {60, std::nullopt};
  refused = store_->ApplyChanges(late);
  EXPECT_EQ(refused.status().code(), absl::StatusCode::kFailedPrecondition) << refused.status();
  EXPECT_THAT(refused.status().message(), HasSubstr("relations[0]: subject 'lamp' was deleted"));
  // Moving to another building is not a revision's update.
  ontology::ChangeSet moved = set;
  moved.entities[0].entity.building_id = "elsewhere";
  refused = store_->ApplyChanges(moved);
  EXPECT_EQ(refused.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(refused.status().message(), HasSubstr("does not move entities between buildings"));
  // A retraction of an unknown assertion names its place.
  ontology::ChangeSet unknown = set;
  unknown.retractions.push_back("no-such");
  refused = store_->ApplyChanges(unknown);
  EXPECT_EQ(refused.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(refused.status().message(), HasSubstr("retractions[1]: "));
  EXPECT_EQ(store_->GetEntity("chair", kTimeMax, {})->record.version, 1);
  EXPECT_FALSE(store_->GetEntity("table", kTimeMax, {}).ok());

  auto done = store_->ApplyChanges(set);
  ASSERT_TRUE(done.ok()) << done.status();
  ASSERT_EQ(done->entities.size(), 3u);
  EXPECT_EQ(done->entities[0].record.version, 2);
  EXPECT_TRUE(done->entities[1].deleted);
  EXPECT_EQ(done->entities[2].entity.id, "table");
  EXPECT_EQ(store_->GetEntity("chair", 60, {})->entity.label, "an armchair");
  EXPECT_EQ(store_->GetEntity("chair", 40, {})->entity.label, "a Chair");  // the design before
  EXPECT_EQ(store_->GetEntity("lamp", 60, {}).status().code(), absl::StatusCode::kNotFound);
  EXPECT_TRUE(store_->GetEntity("lamp", 40, {}).ok());
  ontology::RelationQuery q;
  q.entity_id = "room";
  auto now = store_->ListRelations(q);
  ASSERT_EQ(now->assertions.size(), 1u);
  EXPECT_EQ(now->assertions[0].valid.end, 50);
  q.read.as_of = before;  // as recorded before the change set: the open one
  auto then = store_->ListRelations(q);
  ASSERT_EQ(then->assertions.size(), 1u);
  EXPECT_EQ(then->assertions[0].id, "lamp-in-room");
  EXPECT_FALSE(then->assertions[0].valid.end.has_value());
}

TEST_F(SqliteStoreTest, RelationsAssertRetractAndAsOf) {
  ASSERT_TRUE(store_->CreateEntity(MakeEntity("room", "Room"), 0).ok());
  ASSERT_TRUE(store_->CreateEntity(MakeEntity("chair"), 0).ok());
  RelationAssertion a;
  a.id = "r1";
  a.subject_id = "chair";
  a.relation = "NTPP";
  a.object_id = "room";
  a.valid = {10, 20};
  auto stored = store_->AssertRelation(a, {});
  ASSERT_TRUE(stored.ok()) << stored.status();
  EXPECT_EQ(store_->AssertRelation(a, {}).status().code(), absl::StatusCode::kAlreadyExists);
  a.id = "r2";
  a.object_id = "nowhere";
  EXPECT_EQ(store_->AssertRelation(a, {}).status().code(), absl::StatusCode::kNotFound);

  ontology::RelationQuery q;
  q.entity_id = "room";
  q.relations = {"TPP", "NTPP"};
  EXPECT_EQ(store_->ListRelations(q)->assertions.size(), 1u);
  q.window = {20, 30};  // half-open: [10, 20) does not meet [20, 30)
  EXPECT_EQ(store_->ListRelations(q)->assertions.size(), 0u);
  q.window = {};
  auto retracted = store_->RetractRelation("r1");
  ASSERT_TRUE(retracted.ok());
  EXPECT_EQ(store_->RetractRelation("r1").status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_EQ(store_->ListRelations(q)->assertions.size(), 0u);
  q.include_retracted = true;
  auto all = store_->ListRelations(q);
  ASSERT_EQ(all->assertions.size(), 1u);
  EXPECT_EQ(all->assertions[0].retracted_at, *retracted);
  q.include_retracted = false;
  q.read.as_of = *retracted - 1;
  EXPECT_EQ(store_->ListRelations(q)->assertions.size(), 1u);
}

TEST_F(SqliteStoreTest, OntologyChangesAreVersioned) {
  auto c1 = store_->AppendOntologyChange("concept Kiosk is_a=Furniture");
  auto c2 = store_->AppendOntologyChange("concept Bollard is_a=PhysicalObject");
  ASSERT_TRUE(c1.ok() && c2.ok());
  EXPECT_EQ(c1->version, 1);
  EXPECT_EQ(c2->version, 2);
  EXPECT_LT(c1->record_time, c2->record_time);
  Reopen();
  EXPECT_EQ(store_->ListOntologyChanges({})->size(), 2u);
  EXPECT_EQ(store_->ListOntologyChanges({c1->record_time})->size(), 1u);
}

TEST_F(SqliteStoreTest, RecordTimesKeepIncreasingAcrossReopen) {
  auto a = store_->CreateEntity(MakeEntity("t1"), kTimeMax);
  Reopen();
  auto b = store_->CreateEntity(MakeEntity("t2"), kTimeMax);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_LT(a->record.record_time, b->record.record_time);
}

// The page token key: 32 bytes, the same after a reopen, another for another store; a store
// of schema version 6 gets one when it is migrated.
TEST_F(SqliteStoreTest, KeepsItsPageTokenKey) {
  auto key = store_->PageTokenKey();
  ASSERT_TRUE(key.ok()) << key.status();
  EXPECT_EQ(key->size(), 32u);
  Reopen();
  EXPECT_EQ(*store_->PageTokenKey(), *key);
  auto other = SqliteStore::Open((dir_ / "other.db").string());
  ASSERT_TRUE(other.ok()) << other.status();
  EXPECT_NE(*(*other)->PageTokenKey(), *key);

  store_.reset();
  std::filesystem::remove_all(dir_);
  std::filesystem::create_directories(dir_);
  {
    auto c = Connection::Open(path_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
    ASSERT_TRUE(c.ok());
    ASSERT_TRUE(Migrate(**c, 6).ok());
  }
  Reopen();
  auto migrated = store_->PageTokenKey();
  ASSERT_TRUE(migrated.ok()) << migrated.status();
  EXPECT_EQ(migrated->size(), 32u);
}

// Schema 11 keeps the building each event happened in; the events of a store migrated from 10
// take the building of their entities.
TEST_F(SqliteStoreTest, EventsKeepTheirBuildingAndMigrateToIt) {
  Entity house = MakeEntity("house", "Building");
  ASSERT_TRUE(store_->CreateEntity(house, 0).ok());
  for (const char* id : {"robot", "bay"}) {
    Entity e = MakeEntity(id);
    e.building_id = "house";
    ASSERT_TRUE(store_->CreateEntity(e, 0).ok());
  }
  ASSERT_TRUE(store_->CreateEntity(MakeEntity("cart"), 0).ok());  // the default building's
  ASSERT_TRUE(store_->CreateEntity(MakeEntity("dock"), 0).ok());
  ontology::PoseBatch batch{{Sample("robot", 10, 1), Sample("cart", 10, 1)}};
  ontology::Event entered;
  entered.type = "onEnter";
  entered.subject = "robot";
  entered.object = "bay";
  entered.valid_time = 5;
  entered.scope = "house";
  ontology::Event inside = entered;
  inside.object = "house";
  inside.valid_time = 6;
  ontology::Event docked = entered;
  docked.subject = "cart";
  docked.object = "dock";
  docked.scope = "";
  batch.derived.events = {entered, inside, docked};
  ASSERT_TRUE(store_->AppendPoses(batch).ok());
  auto scopes = [&](std::optional<std::string> building) {
    ontology::EventQuery q;
    q.building = std::move(building);
    std::vector<std::string> out;
    for (const ontology::Event& e : store_->ListEvents(q)->events) {
      out.push_back(e.subject + ">" + e.object + "@" + e.scope);
    }
    return out;
  };
  const std::vector<std::string> all = {"robot>bay@house", "cart>dock@", "robot>house@house"};
  EXPECT_THAT(scopes(std::nullopt), ::testing::ElementsAreArray(all));
  EXPECT_THAT(scopes("house"), ::testing::ElementsAre("robot>bay@house", "robot>house@house"));
  EXPECT_THAT(scopes(""), ::testing::ElementsAre("cart>dock@"));

  // The same file at schema 10 (no column), migrated on open.
  store_.reset();
  {
    auto c = Connection::Open(path_, SQLITE_OPEN_READWRITE);
    ASSERT_TRUE(c.ok());
    ASSERT_TRUE((*c)->Exec("ALTER TABLE events DROP COLUMN building").ok());
    ASSERT_TRUE((*c)->Exec("PRAGMA user_version = 10").ok());
  }
  Reopen();
  EXPECT_THAT(scopes(std::nullopt), ::testing::ElementsAreArray(all));
}

// A database written by the first schema version is migrated on open, its data intact.
TEST_F(SqliteStoreTest, MigratesFromSchemaVersionOne) {
  store_.reset();
  std::filesystem::remove_all(dir_);
  std::filesystem::create_directories(dir_);
  {
    auto c = Connection::Open(path_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
    ASSERT_TRUE(c.ok());
    ASSERT_TRUE(Migrate(**c, 1).ok());
    EXPECT_EQ(*(*c)->UserVersion(), 1);
    ASSERT_TRUE((*c)->Exec("INSERT INTO entities(key, id, record_time) VALUES (1, 'old', 5)").ok());
  }
  Reopen();
  auto c = Connection::Open(path_, SQLITE_OPEN_READONLY);
  EXPECT_EQ(*(*c)->UserVersion(), kSchemaVersion);
  auto stmt = (*c)->Prepare(
      "SELECT COUNT(*) FROM sqlite_master WHERE name = 'relation_assertions_by_object'");
  ASSERT_TRUE((*stmt)->Step().ok());
  EXPECT_EQ((*stmt)->Int(0), 1);
  auto id = (*c)->Prepare("SELECT id FROM entities WHERE key = 1");
  ASSERT_TRUE(*(*id)->Step());
  EXPECT_EQ((*id)->Text(0), "old");
}

TEST_F(SqliteStoreTest, RefusesNewerSchema) {
  store_.reset();
  {
    auto c = Connection::Open(path_, SQLITE_OPEN_READWRITE);
    ASSERT_TRUE((*c)->Exec("PRAGMA user_version = 99").ok());
  }
  auto store = SqliteStore::Open(path_);
  ASSERT_FALSE(store.ok());
  EXPECT_EQ(store.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(store.status().message(), HasSubstr("newer"));
}

}  // namespace
}  // namespace qstrr::storage
