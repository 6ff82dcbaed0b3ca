// Polygons from Well-Known Text (OGC Simple Features, the text form of GEOS, JTS, PostGIS and
// most GIS tools), so that floor plans and test data written as WKT become footprints for
// MakeExtrudedPolygon (geometry/shapes.h). Only what a footprint can be is read: POLYGON and
// MULTIPOLYGON with two coordinates per point.
#ifndef QSTRR_GEOMETRY_WKT_H_
#define QSTRR_GEOMETRY_WKT_H_

#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "geometry/solid.h"

namespace qstrr::geometry {

// The polygons of `wkt`: one for a POLYGON, one per member for a MULTIPOLYGON, in the order
// written, each ring's points in the order written. Keywords are case-insensitive; any
// whitespace (spaces, tabs, line breaks) may separate tokens. Numbers are decimal, with optional
// sign, fraction and exponent, and must be finite.
//
// A ring whose last point equals its first (exactly, as WKT requires) loses that closing point,
// as Ring2 does not repeat it; an unclosed ring is kept as written. Nothing else is checked here:
// ring sizes, simplicity and nesting are MakeExtrudedPolygon's to validate.
//
// Errors: INVALID_ARGUMENT for anything else (another geometry type, EMPTY, a Z or M
// coordinate, a malformed number, trailing text), with the message naming the character offset
// (0-based, in bytes) and what was expected there, e.g.
// "WKT offset 17: expected ',' or ')' after a point, found '3'".
absl::StatusOr<std::vector<Polygon2>> ParseWktPolygons(absl::string_view wkt);

}  // namespace qstrr::geometry

#endif  // QSTRR_GEOMETRY_WKT_H_
