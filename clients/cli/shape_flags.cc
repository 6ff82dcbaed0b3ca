#include "clients/cli/shape_flags.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "clients/cli/values.h"
#include "geometry/mesh_io.h"
#include "google/protobuf/util/json_util.h"

namespace qstrr::cli {
namespace {

const char* const kShapeFlagNames[] = {"--box",     "--oriented-box", "--hull",      "--extrude",
                                       "--frustum", "--mesh",         "--shape-json"};

absl::StatusOr<std::string> ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::InvalidArgumentError(absl::StrCat("cannot open ", path));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return absl::InvalidArgumentError(absl::StrCat("cannot read ", path));
  return text.str();
}

absl::StatusOr<qstrr::v1::Ring> ParseRing(absl::string_view text, absl::string_view where) {
  qstrr::v1::Ring ring;
  std::vector<std::string> points = SplitTrimmed(text, ',');
  for (size_t i = 0; i < points.size(); ++i) {
    std::vector<std::string> xy =
        absl::StrSplit(points[i], absl::ByAnyChar(" \t"), absl::SkipEmpty());
    absl::StatusOr<double> x = xy.size() == 2 ? ParseDouble(xy[0]) : absl::InvalidArgumentError("");
    absl::StatusOr<double> y = xy.size() == 2 ? ParseDouble(xy[1]) : absl::InvalidArgumentError("");
    if (!x.ok() || !y.ok()) {
      return absl::InvalidArgumentError(absl::StrCat(where, " point ", i + 1, ": \"", points[i],
                                                     "\" is not \"X Y\" (two numbers)"));
    }
    ring.add_xy(*x);
    ring.add_xy(*y);
  }
  int n = ring.xy_size();
  if (n >= 8 && ring.xy(0) == ring.xy(n - 2) && ring.xy(1) == ring.xy(n - 1)) {
    ring.mutable_xy()->Truncate(n - 2);  // the closing point repeats the first
  }
  if (ring.xy_size() < 6) {
    return absl::InvalidArgumentError(
        absl::StrCat(where, ": a ring needs at least 3 distinct points"));
  }
  return ring;
}

}  // namespace

void SetVector(const std::vector<double>& v, size_t at, qstrr::v1::Vector3* out) {
  out->set_x(v[at]);
  out->set_y(v[at + 1]);
  out->set_z(v[at + 2]);
}

void SetQuaternion(const std::vector<double>& v, size_t at, qstrr::v1::Quaternion* out) {
  out->set_w(v[at]);
  out->set_x(v[at + 1]);
  out->set_y(v[at + 2]);
  out->set_z(v[at + 3]);
}


std::vector<FlagSpec> ShapeFlags() {
  return {
      {"--box", "minx,miny,minz,maxx,maxy,maxz", "an axis-aligned box of the local frame"},
      {"--oriented-box", "cx,cy,cz,qw,qx,qy,qz,hx,hy,hz",
       "a box: center, orientation (unit quaternion), half extents"},
      {"--hull", "x,y,z,x,y,z,...", "the convex hull of the points"},
      {"--extrude", "\"X Y, X Y, ...; HOLE... | POLYGON...\"",
       "polygons with holes in the xy plane, extruded between the heights of --z"},
      {"--z", "MIN,MAX", "the heights of --extrude"},
      {"--frustum", "x,y,z,qw,qx,qy,qz,hfov,vfov,near,far",
       "a camera range space: apex pose, looking along its +x; fields of view in radians"},
      {"--pixels", "W,H",
       "the --frustum camera's sensor resolution, for its DORI zones (coverage --level)"},
      {"--mesh", "FILE", "a closed triangle mesh from an OFF, PLY or OBJ file"},
      {"--shape-json", "FILE", "a qstrr.v1.Shape in protobuf JSON"},
  };
}

std::vector<FlagSpec> AttributeFlags() {
  return {
      {"--mass", "KG", "mass in kilograms"},
      {"--center-of-mass", "x,y,z", "center of mass in the local frame, metres"},
      {"--inertia", "I11,I12,...,I33",
       "inertia tensor about the center of mass, 9 numbers "
       "row-major, kg m^2"},
      {"--material", "NAME", "material name"},
      {"--friction", "MU", "friction coefficient of the material"},
      {"--restitution", "E", "coefficient of restitution of the material"},
      {"--opaque", "true|false",
       "whether it blocks the cameras' view, overriding its concept's (a glass wall: false)"},
  };
}

