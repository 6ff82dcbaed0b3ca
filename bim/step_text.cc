#include "bim/internal/step_text.h"

#include <cstdint>
#include <cwctype>

namespace qstrr::bim::internal {
namespace {

int HexDigit(wchar_t c) {
  if (c >= L'0' && c <= L'9') return c - L'0';
  if (c >= L'A' && c <= L'F') return c - L'A' + 10;
  if (c >= L'a' && c <= L'f') return c - L'a' + 10;
  return -1;
}

// The value of the `n` hex digits at text[pos], or -1.
long Hex(const std::wstring& text, size_t pos, size_t n) {
  if (pos + n > text.size()) return -1;
  long v = 0;
  for (size_t i = 0; i < n; ++i) {
    const int d = HexDigit(text[pos + i]);
    if (d < 0) return -1;
    v = v * 16 + d;
  }
  return v;
}

// Decodes \X2\ (width 4, UTF-16) or \X4\ (width 8) starting after the tag at `pos`; returns the
// position after the closing \X0\, or 0 when malformed.
size_t DecodeWide(const std::wstring& text, size_t pos, size_t width, std::wstring& out) {
  std::wstring decoded;
  while (pos < text.size() && text[pos] != L'\\') {
    const long unit = Hex(text, pos, width);
    if (unit < 0) return 0;
    pos += width;
    if (width == 4 && unit >= 0xD800 && unit < 0xDC00) {  // a surrogate pair
      const long low = Hex(text, pos, 4);
      if (low < 0xDC00 || low >= 0xE000) return 0;
      pos += 4;
      decoded.push_back(static_cast<wchar_t>(0x10000 + ((unit - 0xD800) << 10) + (low - 0xDC00)));
    } else {
      decoded.push_back(static_cast<wchar_t>(unit));
    }
  }
  if (text.compare(pos, 4, L"\\X0\\") != 0) return 0;
  out += decoded;
  return pos + 4;
}

}  // namespace

std::string WideToUtf8(const std::wstring& text) {
  std::string out;
  out.reserve(text.size());
  for (wchar_t wc : text) {
    std::uint32_t c = static_cast<std::uint32_t>(wc);
    if (c > 0x10FFFF || (c >= 0xD800 && c < 0xE000)) c = 0xFFFD;
    if (c < 0x80) {
      out.push_back(static_cast<char>(c));
    } else if (c < 0x800) {
      out.push_back(static_cast<char>(0xC0 | (c >> 6)));
      out.push_back(static_cast<char>(0x80 | (c & 0x3F)));
    } else if (c < 0x10000) {
      out.push_back(static_cast<char>(0xE0 | (c >> 12)));
      out.push_back(static_cast<char>(0x80 | ((c >> 6) & 0x3F)));
      out.push_back(static_cast<char>(0x80 | (c & 0x3F)));
    } else {
      out.push_back(static_cast<char>(0xF0 | (c >> 18)));
      out.push_back(static_cast<char>(0x80 | ((c >> 12) & 0x3F)));
      out.push_back(static_cast<char>(0x80 | ((c >> 6) & 0x3F)));
      out.push_back(static_cast<char>(0x80 | (c & 0x3F)));
    }
  }
  return out;
}

std::wstring DecodeStepEscapes(const std::wstring& text) {
  std::wstring out;
  out.reserve(text.size());
  size_t i = 0;
  while (i < text.size()) {
    if (text[i] != L'\\') {
      out.push_back(text[i++]);
      continue;
    }
    if (text.compare(i, 2, L"\\\\") == 0) {
      out.push_back(L'\\');
      i += 2;
    } else if (text.compare(i, 3, L"\\S\\") == 0 && i + 3 < text.size()) {
      out.push_back(static_cast<wchar_t>((text[i + 3] & 0x7F) + 0x80));
      i += 4;
    } else if (text.compare(i, 3, L"\\X\\") == 0 && Hex(text, i + 3, 2) >= 0) {
      out.push_back(static_cast<wchar_t>(Hex(text, i + 3, 2)));
      i += 5;
    } else if (size_t next = 0; text.compare(i, 4, L"\\X2\\") == 0 &&
                                (next = DecodeWide(text, i + 4, 4, out)) != 0) {
      i = next;
    } else if (size_t next = 0; text.compare(i, 4, L"\\X4\\") == 0 &&
                                (next = DecodeWide(text, i + 4, 8, out)) != 0) {
      i = next;
    } else if (text.compare(i, 1, L"\\") == 0 && i + 3 < text.size() && text[i + 1] == L'P' &&
               std::iswupper(text[i + 2]) && text[i + 3] == L'\\') {
      i += 4;
    } else {
      out.push_back(text[i++]);
    }
  }
  return out;
}

}  // namespace qstrr::bim::internal
