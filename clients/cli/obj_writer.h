// Wavefront OBJ of an ExportScene, with its MTL companion: per entity an object `o ID`, a
// comment with its concept and label, `usemtl CONCEPT`, its vertices and its faces (1-based,
// numbered across the file); one material per concept with the colours of export_scene.h (`Kd`,
// and `d` for the translucent spaces). Unlike glTF, OBJ has no up axis: qstrr's Z-up
// coordinates are written as they are, with the full precision of a double, and a posed
// entity's vertices are moved by its pose.
#ifndef QSTRR_CLIENTS_CLI_OBJ_WRITER_H_
#define QSTRR_CLIENTS_CLI_OBJ_WRITER_H_

#include <string>

#include "absl/strings/string_view.h"
#include "clients/cli/export_scene.h"

namespace qstrr::cli {

struct ObjFiles {
  std::string obj;
  std::string mtl;
};

// The OBJ text, whose `mtllib` line names `mtl_name` (the MTL file's name beside it), and the
// MTL text. Entities with an empty mesh are left out.
ObjFiles BuildObj(const ExportScene& scene, absl::string_view mtl_name);

}  // namespace qstrr::cli

#endif  // QSTRR_CLIENTS_CLI_OBJ_WRITER_H_
