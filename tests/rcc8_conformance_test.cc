// Conformance of Relate (geometry/relate.h) with RCC-8 on prisms, of the kinds the project is
// judged on (tests/data/README.md):
//   - the public sample: the polygon pairs of tests/data/rcc8_polygon_pairs.csv (from the GEOS and
//     JTS relate suites) extruded over height intervals in every one-dimensional relation, against
//     the product of the csv's 2D relation and the interval relation;
//   - random pairs of the same kind: polygons on an integer grid that share edges and vertices,
//     built as unions of unit cells, so that the expected relation follows exactly from the cell
//     sets (see CellRelation) without any geometry code of the project;
//   - properties: converse symmetry, and invariance under one rigid motion of both shapes.
// Every check runs the default paths and the general path (RelateOptions::general_only).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <map>
#include <tuple>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/string_view.h"
#include "geometry/internal/relate_internal.h"
#include "geometry/rcc8.h"
#include "geometry/relate.h"
#include "geometry/shapes.h"
#include "geometry/wkt.h"
#include "gtest/gtest-spi.h"
#include "gtest/gtest.h"

namespace qstrr::geometry {

void PrintTo(Rcc8 r, std::ostream* os) { *os << Rcc8Name(r); }

namespace {

using internal::IntervalRelation;
using internal::ProductRelation;

// ---------------------------------------------------------------------------------------------
// Checks shared by all parts.

// How often each path decided since the last reset (RunCases logs it).
std::map<RelatePath, int>& PathCounts() {
  static auto* counts = new std::map<RelatePath, int>;
  return *counts;
}

// Relate of a to b and of b to a, by the default paths and by the general path, against
// `expected` (of a to b). Adds one failure per disagreement, naming `what`; returns how many.
int CheckPair(const Solid& a, const Pose& pose_a, const Solid& b, const Pose& pose_b, Rcc8 expected,
              const std::string& what, double tolerance = 0) {
  int failures = 0;
  for (const bool general : {false, true}) {
    RelateOptions options;
    options.tolerance = tolerance;
    options.general_only = general;
    for (const bool reversed : {false, true}) {
      RelatePath path = RelatePath::kBoundingBoxes;
      const absl::StatusOr<Rcc8> got = reversed ? Relate(b, pose_b, a, pose_a, options, &path)
                                                : Relate(a, pose_a, b, pose_b, options, &path);
      const Rcc8 want = reversed ? Converse(expected) : expected;
      const std::string which = absl::StrCat(reversed ? "B to A" : "A to B",
                                             general ? ", general path" : ", default paths");
      if (!got.ok()) {
        ADD_FAILURE() << what << " (" << which << "): Relate failed: " << got.status();
        ++failures;
        continue;
      }
      ++PathCounts()[path];
      if (*got != want) {
        ADD_FAILURE() << what << " (" << which << "): expected " << Rcc8Name(want) << ", got "
                      << Rcc8Name(*got) << " (path: " << RelatePathName(path) << ")";
        ++failures;
      }
    }
  }
  return failures;
}

int CheckPair(const Solid& a, const Solid& b, Rcc8 expected, const std::string& what) {
  return CheckPair(a, Pose::Identity(), b, Pose::Identity(), expected, what);
}

// ---------------------------------------------------------------------------------------------
// The csv sample.

// RFC 4180: records end at a line break, fields are separated by commas, a field in double
// quotes may hold commas, line breaks and "" for a quote. A '\r' before a line break is dropped.
absl::StatusOr<std::vector<std::vector<std::string>>> ParseCsv(absl::string_view text) {
  std::vector<std::vector<std::string>> records;
  std::vector<std::string> record;
  std::string field;
  bool quoted = false, field_started = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c != '"') {
        field += c;
      } else if (i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else {
        quoted = false;
      }
      continue;
    }
    if (c == '"') {
      if (field_started) {
        return absl::InvalidArgumentError(absl::StrCat("csv offset ", i, ": stray quote"));
      }
      quoted = field_started = true;
    } else if (c == ',') {
      record.push_back(std::move(field));
      field.clear();
      field_started = false;
    } else if (c == '\n' || c == '\r') {
      if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
      record.push_back(std::move(field));
      records.push_back(std::move(record));
      field.clear();
      record.clear();
      field_started = false;
    } else {
      field += c;
      field_started = true;
    }
  }
  if (quoted) return absl::InvalidArgumentError("csv: unterminated quoted field");
  if (field_started || !record.empty()) {
    record.push_back(std::move(field));
    records.push_back(std::move(record));
  }
  return records;
}

TEST(ParseCsv, QuotedFieldsWithCommasAndQuotes) {
  auto r = ParseCsv("a,b\n1,\"x, \"\"y\"\"\"\r\n,\"multi\nline\"");
  ASSERT_TRUE(r.ok()) << r.status();
  ASSERT_EQ(r->size(), 3u);
  EXPECT_EQ((*r)[1], (std::vector<std::string>{"1", "x, \"y\""}));
  EXPECT_EQ((*r)[2], (std::vector<std::string>{"", "multi\nline"}));
  EXPECT_FALSE(ParseCsv("a,\"b").ok());
}

struct CsvPair {
  std::string id, suite, description, a_wkt, b_wkt, de9im;
  Rcc8 rcc8 = Rcc8::kDC;
};

// For gtest's messages (else it dumps the bytes).
void PrintTo(const CsvPair& p, std::ostream* os) { *os << "id " << p.id << ": " << p.description; }

constexpr char kCsvPath[] = QSTRR_TEST_DATA_DIR "/rcc8_polygon_pairs.csv";

