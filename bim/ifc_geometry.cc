// IFC++'s GeometryConverter over a parsed model: the one translation unit that includes it (about
// 25 s to compile). Carve gives each product's meshes in the product's local frame and the chain
// of placements as matrices (in metres: IFC++ applies the file's length unit); we triangulate the
// faces and map the vertices with inverse(building placement) * product placement.
#include <cmath>
#include <cstdint>
#include <exception>
#include <unordered_set>
#include <utility>

#include <ifcpp/geometry/Carve/GeometryConverter.h>
#include <ifcpp/model/BuildingException.h>

#include "Eigen/Core"
#include "Eigen/Geometry"
#include "absl/container/flat_hash_map.h"
#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "bim/internal/ifc_geometry.h"
#include "bim/internal/step_text.h"
#include "geometry/mass_properties.h"

namespace qstrr::bim::internal {
namespace {

using MeshSet = carve::mesh::MeshSet<3>;

Eigen::Matrix4d ToEigen(const carve::math::Matrix& m) {
  return Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::ColMajor>>(m.v);  // .m[col][row]
}

// Collects IFC++'s error and warning messages per STEP id (0: not about one entity).
struct MessageLog {
  std::map<int, std::string> by_entity;

  static void Receive(void* self, shared_ptr<StatusCallback::Message> m) {
    if (!m || (m->m_message_type != StatusCallback::MESSAGE_TYPE_ERROR &&
               m->m_message_type != StatusCallback::MESSAGE_TYPE_WARNING)) {
      return;
    }
    auto* log = static_cast<MessageLog*>(self);
    std::string& text = log->by_entity[m->m_entity != nullptr ? m->m_entity->m_entity_id : 0];
    if (text.size() > 2000) return;
    absl::StrAppend(&text, text.empty() ? "" : "; ", WideToUtf8(m->m_message_text));
  }
};

// The placement of a product in the world frame of the file, in metres.
Eigen::Matrix4d WorldPlacement(GeometryConverter& converter, const shared_ptr<IfcProduct>& product) {
  auto shape = std::make_shared<ProductShapeData>(product->m_entity_id);
  if (product->m_ObjectPlacement) {
    std::unordered_set<IfcObjectPlacement*> applied;
    converter.getRepresentationConverter()->getPlacementConverter()->convertIfcObjectPlacement(
        product->m_ObjectPlacement, shape, applied, false);
  }
  return ToEigen(shape->getTransform());
}

// Appends the faces of `meshset`, triangulated, mapped by `transform`.
void AppendMeshSet(const MeshSet& meshset, const Eigen::Matrix4d& transform, bool flip,
                   geometry::TriangleMesh& out) {
  absl::flat_hash_map<const carve::mesh::Vertex<3>*, std::uint32_t> index;
  auto vertex_index = [&](const carve::mesh::Vertex<3>* v) {
    auto [it, inserted] = index.try_emplace(v, static_cast<std::uint32_t>(out.vertices.size()));
    if (inserted) {
      const Eigen::Vector4d p = transform * Eigen::Vector4d(v->v.x, v->v.y, v->v.z, 1.0);
      out.vertices.push_back(p.head<3>());
    }
    return it->second;
  };
  std::vector<carve::mesh::Vertex<3>*> verts;
  std::vector<carve::geom2d::P2> projected;
  std::vector<carve::triangulate::tri_idx> tris;
  for (const carve::mesh::Mesh<3>* mesh : meshset.meshes) {
    for (const carve::mesh::Face<3>* face : mesh->faces) {
      face->getVertices(verts);
      if (verts.size() < 3) continue;
      tris.clear();
      if (verts.size() == 3) {
        tris.emplace_back(0, 1, 2);
      } else {
        face->getProjectedVertices(projected);
        carve::triangulate::triangulate(projected, tris);
      }
      const Eigen::Vector3d normal(face->plane.N.x, face->plane.N.y, face->plane.N.z);
      for (const auto& t : tris) {
        std::array<const carve::mesh::Vertex<3>*, 3> tv = {verts[t.a], verts[t.b], verts[t.c]};
        // Keep the face's orientation whatever the projection did to the winding.
        const auto p = [&](int i) { return Eigen::Vector3d(tv[i]->v.x, tv[i]->v.y, tv[i]->v.z); };
        if ((p(1) - p(0)).cross(p(2) - p(0)).dot(normal) < 0) std::swap(tv[1], tv[2]);
        if (flip) std::swap(tv[1], tv[2]);
        out.triangles.push_back({vertex_index(tv[0]), vertex_index(tv[1]), vertex_index(tv[2])});
      }
    }
  }
}

bool IsBodyRepresentation(const RepresentationData& rep) {
  const std::wstring& id = rep.m_representation_identifier;
  return id.empty() || id == L"Body" || id == L"Facetation" || id == L"Clearance";
}

ProductGeometry ToBuildingFrame(const ProductShapeData& shape, const Eigen::Matrix4d& world_to_building) {
  ProductGeometry result;
  const Eigen::Matrix4d transform =
      world_to_building * ToEigen(const_cast<ProductShapeData&>(shape).getTransform());
  const bool flip = transform.topLeftCorner<3, 3>().determinant() < 0;
  bool any_open = false;
  bool any = false;
  for (const auto& rep : shape.m_vec_representations) {
    if (!rep || !IsBodyRepresentation(*rep)) continue;
    for (const auto& item : rep->m_vec_item_data) {
      if (!item) continue;
      for (const auto& ms : item->m_meshsets) {
        if (ms) AppendMeshSet(*ms, transform, flip, result.mesh), any = true;
      }
      for (const auto& ms : item->m_meshsets_open) {
        if (ms) AppendMeshSet(*ms, transform, flip, result.mesh), any = any_open = true;
      }
    }
  }
  if (!any || result.mesh.triangles.empty()) return result;
  // Carve's verdict (every half-edge of every body mesh has its twin). Our own check on the
  // triangles is stricter: a face that passes a vertex twice (after an opening was cut) fails it.
  result.shell = any_open ? IfcShell::kOpen : IfcShell::kClosed;
  result.edge_manifold = IsClosedManifold(result.mesh);
  return result;
}

absl::StatusOr<ModelGeometry> Triangulate(const std::shared_ptr<BuildingModel>& model,
                                          const std::vector<int>& entity_ids, int building_id,
                                          int site_id) {
  shared_ptr<BuildingModel> ifc_model = model;
  GeometryConverter converter(ifc_model);
  MessageLog log;
  converter.setMessageCallBack(&log, &MessageLog::Receive);
  converter.convertGeometry();

  const auto& entities = model->getMapIfcEntities();
  auto product = [&](int id) -> shared_ptr<IfcProduct> {
    auto it = entities.find(id);
    return it == entities.end() ? nullptr : dynamic_pointer_cast<IfcProduct>(it->second);
  };
  shared_ptr<IfcProduct> building = product(building_id);
  if (!building) return absl::InternalError("the IfcBuilding vanished while triangulating");
  const Eigen::Matrix4d building_world = WorldPlacement(converter, building);
  const Eigen::Matrix4d world_to_building = building_world.inverse();

  ModelGeometry result;
  if (shared_ptr<IfcProduct> site = product(site_id)) {
    const Eigen::Matrix4d in_site = WorldPlacement(converter, site).inverse() * building_world;
    result.building_in_site.translation = in_site.topRightCorner<3, 1>();
    result.building_in_site.rotation = Eigen::Quaterniond(in_site.topLeftCorner<3, 3>()).normalized();
  }

  auto& shapes = converter.getShapeInputData();
  for (int id : entity_ids) {
    shared_ptr<ProductShapeData> shape;
    if (auto it = shapes.find(id); it != shapes.end()) {
      shape = it->second;
    } else if (shared_ptr<IfcProduct> p = product(id);
               p && dynamic_pointer_cast<IfcFeatureElementSubtraction>(p)) {
      // convertGeometry leaves openings out (it subtracts them from their walls): convert alone.
      shape = std::make_shared<ProductShapeData>(id);
      shape->m_ifc_object_definition = p;
      converter.convertIfcProductShape(shape);
    }
    if (!shape) continue;
    ProductGeometry g = ToBuildingFrame(*shape, world_to_building);
    if (auto it = log.by_entity.find(id); it != log.by_entity.end()) g.error = it->second;
    result.by_entity_id.emplace(id, std::move(g));
  }
  return result;
}

}  // namespace

absl::StatusOr<ModelGeometry> TriangulateProducts(const std::shared_ptr<BuildingModel>& model,
                                                  const std::vector<int>& entity_ids,
                                                  int building_id, int site_id) {
  try {
    return Triangulate(model, entity_ids, building_id, site_id);
  } catch (const carve::exception& e) {
    return absl::InternalError(absl::StrCat("Carve failed while triangulating: ", e.str()));
  } catch (const std::exception& e) {
    return absl::InternalError(absl::StrCat("IFC++ failed while triangulating: ", e.what()));
  } catch (...) {
    return absl::InternalError("IFC++ failed while triangulating (an unknown exception)");
  }
}

}  // namespace qstrr::bim::internal
