// qstrr relate and qstrr shape check: geometry computed in the client from mesh files (OFF, PLY,
// OBJ), without a server, so that scripts can ask for the RCC-8 relation of two shapes or check a
// mesh before they create an entity with it. Unlike the other commands these call the geometry
// library (qstrr_geometry) directly; the exit codes keep their meaning (0 success, 1 the work
// failed: an unreadable or invalid mesh, a relation that could not be computed; 2 usage).
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"
#include "clients/cli/command.h"
#include "clients/cli/json_object.h"
#include "clients/cli/output.h"
#include "clients/cli/values.h"
#include "geometry/mass_properties.h"
#include "geometry/mesh.h"
#include "geometry/mesh_io.h"
#include "geometry/rcc8.h"
#include "geometry/relate.h"
#include "geometry/shapes.h"
#include "geometry/solid.h"

namespace qstrr::cli {
namespace {

using geometry::Solid;

constexpr double kDefaultDensity = 1000;  // kg/m^3, water

// A failure about the input (a file that cannot be read or parsed, a mesh that fails validation)
// is told by its message alone, which names the file; anything else also by its code, so that
// UNIMPLEMENTED or INTERNAL from the geometry library stays recognisable.
std::string ErrorText(const absl::Status& status) {
  if (status.code() == absl::StatusCode::kInvalidArgument ||
      status.code() == absl::StatusCode::kNotFound) {
    return std::string(status.message());
  }
  return absl::StrCat(absl::StatusCodeToString(status.code()), ": ", status.message());
}

// Prints "qstrr: MESSAGE" to stderr; returns kExitRpcError (the work failed, not the usage).
int LocalError(const absl::Status& status) {
  std::cerr << "qstrr: " << ErrorText(status) << "\n";
  return kExitRpcError;
}

// The mesh file at `path` as a validated solid. Errors: those of ReadMeshFile (which name the
// path), and SolidFromMesh's validation message prefixed with "PATH: ".
absl::StatusOr<Solid> LoadSolid(const std::string& path) {
  absl::StatusOr<geometry::TriangleMesh> mesh = geometry::ReadMeshFile(path);
  if (!mesh.ok()) return mesh.status();
  absl::StatusOr<Solid> solid = geometry::SolidFromMesh(*std::move(mesh));
  if (!solid.ok()) {
    return absl::Status(solid.status().code(), absl::StrCat(path, ": ", solid.status().message()));
  }
  return solid;
}

// The relation of the solids at `path_a` and `path_b`, or the error that names the file or the
// pair. `cache` (optional, borrowed for the call) keeps each path's solid, or its error, so that
// a batch reads each file once.
absl::StatusOr<geometry::Rcc8> RelateFiles(
    const std::string& path_a, const std::string& path_b, const geometry::RelateOptions& options,
    std::unordered_map<std::string, absl::StatusOr<Solid>>* cache) {
  std::unordered_map<std::string, absl::StatusOr<Solid>> local;
  if (cache == nullptr) cache = &local;
  auto load = [&](const std::string& path) -> const absl::StatusOr<Solid>& {
    auto it = cache->find(path);
    if (it == cache->end()) {
      it = cache->emplace(path, LoadSolid(path)).first;
    }
    return it->second;  // references into an unordered_map survive later insertions
  };
  const absl::StatusOr<Solid>& a = load(path_a);
  if (!a.ok()) return a.status();
  const absl::StatusOr<Solid>& b = load(path_b);
  if (!b.ok()) return b.status();
  absl::StatusOr<geometry::Rcc8> r = geometry::Relate(*a, *b, options);
  if (!r.ok()) {
    return absl::Status(r.status().code(), absl::StrCat("relating ", path_a, " and ", path_b, ": ",
                                                        r.status().message()));
  }
  return r;
}

// Relates the pairs of the batch file `name` (read from `in`), printing one line to stdout for
// each pair line: the relation, or "error" with "NAME:LINE: message" on stderr. Returns the
// exit code: kExitOk when every pair was related, else kExitRpcError.
int RunBatch(std::istream& in, const std::string& name, const geometry::RelateOptions& options) {
  std::unordered_map<std::string, absl::StatusOr<Solid>> cache;
  bool failed = false;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    absl::string_view text = absl::StripAsciiWhitespace(line);
    if (text.empty() || text.front() == '#') continue;
    std::vector<std::string> paths =
        absl::StrSplit(text, absl::ByAnyChar(" \t"), absl::SkipEmpty());
    absl::StatusOr<geometry::Rcc8> r =
        paths.size() == 2 ? RelateFiles(paths[0], paths[1], options, &cache)
                          : absl::InvalidArgumentError(absl::StrCat(
                                "expected two paths separated by blanks, found ", paths.size()));
    if (r.ok()) {
      std::cout << geometry::Rcc8Name(*r) << "\n";
    } else {
      failed = true;
      std::cout << "error\n";
      std::cout.flush();  // keeps the order when stdout and stderr go to the same place
      std::cerr << name << ":" << number << ": " << ErrorText(r.status()) << "\n";
    }
  }
  if (in.bad()) {
    std::cerr << "qstrr: cannot read " << name << "\n";
    return kExitRpcError;
  }
  return failed ? kExitRpcError : kExitOk;
}

int RunRelate(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  geometry::RelateOptions options;
  if (std::optional<double> eps = r.Double("--tolerance")) {
    if (*eps < 0) {
      r.Fail(absl::StrCat("--tolerance: \"", r.String("--tolerance"),
                          "\" is not a distance >= 0 (metres)"));
    }
    options.tolerance = *eps;
  }
  const bool batch = r.Has("--batch");
  if (batch && r.PositionalCount() > 0) {
    r.Fail(absl::StrCat("unexpected argument \"", r.Positional(0),
                        "\": give either A B or --batch FILE"));
  } else if (!batch && r.PositionalCount() < 2) {
    r.Fail(r.PositionalCount() == 0 ? "missing A B (or --batch FILE)" : "missing B");
  }
  const std::string batch_path = r.String("--batch");
  std::ifstream file;
  if (r.ok() && batch && batch_path != "-") {
    file.open(batch_path);
    if (!file) r.Fail(absl::StrCat("--batch: cannot open ", batch_path));
  }
  if (!r.ok()) return ctx.UsageError(r.status());

  if (batch) {
    return batch_path == "-" ? RunBatch(std::cin, "<stdin>", options)
                             : RunBatch(file, batch_path, options);
  }
  absl::StatusOr<geometry::Rcc8> rel = RelateFiles(r.Positional(0), r.Positional(1), options,
                                                   /*cache=*/nullptr);
  if (!rel.ok()) return LocalError(rel.status());
  std::cout << geometry::Rcc8Name(*rel) << "\n";
  return kExitOk;
}

// --- shape check --------------------------------------------------------------------------------

// FormatDouble, with -0 (a product of inertia of a symmetric solid) as 0.
std::string FormatNumber(double v) { return FormatDouble(v == 0 ? 0.0 : v); }

std::vector<double> Values(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// Row-major, as `entity create --inertia` takes it.
std::vector<double> Values(const Eigen::Matrix3d& m) {
  std::vector<double> values;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) values.push_back(m(i, j));
  }
  return values;
}

