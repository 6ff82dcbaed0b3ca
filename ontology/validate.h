// Checks of instance data that need no geometry: identifiers, finite numbers, index ranges, unit
// quaternions, physical attributes. Each returns INVALID_ARGUMENT saying what is wrong and where
// ("vertex 12: y is NaN"); the caller prefixes the field it came from. Closedness and the other
// mesh checks belong to geometry/.
#ifndef QSTRR_ONTOLOGY_VALIDATE_H_
#define QSTRR_ONTOLOGY_VALIDATE_H_

#include <string>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "ontology/instance.h"

namespace qstrr::ontology {

// Entity and assertion ids: [A-Za-z0-9_.:-]{1,128}.
absl::Status ValidateId(absl::string_view id);

// A new id: the prefix (lowercased), '-', 12 random hex digits.
std::string GenerateId(absl::string_view prefix);

// `s` with "field: " before its message (the code kept): where in a request it went wrong.
absl::Status WithField(absl::string_view field, const absl::Status& s);

// Frame ids: 1 to 256 printable ASCII characters without spaces.
absl::Status ValidateFrameId(absl::string_view frame_id);

// Finite position; orientation of norm 1 within 1e-6, normalised in place.
absl::Status ValidatePose(Pose& pose);

absl::Status ValidateShape(const Shape& shape);

absl::Status ValidateAttributes(const PhysicalAttributes& attributes);

}  // namespace qstrr::ontology

#endif  // QSTRR_ONTOLOGY_VALIDATE_H_
