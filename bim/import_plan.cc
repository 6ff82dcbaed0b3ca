#include "bim/import_plan.h"

#include <algorithm>
#include <optional>
#include <set>
#include <tuple>
#include <utility>

#include "absl/container/flat_hash_map.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_replace.h"
#include "geometry/mesh_repair.h"
#include "geometry/rcc8.h"
#include "geometry/relate.h"
#include "geometry/shapes.h"
#include "ontology/validate.h"

namespace qstrr::bim {
namespace {

constexpr double kBoundaryTolerance = 0.005;  // m: what a space and its wall may be apart

// The concept an IFC class is imported as, or nullptr for one that is not imported.
const char* ConceptOf(const std::string& ifc_class) {
  static const std::pair<const char*, const char*> kConcepts[] = {
      {"IfcSpace", "Room"},          {"IfcWall", "Wall"},
      {"IfcWallStandardCase", "Wall"}, {"IfcSlab", "Floor"},
      {"IfcRoof", "Roof"},           {"IfcDoor", "Door"},
      {"IfcWindow", "Window"},       {"IfcStair", "Stairs"},
      {"IfcStairFlight", "Stairs"},  {"IfcColumn", "Pillar"},
      {"IfcBeam", "Beam"},           {"IfcFurnishingElement", "Furniture"},
      {"IfcVirtualElement", "Opening"},
  };
  for (const auto& [ifc, concept_name] : kConcepts) {
    if (ifc_class == ifc) return concept_name;
  }
  return nullptr;
}

std::string LabelOf(const IfcObjectRef& o) { return o.long_name.empty() ? o.name : o.long_name; }

ontology::MeshShape ToMeshShape(const geometry::TriangleMesh& mesh) {
  ontology::MeshShape out;
  out.vertices.reserve(mesh.vertices.size() * 3);
  for (const auto& v : mesh.vertices) out.vertices.insert(out.vertices.end(), {v.x(), v.y(), v.z()});
  out.indices.reserve(mesh.triangles.size() * 3);
  for (const auto& t : mesh.triangles) out.indices.insert(out.indices.end(), t.begin(), t.end());
  return out;
}

// The shape of an element and its solid (for the boundary checks): the mesh when it is closed
// and passes the check, or passes it once repaired, else the convex hull of its points (the
// report says which and why).
struct Shaped {
  ontology::Shape shape;
  std::optional<geometry::Solid> solid;
};
Shaped ShapeOf(const IfcElement& e, const std::string& id, ImportReport* report) {
  Shaped out;
  if (e.mesh.vertices.empty() || e.mesh.triangles.empty()) {
    report->without_shape.push_back(id);
    return out;
  }
  std::string reason = "open shell";
  auto keep = [&](geometry::Solid solid) {
    out.shape = ToMeshShape(solid.mesh());  // oriented outward, as qstrrd would store it
    out.solid = std::move(solid);
  };
  if (e.shell == IfcShell::kClosed) {
    auto solid = geometry::SolidFromMesh(e.mesh);
    if (solid.ok()) {
      keep(*std::move(solid));
      return out;
    }
    reason = std::string(solid.status().message());
    auto repaired = geometry::RepairMesh(e.mesh);
    if (!repaired.ok()) {
      absl::StrAppend(&reason, "; not repaired: ", repaired.status().message());
    } else if (auto again = geometry::SolidFromMesh(repaired->mesh); !again.ok()) {
      absl::StrAppend(&reason, "; still refused after the repair (", repaired->log.ToString(),
                      "): ", again.status().message());
    } else {
      report->repaired.push_back({id, reason, repaired->log.ToString()});
      keep(*std::move(again));
      return out;
    }
  }
  auto hull = geometry::MakeConvexHull(e.mesh.vertices);
  if (!hull.ok()) {
    report->without_shape.push_back(id);
    return out;
  }
  ontology::ConvexHullShape points;
  for (const auto& v : e.mesh.vertices) points.points.insert(points.points.end(), {v.x(), v.y(), v.z()});
  out.shape = std::move(points);
  out.solid = *std::move(hull);
  report->hulls.push_back({id, reason});
  return out;
}

// Where a door turns: a vertical axis through the jamb at the lower end of the door's longer
// horizontal extent (the door's plane), halfway through its thickness, at its sill. The side
// comes from the geometry alone: the file's OperationType (left or right hand) is not read.
ontology::Vec3 HingeOf(const geometry::Aabb& door) {
  const Eigen::Vector3d c = 0.5 * (door.min + door.max);
  if (door.max.x() - door.min.x() >= door.max.y() - door.min.y()) {
    return {door.min.x(), c.y(), door.min.z()};
  }
  return {c.x(), door.min.y(), door.min.z()};
}

// The points of a shape moved by -origin: the shape in a frame at `origin`.
void MoveToFrame(ontology::Shape* shape, const ontology::Vec3& origin) {
  auto shift = [&](std::vector<double>& xyz) {
    for (std::size_t i = 0; i + 2 < xyz.size(); i += 3) {
      xyz[i] -= origin.x;
      xyz[i + 1] -= origin.y;
      xyz[i + 2] -= origin.z;
    }
  };
  if (auto* m = std::get_if<ontology::MeshShape>(shape)) shift(m->vertices);
  if (auto* h = std::get_if<ontology::ConvexHullShape>(shape)) shift(h->points);
}

}  // namespace

std::string EntityIdOf(const std::string& building_id, const std::string& global_id) {
  return absl::StrCat(building_id, ":", absl::StrReplaceAll(global_id, {{"$", "."}}));
}

std::string ExternalId(const std::string& building_id, const std::string& entity_id) {
  const std::string prefix = building_id + ":";
  if (entity_id.size() <= prefix.size() || entity_id.compare(0, prefix.size(), prefix) != 0) {
    return "";
  }
  return absl::StrReplaceAll(entity_id.substr(prefix.size()), {{".", "$"}});
}

absl::StatusOr<ImportPlan> PlanImport(const IfcModel& model, const std::string& building_id) {
  if (auto s = ontology::ValidateId(building_id); !s.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("building id: ", s.message()));
  }
  if (building_id.size() > 100) {
    return absl::InvalidArgumentError(absl::StrCat(
        "building id: ", building_id.size(), " bytes, at most 100 (the imported entities' ids "
        "are '<building id>:<GlobalId>')"));
  }
  ImportPlan plan;
  ImportReport& report = plan.report;
  // The building, then its storeys, then the elements.
  ontology::Entity building;
  building.id = building_id;
  building.concept_name = ontology::kBuildingConcept;
  building.label = LabelOf(model.building);
  // Its placement on the site: where the file puts the building's frame, in which every shape
  // below is.
  const geometry::Pose& at = model.building_in_site;
  building.placement = ontology::Pose{
      {at.translation.x(), at.translation.y(), at.translation.z()},
      {at.rotation.w(), at.rotation.x(), at.rotation.y(), at.rotation.z()}};
  plan.entities.push_back(std::move(building));
  ++report.entities_by_concept[ontology::kBuildingConcept];
  // IFC object -> entity id, for the relations; the building's GlobalId names the Building.
  absl::flat_hash_map<std::string, std::string> id_of;
  if (!model.building.global_id.empty()) id_of[model.building.global_id] = building_id;

