#include "reasoner/cctv/dori.h"

#include <cmath>

#include "gtest/gtest.h"

namespace qstrr::reasoner::cctv {
namespace {

// A 1000 px wide sensor behind a 60 degree lens: the density at depth d is
// 1000 / (2 d tan 30), so each level holds up to 866.03 / L metres.
TEST(Dori, DepthsAndZones) {
  ontology::FrustumShape camera;
  camera.horizontal_fov = M_PI / 3;
  camera.vertical_fov = M_PI / 4;
  camera.near = 0.5;
  camera.far = 20;
  camera.horizontal_pixels = 1000;
  camera.vertical_pixels = 600;
  const double k = 1000 / (2 * std::tan(M_PI / 6));
  EXPECT_NEAR(DoriDepth(camera, DoriLevel::kDetection), k / 25, 1e-9);
  EXPECT_NEAR(DoriDepth(camera, DoriLevel::kIdentification), k / 250, 1e-9);
  // Detection reaches past the far plane: the whole frustum.
  EXPECT_EQ((*DoriZone(camera, DoriLevel::kDetection))->far, 20);
  EXPECT_NEAR((*DoriZone(camera, DoriLevel::kRecognition))->far, k / 125, 1e-9);
  EXPECT_EQ((*DoriZone(camera, DoriLevel::kRecognition))->near, 0.5);
  // A near plane beyond the identification depth: identified nowhere.
  camera.near = 4;
  EXPECT_FALSE(DoriZone(camera, DoriLevel::kIdentification)->has_value());
  camera.horizontal_pixels = camera.vertical_pixels = 0;
  EXPECT_EQ(DoriZone(camera, DoriLevel::kDetection).status().code(),
            absl::StatusCode::kInvalidArgument);
  for (auto l : {DoriLevel::kDetection, DoriLevel::kObservation, DoriLevel::kRecognition,
                 DoriLevel::kIdentification}) {
    EXPECT_EQ(DoriFromName(DoriName(l)), l);
  }
  EXPECT_FALSE(DoriFromName("identify").has_value());
}

}  // namespace
}  // namespace qstrr::reasoner::cctv
