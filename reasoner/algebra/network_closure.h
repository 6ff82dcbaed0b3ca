// Internal to reasoner/: the algebraic closure behind AlgebraicClosure, Consistent and Solve,
// with what a search needs on top of it (closing after one pair changed, an undo trail, state kept
// between calls) and the choice of kernel, which the tests use to compare the two.
#ifndef QSTRR_REASONER_ALGEBRA_NETWORK_CLOSURE_H_
#define QSTRR_REASONER_ALGEBRA_NETWORK_CLOSURE_H_

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "reasoner/algebra/constraint_network.h"

namespace qstrr::reasoner::internal {

// How the rows of a revised pair are scanned: one pair at a time, or 32 at a time with AVX2
// (pshufb looks up the composition of 32 labels at once). Both give the same networks, clashes
// and queue orders.
enum class Kernel { kScalar, kAvx2 };

// Whether this CPU runs the AVX2 kernel.
bool Avx2Supported();

// A change that closure or a search made, for undoing it: i-to-k was `old` (k-to-i its converse).
struct TrailEntry {
  int i, k;
  std::uint8_t old;
};

// Sets i-to-j of `network` to `s`, recording the old label on `trail`.
void SetTrailed(ConstraintNetwork* network, int i, int j, Rcc8Set s,
                std::vector<TrailEntry>* trail);
// Undoes the changes on `trail` after its first `mark` entries, latest first.
void Undo(ConstraintNetwork* network, std::vector<TrailEntry>* trail, std::size_t mark);

// The revision queue of closure, kept between calls so that a search closing thousands of times
// does not allocate each time: pairs by label size (at the time they were queued, fewest
// relations first), first in first out within a size, and a bit per pair against duplicates. One
// workspace serves networks of any size, one at a time; not synchronized.
class ClosureWorkspace {
 public:
  // kAvx2 runs the scalar kernel where the CPU lacks AVX2 or the network's rows are too short.
  explicit ClosureWorkspace(Kernel kernel = Kernel::kAvx2);

  // Closure of the whole network, every pair that is not universal queued to start with.
  // nullopt when closed; the clash otherwise (the network is then partly refined).
  std::optional<Clash> CloseAll(ConstraintNetwork* network);

  // Closure after i-to-j of a closed network changed (only what follows from it is revised).
  // Every label it changes goes first on `trail` when that is not null. As CloseAll otherwise.
  std::optional<Clash> CloseFrom(ConstraintNetwork* network, int i, int j,
                                 std::vector<TrailEntry>* trail);

 private:
  struct Pair {
    int i, j;
  };
  struct Pass;  // one row's revision, in the .cc

  void Prepare(int n);
  void Push(int i, int j, int size);
  void ClearQueue();
  std::optional<Clash> Run(ConstraintNetwork* network, std::vector<TrailEntry>* trail);

  bool avx2_;
  int n_ = 0;
  std::vector<std::uint64_t> queued_;         // bit i * n + j for i < j
  std::array<std::vector<Pair>, 8> buckets_;  // bucket s - 1 holds labels of s relations
  std::array<std::size_t, 8> heads_{};
  unsigned nonempty_ = 0;  // bit s - 1 set when bucket s - 1 has pairs left
};

}  // namespace qstrr::reasoner::internal

#endif  // QSTRR_REASONER_ALGEBRA_NETWORK_CLOSURE_H_
