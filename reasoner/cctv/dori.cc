#include "reasoner/cctv/dori.h"

#include <algorithm>
#include <cmath>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"

namespace qstrr::reasoner::cctv {

double PixelsPerMetre(DoriLevel level) {
  switch (level) {
    case DoriLevel::kDetection:
      return 25;
    case DoriLevel::kObservation:
      return 62;
    case DoriLevel::kRecognition:
      return 125;
    case DoriLevel::kIdentification:
      return 250;
  }
  return 0;
}

absl::string_view DoriName(DoriLevel level) {
  switch (level) {
    case DoriLevel::kDetection:
      return "detection";
    case DoriLevel::kObservation:
      return "observation";
    case DoriLevel::kRecognition:
      return "recognition";
    case DoriLevel::kIdentification:
      return "identification";
  }
  return "";
}

std::optional<DoriLevel> DoriFromName(absl::string_view name) {
  for (DoriLevel l : {DoriLevel::kDetection, DoriLevel::kObservation, DoriLevel::kRecognition,
                      DoriLevel::kIdentification}) {
    if (name == DoriName(l)) return l;
  }
  return std::nullopt;
}

double DoriDepth(const ontology::FrustumShape& camera, DoriLevel level) {
  return camera.horizontal_pixels /
         (2 * PixelsPerMetre(level) * std::tan(camera.horizontal_fov / 2));
}

absl::StatusOr<std::optional<ontology::FrustumShape>> DoriZone(
    const ontology::FrustumShape& camera, DoriLevel level) {
  if (camera.horizontal_pixels == 0) {
    return absl::InvalidArgumentError(absl::StrCat(
        "the frustum has no sensor resolution (horizontal_pixels): its ", DoriName(level),
        " zone is not known"));
  }
  const double depth = DoriDepth(camera, level);
  if (depth <= camera.near) return std::nullopt;
  ontology::FrustumShape zone = camera;
  zone.far = std::min(camera.far, depth);
  return zone;
}

}  // namespace qstrr::reasoner::cctv
