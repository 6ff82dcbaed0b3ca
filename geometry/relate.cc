#include "geometry/relate.h"

#include <cmath>
#include <limits>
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

// The convex features of `s` in the common frame: borrowed for the identity, else rotated into
// `storage`, with the offsets taken again from the placed vertices (so that they carry no error
// of the transform).
const ConvexFeatures* PlaceFeatures(const Solid& s, const Pose& pose,
                                    const std::vector<Eigen::Vector3d>& placed,
                                    std::optional<ConvexFeatures>* storage) {
  const ConvexFeatures& local = *s.convex_features();
  if (IsIdentityRotation(pose.rotation) && pose.translation.isZero(0)) return &local;
  storage->emplace();
  ConvexFeatures& f = **storage;
  f.conditioning = local.conditioning;
  const Eigen::Matrix3d r = pose.rotation.normalized().toRotationMatrix();
  for (const auto& n : local.normals) {
    f.normals.push_back(r * n);
    double offset = -std::numeric_limits<double>::infinity();
    for (const auto& v : placed) offset = std::max(offset, f.normals.back().dot(v));
    f.offsets.push_back(offset);
  }
  for (const auto& e : local.edge_directions) f.edge_directions.push_back(r * e);
  return &f;
}

// A prism's footprint moved by the pose's translation, added to each vertex as Place does.
std::vector<Polygon2> Translated(const Solid& s, const Pose& pose) {
  std::vector<Polygon2> out = s.prism()->footprint;
  const Eigen::Vector2d t = pose.translation.head<2>();
  if (t.isZero(0)) return out;
  for (Polygon2& p : out) {
    for (auto& q : p.outer) q += t;
    for (auto& h : p.holes) {
      for (auto& q : h) q += t;
    }
  }
  return out;
}

// Two prisms placed by translations: the product of the footprints' 2D relation and the heights'
// 1D relation, exact (the translations are applied to the footprints as to the meshes' vertices,
// and `ba`, `bb` are the placed bounds).
absl::StatusOr<Rcc8> RelatePrisms(const Solid& a, const Pose& pose_a, const Aabb& ba,
                                  const Solid& b, const Pose& pose_b, const Aabb& bb) {
  const Rcc8 heights = internal::IntervalRelation(ba.min.z(), ba.max.z(), bb.min.z(), bb.max.z());
  bool touch = false;
  const std::vector<Polygon2> fa = Translated(a, pose_a), fb = Translated(b, pose_b);
  std::optional<Rcc8> plan = internal::RelateFootprints(fa, fb, &touch);
  if (!plan && heights == Rcc8::kEC) return Rcc8::kEC;  // footprints touch: not DC
  if (!plan) {
    absl::StatusOr<Rcc8> touching = internal::RelateTouchingFootprints(fa, fb);
    if (!touching.ok()) return touching.status();
    plan = *touching;
  }
  return internal::ProductRelation(*plan, heights);
}

// Above this many vertex-plane tests the general path is cheaper than the convex one.
constexpr std::size_t kMaxConvexWork = 50000;

// Whether the closed boxes are apart on some axis (exact: comparisons of the coordinates).
bool BoxesApart(const Aabb& a, const Aabb& b) {
  return (a.max.array() < b.min.array()).any() || (b.max.array() < a.min.array()).any();
}

}  // namespace

