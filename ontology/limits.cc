#include "ontology/limits.h"

#include "absl/strings/escaping.h"
#include "absl/strings/str_cat.h"

namespace qstrr::ontology {

std::string Quote(absl::string_view s) {
  if (s.size() <= kQuotedPrefixLength) return absl::StrCat("'", absl::Utf8SafeCHexEscape(s), "'");
  std::size_t n = kQuotedPrefixLength;
  // Back to the first byte of a UTF-8 sequence (continuation bytes are 10xxxxxx), at most 3.
  for (int i = 0; i < 3 && n > 0 && (static_cast<unsigned char>(s[n]) & 0xC0) == 0x80; ++i) --n;
  return absl::StrCat("'", absl::Utf8SafeCHexEscape(s.substr(0, n)), "...' (", s.size(), " bytes)");
}

absl::Status CheckLength(absl::string_view field, absl::string_view value, std::size_t max) {
  if (value.size() <= max) return absl::OkStatus();
  return absl::InvalidArgumentError(
      absl::StrCat(field, ": ", value.size(), " bytes, at most ", max, " (", Quote(value), ")"));
}

}  // namespace qstrr::ontology
