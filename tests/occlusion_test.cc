// Occlusion in the monitor (reasoner/occlusion.h) on a real SQLite file with the default
// ontology: a camera at rest is followed with its visible volume, so a person walking behind a
// pillar leaves its view and comes back at the hand-computed instants; a wall built later is taken
// in; a restart computes the same views; without occlusion the camera sees through.
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "Eigen/Geometry"
#include "gtest/gtest.h"
#include "ontology/ontology_format.h"
#include "reasoner/knowledge_base.h"
#include "storage/sqlite_store.h"
#include "tests/kb_test_util.h"

namespace qstrr {
namespace {

constexpr ontology::TimeNs kSecond = 1'000'000'000;
constexpr ontology::TimeNs kT0 = 1'800'000'000 * kSecond;

class OcclusionTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = testing_util::FreshTestDir("qstrr_occlusion_test_"); }
  void TearDown() override {
    kb_.reset();
    store_.reset();
    std::filesystem::remove_all(dir_);
  }
  void Open(bool occlusion = true) {
    reasoner::KnowledgeBaseOptions options;
    options.occlusion = occlusion;
    testing_util::OpenTestKb(dir_, options, &store_, &kb_);
  }
  void Create(const std::string& id, const std::string& concept_name, ontology::Shape shape,
              ontology::TimeNs from = kT0 - 10 * kSecond) {
    testing_util::CreateTestEntity(kb_.get(), id, concept_name, std::move(shape), from);
  }
  // A camera 1 m up at the origin looking along +x: 90 x 60 degrees, 0.1 to 10 m; a pillar
  // from x = 2 to 2.5, y = -0.5 to 0.5, up to 3 m; a person's head (a 0.2 m cube at 1 m) on the
  // line x = 5.
  void Scene() {
    ontology::FrustumShape f;
    f.horizontal_fov = M_PI / 2;
    f.vertical_fov = M_PI / 3;
    f.near = 0.1;
    f.far = 10;
    f.apex.position = {0, 0, 1};
    Create("view", "CameraRangeSpace", f);
    Create("pillar", "Pillar", ontology::BoxShape{{2, -0.5, 0}, {2.5, 0.5, 3}});
    Create("head", "Person", ontology::BoxShape{{-0.1, -0.1, 0.9}, {0.1, 0.1, 1.1}});
  }
  // The head from y = from to y = to along x = 5, 1 m/s, sampled every 0.5 s from t0.
  void Walk(double from, double to, ontology::TimeNs t0) {
    ontology::PoseBatch batch;
    const int steps = static_cast<int>(std::round(std::abs(to - from) * 2));
    for (int i = 0; i <= steps; ++i) {
      const double y = from + (to - from) * i / steps;
      batch.samples.push_back({"head", t0 + i * kSecond / 2, "map", {{5, y, 0}, {1, 0, 0, 0}}});
    }
    auto r = kb_->AppendPoses(std::move(batch));
    ASSERT_TRUE(r.ok()) << r.status();
  }
  // The head's events with the view, as (type, seconds after kT0).
  std::vector<std::pair<std::string, double>> Events() {
    ontology::EventQuery q;
    q.entity_id = "head";
    q.limit = 1000;
    auto page = kb_->ListEvents(q);
    EXPECT_TRUE(page.ok()) << page.status();
    std::vector<std::pair<std::string, double>> out;
    if (!page.ok()) return out;
    for (const ontology::Event& e : page->events) {
      if (e.object == "view" || e.subject == "view") {
        out.push_back({e.type, static_cast<double>(e.valid_time - kT0) / kSecond});
      }
    }
    return out;
  }
  static double At(const std::vector<std::pair<std::string, double>>& events,
                   const std::string& type, int nth = 0) {
    for (const auto& [t, s] : events) {
      if (t == type && nth-- == 0) return s;
    }
    return NAN;
  }

  std::filesystem::path dir_;
  std::unique_ptr<storage::SqliteStore> store_;
  std::unique_ptr<reasoner::KnowledgeBase> kb_;
};

