// Floor coverage (reasoner/cctv/floor_coverage.h) on a real SQLite file with the default
// ontology: a hand-computed pillar shadow and DORI levels, and the garage of examples/garage
// (with a corner wall and a beam added) against a fine raster computed independently here, from
// the cameras' parameters and ray tests against the occluders.
#include "reasoner/cctv/floor_coverage.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "Eigen/Geometry"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "ontology/ontology_format.h"
#include "storage/sqlite_store.h"
#include "tests/kb_test_util.h"

namespace qstrr {
namespace {

using reasoner::cctv::ComputeFloorCoverage;
using reasoner::cctv::DoriLevel;
using reasoner::cctv::FloorCoverage;
using reasoner::cctv::FloorCoverageQuery;
using ::testing::HasSubstr;

constexpr ontology::TimeNs kT0 = 1'000'000'000;
constexpr double kDeg = M_PI / 180;

struct Camera {
  std::string id;
  Eigen::Vector3d center;
  double yaw, pitch, hfov, vfov, near, far;  // degrees, metres
  uint32_t hpx = 0, vpx = 0;

  Eigen::Quaterniond Orientation() const {
    return Eigen::Quaterniond(Eigen::AngleAxisd(yaw * kDeg, Eigen::Vector3d::UnitZ()) *
                              Eigen::AngleAxisd(pitch * kDeg, Eigen::Vector3d::UnitY()));
  }
  // Whether p is in the frustum, from its definition: depth along the axis in [near, far] and
  // within both half-angles.
  bool InView(const Eigen::Vector3d& p, double far_cut) const {
    const Eigen::Vector3d l = Orientation().conjugate() * (p - center);
    return l.x() >= near && l.x() <= far_cut &&
           std::abs(l.y()) <= l.x() * std::tan(hfov * kDeg / 2) &&
           std::abs(l.z()) <= l.x() * std::tan(vfov * kDeg / 2);
  }
};

// An axis-aligned box: the occluders of the raster.
struct Box {
  Eigen::Vector3d min, max;
  // Whether the segment a-b passes through the box's interior (slab test).
  bool Blocks(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
    double t0 = 0, t1 = 1;
    for (int k = 0; k < 3; ++k) {
      const double d = b[k] - a[k];
      if (d == 0) {
        if (a[k] <= min[k] || a[k] >= max[k]) return false;
        continue;
      }
      double u = (min[k] - a[k]) / d, v = (max[k] - a[k]) / d;
      if (u > v) std::swap(u, v);
      t0 = std::max(t0, u);
      t1 = std::min(t1, v);
      if (t0 >= t1) return false;
    }
    return true;
  }
  bool Holds(const Eigen::Vector3d& p) const {
    return (p.array() > min.array()).all() && (p.array() < max.array()).all();
  }
};

class FloorCoverageTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing_util::FreshTestDir("qstrr_floor_test_");
    testing_util::OpenTestKb(dir_, {}, &store_, &kb_);
  }
  void TearDown() override {
    kb_.reset();
    store_.reset();
    std::filesystem::remove_all(dir_);
  }

  void Create(const std::string& id, const std::string& concept_name, ontology::Shape shape) {
    testing_util::CreateTestEntity(kb_.get(), id, concept_name, std::move(shape), kT0);
  }
  void AddBox(const std::string& id, const std::string& concept_name, Box b) {
    Create(
        id, concept_name,
        ontology::BoxShape{{b.min.x(), b.min.y(), b.min.z()}, {b.max.x(), b.max.y(), b.max.z()}});
    if (concept_name != "Room" && concept_name != "Garage") boxes_.push_back(b);
  }
  void AddCamera(const Camera& c) {
    const Eigen::Quaterniond q = c.Orientation();
    ontology::FrustumShape f;
    f.apex = {{c.center.x(), c.center.y(), c.center.z()}, {q.w(), q.x(), q.y(), q.z()}};
    f.horizontal_fov = c.hfov * kDeg;
    f.vertical_fov = c.vfov * kDeg;
    f.near = c.near;
    f.far = c.far;
    f.horizontal_pixels = c.hpx;
    f.vertical_pixels = c.vpx;
    Create(c.id, "CameraRangeSpace", f);
    cameras_.push_back(c);
  }
  absl::StatusOr<FloorCoverage> Cover(FloorCoverageQuery q) {
    q.valid_time = kT0 + 1;
    return ComputeFloorCoverage(kb_.get(), q);
  }