// "1,2.5,3".
std::string Join(const std::vector<double>& values) {
  std::vector<std::string> items;
  for (double v : values) items.push_back(FormatNumber(v));
  return absl::StrJoin(items, ",");
}

int RunShapeCheck(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  const std::string path = r.Positional(0);
  const std::optional<double> density_flag = r.Double("--density");
  if (density_flag.has_value() && *density_flag <= 0) {
    r.Fail(absl::StrCat("--density: \"", r.String("--density"),
                        "\" is not a density greater than 0 (kg/m^3)"));
  }
  if (!r.ok()) return ctx.UsageError(r.status());
  const double density = density_flag.value_or(kDefaultDensity);

  absl::StatusOr<geometry::TriangleMesh> mesh = geometry::ReadMeshFile(path);
  if (!mesh.ok()) return LocalError(mesh.status());
  geometry::MeshRepairs repairs;
  absl::StatusOr<Solid> solid = geometry::SolidFromMesh(*mesh, &repairs);
  // The mesh as validated: reoriented where it was inside out, so the mass properties are
  // those of the volume it bounds.
  const geometry::TriangleMesh& checked = solid.ok() ? solid->mesh() : *mesh;
  const geometry::Aabb bounds = geometry::BoundingBox(checked);

  // Validation messages read "CHECK: WHERE" (geometry/shapes.h).
  std::string check, where;
  if (!solid.ok()) {
    std::vector<std::string> parts =
        absl::StrSplit(solid.status().message(), absl::MaxSplits(": ", 1));
    check = parts[0];
    if (parts.size() > 1) where = parts[1];
  }
  geometry::MassProperties mass;
  if (solid.ok()) mass = geometry::ComputeMassProperties(checked, density);

  if (ctx.json()) {
    JsonObject o;
    o.AddString("file", path);
    o.AddBool("valid", solid.ok());
    if (!solid.ok()) {
      o.AddString("check", check);
      o.AddString("where", where);
    } else {
      o.AddBool("reoriented", repairs.reoriented);
      o.AddBool("rebuiltAsPrism", repairs.rebuilt_as_prism);
    }
    o.AddNumber("vertices", static_cast<double>(checked.vertices.size()));
    o.AddNumber("triangles", static_cast<double>(checked.triangles.size()));
    if (solid.ok()) {
      o.AddNumber("components", static_cast<double>(solid->component_vertices().size()));
    }
    if (bounds.Empty()) {
      o.Add("bounds", "null");
    } else {
      JsonObject b;
      b.AddNumbers("min", Values(bounds.min));
      b.AddNumbers("max", Values(bounds.max));
      o.Add("bounds", b.ToString());
    }
    if (solid.ok()) {
      o.AddNumber("volume", mass.volume);
      o.AddNumber("density", density);
      o.AddNumber("mass", mass.mass);
      o.AddNumbers("centerOfMass", Values(mass.center_of_mass));
      o.AddNumbers("inertia", Values(mass.inertia));
    }
    std::cout << o.ToString() << "\n";
  } else {
    Table t({"file", path});
    t.Add({"valid", solid.ok() ? "yes" : "no"});
    if (!solid.ok()) {
      t.Add({"check", check});
      if (!where.empty()) t.Add({"where", where});
    } else {
      t.Add({"reoriented", repairs.reoriented ? "yes (it was inside out)" : "no"});
      if (repairs.rebuilt_as_prism) {
        t.Add({"rebuilt", "as a prism (its footprint rings touch at points)"});
      }
    }
    t.Add({"vertices", absl::StrCat(checked.vertices.size())});
    t.Add({"triangles", absl::StrCat(checked.triangles.size())});
    if (solid.ok()) t.Add({"components", absl::StrCat(solid->component_vertices().size())});
    t.Add({"bounds", bounds.Empty()
                         ? "-"
                         : absl::StrCat(Join(Values(bounds.min)), "..", Join(Values(bounds.max)))});
    if (solid.ok()) {
      t.Add({"volume", absl::StrCat(FormatNumber(mass.volume), " m^3")});
      t.Add({"density", absl::StrCat(FormatDouble(density), " kg/m^3",
                                     density_flag.has_value() ? "" : " (default)")});
      t.Add({"mass", absl::StrCat(FormatNumber(mass.mass), " kg")});
      t.Add({"center of mass", absl::StrCat(Join(Values(mass.center_of_mass)), " m")});
      t.Add({"inertia", absl::StrCat(Join(Values(mass.inertia)),
                                     " kg m^2 (about the center of mass, row-major)")});
    }
    t.Print(std::cout);
  }
  if (!solid.ok()) {
    std::cerr << "qstrr: " << path << ": " << solid.status().message() << "\n";
    return kExitRpcError;
  }
  return kExitOk;
}

}  // namespace

