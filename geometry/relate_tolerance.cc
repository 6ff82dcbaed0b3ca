// CGAL translation unit: Relate with a tolerance eps > 0 (docs/rcc8.md, "Tolerance"). Distances
// are floating point; inside tests use exact predicates (Epick).
#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/box_intersection_d.h>

#include <cmath>
#include <exception>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "geometry/internal/cgal_mesh.h"
#include "geometry/internal/relate_internal.h"
#include "geometry/internal/triangle_distance.h"

namespace qstrr::geometry::internal {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using Primitive = CGAL::AABB_face_graph_triangle_primitive<Mesh>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;
using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 3, std::uint32_t>;

Tri TriangleOf(const TriangleMesh& m, std::uint32_t f) {
  const auto& t = m.triangles[f];
  return Tri{m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]};
}

std::vector<Box> InflatedBoxes(const TriangleMesh& m, const Aabb& region, double pad) {
  std::vector<Box> boxes;
  for (std::uint32_t f = 0; f < m.triangles.size(); ++f) {
    Aabb b;
    for (std::uint32_t v : m.triangles[f]) b.Extend(m.vertices[v]);
    b = b.Inflated(pad);
    if (!b.Intersects(region)) continue;
    double lo[3] = {b.min.x(), b.min.y(), b.min.z()};
    double hi[3] = {b.max.x(), b.max.y(), b.max.z()};
    boxes.emplace_back(lo, hi, f);
  }
  return boxes;
}

// One side of the pair, with what the tolerant classification needs of it.
class Side {
 public:
  explicit Side(const Surface& s) : surface_(s), mesh_(ToSurfaceMesh<Point>(*s.mesh)) {
    tree_.emplace(faces(mesh_).first, faces(mesh_).second, mesh_);
    tree_->accelerate_distance_queries();
    inside_.emplace(*tree_);
  }

  double Distance(const Eigen::Vector3d& p) const {
    return std::sqrt(tree_->squared_distance(Point(p.x(), p.y(), p.z())));
  }
  bool Inside(const Eigen::Vector3d& p) const {
    return (*inside_)(Point(p.x(), p.y(), p.z())) == CGAL::ON_BOUNDED_SIDE;
  }
  const Surface& surface() const { return surface_; }

 private:
  const Surface& surface_;
  Mesh mesh_;
  std::optional<Tree> tree_;
  std::optional<CGAL::Side_of_triangle_mesh<Mesh, K, CGAL::Default, Tree>> inside_;
};

struct SampleClasses {
  bool in = false;        // a sample deeper than eps inside the other solid
  bool out = false;       // a sample farther than eps outside it
  bool on_alike = false;  // a sample on the other's surface with both solids deeper than eps behind
  // A sample on the other's surface with its own solid deeper than eps behind it and the other
  // farther than eps outside there: the solids lie on opposite sides of the shared surface (a
  // solid filling another's cavity), so this one is not a part of the other.
  bool on_opposite = false;
};

// Samples of every triangle of `s` near `other`: its vertices, edge midpoints, centroid and the
// centroids of its four midpoint sub-triangles. Samples farther than eps from the other's box
// are outside without a query.
SampleClasses ClassifySamples(const Side& s, const Side& other, double eps) {
  SampleClasses c;
  const TriangleMesh& m = *s.surface().mesh;
  const Aabb near = other.surface().bounds.Inflated(eps);
  // `normal`: the unit normal of the sample's triangle, or null for a vertex.
  auto classify = [&](const Eigen::Vector3d& p, const Eigen::Vector3d* normal) {
    if (!near.Intersects(Aabb{p, p})) {
      c.out = true;
      return;
    }
    if (other.Distance(p) <= eps) {
      // Where the surfaces coincide within eps, the interiors overlap if a point 2 eps behind
      // the sample lies deeper than eps inside both solids (a shared face of equal parts), not
      // if only a sliver narrower than eps is common (faces touching within eps).
      if (normal != nullptr && (!c.on_alike || !c.on_opposite)) {
        const Eigen::Vector3d probe = p - 2 * eps * *normal;
        // The probe proves a ball of radius eps inside this solid, and inside the other too
        // (alike) or outside it (opposite).
        if (s.Inside(probe) && s.Distance(probe) > eps && other.Distance(probe) > eps) {
          (other.Inside(probe) ? c.on_alike : c.on_opposite) = true;
        }
      }
      return;
    }
    (other.Inside(p) ? c.in : c.out) = true;
  };
  for (const auto& v : m.vertices) {
    classify(v, nullptr);
    if (c.in && c.out) return c;
  }
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d& a = m.vertices[t[0]];
    const Eigen::Vector3d& b = m.vertices[t[1]];
    const Eigen::Vector3d& d = m.vertices[t[2]];
    const Eigen::Vector3d ab = (a + b) / 2, bd = (b + d) / 2, da = (d + a) / 2;
    const Eigen::Vector3d normal = (b - a).cross(d - a).normalized();
    for (const Eigen::Vector3d& p :
         {ab, bd, da, Eigen::Vector3d((a + b + d) / 3), Eigen::Vector3d((a + ab + da) / 3),
          Eigen::Vector3d((b + bd + ab) / 3), Eigen::Vector3d((d + da + bd) / 3)}) {
      classify(p, &normal);
    }
    if (c.in && c.out && c.on_alike) return c;
  }
  return c;
}

}  // namespace

