#include "clients/cli/command_line.h"

#include <utility>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/time/clock.h"
#include "clients/cli/values.h"

namespace qstrr::cli {

absl::StatusOr<ParsedArgs> ParseArgs(const std::vector<std::string>& args,
                                     const std::vector<FlagSpec>& flags, int min_positional,
                                     int max_positional,
                                     const std::vector<std::string>& positional_names) {
  ParsedArgs out;
  bool only_positional = false;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (only_positional || arg == "-" || !absl::StartsWith(arg, "-")) {
      out.positional.push_back(arg);
      continue;
    }
    if (arg == "--") {
      only_positional = true;
      continue;
    }
    std::string name = arg;
    std::optional<std::string> inline_value;
    if (size_t eq = arg.find('='); eq != std::string::npos) {
      name = arg.substr(0, eq);
      inline_value = arg.substr(eq + 1);
    }
    const FlagSpec* spec = nullptr;
    for (const FlagSpec& f : flags) {
      if (f.name == name) spec = &f;
    }
    if (spec == nullptr) {
      return absl::InvalidArgumentError(absl::StrCat("unknown flag ", name));
    }
    if (out.flags.contains(name)) {
      return absl::InvalidArgumentError(absl::StrCat(name, " is given twice"));
    }
    if (spec->value_name.empty()) {
      if (inline_value.has_value()) {
        return absl::InvalidArgumentError(absl::StrCat(name, " takes no value"));
      }
      out.flags[name] = "";
    } else if (inline_value.has_value()) {
      out.flags[name] = *inline_value;
    } else if (i + 1 < args.size()) {
      out.flags[name] = args[++i];
    } else {
      return absl::InvalidArgumentError(
          absl::StrCat(name, " needs a value (", name, " ", spec->value_name, ")"));
    }
  }
  int n = static_cast<int>(out.positional.size());
  if (n < min_positional && static_cast<int>(positional_names.size()) >= min_positional) {
    std::vector<std::string> missing(positional_names.begin() + n,
                                     positional_names.begin() + min_positional);
    return absl::InvalidArgumentError(absl::StrCat("missing ", absl::StrJoin(missing, " ")));
  }
  if (n < min_positional) {
    return absl::InvalidArgumentError(absl::StrCat("missing argument",
                                                   min_positional - n > 1 ? "s" : "", " (expected ",
                                                   min_positional, ", got ", n, ")"));
  }
  if (n > max_positional) {
    return absl::InvalidArgumentError(
        absl::StrCat("unexpected argument \"", out.positional[max_positional], "\""));
  }
  for (const FlagSpec& f : flags) {
    if (f.required && !out.flags.contains(f.name)) {
      return absl::InvalidArgumentError(absl::StrCat(f.name, " is required"));
    }
  }
  return out;
}

void ArgReader::Fail(std::string message) {
  if (status_.ok()) status_ = absl::InvalidArgumentError(std::move(message));
}

const std::string& ArgReader::Positional(size_t i) const {
  static const std::string kEmpty;
  return i < args_->positional.size() ? args_->positional[i] : kEmpty;
}

std::string ArgReader::String(const std::string& flag, std::string fallback) const {
  auto it = args_->flags.find(flag);
  return it == args_->flags.end() ? std::move(fallback) : it->second;
}

std::optional<std::string> ArgReader::NonEmpty(const std::string& flag) {
  if (!ok() || !Has(flag)) return std::nullopt;
  std::string v = String(flag);
  if (v.empty()) {
    Fail(absl::StrCat(flag, ": the value must not be empty"));
    return std::nullopt;
  }
  return v;
}

std::vector<std::string> ArgReader::List(const std::string& flag) {
  if (!ok() || !Has(flag)) return {};
  std::vector<std::string> items = SplitTrimmed(String(flag), ',');
  for (const std::string& item : items) {
    if (item.empty()) {
      Fail(absl::StrCat(flag, ": empty item in \"", String(flag),
                        "\" (expected comma-separated names)"));
      return {};
    }
  }
  return items;
}

std::optional<double> ArgReader::Double(const std::string& flag) {
  if (!ok() || !Has(flag)) return std::nullopt;
  absl::StatusOr<double> v = ParseDouble(String(flag));
  if (!v.ok()) {
    Fail(absl::StrCat(flag, ": ", v.status().message()));
    return std::nullopt;
  }
  return *v;
}

std::optional<int64_t> ArgReader::Int(const std::string& flag, int64_t min, int64_t max) {
  if (!ok() || !Has(flag)) return std::nullopt;
  int64_t v = 0;
  if (!absl::SimpleAtoi(String(flag), &v) || v < min || v > max) {
    Fail(max == INT64_MAX
             ? absl::StrCat(flag, ": \"", String(flag), "\" is not an integer >= ", min)
             : absl::StrCat(flag, ": \"", String(flag), "\" is not an integer from ", min, " to ",
                            max));
    return std::nullopt;
  }
  return v;
}

std::vector<double> ArgReader::Numbers(const std::string& flag, size_t count) {
  if (!ok() || !Has(flag)) return {};
  absl::StatusOr<std::vector<double>> v = ParseDoubleList(String(flag));
  if (!v.ok()) {
    Fail(absl::StrCat(flag, ": ", v.status().message()));
    return {};
  }
  if (v->size() != count) {
    Fail(absl::StrCat(flag, ": expected ", count, " comma-separated numbers, got ", v->size()));
    return {};
  }
  return *std::move(v);
}

std::vector<double> ArgReader::NumberMultiple(const std::string& flag, size_t multiple) {
  if (!ok() || !Has(flag)) return {};
  absl::StatusOr<std::vector<double>> v = ParseDoubleList(String(flag));
  if (!v.ok()) {
    Fail(absl::StrCat(flag, ": ", v.status().message()));
    return {};
  }
  if (v->empty() || v->size() % multiple != 0) {
    Fail(absl::StrCat(flag, ": expected a multiple of ", multiple, " comma-separated numbers, got ",
                      v->size()));
    return {};
  }
  return *std::move(v);
}

std::optional<google::protobuf::Timestamp> ArgReader::Time(const std::string& flag) {
  if (!ok() || !Has(flag)) return std::nullopt;
  absl::StatusOr<absl::Time> t = ParseTime(String(flag), absl::Now());
  absl::StatusOr<google::protobuf::Timestamp> ts =
      t.ok() ? ToTimestamp(*t) : absl::StatusOr<google::protobuf::Timestamp>(t.status());
  if (!ts.ok()) {
    Fail(absl::StrCat(flag, ": ", ts.status().message()));
    return std::nullopt;
  }
  return *ts;
}

bool ArgReader::Require(const std::string& flag) {
  if (!ok()) return false;
  if (!Has(flag)) {
    Fail(absl::StrCat(flag, " is required"));
    return false;
  }
  return true;
}

}  // namespace qstrr::cli
