// ReadIfc: the file read by us (so that a missing or foreign file gets a clear error and IFC++'s
// file loader, which switches the process's locale to en_US.UTF-8 and reads nothing at all when
// that locale is not installed, is not used), parsed by IFC++'s ReaderSTEP from memory, walked
// for the objects and relations; the geometry comes from bim/ifc_geometry.cc.
#include "bim/read_ifc.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <exception>
#include <fstream>
#include <map>
#include <sstream>
#include <utility>

#include <ifcpp/IFC4/include/IfcBeam.h>
#include <ifcpp/IFC4/include/IfcBuilding.h>
#include <ifcpp/IFC4/include/IfcBuildingStorey.h>
#include <ifcpp/IFC4/include/IfcColumn.h>
#include <ifcpp/IFC4/include/IfcDoor.h>
#include <ifcpp/IFC4/include/IfcFurnishingElement.h>
#include <ifcpp/IFC4/include/IfcGloballyUniqueId.h>
#include <ifcpp/IFC4/include/IfcInternalOrExternalEnum.h>
#include <ifcpp/IFC4/include/IfcLabel.h>
#include <ifcpp/IFC4/include/IfcLengthMeasure.h>
#include <ifcpp/IFC4/include/IfcOpeningElement.h>
#include <ifcpp/IFC4/include/IfcPhysicalOrVirtualEnum.h>
#include <ifcpp/IFC4/include/IfcVirtualElement.h>
#include <ifcpp/IFC4/include/IfcProject.h>
#include <ifcpp/IFC4/include/IfcRelAggregates.h>
#include <ifcpp/IFC4/include/IfcRelContainedInSpatialStructure.h>
#include <ifcpp/IFC4/include/IfcRelFillsElement.h>
#include <ifcpp/IFC4/include/IfcRelSpaceBoundary.h>
#include <ifcpp/IFC4/include/IfcRelVoidsElement.h>
#include <ifcpp/IFC4/include/IfcRoof.h>
#include <ifcpp/IFC4/include/IfcSite.h>
#include <ifcpp/IFC4/include/IfcSlab.h>
#include <ifcpp/IFC4/include/IfcSpace.h>
#include <ifcpp/IFC4/include/IfcStair.h>
#include <ifcpp/IFC4/include/IfcWall.h>
#include <ifcpp/IFC4/include/IfcWindow.h>
#include <ifcpp/model/BuildingException.h>
#include <ifcpp/model/BuildingModel.h>
#include <ifcpp/model/UnitConverter.h>
#include <ifcpp/reader/ReaderSTEP.h>

#include "absl/status/status.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "bim/internal/ifc_geometry.h"
#include "bim/internal/step_text.h"

namespace qstrr::bim {
namespace {

using internal::DecodeStepEscapes;
using internal::WideToUtf8;

std::string Text(const std::wstring& w) { return WideToUtf8(DecodeStepEscapes(w)); }

std::string GlobalId(const shared_ptr<IfcRoot>& root) {
  return root && root->m_GlobalId ? Text(root->m_GlobalId->m_value) : std::string();
}
template <typename T>
std::string GlobalIdOf(const shared_ptr<T>& p) {
  return GlobalId(dynamic_pointer_cast<IfcRoot>(p));
}

IfcObjectRef ObjectRef(const shared_ptr<IfcRoot>& root) {
  IfcObjectRef ref;
  if (!root) return ref;
  ref.global_id = GlobalId(root);
  if (root->m_Name) ref.name = Text(root->m_Name->m_value);
  if (auto spatial = dynamic_pointer_cast<IfcSpatialElement>(root); spatial && spatial->m_LongName) {
    ref.long_name = Text(spatial->m_LongName->m_value);
  }
  return ref;
}

bool IsImportedElement(const shared_ptr<BuildingEntity>& e) {
  return dynamic_pointer_cast<IfcSpace>(e) || dynamic_pointer_cast<IfcWall>(e) ||
         dynamic_pointer_cast<IfcSlab>(e) || dynamic_pointer_cast<IfcRoof>(e) ||
         dynamic_pointer_cast<IfcDoor>(e) || dynamic_pointer_cast<IfcWindow>(e) ||
         dynamic_pointer_cast<IfcStair>(e) || dynamic_pointer_cast<IfcColumn>(e) ||
         dynamic_pointer_cast<IfcBeam>(e) || dynamic_pointer_cast<IfcFurnishingElement>(e) ||
         dynamic_pointer_cast<IfcOpeningElement>(e) || dynamic_pointer_cast<IfcVirtualElement>(e);
}

// Collects IFC++'s parse errors and warnings.
struct ParseLog {
  std::vector<std::string> messages;
  static void Receive(void* self, shared_ptr<StatusCallback::Message> m) {
    if (!m || (m->m_message_type != StatusCallback::MESSAGE_TYPE_ERROR &&
               m->m_message_type != StatusCallback::MESSAGE_TYPE_WARNING)) {
      return;
    }
    auto* log = static_cast<ParseLog*>(self);
    if (log->messages.size() < 5) log->messages.push_back(WideToUtf8(m->m_message_text));
  }
  std::string Summary() const {
    std::string s;
    for (const auto& m : messages) absl::StrAppend(&s, s.empty() ? "" : "; ", m);
    return s.empty() ? "IFC++ reported nothing" : absl::StrCat("IFC++ reported: ", s);
  }
};

absl::StatusOr<std::string> ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    if (err == ENOENT) return absl::NotFoundError(absl::StrCat(path, ": no such file"));
    return absl::InvalidArgumentError(absl::StrCat(path, ": can not open: ", std::strerror(err)));
  }
  std::ostringstream content;
  content << in.rdbuf();
  if (in.bad()) return absl::InvalidArgumentError(absl::StrCat(path, ": read error"));
  return std::move(content).str();
}

