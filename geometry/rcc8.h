// The eight base relations of RCC-8, as geometry computes them. (The algebra over sets of them,
// composition and constraint networks, is the reasoner's.)
#ifndef QSTRR_GEOMETRY_RCC8_H_
#define QSTRR_GEOMETRY_RCC8_H_

#include <array>
#include <optional>

#include "absl/strings/string_view.h"

namespace qstrr::geometry {

// A to B: disconnected, externally connected, partially overlapping, equal, tangential proper
// part, its inverse, non-tangential proper part, its inverse.
enum class Rcc8 { kDC, kEC, kPO, kEQ, kTPP, kTPPi, kNTPP, kNTPPi };

inline constexpr std::array<Rcc8, 8> kAllRcc8 = {Rcc8::kDC,  Rcc8::kEC,   Rcc8::kPO,   Rcc8::kEQ,
                                                 Rcc8::kTPP, Rcc8::kTPPi, Rcc8::kNTPP, Rcc8::kNTPPi};

// "DC", "EC", "PO", "EQ", "TPP", "TPPi", "NTPP", "NTPPi" (the ontology's names).
absl::string_view Rcc8Name(Rcc8 r);

// The relation named `name`, case-insensitively; nullopt for anything else.
std::optional<Rcc8> Rcc8FromName(absl::string_view name);

// The relation of B to A when A to B is `r`.
Rcc8 Converse(Rcc8 r);

}  // namespace qstrr::geometry

#endif  // QSTRR_GEOMETRY_RCC8_H_
