#include "geometry/wkt.h"

#include <charconv>
#include <cmath>
#include <cstddef>
#include <string>
#include <system_error>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"

namespace qstrr::geometry {
namespace {

// A recursive-descent reader over the text; every method leaves `pos_` after what it read and
// fails with the offset where the unexpected input starts.
class WktReader {
 public:
  explicit WktReader(absl::string_view text) : text_(text) {}

  absl::StatusOr<std::vector<Polygon2>> ReadAll() {
    SkipSpace();
    const std::size_t keyword_at = pos_;
    const absl::string_view keyword = ReadWord();
    std::vector<Polygon2> polygons;
    if (absl::EqualsIgnoreCase(keyword, "POLYGON")) {
      if (absl::Status s = RefuseEmptyOrDimension(); !s.ok()) return s;
      Polygon2 polygon;
      if (absl::Status s = ReadPolygon(&polygon); !s.ok()) return s;
      polygons.push_back(std::move(polygon));
    } else if (absl::EqualsIgnoreCase(keyword, "MULTIPOLYGON")) {
      if (absl::Status s = RefuseEmptyOrDimension(); !s.ok()) return s;
      if (absl::Status s = Expect('(', "'(' opening the list of polygons"); !s.ok()) return s;
      do {
        Polygon2 polygon;
        if (absl::Status s = ReadPolygon(&polygon); !s.ok()) return s;
        polygons.push_back(std::move(polygon));
      } while (Accept(','));
      if (absl::Status s = Expect(')', "',' or ')' after a polygon"); !s.ok()) return s;
    } else {
      pos_ = keyword_at;
      if (keyword.empty()) return Error("POLYGON or MULTIPOLYGON");
      return Error("POLYGON or MULTIPOLYGON", absl::StrCat("'", keyword, "'"));
    }
    SkipSpace();
    if (pos_ != text_.size()) return Error("the end of the text after the geometry");
    return polygons;
  }

 private:
  void SkipSpace() {
    while (pos_ < text_.size() && absl::ascii_isspace(static_cast<unsigned char>(text_[pos_]))) {
      ++pos_;
    }
  }

  // A run of letters (possibly empty), after any whitespace.
  absl::string_view ReadWord() {
    SkipSpace();
    const std::size_t begin = pos_;
    while (pos_ < text_.size() && absl::ascii_isalpha(static_cast<unsigned char>(text_[pos_]))) {
      ++pos_;
    }
    return text_.substr(begin, pos_ - begin);
  }

  // After the geometry keyword: EMPTY and the Z, M and ZM markers are not footprints.
  absl::Status RefuseEmptyOrDimension() {
    SkipSpace();
    const std::size_t at = pos_;
    const absl::string_view word = ReadWord();
    pos_ = at;
    if (word.empty()) return absl::OkStatus();
    if (absl::EqualsIgnoreCase(word, "EMPTY")) {
      return Error("'(' (EMPTY geometries are not accepted)");
    }
    if (absl::EqualsIgnoreCase(word, "Z") || absl::EqualsIgnoreCase(word, "M") ||
        absl::EqualsIgnoreCase(word, "ZM")) {
      return Error("'(' (only two coordinates per point are accepted)");
    }
    return Error("'('");
  }

  // "(ring, ring, ...)": the outer ring, then the holes.
  absl::Status ReadPolygon(Polygon2* polygon) {
    SkipSpace();
    if (absl::EqualsIgnoreCase(PeekWord(), "EMPTY")) {
      return Error("'(' opening a polygon (EMPTY polygons are not accepted)");
    }
    if (absl::Status s = Expect('(', "'(' opening a polygon"); !s.ok()) return s;
    if (absl::Status s = ReadRing(&polygon->outer); !s.ok()) return s;
    while (Accept(',')) {
      Ring2 hole;
      if (absl::Status s = ReadRing(&hole); !s.ok()) return s;
      polygon->holes.push_back(std::move(hole));
    }
    return Expect(')', "',' or ')' after a ring");
  }

