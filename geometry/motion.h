// Motion over time: a trajectory of timed poses, interpolated between them (linear in position,
// slerp in orientation), held before the first and after the last; and a bound on how far any
// point of a shape moves between two instants, which is how the monitor chooses its probes
// (nothing passes through a region unseen).
#ifndef QSTRR_GEOMETRY_MOTION_H_
#define QSTRR_GEOMETRY_MOTION_H_

#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "geometry/mesh.h"
#include "geometry/pose.h"

namespace qstrr::geometry {

// Instants in int64 nanoseconds (ontology/time.h's TimeNs; geometry does not depend on it).
using Instant = std::int64_t;

// How a child's frame moves in its parent's (the ontology's quantitative constraints): fixed
// (origins and orientations locked: a camera's range space on the camera), a hinge (free
// rotation around one axis: a door on its wall) or a slider (translation along one axis: a
// sliding door), whose angle (radians) or distance (metres) has its own samples, interpolated
// linearly and held at the ends.
struct Joint {
  enum class Kind { kFixed, kHinge, kSlider };
  Kind kind = Kind::kFixed;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // unit, in the child's attachment frame
  std::vector<std::pair<Instant, double>> values;   // increasing instants

  // The joint's transform at t (identity for kFixed or without values).
  Pose At(Instant t) const;
  double ValueAt(Instant t) const;
};

class Trajectory {
 public:
  // At rest at `pose`.
  explicit Trajectory(Pose pose = Pose::Identity());
  // INVALID_ARGUMENT unless `samples` is non-empty with strictly increasing instants.
  static absl::StatusOr<Trajectory> FromSamples(std::vector<std::pair<Instant, Pose>> samples);
  // The motion of a child attached to `parent` at `offset` (its attachment frame in the
  // parent's) through `joint`: pose(t) = parent(t) * offset * joint(t). `parent` is borrowed
  // and must outlive the result (attachments form a tree; the caller refuses cycles).
  // Before `since` the child is at rest at `rest` (it was attached then; with the offset that
  // keeps it where it was, the motion does not jump).
  // INVALID_ARGUMENT for a joint axis that is not a unit vector or joint values whose instants
  // do not increase.
  static absl::StatusOr<Trajectory> Attached(const Trajectory* parent, Pose offset, Joint joint,
                                             Instant since = std::numeric_limits<Instant>::min(),
                                             Pose rest = Pose::Identity());

  // Appends samples after the newest (a trajectory at rest takes them as its first samples).
  // INVALID_ARGUMENT for instants that do not increase; FAILED_PRECONDITION when attached.
  absl::Status Append(const std::vector<std::pair<Instant, Pose>>& samples);
  // Merges samples (increasing instants) into the past and future: one at an instant already
  // sampled replaces it (a correction); a trajectory at rest takes them as its samples. Costs
  // the samples after the first merged one. INVALID_ARGUMENT for instants that do not
  // increase; FAILED_PRECONDITION when attached.
  absl::Status Splice(const std::vector<std::pair<Instant, Pose>>& samples);
  // Drops the own samples before the last one at or before t (none when t precedes the
  // second): the motion from there on is unchanged, before it is no longer known. Returns
  // whether any was dropped.
  bool TrimBefore(Instant t);
  // Appends joint values (increasing instants, after the newest) of an attached trajectory.
  // INVALID_ARGUMENT for instants; FAILED_PRECONDITION when not attached.
  absl::Status AppendJointValues(const std::vector<std::pair<Instant, double>>& values);
  const Joint& joint() const { return joint_; }

  // The pose at t: interpolated between the samples around t, the first before it, the last
  // after it.
  Pose At(Instant t) const;
  const std::vector<std::pair<Instant, Pose>>& samples() const { return samples_; }
  bool moving() const;
  // Whether it has samples of its own (not at rest, not attached).
  bool sampled() const { return moving_samples_; }

  // The sample instants strictly inside (t0, t1) (the parent's and the joint's too): where the
  // motion may change direction.
  std::vector<Instant> KnotsBetween(Instant t0, Instant t1) const;

  // An upper bound on how far any point within `radius` of the local origin gets from where it
  // was at t0 during [t0, t1] (the motion may have knots inside).
  double MaxDisplacement(Instant t0, Instant t1, double radius) const;

 private:
  std::vector<std::pair<Instant, Pose>> samples_;  // own samples (empty when attached)
  bool moving_samples_ = false;  // samples_ holds samples, not the rest pose at instant 0
  const Trajectory* parent_ = nullptr;
  Pose offset_;
  Joint joint_;
  Instant since_ = std::numeric_limits<Instant>::min();  // attached from then; at rest_ before
  Pose rest_;
};

// A planned path at a constant speed (m/s, > 0): the waypoints' poses reached at `start` plus
// the distance along the polyline so far over the speed (the orientation turns with each leg).
// INVALID_ARGUMENT for no waypoints, a speed that is not a positive finite number, or two
// consecutive waypoints at the same position (the leg would take no time).
absl::StatusOr<Trajectory> PlannedPath(Instant start, const std::vector<Pose>& waypoints,
                                       double speed);

// An upper bound on how far any point within `radius` of the local origin gets from where it
// was at pose a while moving to pose b by Interpolate (the translation plus the arc of the
// rotation), in metres.
double MaxDisplacement(const Pose& a, const Pose& b, double radius);

// The largest distance of a corner of `box` from the origin: the radius for MaxDisplacement.
double Radius(const Aabb& box);

// The box holding `box` under `pose` (its eight corners moved).
Aabb Transformed(const Aabb& box, const Pose& pose);

}  // namespace qstrr::geometry

#endif  // QSTRR_GEOMETRY_MOTION_H_