absl::StatusOr<std::vector<CsvPair>> LoadCsvPairs() {
  std::ifstream in(kCsvPath, std::ios::binary);
  if (!in) return absl::NotFoundError(absl::StrCat("cannot open ", kCsvPath));
  std::stringstream text;
  text << in.rdbuf();
  absl::StatusOr<std::vector<std::vector<std::string>>> records = ParseCsv(text.str());
  if (!records.ok()) return records.status();
  const std::vector<std::string> kHeader = {"id",    "suite", "description", "a_wkt",
                                            "b_wkt", "de9im", "rcc8"};
  if (records->empty() || (*records)[0] != kHeader) {
    return absl::InvalidArgumentError(absl::StrCat(kCsvPath, ": unexpected header"));
  }
  std::vector<CsvPair> pairs;
  for (std::size_t i = 1; i < records->size(); ++i) {
    const std::vector<std::string>& f = (*records)[i];
    if (f.size() != kHeader.size()) {
      return absl::InvalidArgumentError(
          absl::StrCat(kCsvPath, " record ", i, ": ", f.size(), " fields, 7 expected"));
    }
    const std::optional<Rcc8> r = Rcc8FromName(f[6]);
    if (!r) {
      return absl::InvalidArgumentError(
          absl::StrCat(kCsvPath, " record ", i, ": unknown relation ", f[6]));
    }
    pairs.push_back({f[0], f[1], f[2], f[3], f[4], f[5], *r});
  }
  return pairs;
}

// Pairs with more points than this (ids 68 and 69, the spiky polygons of A/A-6-3 and A/A-6-4,
// 211 and 275 points; the next largest has 33) cost seconds per corefinement when their prisms
// are stacked, so they run as the slow suite (ctest rcc8_conformance_slow_test, label slow).
constexpr std::size_t kMaxFastPoints = 100;

std::size_t Points(const CsvPair& p) {
  return std::count(p.a_wkt.begin(), p.a_wkt.end(), ',') +
         std::count(p.b_wkt.begin(), p.b_wkt.end(), ',');
}

std::vector<CsvPair> CsvPairsOrNone(bool slow) {
  absl::StatusOr<std::vector<CsvPair>> pairs = LoadCsvPairs();
  std::vector<CsvPair> out;
  if (!pairs.ok()) return out;
  for (CsvPair& p : *pairs) {
    if ((Points(p) > kMaxFastPoints) == slow) out.push_back(std::move(p));
  }
  return out;
}

TEST(CsvSample, LoadsAllPairs) {
  absl::StatusOr<std::vector<CsvPair>> pairs = LoadCsvPairs();
  ASSERT_TRUE(pairs.ok()) << pairs.status();
  EXPECT_EQ(pairs->size(), 124u);
}

// B's height interval against A's [0, 4], one per relation of intervals (and both sides where
// the relation has two): the relation of [0, 4] to B's interval.
struct HeightCase {
  double b0, b1;
  Rcc8 of_a_to_b;
};
constexpr HeightCase kHeights[] = {
    {0, 4, Rcc8::kEQ},     // same interval: the 3D relation is the 2D one
    {5, 7, Rcc8::kDC},     // apart
    {4, 6, Rcc8::kEC},     // B on top of A
    {-3, 0, Rcc8::kEC},    // B below A
    {2, 6, Rcc8::kPO},     // overlapping
    {0, 2, Rcc8::kTPPi},   // B's inside A's, sharing the bottom
    {3, 4, Rcc8::kTPPi},   // ... sharing the top
    {1, 3, Rcc8::kNTPPi},  // B's strictly inside A's
    {0, 6, Rcc8::kTPP},    // A's inside B's, sharing the bottom
    {-1, 5, Rcc8::kNTPP},  // A's strictly inside B's
};

TEST(CsvSample, HeightCasesCoverEveryIntervalRelation) {
  std::set<Rcc8> seen;
  for (const HeightCase& h : kHeights) {
    EXPECT_EQ(IntervalRelation(0, 4, h.b0, h.b1), h.of_a_to_b) << h.b0 << " " << h.b1;
    seen.insert(h.of_a_to_b);
  }
  EXPECT_EQ(seen.size(), kAllRcc8.size());
}

class CsvPairs : public ::testing::TestWithParam<CsvPair> {};

// Every pair over every height case. A polygon that MakeExtrudedPolygon refuses is a failure
// (the csv's polygons are all valid regions): the message names the pair and the reason.
TEST_P(CsvPairs, PrismsOverEveryIntervalRelation) {
  const CsvPair& p = GetParam();
  const std::string name = absl::StrCat("id ", p.id, " (", p.description, ")");
  absl::StatusOr<std::vector<Polygon2>> fa = ParseWktPolygons(p.a_wkt);
  absl::StatusOr<std::vector<Polygon2>> fb = ParseWktPolygons(p.b_wkt);
  ASSERT_TRUE(fa.ok()) << name << ": a_wkt: " << fa.status();
  ASSERT_TRUE(fb.ok()) << name << ": b_wkt: " << fb.status();
  absl::StatusOr<Solid> a = MakeExtrudedPolygon(*fa, 0, 4);
  absl::StatusOr<Solid> b0 = MakeExtrudedPolygon(*fb, 0, 4);
  if (!a.ok()) ADD_FAILURE() << name << ": MakeExtrudedPolygon refuses A: " << a.status();
  if (!b0.ok()) ADD_FAILURE() << name << ": MakeExtrudedPolygon refuses B: " << b0.status();
  if (!a.ok() || !b0.ok()) return;
  for (const HeightCase& h : kHeights) {
    absl::StatusOr<Solid> b = MakeExtrudedPolygon(*fb, h.b0, h.b1);
    ASSERT_TRUE(b.ok()) << name << ": " << b.status();
    const Rcc8 expected = ProductRelation(p.rcc8, IntervalRelation(0, 4, h.b0, h.b1));
    CheckPair(*a, *b, expected,
              absl::StrCat(name, ", 2D ", Rcc8Name(p.rcc8), ", A x [0, 4], B x [", h.b0, ", ", h.b1,
                           "] (1D ", Rcc8Name(h.of_a_to_b), ")"));
  }
}

