// DORI zones (IEC/EN 62676-4): where a camera gives a target at least the pixel density a task
// needs, detection 25 px/m, observation 62, recognition 125, identification 250. For a pinhole
// camera with W pixels across a horizontal field of view hfov, the density at depth d along its
// axis is W / (2 d tan(hfov / 2)): a level L holds up to d = W / (2 L tan(hfov / 2)), so a
// level's zone is the camera's frustum cut there (lens distortion ignored).
#ifndef QSTRR_REASONER_CCTV_DORI_H_
#define QSTRR_REASONER_CCTV_DORI_H_

#include <optional>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "ontology/instance.h"

namespace qstrr::reasoner::cctv {

enum class DoriLevel { kDetection, kObservation, kRecognition, kIdentification };

// 25, 62, 125, 250.
double PixelsPerMetre(DoriLevel level);
// "detection", "observation", "recognition", "identification".
absl::string_view DoriName(DoriLevel level);
std::optional<DoriLevel> DoriFromName(absl::string_view name);

// The depth along the camera's axis up to which `camera` (with its sensor's resolution) gives
// at least `level`'s pixel density. \pre camera.horizontal_pixels > 0.
double DoriDepth(const ontology::FrustumShape& camera, DoriLevel level);

// `camera`'s zone at `level`: the frustum cut at the DORI depth when that is before its far
// plane; nullopt when the depth is at or before its near plane (the level is reached nowhere).
// INVALID_ARGUMENT for a frustum without its sensor's resolution.
absl::StatusOr<std::optional<ontology::FrustumShape>> DoriZone(
    const ontology::FrustumShape& camera, DoriLevel level);

}  // namespace qstrr::reasoner::cctv

#endif  // QSTRR_REASONER_CCTV_DORI_H_
