// The maximal tractable subclass Ĥ8 of RCC-8 (Renz and Nebel, "On the complexity of qualitative
// spatial reasoning: a maximal tractable fragment of the Region Connection Calculus", Artificial
// Intelligence 108, 1999): 148 relation sets, closed under converse, intersection and
// composition, that contain every base relation and the universal one. Algebraic closure decides
// the consistency of a network whose labels are all in Ĥ8, so Solve searches by splitting labels
// into members of Ĥ8 rather than into base relations.
#ifndef QSTRR_REASONER_ALGEBRA_RCC8_HORN_H_
#define QSTRR_REASONER_ALGEBRA_RCC8_HORN_H_

#include <span>

#include "reasoner/algebra/rcc8_algebra.h"

namespace qstrr::reasoner {

// Whether `s` is in Ĥ8. The empty set counts as a member, as in Renz and Nebel's count of 148.
bool InH8(Rcc8Set s);

// A minimal cover of `s` by members of Ĥ8 that are subsets of it: as few sets as possible whose
// union is `s` (one, `s` itself, when `s` is in Ĥ8; never more than three), the largest first.
// Empty for the empty set. The span points into a table built once; it lives for the program.
std::span<const Rcc8Set> H8Cover(Rcc8Set s);

}  // namespace qstrr::reasoner

#endif  // QSTRR_REASONER_ALGEBRA_RCC8_HORN_H_
