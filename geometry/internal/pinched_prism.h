// Recognizing a mesh that is a prism with touching footprint rings (geometry/pinched_prism.cc).
#ifndef QSTRR_GEOMETRY_INTERNAL_PINCHED_PRISM_H_
#define QSTRR_GEOMETRY_INTERNAL_PINCHED_PRISM_H_

#include <optional>

#include "geometry/mesh.h"
#include "geometry/solid.h"

namespace qstrr::geometry::internal {

// When `mesh` is a prism (as below), its footprint (outer rings counter-clockwise, holes
// clockwise) and heights. The footprint is not validated here: it is valid when the mesh passed
// SolidFromMesh's checks, and MakeExtrudedPolygon validates it when the mesh is rebuilt.
// \pre outward oriented where the mesh is 2-manifold.
std::optional<Prism> RecognizePrism(const TriangleMesh& mesh);

// When `mesh` is a prism (every vertex at one of two heights; caps at those heights facing up and
// down, with the same footprint; walls standing on the footprint's boundary) whose footprint is
// valid for MakeExtrudedPolygon, that prism; nullopt otherwise.
std::optional<Solid> PinchedPrismFromMesh(const TriangleMesh& mesh);

}  // namespace qstrr::geometry::internal

#endif  // QSTRR_GEOMETRY_INTERNAL_PINCHED_PRISM_H_
