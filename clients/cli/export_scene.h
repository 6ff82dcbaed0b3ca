// What `qstrr export` writes, whatever the file format: a building's entities as triangle
// meshes, and the colour each concept is drawn in. The writers (gltf_writer.h, obj_writer.h)
// turn an ExportScene into file contents; export_command.cc fills it from the server.
#ifndef QSTRR_CLIENTS_CLI_EXPORT_SCENE_H_
#define QSTRR_CLIENTS_CLI_EXPORT_SCENE_H_

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "absl/strings/string_view.h"
#include "geometry/mesh.h"
#include "geometry/pose.h"

namespace qstrr::cli {

struct ExportedEntity {
  std::string id;
  std::string concept_name;
  std::string label;
  // A space (a room, a storey, a range space), not a physical object: drawn translucent so that
  // what stands in it stays visible.
  bool space = false;
  // The shape's surface (closed, outward-oriented) in the entity's frame: metres, Z up.
  geometry::TriangleMesh mesh;
  // Where the entity's frame is in building coordinates at the export's time; unset for an
  // entity without pose samples, whose shape is given in building coordinates.
  std::optional<geometry::Pose> pose;
};

struct ExportScene {
  std::string building_id;
  std::vector<ExportedEntity> entities;

  size_t vertex_count() const;
  size_t triangle_count() const;
};

// Linear RGB and alpha, each in [0, 1].
using Rgba = std::array<double, 4>;

// The colour of a concept: a fixed one for the concepts of buildings the default ontology has
// (Room, Wall, Door, ...), else one of a fixed palette chosen by a hash of the name, so that a
// concept gets the same colour in every export and in every format. Spaces have alpha
// kSpaceAlpha, physical objects 1.
Rgba ConceptColor(absl::string_view concept_name, bool space);

inline constexpr double kSpaceAlpha = 0.25;

}  // namespace qstrr::cli

#endif  // QSTRR_CLIENTS_CLI_EXPORT_SCENE_H_
