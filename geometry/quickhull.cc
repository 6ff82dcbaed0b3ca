// CGAL translation unit for the convex hull of a point cloud: Quickhull (Barber, Dobkin and
// Huhdanpaa, 1996) deciding every "is this point outside that face" with CGAL's exact
// orientation predicate, so that the hull is exact for the coordinates given. CGAL's own
// convex_hull_3 is the same algorithm, general over its traits and half-edge data structures;
// this one keeps faces and outside sets in flat arrays and is some ten times faster on the
// clouds OPIs come as (thousands of points, tens of hull vertices), which the ingest rate needs.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <tuple>

#include "Eigen/Geometry"
#include "geometry/internal/cgal_ops.h"

namespace qstrr::geometry::internal {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

struct Face {
  std::array<std::uint32_t, 3> v;          // counter-clockwise seen from outside
  std::array<std::uint32_t, 3> neighbour;  // the face across edge (v[i], v[i + 1])
  Eigen::Vector3d origin;                  // v[0]'s point
  Eigen::Vector3d normal;                  // (v1 - v0) x (v2 - v0) in doubles
  // The points strictly above it, not yet hull: a list through Quickhull::next_.
  std::uint32_t outside = kNone;
  std::uint32_t farthest = kNone;
  double farthest_height = 0;
  std::uint32_t stamp = 0;  // the last step that looked at it
  bool visible = false;     // in that step
  bool alive = true;
};

class Quickhull {
 public:
  explicit Quickhull(const std::vector<Eigen::Vector3d>& points)
      : xyz_(points), next_(points.size(), kNone) {
    faces_.reserve(256);
  }

  std::optional<TriangleMesh> Run() {
    if (!Simplex()) return std::nullopt;
    std::vector<std::uint32_t> pending;
    for (std::uint32_t f = 0; f < faces_.size(); ++f) {
      if (faces_[f].outside != kNone) pending.push_back(f);
    }
    std::vector<std::uint32_t> visible, fresh;
    struct Edge {
      std::uint32_t a, b, beyond;  // (a, b) of a visible face, `beyond` the face across it
    };
    std::vector<Edge> horizon;
    std::vector<std::uint32_t> edge_from(xyz_.size(), kNone);
    std::uint32_t step = 0;
    while (!pending.empty()) {
      const std::uint32_t start = pending.back();
      pending.pop_back();
      if (!faces_[start].alive || faces_[start].outside == kNone) continue;
      const std::uint32_t p = faces_[start].farthest;
      ++step;
      // The faces p sees: a connected set around `start` (the polytope is convex and p strictly
      // outside), each neighbour judged once.
      visible.assign(1, start);
      faces_[start].stamp = step;
      faces_[start].visible = true;
      for (std::size_t i = 0; i < visible.size(); ++i) {
        for (std::uint32_t n : faces_[visible[i]].neighbour) {
          Face& g = faces_[n];
          if (g.stamp == step) continue;
          g.stamp = step;
          double height;
          g.visible = Above(g, p, &height);
          if (g.visible) visible.push_back(n);
        }
      }
      // Its horizon: the edges between seen and unseen faces, a cycle through distinct vertices.
      horizon.clear();
      for (std::uint32_t f : visible) {
        const Face& face = faces_[f];
        for (int k = 0; k < 3; ++k) {
          if (faces_[face.neighbour[k]].visible && faces_[face.neighbour[k]].stamp == step) {
            continue;
          }
          const std::uint32_t a = face.v[k];
          if (edge_from[a] != kNone) return std::nullopt;  // not a simple cycle: give up
          edge_from[a] = static_cast<std::uint32_t>(horizon.size());
          horizon.push_back({a, face.v[(k + 1) % 3], face.neighbour[k]});
        }
      }
      // A cone of new faces from the horizon to p, in the cycle's order.
      fresh.clear();
      std::uint32_t e = 0;
      for (std::size_t k = 0; k < horizon.size(); ++k) {
        if (e == kNone || (k > 0 && e == 0)) return std::nullopt;  // not one cycle
        const Edge& edge = horizon[e];
        const std::uint32_t f = AddFace(edge.a, edge.b, p);
        faces_[f].neighbour[0] = edge.beyond;
        Face& beyond = faces_[edge.beyond];
        for (int j = 0; j < 3; ++j) {
          if (beyond.v[j] == edge.b && beyond.v[(j + 1) % 3] == edge.a) beyond.neighbour[j] = f;
        }
        fresh.push_back(f);
        e = edge_from[edge.b];
      }
      for (const Edge& edge : horizon) edge_from[edge.a] = kNone;
      if (e != 0) return std::nullopt;
      for (std::size_t k = 0; k < fresh.size(); ++k) {
        const std::uint32_t f = fresh[k], g = fresh[(k + 1) % fresh.size()];
        faces_[f].neighbour[1] = g;  // (b, p) of one is (p, b) of the next
        faces_[g].neighbour[2] = f;
      }
      // The seen faces go; their outside points go to the new faces they are above, or are
      // inside now.
      for (std::uint32_t f : visible) {
        Face& face = faces_[f];
        face.alive = false;
        for (std::uint32_t q = face.outside, after; q != kNone; q = after) {
          after = next_[q];
          if (q == p) continue;
          for (std::uint32_t g : fresh) {
            if (double height; Above(faces_[g], q, &height)) {
              AddOutside(faces_[g], q, height);
              break;
            }
          }
        }
      }
      for (std::uint32_t f : fresh) {
        if (faces_[f].outside != kNone) pending.push_back(f);
      }
    }
    return Mesh();
  }

