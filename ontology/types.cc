#include "ontology/types.h"

#include <algorithm>
#include <array>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "ontology/limits.h"

namespace qstrr::ontology {
namespace {

constexpr std::array<std::pair<QualitativeType, absl::string_view>, 5> kQualitativeTypes = {{
    {QualitativeType::kRealPhysicalObject, "real_physical_object"},
    {QualitativeType::kFunctionalSpace, "functional_space"},
    {QualitativeType::kOperationalSpace, "operational_space"},
    {QualitativeType::kRangeSpace, "range_space"},
    {QualitativeType::kEmptySpace, "empty_space"},
}};

constexpr std::array<std::pair<RelationFamily, absl::string_view>, 3> kFamilies = {{
    {RelationFamily::kTopological, "topological"},
    {RelationFamily::kSemantic, "semantic"},
    {RelationFamily::kQuantitative, "quantitative"},
}};

template <typename Enum, size_t N>
absl::string_view NameOf(const std::array<std::pair<Enum, absl::string_view>, N>& table, Enum e) {
  for (const auto& [value, name] : table) {
    if (value == e) return name;
  }
  return "unknown";
}

template <typename Enum, size_t N>
absl::StatusOr<Enum> Parse(const std::array<std::pair<Enum, absl::string_view>, N>& table,
                           absl::string_view what, absl::string_view text) {
  std::string known;
  for (const auto& [value, name] : table) {
    if (name == text) return value;
    absl::StrAppend(&known, known.empty() ? "" : ", ", name);
  }
  return absl::InvalidArgumentError(
      absl::StrCat("unknown ", what, " ", Quote(text), " (one of: ", known, ")"));
}

}  // namespace

absl::string_view QualitativeTypeName(QualitativeType type) {
  return NameOf(kQualitativeTypes, type);
}

absl::StatusOr<QualitativeType> ParseQualitativeType(absl::string_view name) {
  return Parse(kQualitativeTypes, "qualitative type", name);
}

absl::string_view RelationFamilyName(RelationFamily family) { return NameOf(kFamilies, family); }

absl::StatusOr<RelationFamily> ParseRelationFamily(absl::string_view name) {
  return Parse(kFamilies, "relation family", name);
}

std::string SourceLocation::ToString() const {
  if (file.empty()) return "api";
  if (line <= 0) return file;
  return absl::StrCat(file, ":", line);
}

bool IsValidName(absl::string_view name) {
  if (name.empty() || name.size() > 128) return false;
  auto alpha = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); };
  auto digit = [](char c) { return c >= '0' && c <= '9'; };
  if (!alpha(name[0])) return false;
  return std::all_of(name.begin(), name.end(),
                     [&](char c) { return alpha(c) || digit(c) || c == '_'; });
}

const std::vector<std::string>& Rcc8BaseRelationNames() {
  static const auto* names =
      new std::vector<std::string>{"DC", "EC", "PO", "EQ", "TPP", "TPPi", "NTPP", "NTPPi"};
  return *names;
}

bool IsRcc8BaseRelation(absl::string_view name) {
  const auto& names = Rcc8BaseRelationNames();
  return std::find(names.begin(), names.end(), name) != names.end();
}

}  // namespace qstrr::ontology