// The prisms as mesh files hold them (vertices shared where rings touch), through SolidFromMesh:
// meshes are related by the general path, pinched ones are recognized as prisms.
TEST_P(CsvPairs, AsMeshesKeepTheRelation) {
  const CsvPair& p = GetParam();
  const std::string name = absl::StrCat("id ", p.id, " (", p.description, ")");
  absl::StatusOr<std::vector<Polygon2>> fa = ParseWktPolygons(p.a_wkt);
  absl::StatusOr<std::vector<Polygon2>> fb = ParseWktPolygons(p.b_wkt);
  ASSERT_TRUE(fa.ok() && fb.ok()) << name;
  auto as_mesh = [&](const Solid& s) {
    TriangleMesh merged;
    std::map<std::tuple<double, double, double>, std::uint32_t> index;
    std::vector<std::uint32_t> remap;
    for (const auto& v : s.mesh().vertices) {
      auto [it, added] = index.emplace(std::make_tuple(v.x(), v.y(), v.z()),
                                       static_cast<std::uint32_t>(merged.vertices.size()));
      if (added) merged.vertices.push_back(v);
      remap.push_back(it->second);
    }
    for (const auto& t : s.mesh().triangles) {
      merged.triangles.push_back({remap[t[0]], remap[t[1]], remap[t[2]]});
    }
    return SolidFromMesh(merged);
  };
  for (const HeightCase& h : {kHeights[0], kHeights[2], kHeights[4], kHeights[7]}) {
    absl::StatusOr<Solid> a = MakeExtrudedPolygon(*fa, 0, 4);
    absl::StatusOr<Solid> b = MakeExtrudedPolygon(*fb, h.b0, h.b1);
    ASSERT_TRUE(a.ok() && b.ok()) << name;
    absl::StatusOr<Solid> ma = as_mesh(*a), mb = as_mesh(*b);
    ASSERT_TRUE(ma.ok()) << name << ": A as a mesh: " << ma.status();
    ASSERT_TRUE(mb.ok()) << name << ": B as a mesh: " << mb.status();
    const Rcc8 expected = ProductRelation(p.rcc8, IntervalRelation(0, 4, h.b0, h.b1));
    const absl::StatusOr<Rcc8> got = Relate(*ma, *mb);
    ASSERT_TRUE(got.ok()) << name << ": " << got.status();
    EXPECT_EQ(*got, expected) << name << ", B x [" << h.b0 << ", " << h.b1 << "], as meshes";
  }
}

// The same pairs moved by random rigid motions (one for both shapes, applied through the poses),
// related with a small tolerance: the exact relation of the unmoved pair.
TEST_P(CsvPairs, RigidMotionsWithAToleranceKeepTheRelation) {
  const CsvPair& p = GetParam();
  const std::string name = absl::StrCat("id ", p.id, " (", p.description, ")");
  absl::StatusOr<std::vector<Polygon2>> fa = ParseWktPolygons(p.a_wkt);
  absl::StatusOr<std::vector<Polygon2>> fb = ParseWktPolygons(p.b_wkt);
  ASSERT_TRUE(fa.ok() && fb.ok()) << name;
  // A rotation rounds coordinates relative to their size: at 1e15 (pairs 123, 124) by 0.1 m,
  // which no tolerance in metres below that can absorb. Such pairs are left to the exact tests.
  double extent = 0;
  for (const auto* f : {&*fa, &*fb}) {
    for (const Polygon2& poly : *f) {
      for (const auto& q : poly.outer) extent = std::max(extent, q.cwiseAbs().maxCoeff());
    }
  }
  if (extent > 1e8) GTEST_SKIP() << name << ": coordinates up to " << extent;
  std::mt19937_64 rng(std::hash<std::string>{}(p.id));
  std::uniform_real_distribution<double> u(-1, 1);
  for (const HeightCase& h : {kHeights[0], kHeights[3], kHeights[6]}) {
    absl::StatusOr<Solid> a = MakeExtrudedPolygon(*fa, 0, 4);
    absl::StatusOr<Solid> b = MakeExtrudedPolygon(*fb, h.b0, h.b1);
    ASSERT_TRUE(a.ok() && b.ok()) << name;
    const Rcc8 expected = ProductRelation(p.rcc8, IntervalRelation(0, 4, h.b0, h.b1));
    Pose m;
    m.rotation = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized();
    m.translation = Eigen::Vector3d(100 * u(rng), 100 * u(rng), 10 * u(rng));
    RelateOptions o;
    o.tolerance = 1e-6;
    const absl::StatusOr<Rcc8> got = Relate(*a, m, *b, m, o);
    ASSERT_TRUE(got.ok()) << name << ": " << got.status();
    EXPECT_EQ(*got, expected) << name << ", B x [" << h.b0 << ", " << h.b1 << "], moved";
    const absl::StatusOr<Rcc8> back = Relate(*b, m, *a, m, o);
    ASSERT_TRUE(back.ok()) << name << ": " << back.status();
    EXPECT_EQ(*back, Converse(expected)) << name << ", converse, moved";
  }
}

std::string CsvName(const ::testing::TestParamInfo<CsvPair>& info) {
  return absl::StrCat("id_", info.param.id);
}
INSTANTIATE_TEST_SUITE_P(Csv, CsvPairs, ::testing::ValuesIn(CsvPairsOrNone(false)), CsvName);
INSTANTIATE_TEST_SUITE_P(CsvSlow, CsvPairs, ::testing::ValuesIn(CsvPairsOrNone(true)), CsvName);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(CsvPairs);  // LoadsAllPairs fails then

// ---------------------------------------------------------------------------------------------
// Regions as unions of unit cells.
//
// A cell (x, y, z) is the closed unit cube [x, x+1] x [y, y+1] x [z, z+1]; in the plane z = 0 and
// it is the closed square [x, x+1] x [y, y+1]. A region is the union of a finite set S of cells,
// a regular closed set. For regions A and B of cell sets SA and SB, with the neighbourhood N(c)
// of a cell c the 3 x 3 (x 3) block of cells around and including c (the cells that share a
// face, an edge or a corner with c, and c):
//   - A meets B iff some c in SA has N(c) meeting SB (closed cells intersect iff they are
//     neighbours);
//   - the interiors meet iff SA and SB share a cell (an open set that meets A meets the interior
//     of some cell of A, and the interior of a cell lies in no other cell);
//   - A is inside B iff SA is a subset of SB (the interior of a cell of SA \ SB misses B);
//   - A is inside the interior of B iff N(c) is inside SB for every c in SA (a point p of A is
//     interior to B iff every cell that holds p is in SB, and the cells that hold points of c are
//     exactly N(c)).
// Hence DC: no contact; EC: contact, no common cell; EQ: SA = SB; TPP / NTPP: SA a proper subset
// of SB, by the last rule; TPPi / NTPPi likewise; PO otherwise.
using Cell = std::array<int, 3>;
using Cells = std::set<Cell>;

bool Has(const Cells& s, const Cell& c) { return s.count(c) > 0; }

bool Subset(const Cells& a, const Cells& b) {
  return std::includes(b.begin(), b.end(), a.begin(), a.end());
}

