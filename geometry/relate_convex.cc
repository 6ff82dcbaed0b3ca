// The convex fast path of Relate: vertex-in-halfspace classification and separating axes in
// floating point. Every decision needs a margin `delta` that is many orders of magnitude above the
// rounding error of the dot products (a few ulps of the coordinates), so a decision taken here is
// the one exact arithmetic would take; anything closer goes to the exact path.
#include <algorithm>
#include <cmath>
#include <limits>

#include "Eigen/Geometry"
#include "geometry/internal/relate_internal.h"

namespace qstrr::geometry::internal {
namespace {

using Eigen::Vector3d;

struct VertexClasses {
  bool all_inside = true;
  bool any_inside = false;
  bool any_outside = false;
};

VertexClasses Classify(const std::vector<Vector3d>& vertices, const ConvexFeatures& planes,
                       double delta) {
  VertexClasses c;
  const std::size_t nf = planes.normals.size();
  for (const Vector3d& v : vertices) {
    double worst = -std::numeric_limits<double>::infinity();
    for (std::size_t f = 0; f < nf; ++f) {
      worst = std::max(worst, planes.normals[f].dot(v) - planes.offsets[f]);
    }
    if (worst < -delta) {
      c.any_inside = true;
    } else {
      c.all_inside = false;
      if (worst > delta) c.any_outside = true;
    }
  }
  return c;
}

void Project(const std::vector<Vector3d>& vertices, const Vector3d& axis, double* lo, double* hi) {
  *lo = std::numeric_limits<double>::infinity();
  *hi = -*lo;
  for (const Vector3d& v : vertices) {
    const double d = axis.dot(v);
    *lo = std::min(*lo, d);
    *hi = std::max(*hi, d);
  }
}

enum class Separation { kApart, kOverlapping, kUnknown };

// Separating axes: face normals of both and cross products of their edge directions, all unit.
// `delta` bounds the error of a projection on an exact axis; `tilt` (per unit of 1 / sin) that of
// an axis computed as a cross product of nearly parallel edges. Any axis proves "apart"; only
// the candidate axes with their errors bounded prove "overlapping".
Separation SeparatingAxes(const ConvexView& a, const ConvexView& b, double delta, double tilt) {
  bool all_overlap = true;
  auto test = [&](const Vector3d& axis, double margin) {
    double a0, a1, b0, b1;
    Project(*a.vertices, axis, &a0, &a1);
    Project(*b.vertices, axis, &b0, &b1);
    const double gap = std::max(b0 - a1, a0 - b1);
    if (gap > delta) return true;
    if (gap >= -margin) all_overlap = false;
    return false;
  };
  for (const Vector3d& n : a.features->normals) {
    if (test(n, delta)) return Separation::kApart;
  }
  for (const Vector3d& n : b.features->normals) {
    if (test(n, delta)) return Separation::kApart;
  }
  for (const Vector3d& e : a.features->edge_directions) {
    for (const Vector3d& f : b.features->edge_directions) {
      const Vector3d c = e.cross(f);
      const double len = c.norm();
      if (len < 1e-6) {
        // Nearly parallel edges: the axis is ill-conditioned; without it overlap is unproven
        // (exactly parallel edges add no axis, but we cannot tell them apart here).
        all_overlap = false;
        continue;
      }
      if (test(c / len, delta + tilt / len)) return Separation::kApart;
    }
  }
  return all_overlap ? Separation::kOverlapping : Separation::kUnknown;
}

double Scale(const std::vector<Vector3d>& v) {
  double s = 0;
  for (const Vector3d& p : v) s = std::max(s, p.cwiseAbs().maxCoeff());
  return s;
}

}  // namespace

std::optional<Rcc8> RelateConvex(const ConvexView& a, const ConvexView& b) {
  // The margin covers the rounding of the dot products and offsets (a few ulps of the largest
  // coordinate) and the direction error of the face normals (epsilon / conditioning, over
  // distances up to the coordinates' size); sliver faces make it too wide to be useful.
  const double conditioning = std::min(a.features->conditioning, b.features->conditioning);
  if (conditioning < 1e-9) return std::nullopt;
  const double scale = 1 + std::max(Scale(*a.vertices), Scale(*b.vertices));
  const double eps = std::numeric_limits<double>::epsilon();
  const double delta = 1e-11 * scale + 64 * eps * scale / conditioning;
  const double tilt = 64 * eps * scale;
  const VertexClasses ca = Classify(*a.vertices, *b.features, delta);
  if (ca.all_inside) return Rcc8::kNTPP;
  const VertexClasses cb = Classify(*b.vertices, *a.features, delta);
  if (cb.all_inside) return Rcc8::kNTPPi;
  bool overlap = ca.any_inside || cb.any_inside;
  if (!overlap) {
    switch (SeparatingAxes(a, b, delta, tilt)) {
      case Separation::kApart:
        return Rcc8::kDC;
      case Separation::kOverlapping:
        overlap = true;
        break;
      case Separation::kUnknown:
        return std::nullopt;
    }
  }
  if (overlap && ca.any_outside && cb.any_outside) return Rcc8::kPO;
  return std::nullopt;
}

}  // namespace qstrr::geometry::internal
