// The instance base at one valid time as the spatial reasoner needs it (spatial_reasoner.h):
// entities with their solids placed by their poses, the assertions that hold, the relations
// measured between placed solids, and the constraint network over a chosen set of entities with
// the conflict explanation. Internal to reasoner/.
//
// Thread safety: not thread-safe; one scene per call.
#ifndef QSTRR_REASONER_SCENE_H_
#define QSTRR_REASONER_SCENE_H_

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/container/flat_hash_set.h"
#include "absl/status/statusor.h"
#include "geometry/mesh.h"
#include "geometry/pose.h"
#include "geometry/solid.h"
#include "reasoner/algebra/constraint_network.h"
#include "reasoner/knowledge_base.h"
#include "reasoner/spatial_reasoner.h"

namespace qstrr::reasoner {

// An entity at t. Measured when it has a shape and a pose at t; an entity without any pose
// sample is static: its shape is placed as given, in whatever frame the other entity is in.
struct PlacedEntity {
  std::string id;
  std::string concept_name;
  bool exists = false;  // a version at t (planned entities named only by assertions may not)
  std::optional<geometry::Solid> solid;
  bool placed = false;  // a pose at t, or static
  geometry::Pose pose;
  std::string frame;  // empty when static
  geometry::Aabb world_bounds;
  // Its building (KnowledgeBase::ScopeOf): entities of two buildings are never measured against
  // each other, as their coordinates are their buildings' own.
  std::string scope;

  bool measured() const { return solid.has_value() && placed; }
};

// The base relations a topological relation type allows: those that specialise it, or for a
// type none does (a user's sealed_inside under NTPP) what its parents allow together.
Rcc8Set RequiredSet(const ontology::Ontology& ontology, const std::string& relation);

// A topological assertion with the base relations it allows.
struct Requirement {
  const ontology::RelationAssertion* assertion;
  Rcc8Set allowed;
};

class Scene {
 public:
  // Reads the ontology and the assertions that hold at context.valid_time.
  static absl::StatusOr<std::unique_ptr<Scene>> Load(KnowledgeBase* kb,
                                                     const ReasoningContext& context);

  const ontology::Ontology& ontology() const { return ontology_; }
  // Assertions valid at t and not retracted, in record order.
  const std::vector<ontology::RelationAssertion>& assertions() const { return assertions_; }
  const std::vector<Requirement>& requirements() const { return requirements_; }

  // The entity at t, loaded on first use. NOT_FOUND from `require_exists` for an entity with no
  // version at t.
  absl::StatusOr<const PlacedEntity*> Entity(const std::string& id, bool require_exists = false);
  // Every entity that exists at t, of `concept_name` and its subconcepts (any when empty).
  absl::StatusOr<std::vector<const PlacedEntity*>> Entities(const std::string& concept_name);
  // The ids the requirements name, in first-mention order.
  std::vector<std::string> RequirementEntities() const;
  // `seeds` and every entity connected to one of them through requirements, seeds first.
  std::vector<std::string> Component(const std::vector<std::string>& seeds) const;

  // The measured relation of a to b; nullopt unless both are measured in one frame.
  absl::StatusOr<std::optional<Rcc8>> Measured(const PlacedEntity& a, const PlacedEntity& b);

  // A network over `ids` (deduplicated; RESOURCE_EXHAUSTED past kMaxVariables) with every
  // measured relation between them and every requirement whose entities are both among them.
  // On success the network is closed and consistent; FAILED_PRECONDITION naming the first
  // conflict (as CheckConsistency reports it) otherwise.
  struct Network {
    ConstraintNetwork net;
    std::vector<const PlacedEntity*> vars;
    std::vector<TopologicalRelation> measured;
    absl::flat_hash_set<std::pair<int, int>> measured_pairs;  // (i < j)
    // Per pair (i < j): the requirements on it, as indices into requirements().
    absl::flat_hash_map<std::pair<int, int>, std::vector<int>> required;
  };
  absl::StatusOr<Network> BuildNetwork(const std::vector<std::string>& ids);

  // Adds the requirements one at a time to the measured network over `ids`; each that leaves no
  // consistent scenario becomes a conflict and is left out.
  absl::StatusOr<ConsistencyReport> Check(const std::vector<std::string>& ids);

  // The TopologicalRelation of vars i and j of a closed `network`, with its basis.
  TopologicalRelation Describe(const Network& network, int i, int j) const;

 private:
  Scene(KnowledgeBase* kb, ReasoningContext context) : kb_(kb), context_(std::move(context)) {}

  absl::StatusOr<Network> MeasuredNetwork(const std::vector<std::string>& ids);
  // The entity `id` at t from its version (nullptr: none at t).
  absl::StatusOr<std::unique_ptr<PlacedEntity>> Place(const std::string& id,
                                                      const ontology::EntityVersion* version);
  Conflict Explain(const Network& measured, const std::vector<int>& accepted, int breaking) const;

  KnowledgeBase* const kb_;
  const ReasoningContext context_;
  ontology::Ontology ontology_;
  std::vector<ontology::RelationAssertion> assertions_;
  std::vector<Requirement> requirements_;
  absl::flat_hash_map<std::string, std::unique_ptr<PlacedEntity>> entities_;
};

}  // namespace qstrr::reasoner

#endif  // QSTRR_REASONER_SCENE_H_