// N(c), in the plane (dz = 0 only) or in space.
std::vector<Cell> Neighbourhood(const Cell& c, bool planar) {
  std::vector<Cell> n;
  const int dz_max = planar ? 0 : 1;
  for (int dx = -1; dx <= 1; ++dx) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dz = -dz_max; dz <= dz_max; ++dz) n.push_back({c[0] + dx, c[1] + dy, c[2] + dz});
    }
  }
  return n;
}

// Every neighbourhood of a cell of `a` lies in `b`.
bool InsideInterior(const Cells& a, const Cells& b, bool planar) {
  for (const Cell& c : a) {
    for (const Cell& n : Neighbourhood(c, planar)) {
      if (!Has(b, n)) return false;
    }
  }
  return true;
}

// The RCC-8 relation of the regions of `a` and `b` (non-empty), by the rules above.
Rcc8 CellRelation(const Cells& a, const Cells& b, bool planar) {
  bool contact = false, common = false;
  for (const Cell& c : a) {
    common = common || Has(b, c);
    for (const Cell& n : Neighbourhood(c, planar)) contact = contact || Has(b, n);
  }
  if (!contact) return Rcc8::kDC;
  if (!common) return Rcc8::kEC;
  const bool a_in_b = Subset(a, b), b_in_a = Subset(b, a);
  if (a_in_b && b_in_a) return Rcc8::kEQ;
  if (a_in_b) return InsideInterior(a, b, planar) ? Rcc8::kNTPP : Rcc8::kTPP;
  if (b_in_a) return InsideInterior(b, a, planar) ? Rcc8::kNTPPi : Rcc8::kTPPi;
  return Rcc8::kPO;
}

// The footprint (z = 0) extruded over the layers z0 .. z1 - 1, i.e. to the prism over [z0, z1].
Cells Extrude(const Cells& footprint, int z0, int z1) {
  Cells out;
  for (const Cell& c : footprint) {
    for (int z = z0; z < z1; ++z) out.insert({c[0], c[1], z});
  }
  return out;
}

TEST(CellRelation, RulesOnSmallCases) {
  const Cells one = {{0, 0, 0}};
  EXPECT_EQ(CellRelation(one, {{2, 0, 0}}, true), Rcc8::kDC);
  EXPECT_EQ(CellRelation(one, {{1, 0, 0}}, true), Rcc8::kEC);  // an edge
  EXPECT_EQ(CellRelation(one, {{1, 1, 0}}, true), Rcc8::kEC);  // a corner
  EXPECT_EQ(CellRelation(one, {{0, 0, 0}, {1, 0, 0}}, true), Rcc8::kTPP);
  Cells block;
  for (int x = -1; x <= 1; ++x) {
    for (int y = -1; y <= 1; ++y) block.insert({x, y, 0});
  }
  EXPECT_EQ(CellRelation(one, block, true), Rcc8::kNTPP);
  EXPECT_EQ(CellRelation(block, one, true), Rcc8::kNTPPi);
  // The planar NTPP extruded over the same layer only touches top and bottom: TPP.
  EXPECT_EQ(CellRelation(one, block, false), Rcc8::kTPP);
  EXPECT_EQ(CellRelation(Extrude(one, 1, 2), Extrude(block, 0, 3), false), Rcc8::kNTPP);
  EXPECT_EQ(CellRelation({{0, 0, 0}, {1, 0, 0}}, {{1, 0, 0}, {2, 0, 0}}, true), Rcc8::kPO);
  // A ring of 8 cells and the cell of its hole: EC.
  Cells ring = block;
  ring.erase({0, 0, 0});
  EXPECT_EQ(CellRelation(ring, one, true), Rcc8::kEC);
}

// No two cells of `s` (planar) meet only at a corner: no 2 x 2 block holds exactly two diagonal
// cells. MakeExtrudedPolygon needs that (rings may not touch), and then every lattice point has
// at most one boundary edge leaving it.
bool CornerContactOnly(const Cells& s) {
  for (const Cell& c : s) {
    for (const int dx : {-1, 1}) {
      for (const int dy : {-1, 1}) {
        if (Has(s, {c[0] + dx, c[1] + dy, 0}) && !Has(s, {c[0] + dx, c[1], 0}) &&
            !Has(s, {c[0], c[1] + dy, 0})) {
          return true;
        }
      }
    }
  }
  return false;
}

// The 4-connected component of `s` (planar) that holds `seed`.
Cells Component(const Cells& s, const Cell& seed) {
  Cells found = {seed};
  std::vector<Cell> stack = {seed};
  while (!stack.empty()) {
    const Cell d = stack.back();
    stack.pop_back();
    for (const Cell& e : {Cell{d[0] + 1, d[1], 0}, Cell{d[0] - 1, d[1], 0}, Cell{d[0], d[1] + 1, 0},
                          Cell{d[0], d[1] - 1, 0}}) {
      if (Has(s, e) && found.insert(e).second) stack.push_back(e);
    }
  }
  return found;
}

// Where lattice point (i, j) goes: (offset_x + scale * i, offset_y + scale * j); heights
// likewise with offset_z. The identity for exact integer cases; scaled by 0.1 and shifted by
// thirds for coordinates that are not dyadic (x -> offset + scale * x is monotonic, and
// axis-parallel edges stay axis-parallel, so the relation is unchanged).
struct Lattice {
  double scale = 1, offset_x = 0, offset_y = 0, offset_z = 0;
  Eigen::Vector2d At(int i, int j) const { return {offset_x + scale * i, offset_y + scale * j}; }
  double Z(int k) const { return offset_z + scale * k; }
};

