// The plain model that bim/ reads out of an IFC file: the spatial structure (project, site,
// building, storeys), the building elements and spaces with their triangulated shapes, and the
// relations between them as the file states them. No IFC++ or Carve type appears here, so the
// importer (clients/, a later step) sees only our own types.
//
// Frames and units: every mesh is in the BUILDING frame, the frame of the IfcBuilding's
// ObjectPlacement (x, y as the architect drew them, z up), in metres whatever length unit the
// file declares. The building's own placement is given in the SITE frame.
#ifndef QSTRR_BIM_IFC_MODEL_H_
#define QSTRR_BIM_IFC_MODEL_H_

#include <string>
#include <vector>

#include "geometry/mesh.h"
#include "geometry/pose.h"

namespace qstrr::bim {

// A named object of the file: its GlobalId (the 22-character IFC GUID) and its Name and LongName
// decoded to UTF-8 (empty where the file leaves them unset).
struct IfcObjectRef {
  std::string global_id;
  std::string name;
  std::string long_name;
};

struct IfcStorey {
  IfcObjectRef object;
  double elevation = 0;  // m, the storey's Elevation attribute (0 when the file leaves it unset)
};

// What the triangulated shape of an element is.
enum class IfcShell {
  kNone,    // no body geometry (or none that IFC++ could triangulate)
  kClosed,  // Carve's mesh is closed (every half-edge has its twin): bounds a volume
  kOpen,    // Carve's mesh has boundary edges: a surface that bounds no volume
};

struct IfcElement {
  IfcObjectRef object;
  std::string ifc_class;   // IFC++'s IFC4 class name: "IfcSpace", "IfcWallStandardCase", ...
  std::string storey_id;   // GlobalId of the storey it is in (directly or through its parents), or ""
  geometry::TriangleMesh mesh;  // building frame, metres; outward where closed
  IfcShell shell = IfcShell::kNone;
  // Our own check of `mesh`: every edge shared by exactly two triangles in opposite directions.
  // Stricter than kClosed: a Carve face that passes a vertex twice (where an opening was cut
  // into a wall) triangulates into a closed but not edge-manifold mesh.
  bool edge_manifold = false;
  std::string geometry_error;  // what IFC++ reported while triangulating it, or ""
};

// IfcRelContainedInSpatialStructure: elements placed in a spatial structure (usually a storey).
struct IfcContainment {
  std::string structure_id;
  std::vector<std::string> element_ids;
};
// IfcRelAggregates: a whole made of parts (project > site > building > storeys > spaces, or a
// roof of slabs).
struct IfcAggregation {
  std::string whole_id;
  std::vector<std::string> part_ids;
};
// IfcRelVoidsElement: an opening cut into a building element (a wall).
struct IfcVoids {
  std::string element_id;
  std::string opening_id;
};
// IfcRelFillsElement: a door or window that fills an opening.
struct IfcFills {
  std::string opening_id;
  std::string element_id;
};
// IfcRelSpaceBoundary: a space bounded by an element (wall, slab, door, ...).
struct IfcSpaceBoundary {
  std::string global_id;
  std::string space_id;
  std::string element_id;  // "" for a virtual boundary without an element
  bool physical = true;    // PhysicalOrVirtualBoundary is PHYSICAL (or unset)
  bool external = false;   // InternalOrExternalBoundary is EXTERNAL
};

struct IfcModel {
  std::string schema;  // FILE_SCHEMA as the file states it: "IFC2X3", "IFC4", ...
  IfcObjectRef project;
  IfcObjectRef site;
  IfcObjectRef building;
  // Where the building frame is in the site frame (identity when the file has no site).
  geometry::Pose building_in_site;
  double length_unit_in_metres = 1;  // the file's length unit (0.001 for a file in millimetres)

  std::vector<IfcStorey> storeys;  // by elevation, lowest first
  std::vector<IfcElement> elements;  // in the order of the file

  std::vector<IfcContainment> containments;
  std::vector<IfcAggregation> aggregations;
  std::vector<IfcVoids> voids;
  std::vector<IfcFills> fills;
  std::vector<IfcSpaceBoundary> space_boundaries;
};

}  // namespace qstrr::bim

#endif  // QSTRR_BIM_IFC_MODEL_H_
