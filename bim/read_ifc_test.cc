#include "bim/read_ifc.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "geometry/mass_properties.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace qstrr::bim {
namespace {

using ::testing::HasSubstr;

constexpr char kFzkHaus[] = QSTRR_FZK_HAUS;

// The house is read once for all tests (about a second).
const IfcModel& House() {
  static const IfcModel* model = [] {
    absl::StatusOr<IfcModel> m = ReadIfc(kFzkHaus);
    EXPECT_TRUE(m.ok()) << m.status();
    return new IfcModel(m.ok() ? *std::move(m) : IfcModel{});
  }();
  return *model;
}

int CountClass(const IfcModel& model, std::initializer_list<const char*> classes) {
  int n = 0;
  for (const IfcElement& e : model.elements) {
    for (const char* c : classes) n += e.ifc_class == c;
  }
  return n;
}

double Volume(const IfcElement& e) { return geometry::ComputeMassProperties(e.mesh, 1.0).volume; }

// --- A small STEP reader of our own, independent of IFC++, for the volumes the file states. ---

// The entities of a STEP file: id -> (TYPE, top-level arguments).
struct StepFile {
  std::map<std::string, std::pair<std::string, std::vector<std::string>>> entities;

  static std::vector<std::string> SplitTopLevel(const std::string& args) {
    std::vector<std::string> out(1);
    int depth = 0;
    bool quoted = false;
    for (char c : args) {
      if (c == '\'') quoted = !quoted;
      if (!quoted && c == '(') ++depth;
      if (!quoted && c == ')') --depth;
      if (!quoted && depth == 0 && c == ',') {
        out.emplace_back();
        continue;
      }
      out.back().push_back(c);
    }
    return out;
  }
  static StepFile Read(const std::string& path) {
    StepFile f;
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line)) {
      const size_t eq = line.find('='), open = line.find('(');
      if (line.empty() || line[0] != '#' || eq == std::string::npos || open == std::string::npos) continue;
      std::string type(absl::StripAsciiWhitespace(line.substr(eq + 1, open - eq - 1)));
      const size_t close = line.rfind(')');
      f.entities[line.substr(0, eq)] = {type, SplitTopLevel(line.substr(open + 1, close - open - 1))};
    }
    return f;
  }
  const std::pair<std::string, std::vector<std::string>>& At(const std::string& ref) const {
    static const std::pair<std::string, std::vector<std::string>> kNone;
    auto it = entities.find(ref);
    return it == entities.end() ? kNone : it->second;
  }
  // "(#1,#2)" -> {"#1", "#2"}
  static std::vector<std::string> List(std::string s) {
    s = std::string(absl::StripSuffix(absl::StripPrefix(s, "("), ")"));
    return SplitTopLevel(s);
  }
  double PolylineArea(const std::string& ref) const {
    const auto points = List(At(ref).second.at(0));
    double twice = 0;
    for (size_t i = 0; i + 1 < points.size(); ++i) {
      const auto a = List(At(points[i]).second.at(0)), b = List(At(points[i + 1]).second.at(0));
      double ax, ay, bx, by;
      if (!absl::SimpleAtod(a[0], &ax) || !absl::SimpleAtod(a[1], &ay) ||
          !absl::SimpleAtod(b[0], &bx) || !absl::SimpleAtod(b[1], &by)) {
        return NAN;
      }
      twice += ax * by - bx * ay;
    }
    return std::abs(twice) / 2;
  }
  // Profile area times depth of the extrusion that `item` is or that it clips (first operand).
  double ExtrudedVolume(const std::string& item, bool* clipped) const {
    const auto& [type, args] = At(item);
    if (type == "IFCBOOLEANCLIPPINGRESULT") {
      *clipped = true;
      return ExtrudedVolume(args.at(1), clipped);
    }
    if (type != "IFCEXTRUDEDAREASOLID") return NAN;
    const auto& [profile_type, profile] = At(args.at(0));
    double area = NAN;
    if (profile_type == "IFCARBITRARYCLOSEDPROFILEDEF") {
      area = PolylineArea(profile.at(2));
    } else if (profile_type == "IFCARBITRARYPROFILEDEFWITHVOIDS") {
      area = PolylineArea(profile.at(2));
      for (const std::string& inner : List(profile.at(3))) area -= PolylineArea(inner);
    }
    const auto dir = List(At(args.at(2)).second.at(0));
    double dx, dy, dz, depth;
    if (!absl::SimpleAtod(dir[0], &dx) || !absl::SimpleAtod(dir[1], &dy) ||
        !absl::SimpleAtod(dir[2], &dz) || !absl::SimpleAtod(args.at(3), &depth)) {
      return NAN;
    }
    return area * depth * std::abs(dz) / std::sqrt(dx * dx + dy * dy + dz * dz);
  }
};

