// The command line of one qstrr command: the flags it accepts, the parsed arguments, and a reader
// that turns argument text into API values.
//
// Parsing is in two steps. ParseArgs() checks the shape of the command line against a
// CommandSpec's flag list (unknown flags, missing values, the number of positional arguments).
// An ArgReader then converts the values (numbers, times, lists); it records the first error and
// hands back defaults after it, so that a command reads all its flags and checks ok() once.
// Nothing here talks to the server.
#ifndef QSTRR_CLIENTS_CLI_COMMAND_LINE_H_
#define QSTRR_CLIENTS_CLI_COMMAND_LINE_H_

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "google/protobuf/timestamp.pb.h"

namespace qstrr::cli {

// One flag of a command. A flag with an empty value_name is a switch (takes no value).
struct FlagSpec {
  std::string name;        // with the dashes: "--concept"
  std::string value_name;  // "C", "T", "x,y,z"; empty for a switch
  std::string help;
  // ParseArgs refuses a command line without it.
  bool required = false;
};

// The arguments of one command line after ParseArgs().
struct ParsedArgs {
  std::vector<std::string> positional;
  // Flag name (with dashes) to its value; switches map to "".
  std::map<std::string, std::string> flags;
};

// Splits `args` into positional arguments and the flags of `flags`. Accepts "--flag VALUE",
// "--flag=VALUE" and "--" (everything after it is positional). "-" alone is positional (stdin).
// Errors (InvalidArgument): an unknown flag, a flag without its value, a flag given twice, a
// required flag missing, fewer than `min_positional` or more than `max_positional` positional
// arguments. `positional_names` ("ID") name the missing ones in the message.
absl::StatusOr<ParsedArgs> ParseArgs(const std::vector<std::string>& args,
                                     const std::vector<FlagSpec>& flags, int min_positional,
                                     int max_positional,
                                     const std::vector<std::string>& positional_names = {});

// Reads typed values out of ParsedArgs. The first error is kept (its message names the flag or
// argument); later reads return defaults and change nothing. Borrows `args` for its lifetime.
class ArgReader {
 public:
  explicit ArgReader(const ParsedArgs* args) : args_(args) {}

  bool ok() const { return status_.ok(); }
  const absl::Status& status() const { return status_; }
  // Records an error unless one is recorded already.
  void Fail(std::string message);

  const std::string& Positional(size_t i) const;
  size_t PositionalCount() const { return args_->positional.size(); }
  bool Has(const std::string& flag) const { return args_->flags.contains(flag); }
  // The flag's text, or `fallback` when it is absent.
  std::string String(const std::string& flag, std::string fallback = "") const;
  // A non-empty value: an empty one is an error.
  std::optional<std::string> NonEmpty(const std::string& flag);
  // Comma-separated names, trimmed; empty items are an error.
  std::vector<std::string> List(const std::string& flag);
  std::optional<double> Double(const std::string& flag);
  std::optional<int64_t> Int(const std::string& flag, int64_t min, int64_t max);
  // Exactly `count` comma-separated numbers, or absent (empty vector).
  std::vector<double> Numbers(const std::string& flag, size_t count);
  // A non-zero multiple of `multiple` comma-separated numbers, or absent.
  std::vector<double> NumberMultiple(const std::string& flag, size_t multiple);
  // A time (see ParseTime in values.h), or nullopt when the flag is absent.
  std::optional<google::protobuf::Timestamp> Time(const std::string& flag);
  // Fails with "FLAG is required" when absent.
  bool Require(const std::string& flag);

 private:
  const ParsedArgs* args_;
  absl::Status status_;
};

}  // namespace qstrr::cli

#endif  // QSTRR_CLIENTS_CLI_COMMAND_LINE_H_
