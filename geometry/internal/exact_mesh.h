// Meshes with exact constructions (CGAL's Epeck Surface_mesh) and back: what the translation
// units that chain booleans share (mesh_union.cc, visibility.cc). Includes CGAL: only for those.
#ifndef QSTRR_GEOMETRY_INTERNAL_EXACT_MESH_H_
#define QSTRR_GEOMETRY_INTERNAL_EXACT_MESH_H_

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "geometry/internal/cgal_mesh.h"
#include "geometry/mesh.h"

namespace qstrr::geometry::internal {

using EK = CGAL::Exact_predicates_exact_constructions_kernel;
using EPoint = EK::Point_3;
using EMesh = CGAL::Surface_mesh<EPoint>;

// The triangles of `m` as a polygon soup's.
inline std::vector<std::array<std::size_t, 3>> SoupTriangles(const TriangleMesh& m) {
  std::vector<std::array<std::size_t, 3>> out;
  out.reserve(m.triangles.size());
  for (const auto& t : m.triangles) out.push_back({t[0], t[1], t[2]});
  return out;
}

// `m`'s points with `triangles` (SoupTriangles, perhaps turned) as an exact mesh.
inline EMesh ToExactMesh(const TriangleMesh& m,
                         const std::vector<std::array<std::size_t, 3>>& triangles) {
  std::vector<EPoint> points;
  points.reserve(m.vertices.size());
  for (const auto& v : m.vertices) points.emplace_back(v.x(), v.y(), v.z());
  EMesh out;
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, triangles, out);
  return out;
}

// The double nearest `x`, near enough: the midpoint of its interval, which for the points of a
// boolean's result is a few ulps wide; from the exact value (which costs rational arithmetic)
// only when the interval is wider than that.
inline double Rounded(const EK::FT& x) {
  const std::pair<double, double> i = CGAL::to_interval(x);
  if (i.first == i.second) return i.first;  // an input coordinate, or exactly a double
  if (i.second - i.first <= 1e-13 * std::max(1.0, std::abs(i.first))) return CGAL::to_double(x);
  return CGAL::to_double(CGAL::exact(x));
}

// `m` rounded to doubles, vertices in its order (less those removed).
inline TriangleMesh ToDoubles(const EMesh& m) {
  return FromSurfaceMesh(m, [](const EK::FT& x) { return Rounded(x); });
}

}  // namespace qstrr::geometry::internal

#endif  // QSTRR_GEOMETRY_INTERNAL_EXACT_MESH_H_
