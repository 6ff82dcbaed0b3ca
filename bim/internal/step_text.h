// Text of STEP files as IFC++ hands it over (std::wstring of UTF-32 code points on Linux) to
// UTF-8, decoding the ISO 10303-21 escapes that IFC++ leaves in place.
#ifndef QSTRR_BIM_INTERNAL_STEP_TEXT_H_
#define QSTRR_BIM_INTERNAL_STEP_TEXT_H_

#include <string>

namespace qstrr::bim::internal {

// Encodes the code points of `text` as UTF-8; an invalid code point (a lone surrogate, above
// U+10FFFF) becomes U+FFFD.
std::string WideToUtf8(const std::wstring& text);

// Decodes the escapes of ISO 10303-21 section 6.4.3 still in `text` (a STEP string's content,
// without its quotes): \S\c (c + 0x80 in ISO 8859-1), \X\hh (one ISO 8859-1 byte),
// \X2\hhhh...\X0\ (UTF-16), \X4\hhhhhhhh...\X0\ (UTF-32), \\ (a backslash) and the page
// switch \P?\ (dropped; ISO 8859-1 assumed). Anything malformed stays as it is.
std::wstring DecodeStepEscapes(const std::wstring& text);

}  // namespace qstrr::bim::internal

#endif  // QSTRR_BIM_INTERNAL_STEP_TEXT_H_
