// Rigid transforms (REP 103: metres, right-handed, x forward, y left, z up) and the motion
// between two of them: linear in position, spherical-linear (slerp) in orientation.
#ifndef QSTRR_GEOMETRY_POSE_H_
#define QSTRR_GEOMETRY_POSE_H_

#include "Eigen/Core"
#include "Eigen/Geometry"

namespace qstrr::geometry {

// A point p of the local frame is at rotation * p + translation in the parent frame.
struct Pose {
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();  // unit

  static Pose Identity() { return Pose{}; }

  Eigen::Vector3d operator*(const Eigen::Vector3d& p) const { return rotation * p + translation; }
};

// a * b: first b, then a (the pose of b's frame given in a's parent frame).
Pose Compose(const Pose& a, const Pose& b);

Pose Inverse(const Pose& pose);

// The pose a fraction `t` of the way from `a` to `b` (t in [0, 1]; 0 gives a, 1 gives b):
// linear in translation, slerp along the shorter arc in rotation.
Pose Interpolate(const Pose& a, const Pose& b, double t);

}  // namespace qstrr::geometry

#endif  // QSTRR_GEOMETRY_POSE_H_