std::vector<CommandSpec> GeometryCommands() {
  return {
      {
          .area = "relate",
          .verb = "",
          .args = "A B",
          .min_positional = 0,  // A B, or none with --batch; RunRelate checks
          .max_positional = 2,
          .flags = {{"--tolerance", "EPS",
                     "judge contact and containment within EPS metres (default 0: exact)"},
                    {"--batch", "FILE",
                     "relate the pairs of FILE (\"-\": stdin), \"A B\" a line, instead of A B"}},
          .summary = "print the RCC-8 relation of mesh file A to B (computed here, no server)",
          .details =
              "A and B are OFF, PLY (ascii or binary) or OBJ files, by their extension. "
              "Prints one of DC EC PO EQ TPP TPPi NTPP NTPPi and a newline. Both meshes must be "
              "closed, 2-manifold, consistently oriented and not self-intersecting (see 'qstrr "
              "shape check'). An unreadable or invalid file prints \"qstrr: FILE: message\" on "
              "stderr and exits 1.\n"
              "With --batch, FILE holds one pair a line, two paths separated by blanks (relative "
              "to the current directory; a path cannot contain blanks); blank lines and lines "
              "starting with '#' are skipped. Prints one line per pair, in order: the relation, "
              "or \"error\" for a pair that could not be related, with \"FILE:LINE: message\" on "
              "stderr, so that stdout stays aligned with the pairs. Exits 1 after the last pair "
              "if any failed. Each mesh file is read once per batch.\n"
              "  qstrr relate chair.off room.ply\n"
              "  qstrr relate --batch pairs.txt > relations.txt",
          .run = RunRelate,
      },
      {
          .area = "shape",
          .verb = "check",
          .args = "FILE",
          .min_positional = 1,
          .max_positional = 1,
          .flags = {{"--density", "KG_M3",
                     "the uniform density for the mass and inertia (default 1000, water)"}},
          .summary =
              "validate a mesh file; print its counts, bounds and mass properties (no server)",
          .details =
              "FILE is OFF, PLY (ascii or binary) or OBJ, by its extension. "
              "Prints whether the mesh is a valid solid (closed, 2-manifold, consistently "
              "oriented, not self-intersecting) or the check that failed and where, whether it "
              "was inside out and reoriented, the numbers of vertices, triangles and connected "
              "components, the bounding box, the volume (m^3), the mass (kg) at the density, "
              "the center of mass (m) and the inertia tensor about it (kg m^2, row-major, as "
              "'entity create --inertia' takes it). With --json: one JSON object. Exits 1 when "
              "the mesh is invalid (also printing \"qstrr: FILE: check: where\" on stderr) or "
              "the file cannot be read.",
          .run = RunShapeCheck,
      },
  };
}

}  // namespace qstrr::cli
