#include "clients/cli/json_object.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "clients/cli/values.h"

namespace qstrr::cli {

void JsonObject::Add(absl::string_view key, std::string json_value) {
  members_.push_back(absl::StrCat(Quote(key), ":", json_value));
}

void JsonObject::AddNumbers(absl::string_view key, const std::vector<double>& values) {
  std::vector<std::string> items;
  for (double v : values) items.push_back(Number(v));
  Add(key, Array(items));
}

std::string JsonObject::ToString() const {
  return absl::StrCat("{", absl::StrJoin(members_, ","), "}");
}

std::string JsonObject::Number(double v) { return std::isfinite(v) ? FormatDouble(v) : "null"; }

std::string JsonObject::Quote(absl::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      absl::StrAppend(&out, "\\", std::string(1, c));
    } else if (static_cast<unsigned char>(c) < 0x20) {
      constexpr char kHex[] = "0123456789abcdef";
      absl::StrAppend(&out, "\\u00", std::string(1, kHex[c >> 4]), std::string(1, kHex[c & 15]));
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string JsonObject::Array(const std::vector<std::string>& json_values) {
  return absl::StrCat("[", absl::StrJoin(json_values, ","), "]");
}

}  // namespace qstrr::cli
