#include "geometry/rcc8.h"

#include "absl/strings/match.h"

namespace qstrr::geometry {

absl::string_view Rcc8Name(Rcc8 r) {
  switch (r) {
    case Rcc8::kDC:
      return "DC";
    case Rcc8::kEC:
      return "EC";
    case Rcc8::kPO:
      return "PO";
    case Rcc8::kEQ:
      return "EQ";
    case Rcc8::kTPP:
      return "TPP";
    case Rcc8::kTPPi:
      return "TPPi";
    case Rcc8::kNTPP:
      return "NTPP";
    case Rcc8::kNTPPi:
      return "NTPPi";
  }
  return "?";
}

std::optional<Rcc8> Rcc8FromName(absl::string_view name) {
  for (Rcc8 r : kAllRcc8) {
    if (absl::EqualsIgnoreCase(name, Rcc8Name(r))) return r;
  }
  return std::nullopt;
}

Rcc8 Converse(Rcc8 r) {
  switch (r) {
    case Rcc8::kTPP:
      return Rcc8::kTPPi;
    case Rcc8::kTPPi:
      return Rcc8::kTPP;
    case Rcc8::kNTPP:
      return Rcc8::kNTPPi;
    case Rcc8::kNTPPi:
      return Rcc8::kNTPP;
    default:
      return r;
  }
}

}  // namespace qstrr::geometry
