#include "geometry/pose.h"

namespace qstrr::geometry {

Pose Compose(const Pose& a, const Pose& b) {
  return Pose{a.rotation * b.translation + a.translation, (a.rotation * b.rotation).normalized()};
}

Pose Inverse(const Pose& pose) {
  Eigen::Quaterniond inv = pose.rotation.conjugate();
  return Pose{-(inv * pose.translation), inv};
}

Pose Interpolate(const Pose& a, const Pose& b, double t) {
  // Eigen's slerp takes the shorter arc (it flips the sign of b when the dot product is
  // negative) and falls back to linear interpolation for nearly equal rotations.
  return Pose{a.translation + t * (b.translation - a.translation),
              a.rotation.slerp(t, b.rotation).normalized()};
}

}  // namespace qstrr::geometry