  std::filesystem::path dir_;
  std::unique_ptr<storage::SqliteStore> store_;
  std::unique_ptr<reasoner::KnowledgeBase> kb_;
  std::vector<Box> boxes_;
  std::vector<Camera> cameras_;
};

// A camera 3 m up looking straight down with 120 degree fields of view sees, at 1 m, a square
// of side 2 * 2 tan 60 (48 m^2). A pillar 1 x 1 m beside the camera's foot, up to the ceiling,
// hides from the plane the wedge behind it between the rays through its near corners, which
// widen by 1 m per metre from the camera's foot: from x = 11 to the square's edge at
// 10 + 2 tan 60, the integral of (x - 10) dx = (12 - 1) / 2 = 5.5 m^2, its own section included.
TEST_F(FloorCoverageTest, APillarsShadowOnTheFloorIsTheHandComputedWedge) {
  AddBox("room", "Room", {{0, 0, 0}, {20, 20, 3}});
  AddBox("pillar", "Pillar", {{11, 9.5, 0}, {12, 10.5, 3}});
  AddCamera({"cam", {10, 10, 3}, 0, 90, 120, 120, 0.1, 10, 1280, 1280});
  FloorCoverageQuery q;
  q.region = "room";
  auto cov = Cover(q);
  ASSERT_TRUE(cov.ok()) << cov.status();
  EXPECT_DOUBLE_EQ(cov->z, 1.0);
  EXPECT_NEAR(cov->floor_area, 400 - 1, 1e-9);  // the pillar's section is no floor
  ASSERT_EQ(cov->cameras.size(), 1u);
  EXPECT_NEAR(cov->cameras[0].area, 48 - 5.5, 1e-9);
  EXPECT_NEAR(cov->seen_area, 48 - 5.5, 1e-9);
  EXPECT_NEAR(cov->blind_area, 399 - 42.5, 1e-9);
  EXPECT_NEAR(geometry::Area(cov->blind), 399 - 42.5, 1e-9);
  EXPECT_NEAR(cov->redundant_area, 0, 1e-12);
  ASSERT_EQ(cov->rooms.size(), 1u);
  EXPECT_EQ(cov->rooms[0].id, "room");
  EXPECT_NEAR(cov->rooms[0].seen_area, 42.5, 1e-9);
  ASSERT_EQ(cov->obstacles.size(), 1u);
  EXPECT_NEAR(geometry::Area(cov->obstacles[0].section), 1, 1e-12);

  // Without occlusion the whole square, less the pillar's own section.
  q.occlusion = false;
  auto plain = Cover(q);
  ASSERT_TRUE(plain.ok()) << plain.status();
  EXPECT_NEAR(plain->seen_area, 48 - 1, 1e-9);

  // DORI: 1280 px over 120 degrees give 1280 / (2 * 125 * tan 60) = 2.96 m of recognition
  // depth, past the 2 m down to the plane, but only 1.48 m of identification.
  q.occlusion = true;
  q.level = DoriLevel::kRecognition;
  auto recognised = Cover(q);
  ASSERT_TRUE(recognised.ok()) << recognised.status();
  EXPECT_NEAR(recognised->seen_area, 42.5, 1e-9);
  q.level = DoriLevel::kIdentification;
  auto identified = Cover(q);
  ASSERT_TRUE(identified.ok()) << identified.status();
  EXPECT_NEAR(identified->seen_area, 0, 1e-12);
  EXPECT_NEAR(identified->blind_area, 399, 1e-9);

  // A second camera beside the first: what both see is redundant, and a part of its own.
  AddCamera({"cam-2", {13, 10, 3}, 0, 90, 120, 120, 0.1, 10, 1280, 1280});
  q.level.reset();
  auto two = Cover(q);
  ASSERT_TRUE(two.ok()) << two.status();
  EXPECT_GT(two->redundant_area, 0);
  EXPECT_NEAR(geometry::Area(two->redundant), two->redundant_area, 1e-9);
  double parts = 0;
  for (const auto& p : two->parts) {
    parts += p.area;
    EXPECT_NEAR(geometry::Area(p.region), p.area, 1e-9);
  }
  EXPECT_NEAR(parts, two->seen_area, 1e-9);
  EXPECT_NEAR(geometry::Area(two->seen), two->seen_area, 1e-9);
}

