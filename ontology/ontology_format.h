// The ontology file format (docs/ontology-format.md): one definition a line,
//
//   concept Chair is_a=Furniture,OPI doc="A seat for one person."
//   relation TPP is_a=PP family=topological axioms=irreflexive,asymmetric inverse=TPPi
//   event onEnter sequence=DC,EC,PO subject=PhysicalObject object=Space
//
// `#` starts a comment. The same lines are how extensions made over the API are stored.
#ifndef QSTRR_ONTOLOGY_ONTOLOGY_FORMAT_H_
#define QSTRR_ONTOLOGY_ONTOLOGY_FORMAT_H_

#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "ontology/ontology.h"
#include "ontology/types.h"

namespace qstrr::ontology {

// Parses the text of an ontology file. Syntax errors are INVALID_ARGUMENT naming `file` and the
// line. Each definition's location is recorded, so that Ontology::Build names it too.
absl::StatusOr<Definitions> ParseOntologyText(absl::string_view text, absl::string_view file);

// Reads and parses a file; NOT_FOUND when it cannot be read.
absl::StatusOr<Definitions> ReadOntologyFile(const std::string& path);

// Reads, parses and builds.
absl::StatusOr<Ontology> LoadOntologyFile(const std::string& path);

// One definition as a line of the format (no newline).
std::string FormatConcept(const Concept& c);
std::string FormatRelationType(const RelationType& r);
std::string FormatEventType(const EventType& e);

// All definitions, grouped by kind, one a line; ParseOntologyText reads it back.
std::string FormatOntology(const Definitions& definitions);

}  // namespace qstrr::ontology

#endif  // QSTRR_ONTOLOGY_ONTOLOGY_FORMAT_H_
