#include "clients/cli/values.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <system_error>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"

namespace qstrr::cli {
namespace {

constexpr char kTimeForms[] =
    "expected RFC 3339 such as 2026-12-12T08:00:00Z, \"now\" or @UNIX_SECONDS[.FRACTION]";

// The range google.protobuf.Timestamp allows: 0001-01-01T00:00:00Z to 9999-12-31T23:59:59Z.
constexpr int64_t kMinTimestampSeconds = -62135596800;
constexpr int64_t kMaxTimestampSeconds = 253402300799;

bool AllDigits(absl::string_view s) {
  if (s.empty()) return false;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
  }
  return true;
}

absl::StatusOr<absl::Time> ParseUnixTime(absl::string_view text) {
  absl::string_view rest = text;
  bool negative = false;
  if (!rest.empty() && (rest[0] == '-' || rest[0] == '+')) {
    negative = rest[0] == '-';
    rest.remove_prefix(1);
  }
  absl::string_view whole = rest;
  absl::string_view fraction;
  if (size_t dot = rest.find('.'); dot != absl::string_view::npos) {
    whole = rest.substr(0, dot);
    fraction = rest.substr(dot + 1);
    if (!AllDigits(fraction) || fraction.size() > 9) {
      return absl::InvalidArgumentError(
          absl::StrCat("cannot parse \"@", text, "\" as a time: the fraction needs 1 to 9 digits"));
    }
  }
  int64_t seconds = 0;
  auto [end, ec] = std::from_chars(whole.data(), whole.data() + whole.size(), seconds);
  if (!AllDigits(whole) || ec != std::errc() || end != whole.data() + whole.size() ||
      seconds > kMaxTimestampSeconds) {
    return absl::InvalidArgumentError(
        absl::StrCat("cannot parse \"@", text, "\" as a time: ", kTimeForms));
  }
  int64_t nanos = 0;
  if (!fraction.empty()) {
    std::string padded(fraction);
    padded.resize(9, '0');
    std::from_chars(padded.data(), padded.data() + padded.size(), nanos);
  }
  absl::Duration d = absl::Seconds(seconds) + absl::Nanoseconds(nanos);
  return absl::UnixEpoch() + (negative ? -d : d);
}

}  // namespace

absl::StatusOr<absl::Time> ParseTime(absl::string_view text, absl::Time now) {
  absl::string_view t = absl::StripAsciiWhitespace(text);
  if (t == "now") return now;
  if (!t.empty() && t[0] == '@') return ParseUnixTime(t.substr(1));
  absl::Time out;
  std::string err;
  if (t.empty() || !absl::ParseTime(absl::RFC3339_full, t, &out, &err)) {
    return absl::InvalidArgumentError(
        absl::StrCat("cannot parse \"", text, "\" as a time: ", kTimeForms));
  }
  return out;
}

absl::StatusOr<google::protobuf::Timestamp> ToTimestamp(absl::Time t) {
  int64_t seconds = absl::ToUnixSeconds(t);  // rounds towards the past
  if (t < absl::FromUnixSeconds(kMinTimestampSeconds) ||
      t >= absl::FromUnixSeconds(kMaxTimestampSeconds + 1)) {
    return absl::InvalidArgumentError(
        absl::StrCat("time ", FormatUtc(t), " is outside the years 1 to 9999"));
  }
  google::protobuf::Timestamp ts;
  ts.set_seconds(seconds);
  ts.set_nanos(static_cast<int32_t>((t - absl::FromUnixSeconds(seconds)) / absl::Nanoseconds(1)));
  return ts;
}

absl::Time FromTimestamp(const google::protobuf::Timestamp& ts) {
  return absl::FromUnixSeconds(ts.seconds()) + absl::Nanoseconds(ts.nanos());
}

std::string FormatUtc(absl::Time t) {
  return absl::FormatTime("%Y-%m-%d%ET%H:%M:%E*SZ", t, absl::UTCTimeZone());
}

std::string FormatTimestamp(const google::protobuf::Timestamp& ts) {
  return FormatUtc(FromTimestamp(ts));
}

