// The axioms of the relations that are not RCC-8 (semantic-net and quantitative relations: above,
// under, parallel, available_inside, ...): what follows from asserted relations by the relation
// hierarchy (a subrelation implies its ancestors), inverse-of (above(a, b) gives under(b, a)),
// symmetry (parallel(a, b) gives parallel(b, a)) and transitivity (above(a, b), above(b, c) give
// above(a, c)); and the assertions that together break an irreflexive or asymmetric axiom.
// RCC-8's own axioms are its algebra's (rcc8_algebra.h, constraint_network.h).
#ifndef QSTRR_REASONER_AXIOMS_H_
#define QSTRR_REASONER_AXIOMS_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "ontology/instance.h"
#include "ontology/ontology.h"

namespace qstrr::reasoner {

// R(subject, object) and why it holds: the assertions it follows from, in the order of the
// chain from subject to object, and the rule of the last step ("asserted", "subrelation of
// P", "inverse of under", "symmetric", "transitive").
struct Fact {
  std::string subject;
  std::string relation;
  std::string object;
  std::vector<std::string> assertion_ids;
  std::string rule;
};

// Assertions that cannot all hold: with `relation` irreflexive, they give relation(x, x); with
// it asymmetric, both relation(x, y) and relation(y, x).
struct AxiomViolation {
  std::string relation;
  std::string axiom;  // "irreflexive" or "asymmetric"
  std::vector<std::string> assertion_ids;
  std::string message;
};

// The relations that follow from a fixed set of assertions. Not thread-safe; a value.
class AxiomClosure {
 public:
  // `assertions` are those that hold (valid at the time of the question, not retracted);
  // topological ones and ones of relation types `ontology` does not know are ignored.
  // `ontology` is borrowed for the lifetime of the object.
  AxiomClosure(const ontology::Ontology* ontology,
               std::vector<ontology::RelationAssertion> assertions);

  // Every fact relation(x, y) that follows, for `relation` itself (its specialisations'
  // assertions count as it), restricted to subject x == `subject` and object y == `object` where
  // those are not empty; one fact per pair, with the shortest chain. Reflexive axioms add no
  // facts (x R x holds for every x and is not listed). INVALID_ARGUMENT for an unknown relation
  // type or a topological one.
  absl::StatusOr<std::vector<Fact>> Holds(absl::string_view relation, absl::string_view subject,
                                          absl::string_view object) const;

  // Every fact of every non-topological relation type that involves `entity`, as subject or
  // object.
  std::vector<Fact> About(absl::string_view entity) const;

  // The assertions that break irreflexive or asymmetric axioms, one violation per relation type
  // and entity (or pair).
  std::vector<AxiomViolation> Violations() const;

 private:
  struct Edge {
    std::string from, to;
    std::size_t assertion;  // index into assertions_
    std::string rule;
  };
  std::vector<Edge> Edges(const ontology::RelationType& type) const;
  std::vector<Fact> Derive(const ontology::RelationType& type) const;

  const ontology::Ontology* ontology_;
  std::vector<ontology::RelationAssertion> assertions_;
};

}  // namespace qstrr::reasoner

#endif  // QSTRR_REASONER_AXIOMS_H_
