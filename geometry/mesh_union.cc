// CGAL translation unit for the union of the bodies of an assembly (RepairMesh's last step):
// corefinement with exact constructions (Epeck), so that the union of bodies that touch face to
// face is exact until it is rounded to doubles; the checks of its inputs, which are doubles,
// with exact predicates only (Epick).
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "geometry/internal/cgal_ops.h"
#include "geometry/internal/exact_mesh.h"
#include "geometry/internal/slivers.h"

namespace qstrr::geometry::internal {
namespace {

using IK = CGAL::Exact_predicates_inexact_constructions_kernel;
using IPoint = IK::Point_3;
using IMesh = CGAL::Surface_mesh<IPoint>;
namespace PMP = CGAL::Polygon_mesh_processing;

// The faces `faces` of `mesh` as a mesh of their own.
TriangleMesh Body(const TriangleMesh& mesh, const std::vector<std::uint32_t>& faces) {
  TriangleMesh out;
  std::vector<std::int64_t> local(mesh.vertices.size(), -1);
  for (std::uint32_t f : faces) {
    std::array<std::uint32_t, 3> t;
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = mesh.triangles[f][k];
      if (local[v] < 0) {
        local[v] = static_cast<std::int64_t>(out.vertices.size());
        out.vertices.push_back(mesh.vertices[v]);
      }
      t[k] = static_cast<std::uint32_t>(local[v]);
    }
    out.triangles.push_back(t);
  }
  return out;
}

void Append(const TriangleMesh& part, TriangleMesh* out) {
  const std::uint32_t n = static_cast<std::uint32_t>(out->vertices.size());
  out->vertices.insert(out->vertices.end(), part.vertices.begin(), part.vertices.end());
  for (const auto& t : part.triangles) out->triangles.push_back({t[0] + n, t[1] + n, t[2] + n});
}

// `m` as an exact mesh with outward normals, or why it does not bound a volume (`what` names it).
// The tests run on the doubles with exact predicates (Epick): the same answers as on exact points,
// for a fraction of the cost. The test for self-intersections, which costs most, is left out
// where `self_intersection_tested` says the caller has it done otherwise.
absl::StatusOr<EMesh> ToBoundingMesh(const TriangleMesh& m, const std::string& what,
                                     bool self_intersection_tested = false) {
  std::vector<std::array<std::size_t, 3>> triangles = SoupTriangles(m);
  if (!PMP::is_polygon_soup_a_polygon_mesh(triangles)) {
    return absl::InvalidArgumentError(
        absl::StrCat(what, " is not 2-manifold (it touches itself at a vertex)"));
  }
  std::vector<IPoint> points;
  points.reserve(m.vertices.size());
  for (const auto& v : m.vertices) points.emplace_back(v.x(), v.y(), v.z());
  IMesh checked;
  PMP::polygon_soup_to_polygon_mesh(points, triangles, checked);
  if (!CGAL::is_closed(checked)) return absl::InvalidArgumentError(absl::StrCat(what, " is open"));
  if (!self_intersection_tested && PMP::does_self_intersect(checked)) {
    return absl::InvalidArgumentError(absl::StrCat(what, " is self-intersecting"));
  }
  if (!PMP::is_outward_oriented(checked)) {
    for (auto& t : triangles) std::swap(t[1], t[2]);
  }
  return ToExactMesh(m, triangles);
}

// The union of bodies `members` (indices into `bodies`), one body after another. Each union is
// rounded to doubles before the next: chained on exact points, CGAL 5.5's corefinement can spin
// without end (seen on the KIT house's front door after six of its fourteen bodies). Where the
// rounding makes a union touch itself, the next corefinement finds it among the faces near its
// intersection (throw_on_self_intersection), and the caller's SolidFromMesh anywhere else: no
// test of the whole union at each step. A body whose union with those before is not 2-manifold
// (it touches them along an edge or at a vertex only; corefinement reports the edges, the soup
// test the vertices) or self-intersects waits for a later pass: a body united since may fill the
// gap.
absl::StatusOr<TriangleMesh> Unite(const std::vector<TriangleMesh>& bodies,
                                   const std::vector<std::size_t>& members, double sliver_height) {
  std::vector<EMesh> exact(bodies.size());
  for (std::size_t b : members) {
    absl::StatusOr<EMesh> body = ToBoundingMesh(bodies[b], absl::StrCat("body ", b));
    if (!body.ok()) return body.status();
    exact[b] = *std::move(body);
  }
  TriangleMesh acc = bodies[members[0]];
  EMesh acc_exact = exact[members[0]];
  std::vector<std::size_t> pending(members.begin() + 1, members.end());
  std::string why;  // of the last union refused
  while (!pending.empty()) {
    std::vector<std::size_t> later;
    for (std::size_t b : pending) {
      // corefine_and_compute_union changes its inputs: copies.
      EMesh first = acc_exact, second = exact[b], result;
      bool manifold = false;
      try {
        manifold = PMP::corefine_and_compute_union(
            first, second, result, CGAL::parameters::throw_on_self_intersection(true));
      } catch (const PMP::Corefinement::Self_intersection_exception&) {
        why = "the union of the bodies before it, rounded, is self-intersecting";
        later.push_back(b);
        continue;
      }
      if (!manifold) {
        why = "the union is not 2-manifold (they touch along an edge)";
        later.push_back(b);
        continue;
      }
      // The union's new points are exact, and some lie a rounding error from a point of the
      // other body (the bodies' corners are a few ulps apart): a triangle between them is thin
      // enough for the rounding to fold it. Its slivers are removed while it is exact.
      RemoveSlivers<EK>(result, sliver_height);
      TriangleMesh rounded = ToDoubles(result);
      absl::StatusOr<EMesh> checked = ToBoundingMesh(rounded, "the union, rounded,", true);
      if (!checked.ok()) {
        why = std::string(checked.status().message());
        later.push_back(b);
        continue;
      }
      acc = std::move(rounded);
      acc_exact = *std::move(checked);
    }
    if (later.size() == pending.size()) {
      return absl::InvalidArgumentError(absl::StrCat(
          "body ", later.back(), " could not be united with the bodies it meets: ", why));
    }
    pending = std::move(later);
  }
  return acc;
}

}  // namespace

