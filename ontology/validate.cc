#include "ontology/validate.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <variant>

#include "absl/strings/ascii.h"
#include "absl/strings/escaping.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/string_view.h"
#include "ontology/limits.h"

namespace qstrr::ontology {
namespace {

absl::Status Invalid(absl::string_view message) { return absl::InvalidArgumentError(message); }

absl::Status CheckFinite(double v, absl::string_view what) {
  if (std::isfinite(v)) return absl::OkStatus();
  return Invalid(absl::StrCat(what, " is ", std::isnan(v) ? "NaN" : "infinite"));
}

absl::Status CheckFinite(const Vec3& v, absl::string_view what) {
  static constexpr const char* kAxes[] = {"x", "y", "z"};
  const double xyz[] = {v.x, v.y, v.z};
  for (int i = 0; i < 3; ++i) {
    if (auto s = CheckFinite(xyz[i], absl::StrCat(what, ".", kAxes[i])); !s.ok()) return s;
  }
  return absl::OkStatus();
}

// Checks a flat array of `dim`-tuples: its length and that every number is finite.
absl::Status CheckTuples(const std::vector<double>& values, int dim, absl::string_view what,
                         absl::string_view item) {
  if (values.size() % dim != 0) {
    return Invalid(
        absl::StrFormat("%s has %d numbers, not a multiple of %d", what, values.size(), dim));
  }
  static constexpr const char* kAxes[] = {"x", "y", "z"};
  for (size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      return Invalid(absl::StrCat(what, ": ", item, " ", i / dim, " has ", kAxes[i % dim], " ",
                                  std::isnan(values[i]) ? "NaN" : "infinite"));
    }
  }
  return absl::OkStatus();
}

absl::Status CheckRing(const Ring& ring, absl::string_view what) {
  if (auto s = CheckTuples(ring.xy, 2, what, "point"); !s.ok()) return s;
  if (ring.xy.size() < 6) {
    return Invalid(
        absl::StrCat(what, " has ", ring.xy.size() / 2, " points; a ring needs at least 3"));
  }
  return absl::OkStatus();
}

struct ShapeChecker {
  absl::Status operator()(const std::monostate&) const { return absl::OkStatus(); }

  absl::Status operator()(const MeshShape& m) const {
    if (auto s = CheckTuples(m.vertices, 3, "mesh vertices", "vertex"); !s.ok()) return s;
    if (m.indices.size() % 3 != 0) {
      return Invalid(
          absl::StrFormat("mesh indices: %d indices, not a multiple of 3", m.indices.size()));
    }
    if (m.indices.empty()) return Invalid("mesh has no triangles");
    const size_t n = m.vertices.size() / 3;
    for (size_t i = 0; i < m.indices.size(); ++i) {
      if (m.indices[i] >= n) {
        return Invalid(absl::StrFormat(
            "mesh indices: triangle %d (index %d) refers to vertex %d, but there are %d vertices",
            i / 3, i, m.indices[i], n));
      }
    }
    return absl::OkStatus();
  }

  absl::Status operator()(const BoxShape& b) const {
    if (auto s = CheckFinite(b.min, "box min"); !s.ok()) return s;
    if (auto s = CheckFinite(b.max, "box max"); !s.ok()) return s;
    if (!(b.min.x < b.max.x && b.min.y < b.max.y && b.min.z < b.max.z)) {
      return Invalid("box: min must be below max on every axis (a box has volume)");
    }
    return absl::OkStatus();
  }

  absl::Status operator()(const OrientedBoxShape& b) const {
    Pose center = b.center;
    if (auto s = ValidatePose(center); !s.ok()) {
      return Invalid(absl::StrCat("oriented box center: ", s.message()));
    }
    if (auto s = CheckFinite(b.half_extents, "oriented box half_extents"); !s.ok()) return s;
    if (!(b.half_extents.x > 0 && b.half_extents.y > 0 && b.half_extents.z > 0)) {
      return Invalid("oriented box: half_extents must be positive on every axis");
    }
    return absl::OkStatus();
  }

