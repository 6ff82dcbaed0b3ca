// The monitor's checkpoints on a real SQLite file: a knowledge base that is closed and reopened
// (from its newest checkpoint and the samples after it) between batches derives the same facts
// as one that ran through, with robots moving among rooms, corrections within the correction
// window and beyond it (the history replayed), and checkpoints every few samples.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <tuple>

#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "ontology/ontology_format.h"
#include "reasoner/knowledge_base.h"
#include "reasoner/monitor_checkpoint.h"
#include "storage/sqlite_store.h"

namespace qstrr {
namespace {

constexpr ontology::TimeNs kT0 = 1'800'000'000'000'000'000;
constexpr ontology::TimeNs kSecond = 1'000'000'000;
constexpr int kRobots = 4;

struct Fact {
  std::string type, subject, object;
  ontology::TimeNs time;
};

// One knowledge base on its own file, reopened on request.
class Kb {
 public:
  Kb(const std::filesystem::path& path, reasoner::KnowledgeBaseOptions options)
      : path_(path), options_(options) {
    Reopen();
  }
  void Reopen() {
    kb_.reset();
    store_.reset();
    auto store = storage::SqliteStore::Open(path_.string());
    ASSERT_TRUE(store.ok()) << store.status();
    store_ = *std::move(store);
    auto defs = ontology::ReadOntologyFile(QSTRR_DEFAULT_ONTOLOGY);
    ASSERT_TRUE(defs.ok()) << defs.status();
    auto kb = reasoner::KnowledgeBase::Open(*std::move(defs), store_.get(), options_);
    ASSERT_TRUE(kb.ok()) << kb.status();
    kb_ = *std::move(kb);
  }
  reasoner::KnowledgeBase& operator*() { return *kb_; }
  reasoner::KnowledgeBase* operator->() { return kb_.get(); }
  ontology::Store& store() { return *store_; }

  std::vector<Fact> Events() {
    std::vector<Fact> out;
    ontology::EventQuery q;
    q.limit = 1000;
    while (true) {
      auto page = kb_->ListEvents(q);
      EXPECT_TRUE(page.ok()) << page.status();
      if (!page.ok()) return out;
      for (const auto& e : page->events) out.push_back({e.type, e.subject, e.object, e.valid_time});
      if (!page->next) return out;
      q.after = page->next;
    }
  }