 private:
  // Whether p is strictly above f, exactly: by its height in doubles (`height`, the signed
  // volume of f and p, doubled) where the height's rounding error bound decides, else by CGAL's
  // orientation predicate.
  bool Above(const Face& f, std::uint32_t p, double* height) const {
    const Eigen::Vector3d& q = xyz_[p];
    *height = f.normal.x() * (q.x() - f.origin.x()) + f.normal.y() * (q.y() - f.origin.y()) +
              f.normal.z() * (q.z() - f.origin.z());
    if (*height > error_bound_) return true;
    if (*height < -error_bound_) return false;
    return CGAL::orientation(P(f.v[0]), P(f.v[1]), P(f.v[2]), P(p)) == CGAL::POSITIVE;
  }

  Point P(std::uint32_t i) const { return Point(xyz_[i].x(), xyz_[i].y(), xyz_[i].z()); }

  std::uint32_t AddFace(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    Face f;
    f.v = {a, b, c};
    f.neighbour = {kNone, kNone, kNone};
    f.origin = xyz_[a];
    f.normal = (xyz_[b] - xyz_[a]).cross(xyz_[c] - xyz_[a]);
    faces_.push_back(std::move(f));
    return static_cast<std::uint32_t>(faces_.size() - 1);
  }

  void AddOutside(Face& f, std::uint32_t p, double height) {
    if (f.outside == kNone || height > f.farthest_height) {
      f.farthest = p;
      f.farthest_height = height;
    }
    next_[p] = f.outside;
    f.outside = p;
  }

  // The rounding error bound of Above's height: that of CGAL's static filter for orientation
  // (5.11e-15 times the largest coordinate differences' product), doubled, with the cloud's
  // extent along each axis for the differences. Infinite (always exact) where products of the
  // extents could leave the range of normal doubles.
  void SetErrorBound() {
    Eigen::Vector3d lo = xyz_[0], hi = xyz_[0];
    for (const auto& p : xyz_) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const Eigen::Vector3d extent = hi - lo;
    error_bound_ = std::numeric_limits<double>::infinity();
    if (extent.minCoeff() > 1e-90 && extent.maxCoeff() < 1e90) {
      error_bound_ = 1.0221e-14 * extent.x() * extent.y() * extent.z();
    }
  }