// The boundary of a planar cell set as polygons with holes: one polygon per 4-connected
// component, the outer ring counter-clockwise, the holes clockwise, with vertices only where the
// boundary turns. \pre !CornerContactOnly(s).
std::vector<Polygon2> ToPolygons(const Cells& s, const Lattice& lattice) {
  using Point = std::pair<int, int>;
  // Directed boundary edges with the region on their left, from their start point.
  std::map<Point, std::pair<Point, Cell>> next;
  for (const Cell& c : s) {
    const int x = c[0], y = c[1];
    auto edge = [&](Point from, Point to, Cell across) {
      if (!Has(s, across)) next.emplace(from, std::make_pair(to, c));
    };
    edge({x, y}, {x + 1, y}, {x, y - 1, 0});
    edge({x + 1, y}, {x + 1, y + 1}, {x + 1, y, 0});
    edge({x + 1, y + 1}, {x, y + 1}, {x, y + 1, 0});
    edge({x, y + 1}, {x, y}, {x - 1, y, 0});
  }
  std::map<Cell, int> component;
  int components = 0;
  for (const Cell& c : s) {
    if (component.count(c)) continue;
    for (const Cell& d : Component(s, c)) component[d] = components;
    ++components;
  }
  std::vector<Polygon2> polygons(components);
  while (!next.empty()) {
    const Point start = next.begin()->first;
    const int label = component.at(next.begin()->second.second);
    std::vector<Point> loop;
    Point p = start;
    do {
      auto it = next.find(p);
      EXPECT_NE(it, next.end()) << "boundary tracing lost its way";
      if (it == next.end()) return {};
      loop.push_back(p);
      p = it->second.first;
      next.erase(it);
    } while (p != start);
    std::int64_t twice_area = 0;
    Ring2 ring;
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const Point& a = loop[(i + loop.size() - 1) % loop.size()];
      const Point& b = loop[i];
      const Point& c = loop[(i + 1) % loop.size()];
      twice_area += std::int64_t{b.first} * c.second - std::int64_t{c.first} * b.second;
      const bool straight = (b.first - a.first) == (c.first - b.first) &&
                            (b.second - a.second) == (c.second - b.second);
      if (!straight) ring.push_back(lattice.At(b.first, b.second));
    }
    if (twice_area > 0) {
      EXPECT_TRUE(polygons[label].outer.empty()) << "two outer rings for one component";
      polygons[label].outer = std::move(ring);
    } else {
      polygons[label].holes.push_back(std::move(ring));
    }
  }
  return polygons;
}

// The polygons as WKT (for failure messages: paste into any WKT viewer).
std::string ToWkt(const std::vector<Polygon2>& polygons) {
  auto ring = [](const Ring2& r) {
    std::vector<std::string> points;
    for (const auto& p : r) points.push_back(absl::StrCat(p.x(), " ", p.y()));
    points.push_back(points.front());
    return absl::StrCat("(", absl::StrJoin(points, ", "), ")");
  };
  std::vector<std::string> parts;
  for (const Polygon2& p : polygons) {
    std::vector<std::string> rings = {ring(p.outer)};
    for (const Ring2& h : p.holes) rings.push_back(ring(h));
    parts.push_back(absl::StrCat("(", absl::StrJoin(rings, ", "), ")"));
  }
  return absl::StrCat("MULTIPOLYGON(", absl::StrJoin(parts, ", "), ")");
}

TEST(ToPolygons, RingWithIslandInItsHole) {
  Cells s;
  for (int x = 0; x < 5; ++x) {
    for (int y = 0; y < 5; ++y) {
      if (x == 0 || y == 0 || x == 4 || y == 4) s.insert({x, y, 0});
    }
  }
  s.insert({2, 2, 0});
  ASSERT_FALSE(CornerContactOnly(s));
  const std::vector<Polygon2> p = ToPolygons(s, Lattice{});
  ASSERT_EQ(p.size(), 2u) << ToWkt(p);
  EXPECT_EQ(p[0].outer.size(), 4u) << ToWkt(p);
  ASSERT_EQ(p[0].holes.size(), 1u) << ToWkt(p);
  EXPECT_EQ(p[0].holes[0].size(), 4u) << ToWkt(p);
  EXPECT_EQ(p[1].outer.size(), 4u) << ToWkt(p);
  EXPECT_TRUE(MakeExtrudedPolygon(p, 0, 1).ok());
  EXPECT_TRUE(CornerContactOnly({{0, 0, 0}, {1, 1, 0}}));
}

// ---------------------------------------------------------------------------------------------
// Random cases.

constexpr int kGrid = 10;  // cells in [0, kGrid)^2 for generated footprints

// Portable draws from mt19937 (whose output the standard fixes; the distributions it does not).
int Uniform(std::mt19937& g, int lo, int hi) {
  return lo + static_cast<int>(g() % static_cast<std::uint32_t>(hi - lo + 1));
}
double Uniform01(std::mt19937& g) { return g() / 4294967296.0; }
bool Chance(std::mt19937& g, int percent) { return Uniform(g, 1, 100) <= percent; }

Cells Rectangle(int x0, int y0, int w, int h) {
  Cells s;
  for (int x = x0; x < x0 + w; ++x) {
    for (int y = y0; y < y0 + h; ++y) s.insert({x, y, 0});
  }
  return s;
}

void Add(Cells* s, const Cells& t) { s->insert(t.begin(), t.end()); }
void Remove(Cells* s, const Cells& t) {
  for (const Cell& c : t) s->erase(c);
}

// 1 to 3 rectangles and L-shapes, then up to two holes each wrapped in a full ring of cells.
Cells RandomShape(std::mt19937& g) {
  Cells s;
  const int pieces = Uniform(g, 1, 3);
  for (int k = 0; k < pieces; ++k) {
    const int x0 = Uniform(g, 0, kGrid - 2), y0 = Uniform(g, 0, kGrid - 2);
    const int w = Uniform(g, 1, std::min(5, kGrid - x0));
    const int h = Uniform(g, 1, std::min(5, kGrid - y0));
    Cells piece = Rectangle(x0, y0, w, h);
    if (w >= 2 && h >= 2 && Chance(g, 40)) {  // an L: cut a corner
      const int cw = Uniform(g, 1, w - 1), ch = Uniform(g, 1, h - 1);
      const int cx = Chance(g, 50) ? x0 : x0 + w - cw, cy = Chance(g, 50) ? y0 : y0 + h - ch;
      Remove(&piece, Rectangle(cx, cy, cw, ch));
    }
    Add(&s, piece);
  }
  for (int holes = Uniform(g, 0, 2); holes > 0; --holes) {
    const int w = Uniform(g, 1, 3), h = Uniform(g, 1, 3);
    const int x0 = Uniform(g, 1, kGrid - 1 - w), y0 = Uniform(g, 1, kGrid - 1 - h);
    if (Subset(Rectangle(x0 - 1, y0 - 1, w + 2, h + 2), s)) Remove(&s, Rectangle(x0, y0, w, h));
  }
  return s;
}

