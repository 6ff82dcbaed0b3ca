#include "server/request_limits.h"

#include <string>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "google/protobuf/descriptor.h"
#include "ontology/limits.h"
#include "server/status.h"

namespace qstrr::server {
namespace {

using google::protobuf::FieldDescriptor;
using google::protobuf::Message;
using google::protobuf::Reflection;

absl::Status CheckMessage(const Message& m, const std::string& path) {
  const Reflection* reflection = m.GetReflection();
  std::vector<const FieldDescriptor*> fields;
  reflection->ListFields(m, &fields);  // the fields that are set
  for (const FieldDescriptor* f : fields) {
    const std::string name =
        path.empty() ? std::string(f->name()) : absl::StrCat(path, ".", f->name());
    if (f->cpp_type() == FieldDescriptor::CPPTYPE_STRING &&
        f->type() == FieldDescriptor::TYPE_STRING) {
      const std::size_t max = MaxStringLength(f->name());
      std::string scratch;
      if (f->is_repeated()) {
        for (int i = 0; i < reflection->FieldSize(m, f); ++i) {
          const std::string& s = reflection->GetRepeatedStringReference(m, f, i, &scratch);
          if (auto st = ontology::CheckLength(absl::StrCat(name, "[", i, "]"), s, max); !st.ok()) {
            return st;
          }
        }
      } else {
        const std::string& s = reflection->GetStringReference(m, f, &scratch);
        if (auto st = ontology::CheckLength(name, s, max); !st.ok()) return st;
      }
    } else if (f->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE) {
      if (f->is_repeated()) {
        for (int i = 0; i < reflection->FieldSize(m, f); ++i) {
          if (auto st = CheckMessage(reflection->GetRepeatedMessage(m, f, i),
                                     absl::StrCat(name, "[", i, "]"));
              !st.ok()) {
            return st;
          }
        }
      } else if (auto st = CheckMessage(reflection->GetMessage(m, f), name); !st.ok()) {
        return st;
      }
    }
  }
  return absl::OkStatus();
}

absl::Status TooMany(absl::string_view field, int64_t count, absl::string_view what, int64_t limit,
                     absl::string_view flag) {
  return absl::ResourceExhaustedError(
      absl::StrCat(field, ": ", count, " ", what, "; at most ", limit, " (qstrrd --", flag, ")"));
}

}  // namespace

std::size_t MaxStringLength(absl::string_view field) {
  if (field == "text") return ontology::kMaxOntologyTextLength;
  if (field == "doc" || field == "page_token") return ontology::kMaxDocLength;
  if (field == "label" || field == "source" || field == "material") {
    return ontology::kMaxLabelLength;
  }
  if (field == "frame_id") return ontology::kMaxNameLength;
  if (field == "id" || absl::EndsWith(field, "_id") || absl::EndsWith(field, "_ids")) {
    return ontology::kMaxIdLength;
  }
  return ontology::kMaxNameLength;
}

absl::Status CheckStringLimits(const Message& request) { return CheckMessage(request, ""); }

grpc::Status CheckRequest(const Message& request) {
  return ToGrpcStatus(CheckStringLimits(request));
}

absl::Status CheckShapeSize(const v1::Shape& shape, const ShapeLimits& limits,
                            absl::string_view field) {
  int64_t points = 0, triangles = 0;
  absl::string_view kind;
  switch (shape.kind_case()) {
    case v1::Shape::kMesh:
      kind = "mesh";
      points = (shape.mesh().vertices_f32_size() + shape.mesh().vertices_f64_size()) / 3;
      triangles = shape.mesh().indices_size() / 3;
      break;
    case v1::Shape::kConvexHull:
      kind = "convex_hull";
      points = shape.convex_hull().points_size() / 3;
      break;
    case v1::Shape::kExtrudedPolygon:
      kind = "extruded_polygon";
      for (const auto& p : shape.extruded_polygon().polygons()) {
        points += p.outer().xy_size() / 2;
        for (const auto& h : p.holes()) points += h.xy_size() / 2;
      }
      break;
    default:
      return absl::OkStatus();
  }
  const std::string where = absl::StrCat(field, ".", kind);
  if (points > limits.max_points) {
    return TooMany(where, points, "points", limits.max_points, "max_shape_points");
  }
  if (triangles > limits.max_triangles) {
    return TooMany(where, triangles, "triangles", limits.max_triangles, "max_shape_triangles");
  }
  return absl::OkStatus();
}

}  // namespace qstrr::server