absl::StatusOr<UnitedBodies> UniteTouchingBodies(const TriangleMesh& mesh, double sliver_height) {
  UnitedBodies out;
  const std::vector<std::vector<std::uint32_t>> components = FacesByComponent(mesh);
  if (components.size() < 2) {
    out.mesh = mesh;
    return out;
  }
  std::vector<TriangleMesh> bodies;
  std::vector<Aabb> boxes;
  for (const auto& faces : components) {
    bodies.push_back(Body(mesh, faces));
    boxes.push_back(BoundingBox(bodies.back()));
  }
  // Groups of bodies joined by meeting boxes (union-find, the smallest index as the root so
  // that a group is placed where its first body was).
  std::vector<std::size_t> root(bodies.size());
  std::iota(root.begin(), root.end(), 0);
  auto find = [&](std::size_t i) {
    while (root[i] != i) i = root[i] = root[root[i]];
    return i;
  };
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    for (std::size_t j = i + 1; j < bodies.size(); ++j) {
      if (!boxes[i].Intersects(boxes[j])) continue;
      const std::size_t a = find(i), b = find(j);
      if (a != b) root[std::max(a, b)] = std::min(a, b);
    }
  }
  std::vector<std::vector<std::size_t>> groups(bodies.size());
  for (std::size_t i = 0; i < bodies.size(); ++i) groups[find(i)].push_back(i);
  try {
    for (const std::vector<std::size_t>& group : groups) {
      if (group.empty()) continue;
      if (group.size() == 1) {
        Append(bodies[group[0]], &out.mesh);
        continue;
      }
      absl::StatusOr<TriangleMesh> united = Unite(bodies, group, sliver_height);
      if (!united.ok()) return united.status();
      const std::size_t after = FacesByComponent(*united).size();
      if (after < group.size()) {
        out.bodies += static_cast<int>(group.size());
        out.bodies_after += static_cast<int>(after);
      }
      Append(*united, &out.mesh);
    }
  } catch (const std::exception& e) {
    return absl::InternalError(absl::StrCat("the union of the bodies failed in CGAL: ", e.what()));
  }
  return out;
}

}  // namespace qstrr::geometry::internal
