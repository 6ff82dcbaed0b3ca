// ifc_dump FILE: reads an IFC file with ReadIfc and prints what it found, for humans: the
// spatial structure, the elements by class with how many have a closed or an open shell, and the
// relation counts. Exit code 1 with the error when the file can not be read.
#include <chrono>
#include <cstdio>
#include <map>
#include <string>

#include "bim/read_ifc.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: ifc_dump FILE.ifc\n");
    return 2;
  }
  const auto start = std::chrono::steady_clock::now();
  absl::StatusOr<qstrr::bim::IfcModel> model = qstrr::bim::ReadIfc(argv[1]);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!model.ok()) {
    std::fprintf(stderr, "ifc_dump: %s\n", std::string(model.status().ToString()).c_str());
    return 1;
  }
  const qstrr::bim::IfcModel& m = *model;
  std::printf("%s (%s, length unit %g m), read in %.2f s\n", argv[1], m.schema.c_str(),
              m.length_unit_in_metres, seconds);
  std::printf("project %s '%s', site '%s', building %s '%s' at (%.3f, %.3f, %.3f) on the site\n",
              m.project.global_id.c_str(), m.project.name.c_str(), m.site.name.c_str(),
              m.building.global_id.c_str(), m.building.name.c_str(),
              m.building_in_site.translation.x(), m.building_in_site.translation.y(),
              m.building_in_site.translation.z());
  for (const auto& s : m.storeys) {
    std::printf("storey %s '%s' at %.3f m\n", s.object.global_id.c_str(), s.object.name.c_str(),
                s.elevation);
  }
  struct Count {
    int all = 0, closed = 0, open = 0, triangles = 0;
  };
  std::map<std::string, Count> by_class;
  for (const auto& e : m.elements) {
    Count& c = by_class[e.ifc_class];
    ++c.all;
    c.closed += e.shell == qstrr::bim::IfcShell::kClosed;
    c.open += e.shell == qstrr::bim::IfcShell::kOpen;
    c.triangles += static_cast<int>(e.mesh.triangles.size());
  }
  for (const auto& [cls, c] : by_class) {
    std::printf("%-24s %4d  closed %4d  open %4d  triangles %7d\n", cls.c_str(), c.all, c.closed,
                c.open, c.triangles);
  }
  std::printf("relations: %zu contained-in, %zu aggregates, %zu voids, %zu fills, %zu space boundaries\n",
              m.containments.size(), m.aggregations.size(), m.voids.size(), m.fills.size(),
              m.space_boundaries.size());
  return 0;
}