TEST(ReadIfcTest, ReadsTheSpatialStructureOfTheHouse) {
  const IfcModel& m = House();
  EXPECT_EQ(m.schema, "IFC2X3");
  EXPECT_DOUBLE_EQ(m.length_unit_in_metres, 1.0);
  EXPECT_EQ(m.project.global_id, "3GKGeirHSHzH5n_ryIi5x7");
  EXPECT_EQ(m.site.name, "Gel\u00e4nde");
  EXPECT_EQ(m.building.global_id, "3IWQtyIG4FKbGBJC6fCb_2");
  EXPECT_EQ(m.building.name, "AC14-FZK-Haus");
  ASSERT_EQ(m.storeys.size(), 2u);
  EXPECT_EQ(m.storeys[0].object.name, "0. Erdgeschoss");
  EXPECT_DOUBLE_EQ(m.storeys[0].elevation, 0.0);
  EXPECT_EQ(m.storeys[1].object.global_id, "0jAI9fmuuZo5Hq4Mzn$RGN");
  EXPECT_DOUBLE_EQ(m.storeys[1].elevation, 2.7);
}

TEST(ReadIfcTest, CountsTheElementsOfTheHouse) {
  const IfcModel& m = House();
  EXPECT_EQ(CountClass(m, {"IfcSpace"}), 7);
  EXPECT_EQ(CountClass(m, {"IfcWall", "IfcWallStandardCase"}), 13);
  EXPECT_EQ(CountClass(m, {"IfcSlab"}), 4);
  EXPECT_EQ(CountClass(m, {"IfcDoor"}), 5);
  EXPECT_EQ(CountClass(m, {"IfcWindow"}), 11);
  EXPECT_EQ(CountClass(m, {"IfcFurnishingElement"}), 21);
  std::set<std::string> ids;
  for (const IfcElement& e : m.elements) {
    EXPECT_EQ(e.object.global_id.size(), 22u) << e.ifc_class;
    EXPECT_TRUE(ids.insert(e.object.global_id).second) << e.object.global_id;
  }
}

TEST(ReadIfcTest, DecodesTheUmlautInASpaceName) {
  // #200112= IFCSPACE('3XKNTrXCz5g9BsmhXXKfBm',#13,'1',$,$,#200109,#200094,'K\S\|che',...)
  for (const IfcElement& e : House().elements) {
    if (e.object.global_id != "3XKNTrXCz5g9BsmhXXKfBm") continue;
    EXPECT_EQ(e.object.name, "1");
    EXPECT_EQ(e.object.long_name, "K\u00fcche");
    return;
  }
  ADD_FAILURE() << "no space 3XKNTrXCz5g9BsmhXXKfBm";
}

