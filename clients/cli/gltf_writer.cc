#include "clients/cli/gltf_writer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <tuple>
#include <utility>
#include <vector>

#include "Eigen/Geometry"
#include "absl/strings/str_cat.h"
#include "clients/cli/json_object.h"

namespace qstrr::cli {
namespace {

// glTF's enumerations (the specification's accessor.componentType, bufferView.target,
// primitive.mode).
constexpr int kFloat = 5126;
constexpr int kUnsignedInt = 5125;
constexpr int kArrayBuffer = 34962;
constexpr int kElementArrayBuffer = 34963;
constexpr int kTriangles = 4;

constexpr uint32_t kGlbMagic = 0x46546C67;   // "glTF"
constexpr uint32_t kChunkJson = 0x4E4F534A;  // "JSON"
constexpr uint32_t kChunkBin = 0x004E4942;   // "BIN\0"

void AppendU32(uint32_t v, std::string* out) {
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}

void AppendF32(float f, std::string* out) {
  uint32_t bits;
  std::memcpy(&bits, &f, sizeof bits);
  AppendU32(bits, out);
}

// Z-up to Y-up: a rotation by -90 degrees about x.
Eigen::Vector3d ToYUp(const Eigen::Vector3d& p) { return {p.x(), p.z(), -p.y()}; }

const Eigen::Quaterniond& YUpRotation() {
  static const Eigen::Quaterniond q(std::sqrt(0.5), -std::sqrt(0.5), 0, 0);
  return q;
}

std::string Floats(const std::array<float, 3>& v) {
  return JsonObject::Array(
      {JsonObject::Number(v[0]), JsonObject::Number(v[1]), JsonObject::Number(v[2])});
}

std::string Numbers(std::initializer_list<double> values) {
  std::vector<std::string> items;
  for (double v : values) items.push_back(JsonObject::Number(v));
  return JsonObject::Array(items);
}

std::string Material(const std::string& concept_name, bool space) {
  const Rgba c = ConceptColor(concept_name, space);
  JsonObject pbr;
  pbr.Add("baseColorFactor", Numbers({c[0], c[1], c[2], c[3]}));
  pbr.AddNumber("metallicFactor", 0);
  pbr.AddNumber("roughnessFactor", 0.9);
  JsonObject m;
  m.AddString("name", concept_name);
  m.Add("pbrMetallicRoughness", pbr.ToString());
  if (c[3] < 1) {
    m.AddString("alphaMode", "BLEND");
    m.AddBool("doubleSided", true);  // the far side of a room seen through its near side
  }
  return m.ToString();
}

// A posed entity's node transform in Y-up: C * pose * C^-1 for the rotation C of ToYUp.
void AddTransform(const geometry::Pose& pose, JsonObject* node) {
  const Eigen::Vector3d t = ToYUp(pose.translation);
  const Eigen::Quaterniond r =
      (YUpRotation() * pose.rotation.normalized() * YUpRotation().conjugate()).normalized();
  node->Add("translation", Numbers({t.x(), t.y(), t.z()}));
  node->Add("rotation", Numbers({r.x(), r.y(), r.z(), r.w()}));  // glTF: x, y, z, w
}

}  // namespace

GltfDocument BuildGltf(const ExportScene& scene) {
  GltfDocument doc;
  std::map<std::string, size_t> material_of;  // concept -> index, in the order of first use
  std::vector<std::string> materials, nodes, meshes, accessors, views, scene_nodes;
  for (const ExportedEntity& e : scene.entities) {
    if (e.mesh.triangles.empty()) continue;
    auto [it, added] = material_of.try_emplace(e.concept_name, materials.size());
    if (added) materials.push_back(Material(e.concept_name, e.space));

    // The positions, and their bounds as the floats written: a reader checks min and max
    // against the data exactly.
    const size_t positions_offset = doc.bin.size();
    std::array<float, 3> lo, hi;
    lo.fill(std::numeric_limits<float>::infinity());
    hi.fill(-std::numeric_limits<float>::infinity());
    for (const Eigen::Vector3d& v : e.mesh.vertices) {
      const Eigen::Vector3d p = ToYUp(v);
      for (int k = 0; k < 3; ++k) {
        const float f = static_cast<float>(p[k]);
        lo[k] = std::min(lo[k], f);
        hi[k] = std::max(hi[k], f);
        AppendF32(f, &doc.bin);
      }
    }
    const size_t indices_offset = doc.bin.size();
    for (const auto& t : e.mesh.triangles) {
      for (uint32_t index : t) AppendU32(index, &doc.bin);
    }
    const size_t view = views.size();
    for (auto [offset, end, target] :
         {std::tuple{positions_offset, indices_offset, kArrayBuffer},
          std::tuple{indices_offset, doc.bin.size(), kElementArrayBuffer}}) {
      JsonObject v;
      v.AddInt("buffer", 0);
      v.AddInt("byteOffset", offset);
      v.AddInt("byteLength", end - offset);
      v.AddInt("target", target);
      views.push_back(v.ToString());
    }
    JsonObject positions;
    positions.AddInt("bufferView", view);
    positions.AddInt("componentType", kFloat);
    positions.AddInt("count", e.mesh.vertices.size());
    positions.AddString("type", "VEC3");
    positions.Add("min", Floats(lo));
    positions.Add("max", Floats(hi));
    JsonObject indices;
    indices.AddInt("bufferView", view + 1);
    indices.AddInt("componentType", kUnsignedInt);
    indices.AddInt("count", 3 * e.mesh.triangles.size());
    indices.AddString("type", "SCALAR");
    const size_t accessor = accessors.size();
    accessors.push_back(positions.ToString());
    accessors.push_back(indices.ToString());

    JsonObject attributes;
    attributes.AddInt("POSITION", accessor);
    JsonObject primitive;
    primitive.Add("attributes", attributes.ToString());
    primitive.AddInt("indices", accessor + 1);
    primitive.AddInt("material", it->second);
    primitive.AddInt("mode", kTriangles);
    JsonObject mesh;
    mesh.AddString("name", e.id);
    mesh.Add("primitives", JsonObject::Array({primitive.ToString()}));

    JsonObject extras;
    extras.AddString("id", e.id);
    extras.AddString("concept", e.concept_name);
    extras.AddString("label", e.label);
    extras.AddString("building", scene.building_id);
    JsonObject node;
    node.AddString("name", e.id);
    node.AddInt("mesh", meshes.size());
    if (e.pose) AddTransform(*e.pose, &node);
    node.Add("extras", extras.ToString());

    scene_nodes.push_back(absl::StrCat(nodes.size()));
    meshes.push_back(mesh.ToString());
    nodes.push_back(node.ToString());
  }

  JsonObject asset;
  asset.AddString("version", "2.0");
  asset.AddString("generator", "qstrr");
  JsonObject scene_extras;
  scene_extras.AddString("building", scene.building_id);
  scene_extras.AddString("up", "Y (qstrr's Z-up coordinates as (x, z, -y))");
  JsonObject gltf_scene;
  gltf_scene.AddString("name", scene.building_id);
  gltf_scene.Add("nodes", JsonObject::Array(scene_nodes));
  gltf_scene.Add("extras", scene_extras.ToString());
  JsonObject root;
  root.Add("asset", asset.ToString());
  root.AddInt("scene", 0);
  root.Add("scenes", JsonObject::Array({gltf_scene.ToString()}));
  // Empty arrays are not allowed in glTF: each is written only when it has items.
  for (const auto& [name, items] :
       {std::pair{"nodes", &nodes}, std::pair{"meshes", &meshes},
        std::pair{"materials", &materials}, std::pair{"accessors", &accessors},
        std::pair{"bufferViews", &views}}) {
    if (!items->empty()) root.Add(name, JsonObject::Array(*items));
  }
  if (!doc.bin.empty()) {
    JsonObject buffer;
    buffer.AddInt("byteLength", doc.bin.size());
    root.Add("buffers", JsonObject::Array({buffer.ToString()}));
  }
  doc.json = root.ToString();
  return doc;
}

absl::StatusOr<std::string> PackGlb(absl::string_view json, absl::string_view bin) {
  auto padded = [](size_t n) { return (n + 3) / 4 * 4; };
  const size_t json_length = padded(json.size());
  const size_t bin_length = padded(bin.size());
  const size_t total = 12 + 8 + json_length + (bin.empty() ? 0 : 8 + bin_length);
  if (total > std::numeric_limits<uint32_t>::max()) {
    return absl::OutOfRangeError(
        absl::StrCat("the GLB file would have ", total, " bytes; the format holds at most 4 GiB"));
  }
  std::string out;
  out.reserve(total);
  AppendU32(kGlbMagic, &out);
  AppendU32(2, &out);
  AppendU32(static_cast<uint32_t>(total), &out);
  AppendU32(static_cast<uint32_t>(json_length), &out);
  AppendU32(kChunkJson, &out);
  out.append(json.data(), json.size());
  out.append(json_length - json.size(), ' ');
  if (!bin.empty()) {
    AppendU32(static_cast<uint32_t>(bin_length), &out);
    AppendU32(kChunkBin, &out);
    out.append(bin.data(), bin.size());
    out.append(bin_length - bin.size(), '\0');
  }
  return out;
}

}  // namespace qstrr::cli
