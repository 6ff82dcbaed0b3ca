#include "clients/cli/export_scene.h"

#include <cstdint>
#include <utility>

namespace qstrr::cli {
namespace {

struct NamedColor {
  absl::string_view concept_name;
  std::array<double, 3> rgb;
};

// The building's parts in the colours of an architect's model: light walls, darker floors, a
// red roof, blue spaces.
constexpr NamedColor kNamed[] = {
    {"Building", {0.80, 0.80, 0.80}},
    {"Storey", {0.55, 0.65, 0.90}},
    {"Room", {0.30, 0.55, 0.95}},
    {"Corridor", {0.35, 0.75, 0.85}},
    {"Wall", {0.85, 0.82, 0.75}},
    {"Floor", {0.50, 0.45, 0.40}},
    {"Ceiling", {0.92, 0.92, 0.90}},
    {"Roof", {0.65, 0.25, 0.20}},
    {"Door", {0.55, 0.35, 0.20}},
    {"Window", {0.60, 0.85, 0.95}},
    {"Stairs", {0.50, 0.50, 0.55}},
    {"Pillar", {0.62, 0.62, 0.62}},
    {"Beam", {0.70, 0.55, 0.35}},
    {"Furniture", {0.80, 0.60, 0.30}},
    {"Robot", {0.95, 0.50, 0.10}},
    {"Camera", {0.20, 0.20, 0.20}},
    {"CameraRangeSpace", {1.00, 0.90, 0.20}},
};

// Distinct hues for the other concepts.
constexpr std::array<double, 3> kPalette[] = {
    {0.90, 0.30, 0.30}, {0.30, 0.70, 0.30}, {0.30, 0.40, 0.90}, {0.90, 0.70, 0.20},
    {0.60, 0.30, 0.80}, {0.20, 0.75, 0.75}, {0.90, 0.45, 0.70}, {0.55, 0.75, 0.20},
    {0.95, 0.55, 0.25}, {0.40, 0.55, 0.65}, {0.70, 0.50, 0.40}, {0.45, 0.35, 0.60},
};

// FNV-1a: unlike std::hash, the same on every platform and in every release.
uint32_t Fnv1a(absl::string_view s) {
  uint32_t h = 2166136261u;
  for (unsigned char c : s) {
    h ^= c;
    h *= 16777619u;
  }
  return h;
}

}  // namespace

size_t ExportScene::vertex_count() const {
  size_t n = 0;
  for (const ExportedEntity& e : entities) n += e.mesh.vertices.size();
  return n;
}

size_t ExportScene::triangle_count() const {
  size_t n = 0;
  for (const ExportedEntity& e : entities) n += e.mesh.triangles.size();
  return n;
}

Rgba ConceptColor(absl::string_view concept_name, bool space) {
  std::array<double, 3> rgb = kPalette[Fnv1a(concept_name) % std::size(kPalette)];
  for (const NamedColor& named : kNamed) {
    if (named.concept_name == concept_name) rgb = named.rgb;
  }
  return {rgb[0], rgb[1], rgb[2], space ? kSpaceAlpha : 1.0};
}

}  // namespace qstrr::cli
