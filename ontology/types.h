// The parts of the ontology O = <C, R, A, CH, RH, E_st> as plain values: concepts, relation
// types with their axioms, and spatio-temporal event types. ontology.h keeps them together and
// answers hierarchy queries; ontology_format.h reads and writes them as text.
#ifndef QSTRR_ONTOLOGY_TYPES_H_
#define QSTRR_ONTOLOGY_TYPES_H_

#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace qstrr::ontology {

enum class QualitativeType {
  kRealPhysicalObject,
  kFunctionalSpace,
  kOperationalSpace,
  kRangeSpace,
  kEmptySpace,
};

// "real_physical_object", "functional_space", ... as in the ontology file.
absl::string_view QualitativeTypeName(QualitativeType type);
absl::StatusOr<QualitativeType> ParseQualitativeType(absl::string_view name);

enum class RelationFamily { kTopological, kSemantic, kQuantitative };

absl::string_view RelationFamilyName(RelationFamily family);
absl::StatusOr<RelationFamily> ParseRelationFamily(absl::string_view name);

// Where a definition came from, for error messages: "ontology/default.qont:12" or "api".
struct SourceLocation {
  std::string file;
  int line = 0;

  std::string ToString() const;
};

struct Concept {
  std::string name;
  std::vector<std::string> parents;
  // Unset: inherited from the parents (the ontology resolves it; a root must set it).
  std::optional<QualitativeType> qualitative_type;
  // Whether its entities block lines of sight (walls, slabs, pillars, closed doors, shelves:
  // what a camera does not see through). Unset: inherited from the parents, false for a root.
  std::optional<bool> opaque;
  std::string doc;
  SourceLocation location;
};

struct RelationType {
  std::string name;
  std::vector<std::string> parents;
  // Unset: inherited from the parents (a root must set it).
  std::optional<RelationFamily> family;
  bool transitive = false;
  bool symmetric = false;
  bool reflexive = false;
  bool irreflexive = false;
  bool asymmetric = false;
  // The converse; the ontology fills in the other side.
  std::string inverse_of;
  std::string doc;
  SourceLocation location;
};

// A sequence of RCC-8 base relations between a subject and an object (onEnter: DC, EC, PO),
// optionally restricted to concepts and their subconcepts.
struct EventType {
  std::string name;
  std::vector<std::string> sequence;
  std::string subject_concept;
  std::string object_concept;
  std::string doc;
  SourceLocation location;
};

// True for names of the form [A-Za-z][A-Za-z0-9_]* (concepts, relations, event types).
bool IsValidName(absl::string_view name);

// The eight RCC-8 base relations, in the order DC EC PO EQ TPP TPPi NTPP NTPPi.
const std::vector<std::string>& Rcc8BaseRelationNames();
bool IsRcc8BaseRelation(absl::string_view name);

}  // namespace qstrr::ontology

#endif  // QSTRR_ONTOLOGY_TYPES_H_