  // "(x y, x y, ...)", without its closing point.
  absl::Status ReadRing(Ring2* ring) {
    SkipSpace();
    if (absl::EqualsIgnoreCase(PeekWord(), "EMPTY")) {
      return Error("'(' opening a ring (EMPTY rings are not accepted)");
    }
    if (absl::Status s = Expect('(', "'(' opening a ring"); !s.ok()) return s;
    do {
      double x, y;
      if (absl::Status s = ReadNumber(&x, "a number (the point's x)"); !s.ok()) return s;
      if (absl::Status s = ReadNumber(&y, "a number (the point's y)"); !s.ok()) return s;
      ring->emplace_back(x, y);
    } while (Accept(','));
    if (absl::Status s = Expect(')', "',' or ')' after a point"); !s.ok()) return s;
    if (ring->size() > 1 && ring->front() == ring->back()) ring->pop_back();
    return absl::OkStatus();
  }

  // [+-] (digits [. digits] | . digits) [(e|E) [+-] digits], finite.
  absl::Status ReadNumber(double* value, absl::string_view what) {
    SkipSpace();
    const std::size_t begin = pos_;
    auto digits = [&] {
      const std::size_t from = pos_;
      while (pos_ < text_.size() && absl::ascii_isdigit(static_cast<unsigned char>(text_[pos_]))) {
        ++pos_;
      }
      return pos_ - from;
    };
    const bool plus = Peek() == '+';
    if (plus || Peek() == '-') ++pos_;
    std::size_t mantissa = digits();
    if (Peek() == '.') {
      ++pos_;
      mantissa += digits();
    }
    if (mantissa == 0) {
      pos_ = begin;
      return Error(what);
    }
    if (Peek() == 'e' || Peek() == 'E') {
      const std::size_t e = pos_;
      ++pos_;
      if (Peek() == '+' || Peek() == '-') ++pos_;
      if (digits() == 0) {
        pos_ = e + 1;
        return Error("the digits of an exponent");
      }
    }
    // std::from_chars takes no leading '+'.
    const char* first = text_.data() + begin + (plus ? 1 : 0);
    const char* last = text_.data() + pos_;
    const std::from_chars_result r = std::from_chars(first, last, *value);
    if (r.ec != std::errc() || r.ptr != last || !std::isfinite(*value)) {
      const std::size_t end = pos_;
      pos_ = begin;
      return Error(absl::StrCat(what, " within the range of double, not ",
                                text_.substr(begin, end - begin)));
    }
    return absl::OkStatus();
  }

  absl::string_view PeekWord() {
    const std::size_t at = pos_;
    const absl::string_view word = ReadWord();
    pos_ = at;
    return word;
  }

  char Peek() const { return pos_ < text_.size() ? text_[pos_] : '\0'; }

  // Consumes `c` (after whitespace) if it is next.
  bool Accept(char c) {
    SkipSpace();
    if (Peek() != c) return false;
    ++pos_;
    return true;
  }

  absl::Status Expect(char c, absl::string_view what) {
    if (Accept(c)) return absl::OkStatus();
    return Error(what);
  }

  // "WKT offset <pos_>: expected <what>, found <found>", where `found` defaults to the next
  // character or the end of the text.
  absl::Status Error(absl::string_view what, std::string found = "") const {
    if (found.empty()) found = NextCharacter();
    return absl::InvalidArgumentError(
        absl::StrCat("WKT offset ", pos_, ": expected ", what, ", found ", found));
  }

  std::string NextCharacter() const {
    if (pos_ >= text_.size()) return "the end of the text";
    const unsigned char c = static_cast<unsigned char>(text_[pos_]);
    if (absl::ascii_isprint(c)) return absl::StrCat("'", text_.substr(pos_, 1), "'");
    return absl::StrCat("byte ", static_cast<int>(c));
  }

  absl::string_view text_;
  std::size_t pos_ = 0;
};

}  // namespace

absl::StatusOr<std::vector<Polygon2>> ParseWktPolygons(absl::string_view wkt) {
  return WktReader(wkt).ReadAll();
}

}  // namespace qstrr::geometry