absl::StatusOr<double> ParseDouble(absl::string_view text) {
  absl::string_view t = absl::StripAsciiWhitespace(text);
  if (!t.empty() && t[0] == '+') t.remove_prefix(1);
  double v = 0;
  auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || ec != std::errc() || end != t.data() + t.size() || !std::isfinite(v)) {
    return absl::InvalidArgumentError(absl::StrCat("\"", text, "\" is not a finite number"));
  }
  return v;
}

absl::StatusOr<std::vector<double>> ParseDoubleList(absl::string_view text) {
  std::vector<double> out;
  for (const std::string& item : SplitTrimmed(text, ',')) {
    absl::StatusOr<double> v = ParseDouble(item);
    if (!v.ok()) {
      return absl::InvalidArgumentError(
          absl::StrCat("item ", out.size() + 1, " of \"", text, "\": ", v.status().message()));
    }
    out.push_back(*v);
  }
  return out;
}

std::string FormatDouble(double v) {
  if (v == 0) v = 0;  // -0 prints as 0
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof(buf), v);
  if (ec != std::errc()) return absl::StrCat(v);
  return std::string(buf, end);
}

namespace {

template <typename Enum>
struct EnumName {
  Enum value;
  const char* name;
};

constexpr EnumName<qstrr::v1::QualitativeType> kQualitativeTypes[] = {
    {qstrr::v1::REAL_PHYSICAL_OBJECT, "real_physical_object"},
    {qstrr::v1::FUNCTIONAL_SPACE, "functional_space"},
    {qstrr::v1::OPERATIONAL_SPACE, "operational_space"},
    {qstrr::v1::RANGE_SPACE, "range_space"},
    {qstrr::v1::EMPTY_SPACE, "empty_space"},
};

constexpr EnumName<qstrr::v1::RelationFamily> kRelationFamilies[] = {
    {qstrr::v1::TOPOLOGICAL, "topological"},
    {qstrr::v1::SEMANTIC, "semantic"},
    {qstrr::v1::QUANTITATIVE, "quantitative"},
};

template <typename Enum, size_t N>
absl::StatusOr<Enum> ParseEnum(absl::string_view text, const EnumName<Enum> (&names)[N],
                               absl::string_view what) {
  std::string lower = absl::AsciiStrToLower(absl::StripAsciiWhitespace(text));
  std::vector<std::string> known;
  for (const auto& e : names) {
    if (lower == e.name) return e.value;
    known.push_back(e.name);
  }
  return absl::InvalidArgumentError(
      absl::StrCat("unknown ", what, " \"", text, "\" (one of ", absl::StrJoin(known, ", "), ")"));
}

template <typename Enum, size_t N>
std::string EnumToName(Enum v, const EnumName<Enum> (&names)[N]) {
  for (const auto& e : names) {
    if (v == e.value) return e.name;
  }
  return "unspecified";
}

}  // namespace

absl::StatusOr<qstrr::v1::QualitativeType> ParseQualitativeType(absl::string_view text) {
  return ParseEnum(text, kQualitativeTypes, "qualitative type");
}

absl::StatusOr<qstrr::v1::RelationFamily> ParseRelationFamily(absl::string_view text) {
  return ParseEnum(text, kRelationFamilies, "relation family");
}

std::string QualitativeTypeName(qstrr::v1::QualitativeType t) {
  return EnumToName(t, kQualitativeTypes);
}

std::string RelationFamilyName(qstrr::v1::RelationFamily f) {
  return EnumToName(f, kRelationFamilies);
}

std::vector<std::string> SplitTrimmed(absl::string_view text, char sep) {
  std::vector<std::string> out;
  for (absl::string_view piece : absl::StrSplit(text, sep)) {
    out.emplace_back(absl::StripAsciiWhitespace(piece));
  }
  return out;
}

absl::StatusOr<qstrr::v1::DoriLevel> ParseDoriLevel(absl::string_view name) {
  for (auto level : {qstrr::v1::DORI_DETECTION, qstrr::v1::DORI_OBSERVATION,
                     qstrr::v1::DORI_RECOGNITION, qstrr::v1::DORI_IDENTIFICATION}) {
    if (absl::AsciiStrToLower(qstrr::v1::DoriLevel_Name(level).substr(5)) == name) return level;
  }
  return absl::InvalidArgumentError(absl::StrCat(
      "'", name, "' is not a DORI level (detection, observation, recognition, identification)"));
}

}  // namespace qstrr::cli