  geometry::Aabb extent;
  for (const IfcElement& e : model.elements) {
    for (const auto& v : e.mesh.vertices) extent.Extend(v);
  }
  for (std::size_t i = 0; i < model.storeys.size(); ++i) {
    const IfcStorey& s = model.storeys[i];
    ontology::Entity storey;
    storey.id = EntityIdOf(building_id, s.object.global_id);
    storey.concept_name = "Storey";
    storey.label = LabelOf(s.object);
    storey.building_id = building_id;
    const double top =
        i + 1 < model.storeys.size() ? model.storeys[i + 1].elevation : extent.max.z();
    if (!extent.Empty() && top > s.elevation) {
      storey.shape = ontology::BoxShape{{extent.min.x(), extent.min.y(), s.elevation},
                                        {extent.max.x(), extent.max.y(), top}};
    } else {
      report.without_shape.push_back(storey.id);
    }
    id_of[s.object.global_id] = storey.id;
    plan.entities.push_back(std::move(storey));
    ++report.entities_by_concept["Storey"];
  }
  absl::flat_hash_map<std::string, geometry::Solid> solid_of;  // by entity id
  absl::flat_hash_map<std::string, std::string> concept_of;   // by entity id
  for (const IfcElement& e : model.elements) {
    const char* concept_name = ConceptOf(e.ifc_class);
    if (concept_name == nullptr) {
      ++report.skipped_by_class[e.ifc_class];
      continue;
    }
    ontology::Entity entity;
    entity.id = EntityIdOf(building_id, e.object.global_id);
    entity.concept_name = concept_name;
    entity.label = LabelOf(e.object);
    entity.building_id = building_id;
    // A virtual element (an opening between two spaces) has no body: no shape, and none missed.
    const bool virtual_element = e.ifc_class == "IfcVirtualElement";
    if (virtual_element && entity.label.empty()) entity.label = "opening";
    Shaped shaped = virtual_element && e.mesh.triangles.empty() ? Shaped{}
                                                                 : ShapeOf(e, entity.id, &report);
    entity.shape = std::move(shaped.shape);
    if (shaped.solid) solid_of.emplace(entity.id, *std::move(shaped.solid));
    id_of[e.object.global_id] = entity.id;
    concept_of[entity.id] = concept_name;
    plan.entities.push_back(std::move(entity));
    ++report.entities_by_concept[concept_name];
  }

