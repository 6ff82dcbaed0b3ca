// A small JSON writer for the documents the client makes itself rather than from a protobuf
// message (PrintJson in output.h does those): `shape check --json`, the summary of `export`, and
// the JSON chunk of a glTF file (gltf_writer.h).
#ifndef QSTRR_CLIENTS_CLI_JSON_OBJECT_H_
#define QSTRR_CLIENTS_CLI_JSON_OBJECT_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"

namespace qstrr::cli {

// A JSON object written in the order its members are added. Keys and strings are escaped;
// Add takes a value that is JSON already (a nested object's or an array's ToString/Array).
// Adding a key twice writes it twice: the caller keeps keys unique.
class JsonObject {
 public:
  void Add(absl::string_view key, std::string json_value);
  void AddString(absl::string_view key, absl::string_view value) { Add(key, Quote(value)); }
  void AddBool(absl::string_view key, bool value) { Add(key, value ? "true" : "false"); }
  void AddNumber(absl::string_view key, double value) { Add(key, Number(value)); }
  // Counts, indices and offsets: always written as integers (AddNumber may write 1e+09).
  void AddInt(absl::string_view key, int64_t value) { Add(key, absl::StrCat(value)); }
  void AddNumbers(absl::string_view key, const std::vector<double>& values);
  bool empty() const { return members_.empty(); }
  std::string ToString() const;

  // The shortest text that reads back as the same double ("0.1", "3"); null when not finite
  // (JSON has no NaN or infinity).
  static std::string Number(double v);
  // A JSON string: quotes, backslashes and control characters escaped; other bytes (UTF-8) as
  // they are.
  static std::string Quote(absl::string_view s);
  // "[a,b,...]" of values that are JSON already.
  static std::string Array(const std::vector<std::string>& json_values);

 private:
  std::vector<std::string> members_;
};

}  // namespace qstrr::cli

#endif  // QSTRR_CLIENTS_CLI_JSON_OBJECT_H_
