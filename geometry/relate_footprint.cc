// CGAL translation unit: the exact 2D relation of two footprints that touch, by regularized
// boolean operations on polygon sets with exact constructions (Epeck). Used by the prism path of
// Relate when the footprints' boundaries meet without crossing properly.
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_set_2.h>

#include <exception>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "geometry/internal/relate_internal.h"

namespace qstrr::geometry::internal {
namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using Polygon = CGAL::Polygon_2<K>;
using PolygonSet = CGAL::Polygon_set_2<K>;

Polygon ToPolygon(const Ring2& ring) {
  Polygon p;
  for (const auto& q : ring) p.push_back(K::Point_2(q.x(), q.y()));
  if (p.is_clockwise_oriented()) p.reverse_orientation();
  return p;
}

// The union of the polygons, each its outer ring minus its holes (simple polygons only, so that
// rings touching at points are accepted as they are).
PolygonSet ToSet(const std::vector<Polygon2>& polygons) {
  PolygonSet set;
  for (const Polygon2& poly : polygons) {
    PolygonSet piece(ToPolygon(poly.outer));
    for (const Ring2& hole : poly.holes) piece.difference(ToPolygon(hole));
    set.join(piece);
  }
  return set;
}

}  // namespace

absl::Status CheckFootprintRegions(const std::vector<Polygon2>& polygons) {
  try {
    std::vector<PolygonSet> pieces;
    for (std::size_t p = 0; p < polygons.size(); ++p) {
      const PolygonSet outer(ToPolygon(polygons[p].outer));
      std::vector<PolygonSet> holes;
      for (std::size_t h = 0; h < polygons[p].holes.size(); ++h) {
        PolygonSet hole(ToPolygon(polygons[p].holes[h]));
        PolygonSet outside = hole;
        outside.difference(outer);
        if (!outside.is_empty()) {
          return absl::InvalidArgumentError(
              absl::StrCat("polygon ", p, " hole ", h, " is not inside its outer ring"));
        }
        for (std::size_t k = 0; k < holes.size(); ++k) {
          PolygonSet both = hole;
          both.intersection(holes[k]);
          if (!both.is_empty()) {
            return absl::InvalidArgumentError(
                absl::StrCat("polygon ", p, " holes ", k, " and ", h, " overlap"));
          }
        }
        holes.push_back(std::move(hole));
      }
      PolygonSet piece = outer;
      for (const PolygonSet& hole : holes) piece.difference(hole);
      for (std::size_t q = 0; q < pieces.size(); ++q) {
        PolygonSet both = piece;
        both.intersection(pieces[q]);
        if (!both.is_empty()) {
          return absl::InvalidArgumentError(absl::StrCat(
              "polygons ", q, " and ", p, " overlap (polygons may touch at points only)"));
        }
      }
      pieces.push_back(std::move(piece));
    }
    return absl::OkStatus();
  } catch (const std::exception& e) {
    return absl::InvalidArgumentError(
        absl::StrCat("footprint: polygon booleans failed: ", e.what()));
  }
}

absl::StatusOr<Rcc8> RelateTouchingFootprints(const std::vector<Polygon2>& a,
                                              const std::vector<Polygon2>& b) {
  try {
    const PolygonSet sa = ToSet(a), sb = ToSet(b);
    PolygonSet both = sa;
    both.intersection(sb);
    PolygonSet a_only = sa;
    a_only.difference(sb);
    PolygonSet b_only = sb;
    b_only.difference(sa);
    if (both.is_empty()) return Rcc8::kEC;
    const bool a_in_b = a_only.is_empty(), b_in_a = b_only.is_empty();
    if (a_in_b && b_in_a) return Rcc8::kEQ;
    if (a_in_b) return Rcc8::kTPP;
    if (b_in_a) return Rcc8::kTPPi;
    return Rcc8::kPO;
  } catch (const std::exception& e) {
    return absl::InternalError(absl::StrCat("relate: polygon booleans failed: ", e.what()));
  }
}

}  // namespace qstrr::geometry::internal