 private:
  std::filesystem::path path_;
  reasoner::KnowledgeBaseOptions options_;
  std::unique_ptr<storage::SqliteStore> store_;
  std::unique_ptr<reasoner::KnowledgeBase> kb_;
};

ontology::Entity Box(const std::string& id, const std::string& concept_name, double x0, double y0,
                     double x1, double y1, double z1) {
  ontology::Entity e;
  e.id = id;
  e.concept_name = concept_name;
  e.shape = ontology::BoxShape{{x0, y0, 0}, {x1, y1, z1}};
  return e;
}

// What both knowledge bases are sent, in order: pose batches (some of them corrections).
struct Step {
  ontology::PoseBatch batch;
};

// Robots wandering a 3 x 3 grid of 10 m rooms (touching walls) at up to 2 m/s, sampled at
// 5 Hz, batches of 1 - 3 s of all of them; now and then a correction of one robot's samples
// `back` seconds ago.
std::vector<Step> Scenario(unsigned seed, int seconds, double far_back_every) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<double> x(kRobots), y(kRobots), vx(kRobots), vy(kRobots);
  for (int r = 0; r < kRobots; ++r) {
    x[r] = 1 + 28 * unit(rng);
    y[r] = 1 + 28 * unit(rng);
  }
  // Every robot's samples so far, to correct from.
  std::vector<std::vector<ontology::PoseSample>> history(kRobots);
  std::vector<Step> steps;
  int tick = 0;
  const int end = seconds * 5;
  while (tick < end) {
    Step step;
    const int ticks = 5 + static_cast<int>(unit(rng) * 10);
    for (int k = 0; k < ticks && tick < end; ++k, ++tick) {
      for (int r = 0; r < kRobots; ++r) {
        if (tick % 10 == 0) {
          vx[r] = (unit(rng) - 0.5) * 4;
          vy[r] = (unit(rng) - 0.5) * 4;
        }
        x[r] = std::clamp(x[r] + vx[r] * 0.2, -5.0, 35.0);
        y[r] = std::clamp(y[r] + vy[r] * 0.2, -5.0, 35.0);
        ontology::PoseSample s;
        s.entity_id = absl::StrCat("robot-", r);
        s.valid_time = kT0 + tick * kSecond / 5;
        s.frame_id = "map";
        s.pose.position = {x[r], y[r], 0.1};
        step.batch.samples.push_back(s);
        history[r].push_back(s);
      }
    }
    steps.push_back(std::move(step));
    if (unit(rng) < 0.3) {
      // A correction: a stretch of one robot's past, moved sideways.
      const int r = static_cast<int>(unit(rng) * kRobots);
      const bool far = unit(rng) < far_back_every;
      const int back = far ? static_cast<int>(history[r].size() * unit(rng) * 0.5)
                           : static_cast<int>(1 + unit(rng) * 15);
      const int from = std::max<int>(0, static_cast<int>(history[r].size()) - back - 5);
      const int to = std::max<int>(from, static_cast<int>(history[r].size()) - back);
      Step fix;
      fix.batch.correction = true;
      for (int i = from; i < to; ++i) {
        ontology::PoseSample s = history[r][i];
        s.pose.position.y += 3;
        history[r][i] = s;
        fix.batch.samples.push_back(s);
      }
      if (!fix.batch.samples.empty()) steps.push_back(std::move(fix));
    }
  }
  return steps;
}

struct Config {
  unsigned seed;
  int64_t checkpoint_every;
  int correction_window_s;
  std::size_t reopen_every;  // steps
};

class MonitorCheckpointTest : public ::testing::TestWithParam<Config> {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("qstrr_checkpoint_test_" + std::to_string(::getpid()) + "_" +
            std::to_string(GetParam().seed));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  static void Populate(Kb& kb) {
    for (int i = 0; i < 9; ++i) {
      const double x = (i % 3) * 10.0, y = (i / 3) * 10.0;
      ASSERT_TRUE(kb->CreateEntity(Box(absl::StrCat("room-", i), "Room", x, y, x + 10, y + 10, 3),
                                   kT0 - 3600 * kSecond)
                      .ok());
    }
    for (int r = 0; r < kRobots; ++r) {
      ASSERT_TRUE(kb->CreateEntity(Box(absl::StrCat("robot-", r), "Robot", -0.4, -0.4, 0.4, 0.4,
                                       0.8),
                                   kT0 - 3600 * kSecond)
                      .ok());
    }
  }

