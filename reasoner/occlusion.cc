// Occlusion in the monitor (occlusion.h).
#include "reasoner/occlusion.h"

#include <algorithm>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "geometry/visibility.h"

namespace qstrr::reasoner {

void OcclusionModel::SetCamera(const std::string& id, const std::string& building,
                               geometry::Solid frustum, const Eigen::Vector3d& center) {
  occluders_.erase(id);
  cameras_.insert_or_assign(id, Camera{building, std::move(frustum), center});
}

void OcclusionModel::Affected(const Occluder& o, std::vector<std::string>* affected) const {
  for (const auto& [id, camera] : cameras_) {
    if (camera.building == o.building && camera.frustum.bounds().Intersects(o.solid.bounds()) &&
        std::find(affected->begin(), affected->end(), id) == affected->end()) {
      affected->push_back(id);
    }
  }
}

void OcclusionModel::SetOccluder(const std::string& id, const std::string& building,
                                 geometry::Solid placed, std::vector<std::string>* affected) {
  cameras_.erase(id);
  if (auto it = occluders_.find(id); it != occluders_.end()) Affected(it->second, affected);
  Occluder o{building, std::move(placed)};
  Affected(o, affected);
  occluders_.insert_or_assign(id, std::move(o));
}

void OcclusionModel::Remove(const std::string& id, std::vector<std::string>* affected) {
  cameras_.erase(id);
  if (auto it = occluders_.find(id); it != occluders_.end()) {
    Affected(it->second, affected);
    occluders_.erase(it);
  }
}

absl::StatusOr<std::optional<geometry::Solid>> OcclusionModel::View(const std::string& id) const {
  auto it = cameras_.find(id);
  if (it == cameras_.end()) {
    return absl::NotFoundError(absl::StrCat("'", id, "' is not a camera at rest"));
  }
  const Camera& c = it->second;
  std::vector<const geometry::Solid*> near;
  for (const auto& [oid, o] : occluders_) {
    if (o.building == c.building && o.solid.bounds().Intersects(c.frustum.bounds())) {
      near.push_back(&o.solid);
    }
  }
  if (near.empty()) return std::optional<geometry::Solid>(c.frustum);
  return geometry::VisibleVolume(c.frustum, c.center, near);
}

}  // namespace qstrr::reasoner
