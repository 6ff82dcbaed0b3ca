// Qualitative constraint networks over RCC-8: for each pair of entities (measured or only
// planned) the set of relations still possible. Algebraic closure (path consistency) refines
// every pair and finds inconsistencies; Consistent decides whether there is a solution, Solve
// finds a consistent atomic scenario or proves there is none. The network file format of
// `qstrr reason` is read here too.
#ifndef QSTRR_REASONER_ALGEBRA_CONSTRAINT_NETWORK_H_
#define QSTRR_REASONER_ALGEBRA_CONSTRAINT_NETWORK_H_

#include <optional>
#include <string>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "reasoner/algebra/rcc8_algebra.h"

namespace qstrr::reasoner {

namespace internal {
class ClosureWorkspace;
}  // namespace internal

// A complete network over named variables, stored densely (n x n bytes); every pair starts as
// the universal relation, every variable is EQ to itself. Not synchronized.
class ConstraintNetwork {
 public:
  ConstraintNetwork() = default;

  // The index of `name`, added when new.
  int Variable(absl::string_view name);
  std::optional<int> Find(absl::string_view name) const;
  int size() const { return static_cast<int>(names_.size()); }
  const std::string& name(int i) const { return names_[i]; }

  Rcc8Set Get(int i, int j) const { return Rcc8Set(m_[Index(i, j)]); }
  // Intersects i-to-j with `s` (and j-to-i with its converse); returns the result.
  Rcc8Set Constrain(int i, int j, Rcc8Set s);
  // Sets i-to-j to `s` (and j-to-i to its converse).
  void Set(int i, int j, Rcc8Set s);

 private:
  friend class internal::ClosureWorkspace;  // closure scans the rows in place

  std::size_t Index(int i, int j) const { return static_cast<std::size_t>(i) * stride_ + j; }
  void Grow();

  std::vector<std::string> names_;
  absl::flat_hash_map<std::string, int> index_;
  std::vector<std::uint8_t> m_;
  std::size_t stride_ = 0;
};

// Where closure found the network inconsistent: composing i-to-k with k-to-j left nothing of
// i-to-j. The constraints are those at that moment (already refined by closure). A pair whose
// own constraints leave nothing has k == j and ij empty; a variable not EQ to itself has
// i == k == j.
struct Clash {
  int i = 0, k = 0, j = 0;
  Rcc8Set ik, kj, ij;
};

// Algebraic closure: refines every pair by R(i,j) &= R(i,k) o R(k,j) until nothing changes,
// taking the most constraining pairs (fewest relations) first. Returns nullopt when closed (the
// network is then path-consistent), the clash otherwise (the network is then partly refined).
std::optional<Clash> AlgebraicClosure(ConstraintNetwork* network);

// Whether the network has a solution: closure, then a backtracking search that splits labels
// outside the tractable subclass Ĥ8 (reasoner/algebra/rcc8_horn.h) into members of it, closing after
// each choice. Afterwards (either way) the network holds its algebraic closure; when that
// closure itself clashes, the network is left as closure made it and false is returned.
bool Consistent(ConstraintNetwork* network);

// Full consistency, as Consistent, followed by the choice of one base relation for every pair.
// On success the network holds a consistent atomic scenario that refines the input and true is
// returned; false when there is none (the network is then left as closure made it).
bool Solve(ConstraintNetwork* network);

// Reads the network file format (docs/reasoning.md): '#' starts a comment; other non-blank lines
// are "A B REL [REL ...]". INVALID_ARGUMENT naming `source`:line for a bad name, an unknown
// relation or a line with fewer than three tokens. A pair given twice gets the intersection.
absl::StatusOr<ConstraintNetwork> ParseNetwork(absl::string_view text, absl::string_view source);

}  // namespace qstrr::reasoner

#endif  // QSTRR_REASONER_ALGEBRA_CONSTRAINT_NETWORK_H_
