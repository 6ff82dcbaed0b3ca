// The shape and physical-attribute flags of `qstrr entity create|update`, and the parsers behind
// them: the --extrude polygon syntax, mesh files (through geometry's readers) and protobuf-JSON
// shapes.
//
// The client checks syntax (counts of numbers, finite values, triangle faces, indices inside the
// vertex list) so that a typo fails before any RPC; the server checks the geometry.
#ifndef QSTRR_CLIENTS_CLI_SHAPE_FLAGS_H_
#define QSTRR_CLIENTS_CLI_SHAPE_FLAGS_H_

#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "clients/cli/command_line.h"
#include "qstrr/v1/entity.pb.h"
#include "qstrr/v1/shape.pb.h"

namespace qstrr::cli {

// v[at], v[at + 1], v[at + 2] (and v[at + 3] for a quaternion, w first) into *out.
void SetVector(const std::vector<double>& v, size_t at, qstrr::v1::Vector3* out);
void SetQuaternion(const std::vector<double>& v, size_t at, qstrr::v1::Quaternion* out);

// --box, --oriented-box, --hull, --extrude with --z, --frustum, --mesh, --shape-json.
std::vector<FlagSpec> ShapeFlags();
// --mass, --center-of-mass, --inertia, --material, --friction, --restitution.
std::vector<FlagSpec> AttributeFlags();

// Reads the shape flag given into *shape and returns true; false when none is given. Errors
// (recorded in `r`): two shape flags, --z without --extrude or the reverse, a malformed value,
// an unreadable file.
bool ReadShapeFlags(ArgReader& r, qstrr::v1::Shape* shape);
// Overwrites the attributes given on *attrs, leaving the others, and returns whether any was
// given. Errors are recorded in `r`.
bool ReadAttributeFlags(ArgReader& r, qstrr::v1::PhysicalAttributes* attrs);

// Parses the --extrude syntax: polygons separated by '|', the rings of a polygon by ';' (the
// outer ring first, then its holes), the points of a ring by ',', and a point's x and y by
// blanks: "0 0, 4 0, 4 3, 0 3; 1 1, 2 1, 2 2 | 5 0, 6 0, 6 1". A ring needs three points or
// more; a last point equal to the first is dropped (the API's rings do not repeat it).
// `z` is "MIN,MAX". Errors: InvalidArgument naming the polygon, ring and point.
absl::StatusOr<qstrr::v1::ExtrudedPolygon> ParseExtrusion(absl::string_view polygons,
                                                          absl::string_view z);

// Reads the mesh file at `path` with geometry's readers (geometry/mesh_io.h: OFF, PLY or OBJ by
// the extension, polygons split into triangles), the same as `qstrr shape check` and `relate`
// read it. Vertices become float64. Errors: the reader's, naming the file and the line.
absl::StatusOr<qstrr::v1::Mesh> ReadMeshFile(const std::string& path);

// Parses a qstrr.v1.Shape in protobuf JSON; unknown fields are an error.
absl::StatusOr<qstrr::v1::Shape> ParseShapeJson(absl::string_view json, absl::string_view name);

}  // namespace qstrr::cli

#endif  // QSTRR_CLIENTS_CLI_SHAPE_FLAGS_H_