TEST(ReadIfcTest, SpacesAreClosedWithTheVolumeOfTheirExtrusion) {
  const IfcModel& m = House();
  const StepFile step = StepFile::Read(kFzkHaus);
  // The envelope: walls, slabs and roofs, 1 cm of slack.
  geometry::Aabb envelope;
  for (const IfcElement& e : m.elements) {
    if (e.ifc_class == "IfcWallStandardCase" || e.ifc_class == "IfcWall" || e.ifc_class == "IfcSlab" ||
        e.ifc_class == "IfcRoof") {
      envelope.Extend(geometry::BoundingBox(e.mesh));
    }
  }
  ASSERT_FALSE(envelope.Empty());
  envelope = envelope.Inflated(0.01);
  std::set<std::string> storey_ids;
  for (const IfcStorey& s : m.storeys) storey_ids.insert(s.object.global_id);

  int spaces = 0;
  for (const auto& [ref, entity] : step.entities) {
    if (entity.first != "IFCSPACE") continue;
    ++spaces;
    const std::string global_id(absl::StripPrefix(absl::StripSuffix(entity.second[0], "'"), "'"));
    const std::string shape_rep = StepFile::List(step.At(entity.second[6]).second.at(2)).at(0);
    const std::string item = StepFile::List(step.At(shape_rep).second.at(3)).at(0);
    bool clipped = false;
    const double extruded = step.ExtrudedVolume(item, &clipped);
    ASSERT_GT(extruded, 0) << global_id;

    const IfcElement* space = nullptr;
    for (const IfcElement& e : m.elements) {
      if (e.object.global_id == global_id) space = &e;
    }
    ASSERT_NE(space, nullptr) << global_id;
    EXPECT_EQ(space->shell, IfcShell::kClosed) << global_id << " " << space->geometry_error;
    EXPECT_TRUE(storey_ids.contains(space->storey_id)) << global_id;
    const double volume = Volume(*space);
    if (clipped) {  // the gallery under the roof: clipped by two half-spaces
      EXPECT_GT(volume, 0.2 * extruded) << global_id;
      EXPECT_LT(volume, extruded) << global_id;
    } else {
      EXPECT_NEAR(volume, extruded, 0.01 * extruded) << global_id;
    }
    const geometry::Aabb box = geometry::BoundingBox(space->mesh);
    EXPECT_TRUE((box.min.array() >= envelope.min.array()).all() &&
                (box.max.array() <= envelope.max.array()).all())
        << global_id << " " << box.min.transpose() << " / " << box.max.transpose();
  }
  EXPECT_EQ(spaces, 7);
}

TEST(ReadIfcTest, WallsAreClosedAndMostFurnitureIsAnOpenShell) {
  int open_furniture = 0, walls = 0, walls_edge_manifold = 0;
  for (const IfcElement& e : House().elements) {
    if (e.ifc_class == "IfcWallStandardCase" || e.ifc_class == "IfcWall") {
      ++walls;
      EXPECT_EQ(e.shell, IfcShell::kClosed) << e.object.global_id << " " << e.geometry_error;
      EXPECT_GT(Volume(e), 0) << e.object.global_id;
      walls_edge_manifold += e.edge_manifold;
    }
    if (e.ifc_class == "IfcFurnishingElement") {
      EXPECT_NE(e.shell, IfcShell::kNone) << e.object.global_id;
      open_furniture += e.shell == IfcShell::kOpen;
    }
  }
  EXPECT_EQ(walls, 13);
  // One wall's Carve faces pass a vertex twice. Which faces Carve makes of the walls with
  // openings varies from run to run (about 1 in 12 a second wall is not edge-manifold): IFC++
  // visits some of its containers in pointer order.
  EXPECT_GE(walls_edge_manifold, 11);
  EXPECT_EQ(open_furniture, 18);
}

TEST(ReadIfcTest, DoorsAndWindowsFillOpeningsThatVoidWalls) {
  const IfcModel& m = House();
  EXPECT_EQ(m.space_boundaries.size(), 92u);
  std::map<std::string, std::string> cls;
  for (const IfcElement& e : m.elements) cls[e.object.global_id] = e.ifc_class;
  std::map<std::string, std::string> filled_opening, voided_element;
  for (const IfcFills& f : m.fills) filled_opening[f.element_id] = f.opening_id;
  for (const IfcVoids& v : m.voids) voided_element[v.opening_id] = v.element_id;
  int checked = 0;
  for (const IfcElement& e : m.elements) {
    if (e.ifc_class != "IfcDoor" && e.ifc_class != "IfcWindow") continue;
    ++checked;
    ASSERT_TRUE(filled_opening.contains(e.object.global_id)) << e.object.global_id;
    const std::string& opening = filled_opening[e.object.global_id];
    EXPECT_EQ(cls[opening], "IfcOpeningElement");
    ASSERT_TRUE(voided_element.contains(opening)) << opening;
    EXPECT_THAT(cls[voided_element[opening]], HasSubstr("IfcWall"));
    EXPECT_FALSE(e.storey_id.empty()) << e.object.global_id;
  }
  EXPECT_EQ(checked, 16);
  for (const IfcSpaceBoundary& b : m.space_boundaries) {
    EXPECT_EQ(cls[b.space_id], "IfcSpace") << b.global_id;
  }
}

