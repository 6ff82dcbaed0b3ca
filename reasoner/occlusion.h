// Occlusion in the monitor (issue 15): a camera's range space is what it can see. For cameras
// at rest among opaque entities at rest, the model keeps each camera's frustum and optical centre
// and each occluder's placed solid by building, and gives the camera's visible volume
// (geometry::VisibleVolume) as the solid the monitor relates things to; it says which cameras a
// change of an occluder concerns (those of its building whose frusta its box meets, before or
// after the change), so that only they are computed again.
//
// What moves is not in the model: a camera on a robot keeps its whole frustum, and an occluder
// with a motion (a door on its hinge, a shelf with samples) hides nothing from the monitor's
// cameras (the coverage evaluations place them where they are: reasoner/cctv/).
//
// Thread safety: not thread-safe (the knowledge base holds its monitor lock around it).
#ifndef QSTRR_REASONER_OCCLUSION_H_
#define QSTRR_REASONER_OCCLUSION_H_

#include <optional>
#include <string>
#include <vector>

#include "Eigen/Core"
#include "absl/container/flat_hash_map.h"
#include "absl/status/statusor.h"
#include "geometry/solid.h"

namespace qstrr::reasoner {

class OcclusionModel {
 public:
  // Adds or replaces a camera at rest: its frustum and optical centre, in its building's frame.
  void SetCamera(const std::string& id, const std::string& building, geometry::Solid frustum,
                 const Eigen::Vector3d& center);
  // Adds or replaces an opaque entity at rest (its solid where it is); appends to *affected the
  // cameras whose views it may change.
  void SetOccluder(const std::string& id, const std::string& building, geometry::Solid placed,
                   std::vector<std::string>* affected);
  // Removes a camera or an occluder (deleted, shapeless, or moving now); appends the cameras an
  // occluder's going may change. Unknown ids change nothing.
  void Remove(const std::string& id, std::vector<std::string>* affected);

  bool IsCamera(const std::string& id) const { return cameras_.contains(id); }
  bool Contains(const std::string& id) const {
    return cameras_.contains(id) || occluders_.contains(id);
  }
  // A camera's frustum as it was given; nullptr for an id that is not a camera of the model.
  const geometry::Solid* Frustum(const std::string& id) const {
    auto it = cameras_.find(id);
    return it == cameras_.end() ? nullptr : &it->second.frustum;
  }
  const Eigen::Vector3d* Center(const std::string& id) const {
    auto it = cameras_.find(id);
    return it == cameras_.end() ? nullptr : &it->second.center;
  }
  int cameras() const { return static_cast<int>(cameras_.size()); }
  int occluders() const { return static_cast<int>(occluders_.size()); }

  // The camera's visible volume among the occluders of its building; nullopt when it sees
  // nothing. NOT_FOUND for an id that is not a camera of the model; the errors of
  // VisibleVolume.
  absl::StatusOr<std::optional<geometry::Solid>> View(const std::string& id) const;

 private:
  struct Camera {
    std::string building;
    geometry::Solid frustum;
    Eigen::Vector3d center;
  };
  struct Occluder {
    std::string building;
    geometry::Solid solid;
  };
  void Affected(const Occluder& o, std::vector<std::string>* affected) const;

  absl::flat_hash_map<std::string, Camera> cameras_;
  absl::flat_hash_map<std::string, Occluder> occluders_;
};

}  // namespace qstrr::reasoner

#endif  // QSTRR_REASONER_OCCLUSION_H_
