// The binary encoding of an entity's shape and physical attributes in the store: a format byte,
// then little-endian fields. Private to storage/; changing it needs a schema migration.
#ifndef QSTRR_STORAGE_CODEC_H_
#define QSTRR_STORAGE_CODEC_H_

#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "ontology/instance.h"

namespace qstrr::storage {

std::string EncodeShape(const ontology::Shape& shape);
// DATA_LOSS for bytes that are not an encoded shape.
absl::StatusOr<ontology::Shape> DecodeShape(absl::string_view bytes);

std::string EncodeAttributes(const ontology::PhysicalAttributes& attributes);
// A pose: position and orientation, seven doubles.
std::string EncodePose(const ontology::Pose& pose);
absl::StatusOr<ontology::Pose> DecodePose(absl::string_view bytes);
absl::StatusOr<ontology::PhysicalAttributes> DecodeAttributes(absl::string_view bytes);

}  // namespace qstrr::storage

#endif  // QSTRR_STORAGE_CODEC_H_