namespace internal {

Rcc8 IntervalRelation(double a0, double a1, double b0, double b1, double tol) {
  auto eq = [tol](double x, double y) { return std::abs(x - y) <= tol; };
  if (a1 < b0 - tol || b1 < a0 - tol) return Rcc8::kDC;
  // Equality and containment before meeting: with a tolerance, an interval shorter than it may
  // both meet another's end and lie inside it (then it lies inside).
  const bool same0 = eq(a0, b0), same1 = eq(a1, b1);
  if (same0 && same1) return Rcc8::kEQ;
  if (a0 >= b0 - tol && a1 <= b1 + tol) return (same0 || same1) ? Rcc8::kTPP : Rcc8::kNTPP;
  if (b0 >= a0 - tol && b1 <= a1 + tol) return (same0 || same1) ? Rcc8::kTPPi : Rcc8::kNTPPi;
  if (eq(a1, b0) || eq(b1, a0)) return Rcc8::kEC;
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
  const double tol = options.tolerance;
  // The bounding-box and aligned-box tests need only the posed bounds, which a translation
  // moves exactly as it moves the vertices (rounding is monotonic): no mesh is copied for them.
  auto boxes = [&](const Aabb& ba, const Aabb& bb) -> std::optional<Rcc8> {
    if (BoxesApart(ba.Inflated(tol / 2), bb.Inflated(tol / 2))) {
      *path = RelatePath::kBoundingBoxes;
      return Rcc8::kDC;
    }
    if (options.general_only || a.kind() != Solid::Kind::kBox || b.kind() != Solid::Kind::kBox ||
        !IsIdentityRotation(pose_a.rotation) || !IsIdentityRotation(pose_b.rotation)) {
      return std::nullopt;
    }
    *path = RelatePath::kAlignedBoxes;
    auto axis = [&](int k) {
      return internal::IntervalRelation(ba.min[k], ba.max[k], bb.min[k], bb.max[k], tol);
    };
    Rcc8 r = axis(0);
    for (int k = 1; k < 3; ++k) r = internal::ProductRelation(r, axis(k));
    return r;
  };
  const bool translated =
      IsIdentityRotation(pose_a.rotation) && IsIdentityRotation(pose_b.rotation);
  const bool pinched = a.pinched() || b.pinched();
  if (translated) {
    const Aabb ba{a.bounds().min + pose_a.translation, a.bounds().max + pose_a.translation};
    const Aabb bb{b.bounds().min + pose_b.translation, b.bounds().max + pose_b.translation};
    if (std::optional<Rcc8> r = boxes(ba, bb)) return *r;
    // Pinched prisms (rings touching at points) touch themselves, which the corefinement does
    // not allow: for them the prism path is the exact method, not a shortcut.
    const bool prisms = a.kind() == Solid::Kind::kPrism && b.kind() == Solid::Kind::kPrism;
    if (prisms && tol == 0 && (!options.general_only || pinched)) {
      *path = RelatePath::kPrisms;
      return RelatePrisms(a, pose_a, ba, b, pose_b, bb);
    }
  }
  std::optional<TriangleMesh> storage_a, storage_b;
  const internal::Surface sa = Place(a, pose_a, &storage_a);
  const internal::Surface sb = Place(b, pose_b, &storage_b);
  if (!translated) {
    if (std::optional<Rcc8> r = boxes(sa.bounds, sb.bounds)) return *r;
  }
  if (!options.general_only) {
    const std::size_t work =
        a.convex_features() && b.convex_features()
            ? a.mesh().vertices.size() * b.convex_features()->normals.size() +
                  b.mesh().vertices.size() * a.convex_features()->normals.size()
            : 0;
    if (tol == 0 && work > 0 && work <= kMaxConvexWork) {
      std::optional<ConvexFeatures> fa_storage, fb_storage;
      const internal::ConvexView va{&sa.mesh->vertices,
                                    PlaceFeatures(a, pose_a, sa.mesh->vertices, &fa_storage)};
      const internal::ConvexView vb{&sb.mesh->vertices,
                                    PlaceFeatures(b, pose_b, sb.mesh->vertices, &fb_storage)};
      if (std::optional<Rcc8> r = internal::RelateConvex(va, vb)) {
        *path = RelatePath::kConvex;
        return *r;
      }
    }
  }
  if (tol > 0) {
    *path = RelatePath::kTolerance;
    return internal::RelateWithTolerance(sa, sb, tol);
  }
  if (pinched) {
    return absl::UnimplementedError(
        "relate: the exact relation of an extruded polygon whose rings touch at points to a shape "
        "other than an unrotated prism is not supported; give a tolerance > 0");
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
    case RelatePath::kPrisms:
      return "prisms";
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