  std::set<std::tuple<std::string, std::string, std::string>> asserted;
  auto assert_relation = [&](const std::string& subject, const char* relation,
                             const std::string& object) {
    if (subject == object || !asserted.insert({subject, relation, object}).second) return;
    ontology::RelationAssertion a;
    a.subject_id = subject;
    a.relation = relation;
    a.object_id = object;
    a.source = "ifc";
    plan.relations.push_back(std::move(a));
  };
  auto imported = [&](const std::string& global_id) -> const std::string* {
    auto it = id_of.find(global_id);
    return it == id_of.end() ? nullptr : &it->second;
  };
  // The spatial structure and the assemblies are semantic relations, not RCC-8 ones: an element
  // of a storey may reach below its elevation (a ground slab) or into the storey above.
  auto spatial = [&](const std::string& id) {
    if (id == building_id) return true;
    auto c = concept_of.find(id);
    return c == concept_of.end() ? true : c->second == std::string("Room");  // storeys: no entry
  };
  for (const IfcAggregation& a : model.aggregations) {
    const std::string* whole = imported(a.whole_id);
    if (whole == nullptr) continue;
    const char* relation = spatial(*whole) ? "contained_in" : "component_of";
    for (const std::string& part : a.part_ids) {
      if (const std::string* p = imported(part)) assert_relation(*p, relation, *whole);
    }
  }
  for (const IfcContainment& c : model.containments) {
    const std::string* structure = imported(c.structure_id);
    if (structure == nullptr) continue;
    for (const std::string& element : c.element_ids) {
      if (const std::string* e = imported(element)) assert_relation(*e, "contained_in", *structure);
    }
  }
  // A door or window fills an opening that voids a wall; a door turns on a hinge in it.
  std::vector<std::pair<std::string, std::string>> hinged;  // door, wall
  absl::flat_hash_map<std::string, std::string> wall_of_opening;
  for (const IfcVoids& v : model.voids) wall_of_opening[v.opening_id] = v.element_id;
  for (const IfcFills& f : model.fills) {
    auto wall = wall_of_opening.find(f.opening_id);
    if (wall == wall_of_opening.end()) continue;
    const std::string* filler = imported(f.element_id);
    const std::string* w = imported(wall->second);
    if (filler != nullptr && w != nullptr) {
      assert_relation(*filler, "connected_via_joint", *w);
      if (concept_of[*filler] == std::string("Door")) hinged.emplace_back(*filler, *w);
    }
  }
  for (const IfcSpaceBoundary& b : model.space_boundaries) {
    const std::string* space = imported(b.space_id);
    const std::string* element = b.element_id.empty() ? nullptr : imported(b.element_id);
    if (space == nullptr || element == nullptr) continue;
    const bool fresh = !asserted.contains({*space, "bounded_by", *element});
    assert_relation(*space, "bounded_by", *element);
    auto s = solid_of.find(*space), e = solid_of.find(*element);
    if (!fresh || s == solid_of.end() || e == solid_of.end()) continue;
    auto r = geometry::Relate(s->second, e->second, {.tolerance = kBoundaryTolerance});
    ++report.boundaries_checked;
    const std::string relation = r.ok() ? std::string(geometry::Rcc8Name(*r))
                                        : absl::StrCat("error: ", r.status().message());
    if (!r.ok() || *r != geometry::Rcc8::kEC) {
      report.boundary_mismatches.push_back({*space, *element, relation});
    }
  }
  // The hinges, after the boundary checks (which take the shapes in building coordinates): the
  // door's shape goes into the hinge's frame, which the attachment's offset places on the wall.
  absl::flat_hash_map<std::string, ontology::Entity*> entity_of;
  for (ontology::Entity& e : plan.entities) entity_of[e.id] = &e;
  for (const auto& [door, wall] : hinged) {
    auto d = solid_of.find(door);
    if (d == solid_of.end() || !solid_of.contains(wall)) {
      report.unhinged.push_back(door);  // without a shape, nothing to turn
      continue;
    }
    const ontology::Vec3 hinge = HingeOf(d->second.bounds());
    ontology::RelationAssertion a;
    a.subject_id = door;
    a.relation = "free_rotation_around_axis";
    a.object_id = wall;
    a.source = "ifc";
    ontology::Attachment& at = a.attachment.emplace();
    at.offset = ontology::Pose{hinge, {}};
    at.axis = ontology::Vec3{0, 0, 1};
    plan.relations.push_back(std::move(a));
    MoveToFrame(&entity_of[door]->shape, hinge);
    ++report.hinges;
  }
  report.relations = static_cast<int>(plan.relations.size());
  return plan;
}

}  // namespace qstrr::bim