  absl::Status operator()(const ConvexHullShape& h) const {
    if (auto s = CheckTuples(h.points, 3, "convex hull points", "point"); !s.ok()) return s;
    if (h.points.size() < 12) {
      return Invalid(absl::StrCat("convex hull has ", h.points.size() / 3,
                                  " points; a hull with volume needs at least 4"));
    }
    return absl::OkStatus();
  }

  absl::Status operator()(const ExtrudedPolygonShape& e) const {
    if (auto s = CheckFinite(e.z_min, "extruded polygon z_min"); !s.ok()) return s;
    if (auto s = CheckFinite(e.z_max, "extruded polygon z_max"); !s.ok()) return s;
    if (!(e.z_min < e.z_max)) return Invalid("extruded polygon: z_min must be below z_max");
    if (e.polygons.empty()) return Invalid("extruded polygon has no polygon");
    for (size_t p = 0; p < e.polygons.size(); ++p) {
      const auto& polygon = e.polygons[p];
      if (auto s = CheckRing(polygon.outer, absl::StrCat("polygon ", p, " outer ring")); !s.ok()) {
        return s;
      }
      for (size_t h = 0; h < polygon.holes.size(); ++h) {
        if (auto s = CheckRing(polygon.holes[h], absl::StrCat("polygon ", p, " hole ", h));
            !s.ok()) {
          return s;
        }
      }
    }
    return absl::OkStatus();
  }

  absl::Status operator()(const FrustumShape& f) const {
    Pose apex = f.apex;
    if (auto s = ValidatePose(apex); !s.ok()) {
      return Invalid(absl::StrCat("frustum apex: ", s.message()));
    }
    for (auto [v, name] :
         {std::pair{f.horizontal_fov, "horizontal_fov"}, std::pair{f.vertical_fov, "vertical_fov"},
          std::pair{f.near, "near"}, std::pair{f.far, "far"}}) {
      if (auto s = CheckFinite(v, absl::StrCat("frustum ", name)); !s.ok()) return s;
    }
    if (!(f.horizontal_fov > 0 && f.horizontal_fov < M_PI && f.vertical_fov > 0 &&
          f.vertical_fov < M_PI)) {
      return Invalid(absl::StrFormat(
          "frustum: horizontal_fov %g and vertical_fov %g must be in (0, pi) radians",
          f.horizontal_fov, f.vertical_fov));
    }
    if (!(f.near >= 0 && f.near < f.far)) {
      return Invalid("frustum: needs 0 <= near < far");
    }
    if ((f.horizontal_pixels == 0) != (f.vertical_pixels == 0)) {
      return Invalid(absl::StrFormat(
          "frustum: horizontal_pixels %u and vertical_pixels %u: give both (the sensor's "
          "resolution) or neither",
          f.horizontal_pixels, f.vertical_pixels));
    }
    constexpr uint32_t kMaxPixels = 100'000;
    if (f.horizontal_pixels > kMaxPixels || f.vertical_pixels > kMaxPixels) {
      return Invalid(absl::StrFormat(
          "frustum: a resolution of %u x %u pixels is above %u on a side", f.horizontal_pixels,
          f.vertical_pixels, kMaxPixels));
    }
    return absl::OkStatus();
  }
};

}  // namespace

absl::Status ValidateId(absl::string_view id) {
  if (id.empty()) return Invalid("id is empty");
  if (id.size() > kMaxIdLength) {
    return Invalid(absl::StrCat("id is ", id.size(), " characters; at most ", kMaxIdLength));
  }
  for (size_t i = 0; i < id.size(); ++i) {
    char c = id[i];
    bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
              c == '_' || c == '.' || c == ':' || c == '-';
    if (!ok) {
      return Invalid(absl::StrFormat(
          "id %s has '%c' at position %d (allowed: letters, digits, _ . : -)", Quote(id), c, i));
    }
  }
  return absl::OkStatus();
}

