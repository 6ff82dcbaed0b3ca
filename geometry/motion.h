// Motion over time: a trajectory of timed poses, interpolated between them (linear in position,
// slerp in orientation), held before the first and after the last; and a bound on how far any
// point of a shape moves between two instants, which is how the monitor chooses its probes
// (nothing passes through a region unseen).
#ifndef QSTRR_GEOMETRY_MOTION_H_
#define QSTRR_GEOMETRY_MOTION_H_

#include <cstdint>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "geometry/mesh.h"
#include "geometry/pose.h"

namespace qstrr::geometry {

// Instants in int64 nanoseconds (ontology/time.h's TimeNs; geometry does not depend on it).
using Instant = std::int64_t;

class Trajectory {
 public:
  // At rest at `pose`.
  explicit Trajectory(Pose pose = Pose::Identity());
  // INVALID_ARGUMENT unless `samples` is non-empty with strictly increasing instants.
  static absl::StatusOr<Trajectory> FromSamples(std::vector<std::pair<Instant, Pose>> samples);

  // The pose at t: interpolated between the samples around t, the first before it, the last
  // after it.
  Pose At(Instant t) const;
  const std::vector<std::pair<Instant, Pose>>& samples() const { return samples_; }
  bool moving() const { return samples_.size() > 1; }

  // The sample instants strictly inside (t0, t1): where the motion may change direction.
  std::vector<Instant> KnotsBetween(Instant t0, Instant t1) const;

 private:
  std::vector<std::pair<Instant, Pose>> samples_;
};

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