  // The first tetrahedron, from extreme points, and every other point in the outside set of the
  // first of its faces it is above. False when the points span no volume.
  bool Simplex() {
    const std::size_t n = xyz_.size();
    if (n < 4) return false;
    SetErrorBound();
    // The least point (x, then y, then z) and the one farthest from it are extreme points.
    std::uint32_t a = 0;
    for (std::uint32_t i = 1; i < n; ++i) {
      const Eigen::Vector3d &u = xyz_[i], &w = xyz_[a];
      if (std::make_tuple(u.x(), u.y(), u.z()) < std::make_tuple(w.x(), w.y(), w.z())) a = i;
    }
    auto farthest = [&](auto&& measure) {
      std::uint32_t best = 0;
      double best_value = -1;
      for (std::uint32_t i = 0; i < n; ++i) {
        const double v = measure(xyz_[i]);
        if (v > best_value) best = i, best_value = v;
      }
      return best;
    };
    std::uint32_t b =
        farthest([&](const Eigen::Vector3d& p) { return (p - xyz_[a]).squaredNorm(); });
    if (xyz_[a] == xyz_[b]) return false;
    const Eigen::Vector3d ab = xyz_[b] - xyz_[a];
    std::uint32_t c =
        farthest([&](const Eigen::Vector3d& p) { return (p - xyz_[a]).cross(ab).squaredNorm(); });
    if (CGAL::collinear(P(a), P(b), P(c))) {
      c = 0;
      while (c < n && CGAL::collinear(P(a), P(b), P(c))) ++c;
      if (c == n) return false;
    }
    const Eigen::Vector3d normal = ab.cross(xyz_[c] - xyz_[a]);
    std::uint32_t d =
        farthest([&](const Eigen::Vector3d& p) { return std::abs(normal.dot(p - xyz_[a])); });
    CGAL::Orientation o = CGAL::orientation(P(a), P(b), P(c), P(d));
    if (o == CGAL::COPLANAR) {
      d = 0;
      while (d < n && (o = CGAL::orientation(P(a), P(b), P(c), P(d))) == CGAL::COPLANAR) {
        ++d;
      }
      if (d == n) return false;
    }
    if (o == CGAL::NEGATIVE) std::swap(b, c);  // now d is above (a, b, c): that face looks in
    const std::uint32_t f0 = AddFace(a, c, b), f1 = AddFace(a, b, d), f2 = AddFace(b, c, d),
                        f3 = AddFace(c, a, d);
    // Across each face's edges (v0 v1, v1 v2, v2 v0).
    faces_[f0].neighbour = {f3, f2, f1};
    faces_[f1].neighbour = {f0, f2, f3};
    faces_[f2].neighbour = {f0, f3, f1};
    faces_[f3].neighbour = {f0, f1, f2};
    for (std::uint32_t i = 0; i < n; ++i) {
      if (i == a || i == b || i == c || i == d) continue;
      for (std::uint32_t f : {f0, f1, f2, f3}) {
        if (double height; Above(faces_[f], i, &height)) {
          AddOutside(faces_[f], i, height);
          break;
        }
      }
    }
    return true;
  }

  // The live faces over the vertices they use; nullopt unless it is a closed triangulated
  // sphere (V - E + F = 2), which a consistent run always gives.
  std::optional<TriangleMesh> Mesh() const {
    TriangleMesh out;
    std::vector<std::uint32_t> index(xyz_.size(), kNone);
    for (const Face& f : faces_) {
      if (!f.alive) continue;
      std::array<std::uint32_t, 3> t;
      for (int k = 0; k < 3; ++k) {
        std::uint32_t& at = index[f.v[k]];
        if (at == kNone) {
          at = static_cast<std::uint32_t>(out.vertices.size());
          out.vertices.push_back(xyz_[f.v[k]]);
        }
        t[k] = at;
      }
      out.triangles.push_back(t);
    }
    if (2 * out.vertices.size() != out.triangles.size() + 4) return std::nullopt;
    return out;
  }

  const std::vector<Eigen::Vector3d>& xyz_;
  std::vector<std::uint32_t> next_;  // after each point, the next in its face's outside list
  std::vector<Face> faces_;
  double error_bound_ = std::numeric_limits<double>::infinity();
};

}  // namespace

std::optional<TriangleMesh> QuickhullMesh(const std::vector<Eigen::Vector3d>& points) {
  return Quickhull(points).Run();
}

TriangleMesh ConvexHullMesh(const std::vector<Eigen::Vector3d>& points) {
  if (auto mesh = QuickhullMesh(points)) return *std::move(mesh);
  return CgalConvexHullMesh(points);
}

}  // namespace qstrr::geometry::internal