// The STEP id of a line "#123= IFC...": counts the entity lines of the DATA section.
size_t CountEntityLines(const std::string& content, size_t data_pos) {
  size_t n = 0;
  for (size_t i = data_pos; (i = content.find("\n#", i)) != std::string::npos; ++i) ++n;
  return n;
}

absl::Status CheckStepFile(const std::string& path, const std::string& content, size_t& data_pos) {
  size_t start = content.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
  while (start < content.size() && std::isspace(static_cast<unsigned char>(content[start]))) ++start;
  if (content.compare(start, 13, "ISO-10303-21;") != 0) {
    return absl::InvalidArgumentError(absl::StrCat(
        path, ": not an IFC file (a STEP physical file starts with \"ISO-10303-21;\")"));
  }
  data_pos = content.find("DATA;");
  if (data_pos == std::string::npos) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": no DATA section"));
  }
  return absl::OkStatus();
}

absl::StatusOr<IfcModel> Read(const std::string& path, std::string content) {
  size_t data_pos = 0;
  if (absl::Status s = CheckStepFile(path, content, data_pos); !s.ok()) return s;
  const size_t entity_lines = CountEntityLines(content, data_pos);

  std::string schema;
  // As the file states it: IFC++ reports the schema of its classes (IFC4) for an IFC2X3 file.
  if (size_t at = content.find("FILE_SCHEMA(('"); at != std::string::npos && at < data_pos) {
    at += 14;
    schema = content.substr(at, content.find('\'', at) - at);
  }
  // (loadModelFromString edits `content` in place.)
  auto ifc = std::make_shared<BuildingModel>();
  ParseLog parse_log;
  ReaderSTEP reader;
  reader.setMessageCallBack(&parse_log, &ParseLog::Receive);
  ifc->setMessageCallBack(&parse_log, &ParseLog::Receive);
  reader.loadModelFromString(content, ifc);
  const auto& entities = ifc->getMapIfcEntities();
  if (entities.empty()) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": IFC++ read no entity from ",
                                                   entity_lines, " entity lines: ",
                                                   parse_log.Summary()));
  }

  IfcModel model;
  model.schema = std::move(schema);
  const double unit = ifc->getUnitConverter() ? ifc->getUnitConverter()->getLengthInMeterFactor() : 1;
  model.length_unit_in_metres = unit;

  int building_id = -1, site_id = -1;
  std::map<int, shared_ptr<IfcObjectDefinition>> parent;  // by STEP id of the child
  std::vector<int> element_ids;
  for (const auto& [id, e] : entities) {
    if (auto p = dynamic_pointer_cast<IfcProject>(e)) {
      model.project = ObjectRef(p);
    } else if (auto s = dynamic_pointer_cast<IfcSite>(e)) {
      if (site_id < 0) site_id = id, model.site = ObjectRef(s);
    } else if (auto b = dynamic_pointer_cast<IfcBuilding>(e)) {
      if (building_id < 0) building_id = id, model.building = ObjectRef(b);
    } else if (auto st = dynamic_pointer_cast<IfcBuildingStorey>(e)) {
      model.storeys.push_back({ObjectRef(st), st->m_Elevation ? st->m_Elevation->m_value * unit : 0});
    } else if (auto r = dynamic_pointer_cast<IfcRelContainedInSpatialStructure>(e)) {
      IfcContainment c{GlobalIdOf(r->m_RelatingStructure), {}};
      for (const auto& el : r->m_RelatedElements) {
        if (!el) continue;
        c.element_ids.push_back(GlobalIdOf(el));
        parent[el->m_entity_id] = r->m_RelatingStructure;
      }
      model.containments.push_back(std::move(c));
    } else if (auto r = dynamic_pointer_cast<IfcRelAggregates>(e)) {
      IfcAggregation a{GlobalIdOf(r->m_RelatingObject), {}};
      for (const auto& part : r->m_RelatedObjects) {
        if (!part) continue;
        a.part_ids.push_back(GlobalIdOf(part));
        parent[part->m_entity_id] = r->m_RelatingObject;
      }
      model.aggregations.push_back(std::move(a));
    } else if (auto r = dynamic_pointer_cast<IfcRelVoidsElement>(e)) {
      model.voids.push_back({GlobalIdOf(r->m_RelatingBuildingElement), GlobalIdOf(r->m_RelatedOpeningElement)});
      if (r->m_RelatedOpeningElement) parent[r->m_RelatedOpeningElement->m_entity_id] = r->m_RelatingBuildingElement;
    } else if (auto r = dynamic_pointer_cast<IfcRelFillsElement>(e)) {
      model.fills.push_back({GlobalIdOf(r->m_RelatingOpeningElement), GlobalIdOf(r->m_RelatedBuildingElement)});
    } else if (auto r = dynamic_pointer_cast<IfcRelSpaceBoundary>(e)) {
      IfcSpaceBoundary sb{GlobalId(r), GlobalIdOf(r->m_RelatingSpace), GlobalIdOf(r->m_RelatedBuildingElement)};
      sb.physical = !r->m_PhysicalOrVirtualBoundary ||
                    r->m_PhysicalOrVirtualBoundary->m_enum != IfcPhysicalOrVirtualEnum::ENUM_VIRTUAL;
      sb.external = r->m_InternalOrExternalBoundary &&
                    r->m_InternalOrExternalBoundary->m_enum == IfcInternalOrExternalEnum::ENUM_EXTERNAL;
      model.space_boundaries.push_back(std::move(sb));
    }
    if (IsImportedElement(e)) element_ids.push_back(id);
  }
  if (building_id < 0) {
    return absl::FailedPreconditionError(absl::StrCat(path, ": no IfcBuilding among its ",
                                                      entities.size(), " entities"));
  }
  std::sort(model.storeys.begin(), model.storeys.end(),
            [](const IfcStorey& a, const IfcStorey& b) { return a.elevation < b.elevation; });

  absl::StatusOr<internal::ModelGeometry> geometry =
      internal::TriangulateProducts(ifc, element_ids, building_id, site_id);
  if (!geometry.ok()) {
    return absl::Status(geometry.status().code(), absl::StrCat(path, ": ", geometry.status().message()));
  }
  model.building_in_site = geometry->building_in_site;

  for (int id : element_ids) {
    auto object = dynamic_pointer_cast<IfcObjectDefinition>(entities.at(id));
    IfcElement element;
    element.object = ObjectRef(object);
    element.ifc_class = object->className();
    // The storey: up the containment, aggregation and voids relations (bounded against cycles).
    shared_ptr<IfcObjectDefinition> up = object;
    for (int depth = 0; up && depth < 16; ++depth) {
      if (dynamic_pointer_cast<IfcBuildingStorey>(up)) {
        element.storey_id = GlobalIdOf(up);
        break;
      }
      auto it = parent.find(up->m_entity_id);
      up = it == parent.end() ? nullptr : it->second;
    }
    if (auto it = geometry->by_entity_id.find(id); it != geometry->by_entity_id.end()) {
      element.mesh = std::move(it->second.mesh);
      element.shell = it->second.shell;
      element.edge_manifold = it->second.edge_manifold;
      element.geometry_error = std::move(it->second.error);
    }
    model.elements.push_back(std::move(element));
  }
  return model;
}

}  // namespace

absl::StatusOr<IfcModel> ReadIfc(const std::string& path) {
  absl::StatusOr<std::string> content = ReadFile(path);
  if (!content.ok()) return content.status();
  try {
    return Read(path, std::move(*content));
  } catch (const BuildingException& e) {
    return absl::InternalError(absl::StrCat(path, ": IFC++ failed: ", e.what()));
  } catch (const std::exception& e) {
    return absl::InternalError(absl::StrCat(path, ": IFC++ failed: ", e.what()));
  } catch (...) {
    return absl::InternalError(absl::StrCat(path, ": IFC++ failed (an unknown exception)"));
  }
}

}  // namespace qstrr::bim
