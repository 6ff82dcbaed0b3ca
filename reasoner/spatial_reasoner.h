// The reasoner behind the ReasoningService: the instance base at a valid time t seen as a
// qualitative constraint network. Entities with a shape and a pose at t are *measured*: the
// RCC-8 relation of two of them is computed from geometry. Topological assertions (a design
// tool's requirements, over entities measured or only planned) constrain their pair to the base
// relations of the asserted relation type (P allows EQ, TPP, NTPP). Closure and search over the
// network check the requirements against each other and against what was measured, and infer
// the relations nobody measured or asserted. The other relations follow their axioms
// (axioms.h). docs/reasoning.md describes the rules.
//
// A question about some entities takes the network over them, the context's entity_ids and
// everything the requirements connect them to (their component); a measured entity outside it
// relates to its members through the component's measured entities (R(x, m) o R(m, e)), which
// needs no network. Errors of every call: NOT_FOUND naming the field for an entity (asked, or
// in context.entity_ids) that does not exist at t; FAILED_PRECONDITION naming the first
// conflict when the requirements the question needs are inconsistent; RESOURCE_EXHAUSTED when
// they connect more than kMaxVariables entities.
//
// Thread safety: thread-safe (each call reads the knowledge base and builds its own network).
#ifndef QSTRR_REASONER_SPATIAL_REASONER_H_
#define QSTRR_REASONER_SPATIAL_REASONER_H_

#include <string>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "ontology/instance.h"
#include "ontology/store.h"
#include "reasoner/algebra/axioms.h"
#include "reasoner/knowledge_base.h"
#include "reasoner/algebra/rcc8_algebra.h"

namespace qstrr::reasoner {

struct ReasoningContext {
  ontology::TimeNs valid_time = 0;  // the instant asked about
  ontology::ReadOptions read;       // what the knowledge base believed then
  double tolerance = 0;             // metres, for measured relations (geometry/relate.h)
  // Entities that take part besides those the assertions name (measured ones are otherwise
  // left out of consistency checks: their relations to each other are facts).
  std::vector<std::string> entity_ids;
};

enum class Basis { kMeasured, kAsserted, kInferred };

// What is known of the relation of subject to object.
struct TopologicalRelation {
  TopologicalRelation() = default;
  TopologicalRelation(std::string subject, std::string object, Rcc8Set relations, Basis basis)
      : subject(std::move(subject)),
        object(std::move(object)),
        relations(relations),
        basis(basis) {}

  std::string subject;
  std::string object;
  Rcc8Set relations;  // the base relations still possible
  // The topological relation types that certainly hold (all of `relations` specialise them),
  // most specific first: P, O, C for {TPP, NTPP}.
  std::vector<std::string> holds;
  Basis basis = Basis::kInferred;
  std::vector<std::string> assertion_ids;  // the assertions on this pair
};

// Why the requirements fail: `assertion` cannot hold together with `with` (earlier assertions)
// and `measured` (relations computed from geometry).
struct Conflict {
  // false when the search for a minimal set was cut short (a conflict of many constraints):
  // `with` and `measured` then still rule the assertion out, but may hold more than needed.
  bool minimal = true;
  ontology::RelationAssertion assertion;
  std::vector<ontology::RelationAssertion> with;
  std::vector<TopologicalRelation> measured;
  std::string message;
};

struct ConsistencyReport {
  bool consistent = true;
  std::vector<Conflict> conflicts;  // topological, one per assertion that breaks, in record order
  std::vector<AxiomViolation> violations;  // of the other relations' axioms
  int entities = 0;
  int assertions = 0;
  int measured = 0;
};

class SpatialReasoner {
 public:
  // `kb` is borrowed and must outlive the reasoner.
  explicit SpatialReasoner(KnowledgeBase* kb) : kb_(kb) {}

  // Checks the assertions that hold at context.valid_time: topological ones against each other
  // and against the measured relations between the entities they (and context.entity_ids)
  // name: each is added in record order; one that leaves the network without a consistent
  // scenario is a conflict, reported with a minimal set (QuickXplain, cut short past 64 checks
  // and then marked not minimal) of earlier assertions and measured relations it contradicts,
  // and left out of what follows. The others against their axioms.
  // With `building`, only the requirements of that building's entities (and the planned
  // entities they connect to): NOT_FOUND / INVALID_ARGUMENT for an id that is no Building.
  absl::StatusOr<ConsistencyReport> CheckConsistency(
      const ReasoningContext& context, const std::optional<std::string>& building = std::nullopt);

  // The relation of subject to object at t: measured when both are (a fact, given whatever the
  // requirements say), otherwise the minimal label (every base relation that some consistent
  // scenario of the network gives the pair); and the facts of the other relations between the
  // two, either way round.
  struct Inference {
    TopologicalRelation relation;
    std::vector<Fact> facts;
  };
  absl::StatusOr<Inference> InferRelation(const std::string& subject, const std::string& object,
                                          const ReasoningContext& context);

  // Every relation of `entity` at t that is not the universal one (closure labels): measured
  // ones except DC, asserted and inferred ones (for a measured entity, with every requirement
  // taking part; for a planned one, its component and the measured entities tied to it through
  // the component's measured members); and the facts of the other relations.
  struct Inferred {
    std::vector<TopologicalRelation> topological;
    std::vector<Fact> facts;
  };
  absl::StatusOr<Inferred> ListInferred(const std::string& entity, const ReasoningContext& context);

  // The entities x of `concept_name` (and its subconcepts; any when empty) with
  // relation(x, entity) at t (relation(entity, x) when `entity_is_subject`), the relation
  // expanded by its hierarchy: for a topological relation, x qualifies when every base relation
  // still possible for the pair (closure labels, which contain the minimal ones: what is found
  // certainly holds) is one of the relation's (a chair NTPP of a room is found by P); a
  // topological type no base relation specialises (a user's sealed_inside under NTPP) where it
  // is asserted; for the others, by their axioms. Sorted by the other entity's id.
  // INVALID_ARGUMENT for an unknown relation type or concept.
  struct Related {
    std::vector<TopologicalRelation> topological;
    std::vector<Fact> facts;
  };
  absl::StatusOr<Related> QueryRelated(const std::string& entity, const std::string& relation,
                                       const std::string& concept_name, bool entity_is_subject,
                                       const ReasoningContext& context);

  // The room graph: the spaces (BuildingSpace and its subconcepts) that can be reached from
  // `room` at t through doors and openings, nearest first (then by id), each with the doors and
  // openings of one shortest way there. Two spaces are joined by a Door or an Opening (a passage
  // without a door) when both are bounded_by it (an asserted relation, as `qstrr import ifc`
  // makes from IFC's space boundaries, virtual ones included). NOT_FOUND for an unknown
  // room, INVALID_ARGUMENT for an entity that is not a BuildingSpace.
  struct Reachable {
    std::string room;
    std::vector<std::string> doors;  // and openings, from `room` on
  };
  absl::StatusOr<std::vector<Reachable>> ReachableRooms(const std::string& room,
                                                        const ReasoningContext& context);

  static constexpr int kMaxVariables = 2000;

 private:
  KnowledgeBase* const kb_;
};

// The topological relation types of `ontology` whose base relations include all of `s`, fewest
// base relations first (then by name); empty for the empty set.
std::vector<std::string> HoldingRelations(const ontology::Ontology& ontology, Rcc8Set s);

}  // namespace qstrr::reasoner

#endif  // QSTRR_REASONER_SPATIAL_REASONER_H_
