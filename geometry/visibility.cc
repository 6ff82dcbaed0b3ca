// CGAL translation unit: VisibleVolume (visibility.h).
#include "geometry/visibility.h"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "geometry/internal/cgal_mesh.h"
#include "geometry/internal/cgal_ops.h"
#include "geometry/internal/exact_mesh.h"
#include "geometry/internal/slivers.h"
#include "geometry/shapes.h"

namespace qstrr::geometry {
namespace {

using internal::EK;
using internal::EMesh;
namespace PMP = CGAL::Polygon_mesh_processing;

EMesh ToExact(const TriangleMesh& m) {
  return internal::ToExactMesh(m, internal::SoupTriangles(m));
}

// The convex hull of `points` and of their projections from `center` to distance `reach`: the
// shadow of what they span. nullopt when it has no volume (a face seen edge-on).
std::optional<TriangleMesh> Shadow(const std::vector<Eigen::Vector3d>& points,
                                   const Eigen::Vector3d& center, double reach) {
  std::vector<Eigen::Vector3d> hull = points;
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3d d = p - center;
    const double n = d.norm();
    if (!(n > 0)) return std::nullopt;  // a vertex at the centre: no direction to cast it
    hull.push_back(center + d * (reach / n));
  }
  if (internal::AllCoplanar(hull)) return std::nullopt;
  return internal::ConvexHullMesh(hull);
}

// The rounded mesh's faces a rounding error from flat removed (edge flips and collapses that move
// nothing by more than `height`), in doubles.
TriangleMesh WithoutSlivers(const TriangleMesh& m, double height) {
  using IK = CGAL::Exact_predicates_inexact_constructions_kernel;
  using IMesh = CGAL::Surface_mesh<IK::Point_3>;
  IMesh sm = internal::ToSurfaceMesh<IK::Point_3>(m);
  internal::RemoveSlivers<IK>(sm, height);
  return internal::FromSurfaceMesh(sm, [](double x) { return x; });
}

// VisibleVolume with the shadows' far points at `far` times the range space's reach.
absl::StatusOr<std::optional<Solid>> VisibleVolumeAt(const Solid& range_space,
                                                     const Eigen::Vector3d& center,
                                                     const std::vector<const Solid*>& occluders,
                                                     VisibilityStats& s, double far) {
  // Far enough that every shadow reaches past the range space: the hull of the far points cuts
  // below their distance between two of them (by the cosine of half the angle they make at the
  // centre), so they go far beyond it: thousands of times the range space's reach.
  double reach = 0;
  for (const auto& v : range_space.mesh().vertices) reach = std::max(reach, (v - center).norm());
  reach = far * (reach + 1);
  std::vector<TriangleMesh> shadows;
  for (const Solid* o : occluders) {
    if (!o->bounds().Intersects(range_space.bounds())) continue;
    ++s.occluders_near;
    const TriangleMesh& m = o->mesh();
    if (o->convex()) {
      if (auto shadow = Shadow(m.vertices, center, reach)) shadows.push_back(*std::move(shadow));
      continue;
    }
    for (const auto& t : m.triangles) {
      const Eigen::Vector3d& a = m.vertices[t[0]];
      const Eigen::Vector3d& b = m.vertices[t[1]];
      const Eigen::Vector3d& c = m.vertices[t[2]];
      // Faces turned away from the centre (or edge-on) hide nothing a front face does not.
      if ((b - a).cross(c - a).dot(a - center) >= 0) continue;
      if (auto shadow = Shadow({a, b, c}, center, reach)) shadows.push_back(*std::move(shadow));
    }
  }
  if (shadows.empty()) return std::optional<Solid>(range_space);
  try {
    EMesh visible = ToExact(range_space.mesh());
    for (const TriangleMesh& shadow : shadows) {
      if (visible.is_empty()) break;
      EMesh cut = ToExact(shadow);
      EMesh result;
      if (!PMP::corefine_and_compute_difference(visible, cut, result)) {
        return absl::InvalidArgumentError(
            "the visible volume is not 2-manifold: it pinches to an edge or a vertex between "
            "two shadows");
      }
      visible = std::move(result);
      ++s.shadows;
    }
    if (visible.number_of_faces() == 0) return std::optional<Solid>();
    // Where shadows meet, the corefinement leaves triangles a rounding error thin, which the
    // rounding would fold: removed while exact.
    internal::RemoveSlivers<EK>(visible, 1e-9 * (reach + 1));
    TriangleMesh rounded = internal::ToDoubles(visible);
    auto solid = SolidFromMesh(rounded);
    if (!solid.ok()) {
      // The rounding may still leave a face flat (a vertex on the line of the two others) or a
      // hair thin: removed in doubles, moving nothing by more than a tenth of a micrometre.
      auto again = SolidFromMesh(WithoutSlivers(rounded, 1e-7));
      if (again.ok()) solid = *std::move(again);
    }
    if (!solid.ok()) {
      return absl::InvalidArgumentError(
          absl::StrCat("the visible volume, rounded, is not a valid solid: ",
                       solid.status().message()));
    }
    return std::optional<Solid>(*std::move(solid));
  } catch (const std::exception& e) {
    return absl::InternalError(absl::StrCat("visible volume: CGAL failed: ", e.what()));
  }
}

}  // namespace

absl::StatusOr<std::optional<Solid>> VisibleVolume(const Solid& range_space,
                                                   const Eigen::Vector3d& center,
                                                   const std::vector<const Solid*>& occluders,
                                                   VisibilityStats* stats) {
  // Where two shadows' planes meet a hair apart, the rounded result can fold (a flat face, a
  // self-intersection) however it is mended: the shadows' far points placed elsewhere give
  // other planes through the same silhouettes (the same volume within the range space) whose
  // meetings are elsewhere too.
  absl::Status first;
  for (double far : {1e4, 3.7e4, 2.3e3}) {
    VisibilityStats local;
    auto visible = VisibleVolumeAt(range_space, center, occluders, local, far);
    if (stats != nullptr) *stats = local;
    if (visible.ok() || visible.status().code() != absl::StatusCode::kInvalidArgument) {
      return visible;
    }
    if (first.ok()) first = visible.status();
  }
  return first;
}

}  // namespace qstrr::geometry
