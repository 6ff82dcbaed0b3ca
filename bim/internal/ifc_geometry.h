// The geometry half of ReadIfc: IFC++'s GeometryConverter (Carve) run over a parsed model, its
// meshes triangulated and put into the building frame. Kept apart because its translation unit
// (bim/ifc_geometry.cc) is the costly one to compile; only bim/read_ifc.cc includes this.
#ifndef QSTRR_BIM_INTERNAL_IFC_GEOMETRY_H_
#define QSTRR_BIM_INTERNAL_IFC_GEOMETRY_H_

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "bim/ifc_model.h"
#include "geometry/mesh.h"
#include "geometry/pose.h"

class BuildingModel;  // IFC++

namespace qstrr::bim::internal {

struct ProductGeometry {
  geometry::TriangleMesh mesh;  // building frame, metres
  IfcShell shell = IfcShell::kNone;
  bool edge_manifold = false;  // IsClosedManifold(mesh)
  std::string error;  // IFC++'s messages about this product, or ""
};

struct ModelGeometry {
  std::map<int, ProductGeometry> by_entity_id;  // for the requested ids that have a body
  geometry::Pose building_in_site;
};

// Triangulates the products with the STEP ids `entity_ids` of `model` (parsed, inverse attributes
// resolved) and puts them into the frame of the IfcBuilding `building_id`; `site_id` is the
// IfcSite (-1 for none). Catches everything IFC++ and Carve throw (INTERNAL).
absl::StatusOr<ModelGeometry> TriangulateProducts(const std::shared_ptr<BuildingModel>& model,
                                                  const std::vector<int>& entity_ids,
                                                  int building_id, int site_id);

// Whether every edge of `mesh` is shared by exactly two triangles that use it in opposite
// directions (closed, consistently oriented, edge-manifold). Vertices are compared by index.
bool IsClosedManifold(const geometry::TriangleMesh& mesh);

}  // namespace qstrr::bim::internal

#endif  // QSTRR_BIM_INTERNAL_IFC_GEOMETRY_H_
