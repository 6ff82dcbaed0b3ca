// RCC-8 from geometry: the relation between two solids in given poses (../DESIGN.md, "RCC-8 from
// geometry: the contract"; docs/rcc8.md for the definitions and the tolerance).
//
// With tolerance 0 the answer is exact for the coordinates as given (after the poses are applied
// in double precision; identity poses change nothing): every decision is an exact predicate
// (CGAL's filtered kernels), so touching faces, edges and vertices come out EC, TPP or TPPi.
// With tolerance eps > 0, contact and containment are judged within eps (docs/rcc8.md).
//
// The paths, cheapest first: bounding boxes; two axis-aligned boxes (product of three interval
// relations); two convex solids (separating axes in floating point with certified error bounds);
// the general case (triangle pairs from a box-intersection broad phase, exact triangle tests, an
// inside test when the surfaces do not meet, and one exact corefinement when they only touch).
#ifndef QSTRR_GEOMETRY_RELATE_H_
#define QSTRR_GEOMETRY_RELATE_H_

#include "absl/status/statusor.h"
#include "geometry/pose.h"
#include "geometry/rcc8.h"
#include "geometry/solid.h"

namespace qstrr::geometry {

// Which path decided a relation (for tests and benchmarks).
enum class RelatePath {
  kBoundingBoxes,   // boxes apart
  kAlignedBoxes,    // two axis-aligned boxes
  kPrisms,          // two prisms: 2D relation of the footprints times 1D of the heights
  kConvex,          // separating axes with error bounds
  kCrossing,        // two triangles cross properly: PO
  kInsideTest,      // the surfaces do not meet: inside tests of one vertex per component
  kCorefinement,    // the surfaces touch: exact corefinement and classification of its patches
  kTolerance,       // eps > 0: distances and tolerant classification
};

struct RelateOptions {
  // Metres; 0 for the exact relation. Must be finite and >= 0.
  double tolerance = 0;
  // Skips the fast paths (for the benchmark's baseline and for tests that compare paths).
  bool general_only = false;
};

// The RCC-8 relation of `a` placed at `pose_a` to `b` placed at `pose_b`. `path`, when given,
// receives the path that decided. Errors: INVALID_ARGUMENT for a negative or non-finite
// tolerance or a non-unit rotation; INTERNAL if CGAL fails on a pose-transformed mesh (which can
// happen only when the transform made a valid mesh self-intersect).
absl::StatusOr<Rcc8> Relate(const Solid& a, const Pose& pose_a, const Solid& b, const Pose& pose_b,
                            const RelateOptions& options = {}, RelatePath* path = nullptr);

// Both in their own frames (identity poses).
absl::StatusOr<Rcc8> Relate(const Solid& a, const Solid& b, const RelateOptions& options = {},
                            RelatePath* path = nullptr);

absl::string_view RelatePathName(RelatePath path);

}  // namespace qstrr::geometry

#endif  // QSTRR_GEOMETRY_RELATE_H_
