// The file format of `qstrr entity import` (docs/cli.md): JSON lines, one entity a line, a JSON
// object with these keys (all but `concept` optional):
//
//   {"id": "room-1", "concept": "Room", "label": "hall", "box": [0, 0, 0, 20, 12, 4],
//    "mass": 5, "center_of_mass": [x, y, z], "inertia": [I11, ..., I33], "material": "wood",
//    "friction": 0.4, "restitution": 0.2}
//
// and at most one shape: `box` (minx, miny, minz, maxx, maxy, maxz), `oriented_box` (cx, cy, cz,
// qw, qx, qy, qz, hx, hy, hz), `mesh` (an OFF, PLY or OBJ file, relative to the folder of the file
// being imported) or `shape` (a qstrr.v1.Shape in protobuf JSON). Blank lines and lines starting
// with '#' are skipped. Unknown keys are an error, so that a typo does not drop an attribute.
//
// The client checks the syntax; the server checks the geometry and the ontology.
#ifndef QSTRR_CLIENTS_CLI_ENTITY_JSONL_H_
#define QSTRR_CLIENTS_CLI_ENTITY_JSONL_H_

#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "qstrr/v1/entity.pb.h"

namespace qstrr::cli {

// Parses one line into *entity and returns true; returns false for a blank or comment line.
// `mesh_dir` is the folder `mesh` paths are relative to (empty: the working directory).
// Errors: InvalidArgument naming the key that is wrong (the caller adds the file and line).
absl::StatusOr<bool> ParseEntityLine(absl::string_view line, const std::string& mesh_dir,
                                     qstrr::v1::Entity* entity);

}  // namespace qstrr::cli

#endif  // QSTRR_CLIENTS_CLI_ENTITY_JSONL_H_
