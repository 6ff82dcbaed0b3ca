#include "reasoner/transitions.h"

#include <algorithm>
#include <cmath>

#include "geometry/relate.h"
#include "reasoner/algebra/rcc8_algebra.h"

namespace qstrr::reasoner {
namespace {

using geometry::Rcc8;

double SmallestExtent(const geometry::Aabb& box) { return (box.max - box.min).minCoeff(); }

// Relate at one instant, with the bounding boxes first.
class Prober {
 public:
  Prober(const geometry::Solid& a, const geometry::Trajectory& ta, const geometry::Solid& b,
         const geometry::Trajectory& tb, const TrackOptions& options)
      : a_(a), ta_(ta), b_(b), tb_(tb), options_(options) {}

  absl::StatusOr<Rcc8> At(Instant t) {
    ++probes_;
    const geometry::Pose pa = ta_.At(t), pb = tb_.At(t);
    const geometry::Aabb ba = geometry::Transformed(a_.bounds(), pa);
    const geometry::Aabb bb = geometry::Transformed(b_.bounds(), pb);
    if (!ba.Inflated(options_.tolerance).Intersects(bb)) return Rcc8::kDC;
    return geometry::Relate(a_, pa, b_, pb, {.tolerance = options_.tolerance});
  }
  int probes() const { return probes_; }

 private:
  const geometry::Solid& a_;
  const geometry::Trajectory& ta_;
  const geometry::Solid& b_;
  const geometry::Trajectory& tb_;
  const TrackOptions& options_;
  int probes_ = 0;
};

}  // namespace

void RecordChange(Rcc8 from, Rcc8 to, Instant t, std::vector<Transition>* out) {
  const std::vector<Rcc8> path = TransitionPath(from, to);
  for (std::size_t i = 1; i < path.size(); ++i) out->push_back({t, path[i - 1], path[i]});
}

absl::StatusOr<RelationTrack> TrackRelation(const geometry::Solid& a,
                                            const geometry::Trajectory& ta,
                                            const geometry::Solid& b,
                                            const geometry::Trajectory& tb, Instant t0, Instant t1,
                                            const TrackOptions& options) {
  Prober probe(a, ta, b, tb, options);
  RelationTrack track;
  auto first = probe.At(t0);
  if (!first.ok()) return first.status();
  track.initial = *first;
  // The pieces of the motion: between consecutive knots both move smoothly.
  std::vector<Instant> knots = {t0};
  for (const auto* t : {&ta, &tb}) {
    for (Instant k : t->KnotsBetween(t0, t1)) knots.push_back(k);
  }
  knots.push_back(t1);
  std::sort(knots.begin(), knots.end());
  knots.erase(std::unique(knots.begin(), knots.end()), knots.end());
  const double step = 0.5 * std::min(SmallestExtent(a.bounds()), SmallestExtent(b.bounds()));
  const double ra = geometry::Radius(a.bounds()), rb = geometry::Radius(b.bounds());
  Instant lo = t0;
  Rcc8 r_lo = track.initial;
  for (std::size_t k = 1; k < knots.size(); ++k) {
    const Instant u0 = knots[k - 1], u1 = knots[k];
    const double moved_a = ta.MaxDisplacement(u0, u1, ra);
    const double moved_b = tb.MaxDisplacement(u0, u1, rb);
    const double moved = moved_a + moved_b;
    // Every point stays within `moved_x` of where it was at u0: boxes that far apart stay DC.
    if (r_lo == Rcc8::kDC) {
      const geometry::Aabb ba = geometry::Transformed(a.bounds(), ta.At(u0));
      const geometry::Aabb bb = geometry::Transformed(b.bounds(), tb.At(u0));
      if (!ba.Inflated(moved + options.tolerance).Intersects(bb)) {
        lo = u1;
        continue;
      }
    }
    const std::int64_t pieces =
        std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(moved / step)));
    for (std::int64_t p = 1; p <= pieces; ++p) {
      const Instant next = p == pieces ? u1 : u0 + (u1 - u0) / pieces * p;
      if (next <= lo) continue;
      auto r_next = probe.At(next);
      if (!r_next.ok()) return r_next.status();
      // Every change between lo and next, earliest first.
      Instant hi = next;
      Rcc8 r_hi = *r_next;
      while (r_hi != r_lo) {
        while (hi - lo > options.time_tolerance) {
          const Instant mid = lo + (hi - lo) / 2;
          auto r_mid = probe.At(mid);
          if (!r_mid.ok()) return r_mid.status();
          if (*r_mid == r_lo) {
            lo = mid;
          } else {
            hi = mid;
            r_hi = *r_mid;
          }
        }
        RecordChange(r_lo, r_hi, hi, &track.transitions);
        lo = hi;
        r_lo = r_hi;
        hi = next;
        r_hi = *r_next;
      }
      lo = next;
    }
  }
  track.probes = probe.probes();
  return track;
}

}  // namespace qstrr::reasoner
