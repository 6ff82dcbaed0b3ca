#include "geometry/wkt.h"

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace qstrr::geometry {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::SizeIs;

MATCHER_P2(At, x, y, "") { return arg.x() == x && arg.y() == y; }

std::vector<Polygon2> Parse(absl::string_view wkt) {
  auto r = ParseWktPolygons(wkt);
  EXPECT_TRUE(r.ok()) << wkt << ": " << r.status();
  return r.ok() ? *std::move(r) : std::vector<Polygon2>{};
}

TEST(ParseWktPolygons, PolygonDropsTheClosingPoint) {
  const auto p = Parse("POLYGON((0 0, 4 0, 4 3, 0 0))");
  ASSERT_THAT(p, SizeIs(1));
  EXPECT_THAT(p[0].outer, ElementsAre(At(0, 0), At(4, 0), At(4, 3)));
  EXPECT_THAT(p[0].holes, IsEmpty());
}

TEST(ParseWktPolygons, KeepsAnUnclosedRingAsWritten) {
  const auto p = Parse("POLYGON((0 0, 4 0, 4 3))");
  ASSERT_THAT(p, SizeIs(1));
  EXPECT_THAT(p[0].outer, ElementsAre(At(0, 0), At(4, 0), At(4, 3)));
}

TEST(ParseWktPolygons, ClosingPointMustRepeatTheFirstExactly) {
  const auto p = Parse("POLYGON((0 0, 4 0, 4 3, 0 1e-300))");
  ASSERT_THAT(p, SizeIs(1));
  EXPECT_THAT(p[0].outer, SizeIs(4));
}

TEST(ParseWktPolygons, Holes) {
  const auto p = Parse(
      "POLYGON ((0 0, 10 0, 10 10, 0 10, 0 0), (2 2, 2 4, 4 4, 2 2), "
      "(6 6, 6 8, 8 8, 6 6))");
  ASSERT_THAT(p, SizeIs(1));
  EXPECT_THAT(p[0].outer, SizeIs(4));
  ASSERT_THAT(p[0].holes, SizeIs(2));
  EXPECT_THAT(p[0].holes[0], ElementsAre(At(2, 2), At(2, 4), At(4, 4)));
  EXPECT_THAT(p[0].holes[1], ElementsAre(At(6, 6), At(6, 8), At(8, 8)));
}

TEST(ParseWktPolygons, Multipolygon) {
  const auto p = Parse(
      "MULTIPOLYGON(((0 0, 1 0, 1 1, 0 0)), ((5 5, 9 5, 9 9, 5 9, 5 5), (6 6, 7 6, 7 7, 6 6)))");
  ASSERT_THAT(p, SizeIs(2));
  EXPECT_THAT(p[0].outer, ElementsAre(At(0, 0), At(1, 0), At(1, 1)));
  EXPECT_THAT(p[0].holes, IsEmpty());
  EXPECT_THAT(p[1].outer, SizeIs(4));
  ASSERT_THAT(p[1].holes, SizeIs(1));
  EXPECT_THAT(p[1].holes[0], ElementsAre(At(6, 6), At(7, 6), At(7, 7)));
}

TEST(ParseWktPolygons, CaseAndWhitespace) {
  const auto p = Parse(" \t\n mUlTiPoLyGoN\r\n(\t(\n(0\t0 ,1 0\n,\n1   1,0 0 ) ) )\n ");
  ASSERT_THAT(p, SizeIs(1));
  EXPECT_THAT(p[0].outer, ElementsAre(At(0, 0), At(1, 0), At(1, 1)));
  EXPECT_THAT(Parse("polygon((0 0,1 0,1 1,0 0))"), SizeIs(1));
  EXPECT_THAT(Parse("POLYGON((0 0,1 0,1 1,0 0))"), SizeIs(1));
}

TEST(ParseWktPolygons, Numbers) {
  const auto p = Parse("POLYGON((-1.5 +2, .25 -.5, 1e3 2.5E-1, 3. 0, 0.1 1e+2, 0 -0))");
  ASSERT_THAT(p, SizeIs(1));
  EXPECT_THAT(p[0].outer, ElementsAre(At(-1.5, 2), At(0.25, -0.5), At(1000, 0.25), At(3, 0),
                                      At(0.1, 100), At(0, 0)));
}

struct BadCase {
  const char* name;
  const char* wkt;
  const char* message;  // the expected message contains this
};

class BadWkt : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadWkt, IsInvalidArgumentNamingOffsetAndExpectation) {
  const BadCase& c = GetParam();
  auto r = ParseWktPolygons(c.wkt);
  ASSERT_FALSE(r.ok()) << c.wkt;
  EXPECT_EQ(r.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(r.status().message()), HasSubstr(c.message)) << c.wkt;
}