TEST_F(FloorCoverageTest, BadQueriesSayWhatIsWrong) {
  AddBox("room", "Room", {{0, 0, 0}, {20, 20, 3}});
  AddBox("pillar", "Pillar", {{11, 9.5, 0}, {12, 10.5, 3}});
  FloorCoverageQuery q;
  q.region = "nowhere";
  EXPECT_EQ(Cover(q).status().code(), absl::StatusCode::kNotFound);
  q.region = "room";
  q.height = 3.5;
  EXPECT_THAT(Cover(q).status().message(), HasSubstr("height: 3.5 m is not within 'room'"));
  q.height = -1;
  EXPECT_THAT(Cover(q).status().message(), HasSubstr("height: -1 m"));
  q.height = 1;
  q.range_spaces = {"pillar"};
  EXPECT_THAT(Cover(q).status().message(),
              HasSubstr("range_space_ids[0]: 'pillar' is not a camera's frustum"));
  AddCamera({"cam", {10, 10, 3}, 0, 90, 120, 120, 0.1, 10});  // no sensor resolution
  q.range_spaces = {"cam"};
  q.level = DoriLevel::kDetection;
  EXPECT_THAT(Cover(q).status().message(), HasSubstr("range_space_ids[0]: 'cam'"));
}

// The garage of examples/garage/garage.scenario with a corner wall (an L-shaped prism: the
// path for solids that are not convex) and a beam under the ceiling (an occluder between heights),
// against a raster of the floor at 1 m in 2 cm cells (within 0.5 %): a cell's centre is seen when
// it is in a camera's frustum (or DORI zone) and the segment to the camera's centre crosses no
// occluder.
TEST_F(FloorCoverageTest, TheGarageAgreesWithAnIndependentRaster) {
  ontology::ExtrudedPolygonShape garage;
  garage.polygons.push_back({{{0, 0, 40, 0, 40, 30, 32, 30, 32, 24, 0, 24}}, {}});
  garage.z_max = 3;
  Create("garage", "Garage", garage);
  const double pillars[][2] = {{10, 7}, {10, 17}, {20, 7}, {20, 17}, {30, 7}, {30, 17}};
  for (int i = 0; i < 6; ++i) {
    AddBox(absl::StrCat("pillar-", i + 1), "Pillar",
           {{pillars[i][0] - 0.3, pillars[i][1] - 0.3, 0},
            {pillars[i][0] + 0.3, pillars[i][1] + 0.3, 3}});
  }
  AddBox("beam", "Beam", {{5, 8, 2.3}, {6, 16, 2.8}});
  ontology::ExtrudedPolygonShape corner;
  corner.polygons.push_back({{{14, 2, 16, 2, 16, 2.2, 14.2, 2.2, 14.2, 4, 14, 4}}, {}});
  corner.z_max = 3;
  Create("corner", "Wall", corner);
  const std::vector<Box> corner_boxes{{{14, 2, 0}, {16, 2.2, 3}}, {{14, 2, 0}, {14.2, 4, 3}}};
  AddCamera({"cam-1", {1, 12, 2.8}, 0, 40, 70, 45, 0.3, 7, 1280, 720});
  AddCamera({"cam-2", {14, 9, 2.8}, 23, 40, 70, 45, 0.3, 7, 1280, 720});
  AddCamera({"cam-3", {24, 14.5, 2.8}, -23, 40, 70, 45, 0.3, 7, 1280, 720});
  AddCamera({"cam-4", {34, 10, 2.8}, 149, 40, 70, 45, 0.3, 7, 1280, 720});
  AddCamera({"cam-5", {37, 22, 2.8}, -115, 40, 70, 45, 0.3, 7, 1280, 720});
  AddCamera({"cam-6", {15, 1, 2.8}, 100, 40, 70, 45, 0.3, 7, 1280, 720});  // behind the corner

  auto in_garage = [](double x, double y) {
    return x > 0 && x < 40 && y > 0 && (y < 24 || (x > 32 && y < 30));
  };
  for (std::optional<DoriLevel> level :
       {std::optional<DoriLevel>(), std::optional(DoriLevel::kIdentification)}) {
    FloorCoverageQuery q;
    q.region = "garage";
    q.level = level;
    auto cov = Cover(q);
    ASSERT_TRUE(cov.ok()) << cov.status();
    ASSERT_EQ(cov->cameras.size(), 6u);

    const double cell = 0.02;
    const double depth = level ? 1280 / (2 * 250 * std::tan(35 * kDeg)) : 7;
    double floor = 0, seen = 0, redundant = 0;
    std::vector<double> per_camera(cameras_.size(), 0), unoccluded(cameras_.size(), 0);
    // Cell centres off the lines through the cameras' centres and the occluders' corners (the
    // shadows' edges), where a ray that only grazes an occluder would count half a row of cells.
    const double offset = cell / 2 + 0.00313;
    for (double x = offset; x < 40; x += cell) {
      for (double y = offset; y < 30; y += cell) {
        if (!in_garage(x, y)) continue;
        const Eigen::Vector3d p(x, y, 1);
        bool solid = false;
        for (const Box& b : boxes_) solid = solid || b.Holds(p);
        for (const Box& b : corner_boxes) solid = solid || b.Holds(p);
        if (solid) continue;
        floor += cell * cell;
        int seeing = 0;
        for (std::size_t c = 0; c < cameras_.size(); ++c) {
          const Camera& cam = cameras_[c];
          if (!cam.InView(p, std::min(cam.far, depth))) continue;
          unoccluded[c] += cell * cell;
          bool blocked = false;
          for (const Box& b : boxes_) blocked = blocked || b.Blocks(cam.center, p);
          for (const Box& b : corner_boxes) blocked = blocked || b.Blocks(cam.center, p);
          if (blocked) continue;
          ++seeing;
          per_camera[c] += cell * cell;
        }
        if (seeing > 0) seen += cell * cell;
        if (seeing > 1) redundant += cell * cell;
      }
    }
    SCOPED_TRACE(level ? "identification" : "whole frusta");
    EXPECT_NEAR(cov->floor_area, floor, 0.005 * floor);
    EXPECT_NEAR(cov->seen_area, seen, 0.005 * seen);
    EXPECT_NEAR(cov->blind_area, floor - seen, 0.005 * (floor - seen));
    EXPECT_NEAR(cov->redundant_area, redundant, 0.005 * redundant + 0.01);
    // Per camera also within 0.01 m^2: cam-6 sees only a sliver of 1.4 m^2 past the corner wall,
    // too thin for 2 cm cells to measure to 0.5 %.
    for (std::size_t c = 0; c < cameras_.size(); ++c) {
      EXPECT_NEAR(cov->cameras[c].area, per_camera[c], 0.005 * per_camera[c] + 0.01)
          << cameras_[c].id;
    }
    // The pillars' and the corner wall's shadows take a real part of the views.
    auto plain = Cover([&] {
      FloorCoverageQuery p = q;
      p.occlusion = false;
      return p;
    }());
    ASSERT_TRUE(plain.ok()) << plain.status();
    EXPECT_GT(plain->seen_area, cov->seen_area + 1);
    for (std::size_t c = 0; c < cameras_.size(); ++c) {
      EXPECT_NEAR(plain->cameras[c].area, unoccluded[c], 0.005 * unoccluded[c] + 0.01)
          << cameras_[c].id;
    }
  }
}

}  // namespace
}  // namespace qstrr
