// Triangle meshes to and from files: OFF, Wavefront OBJ and PLY (ascii and both binary byte
// orders). The readers are strict about the syntax and the indices, so that a broken file is
// refused with a message naming where it broke, and lenient about what a mesh does not need
// (colours, normals, texture coordinates, materials, extra PLY elements and properties), which
// they skip. Polygons with more than three vertices become triangles.
//
// The readers check only what can be seen face by face: that a face has at least three distinct
// vertex indices, each in range, and that every coordinate is a finite number. Whether the mesh
// is closed, manifold or outward oriented is for mesh validation to say, not for these readers.
//
// Every error is INVALID_ARGUMENT unless stated otherwise, with a message that starts with
// `source_name`, then the line for the text formats ("a.off:12: face 3: vertex index 9 out of
// range (8 vertices)") or the element and its index, counted from 0, for binary PLY
// ("a.ply: face 3: unexpected end of data"). Faces and vertices are counted from 0 in every
// format; vertex indices are quoted as the file wrote them (OBJ's from 1, or negative).
#ifndef QSTRR_GEOMETRY_MESH_IO_H_
#define QSTRR_GEOMETRY_MESH_IO_H_

#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "geometry/mesh.h"

namespace qstrr::geometry {

// Reads the mesh in the file at `path`, in the format its extension names: ".off", ".ply" or
// ".obj", in any case. Messages name `path` as the source.
// Errors: INVALID_ARGUMENT for another extension (naming the path and the accepted formats);
// NOT_FOUND when the file does not exist and INVALID_ARGUMENT when it cannot be read otherwise,
// both with the path and the system's reason; then what the parser for the format returns.
absl::StatusOr<TriangleMesh> ReadMeshFile(const std::string& path);

// Parses ASCII OFF: an optional header "OFF" (also "COFF", "NOFF", "STOFF" and their
// combinations, whose colours, normals and texture coordinates are ignored), the counts
// "vertices faces [edges]" (on the header's line or the next), one vertex "x y z ..." a line and
// one face "n i0 ... i(n-1) [colour]" a line, with indices from 0. '#' starts a comment.
// Refuses the 4-D and n-D variants ("4OFF", "nOFF"), binary OFF and data after the last face.
absl::StatusOr<TriangleMesh> ParseOff(absl::string_view text, absl::string_view source_name);

// Parses Wavefront OBJ: "v x y z [w]" (w and any vertex colour ignored) and "f" (or "fo") with
// vertex references "i", "i/t", "i//n" or "i/t/n", where i counts from 1, or back from the
// latest vertex when negative (-1 is the vertex defined last before the face). Positive indices
// may refer to vertices defined later in the file. Other statements (vt, vn, g, o, s, usemtl,
// mtllib, l, p, curves and surfaces) and '#' comments are skipped; a line ending in '\'
// continues on the next.
absl::StatusOr<TriangleMesh> ParseObj(absl::string_view text, absl::string_view source_name);

// Parses PLY 1.0 in format ascii, binary_little_endian or binary_big_endian. Reads element
// "vertex" (properties x, y and z of any scalar type: char, uchar, short, ushort, int, uint,
// float, double or the aliases int8 ... float64) and element "face" (a list property named
// "vertex_indices" or "vertex_index", any integer count and index types), which may be absent
// (no triangles); skips every other element and property, lists included, and comment and
// obj_info lines. `bytes` is the whole file, header included.
absl::StatusOr<TriangleMesh> ParsePly(absl::string_view bytes, absl::string_view source_name);

// Writers, mostly for tests and tools. Coordinates are written with 17 significant digits
// ("%.17g"), so reading the output back gives the same doubles; triangles keep their order.
std::string WriteOff(const TriangleMesh& mesh);
std::string WriteObj(const TriangleMesh& mesh);
// PLY with double x, y, z and a "vertex_indices" list of uchar count and uint indices; ascii,
// or binary little endian (on any host) when `binary`.
std::string WritePly(const TriangleMesh& mesh, bool binary);

}  // namespace qstrr::geometry

#endif  // QSTRR_GEOMETRY_MESH_IO_H_
