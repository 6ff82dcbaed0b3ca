// The broad phase: which of many entities may touch which, from their axis-aligned bounding
// boxes. The monitor keeps one box per entity (its posed shape's, or its swept one's between two
// samples) and asks, after each pose update, for the entities whose boxes meet the moved one; only
// those pairs go to the narrow phase (Relate), every other pair is DC without a test.
//
// Boxes are closed (they contain their faces), in metres, in the one common frame of the index.
// Behind the header: a Boost.Geometry R-tree over (box, handle) and a hash map handle -> box.
#ifndef QSTRR_GEOMETRY_SPATIAL_INDEX_H_
#define QSTRR_GEOMETRY_SPATIAL_INDEX_H_

#include <cstddef>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "geometry/mesh.h"

namespace qstrr::geometry {

// A set of entities, each a handle (the caller's key, e.g. an entity key) with one box.
//
// Boxes must be valid: finite coordinates, min <= max on every axis (a point or a flat box is
// fine). Results come in no particular order; each handle at most once per call.
//
// Thread safety: not synchronized. Const methods may run concurrently with each other; a
// non-const method needs exclusive access, so callers that share an index lock around it.
class SpatialIndex {
 public:
  using Handle = std::uint64_t;

  SpatialIndex();
  ~SpatialIndex();
  // A moved-from index may only be destroyed or assigned to.
  SpatialIndex(SpatialIndex&& other) noexcept;
  SpatialIndex& operator=(SpatialIndex&& other) noexcept;
  SpatialIndex(const SpatialIndex&) = delete;
  SpatialIndex& operator=(const SpatialIndex&) = delete;

  // An index over `entries`, bulk-loaded with the packing (STR) algorithm: faster to build than
  // one Insert per entry and with a better tree for queries. INVALID_ARGUMENT when a box is not
  // valid, ALREADY_EXISTS when a handle occurs twice; nothing is built then.
  static absl::StatusOr<SpatialIndex> Build(std::vector<std::pair<Handle, Aabb>> entries);

  // Adds `handle` with `box`. ALREADY_EXISTS when the handle is present, INVALID_ARGUMENT when the
  // box is not valid; the index is unchanged then.
  absl::Status Insert(Handle handle, const Aabb& box);

  // Replaces the box of `handle`. NOT_FOUND when the handle is absent, INVALID_ARGUMENT when the
  // box is not valid; the index is unchanged then.
  absl::Status Update(Handle handle, const Aabb& box);

  // Removes `handle`. NOT_FOUND when it is absent.
  absl::Status Remove(Handle handle);

  bool Contains(Handle handle) const;
  std::size_t size() const;

  // Appends to `*out` the handles whose boxes intersect `query` (closed: touching counts). An
  // empty or non-finite query matches nothing. \pre `out` is not null.
  void Query(const Aabb& query, std::vector<Handle>* out) const;

  // Appends to `*out` the other handles whose boxes intersect the box of `handle` inflated by
  // `margin` metres on every side (touching counts); never `handle` itself. NOT_FOUND when the
  // handle is absent, INVALID_ARGUMENT when `margin` is negative or not finite; `*out` is
  // unchanged then. \pre `out` is not null.
  absl::Status Candidates(Handle handle, double margin, std::vector<Handle>* out) const;

 private:
  struct Impl;
  explicit SpatialIndex(std::unique_ptr<Impl> impl);

  std::unique_ptr<Impl> impl_;
};

}  // namespace qstrr::geometry

#endif  // QSTRR_GEOMETRY_SPATIAL_INDEX_H_