// The pillar's shadow behind it is the wedge |y| < x / 4 (through its near corners (2, +-0.5)).
// The head (x from 4.9 to 5.1) is wholly in it while |y| + 0.1 <= 4.9 / 4: from y = -1.125 to
// 1.125, so walking from y = -3 at 1 m/s it leaves the view at 1.875 s and comes back at 4.125 s.
TEST_F(OcclusionTest, APersonBehindAPillarLeavesTheViewAndComesBack) {
  Open();
  Scene();
  Walk(-3, 3, kT0);
  const auto events = Events();
  EXPECT_NEAR(At(events, "onLeave"), 1.875, 1e-3) << ::testing::PrintToString(events);
  EXPECT_NEAR(At(events, "onEnter"), 4.125, 1e-3) << ::testing::PrintToString(events);
}

TEST_F(OcclusionTest, WithoutOcclusionTheCameraSeesThroughThePillar) {
  Open(/*occlusion=*/false);
  Scene();
  Walk(-3, 3, kT0);
  const auto events = Events();
  EXPECT_TRUE(std::isnan(At(events, "onLeave"))) << ::testing::PrintToString(events);
}

// A restart computes the same views: the walk back, after reopening, leaves and comes back at
// the same places (y = 1.125 and -1.125: 1.875 s and 4.125 s after it begins).
TEST_F(OcclusionTest, ARestartComputesTheSameViews) {
  Open();
  Scene();
  Walk(-3, 3, kT0);
  Open();
  Walk(3, -3, kT0 + 10 * kSecond);
  const auto events = Events();
  EXPECT_NEAR(At(events, "onLeave", 1), 10 + 1.875, 1e-3) << ::testing::PrintToString(events);
  EXPECT_NEAR(At(events, "onEnter", 1), 10 + 4.125, 1e-3) << ::testing::PrintToString(events);
}

// A wall built between the camera and the line (x = 3 to 3.2, the whole width) hides the head
// from then on: on its next walk it is never seen.
TEST_F(OcclusionTest, AWallBuiltLaterIsTakenIn) {
  Open();
  Scene();
  Walk(-3, 3, kT0);
  Create("wall", "Wall", ontology::BoxShape{{3, -6, 0}, {3.2, 6, 3}}, kT0 + 8 * kSecond);
  Walk(3, -3, kT0 + 10 * kSecond);
  const auto events = Events();
  // Hidden when the wall came: it left the view then (at its next followed instant), and did
  // not come back.
  int enters_after = 0;
  for (const auto& [type, s] : events) enters_after += type == "onEnter" && s > 6;
  EXPECT_EQ(enters_after, 0) << ::testing::PrintToString(events);
}

// Glass: an entity may say it is not opaque whatever its concept says, and a cabinet-like box
// may say it is. A glass pillar hides nothing; made opaque by its attributes, it does again.
TEST_F(OcclusionTest, AnEntityOverridesItsConceptsOpacity) {
  Open();
  Scene();
  ontology::Entity glass;
  {
    auto v = kb_->GetEntity("pillar", ontology::kTimeMax, {});
    ASSERT_TRUE(v.ok()) << v.status();
    glass = v->entity;
  }
  glass.attributes.opaque = false;
  reasoner::EntityFields attributes;
  attributes.attributes = true;
  ASSERT_TRUE(kb_->UpdateEntity(glass, attributes, kT0 - 5 * kSecond).ok());
  Walk(-3, 3, kT0);
  EXPECT_TRUE(std::isnan(At(Events(), "onLeave"))) << ::testing::PrintToString(Events());
  // A table (not opaque by its concept) made opaque stands where the pillar stood.
  Create("screen", "Table", ontology::BoxShape{{2, -0.5, 0}, {2.5, 0.5, 3}}, kT0 + 7 * kSecond);
  ontology::Entity screen;
  {
    auto v = kb_->GetEntity("screen", ontology::kTimeMax, {});
    ASSERT_TRUE(v.ok()) << v.status();
    screen = v->entity;
  }
  screen.attributes.opaque = true;
  ASSERT_TRUE(kb_->UpdateEntity(screen, attributes, kT0 + 8 * kSecond).ok());
  Walk(3, -3, kT0 + 10 * kSecond);
  EXPECT_NEAR(At(Events(), "onLeave"), 10 + 1.875, 1e-3) << ::testing::PrintToString(Events());
}

}  // namespace
}  // namespace qstrr
