#include "clients/cli/output.h"

#include <algorithm>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "clients/cli/values.h"
#include "google/protobuf/util/json_util.h"

namespace qstrr::cli {

void PrintJson(const google::protobuf::Message& message, std::ostream& out) {
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = false;
  options.always_print_primitive_fields = true;
  std::string json;
  google::protobuf::util::Status status =
      google::protobuf::util::MessageToJsonString(message, &json, options);
  if (!status.ok()) {
    // Only a malformed message (e.g. invalid UTF-8 from the server) can get here.
    json = absl::StrCat("{\"error\":\"cannot print ", message.GetTypeName(), " as JSON\"}");
  }
  out << json << "\n";
}

namespace {

// The columns a UTF-8 string takes on a terminal: its code points (not its bytes: "Küche" is 5
// wide). Wide characters (CJK) would take two; labels of buildings rarely have them.
size_t DisplayWidth(const std::string& s) {
  size_t n = 0;
  for (unsigned char c : s) n += (c & 0xC0) != 0x80;  // every byte but continuation bytes
  return n;
}

}  // namespace

void Table::Print(std::ostream& out) const {
  std::vector<size_t> widths;
  for (const auto& row : rows_) {
    if (widths.size() < row.size()) widths.resize(row.size(), 0);
    for (size_t i = 0; i < row.size(); ++i) widths[i] = std::max(widths[i], DisplayWidth(row[i]));
  }
  for (const auto& row : rows_) {
    std::string line;
    for (size_t i = 0; i < row.size(); ++i) {
      line += row[i];
      if (i + 1 < row.size()) line.append(widths[i] - DisplayWidth(row[i]) + 2, ' ');
    }
    out << line << "\n";
  }
}

std::string TimeOrDash(bool has, const google::protobuf::Timestamp& ts) {
  return has ? FormatTimestamp(ts) : "-";
}

std::string FormatVector(const qstrr::v1::Vector3& v) {
  return absl::StrCat(FormatDouble(v.x()), ",", FormatDouble(v.y()), ",", FormatDouble(v.z()));
}

std::string FormatQuaternion(bool has, const qstrr::v1::Quaternion& q) {
  if (!has) return "1,0,0,0";
  return absl::StrCat(FormatDouble(q.w()), ",", FormatDouble(q.x()), ",", FormatDouble(q.y()), ",",
                      FormatDouble(q.z()));
}

std::string JoinOrDash(const std::vector<std::string>& items) {
  return items.empty() ? "-" : absl::StrJoin(items, ",");
}

std::string ShapeSummary(const qstrr::v1::Shape& shape) {
  using qstrr::v1::Shape;
  switch (shape.kind_case()) {
    case Shape::kMesh: {
      const auto& m = shape.mesh();
      size_t coords = m.vertices_f64_size() > 0 ? m.vertices_f64_size() : m.vertices_f32_size();
      return absl::StrCat("mesh ", coords / 3, " vertices ", m.indices_size() / 3, " triangles");
    }
    case Shape::kBox:
      return absl::StrCat("box ", FormatVector(shape.box().min()), "..",
                          FormatVector(shape.box().max()));
    case Shape::kOrientedBox: {
      const auto& b = shape.oriented_box();
      return absl::StrCat("oriented-box center ", FormatVector(b.center().position()), " q ",
                          FormatQuaternion(b.center().has_orientation(), b.center().orientation()),
                          " half ", FormatVector(b.half_extents()));
    }
    case Shape::kConvexHull:
      return absl::StrCat("hull ", shape.convex_hull().points_size() / 3, " points");
    case Shape::kExtrudedPolygon: {
      const auto& e = shape.extruded_polygon();
      int holes = 0;
      for (const auto& p : e.polygons()) holes += p.holes_size();
      return absl::StrCat("extrude ", e.polygons_size(), " polygon",
                          e.polygons_size() == 1 ? "" : "s", " ", holes, " hole",
                          holes == 1 ? "" : "s", " z ", FormatDouble(e.z_min()), "..",
                          FormatDouble(e.z_max()));
    }
    case Shape::kFrustum: {
      const auto& f = shape.frustum();
      return absl::StrCat("frustum apex ", FormatVector(f.apex().position()), " q ",
                          FormatQuaternion(f.apex().has_orientation(), f.apex().orientation()),
                          " fov ", FormatDouble(f.horizontal_fov()), ",",
                          FormatDouble(f.vertical_fov()), " range ", FormatDouble(f.near()), "..",
                          FormatDouble(f.far()),
                          f.horizontal_pixels() > 0
                              ? absl::StrCat(" px ", f.horizontal_pixels(), "x", f.vertical_pixels())
                              : "");
    }
    case Shape::KIND_NOT_SET:
      break;
  }
  return "-";
}

std::string WhereInInput(const std::string& message, const std::regex& item,
                         const std::vector<int>& lines, const std::string& name) {
  if (lines.empty()) return "";
  std::smatch m;
  if (std::regex_search(message, m, item)) {
    for (size_t g = 1; g < m.size(); ++g) {
      size_t k = 0;
      if (m[g].matched && absl::SimpleAtoi(m[g].str(), &k) && k < lines.size()) {
        return absl::StrCat(" (", name, ":", lines[k], ")");
      }
    }
  }
  if (lines.size() == 1) return absl::StrCat(" (", name, ":", lines.front(), ")");
  return absl::StrCat(" (the batch of ", name, " lines ", lines.front(), "-", lines.back(), ")");
}

}  // namespace qstrr::cli