absl::Status ValidateFrameId(absl::string_view frame_id) {
  if (frame_id.empty()) return Invalid("frame_id is empty (every pose names its frame)");
  if (frame_id.size() > kMaxNameLength) {
    return Invalid(absl::StrCat("frame_id is longer than ", kMaxNameLength, " characters"));
  }
  for (char c : frame_id) {
    if (c <= ' ' || c > '~') {
      // At most kMaxNameLength bytes (checked above), each shown as ASCII.
      return Invalid(absl::StrCat("frame_id '", absl::CHexEscape(frame_id),
                                  "' has a space or non-printable character"));
    }
  }
  return absl::OkStatus();
}

absl::Status ValidatePose(Pose& pose) {
  if (auto s = CheckFinite(pose.position, "position"); !s.ok()) return s;
  Quat& q = pose.orientation;
  for (auto [v, name] :
       {std::pair{q.w, "w"}, std::pair{q.x, "x"}, std::pair{q.y, "y"}, std::pair{q.z, "z"}}) {
    if (auto s = CheckFinite(v, absl::StrCat("orientation.", name)); !s.ok()) return s;
  }
  double norm = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  if (std::abs(norm - 1.0) > 1e-6) {
    return Invalid(absl::StrFormat("orientation is not a unit quaternion (norm %.9g)", norm));
  }
  q = Quat{q.w / norm, q.x / norm, q.y / norm, q.z / norm};
  return absl::OkStatus();
}

absl::Status ValidateShape(const Shape& shape) { return std::visit(ShapeChecker{}, shape); }

absl::Status ValidateAttributes(const PhysicalAttributes& a) {
  if (a.mass) {
    if (auto s = CheckFinite(*a.mass, "mass"); !s.ok()) return s;
    if (*a.mass < 0) return Invalid("mass is negative");
  }
  if (a.center_of_mass) {
    if (auto s = CheckFinite(*a.center_of_mass, "center_of_mass"); !s.ok()) return s;
  }
  if (!a.inertia.empty()) {
    if (a.inertia.size() != 9) {
      return Invalid(absl::StrCat("inertia has ", a.inertia.size(),
                                  " numbers; a 3x3 tensor has 9 (row-major)"));
    }
    for (size_t i = 0; i < 9; ++i) {
      if (auto s = CheckFinite(a.inertia[i], absl::StrCat("inertia[", i, "]")); !s.ok()) return s;
    }
    for (int r = 0; r < 3; ++r) {
      for (int c = r + 1; c < 3; ++c) {
        double x = a.inertia[r * 3 + c], y = a.inertia[c * 3 + r];
        if (std::abs(x - y) > 1e-9 * std::max({1.0, std::abs(x), std::abs(y)})) {
          return Invalid(absl::StrFormat("inertia is not symmetric: [%d][%d]=%g but [%d][%d]=%g", r,
                                         c, x, c, r, y));
        }
      }
    }
  }
  if (a.friction) {
    if (auto s = CheckFinite(*a.friction, "friction"); !s.ok()) return s;
    if (*a.friction < 0) return Invalid("friction is negative");
  }
  if (a.restitution) {
    if (auto s = CheckFinite(*a.restitution, "restitution"); !s.ok()) return s;
    if (*a.restitution < 0 || *a.restitution > 1) return Invalid("restitution must be in [0, 1]");
  }
  return absl::OkStatus();
}

absl::Status WithField(absl::string_view field, const absl::Status& s) {
  return absl::Status(s.code(), absl::StrCat(field, ": ", s.message()));
}

std::string GenerateId(absl::string_view prefix) {
  thread_local std::mt19937_64 random{std::random_device{}()};
  return absl::StrFormat("%s-%012x", absl::AsciiStrToLower(prefix), random() & 0xffffffffffffULL);
}

}  // namespace qstrr::ontology