// The cells of `s` whose neighbourhood is in `s`.
Cells Eroded(const Cells& s) {
  Cells out;
  for (const Cell& c : s) {
    if (InsideInterior({c}, s, true)) out.insert(c);
  }
  return out;
}

Cells Dilated(const Cells& s) {
  Cells out;
  for (const Cell& c : s) {
    for (const Cell& n : Neighbourhood(c, true)) out.insert(n);
  }
  return out;
}

Cells Shifted(const Cells& s, int dx, int dy) {
  Cells out;
  for (const Cell& c : s) out.insert({c[0] + dx, c[1] + dy, 0});
  return out;
}

struct RandomCase {
  std::string strategy;
  Cells a, b;              // footprints (z = 0)
  int za0, za1, zb0, zb1;  // height intervals in lattice units
};

// B derived from A by one of several strategies meant to produce every relation, with the
// contacts (shared edges, shared vertices, filled holes) that make RCC-8 hard.
std::optional<RandomCase> TryRandomCase(std::mt19937& g) {
  RandomCase c;
  c.a = RandomShape(g);
  static const char* const kStrategies[] = {"independent", "shifted",  "equal",   "subset",
                                            "eroded",      "superset", "dilated", "adjacent",
                                            "frame",       "in_hole"};
  const int strategy = Uniform(g, 0, 9);
  c.strategy = kStrategies[strategy];
  switch (strategy) {
    case 0:
      c.b = RandomShape(g);
      break;
    case 1: {
      int dx = Uniform(g, -3, 3), dy = Uniform(g, -3, 3);
      if (dx == 0 && dy == 0) dx = 1;
      c.b = Shifted(c.a, dx, dy);
      break;
    }
    case 2:
      c.b = c.a;
      break;
    case 3:
      c.b = c.a;
      Remove(&c.b, Rectangle(Uniform(g, 0, kGrid - 1), Uniform(g, 0, kGrid - 1), Uniform(g, 1, 3),
                             Uniform(g, 1, 3)));
      break;
    case 4:
      c.b = Eroded(c.a);
      if (Chance(g, 50)) c.b = Eroded(c.b);
      break;
    case 5:
      c.b = c.a;
      Add(&c.b, Rectangle(Uniform(g, 0, kGrid - 1), Uniform(g, 0, kGrid - 1), Uniform(g, 1, 4),
                          Uniform(g, 1, 4)));
      break;
    case 6:
      c.b = Dilated(c.a);
      break;
    case 7: {
      // A rectangle grown from a free cell next to A, staying off A.
      const Cells ring = [&] {
        Cells r = Dilated(c.a);
        Remove(&r, c.a);
        return r;
      }();
      auto it = ring.begin();
      std::advance(it, Uniform(g, 0, static_cast<int>(ring.size()) - 1));
      int x0 = (*it)[0], y0 = (*it)[1], x1 = x0 + 1, y1 = y0 + 1;
      for (int step = Uniform(g, 0, 6); step > 0; --step) {
        static constexpr int kGrow[4][4] = {
            {-1, 0, 0, 0}, {0, -1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
        const int* d = kGrow[Uniform(g, 0, 3)];
        const int nx0 = x0 + d[0], ny0 = y0 + d[1], nx1 = x1 + d[2], ny1 = y1 + d[3];
        const Cells grown = Rectangle(nx0, ny0, nx1 - nx0, ny1 - ny0);
        if (std::none_of(grown.begin(), grown.end(), [&](const Cell& e) { return Has(c.a, e); })) {
          x0 = nx0, y0 = ny0, x1 = nx1, y1 = ny1;
        }
      }
      c.b = Rectangle(x0, y0, x1 - x0, y1 - y0);
      break;
    }
    case 8: {
      // Everything around A in its bounding box grown by one: A's holes filled and its outside.
      int x0 = kGrid, y0 = kGrid, x1 = 0, y1 = 0;
      for (const Cell& d : c.a) {
        x0 = std::min(x0, d[0]), y0 = std::min(y0, d[1]);
        x1 = std::max(x1, d[0] + 1), y1 = std::max(y1, d[1] + 1);
      }
      c.b = Rectangle(x0 - 1, y0 - 1, x1 - x0 + 2, y1 - y0 + 2);
      Remove(&c.b, c.a);
      if (Chance(g, 30)) Add(&c.b, Rectangle(x0, y0, 1, 1));  // and maybe a corner of A
      break;
    }
    default: {
      // A's holes, all of them or what is left after eroding them.
      Cells outside = Rectangle(-1, -1, kGrid + 2, kGrid + 2);
      Remove(&outside, c.a);
      const Cells open = Component(outside, {-1, -1, 0});
      Remove(&outside, open);
      c.b = Chance(g, 50) ? outside : Eroded(outside);
      break;
    }
  }
  if (c.b.empty() || CornerContactOnly(c.a) || CornerContactOnly(c.b)) return std::nullopt;
  if (Chance(g, 50)) std::swap(c.a, c.b);
  // Heights: A over [1, 4], B over an interval in every relation to it (twice each, the same
  // interval four times, apart once), at random.
  static constexpr int kB[][2] = {{1, 4}, {1, 4}, {1, 4}, {1, 4}, {4, 6}, {-1, 1},
                                  {0, 2}, {3, 5}, {1, 2}, {3, 4}, {2, 3}, {2, 3},
                                  {0, 4}, {1, 5}, {0, 5}, {0, 5}, {5, 6}};
  const int k = Uniform(g, 0, static_cast<int>(std::size(kB)) - 1);
  c.za0 = 1, c.za1 = 4, c.zb0 = kB[k][0], c.zb1 = kB[k][1];
  // Nested in the plane: often nested in height the same way too, for NTPP and NTPPi in space.
  const Rcc8 planar = CellRelation(c.a, c.b, true);
  if ((planar == Rcc8::kNTPP || planar == Rcc8::kNTPPi) && Chance(g, 50)) {
    c.zb0 = planar == Rcc8::kNTPP ? 0 : 2;
    c.zb1 = planar == Rcc8::kNTPP ? 5 : 3;
  }
  return c;
}

std::vector<RandomCase> RandomCases(std::uint32_t seed, int n) {
  std::mt19937 g(seed);
  std::vector<RandomCase> cases;
  while (static_cast<int>(cases.size()) < n) {
    if (std::optional<RandomCase> c = TryRandomCase(g)) cases.push_back(*std::move(c));
  }
  return cases;
}

struct Built {
  Solid a, b;
  std::vector<Polygon2> pa, pb;
  Rcc8 expected_2d, expected_3d;
};

// The prisms of a case on `lattice` and the relations from the cell sets; nullopt (with a
// failure) when MakeExtrudedPolygon refuses a footprint.
std::optional<Built> Build(const RandomCase& c, const Lattice& lattice) {
  std::vector<Polygon2> pa = ToPolygons(c.a, lattice), pb = ToPolygons(c.b, lattice);
  absl::StatusOr<Solid> a = MakeExtrudedPolygon(pa, lattice.Z(c.za0), lattice.Z(c.za1));
  absl::StatusOr<Solid> b = MakeExtrudedPolygon(pb, lattice.Z(c.zb0), lattice.Z(c.zb1));
  if (!a.ok() || !b.ok()) {
    ADD_FAILURE() << c.strategy << " case: MakeExtrudedPolygon refuses "
                  << (a.ok() ? "B " + ToWkt(pb) : "A " + ToWkt(pa)) << ": "
                  << (a.ok() ? b.status() : a.status());
    return std::nullopt;
  }
  return Built{*std::move(a),
               *std::move(b),
               std::move(pa),
               std::move(pb),
               CellRelation(c.a, c.b, true),
               CellRelation(Extrude(c.a, c.za0, c.za1), Extrude(c.b, c.zb0, c.zb1), false)};
}

std::string Describe(const RandomCase& c, const Built& built) {
  return absl::StrCat(c.strategy, " case, 2D ", Rcc8Name(built.expected_2d),
                      ": A = ", ToWkt(built.pa), " x [", c.za0, ", ", c.za1,
                      "], B = ", ToWkt(built.pb), " x [", c.zb0, ", ", c.zb1, "]");
}

// How often each relation was expected, for the log and the coverage checks.
std::string Tally(const std::map<Rcc8, int>& counts) {
  std::vector<std::string> parts;
  for (Rcc8 r : kAllRcc8) {
    parts.push_back(absl::StrCat(Rcc8Name(r), " ", counts.count(r) ? counts.at(r) : 0));
  }
  return absl::StrJoin(parts, ", ");
}

constexpr int kRandomPairs = 300;
constexpr int kMaxReported = 25;  // failures shown in detail per test; the rest are counted

// The oracle's two routes agree: the relation of the extruded cell sets equals the product of
// the planar relation and the interval relation (README rule, ProductRelation).
TEST(RandomPrisms, CellOracleAgreesWithTheProductRule) {
  for (const RandomCase& c : RandomCases(20240611, 2000)) {
    const Rcc8 product =
        ProductRelation(CellRelation(c.a, c.b, true), IntervalRelation(c.za0, c.za1, c.zb0, c.zb1));
    const Rcc8 cells = CellRelation(Extrude(c.a, c.za0, c.za1), Extrude(c.b, c.zb0, c.zb1), false);
    ASSERT_EQ(product, cells) << c.strategy << " " << ToWkt(ToPolygons(c.a, {})) << " x [" << c.za0
                              << ", " << c.za1 << "] / " << ToWkt(ToPolygons(c.b, {})) << " x ["
                              << c.zb0 << ", " << c.zb1 << "]";
  }
}

// Runs `check` (which returns its number of failures) over the cases, limiting the detail
// reported, and logs the tally of expected relations.
template <typename Check>
void RunCases(const std::vector<RandomCase>& cases, const Lattice& lattice, const char* name,
              Check check, std::map<Rcc8, int>* planar = nullptr,
              std::map<Rcc8, int>* spatial = nullptr) {
  int failed_cases = 0;
  std::map<Rcc8, int> counts_2d, counts_3d;
  PathCounts().clear();
  for (const RandomCase& c : cases) {
    std::optional<Built> built = Build(c, lattice);
    if (!built) {
      ++failed_cases;
      continue;
    }
    ++counts_2d[built->expected_2d];
    ++counts_3d[built->expected_3d];
    if (failed_cases >= kMaxReported) {
      // Past the detailed ones: count failures without reporting them.
      bool failed = false;
      {
        ::testing::TestPartResultArray results;
        ::testing::ScopedFakeTestPartResultReporter reporter(
            ::testing::ScopedFakeTestPartResultReporter::INTERCEPT_ONLY_CURRENT_THREAD, &results);
        failed = check(c, *built) > 0;
      }
      if (failed) ++failed_cases;
    } else if (check(c, *built) > 0) {
      ++failed_cases;
    }
  }
  std::cout << "[ " << name << " ] " << cases.size() << " cases, " << failed_cases
            << " failed; expected 2D: " << Tally(counts_2d) << "; 3D: " << Tally(counts_3d)
            << "; paths:";
  for (const auto& [path, n] : PathCounts()) std::cout << " " << RelatePathName(path) << " " << n;
  std::cout << "\n";
  EXPECT_EQ(failed_cases, 0) << name << ": " << failed_cases << " of " << cases.size()
                             << " cases failed (details of the first " << kMaxReported << ")";
  if (planar) *planar = counts_2d;
  if (spatial) *spatial = counts_3d;
}

// Random grid polygons extruded over random intervals: Relate against the cell sets.
TEST(RandomPrisms, MatchTheCellRelation) {
  std::map<Rcc8, int> planar, spatial;
  RunCases(
      RandomCases(7, kRandomPairs), Lattice{}, "random prisms",
      [](const RandomCase& c, const Built& built) {
        return CheckPair(built.a, built.b, built.expected_3d, Describe(c, built));
      },
      &planar, &spatial);
  // The generator must keep producing every relation, in the plane and in space.
  for (Rcc8 r : kAllRcc8) {
    EXPECT_GE(planar[r], 5) << "too few planar " << Rcc8Name(r) << " cases";
    EXPECT_GE(spatial[r], 5) << "too few spatial " << Rcc8Name(r) << " cases";
  }
}

// The same kind of cases on a lattice of non-dyadic coordinates (0.1 apart, offset by thirds):
// exactness does not depend on integer input, and Relate(B, A) is the converse of Relate(A, B)
// (CheckPair checks both directions).
TEST(RandomPrisms, ConverseSymmetryOnNonDyadicCoordinates) {
  const Lattice lattice{0.1, 1.0 / 3, -2.0 / 3, 7.0 / 3};
  RunCases(RandomCases(11, kRandomPairs / 3), lattice, "non-dyadic lattice",
           [](const RandomCase& c, const Built& built) {
             return CheckPair(built.a, built.b, built.expected_3d, Describe(c, built));
           });
}

Eigen::Quaterniond RandomRotation(std::mt19937& g) {
  // Shoemake's uniform unit quaternion.
  const double u1 = Uniform01(g), u2 = 2 * M_PI * Uniform01(g), u3 = 2 * M_PI * Uniform01(g);
  const double s1 = std::sqrt(1 - u1), s2 = std::sqrt(u1);
  return Eigen::Quaterniond(s2 * std::cos(u3), s1 * std::sin(u2), s1 * std::cos(u2),
                            s2 * std::sin(u3));
}

std::string MotionText(const Pose& m) {
  const auto& q = m.rotation;
  const auto& t = m.translation;
  return absl::StrCat("rotation (w ", q.w(), ", x ", q.x(), ", y ", q.y(), ", z ", q.z(),
                      "), translation (", t.x(), ", ", t.y(), ", ", t.z(), ")");
}

Pose RandomMotion(std::mt19937& g) {
  Pose m;
  m.rotation = RandomRotation(g);
  m.translation = Eigen::Vector3d(Uniform01(g), Uniform01(g), Uniform01(g)) * 100 -
                  Eigen::Vector3d::Constant(50);
  return m;
}

// Motions whose application in double precision is exact on small integers: integer
// translations and the half turns about the axes (their rotation matrices hold only 0 and +-1).
Pose ExactMotion(std::mt19937& g) {
  static const Eigen::Quaterniond kTurns[] = {
      Eigen::Quaterniond(1, 0, 0, 0), Eigen::Quaterniond(0, 1, 0, 0),
      Eigen::Quaterniond(0, 0, 1, 0), Eigen::Quaterniond(0, 0, 0, 1)};
  Pose m;
  m.rotation = kTurns[Uniform(g, 0, 3)];
  m.translation = Eigen::Vector3d(Uniform(g, -20, 20), Uniform(g, -20, 20), Uniform(g, -20, 20));
  return m;
}

// Whether a relation survives perturbing the coordinates by far less than a cell: no contact
// without overlap, no containment that touches, no equality. For cell regions, DC keeps a gap
// of a cell, PO has a cell of each outside the other, NTPP(i) a margin of a cell.
bool Robust(Rcc8 r) {
  return r == Rcc8::kDC || r == Rcc8::kPO || r == Rcc8::kNTPP || r == Rcc8::kNTPPi;
}

// One exact rigid motion applied to both poses changes nothing, even with tolerance 0.
TEST(RigidMotion, ExactMotionsKeepTheExactRelation) {
  std::mt19937 g(5);
  RunCases(RandomCases(13, kRandomPairs / 3), Lattice{}, "exact motions",
           [&g](const RandomCase& c, const Built& built) {
             const Pose m = ExactMotion(g);
             return CheckPair(built.a, m, built.b, m, built.expected_3d,
                              absl::StrCat(Describe(c, built), ", both moved by ", MotionText(m)));
           });
}

// A general rigid motion, tolerance 0: the motion is applied in double precision, which moves
// touching faces apart or into each other by rounding; only relations that survive that are
// checked. The converse is checked for all (the same rounded meshes in both directions).
TEST(RigidMotion, GeneralMotionsKeepRobustRelations) {
  std::mt19937 g(17);
  RunCases(RandomCases(19, kRandomPairs / 3), Lattice{}, "general motions, tolerance 0",
           [&g](const RandomCase& c, const Built& built) {
             const Pose m = RandomMotion(g);
             const std::string what =
                 absl::StrCat(Describe(c, built), ", both moved by ", MotionText(m));
             if (Robust(built.expected_3d)) {
               return CheckPair(built.a, m, built.b, m, built.expected_3d, what);
             }
             int failures = 0;
             for (const bool general : {false, true}) {
               RelateOptions o;
               o.general_only = general;
               absl::StatusOr<Rcc8> ab = Relate(built.a, m, built.b, m, o);
               absl::StatusOr<Rcc8> ba = Relate(built.b, m, built.a, m, o);
               if (!ab.ok() || !ba.ok()) {
                 ADD_FAILURE() << what << ": " << (ab.ok() ? ba.status() : ab.status());
                 ++failures;
               } else if (*ba != Converse(*ab)) {
                 ADD_FAILURE() << what << (general ? ", general path" : "") << ": A to B "
                               << Rcc8Name(*ab) << " but B to A " << Rcc8Name(*ba);
                 ++failures;
               }
             }
             return failures;
           });
}

// A general rigid motion with tolerance 1e-9 (far below the cell size): every relation is kept.
TEST(RigidMotion, GeneralMotionsWithToleranceKeepEveryRelation) {
  constexpr double kTolerance = 1e-9;
  {
    // Skipped while Relate has no tolerance path for prisms.
    const RandomCase c = RandomCases(23, 1)[0];
    std::optional<Built> built = Build(c, Lattice{});
    ASSERT_TRUE(built);
    RelateOptions o;
    o.tolerance = kTolerance;
    std::mt19937 g(31);
    const Pose m = RandomMotion(g);
    // A pair whose boxes meet, so that the bounding-box path does not answer.
    absl::StatusOr<Rcc8> r = Relate(built->a, m, built->a, m, o);
    if (r.status().code() == absl::StatusCode::kUnimplemented) {
      GTEST_SKIP() << "Relate with tolerance > 0: " << r.status();
    }
  }
  std::mt19937 g(29);
  RunCases(RandomCases(23, kRandomPairs / 3), Lattice{}, "general motions, tolerance 1e-9",
           [&g](const RandomCase& c, const Built& built) {
             const Pose m = RandomMotion(g);
             return CheckPair(built.a, m, built.b, m, built.expected_3d,
                              absl::StrCat(Describe(c, built), ", both moved by ", MotionText(m),
                                           ", tolerance 1e-9"),
                              kTolerance);
           });
}

}  // namespace
}  // namespace qstrr::geometry
