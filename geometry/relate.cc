#include "geometry/relate.h"

#include <cmath>
#include <optional>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "geometry/internal/relate_internal.h"

namespace qstrr::geometry {
namespace {

bool IsIdentityRotation(const Eigen::Quaterniond& q) {
  return q.x() == 0 && q.y() == 0 && q.z() == 0;
}

// The solid's mesh in the common frame: borrowed when the pose is the identity, transformed into
// `storage` otherwise.
internal::Surface Place(const Solid& s, const Pose& pose, std::optional<TriangleMesh>* storage) {
  if (IsIdentityRotation(pose.rotation) && pose.translation.isZero(0)) {
    return {&s.mesh(), &s.component_vertices(), s.bounds()};
  }
  storage->emplace();
  TriangleMesh& m = **storage;
  m.triangles = s.mesh().triangles;
  m.vertices.reserve(s.mesh().vertices.size());
  if (IsIdentityRotation(pose.rotation)) {
    for (const auto& v : s.mesh().vertices) m.vertices.push_back(v + pose.translation);
  } else {
    const Eigen::Matrix3d r = pose.rotation.normalized().toRotationMatrix();
    for (const auto& v : s.mesh().vertices) m.vertices.push_back(r * v + pose.translation);
  }
  return {&m, &s.component_vertices(), BoundingBox(m)};
}

// Whether the closed boxes are apart on some axis (exact: comparisons of the coordinates).
bool BoxesApart(const Aabb& a, const Aabb& b) {
  return (a.max.array() < b.min.array()).any() || (b.max.array() < a.min.array()).any();
}

}  // namespace

namespace internal {

Rcc8 IntervalRelation(double a0, double a1, double b0, double b1, double tol) {
  auto eq = [tol](double x, double y) { return std::abs(x - y) <= tol; };
  if (a1 < b0 - tol || b1 < a0 - tol) return Rcc8::kDC;
  if (eq(a1, b0) || eq(b1, a0)) return Rcc8::kEC;
  const bool same0 = eq(a0, b0), same1 = eq(a1, b1);
  if (same0 && same1) return Rcc8::kEQ;
  if (a0 >= b0 - tol && a1 <= b1 + tol) return (same0 || same1) ? Rcc8::kTPP : Rcc8::kNTPP;
  if (b0 >= a0 - tol && b1 <= a1 + tol) return (same0 || same1) ? Rcc8::kTPPi : Rcc8::kNTPPi;
  return Rcc8::kPO;
}

Rcc8 ProductRelation(Rcc8 x, Rcc8 y) {
  auto in = [](Rcc8 r, std::initializer_list<Rcc8> set) {
    for (Rcc8 s : set) {
      if (r == s) return true;
    }
    return false;
  };
  if (x == Rcc8::kDC || y == Rcc8::kDC) return Rcc8::kDC;
  if (x == Rcc8::kEC || y == Rcc8::kEC) return Rcc8::kEC;
  if (x == Rcc8::kEQ && y == Rcc8::kEQ) return Rcc8::kEQ;
  if (x == Rcc8::kNTPP && y == Rcc8::kNTPP) return Rcc8::kNTPP;
  if (x == Rcc8::kNTPPi && y == Rcc8::kNTPPi) return Rcc8::kNTPPi;
  if (in(x, {Rcc8::kTPP, Rcc8::kNTPP, Rcc8::kEQ}) && in(y, {Rcc8::kTPP, Rcc8::kNTPP, Rcc8::kEQ})) {
    return Rcc8::kTPP;
  }
  if (in(x, {Rcc8::kTPPi, Rcc8::kNTPPi, Rcc8::kEQ}) &&
      in(y, {Rcc8::kTPPi, Rcc8::kNTPPi, Rcc8::kEQ})) {
    return Rcc8::kTPPi;
  }
  return Rcc8::kPO;
}

}  // namespace internal

absl::StatusOr<Rcc8> Relate(const Solid& a, const Pose& pose_a, const Solid& b, const Pose& pose_b,
                            const RelateOptions& options, RelatePath* path) {
  RelatePath ignored;
  if (path == nullptr) path = &ignored;
  if (!std::isfinite(options.tolerance) || options.tolerance < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("tolerance ", options.tolerance, " must be finite and >= 0"));
  }
  for (const Pose* p : {&pose_a, &pose_b}) {
    if (!p->translation.allFinite() || !p->rotation.coeffs().allFinite() ||
        std::abs(p->rotation.norm() - 1) > 1e-6) {
      return absl::InvalidArgumentError(
          "pose: translation must be finite, rotation a unit quaternion");
    }
  }
  std::optional<TriangleMesh> storage_a, storage_b;
  const internal::Surface sa = Place(a, pose_a, &storage_a);
  const internal::Surface sb = Place(b, pose_b, &storage_b);
  const double tol = options.tolerance;
  if (BoxesApart(sa.bounds.Inflated(tol / 2), sb.bounds.Inflated(tol / 2))) {
    *path = RelatePath::kBoundingBoxes;
    return Rcc8::kDC;
  }
  if (!options.general_only) {
    const bool aligned_a = a.kind() == Solid::Kind::kBox && IsIdentityRotation(pose_a.rotation);
    const bool aligned_b = b.kind() == Solid::Kind::kBox && IsIdentityRotation(pose_b.rotation);
    if (aligned_a && aligned_b) {
      *path = RelatePath::kAlignedBoxes;
      auto axis = [&](int k) {
        return internal::IntervalRelation(sa.bounds.min[k], sa.bounds.max[k], sb.bounds.min[k],
                                          sb.bounds.max[k], tol);
      };
      Rcc8 r = axis(0);
      for (int k = 1; k < 3; ++k) r = internal::ProductRelation(r, axis(k));
      return r;
    }
  }
  if (tol > 0) {
    *path = RelatePath::kTolerance;
    return internal::RelateWithTolerance(sa, sb, tol);
  }
  return internal::RelateGeneral(sa, sb, path);
}

absl::StatusOr<Rcc8> Relate(const Solid& a, const Solid& b, const RelateOptions& options,
                            RelatePath* path) {
  return Relate(a, Pose::Identity(), b, Pose::Identity(), options, path);
}

absl::string_view RelatePathName(RelatePath path) {
  switch (path) {
    case RelatePath::kBoundingBoxes:
      return "bounding boxes";
    case RelatePath::kAlignedBoxes:
      return "aligned boxes";
    case RelatePath::kConvex:
      return "convex";
    case RelatePath::kCrossing:
      return "crossing triangles";
    case RelatePath::kInsideTest:
      return "inside test";
    case RelatePath::kCorefinement:
      return "corefinement";
    case RelatePath::kTolerance:
      return "tolerance";
  }
  return "?";
}

}  // namespace qstrr::geometry
