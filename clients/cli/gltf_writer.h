// glTF 2.0 binary (GLB) of an ExportScene, for other tools and for the browser viewer: one
// buffer; per entity one mesh (POSITION float32 with its min and max, indices uint32, TRIANGLES;
// no NORMAL: viewers compute flat normals, which suit these faceted solids) and one node named
// by the entity's id, with extras {"id", "concept", "label", "building"}; one material per
// concept (export_scene.h's colours, spaces alpha-blended); one scene with every node.
//
// qstrr is Z-up, glTF Y-up: the vertices are rotated, (x, y, z) -> (x, z, -y), and so is a
// posed entity's node transform, so that no root node is needed. Coordinates are converted from
// double to float32 as they are (nothing subtracted): buildings are in local coordinates, where
// float32's 24 bits keep a point 100 m from the origin to about 8 micrometres.
#ifndef QSTRR_CLIENTS_CLI_GLTF_WRITER_H_
#define QSTRR_CLIENTS_CLI_GLTF_WRITER_H_

#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "clients/cli/export_scene.h"

namespace qstrr::cli {

// A glTF document: the JSON, and the bytes of its one buffer (empty when it has none).
struct GltfDocument {
  std::string json;
  std::string bin;
};

// The scene as glTF 2.0. Entities with an empty mesh are left out.
GltfDocument BuildGltf(const ExportScene& scene);

// The GLB container (glTF 2.0, "Binary glTF Layout"): the 12-byte header (magic "glTF",
// version 2, total length), the JSON chunk padded with blanks to 4 bytes, and, unless `bin` is
// empty, the BIN chunk padded with zero bytes. All integers little-endian. OUT_OF_RANGE when
// the whole would pass the 4 GiB that the header's length field holds.
absl::StatusOr<std::string> PackGlb(absl::string_view json, absl::string_view bin);

}  // namespace qstrr::cli

#endif  // QSTRR_CLIENTS_CLI_GLTF_WRITER_H_