bool ReadShapeFlags(ArgReader& r, qstrr::v1::Shape* shape) {
  std::string given;
  for (const char* name : kShapeFlagNames) {
    if (!r.Has(name)) continue;
    if (!given.empty()) {
      r.Fail(absl::StrCat(given, " and ", name, " both give a shape; give one"));
      return false;
    }
    given = name;
  }
  if (r.Has("--z") && given != "--extrude") {
    r.Fail("--z is the height range of --extrude and needs it");
    return false;
  }
  if (r.Has("--pixels") && given != "--frustum") {
    r.Fail("--pixels is the sensor resolution of a --frustum and needs it");
    return false;
  }
  if (given.empty() || !r.ok()) return false;

  if (given == "--box") {
    std::vector<double> v = r.Numbers(given, 6);
    if (!r.ok()) return false;
    SetVector(v, 0, shape->mutable_box()->mutable_min());
    SetVector(v, 3, shape->mutable_box()->mutable_max());
  } else if (given == "--oriented-box") {
    std::vector<double> v = r.Numbers(given, 10);
    if (!r.ok()) return false;
    auto* box = shape->mutable_oriented_box();
    SetVector(v, 0, box->mutable_center()->mutable_position());
    SetQuaternion(v, 3, box->mutable_center()->mutable_orientation());
    SetVector(v, 7, box->mutable_half_extents());
  } else if (given == "--hull") {
    std::vector<double> v = r.NumberMultiple(given, 3);
    if (!r.ok()) return false;
    shape->mutable_convex_hull()->mutable_points()->Add(v.begin(), v.end());
  } else if (given == "--extrude") {
    if (!r.Has("--z")) {
      r.Fail("--extrude needs --z MIN,MAX");
      return false;
    }
    absl::StatusOr<qstrr::v1::ExtrudedPolygon> e =
        ParseExtrusion(r.String("--extrude"), r.String("--z"));
    if (!e.ok()) {
      r.Fail(absl::StrCat(e.status().message()));
      return false;
    }
    *shape->mutable_extruded_polygon() = *std::move(e);
  } else if (given == "--frustum") {
    std::vector<double> v = r.Numbers(given, 11);
    if (!r.ok()) return false;
    auto* f = shape->mutable_frustum();
    SetVector(v, 0, f->mutable_apex()->mutable_position());
    SetQuaternion(v, 3, f->mutable_apex()->mutable_orientation());
    f->set_horizontal_fov(v[7]);
    f->set_vertical_fov(v[8]);
    f->set_near(v[9]);
    f->set_far(v[10]);
    if (r.Has("--pixels")) {
      std::vector<double> px = r.Numbers("--pixels", 2);
      if (!r.ok()) return false;
      for (double p : px) {
        if (!(p >= 1 && p <= 100000 && p == std::floor(p))) {
          r.Fail(absl::StrCat("--pixels: ", FormatDouble(p),
                              " is not a whole number of pixels from 1 to 100000"));
          return false;
        }
      }
      f->set_horizontal_pixels(static_cast<uint32_t>(px[0]));
      f->set_vertical_pixels(static_cast<uint32_t>(px[1]));
    }
  } else {
    std::string path = r.String(given);
    if (given == "--mesh") {
      absl::StatusOr<qstrr::v1::Mesh> mesh = ReadMeshFile(path);
      if (!mesh.ok()) {
        r.Fail(absl::StrCat("--mesh: ", mesh.status().message()));
        return false;
      }
      *shape->mutable_mesh() = *std::move(mesh);
      return true;
    }
    absl::StatusOr<std::string> text = ReadFile(path);
    if (!text.ok()) {
      r.Fail(absl::StrCat(given, ": ", text.status().message()));
      return false;
    }
    {
      absl::StatusOr<qstrr::v1::Shape> parsed = ParseShapeJson(*text, path);
      if (!parsed.ok()) {
        r.Fail(absl::StrCat("--shape-json: ", parsed.status().message()));
        return false;
      }
      *shape = *std::move(parsed);
    }
  }
  return true;
}

