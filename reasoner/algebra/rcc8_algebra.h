// The RCC-8 algebra (Randell, Cui and Cohn, 1992): sets of base relations as one byte, with
// union, intersection, converse and the composition table, and the conceptual neighbourhood graph
// with the shortest transition between two relations (what a sampled motion passed through).
// The constraint networks of the reasoner are built on these.
#ifndef QSTRR_REASONER_ALGEBRA_RCC8_ALGEBRA_H_
#define QSTRR_REASONER_ALGEBRA_RCC8_ALGEBRA_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "geometry/rcc8.h"
#include "ontology/ontology.h"

namespace qstrr::reasoner {

using geometry::Rcc8;

// A set of RCC-8 base relations: the disjunction "one of these holds". Empty is inconsistent,
// All() is the universal relation (nothing known). A value type; cheap to copy.
class Rcc8Set {
 public:
  constexpr Rcc8Set() = default;
  constexpr explicit Rcc8Set(std::uint8_t bits) : bits_(bits) {}
  constexpr Rcc8Set(Rcc8 r) : bits_(Bit(r)) {}  // NOLINT: a base relation is a set of one
  constexpr Rcc8Set(std::initializer_list<Rcc8> rs) {
    for (Rcc8 r : rs) bits_ |= Bit(r);
  }

  static constexpr Rcc8Set All() { return Rcc8Set(std::uint8_t{0xff}); }
  static constexpr Rcc8Set None() { return Rcc8Set(); }

  constexpr std::uint8_t bits() const { return bits_; }
  constexpr bool empty() const { return bits_ == 0; }
  constexpr bool universal() const { return bits_ == 0xff; }
  constexpr bool contains(Rcc8 r) const { return (bits_ & Bit(r)) != 0; }
  // Exactly one base relation.
  constexpr bool atomic() const { return bits_ != 0 && (bits_ & (bits_ - 1)) == 0; }
  int size() const { return __builtin_popcount(bits_); }
  // The base relations in the order of geometry::kAllRcc8.
  std::vector<Rcc8> relations() const;

  constexpr Rcc8Set operator|(Rcc8Set o) const { return Rcc8Set(std::uint8_t(bits_ | o.bits_)); }
  constexpr Rcc8Set operator&(Rcc8Set o) const { return Rcc8Set(std::uint8_t(bits_ & o.bits_)); }
  constexpr bool operator==(const Rcc8Set&) const = default;
  // Whether every relation of this set is in `o`.
  constexpr bool SubsetOf(Rcc8Set o) const { return (bits_ & ~o.bits_) == 0; }

  static constexpr std::uint8_t Bit(Rcc8 r) { return std::uint8_t(1u << static_cast<int>(r)); }

 private:
  std::uint8_t bits_ = 0;
};

// The converse: B to A for A to B in `s`.
Rcc8Set Converse(Rcc8Set s);

// The composition: the relations of A to C possible when A to B is in `r` and B to C in `s`
// (the union of the table's entries over the pairs of base relations).
Rcc8Set Compose(Rcc8Set r, Rcc8Set s);

// "{DC, EC}" style text; "{}" for the empty set.
std::string ToString(Rcc8Set s);

// The base relations named by a name of the ontology's relation hierarchy (a base relation or a
// set such as P, PP, O, C, DR): those that specialize it. INVALID_ARGUMENT for a name that is not
// a topological relation of `ontology`.
absl::StatusOr<Rcc8Set> NamedRcc8Set(const ontology::Ontology& ontology, absl::string_view name);

// The conceptual neighbourhood of RCC-8 (../shared/DESIGN.md): the relations reachable from `r`
// by one continuous deformation without passing another.
Rcc8Set Neighbours(Rcc8 r);

// A shortest sequence of relations from `from` to `to` in which each step is a neighbour of the
// previous (both ends included; {from} when equal). Among equally short ones, one that avoids EQ
// (a motion is least likely to pass through equality: DC, EC, PO, TPP, NTPP rather than through
// EQ), then the first in the order of geometry::kAllRcc8.
std::vector<Rcc8> TransitionPath(Rcc8 from, Rcc8 to);

}  // namespace qstrr::reasoner

#endif  // QSTRR_REASONER_ALGEBRA_RCC8_ALGEBRA_H_