  std::filesystem::path dir_;
};

TEST_P(MonitorCheckpointTest, ReopeningDerivesWhatRunningThroughDerives) {
  const Config config = GetParam();
  const std::vector<Step> steps = Scenario(config.seed, 120, /*far_back_every=*/0.2);
  // Short correction windows and frequent checkpoints: trimming, restoring and replaying the
  // history for far corrections all happen many times. The one that runs through keeps its
  // whole history in memory.
  reasoner::KnowledgeBaseOptions options;
  options.checkpoint_every = config.checkpoint_every;
  options.correction_window = absl::Seconds(config.correction_window_s);
  reasoner::KnowledgeBaseOptions everything;
  everything.checkpoint_every = 1'000'000'000;
  everything.correction_window = absl::Hours(24);
  Kb through(dir_ / "through.db", everything);
  Kb reopened(dir_ / "reopened.db", options);
  Populate(through);
  Populate(reopened);
  for (std::size_t i = 0; i < steps.size(); ++i) {
    auto a = through->AppendPoses(steps[i].batch);
    auto b = reopened->AppendPoses(steps[i].batch);
    ASSERT_EQ(a.ok(), b.ok()) << "step " << i << ": " << a.status() << " / " << b.status();
    if (i % config.reopen_every == config.reopen_every - 1) reopened.Reopen();
  }
  // By pair, then time: events of different pairs at about the same instant may come in either
  // order.
  auto by_pair = [](std::vector<Fact> facts) {
    std::stable_sort(facts.begin(), facts.end(), [](const Fact& x, const Fact& y) {
      return std::tie(x.subject, x.object) < std::tie(y.subject, y.object);
    });
    return facts;
  };
  const std::vector<Fact> want = by_pair(through.Events());
  const std::vector<Fact> got = by_pair(reopened.Events());
  ASSERT_GT(want.size(), 20u);
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < want.size() && !HasFailure(); ++i) {
    EXPECT_EQ(std::tie(got[i].type, got[i].subject, got[i].object),
              std::tie(want[i].type, want[i].subject, want[i].object))
        << "event " << i;
    EXPECT_LE(std::abs(got[i].time - want[i].time), 1'000'000)  // 1 ms
        << "event " << i << " " << want[i].type << " " << want[i].subject << " "
        << want[i].object;
  }
  // And as the monitor holds it now: each robot's relation to each room.
  for (int r = 0; r < kRobots; ++r) {
    for (int room = 0; room < 9; ++room) {
      const std::string a = absl::StrCat("robot-", r), b = absl::StrCat("room-", room);
      auto x = through->GetRelationAt(a, b, kT0 + 119 * kSecond, {});
      auto y = reopened->GetRelationAt(a, b, kT0 + 119 * kSecond, {});
      ASSERT_TRUE(x.ok() && y.ok());
      EXPECT_EQ(x->relation, y->relation) << a << " " << b;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Configs, MonitorCheckpointTest,
    ::testing::Values(Config{1, 200, 5, 3},  // checkpoints every 40 batches, reopened often
                      Config{2, 50, 2, 1},   // a checkpoint nearly every batch, reopened each
                      Config{3, 1'000'000'000, 5, 3},  // checkpoints only after corrections
                      Config{4, 200, 600, 2}));        // nothing trimmed

TEST(MonitorCheckpointCodecTest, RoundTripsAndRefusesDamage) {
  reasoner::MonitorCheckpoint c;
  c.horizon = -5;
  c.entities.push_back({"robot-1", true, kT0, false, 0, kT0 - 7});
  c.entities.push_back({"door", false, 0, true, kT0 + 3, kT0});
  c.pairs.push_back({"a", "b", kT0, geometry::Rcc8::kTPP,
                     {{kT0 - 10, geometry::Rcc8::kDC}, {kT0, geometry::Rcc8::kTPP}}});
  const std::string bytes = reasoner::EncodeCheckpoint(c);
  auto back = reasoner::DecodeCheckpoint(bytes);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->horizon, -5);
  ASSERT_EQ(back->entities.size(), 2u);
  EXPECT_EQ(back->entities[1].id, "door");
  EXPECT_TRUE(back->entities[1].has_joint_values);
  EXPECT_EQ(back->entities[1].newest_joint_value, kT0 + 3);
  EXPECT_EQ(back->entities[0].followed_to, kT0 - 7);
  ASSERT_EQ(back->pairs.size(), 1u);
  EXPECT_EQ(back->pairs[0].current, geometry::Rcc8::kTPP);
  EXPECT_EQ(back->pairs[0].log, c.pairs[0].log);
  // Cut anywhere, or another version: refused, never read wrong.
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    EXPECT_FALSE(reasoner::DecodeCheckpoint(bytes.substr(0, n)).ok()) << n;
  }
  std::string other = bytes;
  other[3] = '\x02';
  EXPECT_THAT(reasoner::DecodeCheckpoint(other).status().message(),
              ::testing::HasSubstr("not a monitor checkpoint of this version"));
}

}  // namespace
}  // namespace qstrr
