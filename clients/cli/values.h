// Text to API values and back: times, numbers, number lists, enum names. Shared by every command
// and kept free of I/O so that it has unit tests.
#ifndef QSTRR_CLIENTS_CLI_VALUES_H_
#define QSTRR_CLIENTS_CLI_VALUES_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/time/time.h"
#include "google/protobuf/timestamp.pb.h"
#include "qstrr/v1/event.pb.h"
#include "qstrr/v1/ontology.pb.h"

namespace qstrr::cli {

// Parses a time: RFC 3339 with a zone ("2026-12-12T08:00:00.5Z", "2026-12-12T09:00:00+01:00"),
// "now" (the current time, `now` argument), or "@SECONDS[.FRACTION]" Unix time (may be negative,
// at most nine fraction digits). Errors: InvalidArgument saying which forms are accepted.
absl::StatusOr<absl::Time> ParseTime(absl::string_view text, absl::Time now);

absl::StatusOr<google::protobuf::Timestamp> ToTimestamp(absl::Time t);
absl::Time FromTimestamp(const google::protobuf::Timestamp& ts);

// RFC 3339 in UTC with as many fraction digits as needed: "2026-12-12T08:00:00.5Z".
std::string FormatUtc(absl::Time t);
std::string FormatTimestamp(const google::protobuf::Timestamp& ts);

// A finite double, the whole text. Errors: InvalidArgument.
absl::StatusOr<double> ParseDouble(absl::string_view text);
// Comma-separated finite doubles, e.g. "1,2.5,-3"; blanks around items are allowed.
absl::StatusOr<std::vector<double>> ParseDoubleList(absl::string_view text);

// The shortest text that reads back as the same double: "0.1", "1e-09", "3".
std::string FormatDouble(double v);

// A DORI level by its name: detection, observation, recognition, identification; otherwise
// INVALID_ARGUMENT "'NAME' is not a DORI level (...)", naming the four.
absl::StatusOr<qstrr::v1::DoriLevel> ParseDoriLevel(absl::string_view name);

// Enum names as the command line spells them: "real_physical_object", "topological".
absl::StatusOr<qstrr::v1::QualitativeType> ParseQualitativeType(absl::string_view text);
absl::StatusOr<qstrr::v1::RelationFamily> ParseRelationFamily(absl::string_view text);
std::string QualitativeTypeName(qstrr::v1::QualitativeType t);
std::string RelationFamilyName(qstrr::v1::RelationFamily f);

// Splits on `sep` and trims ASCII blanks from each piece; "" gives one empty piece.
std::vector<std::string> SplitTrimmed(absl::string_view text, char sep);

}  // namespace qstrr::cli

#endif  // QSTRR_CLIENTS_CLI_VALUES_H_
