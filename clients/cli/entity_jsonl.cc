#include "clients/cli/entity_jsonl.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "clients/cli/shape_flags.h"
#include "google/protobuf/struct.pb.h"
#include "google/protobuf/util/json_util.h"

namespace qstrr::cli {
namespace {

using google::protobuf::Value;

const char* const kKeys[] = {"id",      "concept",  "label",    "building",      "box",
                             "oriented_box", "mesh", "shape", "mass", "center_of_mass",
                             "inertia", "material", "friction", "restitution", "opaque"};
const char* const kShapeKeys[] = {"box", "oriented_box", "mesh", "shape"};

absl::Status Wrong(absl::string_view key, absl::string_view expected) {
  return absl::InvalidArgumentError(absl::StrCat("\"", key, "\": expected ", expected));
}

absl::StatusOr<std::string> String(absl::string_view key, const Value& v) {
  if (v.kind_case() != Value::kStringValue) return Wrong(key, "a string");
  return v.string_value();
}

absl::StatusOr<double> Number(absl::string_view key, const Value& v) {
  if (v.kind_case() != Value::kNumberValue || !std::isfinite(v.number_value())) {
    return Wrong(key, "a number");
  }
  return v.number_value();
}

// Exactly `n` numbers.
absl::StatusOr<std::vector<double>> Numbers(absl::string_view key, const Value& v, int n) {
  const std::string expected = absl::StrCat("a list of ", n, " numbers");
  if (v.kind_case() != Value::kListValue || v.list_value().values_size() != n) {
    return Wrong(key, expected);
  }
  std::vector<double> out;
  for (const Value& item : v.list_value().values()) {
    if (item.kind_case() != Value::kNumberValue) return Wrong(key, expected);
    out.push_back(item.number_value());
  }
  return out;
}

absl::Status ReadShape(absl::string_view key, const Value& v, const std::string& mesh_dir,
                       qstrr::v1::Shape* shape) {
  if (key == "box") {
    auto n = Numbers(key, v, 6);
    if (!n.ok()) return n.status();
    SetVector(*n, 0, shape->mutable_box()->mutable_min());
    SetVector(*n, 3, shape->mutable_box()->mutable_max());
  } else if (key == "oriented_box") {
    auto n = Numbers(key, v, 10);
    if (!n.ok()) return n.status();
    auto* box = shape->mutable_oriented_box();
    SetVector(*n, 0, box->mutable_center()->mutable_position());
    SetQuaternion(*n, 3, box->mutable_center()->mutable_orientation());
    SetVector(*n, 7, box->mutable_half_extents());
  } else if (key == "mesh") {
    auto path = String(key, v);
    if (!path.ok()) return path.status();
    std::filesystem::path p(*path);
    if (p.is_relative() && !mesh_dir.empty()) p = std::filesystem::path(mesh_dir) / p;
    auto mesh = ReadMeshFile(p.string());
    if (!mesh.ok()) return absl::InvalidArgumentError(absl::StrCat("\"mesh\": ", mesh.status().message()));
    *shape->mutable_mesh() = *std::move(mesh);
  } else {  // "shape"
    if (v.kind_case() != Value::kStructValue) return Wrong(key, "a qstrr.v1.Shape object");
    std::string json;
    if (!google::protobuf::util::MessageToJsonString(v.struct_value(), &json).ok()) {
      return Wrong(key, "a qstrr.v1.Shape object");
    }
    auto parsed = ParseShapeJson(json, "\"shape\"");
    if (!parsed.ok()) return parsed.status();
    *shape = *std::move(parsed);
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<bool> ParseEntityLine(absl::string_view line, const std::string& mesh_dir,
                                     qstrr::v1::Entity* entity) {
  line = absl::StripAsciiWhitespace(line);
  if (line.empty() || line[0] == '#') return false;
  if (line[0] != '{') return absl::InvalidArgumentError("expected a JSON object {...}");
  google::protobuf::Struct object;
  if (auto s = google::protobuf::util::JsonStringToMessage(std::string(line), &object); !s.ok()) {
    return absl::InvalidArgumentError(
        absl::StrCat("not a JSON object: ", std::string(s.message())));
  }
  const auto& fields = object.fields();
  for (const auto& [key, value] : fields) {
    if (std::find(std::begin(kKeys), std::end(kKeys), key) == std::end(kKeys)) {
      return absl::InvalidArgumentError(absl::StrCat("unknown key \"", key, "\" (one of: ",
                                                     absl::StrJoin(kKeys, ", "), ")"));
    }
  }
  entity->Clear();
  auto concept_name = fields.contains("concept") ? String("concept", fields.at("concept"))
                                                 : absl::InvalidArgumentError("\"concept\" is missing");
  if (!concept_name.ok()) return concept_name.status();
  entity->set_concept_name(*concept_name);
  for (const char* key : {"id", "label", "building"}) {
    if (!fields.contains(key)) continue;
    auto s = String(key, fields.at(key));
    if (!s.ok()) return s.status();
    if (key == absl::string_view("id")) {
      entity->set_id(*s);
    } else if (key == absl::string_view("label")) {
      entity->set_label(*s);
    } else {
      entity->set_building_id(*s);
    }
  }
  const char* shape_key = nullptr;
  for (const char* key : kShapeKeys) {
    if (!fields.contains(key)) continue;
    if (shape_key != nullptr) {
      return absl::InvalidArgumentError(
          absl::StrCat("\"", shape_key, "\" and \"", key, "\" both give a shape; give one"));
    }
    shape_key = key;
  }
  if (shape_key != nullptr) {
    if (auto s = ReadShape(shape_key, fields.at(shape_key), mesh_dir, entity->mutable_shape());
        !s.ok()) {
      return s;
    }
  }
  qstrr::v1::PhysicalAttributes* a = entity->mutable_attributes();
  if (fields.contains("mass")) {
    auto v = Number("mass", fields.at("mass"));
    if (!v.ok()) return v.status();
    a->set_mass(*v);
  }
  if (fields.contains("center_of_mass")) {
    auto v = Numbers("center_of_mass", fields.at("center_of_mass"), 3);
    if (!v.ok()) return v.status();
    SetVector(*v, 0, a->mutable_center_of_mass());
  }
  if (fields.contains("inertia")) {
    auto v = Numbers("inertia", fields.at("inertia"), 9);
    if (!v.ok()) return v.status();
    a->mutable_inertia()->Assign(v->begin(), v->end());
  }
  if (fields.contains("material")) {
    auto v = String("material", fields.at("material"));
    if (!v.ok()) return v.status();
    a->set_material(*v);
  }
  for (const char* key : {"friction", "restitution"}) {
    if (!fields.contains(key)) continue;
    auto v = Number(key, fields.at(key));
    if (!v.ok()) return v.status();
    if (key == absl::string_view("friction")) {
      a->set_friction(*v);
    } else {
      a->set_restitution(*v);
    }
  }
  if (fields.contains("opaque")) {
    const Value& v = fields.at("opaque");
    if (v.kind_case() != Value::kBoolValue) return Wrong("opaque", "true or false");
    a->set_opaque(v.bool_value());
  }
  if (a->ByteSizeLong() == 0) entity->clear_attributes();
  return true;
}

}  // namespace qstrr::cli