absl::StatusOr<Rcc8> RelateWithTolerance(const Surface& a, const Surface& b, double eps) {
  try {
    // Pairs of triangles within eps of each other: their distance, and whether they cross
    // deeper than eps.
    const Aabb common{a.bounds.min.cwiseMax(b.bounds.min).array() - eps,
                      a.bounds.max.cwiseMin(b.bounds.max).array() + eps};
    std::vector<Box> boxes_a = InflatedBoxes(*a.mesh, common, eps / 2);
    std::vector<Box> boxes_b = InflatedBoxes(*b.mesh, common, eps / 2);
    bool near = false, crossing = false;
    const double eps2 = eps * eps;
    CGAL::box_intersection_d(boxes_a.begin(), boxes_a.end(), boxes_b.begin(), boxes_b.end(),
                             [&](const Box& x, const Box& y) {
                               if (crossing) return;
                               const Tri s = TriangleOf(*a.mesh, x.info());
                               const Tri t = TriangleOf(*b.mesh, y.info());
                               if (CrossingDepth(s, t) > eps) {
                                 crossing = true;
                               } else if (!near && TriangleDistanceSquared(s, t) <= eps2) {
                                 near = true;
                               }
                             });
    if (crossing) return Rcc8::kPO;
    const Side sa(a), sb(b);
    if (!near) {
      // The surfaces are more than eps apart: each component is inside or outside the other.
      auto all = [](const Side& s, const Side& other, bool inside) {
        for (std::uint32_t v : *s.surface().component_vertices) {
          if (other.Inside(s.surface().mesh->vertices[v]) != inside) return false;
        }
        return true;
      };
      const bool a_out = all(sa, sb, false), b_out = all(sb, sa, false);
      if (a_out && b_out) return Rcc8::kDC;
      if (b_out && all(sa, sb, true)) return Rcc8::kNTPP;
      if (a_out && all(sb, sa, true)) return Rcc8::kNTPPi;
      return Rcc8::kPO;
    }
    const SampleClasses ca = ClassifySamples(sa, sb, eps);
    const SampleClasses cb = ClassifySamples(sb, sa, eps);
    // A is part of B: no sample of A outside B, none of B inside A, and where the surfaces
    // coincide A's interior lies in B's (not in a cavity of B that A fills).
    const bool a_in_b = !ca.out && !cb.in && !ca.on_opposite;
    const bool b_in_a = !cb.out && !ca.in && !cb.on_opposite;
    if (a_in_b && b_in_a) return Rcc8::kEQ;
    if (a_in_b) return Rcc8::kTPP;
    if (b_in_a) return Rcc8::kTPPi;
    if (!ca.in && !cb.in && !ca.on_alike && !cb.on_alike) return Rcc8::kEC;
    return Rcc8::kPO;
  } catch (const std::exception& e) {
    return absl::InternalError(absl::StrCat("relate: CGAL failed: ", e.what()));
  }
}

}  // namespace qstrr::geometry::internal
