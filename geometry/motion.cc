#include "geometry/motion.h"

#include <algorithm>
#include <cmath>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"

namespace qstrr::geometry {

Trajectory::Trajectory(Pose pose) { samples_.emplace_back(0, pose); }

absl::StatusOr<Trajectory> Trajectory::FromSamples(std::vector<std::pair<Instant, Pose>> samples) {
  if (samples.empty()) return absl::InvalidArgumentError("a trajectory needs at least one sample");
  for (std::size_t i = 1; i < samples.size(); ++i) {
    if (samples[i].first <= samples[i - 1].first) {
      return absl::InvalidArgumentError(
          absl::StrCat("trajectory samples must have increasing instants: sample ", i, " at ",
                       samples[i].first, " ns is not after ", samples[i - 1].first, " ns"));
    }
  }
  Trajectory t;
  t.samples_ = std::move(samples);
  return t;
}

Pose Trajectory::At(Instant t) const {
  if (samples_.size() == 1 || t <= samples_.front().first) return samples_.front().second;
  if (t >= samples_.back().first) return samples_.back().second;
  auto after = std::upper_bound(samples_.begin(), samples_.end(), t,
                                [](Instant x, const auto& s) { return x < s.first; });
  auto before = after - 1;
  if (before->first == t) return before->second;
  const double f =
      static_cast<double>(t - before->first) / static_cast<double>(after->first - before->first);
  return Interpolate(before->second, after->second, f);
}

std::vector<Instant> Trajectory::KnotsBetween(Instant t0, Instant t1) const {
  std::vector<Instant> out;
  for (const auto& [t, pose] : samples_) {
    if (t > t0 && t < t1) out.push_back(t);
  }
  return out;
}

double MaxDisplacement(const Pose& a, const Pose& b, double radius) {
  // The arc, not the chord: a point on the way between a and b is never farther from where it
  // started than the translation plus the arc of its rotation.
  return (b.translation - a.translation).norm() + radius * a.rotation.angularDistance(b.rotation);
}

double Radius(const Aabb& box) { return box.min.cwiseAbs().cwiseMax(box.max.cwiseAbs()).norm(); }

Aabb Transformed(const Aabb& box, const Pose& pose) {
  Aabb out;
  for (int c = 0; c < 8; ++c) {
    out.Extend(pose * Eigen::Vector3d(c & 1 ? box.max.x() : box.min.x(),
                                      c & 2 ? box.max.y() : box.min.y(),
                                      c & 4 ? box.max.z() : box.min.z()));
  }
  return out;
}

}  // namespace qstrr::geometry
