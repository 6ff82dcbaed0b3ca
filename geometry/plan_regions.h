// Regions of a floor plan (issue 15, floor coverage): exact boolean operations on polygons with
// holes and the overlay of many regions, with CGAL's planar arrangements on exact constructions
// (Polygon_set_2, Arrangement_2). Inputs are doubles; results are rounded to doubles once, at
// the end of each call.
#ifndef QSTRR_GEOMETRY_PLAN_REGIONS_H_
#define QSTRR_GEOMETRY_PLAN_REGIONS_H_

#include <vector>

#include "absl/status/statusor.h"
#include "geometry/solid.h"

namespace qstrr::geometry {

// A region of the plane: polygons with holes whose interiors are pairwise disjoint (rings of
// any orientation on input; counter-clockwise outer rings and clockwise holes on output).
using Region2 = std::vector<Polygon2>;

// The region's area (its outer rings' less its holes').
double Area(const Region2& region);

// `base` less the union of `cuts` (the shadows of occluders on a plane). A ring may touch
// itself at vertices (as results do where a hole meets the outer boundary); one that crosses
// itself (rounding can fold a ring over by a hair) is taken by its winding numbers: what it
// winds around counter-clockwise. Errors: INTERNAL for a failure inside CGAL; as much for the
// functions below.
absl::StatusOr<Region2> Subtract(const Region2& base, const std::vector<Ring2>& cuts);
absl::StatusOr<Region2> Difference(const Region2& base, const Region2& cuts);
absl::StatusOr<Region2> Intersect(const Region2& a, const Region2& b);
absl::StatusOr<Region2> Unite(const std::vector<Region2>& parts);

// A face of the overlay of regions: a piece of the plane that each region holds wholly or not at
// all.
struct OverlayFace {
  std::vector<int> regions;  // the indices of the regions that hold it, ascending
  Polygon2 polygon;
  double area = 0;
};

// The overlay of `regions`: the faces of the arrangement of their boundaries that lie in at
// least one of them, each with the regions it lies in (so that what any combination of regions
// shares is a sum of faces).
absl::StatusOr<std::vector<OverlayFace>> Overlay(const std::vector<Region2>& regions);

}  // namespace qstrr::geometry

#endif  // QSTRR_GEOMETRY_PLAN_REGIONS_H_
