#include "ontology/ontology.h"

#include <optional>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/string_view.h"
#include "ontology/limits.h"

namespace qstrr::ontology {
namespace {

absl::Status Error(const SourceLocation& where, absl::string_view what) {
  return absl::InvalidArgumentError(absl::StrCat(where.ToString(), ": ", what));
}

// Builds a hierarchy over definitions that have `name` and `parents`, checking names,
// duplicates, parents and cycles. `kind` is "concept" or "relation type" for the messages.
template <typename Def>
absl::Status BuildHierarchy(const std::vector<Def>& defs, absl::string_view kind,
                            Hierarchy& hierarchy, absl::flat_hash_map<std::string, size_t>& index) {
  for (size_t i = 0; i < defs.size(); ++i) {
    const Def& def = defs[i];
    if (!IsValidName(def.name)) {
      return Error(def.location, absl::StrCat("invalid ", kind, " name ", Quote(def.name),
                                              " (letters, digits and _, starting with a letter)"));
    }
    if (!hierarchy.AddNode(def.name)) {
      return Error(def.location,
                   absl::StrCat("duplicate ", kind, " ", Quote(def.name), ", first defined at ",
                                defs[index[def.name]].location.ToString()));
    }
    index[def.name] = i;
  }
  for (const Def& def : defs) {
    for (size_t p = 0; p < def.parents.size(); ++p) {
      const std::string& parent = def.parents[p];
      if (!hierarchy.Contains(parent)) {
        return Error(def.location, absl::StrCat(kind, " ", Quote(def.name), " has unknown parent ",
                                                Quote(parent)));
      }
      for (size_t q = 0; q < p; ++q) {
        if (def.parents[q] == parent) {
          return Error(def.location, absl::StrCat(kind, " ", Quote(def.name), " lists parent ",
                                                  Quote(parent), " twice"));
        }
      }
      hierarchy.AddEdge(def.name, parent);
    }
  }
  if (auto cycle = hierarchy.FindCycle()) {
    const Def& first = defs[index[(*cycle)[0]]];
    return Error(first.location, absl::StrCat("cycle in the ", kind,
                                              " hierarchy: ", absl::StrJoin(*cycle, " -> ")));
  }
  return absl::OkStatus();
}

// Resolves an attribute inherited down a hierarchy (the qualitative type of a concept, the family
// of a relation): the declared value, else the one value all parents agree on.
template <typename Def, typename Value>
absl::Status Inherit(std::vector<Def>& defs, const Hierarchy& hierarchy,
                     const absl::flat_hash_map<std::string, size_t>& index,
                     std::optional<Value> Def::*field, absl::string_view kind,
                     absl::string_view attribute, absl::string_view key,
                     absl::string_view (*name_of)(Value)) {
  for (const std::string& name : hierarchy.TopologicalOrder()) {
    Def& def = defs[index.at(name)];
    if (def.*field) continue;
    std::optional<Value> inherited;
    std::string from;
    for (const std::string& parent : def.parents) {
      const auto& value = defs[index.at(parent)].*field;
      if (!inherited) {
        inherited = value;
        from = parent;
      } else if (*inherited != *value) {
        return Error(def.location, absl::StrCat(kind, " ", Quote(name), " inherits ", attribute,
                                                " ", name_of(*inherited), " from ", Quote(from),
                                                " and ", name_of(*value), " from ", Quote(parent),
                                                "; set ", key, "= explicitly"));
      }
    }
    if (!inherited) {
      return Error(def.location,
                   absl::StrCat(kind, " ", Quote(name), " has no parent, so it needs ", key, "="));
    }
    def.*field = inherited;
  }
  return absl::OkStatus();
}

absl::Status CheckAxioms(const RelationType& r) {
  auto contradiction = [&](absl::string_view a, absl::string_view b) {
    return Error(r.location,
                 absl::StrCat("relation type ", Quote(r.name), " cannot be both ", a, " and ", b));
  };
  if (r.reflexive && r.irreflexive) return contradiction("reflexive", "irreflexive");
  if (r.symmetric && r.asymmetric) return contradiction("symmetric", "asymmetric");
  if (r.reflexive && r.asymmetric) return contradiction("reflexive", "asymmetric");
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<Ontology> Ontology::Build(Definitions definitions) {
  Ontology ontology;
  ontology.declared_ = std::move(definitions);
  if (absl::Status s = ontology.Resolve(); !s.ok()) return s;
  return ontology;
}

absl::Status Ontology::Resolve() {
  std::vector<Concept> concepts = declared_.concepts;
  std::vector<RelationType> relations = declared_.relation_types;
  absl::flat_hash_map<std::string, size_t> concept_index, relation_index, event_index;
  Hierarchy concept_hierarchy, relation_hierarchy;

  if (auto s = BuildHierarchy(concepts, "concept", concept_hierarchy, concept_index); !s.ok()) {
    return s;
  }
  if (auto s = Inherit(concepts, concept_hierarchy, concept_index, &Concept::qualitative_type,
                       "concept", "qualitative type", "type", &QualitativeTypeName);
      !s.ok()) {
    return s;
  }
  // Opaque: a root is not, unless it says so.
  for (Concept& c : concepts) {
    if (c.parents.empty() && !c.opaque) c.opaque = false;
  }
  if (auto s = Inherit(concepts, concept_hierarchy, concept_index, &Concept::opaque, "concept",
                       "opaque", "opaque",
                       +[](bool b) { return absl::string_view(b ? "true" : "false"); });
      !s.ok()) {
    return s;
  }
  if (auto s = BuildHierarchy(relations, "relation type", relation_hierarchy, relation_index);
      !s.ok()) {
    return s;
  }
  if (auto s = Inherit(relations, relation_hierarchy, relation_index, &RelationType::family,
                       "relation type", "family", "family", &RelationFamilyName);
      !s.ok()) {
    return s;
  }

  // Axioms and inverses. The declared side names its converse; fill in the other side.
  for (const RelationType& r : relations) {
    if (auto s = CheckAxioms(r); !s.ok()) return s;
  }
  for (size_t i = 0; i < relations.size(); ++i) {
    RelationType& r = relations[i];
    if (r.inverse_of.empty()) continue;
    auto it = relation_index.find(r.inverse_of);
    if (it == relation_index.end()) {
      return Error(r.location, absl::StrCat("relation type ", Quote(r.name), " is the inverse of ",
                                            Quote(r.inverse_of), ", which is not defined"));
    }
    RelationType& other = relations[it->second];
    if (r.symmetric && r.inverse_of != r.name) {
      return Error(r.location, absl::StrCat("relation type ", Quote(r.name),
                                            " is symmetric, so it is its own inverse, not ",
                                            Quote(r.inverse_of)));
    }
    // Checked here as well as above: when the symmetric side comes first in the list, nothing
    // else would catch its being given another converse.
    if (other.symmetric && other.name != r.name) {
      return Error(r.location,
                   absl::StrCat("relation type ", Quote(r.name), " is declared the inverse of ",
                                Quote(other.name), ", but ", Quote(other.name),
                                " is symmetric, so it is its own inverse"));
    }
    if (other.family != r.family) {
      return Error(r.location, absl::StrCat("relation type ", Quote(r.name), " and its inverse ",
                                            Quote(other.name), " are of different families"));
    }
    if (!other.inverse_of.empty() && other.inverse_of != r.name) {
      return Error(r.location,
                   absl::StrCat("relation type ", Quote(r.name), " is declared the inverse of ",
                                Quote(other.name), ", but ", Quote(other.name),
                                " is the inverse of ", Quote(other.inverse_of)));
    }
    other.inverse_of = r.name;
  }

  // Event types: RCC-8 base relations of the ontology, each step a change, known concepts.
  for (size_t i = 0; i < declared_.event_types.size(); ++i) {
    const EventType& e = declared_.event_types[i];
    if (!IsValidName(e.name)) {
      return Error(e.location, absl::StrCat("invalid event type name ", Quote(e.name)));
    }
    if (auto [it, inserted] = event_index.emplace(e.name, i); !inserted) {
      return Error(e.location,
                   absl::StrCat("duplicate event type ", Quote(e.name), ", first defined at ",
                                declared_.event_types[it->second].location.ToString()));
    }
    if (e.sequence.size() < 2) {
      return Error(e.location, absl::StrCat("event type ", Quote(e.name),
                                            " needs a sequence of at least two relations"));
    }
    for (size_t k = 0; k < e.sequence.size(); ++k) {
      const std::string& rel = e.sequence[k];
      if (!IsRcc8BaseRelation(rel) || !relation_index.contains(rel)) {
        return Error(e.location,
                     absl::StrCat("event type ", Quote(e.name), ": ", Quote(rel),
                                  " is not an RCC-8 base relation of this ontology (one of: ",
                                  absl::StrJoin(Rcc8BaseRelationNames(), " "), ")"));
      }
      if (k > 0 && e.sequence[k - 1] == rel) {
        return Error(e.location, absl::StrCat("event type ", Quote(e.name), " repeats ", Quote(rel),
                                              " in a row: each step must be a change"));
      }
    }
    for (const std::string* c : {&e.subject_concept, &e.object_concept}) {
      if (!c->empty() && !concept_index.contains(*c)) {
        return Error(e.location, absl::StrCat("event type ", Quote(e.name),
                                              " names unknown concept ", Quote(*c)));
      }
    }
  }

  concepts_ = std::move(concepts);
  relation_types_ = std::move(relations);
  concept_index_ = std::move(concept_index);
  relation_index_ = std::move(relation_index);
  event_index_ = std::move(event_index);
  concept_hierarchy_ = std::move(concept_hierarchy);
  relation_hierarchy_ = std::move(relation_hierarchy);
  return absl::OkStatus();
}

absl::Status Ontology::AddConcept(Concept concept_def) {
  declared_.concepts.push_back(std::move(concept_def));
  absl::Status s = Resolve();
  if (!s.ok()) declared_.concepts.pop_back();
  return s;
}

absl::Status Ontology::AddRelationType(RelationType relation_type) {
  declared_.relation_types.push_back(std::move(relation_type));
  absl::Status s = Resolve();
  if (!s.ok()) declared_.relation_types.pop_back();
  return s;
}

absl::Status Ontology::AddEventType(EventType event_type) {
  declared_.event_types.push_back(std::move(event_type));
  absl::Status s = Resolve();
  if (!s.ok()) declared_.event_types.pop_back();
  return s;
}

const Concept* Ontology::FindConcept(absl::string_view name) const {
  auto it = concept_index_.find(name);
  return it == concept_index_.end() ? nullptr : &concepts_[it->second];
}

const RelationType* Ontology::FindRelationType(absl::string_view name) const {
  auto it = relation_index_.find(name);
  return it == relation_index_.end() ? nullptr : &relation_types_[it->second];
}

const EventType* Ontology::FindEventType(absl::string_view name) const {
  auto it = event_index_.find(name);
  return it == event_index_.end() ? nullptr : &declared_.event_types[it->second];
}

bool Ontology::IsA(absl::string_view concept_name, absl::string_view ancestor) const {
  return concept_hierarchy_.IsA(concept_name, ancestor);
}

std::vector<std::string> Ontology::Subconcepts(absl::string_view name, bool include_self) const {
  return concept_hierarchy_.Descendants(name, include_self);
}

bool Ontology::Specializes(absl::string_view relation, absl::string_view ancestor) const {
  return relation_hierarchy_.IsA(relation, ancestor);
}

std::vector<std::string> Ontology::Subrelations(absl::string_view name, bool include_self) const {
  return relation_hierarchy_.Descendants(name, include_self);
}

}  // namespace qstrr::ontology
