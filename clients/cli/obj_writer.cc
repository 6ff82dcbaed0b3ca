#include "clients/cli/obj_writer.h"

#include <map>

#include "absl/strings/str_cat.h"
#include "clients/cli/values.h"

namespace qstrr::cli {
namespace {

// A label on one comment line: OBJ has no escapes, so line breaks become blanks.
std::string OneLine(absl::string_view s) {
  std::string out(s);
  for (char& c : out) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return out;
}

}  // namespace

ObjFiles BuildObj(const ExportScene& scene, absl::string_view mtl_name) {
  ObjFiles files;
  absl::StrAppend(&files.obj, "# qstrr export of building ", scene.building_id,
                  ": metres, Z up\nmtllib ", mtl_name, "\n");
  std::map<std::string, bool> concepts;  // name -> space; sorted, so the MTL file is stable
  size_t offset = 1;                     // OBJ numbers the vertices of the file from 1
  for (const ExportedEntity& e : scene.entities) {
    if (e.mesh.triangles.empty()) continue;
    concepts.try_emplace(e.concept_name, e.space);
    absl::StrAppend(&files.obj, "o ", e.id, "\n# concept ", e.concept_name, ", label '",
                    OneLine(e.label), "'\nusemtl ", e.concept_name, "\n");
    for (const Eigen::Vector3d& local : e.mesh.vertices) {
      const Eigen::Vector3d v = e.pose ? *e.pose * local : local;
      absl::StrAppend(&files.obj, "v ", FormatDouble(v.x()), " ", FormatDouble(v.y()), " ",
                      FormatDouble(v.z()), "\n");
    }
    for (const auto& t : e.mesh.triangles) {
      absl::StrAppend(&files.obj, "f ", offset + t[0], " ", offset + t[1], " ", offset + t[2],
                      "\n");
    }
    offset += e.mesh.vertices.size();
  }
  absl::StrAppend(&files.mtl, "# qstrr export of building ", scene.building_id,
                  ": one material per concept\n");
  for (const auto& [name, space] : concepts) {
    const Rgba c = ConceptColor(name, space);
    absl::StrAppend(&files.mtl, "newmtl ", name, "\nKd ", FormatDouble(c[0]), " ",
                    FormatDouble(c[1]), " ", FormatDouble(c[2]), "\n");
    if (c[3] < 1) absl::StrAppend(&files.mtl, "d ", FormatDouble(c[3]), "\n");
  }
  return files;
}

}  // namespace qstrr::cli
