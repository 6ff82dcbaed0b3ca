// What importing an IFC model into qstrr writes: the model read by ReadIfc (bim/ifc_model.h)
// turned into the entities and relation assertions of one building, all to be created in one
// transaction (CreateEntities with relations), and a report of what was done and found.
//
// Mapping (docs/bim.md): IfcBuilding -> the Building `building_id`; IfcBuildingStorey ->
// Storey; IfcSpace -> Room; IfcWall(StandardCase) -> Wall; IfcSlab -> Floor; IfcRoof -> Roof;
// IfcDoor -> Door; IfcWindow -> Window; IfcStair(Flight) -> Stairs; IfcColumn -> Pillar;
// IfcBeam -> Beam; IfcFurnishingElement -> Furniture; IfcVirtualElement (a virtual space
// boundary: an opening between two spaces without a door) -> Opening, without a shape. Other classes (openings included) are
// counted in the report, not imported. Each imported entity's id is `<building_id>:<GlobalId>`
// with the GlobalId's '$' written '.', so the GlobalId is kept (ExternalId gives it back) and a
// re-import of the building finds the same ids.
//
// Shapes are the IFC geometry in building coordinates, checked as qstrrd checks a mesh. A closed
// mesh that fails the check is repaired where that can be done soundly (geometry/mesh_repair.h:
// slivers at T-junctions, glued and duplicated faces, the bodies of an assembly united) and kept
// if the repaired mesh passes. An element whose mesh is an open shell, or fails the check and
// its repair, gets the convex hull of its points instead. The report names each repaired and
// each hulled element and says why; never silently. Storeys get a box: the building's plan
// extent, from the storey's elevation to the next one's (the top one to the highest point).
//
// Relations (source "ifc"), semantic ones where IFC's are (the spatial structure is not RCC-8:
// a storey's slab may reach below its elevation): contained_in for
// IfcRelContainedInSpatialStructure and for IfcRelAggregates of a spatial whole (building,
// storey, space), component_of for IfcRelAggregates of an element (a roof of slabs);
// connected_via_joint between a door or window and the wall whose opening it fills, and for a
// door free_rotation_around_axis to that wall (an attachment: a hinge about a vertical axis
// through the door's jamb at the lower end of its plane's extent; the door's shape is then in
// the hinge's frame, which the attachment's offset places); bounded_by for each
// IfcRelSpaceBoundary with an imported element, whose RCC-8 computed from the two shapes is in
// the report (a space and what bounds it should be EC; the others are listed as mismatches).
#ifndef QSTRR_BIM_IMPORT_PLAN_H_
#define QSTRR_BIM_IMPORT_PLAN_H_

#include <map>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "bim/ifc_model.h"
#include "ontology/instance.h"

namespace qstrr::bim {

struct ImportReport {
  std::map<std::string, int> entities_by_concept;
  std::map<std::string, int> skipped_by_class;  // IFC classes not imported
  struct Hull {
    std::string entity_id;
    std::string reason;  // "open shell", or what the mesh check and the repair said
  };
  std::vector<Hull> hulls;
  struct Repair {
    std::string entity_id;
    std::string problem;  // what the mesh check said of the mesh as read
    std::string repairs;  // what was done (MeshRepairLog::ToString)
  };
  std::vector<Repair> repaired;            // meshes kept after a repair
  std::vector<std::string> without_shape;  // entity ids: no geometry to take
  int hinges = 0;                          // doors attached to their walls by a hinge
  std::vector<std::string> unhinged;       // doors in a wall, not hinged (a shape missing)
  int relations = 0;
  struct Boundary {
    std::string space_id, element_id, relation;  // the RCC-8 computed from the shapes
  };
  int boundaries_checked = 0;
  std::vector<Boundary> boundary_mismatches;  // not EC
};

struct ImportPlan {
  std::vector<ontology::Entity> entities;  // the Building first
  // Without ids and valid intervals: the caller sets when they hold.
  std::vector<ontology::RelationAssertion> relations;
  ImportReport report;
};

// The entity id of an IFC object imported into `building_id`.
std::string EntityIdOf(const std::string& building_id, const std::string& global_id);
// The GlobalId an entity id of EntityIdOf holds, or "" for another id.
std::string ExternalId(const std::string& building_id, const std::string& entity_id);

// The plan for `model` as building `building_id` (a valid entity id of at most 100 bytes:
// INVALID_ARGUMENT otherwise).
absl::StatusOr<ImportPlan> PlanImport(const IfcModel& model, const std::string& building_id);

}  // namespace qstrr::bim

#endif  // QSTRR_BIM_IMPORT_PLAN_H_