bool ReadAttributeFlags(ArgReader& r, qstrr::v1::PhysicalAttributes* attrs) {
  bool any = false;
  if (std::optional<double> v = r.Double("--mass")) {
    attrs->set_mass(*v);
    any = true;
  }
  if (std::vector<double> v = r.Numbers("--center-of-mass", 3); !v.empty()) {
    SetVector(v, 0, attrs->mutable_center_of_mass());
    any = true;
  }
  if (std::vector<double> v = r.Numbers("--inertia", 9); !v.empty()) {
    attrs->mutable_inertia()->Assign(v.begin(), v.end());
    any = true;
  }
  if (r.Has("--material")) {
    attrs->set_material(r.String("--material"));
    any = true;
  }
  if (std::optional<double> v = r.Double("--friction")) {
    attrs->set_friction(*v);
    any = true;
  }
  if (std::optional<double> v = r.Double("--restitution")) {
    attrs->set_restitution(*v);
    any = true;
  }
  if (r.Has("--opaque")) {
    const std::string v = r.String("--opaque");
    if (v == "true" || v == "false") {
      attrs->set_opaque(v == "true");
      any = true;
    } else {
      r.Fail(absl::StrCat("--opaque: '", v, "' is not true or false"));
    }
  }
  return any && r.ok();
}

absl::StatusOr<qstrr::v1::Mesh> ReadMeshFile(const std::string& path) {
  absl::StatusOr<geometry::TriangleMesh> mesh = geometry::ReadMeshFile(path);
  if (!mesh.ok()) return mesh.status();
  qstrr::v1::Mesh out;
  out.mutable_vertices_f64()->Reserve(3 * mesh->vertices.size());
  for (const Eigen::Vector3d& v : mesh->vertices) {
    for (int i = 0; i < 3; ++i) out.add_vertices_f64(v[i]);
  }
  out.mutable_indices()->Reserve(3 * mesh->triangles.size());
  for (const auto& t : mesh->triangles) {
    for (std::uint32_t i : t) out.add_indices(i);
  }
  return out;
}

absl::StatusOr<qstrr::v1::ExtrudedPolygon> ParseExtrusion(absl::string_view polygons,
                                                          absl::string_view z) {
  qstrr::v1::ExtrudedPolygon out;
  std::vector<std::string> polys = SplitTrimmed(polygons, '|');
  for (size_t p = 0; p < polys.size(); ++p) {
    qstrr::v1::Polygon* polygon = out.add_polygons();
    std::vector<std::string> rings = SplitTrimmed(polys[p], ';');
    for (size_t k = 0; k < rings.size(); ++k) {
      std::string where = k == 0 ? absl::StrCat("--extrude: polygon ", p + 1, " outer ring")
                                 : absl::StrCat("--extrude: polygon ", p + 1, " hole ", k);
      absl::StatusOr<qstrr::v1::Ring> ring = ParseRing(rings[k], where);
      if (!ring.ok()) return ring.status();
      if (k == 0) {
        *polygon->mutable_outer() = *std::move(ring);
      } else {
        *polygon->add_holes() = *std::move(ring);
      }
    }
  }
  absl::StatusOr<std::vector<double>> zs = ParseDoubleList(z);
  if (!zs.ok() || zs->size() != 2) {
    return absl::InvalidArgumentError(
        absl::StrCat("--z: expected MIN,MAX (two numbers), got \"", z, "\""));
  }
  out.set_z_min((*zs)[0]);
  out.set_z_max((*zs)[1]);
  return out;
}

absl::StatusOr<qstrr::v1::Shape> ParseShapeJson(absl::string_view json, absl::string_view name) {
  qstrr::v1::Shape shape;
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = false;
  google::protobuf::util::Status status =
      google::protobuf::util::JsonStringToMessage(std::string(json), &shape, options);
  if (!status.ok()) {
    return absl::InvalidArgumentError(absl::StrCat(
        name, ": not a qstrr.v1.Shape in protobuf JSON: ", std::string(status.message())));
  }
  return shape;
}

}  // namespace qstrr::cli
