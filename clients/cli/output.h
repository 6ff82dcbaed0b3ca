// Printing responses: protobuf JSON for --json, aligned tables and short summaries of shapes,
// poses and records for people.
#ifndef QSTRR_CLIENTS_CLI_OUTPUT_H_
#define QSTRR_CLIENTS_CLI_OUTPUT_H_

#include <ostream>
#include <regex>
#include <string>
#include <vector>

#include "google/protobuf/message.h"
#include "google/protobuf/timestamp.pb.h"
#include "qstrr/v1/common.pb.h"
#include "qstrr/v1/shape.pb.h"

namespace qstrr::cli {

// Writes `message` as protobuf JSON on one line (lowerCamelCase names, fields with default
// values included, so that `false` and `0` are visible to scripts), then a newline.
void PrintJson(const google::protobuf::Message& message, std::ostream& out);

// Where in an input file a server error is about, as " (NAME:LINE)": `item` finds the index of
// the item the message names (its first matching capture group), `lines` gives each item's line
// in the file; " (the batch of NAME lines A-B)" when it names none. Empty without lines.
std::string WhereInInput(const std::string& message, const std::regex& item,
                         const std::vector<int>& lines, const std::string& name);

// Rows of cells printed with the columns padded to their widest cell, two blanks apart; the
// last column is not padded. The first row is the header.
class Table {
 public:
  explicit Table(std::vector<std::string> header) { rows_.push_back(std::move(header)); }
  void Add(std::vector<std::string> row) { rows_.push_back(std::move(row)); }
  size_t size() const { return rows_.size() - 1; }
  void Print(std::ostream& out) const;

 private:
  std::vector<std::vector<std::string>> rows_;
};

// "2026-12-12T08:00:00Z", or "-" when unset.
std::string TimeOrDash(bool has, const google::protobuf::Timestamp& ts);
// "1,2,3".
std::string FormatVector(const qstrr::v1::Vector3& v);
// "w,x,y,z"; "1,0,0,0" when unset.
std::string FormatQuaternion(bool has, const qstrr::v1::Quaternion& q);
// Joins with ",", or "-" when empty.
std::string JoinOrDash(const std::vector<std::string>& items);
// A one-line description: "box 0,0,0..1,2,3", "mesh 8 vertices 12 triangles", "-" when none.
std::string ShapeSummary(const qstrr::v1::Shape& shape);

}  // namespace qstrr::cli

#endif  // QSTRR_CLIENTS_CLI_OUTPUT_H_
