#include "reasoner/shape_solid.h"

#include <variant>

#include "absl/strings/str_cat.h"
#include "ontology/validate.h"
#include "geometry/mass_properties.h"

namespace qstrr::reasoner {
namespace {

Eigen::Vector3d ToEigen(const ontology::Vec3& v) { return {v.x, v.y, v.z}; }

geometry::Ring2 ToRing(const ontology::Ring& r) {
  geometry::Ring2 out;
  for (std::size_t i = 0; i + 1 < r.xy.size(); i += 2) out.emplace_back(r.xy[i], r.xy[i + 1]);
  return out;
}

template <typename T>
absl::StatusOr<std::optional<geometry::Solid>> Wrap(absl::string_view field,
                                                    absl::StatusOr<T> solid) {
  if (!solid.ok()) return ontology::WithField(field, solid.status());
  return std::optional<geometry::Solid>(*std::move(solid));
}

}  // namespace

geometry::Pose ToGeometryPose(const ontology::Pose& p) {
  return geometry::Pose{ToEigen(p.position), Eigen::Quaterniond(p.orientation.w, p.orientation.x,
                                                                p.orientation.y, p.orientation.z)
                                                 .normalized()};
}

ontology::Pose FromGeometryPose(const geometry::Pose& p) {
  return ontology::Pose{{p.translation.x(), p.translation.y(), p.translation.z()},
                        {p.rotation.w(), p.rotation.x(), p.rotation.y(), p.rotation.z()}};
}

absl::StatusOr<std::optional<geometry::Solid>> ToSolid(const ontology::Shape& shape,
                                                       geometry::MeshRepairs* repairs) {
  if (std::holds_alternative<std::monostate>(shape)) return std::optional<geometry::Solid>();
  if (const auto* m = std::get_if<ontology::MeshShape>(&shape)) {
    geometry::TriangleMesh mesh;
    for (std::size_t i = 0; i + 2 < m->vertices.size(); i += 3) {
      mesh.vertices.emplace_back(m->vertices[i], m->vertices[i + 1], m->vertices[i + 2]);
    }
    for (std::size_t i = 0; i + 2 < m->indices.size(); i += 3) {
      mesh.triangles.push_back({m->indices[i], m->indices[i + 1], m->indices[i + 2]});
    }
    return Wrap("mesh", geometry::SolidFromMesh(std::move(mesh), repairs));
  }
  if (const auto* b = std::get_if<ontology::BoxShape>(&shape)) {
    return Wrap("box", geometry::MakeBox(ToEigen(b->min), ToEigen(b->max)));
  }
  if (const auto* b = std::get_if<ontology::OrientedBoxShape>(&shape)) {
    return Wrap("oriented_box",
                geometry::MakeOrientedBox(ToGeometryPose(b->center), ToEigen(b->half_extents)));
  }
  if (const auto* h = std::get_if<ontology::ConvexHullShape>(&shape)) {
    std::vector<Eigen::Vector3d> points;
    for (std::size_t i = 0; i + 2 < h->points.size(); i += 3) {
      points.emplace_back(h->points[i], h->points[i + 1], h->points[i + 2]);
    }
    return Wrap("convex_hull", geometry::MakeConvexHull(points));
  }
  if (const auto* e = std::get_if<ontology::ExtrudedPolygonShape>(&shape)) {
    std::vector<geometry::Polygon2> polygons;
    for (const auto& p : e->polygons) {
      geometry::Polygon2 poly{ToRing(p.outer), {}};
      for (const auto& h : p.holes) poly.holes.push_back(ToRing(h));
      polygons.push_back(std::move(poly));
    }
    return Wrap("extruded_polygon",
                geometry::MakeExtrudedPolygon(std::move(polygons), e->z_min, e->z_max));
  }
  const auto& f = std::get<ontology::FrustumShape>(shape);
  return Wrap("frustum", geometry::MakeFrustum(ToGeometryPose(f.apex), f.horizontal_fov,
                                               f.vertical_fov, f.near, f.far));
}

void FillMassProperties(const geometry::Solid& solid, ontology::PhysicalAttributes* attributes) {
  if (!attributes->mass || *attributes->mass <= 0) return;
  if (attributes->center_of_mass && !attributes->inertia.empty()) return;
  const geometry::MassProperties unit = geometry::ComputeMassProperties(solid.mesh(), 1.0);
  if (!(unit.volume > 0)) return;
  const double density = *attributes->mass / unit.volume;
  if (!attributes->center_of_mass) {
    const Eigen::Vector3d& c = unit.center_of_mass;
    attributes->center_of_mass = ontology::Vec3{c.x(), c.y(), c.z()};
  }
  if (attributes->inertia.empty()) {
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) attributes->inertia.push_back(density * unit.inertia(r, c));
    }
  }
}

absl::Status ValidateAndRepairShape(ontology::Shape* shape,
                                    ontology::PhysicalAttributes* attributes) {
  geometry::MeshRepairs repairs;
  absl::StatusOr<std::optional<geometry::Solid>> solid = ToSolid(*shape, &repairs);
  if (!solid.ok()) return solid.status();
  if (repairs.reoriented) {
    auto& mesh = std::get<ontology::MeshShape>(*shape);
    const auto& triangles = (*solid)->mesh().triangles;
    for (std::size_t t = 0; t < triangles.size(); ++t) {
      for (int k = 0; k < 3; ++k) mesh.indices[3 * t + k] = triangles[t][k];
    }
  }
  if (attributes != nullptr && solid->has_value()) FillMassProperties(**solid, attributes);
  return absl::OkStatus();
}

}  // namespace qstrr::reasoner
