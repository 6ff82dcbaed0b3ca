// Repairs of closed meshes that SolidFromMesh (geometry/shapes.h) refuses, for the defects that
// can be mended without guessing at the shape: what IFC triangulators (IFC++'s Carve) and
// modelling tools leave in the meshes of building elements.
//
// - Cracks: the same position written as several vertices, so that faces which meet there are
//   not joined. The vertices at one position (exactly) are welded into one.
// - Duplicated faces: a triangle listed twice in one orientation keeps one copy. A triangle in
//   both orientations is where two bodies of one element are glued face to face (a stair's
//   handrail swept in two pieces): both copies are removed, which joins the bodies there.
// - Pinches and stray windings: where faces meet only at a vertex or along an edge of three or
//   more faces, the vertices are split (CGAL's orient_polygon_soup), and faces are turned to
//   agree with their neighbours.
// - Slivers: triangles with an edge no longer than `sliver_height` (two vertices a rounding error
//   apart), or whose apex lies within `sliver_height` of their longest edge: where a triangulator
//   left a vertex on (or a rounding error off) another edge of the same face, a T-junction closed
//   by a zero-area triangle. A cap is removed by flipping its longest edge, which moves no vertex;
//   a needle by collapsing its short edge, which moves a vertex by at most `sliver_height` (CGAL's
//   remove_almost_degenerate_faces).
// - Assemblies: an element made of several closed bodies that touch or overlap (a window's frame,
//   sashes and panes; a door and its handle) becomes their union, a boolean union with exact
//   constructions (CGAL's corefinement), one body after another, each union's slivers removed
//   while it is exact and the union rounded to doubles before the next.
//
// The result is deterministic for a given input mesh (vertex and face order included). It is not
// validated here: the caller gives it to SolidFromMesh, which says what is still wrong.
#ifndef QSTRR_GEOMETRY_MESH_REPAIR_H_
#define QSTRR_GEOMETRY_MESH_REPAIR_H_

#include <string>

#include "absl/status/statusor.h"
#include "geometry/mesh.h"

namespace qstrr::geometry {

struct MeshRepairOptions {
  // Metres: how far a sliver's removal may move the surface (see above). Keep it far below the
  // sizes that matter (a micrometre for buildings) and far above the rounding errors of the
  // coordinates.
  double sliver_height = 1e-6;
};

// What RepairMesh changed, in counts; all zero when it changed nothing.
struct MeshRepairLog {
  int welded_vertices = 0;          // vertices merged into another at the same position
  int removed_duplicate_faces = 0;  // second copies of a triangle in the same orientation
  int removed_glued_faces = 0;      // triangles present in both orientations (both copies)
  int split_vertices = 0;           // copies made where faces met only at a vertex or edge
  int reoriented_faces = 0;         // faces turned to agree with their neighbours
  int removed_slivers = 0;     // slivers of the input removed (those of unions are not counted)
  int united_bodies = 0;       // closed bodies that touch or overlap others, united
  int bodies_after_union = 0;  // the components their unions make

  bool Empty() const;
  // One phrase per nonzero count, in the order above: "removed 4 slivers, united 7 bodies
  // into 1".
  std::string ToString() const;
};

struct RepairedMesh {
  TriangleMesh mesh;
  MeshRepairLog log;
};

// The repairs above, in that order, on a copy of `mesh`.
// \pre indices in range, coordinates finite (SolidFromMesh's first checks).
// Errors (INVALID_ARGUMENT, saying which body, counted as FacesByComponent orders them): a body
// to be united is open or self-intersecting; the union of a body with those it meets is not
// 2-manifold (they touch along an edge or at a vertex only), or the union it is to join
// self-intersects once rounded where it meets it (elsewhere, SolidFromMesh finds it). INTERNAL
// for a failure inside CGAL.
absl::StatusOr<RepairedMesh> RepairMesh(const TriangleMesh& mesh,
                                        const MeshRepairOptions& options = {});

}  // namespace qstrr::geometry

#endif  // QSTRR_GEOMETRY_MESH_REPAIR_H_
