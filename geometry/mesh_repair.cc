// CGAL translation unit for RepairMesh's local steps (Epick: exact predicates, no constructions):
// the polygon soup repairs, orientation and the removal of slivers. The union of bodies, which
// constructs new points, is in mesh_union.cc.
#include "geometry/mesh_repair.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <exception>
#include <string>
#include <utility>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "geometry/internal/cgal_ops.h"
#include "geometry/internal/cgal_mesh.h"
#include "geometry/internal/slivers.h"

namespace qstrr::geometry {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using Polygon = std::vector<std::size_t>;
namespace PMP = CGAL::Polygon_mesh_processing;

struct Soup {
  std::vector<Point> points;
  std::vector<Polygon> polygons;
};

Soup ToSoup(const TriangleMesh& mesh) {
  Soup s;
  s.points.reserve(mesh.vertices.size());
  for (const auto& v : mesh.vertices) s.points.emplace_back(v.x(), v.y(), v.z());
  s.polygons.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) s.polygons.push_back({t[0], t[1], t[2]});
  return s;
}

TriangleMesh ToTriangleMesh(const Soup& s) {
  TriangleMesh m;
  m.vertices.reserve(s.points.size());
  for (const Point& p : s.points) m.vertices.emplace_back(p.x(), p.y(), p.z());
  m.triangles.reserve(s.polygons.size());
  for (const Polygon& p : s.polygons) {
    m.triangles.push_back({static_cast<std::uint32_t>(p[0]), static_cast<std::uint32_t>(p[1]),
                           static_cast<std::uint32_t>(p[2])});
  }
  return m;
}

// Welding joins faces only where the mesh is open (a crack) or where a triangle has two vertices
// at one position; in a closed mesh, vertices at one position belong to bodies that touch there,
// and welding them would only pinch the bodies together.
bool NeedsWelding(const TriangleMesh& mesh) {
  absl::flat_hash_map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = t[k], b = t[(k + 1) % 3];
      if (mesh.vertices[a] == mesh.vertices[b]) return true;
      ++edges[{std::min(a, b), std::max(a, b)}];
    }
  }
  for (const auto& [edge, n] : edges) {
    if (n == 1) return true;
  }
  return false;
}

// Notes which polygons orient_polygon_soup reverses (it copies its visitor: a pointer).
struct ReversalVisitor : PMP::Default_orientation_visitor {
  std::vector<bool>* reversed;
  void polygon_orientation_reversed(std::size_t p) { (*reversed)[p] = !(*reversed)[p]; }
};

// The reversed faces, counted per component as the smaller share (a component turned inside out
// as a whole is not a repair: SolidFromMesh turns it outward).
int CountReoriented(const TriangleMesh& mesh, const std::vector<bool>& reversed) {
  int count = 0;
  for (const auto& faces : FacesByComponent(mesh)) {
    int turned = 0;
    for (std::uint32_t f : faces) turned += reversed[f];
    count += std::min<int>(turned, static_cast<int>(faces.size()) - turned);
  }
  return count;
}

}  // namespace

bool MeshRepairLog::Empty() const { return ToString().empty(); }

std::string MeshRepairLog::ToString() const {
  std::vector<std::string> parts;
  auto add = [&](int n, absl::string_view verb, absl::string_view one, absl::string_view many) {
    if (n > 0) parts.push_back(absl::StrCat(verb, " ", n, " ", n == 1 ? one : many));
  };
  add(welded_vertices, "welded", "vertex", "vertices");
  add(removed_duplicate_faces, "removed", "duplicate face", "duplicate faces");
  add(removed_glued_faces, "removed", "face glued to its reverse", "faces glued to their reverses");
  add(split_vertices, "split", "pinched vertex", "pinched vertices");
  add(reoriented_faces, "reoriented", "face", "faces");
  add(removed_slivers, "removed", "sliver", "slivers");
  if (united_bodies > 0) {
    parts.push_back(absl::StrCat("united ", united_bodies, " bodies into ", bodies_after_union));
  }
  return absl::StrJoin(parts, ", ");
}

absl::StatusOr<RepairedMesh> RepairMesh(const TriangleMesh& mesh,
                                        const MeshRepairOptions& options) {
  RepairedMesh out;
  MeshRepairLog& log = out.log;
  Soup soup = ToSoup(mesh);
  try {
    if (NeedsWelding(mesh)) {
      log.welded_vertices =
          static_cast<int>(PMP::merge_duplicate_points_in_polygon_soup(soup.points, soup.polygons));
      // A triangle two of whose vertices were welded is a segment now.
      std::erase_if(soup.polygons,
                    [](const Polygon& p) { return p[0] == p[1] || p[1] == p[2] || p[0] == p[2]; });
    }
    log.removed_duplicate_faces = static_cast<int>(PMP::merge_duplicate_polygons_in_polygon_soup(
        soup.points, soup.polygons, CGAL::parameters::require_same_orientation(true)));
    // What remains duplicated is a triangle in both orientations: the face where two bodies are
    // glued, inside their union.
    log.removed_glued_faces = static_cast<int>(PMP::merge_duplicate_polygons_in_polygon_soup(
        soup.points, soup.polygons,
        CGAL::parameters::require_same_orientation(false).erase_all_duplicates(true)));
    PMP::remove_isolated_points_in_polygon_soup(soup.points, soup.polygons);
    if (soup.polygons.empty()) {
      return absl::InvalidArgumentError("no face left after removing duplicated faces");
    }

    // Where faces meet only at a vertex, or three or more at an edge, orient_polygon_soup
    // splits the vertices (and says so by returning false); then it turns faces to agree.
    const std::size_t points_before = soup.points.size();
    std::vector<bool> reversed(soup.polygons.size(), false);
    ReversalVisitor visitor;
    visitor.reversed = &reversed;
    PMP::orient_polygon_soup(soup.points, soup.polygons, CGAL::parameters::visitor(visitor));
    log.split_vertices = static_cast<int>(soup.points.size() - points_before);
    log.reoriented_faces = CountReoriented(ToTriangleMesh(soup), reversed);

    Mesh sm;
    PMP::polygon_soup_to_polygon_mesh(soup.points, soup.polygons, sm);
    log.removed_slivers = internal::RemoveSlivers<K>(sm, options.sliver_height);
    // Back to our mesh, vertices in Surface_mesh order less those a collapse removed.
    out.mesh = internal::FromSurfaceMesh(sm, [](double x) { return x; });
  } catch (const std::exception& e) {
    return absl::InternalError(absl::StrCat("mesh repair failed in CGAL: ", e.what()));
  }

  // Bodies that touch or overlap: their union.
  auto united = internal::UniteTouchingBodies(out.mesh, options.sliver_height);
  if (!united.ok()) return united.status();
  log.united_bodies = united->bodies;
  log.bodies_after_union = united->bodies_after;
  out.mesh = std::move(united->mesh);
  return out;
}

}  // namespace qstrr::geometry