// --- Small files written by the tests. ---

std::string WriteTemp(const std::string& name, const std::string& content) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path, std::ios::binary) << content;
  return path;
}

// One space of 4 m x 3 m x 2.5 m in a file in millimetres; the building 1 m east and 2 m north of
// the site's origin, turned by 90 degrees (its x along the site's y); the space 0.5 m along the
// building's x; names with the escapes IFC++ may or may not decode.
constexpr char kTinyIfc4[] = R"(ISO-10303-21;
HEADER;
FILE_DESCRIPTION(('ViewDefinition [CoordinationView]'),'2;1');
FILE_NAME('tiny.ifc','2024-01-01T00:00:00',(''),(''),'','','');
FILE_SCHEMA(('IFC4'));
ENDSEC;
DATA;
#1=IFCSIUNIT(*,.LENGTHUNIT.,.MILLI.,.METRE.);
#2=IFCUNITASSIGNMENT((#1));
#3=IFCCARTESIANPOINT((0.,0.,0.));
#4=IFCAXIS2PLACEMENT3D(#3,$,$);
#5=IFCGEOMETRICREPRESENTATIONCONTEXT($,'Model',3,1.E-05,#4,$);
#6=IFCPROJECT('0YvctVUKr0kugbFTf53O9L',$,'Projekt \X2\00C4\X0\',$,$,$,$,(#5),#2);
#10=IFCLOCALPLACEMENT($,#4);
#11=IFCSITE('1YvctVUKr0kugbFTf53O9L',$,'Gel\S\dnde',$,$,#10,$,$,.ELEMENT.,$,$,$,$,$);
#12=IFCCARTESIANPOINT((1000.,2000.,0.));
#13=IFCDIRECTION((0.,0.,1.));
#14=IFCDIRECTION((0.,1.,0.));
#15=IFCAXIS2PLACEMENT3D(#12,#13,#14);
#16=IFCLOCALPLACEMENT(#10,#15);
#17=IFCBUILDING('2YvctVUKr0kugbFTf53O9L',$,'Stra\X\DFe',$,$,#16,$,$,.ELEMENT.,$,$,$);
#19=IFCLOCALPLACEMENT(#16,#4);
#20=IFCBUILDINGSTOREY('3YvctVUKr0kugbFTf53O9L',$,'EG',$,$,#19,$,'Erdgeschoss',.ELEMENT.,100.);
#21=IFCCARTESIANPOINT((500.,0.,0.));
#22=IFCAXIS2PLACEMENT3D(#21,$,$);
#23=IFCLOCALPLACEMENT(#19,#22);
#24=IFCCARTESIANPOINT((2000.,1500.));
#25=IFCAXIS2PLACEMENT2D(#24,$);
#26=IFCRECTANGLEPROFILEDEF(.AREA.,$,#25,4000.,3000.);
#27=IFCEXTRUDEDAREASOLID(#26,#4,#13,2500.);
#28=IFCSHAPEREPRESENTATION(#5,'Body','SweptSolid',(#27));
#29=IFCPRODUCTDEFINITIONSHAPE($,$,(#28));
#30=IFCSPACE('4YvctVUKr0kugbFTf53O9L',$,'1',$,$,#23,#29,'K\X2\00FC\X0\che',.ELEMENT.,.SPACE.,$);
#31=IFCRELAGGREGATES('5YvctVUKr0kugbFTf53O9L',$,$,$,#6,(#11));
#32=IFCRELAGGREGATES('6YvctVUKr0kugbFTf53O9L',$,$,$,#11,(#17));
#33=IFCRELAGGREGATES('7YvctVUKr0kugbFTf53O9L',$,$,$,#17,(#20));
#34=IFCRELAGGREGATES('8YvctVUKr0kugbFTf53O9L',$,$,$,#20,(#30));
ENDSEC;
END-ISO-10303-21;
)";

