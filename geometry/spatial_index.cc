#include "geometry/spatial_index.h"

#include <cassert>
#include <cmath>

#include "absl/container/flat_hash_map.h"
#include "absl/strings/str_format.h"
#include "boost/geometry/algorithms/covered_by.hpp"
#include "boost/geometry/core/cs.hpp"
#include "boost/geometry/geometries/box.hpp"
#include "boost/geometry/geometries/point.hpp"
#include "boost/geometry/index/rtree.hpp"
#include "boost/geometry/strategies/strategies.hpp"
#include "boost/iterator/function_output_iterator.hpp"

namespace qstrr::geometry {
namespace {

namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;

using BgPoint = bg::model::point<double, 3, bg::cs::cartesian>;
using BgBox = bg::model::box<BgPoint>;
using Value = std::pair<BgBox, SpatialIndex::Handle>;

// Handles are unique in the tree, so a value is found by its handle alone: exact and cheaper than
// the default, which compares boxes too (with Boost.Geometry's epsilon).
struct SameHandle {
  bool operator()(const Value& a, const Value& b) const { return a.second == b.second; }
};

// Quadratic split, at most 16 entries per node. In bench/broad_phase_bench.cc (one update and one
// query per pose sample among 10,000 entities) it does Update + Candidates in half the time of
// rstar<16>, whose reinsertions cost more than its better tree saves, and builds by Insert 4x
// faster; queries alone take the same time on either. (rstar also sets off a spurious GCC 12
// -Warray-bounds inside Boost 1.74.)
using Tree = bgi::rtree<Value, bgi::quadratic<16>, bgi::indexable<Value>, SameHandle>;

BgBox ToBg(const Aabb& b) {
  return BgBox(BgPoint(b.min.x(), b.min.y(), b.min.z()), BgPoint(b.max.x(), b.max.y(), b.max.z()));
}

bool Valid(const Aabb& b) { return b.min.allFinite() && b.max.allFinite() && !b.Empty(); }

absl::Status InvalidBox(SpatialIndex::Handle handle, const Aabb& b) {
  return absl::InvalidArgumentError(absl::StrFormat(
      "box of handle %d is not valid (finite, min <= max): min (%g, %g, %g), max (%g, %g, %g)",
      handle, b.min.x(), b.min.y(), b.min.z(), b.max.x(), b.max.y(), b.max.z()));
}

absl::Status Absent(SpatialIndex::Handle handle) {
  return absl::NotFoundError(absl::StrFormat("handle %d is not in the spatial index", handle));
}

}  // namespace

struct SpatialIndex::Impl {
  Tree tree;
  absl::flat_hash_map<Handle, Aabb> boxes;
};

SpatialIndex::SpatialIndex() : impl_(std::make_unique<Impl>()) {}
SpatialIndex::SpatialIndex(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
SpatialIndex::~SpatialIndex() = default;
SpatialIndex::SpatialIndex(SpatialIndex&& other) noexcept = default;
SpatialIndex& SpatialIndex::operator=(SpatialIndex&& other) noexcept = default;

absl::StatusOr<SpatialIndex> SpatialIndex::Build(std::vector<std::pair<Handle, Aabb>> entries) {
  absl::flat_hash_map<Handle, Aabb> boxes;
  boxes.reserve(entries.size());
  std::vector<Value> values;
  values.reserve(entries.size());
  for (const auto& [handle, box] : entries) {
    if (!Valid(box)) return InvalidBox(handle, box);
    if (!boxes.emplace(handle, box).second) {
      return absl::AlreadyExistsError(
          absl::StrFormat("handle %d occurs more than once in the entries", handle));
    }
    values.emplace_back(ToBg(box), handle);
  }
  // The range constructor packs (sort-tile-recursive); inserting one by one would not.
  auto impl = std::make_unique<Impl>(Impl{Tree(values), std::move(boxes)});
  return SpatialIndex(std::move(impl));
}

absl::Status SpatialIndex::Insert(Handle handle, const Aabb& box) {
  if (!Valid(box)) return InvalidBox(handle, box);
  if (!impl_->boxes.emplace(handle, box).second) {
    return absl::AlreadyExistsError(
        absl::StrFormat("handle %d is already in the spatial index", handle));
  }
  impl_->tree.insert(Value(ToBg(box), handle));
  return absl::OkStatus();
}

absl::Status SpatialIndex::Update(Handle handle, const Aabb& box) {
  auto it = impl_->boxes.find(handle);
  if (it == impl_->boxes.end()) return Absent(handle);
  if (!Valid(box)) return InvalidBox(handle, box);
  if (it->second.min == box.min && it->second.max == box.max) return absl::OkStatus();
  [[maybe_unused]] std::size_t removed = impl_->tree.remove(Value(ToBg(it->second), handle));
  assert(removed == 1);
  impl_->tree.insert(Value(ToBg(box), handle));
  it->second = box;
  return absl::OkStatus();
}

absl::Status SpatialIndex::Remove(Handle handle) {
  auto it = impl_->boxes.find(handle);
  if (it == impl_->boxes.end()) return Absent(handle);
  [[maybe_unused]] std::size_t removed = impl_->tree.remove(Value(ToBg(it->second), handle));
  assert(removed == 1);
  impl_->boxes.erase(it);
  return absl::OkStatus();
}

bool SpatialIndex::Contains(Handle handle) const { return impl_->boxes.contains(handle); }

std::size_t SpatialIndex::size() const { return impl_->boxes.size(); }

void SpatialIndex::Query(const Aabb& query, std::vector<Handle>* out) const {
  if (!Valid(query)) return;
  // Boost's box-box intersects is !disjoint, and disjoint compares with a strict <: closed boxes.
  impl_->tree.query(
      bgi::intersects(ToBg(query)),
      boost::make_function_output_iterator([out](const Value& v) { out->push_back(v.second); }));
}

absl::Status SpatialIndex::Candidates(Handle handle, double margin,
                                      std::vector<Handle>* out) const {
  if (!(margin >= 0) || !std::isfinite(margin)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("margin %g m is not a finite number >= 0", margin));
  }
  auto it = impl_->boxes.find(handle);
  if (it == impl_->boxes.end()) return Absent(handle);
  impl_->tree.query(bgi::intersects(ToBg(it->second.Inflated(margin))),
                    boost::make_function_output_iterator([out, handle](const Value& v) {
                      if (v.second != handle) out->push_back(v.second);
                    }));
  return absl::OkStatus();
}

}  // namespace qstrr::geometry
