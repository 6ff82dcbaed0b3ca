// The knowledge base over a store whose disk fails (storage::FaultEnv): a pose batch whose
// write fails is not acknowledged, and the monitor, which had moved on with it, is reloaded
// from the store, so that what it derives next is what it would have derived had the batch
// never come: no event is lost, none is doubled.
#include <unistd.h>

#include <filesystem>
#include <tuple>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "ontology/ontology_format.h"
#include "reasoner/knowledge_base.h"
#include "storage/fault_env.h"
#include "storage/sqlite_store.h"

namespace qstrr {
namespace {

using storage::Fault;
using storage::FileOp;

constexpr ontology::TimeNs kSecond = 1'000'000'000;
constexpr ontology::TimeNs kT0 = 1'800'000'000 * kSecond;

class KnowledgeBaseFaultTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("qstrr_kb_fault_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    Open(&env_);
  }
  void TearDown() override {
    kb_.reset();
    store_.reset();
    std::filesystem::remove_all(dir_);
  }
  void Open(storage::Env* env) {
    kb_.reset();
    store_.reset();
    auto store = storage::SqliteStore::Open((dir_ / "kb.db").string(), {.env = env});
    ASSERT_TRUE(store.ok()) << store.status();
    store_ = *std::move(store);
    auto defs = ontology::ReadOntologyFile(QSTRR_DEFAULT_ONTOLOGY);
    ASSERT_TRUE(defs.ok()) << defs.status();
    auto kb = reasoner::KnowledgeBase::Open(*std::move(defs), store_.get());
    ASSERT_TRUE(kb.ok()) << kb.status();
    kb_ = *std::move(kb);
  }
  // A 20 x 10 m garage and a 4 x 2 m car driving in along y = 5 at 5 m/s: its front reaches
  // the door (x = 0) at 1.6 s, and it is wholly in at 2.4 s.
  void GarageAndCar() {
    for (auto [id, concept_name, lo, hi] :
         {std::tuple{"garage", "Garage", ontology::Vec3{0, 0, 0}, ontology::Vec3{20, 10, 3}},
          std::tuple{"car", "Car", ontology::Vec3{-2, -1, 0}, ontology::Vec3{2, 1, 1.5}}}) {
      ontology::Entity e;
      e.id = id;
      e.concept_name = concept_name;
      e.shape = ontology::BoxShape{lo, hi};
      ASSERT_TRUE(kb_->CreateEntity(e, kT0 - 100 * kSecond).ok());
    }
  }
  absl::Status Drive(int seconds) {
    ontology::PoseSample s;
    s.entity_id = "car";
    s.valid_time = kT0 + seconds * kSecond;
    s.frame_id = "map";
    s.pose.position = {-10.0 + 5 * seconds, 5, 0.1};
    ontology::PoseBatch batch;
    batch.samples.push_back(s);
    return kb_->AppendPoses(batch).status();
  }
  std::vector<std::string> Events() {
    ontology::EventQuery q;
    q.window = {ontology::kTimeMin, ontology::kTimeMax};
    auto page = kb_->ListEvents(q);
    EXPECT_TRUE(page.ok()) << page.status();
    std::vector<std::string> types;
    if (page.ok()) {
      for (const ontology::Event& e : page->events) types.push_back(e.type);
    }
    return types;
  }

  std::filesystem::path dir_;
  storage::FaultEnv env_{storage::Env::Default()};
  std::unique_ptr<storage::SqliteStore> store_;
  std::unique_ptr<reasoner::KnowledgeBase> kb_;
};

const std::vector<Fault>& Faults() {
  static const std::vector<Fault> faults = {
      Fault::On(FileOp::kWrite, EIO),
      Fault::On(FileOp::kWrite, ENOSPC).Short(Fault::kHalf),
      Fault::On(FileOp::kSync, EIO),
  };
  return faults;
}

TEST_F(KnowledgeBaseFaultTest, ARetriedBatchDerivesItsEventsOnce) {
  for (const Fault& fault : Faults()) {
    SCOPED_TRACE(static_cast<int>(fault.op));
    TearDown();  // a new database for each fault
    SetUp();
    GarageAndCar();
    ASSERT_TRUE(Drive(0).ok());
    env_.Inject(fault);
    absl::Status failed = Drive(2);
    env_.Clear();
    EXPECT_THAT(failed.code(), ::testing::AnyOf(absl::StatusCode::kUnavailable,
                                                absl::StatusCode::kResourceExhausted))
        << failed;
    EXPECT_THAT(Events(), ::testing::IsEmpty());
    ASSERT_TRUE(Drive(2).ok());  // the same batch again: not "older than the last sample"
    ASSERT_TRUE(Drive(4).ok());
    EXPECT_THAT(Events(), ::testing::ElementsAre("onEnter", "onStartInside"));
    Open(storage::Env::Default());
    EXPECT_THAT(Events(), ::testing::ElementsAre("onEnter", "onStartInside"));
    ASSERT_TRUE(Drive(6).ok());  // the reloaded monitor goes on from the stored samples
    Open(&env_);
  }
}

TEST_F(KnowledgeBaseFaultTest, AfterALostBatchTheNextDerivesFromWhatWasStored) {
  GarageAndCar();
  ASSERT_TRUE(Drive(0).ok());
  env_.Inject(Fault::On(FileOp::kWrite, ENOSPC));
  EXPECT_EQ(Drive(2).code(), absl::StatusCode::kResourceExhausted);
  env_.Clear();
  // From 0 s straight to 4 s: the car passes the door on the way.
  ASSERT_TRUE(Drive(4).ok());
  EXPECT_THAT(Events(), ::testing::ElementsAre("onEnter", "onStartInside"));
}

}  // namespace
}  // namespace qstrr
