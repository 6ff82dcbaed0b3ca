// The ontology O = <C, R, A, CH, RH, E_st>: concepts in a hierarchy, relation types in a
// hierarchy with their axioms, and event types. Built whole from a file's definitions, then
// extended one definition at a time; every change is checked, and a rejected change leaves the
// ontology as it was.
//
// Thread safety: const methods may be called concurrently; mutation needs exclusive access.
#ifndef QSTRR_ONTOLOGY_ONTOLOGY_H_
#define QSTRR_ONTOLOGY_ONTOLOGY_H_

#include <string>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "ontology/hierarchy.h"
#include "ontology/types.h"

namespace qstrr::ontology {

// The definitions of an ontology as written: what a file holds and what Export gives back.
struct Definitions {
  std::vector<Concept> concepts;
  std::vector<RelationType> relation_types;
  std::vector<EventType> event_types;
};

class Ontology {
 public:
  Ontology() = default;

  // Checks and resolves a complete set of definitions, in any order (forward references are
  // fine). INVALID_ARGUMENT, naming the offending definition's location, for: an invalid or
  // duplicate name, an unknown parent, a cycle, a root without a qualitative type or family, a
  // conflict inherited from two parents, contradictory axioms, an unknown or conflicting inverse,
  // an event sequence that is not of RCC-8 base relations, an unknown concept in an event type.
  static absl::StatusOr<Ontology> Build(Definitions definitions);

  // Extensions. The same checks as Build; on error the ontology is unchanged.
  absl::Status AddConcept(Concept concept_def);
  absl::Status AddRelationType(RelationType relation_type);
  absl::Status AddEventType(EventType event_type);

  // The definitions as declared (for export), in definition order.
  const Definitions& definitions() const { return declared_; }

  // Resolved definitions: the qualitative type and family inherited where not declared, the
  // inverse filled in on both sides. nullptr for an unknown name.
  const Concept* FindConcept(absl::string_view name) const;
  const RelationType* FindRelationType(absl::string_view name) const;
  const EventType* FindEventType(absl::string_view name) const;

  // Resolved definitions in definition order.
  const std::vector<Concept>& concepts() const { return concepts_; }
  const std::vector<RelationType>& relation_types() const { return relation_types_; }
  const std::vector<EventType>& event_types() const { return declared_.event_types; }

  // Concept hierarchy: reflexive; false for unknown names.
  bool IsA(absl::string_view concept_name, absl::string_view ancestor) const;
  // The concept and everything below it (without it when !include_self); empty if unknown.
  std::vector<std::string> Subconcepts(absl::string_view name, bool include_self) const;

  // Relation hierarchy: TPP specialises PP and P. Reflexive; false for unknown names.
  bool Specializes(absl::string_view relation, absl::string_view ancestor) const;
  std::vector<std::string> Subrelations(absl::string_view name, bool include_self) const;

  const Hierarchy& concept_hierarchy() const { return concept_hierarchy_; }
  const Hierarchy& relation_hierarchy() const { return relation_hierarchy_; }

  // The number of extensions applied on top of the built definitions.
  int64_t version() const { return version_; }
  void set_version(int64_t version) { version_ = version; }

 private:
  // Rebuilds the resolved state from declared_; leaves *this untouched on error.
  absl::Status Resolve();

  Definitions declared_;
  std::vector<Concept> concepts_;
  std::vector<RelationType> relation_types_;
  absl::flat_hash_map<std::string, size_t> concept_index_;
  absl::flat_hash_map<std::string, size_t> relation_index_;
  absl::flat_hash_map<std::string, size_t> event_index_;
  Hierarchy concept_hierarchy_;
  Hierarchy relation_hierarchy_;
  int64_t version_ = 0;
};

}  // namespace qstrr::ontology

#endif  // QSTRR_ONTOLOGY_ONTOLOGY_H_