TEST(ReadIfcTest, HonoursTheLengthUnitAndPutsMeshesInTheBuildingFrame) {
  absl::StatusOr<IfcModel> m = ReadIfc(WriteTemp("tiny.ifc", kTinyIfc4));
  ASSERT_TRUE(m.ok()) << m.status();
  EXPECT_EQ(m->schema, "IFC4");
  EXPECT_DOUBLE_EQ(m->length_unit_in_metres, 0.001);
  EXPECT_EQ(m->project.name, "Projekt \u00c4");
  EXPECT_EQ(m->site.name, "Gel\u00e4nde");
  EXPECT_EQ(m->building.name, "Stra\u00dfe");
  EXPECT_TRUE(m->building_in_site.translation.isApprox(Eigen::Vector3d(1, 2, 0), 1e-12));
  EXPECT_TRUE((m->building_in_site.rotation * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  ASSERT_EQ(m->storeys.size(), 1u);
  EXPECT_EQ(m->storeys[0].object.long_name, "Erdgeschoss");
  EXPECT_DOUBLE_EQ(m->storeys[0].elevation, 0.1);
  ASSERT_EQ(m->elements.size(), 1u);
  const IfcElement& space = m->elements[0];
  EXPECT_EQ(space.object.long_name, "K\u00fcche");
  EXPECT_EQ(space.storey_id, "3YvctVUKr0kugbFTf53O9L");
  EXPECT_EQ(space.shell, IfcShell::kClosed) << space.geometry_error;
  EXPECT_NEAR(Volume(space), 30.0, 1e-9);
  const geometry::Aabb box = geometry::BoundingBox(space.mesh);
  EXPECT_TRUE(box.min.isApprox(Eigen::Vector3d(0.5, 0, 0), 1e-9)) << box.min.transpose();
  EXPECT_TRUE(box.max.isApprox(Eigen::Vector3d(4.5, 3, 2.5), 1e-9)) << box.max.transpose();
}

TEST(ReadIfcTest, MissingFileIsNotFound) {
  absl::StatusOr<IfcModel> m = ReadIfc("/nonexistent/house.ifc");
  EXPECT_EQ(m.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(m.status().message(), HasSubstr("/nonexistent/house.ifc"));
}

TEST(ReadIfcTest, GarbageIsNotAnIfcFile) {
  const std::string path = WriteTemp("garbage.ifc", "\x7f" "ELF garbage \x01\x02\x03 not a STEP file\n");
  absl::StatusOr<IfcModel> m = ReadIfc(path);
  EXPECT_EQ(m.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(m.status().message(), HasSubstr("not an IFC file"));
  EXPECT_THAT(m.status().message(), HasSubstr(path));
}

TEST(ReadIfcTest, MalformedStepGivesAnErrorNotACrash) {
  const std::string header = std::string(kTinyIfc4).substr(0, std::string(kTinyIfc4).find("DATA;"));
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"no_data.ifc", header},
      {"empty_data.ifc", header + "DATA;\nENDSEC;\nEND-ISO-10303-21;\n"},
      {"broken.ifc", header + "DATA;\n#1=IFCWALL('x',#99,((((;\n#2=IFCSPACE(#1,#1,#1,'a\n"},
      {"wrong_types.ifc", header + "DATA;\n#1=IFCBUILDING(#1,#1,#1,#1,#1,#1,#1,#1,#1,#1,#1,#1);\n"
                                   "#2=IFCSPACE(1.5,(2,3),'x',$,$,#1,#1,$,$,$,$);\nENDSEC;\n"},
      // Truncated in the middle of the house's geometry.
      {"truncated.ifc", [] {
         std::ifstream in(kFzkHaus);
         std::stringstream s;
         s << in.rdbuf();
         return s.str().substr(0, 2000000);
       }()},
  };
  for (const auto& [name, content] : cases) {
    absl::StatusOr<IfcModel> m = ReadIfc(WriteTemp(name, content));
    if (name == "no_data.ifc" || name == "empty_data.ifc" || name == "broken.ifc") {
      EXPECT_FALSE(m.ok()) << name;
    }
    if (!m.ok()) {
      EXPECT_THAT(m.status().message(), HasSubstr(name)) << m.status();
    }
  }
}

}  // namespace
}  // namespace qstrr::bim
