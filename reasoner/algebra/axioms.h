// The axioms of the relations that are not RCC-8 (semantic-net and quantitative relations: above,
// under, parallel, available_inside, ...): what follows from asserted relations by the relation
// hierarchy (a subrelation implies its ancestors), inverse-of (above(a, b) gives under(b, a)),
// symmetry (parallel(a, b) gives parallel(b, a)) and transitivity (above(a, b), above(b, c) give
// above(a, c)); and the assertions that together break an irreflexive or asymmetric axiom.
// RCC-8's own axioms are its algebra's (rcc8_algebra.h, constraint_network.h).
#ifndef QSTRR_REASONER_ALGEBRA_AXIOMS_H_
#define QSTRR_REASONER_ALGEBRA_AXIOMS_H_

#include <string>
#include <vector>

#include "absl/container/flat_hash_map.h"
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

  // Every fact relation(x, y) that follows, restricted to subject x == `subject` and object
  // y == `object` where those are not empty: from assertions of the relation or a
  // specialisation, reversed through a symmetric type or a converse between them, chained when
  // the relation (or a specialisation of it) is transitive. One fact per pair, with the shortest
  // chain; never x R x (reflexive relations hold of everything; an irreflexive one broken is a
  // violation). The cost is one search from the given end (keep one of them set for large
  // instance bases). INVALID_ARGUMENT for an unknown relation type or a topological one.
  absl::StatusOr<std::vector<Fact>> Holds(absl::string_view relation, absl::string_view subject,
                                          absl::string_view object) const;

  // Every fact of every non-topological relation type that involves `entity`, as subject or
  // object.
  std::vector<Fact> About(absl::string_view entity) const;

  // The assertions that break irreflexive or asymmetric axioms (directly, or through a chain of
  // a transitive relation); each set of assertions is reported once, irreflexive first.
  std::vector<AxiomViolation> Violations() const;

 private:
  struct Edge {
    int from, to;           // nodes of the graph
    std::size_t assertion;  // index into assertions_
    std::string rule;
  };
  // The edges of one relation type over the entities its assertions name.
  struct Graph {
    std::vector<Edge> edges;
    absl::flat_hash_map<std::string, int> ids;
    std::vector<std::string> names;
    std::vector<std::vector<int>> out, in;  // edge indices per node
  };
  Graph Build(const ontology::RelationType& type) const;
  std::vector<const ontology::RelationType*> Chaining(const ontology::RelationType& type) const;
  static std::vector<std::vector<int>> Reach(const Graph& g, const std::string& start, bool forward,
                                             bool transitive);
  Fact ToFact(const Graph& g, const std::string& relation, const std::vector<int>& path) const;
  std::vector<Fact> From(const ontology::RelationType& type, const std::string& start,
                         bool forward) const;

  const ontology::Ontology* ontology_;
  std::vector<ontology::RelationAssertion> assertions_;
};

}  // namespace qstrr::reasoner

#endif  // QSTRR_REASONER_ALGEBRA_AXIOMS_H_
