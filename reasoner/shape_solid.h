// The bridge from the instance base's shapes (ontology/instance.h) to geometry's validated solids
// (geometry/solid.h): the reasoner is where both modules meet.
#ifndef QSTRR_REASONER_SHAPE_SOLID_H_
#define QSTRR_REASONER_SHAPE_SOLID_H_

#include <optional>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "geometry/shapes.h"
#include "geometry/solid.h"
#include "ontology/instance.h"

namespace qstrr::reasoner {

// The instance base's pose as geometry's (the quaternion normalized: stored ones are unit within
// the API's tolerance).
geometry::Pose ToGeometryPose(const ontology::Pose& p);
ontology::Pose FromGeometryPose(const geometry::Pose& p);

// The solid of `shape` (nullopt for an entity without a shape). INVALID_ARGUMENT when the shape
// fails geometric validation; the message starts with the shape kind's field name ("mesh: not
// closed: edge (1, 2) of face 3 ...", "extruded_polygon: invalid footprint: ...").
// \pre ontology::ValidateShape(shape) passed (sizes and finiteness).
absl::StatusOr<std::optional<geometry::Solid>> ToSolid(const ontology::Shape& shape,
                                                       geometry::MeshRepairs* repairs = nullptr);

// Validates `shape` geometrically and stores what validation repaired: an inside-out mesh gets
// its triangles reoriented, so that the store keeps the validated shape.
// With `attributes` given, also FillMassProperties.
absl::Status ValidateAndRepairShape(ontology::Shape* shape,
                                    ontology::PhysicalAttributes* attributes = nullptr);

// Fills what is missing of the entity's mass properties from its shape when its mass is known:
// with density = mass / volume, the centre of mass (if unset) and the inertia tensor about it (if
// empty), in the entity's frame. Nothing changes without a shape or a mass.
// \pre `solid` is the entity's shape (ToSolid).
void FillMassProperties(const geometry::Solid& solid, ontology::PhysicalAttributes* attributes);

}  // namespace qstrr::reasoner

#endif  // QSTRR_REASONER_SHAPE_SOLID_H_
