#include "geometry/internal/triangle_distance.h"

#include <algorithm>
#include <cmath>

#include "Eigen/Geometry"

namespace qstrr::geometry::internal {
namespace {

using Eigen::Vector3d;

Vector3d ClosestOnSegment(const Vector3d& p, const Vector3d& a, const Vector3d& b) {
  const Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 == 0) return a;
  const double t = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
  return a + t * ab;
}

double PointSegmentDistance(const Vector3d& p, const Vector3d& a, const Vector3d& b) {
  return (p - ClosestOnSegment(p, a, b)).norm();
}

bool SegmentHitsTriangle(const Vector3d& p, const Vector3d& q, const Tri& t) {
  const Vector3d n = (t.b - t.a).cross(t.c - t.a);
  const double dp = n.dot(p - t.a), dq = n.dot(q - t.a);
  if ((dp > 0 && dq > 0) || (dp < 0 && dq < 0) || dp == dq) return false;
  const Vector3d x = p + (dp / (dp - dq)) * (q - p);
  const double s0 = n.dot((t.b - t.a).cross(x - t.a));
  const double s1 = n.dot((t.c - t.b).cross(x - t.b));
  const double s2 = n.dot((t.a - t.c).cross(x - t.c));
  return (s0 >= 0 && s1 >= 0 && s2 >= 0) || (s0 <= 0 && s1 <= 0 && s2 <= 0);
}

// The part of triangle t on the plane (n, d): a segment [lo, hi] along `dir` through `origin`,
// or false when t does not reach the plane.
bool PlaneChord(const Tri& t, const Vector3d& n, double d, const Vector3d& dir, Vector3d* lo,
                Vector3d* hi) {
  const Vector3d v[3] = {t.a, t.b, t.c};
  double s[3];
  for (int i = 0; i < 3; ++i) s[i] = n.dot(v[i]) - d;
  Vector3d pts[3];
  int count = 0;
  for (int i = 0; i < 3 && count < 3; ++i) {
    const int j = (i + 1) % 3;
    if (s[i] == 0) pts[count++] = v[i];
    if ((s[i] < 0 && s[j] > 0) || (s[i] > 0 && s[j] < 0)) {
      pts[count++] = v[i] + (s[i] / (s[i] - s[j])) * (v[j] - v[i]);
    }
  }
  if (count < 2) return false;
  *lo = pts[0];
  *hi = pts[0];
  for (int i = 1; i < count; ++i) {
    if (pts[i].dot(dir) < lo->dot(dir)) *lo = pts[i];
    if (pts[i].dot(dir) > hi->dot(dir)) *hi = pts[i];
  }
  return true;
}

double BorderDistance(const Vector3d& p, const Tri& t) {
  return std::min({PointSegmentDistance(p, t.a, t.b), PointSegmentDistance(p, t.b, t.c),
                   PointSegmentDistance(p, t.c, t.a)});
}

}  // namespace

double PointTriangleDistanceSquared(const Vector3d& p, const Tri& t) {
  const Vector3d n = (t.b - t.a).cross(t.c - t.a);
  const double n2 = n.squaredNorm();
  if (n2 > 0) {
    const double dist = n.dot(p - t.a);
    const Vector3d x = p - (dist / n2) * n;
    const double s0 = n.dot((t.b - t.a).cross(x - t.a));
    const double s1 = n.dot((t.c - t.b).cross(x - t.b));
    const double s2 = n.dot((t.a - t.c).cross(x - t.c));
    if (s0 >= 0 && s1 >= 0 && s2 >= 0) return dist * dist / n2;
  }
  const double d = std::min({PointSegmentDistance(p, t.a, t.b), PointSegmentDistance(p, t.b, t.c),
                             PointSegmentDistance(p, t.c, t.a)});
  return d * d;
}

double SegmentSegmentDistanceSquared(const Vector3d& p, const Vector3d& q, const Vector3d& r,
                                     const Vector3d& s) {
  const Vector3d d1 = q - p, d2 = s - r, w = p - r;
  const double a = d1.dot(d1), e = d2.dot(d2), f = d2.dot(w);
  double t1 = 0, t2 = 0;
  if (a == 0 && e == 0) return w.squaredNorm();
  if (a == 0) {
    t2 = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(w);
    if (e == 0) {
      t1 = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      t1 = denom > 0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t2 = (b * t1 + f) / e;
      if (t2 < 0) {
        t2 = 0;
        t1 = std::clamp(-c / a, 0.0, 1.0);
      } else if (t2 > 1) {
        t2 = 1;
        t1 = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((p + t1 * d1) - (r + t2 * d2)).squaredNorm();
}

double TriangleDistanceSquared(const Tri& s, const Tri& t) {
  const Vector3d sv[3] = {s.a, s.b, s.c}, tv[3] = {t.a, t.b, t.c};
  for (int i = 0; i < 3; ++i) {
    if (SegmentHitsTriangle(sv[i], sv[(i + 1) % 3], t)) return 0;
    if (SegmentHitsTriangle(tv[i], tv[(i + 1) % 3], s)) return 0;
  }
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    best = std::min(best, PointTriangleDistanceSquared(sv[i], t));
    best = std::min(best, PointTriangleDistanceSquared(tv[i], s));
    for (int j = 0; j < 3; ++j) {
      best = std::min(
          best, SegmentSegmentDistanceSquared(sv[i], sv[(i + 1) % 3], tv[j], tv[(j + 1) % 3]));
    }
  }
  return best;
}

double CrossingDepth(const Tri& s, const Tri& t) {
  Vector3d ns = (s.b - s.a).cross(s.c - s.a), nt = (t.b - t.a).cross(t.c - t.a);
  if (ns.squaredNorm() == 0 || nt.squaredNorm() == 0) return 0;
  ns.normalize();
  nt.normalize();
  const Vector3d dir = ns.cross(nt);
  const double sin_angle = dir.norm();
  if (sin_angle == 0) return 0;
  Vector3d s_lo, s_hi, t_lo, t_hi;
  if (!PlaneChord(s, nt, nt.dot(t.a), dir, &s_lo, &s_hi)) return 0;
  if (!PlaneChord(t, ns, ns.dot(s.a), dir, &t_lo, &t_hi)) return 0;
  const Vector3d& lo = s_lo.dot(dir) > t_lo.dot(dir) ? s_lo : t_lo;
  const Vector3d& hi = s_hi.dot(dir) < t_hi.dot(dir) ? s_hi : t_hi;
  if (lo.dot(dir) >= hi.dot(dir)) return 0;
  const Vector3d mid = (lo + hi) / 2;
  const double rho = std::min(BorderDistance(mid, s), BorderDistance(mid, t));
  return rho * sin_angle;
}

}  // namespace qstrr::geometry::internal
