// The documented limits of the API on strings (docs/api.md, "Limits"), and the one way an error
// message quotes a string a client sent: a bounded prefix, so that a message never grows with
// the input (gRPC refuses a status message past its metadata limit of about 16 KB, and the
// client would see RESOURCE_EXHAUSTED instead of the error).
#ifndef QSTRR_ONTOLOGY_LIMITS_H_
#define QSTRR_ONTOLOGY_LIMITS_H_

#include <cstddef>
#include <string>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace qstrr::ontology {

// Entity, assertion, session, map and upload ids (ValidateId), and the names of concepts,
// relation types and event types (IsValidName).
inline constexpr std::size_t kMaxIdLength = 128;
// Any other short string: frame ids, attribute keys and enum-like values, file names.
inline constexpr std::size_t kMaxNameLength = 256;
// Labels, materials, the source of an assertion.
inline constexpr std::size_t kMaxLabelLength = 1024;
// The doc text of a concept, relation type or event type; a page token.
inline constexpr std::size_t kMaxDocLength = 4096;
// The text of an ontology extension (ExtendOntology).
inline constexpr std::size_t kMaxOntologyTextLength = 1 << 20;

// How many bytes of a string an error message quotes.
inline constexpr std::size_t kQuotedPrefixLength = 64;

// `s` for an error message: in single quotes, C-escaped (UTF-8 kept), and when longer than
// kQuotedPrefixLength bytes only its first ones (cut at a character boundary) followed by
// "...' (N bytes)". The result is at most about 4 * kQuotedPrefixLength + 32 bytes.
std::string Quote(absl::string_view s);

// OK when `value` has at most `max` bytes; else INVALID_ARGUMENT
// "FIELD: N bytes, at most MAX ('prefix...' (N bytes))".
absl::Status CheckLength(absl::string_view field, absl::string_view value, std::size_t max);

}  // namespace qstrr::ontology

#endif  // QSTRR_ONTOLOGY_LIMITS_H_
