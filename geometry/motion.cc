#include "geometry/motion.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"

namespace qstrr::geometry {

namespace {

absl::Status CheckIncreasing(absl::string_view what, std::size_t n,
                             const std::function<Instant(std::size_t)>& at) {
  for (std::size_t i = 1; i < n; ++i) {
    if (at(i) <= at(i - 1)) {
      return absl::InvalidArgumentError(
          absl::StrCat(what, " must have increasing instants: ", "sample ", i, " at ", at(i),
                       " ns is not after ", at(i - 1), " ns"));
    }
  }
  return absl::OkStatus();
}

}  // namespace

double Joint::ValueAt(Instant t) const {
  if (values.empty()) return 0;
  if (t <= values.front().first) return values.front().second;
  if (t >= values.back().first) return values.back().second;
  auto after = std::upper_bound(values.begin(), values.end(), t,
                                [](Instant x, const auto& v) { return x < v.first; });
  auto before = after - 1;
  const double f =
      static_cast<double>(t - before->first) / static_cast<double>(after->first - before->first);
  return before->second + f * (after->second - before->second);
}

Pose Joint::At(Instant t) const {
  switch (kind) {
    case Kind::kFixed:
      return Pose::Identity();
    case Kind::kHinge:
      return Pose{Eigen::Vector3d::Zero(), Eigen::Quaterniond(Eigen::AngleAxisd(ValueAt(t), axis))};
    case Kind::kSlider:
      return Pose{ValueAt(t) * axis, Eigen::Quaterniond::Identity()};
  }
  return Pose::Identity();
}

Trajectory::Trajectory(Pose pose) { samples_.emplace_back(0, pose); }

absl::StatusOr<Trajectory> Trajectory::Attached(const Trajectory* parent, Pose offset,
                                                Joint joint, Instant since, Pose rest) {
  if (joint.kind != Joint::Kind::kFixed && std::abs(joint.axis.norm() - 1) > 1e-9) {
    return absl::InvalidArgumentError(
        absl::StrCat("joint axis must be a unit vector (norm ", joint.axis.norm(), ")"));
  }
  if (auto s = CheckIncreasing("joint values", joint.values.size(),
                               [&](std::size_t i) { return joint.values[i].first; });
      !s.ok()) {
    return s;
  }
  Trajectory t;
  t.samples_.clear();
  t.parent_ = parent;
  t.offset_ = offset;
  t.joint_ = std::move(joint);
  t.since_ = since;
  t.rest_ = rest;
  return t;
}

bool Trajectory::TrimBefore(Instant t) {
  if (!moving_samples_) return false;
  auto after = std::upper_bound(samples_.begin(), samples_.end(), t,
                                [](Instant x, const auto& s) { return x < s.first; });
  if (after == samples_.begin() || after - 1 == samples_.begin()) return false;
  samples_.erase(samples_.begin(), after - 1);
  return true;
}

absl::Status Trajectory::Splice(const std::vector<std::pair<Instant, Pose>>& samples) {
  if (parent_ != nullptr) {
    return absl::FailedPreconditionError("an attached trajectory has no samples of its own");
  }
  if (auto s = CheckIncreasing("trajectory samples", samples.size(),
                               [&](std::size_t i) { return samples[i].first; });
      !s.ok()) {
    return s;
  }
  if (samples.empty()) return absl::OkStatus();
  if (!moving_samples_) {
    samples_ = samples;
    moving_samples_ = true;
    return absl::OkStatus();
  }
  auto first = std::lower_bound(samples_.begin(), samples_.end(), samples.front().first,
                                [](const auto& s, Instant x) { return s.first < x; });
  std::vector<std::pair<Instant, Pose>> tail(first, samples_.end());
  samples_.erase(first, samples_.end());
  std::size_t i = 0, j = 0;
  while (i < tail.size() || j < samples.size()) {
    if (j == samples.size() || (i < tail.size() && tail[i].first < samples[j].first)) {
      samples_.push_back(tail[i++]);
    } else {
      if (i < tail.size() && tail[i].first == samples[j].first) ++i;  // replaced
      samples_.push_back(samples[j++]);
    }
  }
  return absl::OkStatus();
}

absl::Status Trajectory::AppendJointValues(const std::vector<std::pair<Instant, double>>& values) {
  if (parent_ == nullptr) return absl::FailedPreconditionError("not an attached trajectory");
  for (std::size_t i = 0; i < values.size(); ++i) {
    const bool first = i == 0;
    if (first ? !joint_.values.empty() && values[0].first <= joint_.values.back().first
              : values[i].first <= values[i - 1].first) {
      return absl::InvalidArgumentError(
          absl::StrCat("joint values must have increasing instants: value ", i, " at ",
                       values[i].first, " ns is not after the one before"));
    }
  }
  joint_.values.insert(joint_.values.end(), values.begin(), values.end());
  return absl::OkStatus();
}

bool Trajectory::moving() const {
  if (parent_ == nullptr) return samples_.size() > 1;
  return parent_->moving() || (joint_.kind != Joint::Kind::kFixed && joint_.values.size() > 1);
}

double Trajectory::MaxDisplacement(Instant t0, Instant t1, double radius) const {
  if (parent_ == nullptr) {
    // Between the knots the motion is one interpolation: sum over the samples in (t0, t1).
    auto first = std::upper_bound(samples_.begin(), samples_.end(), t0,
                                  [](Instant x, const auto& s) { return x < s.first; });
    Pose previous = At(t0);
    double total = 0;
    for (auto it = first; it != samples_.end() && it->first < t1; ++it) {
      total += geometry::MaxDisplacement(previous, it->second, radius);
      previous = it->second;
    }
    return total + geometry::MaxDisplacement(previous, At(t1), radius);
  }
  std::vector<Instant> knots = {t0};
  for (Instant k : KnotsBetween(t0, t1)) knots.push_back(k);
  knots.push_back(t1);
  double total = 0;
  for (std::size_t i = 1; i < knots.size(); ++i) {
    const Instant a = knots[i - 1], b = knots[i];
    if (b <= since_) {
      // At rest before it was attached; at `since` it may jump onto its place on the parent.
      if (b == since_) total += geometry::MaxDisplacement(rest_, At(since_), radius);
      continue;
    }
    // The point moves in the parent's frame by the joint, and with the parent's frame, whose
    // points at the attachment lie within |offset| + radius (+ the slider's reach) of its origin.
    double reach = radius;
    double joint_move = 0;
    const double va = joint_.ValueAt(a), vb = joint_.ValueAt(b);
    if (joint_.kind == Joint::Kind::kHinge) joint_move = radius * std::abs(vb - va);
    if (joint_.kind == Joint::Kind::kSlider) {
      joint_move = std::abs(vb - va);
      reach += std::max(std::abs(va), std::abs(vb));
    }
    total += joint_move + parent_->MaxDisplacement(a, b, offset_.translation.norm() + reach);
  }
  return total;
}

absl::StatusOr<Trajectory> Trajectory::FromSamples(std::vector<std::pair<Instant, Pose>> samples) {
  if (samples.empty()) return absl::InvalidArgumentError("a trajectory needs at least one sample");
  if (auto s = CheckIncreasing("trajectory samples", samples.size(),
                               [&](std::size_t i) { return samples[i].first; });
      !s.ok()) {
    return s;
  }
  Trajectory t;
  t.samples_ = std::move(samples);
  t.moving_samples_ = true;
  return t;
}

Pose Trajectory::At(Instant t) const {
  if (parent_ != nullptr) {
    if (t < since_) return rest_;
    return Compose(Compose(parent_->At(t), offset_), joint_.At(t));
  }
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

absl::Status Trajectory::Append(const std::vector<std::pair<Instant, Pose>>& samples) {
  if (parent_ != nullptr) {
    return absl::FailedPreconditionError("an attached trajectory has no samples of its own");
  }
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Instant before = i == 0 ? samples_.back().first : samples[i - 1].first;
    if (samples[i].first <= before && !(i == 0 && !moving_samples_)) {
      return absl::InvalidArgumentError(
          absl::StrCat("trajectory samples must have increasing ", "instants: sample ", i, " at ",
                       samples[i].first, " ns is not after ", before, " ns"));
    }
  }
  if (!moving_samples_) samples_.clear();  // the rest pose gives way to the samples
  moving_samples_ = true;
  samples_.insert(samples_.end(), samples.begin(), samples.end());
  return absl::OkStatus();
}

std::vector<Instant> Trajectory::KnotsBetween(Instant t0, Instant t1) const {
  std::vector<Instant> out;
  auto first = std::upper_bound(samples_.begin(), samples_.end(), t0,
                                [](Instant x, const auto& s) { return x < s.first; });
  for (auto it = first; it != samples_.end() && it->first < t1; ++it) out.push_back(it->first);
  if (parent_ != nullptr) {
    out = parent_->KnotsBetween(t0, t1);
    if (joint_.kind != Joint::Kind::kFixed) {
      for (const auto& [t, v] : joint_.values) {
        if (t > t0 && t < t1) out.push_back(t);
      }
    }
    if (since_ > t0 && since_ < t1) out.push_back(since_);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  }
  return out;
}

absl::StatusOr<Trajectory> PlannedPath(Instant start, const std::vector<Pose>& waypoints,
                                       double speed) {
  if (waypoints.empty()) return absl::InvalidArgumentError("a planned path needs waypoints");
  if (!std::isfinite(speed) || speed <= 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("speed must be a positive number of m/s, not ", speed));
  }
  std::vector<std::pair<Instant, Pose>> samples = {{start, waypoints.front()}};
  double seconds = 0;
  for (std::size_t i = 1; i < waypoints.size(); ++i) {
    const double leg = (waypoints[i].translation - waypoints[i - 1].translation).norm();
    if (leg == 0) {
      return absl::InvalidArgumentError(absl::StrCat(
          "waypoints ", i - 1, " and ", i, " are at the same position (give times instead)"));
    }
    seconds += leg / speed;
    // The time of the waypoint must be an Instant: past it llround and the sum overflow.
    const double ns = seconds * 1e9;
    if (!(static_cast<double>(start) + ns < 0.999 * std::numeric_limits<Instant>::max())) {
      return absl::InvalidArgumentError(
          absl::StrCat("waypoint ", i, " is reached ", seconds,
                       " s after the start, past the latest time qstrr keeps (the year 2262)"));
    }
    samples.push_back({start + static_cast<Instant>(std::llround(ns)), waypoints[i]});
  }
  return Trajectory::FromSamples(std::move(samples));
}

double MaxDisplacement(const Pose& a, const Pose& b, double radius) {
  // The arc, not the chord: a point on the way between a and b is never farther from where it
  // started than the translation plus the arc of its rotation.
  const double moved = (b.translation - a.translation).norm();
  if (a.rotation.coeffs() == b.rotation.coeffs()) return moved;  // a translation (the usual)
  return moved + radius * a.rotation.angularDistance(b.rotation);
}

double Radius(const Aabb& box) { return box.min.cwiseAbs().cwiseMax(box.max.cwiseAbs()).norm(); }

Aabb Transformed(const Aabb& box, const Pose& pose) {
  if (pose.rotation.coeffs() == Eigen::Quaterniond::Identity().coeffs()) {
    return Aabb{box.min + pose.translation, box.max + pose.translation};  // a translation
  }
  Aabb out;
  for (int c = 0; c < 8; ++c) {
    out.Extend(pose * Eigen::Vector3d(c & 1 ? box.max.x() : box.min.x(),
                                      c & 2 ? box.max.y() : box.min.y(),
                                      c & 4 ? box.max.z() : box.min.z()));
  }
  return out;
}

}  // namespace qstrr::geometry