INSTANTIATE_TEST_SUITE_P(
    ParseWktPolygons, BadWkt,
    ::testing::Values(
        BadCase{"empty_text", "", "WKT offset 0: expected POLYGON or MULTIPOLYGON, found the end"},
        BadCase{"blank_text", "  \n", "WKT offset 3: expected POLYGON or MULTIPOLYGON"},
        BadCase{"point", "POINT(1 2)",
                "WKT offset 0: expected POLYGON or MULTIPOLYGON, found 'POINT'"},
        BadCase{"glued_keyword", "POLYGONZ((0 0, 1 0, 1 1))", "offset 0"},
        BadCase{"polygon_empty", "POLYGON EMPTY",
                "WKT offset 8: expected '(' (EMPTY geometries are not accepted), found 'E'"},
        BadCase{"multipolygon_empty", "MULTIPOLYGON empty", "WKT offset 13: expected '(' (EMPTY"},
        BadCase{"member_empty", "MULTIPOLYGON(((0 0, 1 0, 1 1)), EMPTY)",
                "WKT offset 32: expected '(' opening a polygon (EMPTY polygons"},
        BadCase{"ring_empty", "POLYGON((0 0, 1 0, 1 1), EMPTY)",
                "WKT offset 25: expected '(' opening a ring (EMPTY rings"},
        BadCase{"z_marker", "POLYGON Z ((0 0 0, 1 0 0, 1 1 0))",
                "WKT offset 8: expected '(' (only two coordinates"},
        BadCase{"third_coordinate", "POLYGON((0 0 0, 1 0, 1 1))",
                "WKT offset 13: expected ',' or ')' after a point, found '0'"},
        BadCase{"one_coordinate", "POLYGON((0 0, 1, 1 1))",
                "WKT offset 15: expected a number (the point's y), found ','"},
        BadCase{"no_ring_paren", "POLYGON(0 0, 1 0, 1 1)",
                "WKT offset 8: expected '(' opening a ring, found '0'"},
        BadCase{"no_ring", "POLYGON()", "WKT offset 8: expected '(' opening a ring, found ')'"},
        BadCase{"no_point", "POLYGON(())",
                "WKT offset 9: expected a number (the point's x), found ')'"},
        BadCase{"unclosed_ring", "POLYGON((0 0, 1 0, 1 1)",
                "WKT offset 23: expected ',' or ')' after a ring, found the end of the text"},
        BadCase{"unclosed_multipolygon", "MULTIPOLYGON(((0 0, 1 0, 1 1))",
                "WKT offset 30: expected ',' or ')' after a polygon, found the end"},
        BadCase{"multipolygon_of_rings", "MULTIPOLYGON((0 0, 1 0, 1 1))",
                "WKT offset 14: expected '(' opening a ring, found '0'"},
        BadCase{"trailing_text", "POLYGON((0 0, 1 0, 1 1)) x",
                "WKT offset 25: expected the end of the text after the geometry, found 'x'"},
        BadCase{"two_geometries", "POLYGON((0 0, 1 0, 1 1))POLYGON((0 0, 1 0, 1 1))",
                "WKT offset 24: expected the end of the text"},
        BadCase{"bad_number", "POLYGON((0 0, a 0, 1 1))",
                "WKT offset 14: expected a number (the point's x), found 'a'"},
        BadCase{"lone_sign", "POLYGON((0 0, - 0, 1 1))", "WKT offset 14: expected a number"},
        BadCase{"lone_dot", "POLYGON((0 0, . 0, 1 1))", "WKT offset 14: expected a number"},
        BadCase{"bad_exponent", "POLYGON((0 0, 1e 0, 1 1))",
                "WKT offset 16: expected the digits of an exponent, found ' '"},
        BadCase{"nan", "POLYGON((0 0, nan 0, 1 1))", "WKT offset 14: expected a number"},
        BadCase{"inf", "POLYGON((0 0, 1 inf, 1 1))", "WKT offset 16: expected a number"},
        BadCase{"out_of_range", "POLYGON((0 0, 1e999 0, 1 1))",
                "WKT offset 14: expected a number (the point's x) within the range of double, "
                "not 1e999"},
        BadCase{"missing_comma", "POLYGON((0 0 1 0, 1 1))", "WKT offset 13: expected ',' or ')'"},
        BadCase{"control_byte", "POLYGON((0 0,\x01 1 0, 1 1))", "found byte 1"}),
    [](const ::testing::TestParamInfo<BadCase>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace qstrr::geometry
