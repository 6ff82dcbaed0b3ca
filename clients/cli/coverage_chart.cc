// The coverage chart of `qstrr coverage` and `qstrr scenario run`: a Gantt chart in the
// terminal and SVG.
#include "clients/cli/coverage_chart.h"

#include <algorithm>
#include <fstream>
#include <iostream>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "clients/cli/output.h"
#include "clients/cli/values.h"

namespace qstrr::cli {
namespace {

double Seconds(const google::protobuf::Timestamp& t) { return t.seconds() + t.nanos() * 1e-9; }

struct Row {
  std::string name;
  std::vector<std::pair<double, double>> spans;  // seconds since the window's begin
};

std::string Bar(const Row& row, double length, int width) {
  std::string bar;
  for (int c = 0; c < width; ++c) {
    // A column is marked when a span covers its middle.
    const double t = (c + 0.5) * length / width;
    bool on = false;
    for (const auto& [b, e] : row.spans) on = on || (t >= b && t < e);
    bar += on ? "\u2588" : "\u00b7";
  }
  return bar;
}

std::string Svg(const std::vector<Row>& rows, double length, const std::string& title) {
  constexpr double kLabel = 160, kWidth = 800, kRow = 28;
  const double height = 40 + kRow * rows.size() + 30;
  std::string svg = absl::StrFormat(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
      "font-family=\"sans-serif\" font-size=\"13\">\n<text x=\"8\" y=\"22\">%s</text>\n",
      kLabel + kWidth + 20, height, title);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const double y = 40 + kRow * i;
    const bool blind = i + 1 == rows.size();
    absl::StrAppendFormat(&svg, "<text x=\"8\" y=\"%.0f\">%s</text>\n", y + 17, rows[i].name);
    absl::StrAppendFormat(&svg,
                          "<rect x=\"%.0f\" y=\"%.0f\" width=\"%.0f\" height=\"20\" "
                          "fill=\"#eeeeee\"/>\n",
                          kLabel, y, kWidth);
    for (const auto& [b, e] : rows[i].spans) {
      absl::StrAppendFormat(&svg,
                            "<rect x=\"%.2f\" y=\"%.0f\" width=\"%.2f\" height=\"20\" "
                            "fill=\"%s\"><title>%.3f s to %.3f s</title></rect>\n",
                            kLabel + kWidth * b / length, y, kWidth * (e - b) / length,
                            blind ? "#d62728" : "#1f77b4", b, e);
    }
  }
  absl::StrAppendFormat(&svg,
                        "<text x=\"%.0f\" y=\"%.0f\">0 s</text><text x=\"%.0f\" y=\"%.0f\" "
                        "text-anchor=\"end\">%.3f s</text>\n</svg>\n",
                        kLabel, height - 10, kLabel + kWidth, height - 10, length);
  return svg;
}

}  // namespace

int PrintCoverage(Context& ctx, const qstrr::v1::GetCoverageRequest& req,
                  const qstrr::v1::GetCoverageResponse& resp, const std::string& svg_path,
                  int width) {
  const double begin = Seconds(req.window().begin());
  const double length = Seconds(req.window().end()) - begin;
  std::vector<Row> rows;
  auto spans_of = [&](const auto& intervals) {
    std::vector<std::pair<double, double>> out;
    for (const auto& i : intervals) {
      out.push_back({Seconds(i.begin()) - begin, Seconds(i.end()) - begin});
    }
    return out;
  };
  for (const auto& c : resp.range_spaces()) {
    rows.push_back({c.range_space_id(), spans_of(c.visible())});
  }
  rows.push_back({"blind", spans_of(resp.blind())});
  // "at identification in garage": the DORI level and the area watched, when asked.
  std::string qualifiers;
  if (req.level() != qstrr::v1::DORI_LEVEL_UNSPECIFIED) {
    qualifiers = absl::StrCat(
        " at ", absl::AsciiStrToLower(qstrr::v1::DoriLevel_Name(req.level()).substr(5)));
  }
  if (!req.area_id().empty()) absl::StrAppend(&qualifiers, " in ", req.area_id());
  const std::string title = absl::StrCat("coverage of ", req.subject_id(), qualifiers, " from ",
                                         FormatTimestamp(req.window().begin()), " to ",
                                         FormatTimestamp(req.window().end()));
  if (!svg_path.empty()) {
    std::ofstream out(svg_path);
    out << Svg(rows, length, title);
    if (!out) {
      std::cerr << "qstrr: cannot write " << svg_path << "\n";
      return kExitRpcError;
    }
  }
  if (ctx.json()) {
    PrintJson(resp, std::cout);
    return kExitOk;
  }
  std::size_t name_width = 5;
  for (const Row& row : rows) name_width = std::max(name_width, row.name.size());
  std::cout << title << absl::StrFormat(" (%.3f s; a column is %.3f s)\n", length, length / width);
  for (const Row& row : rows) {
    double total = 0;
    for (const auto& [b, e] : row.spans) total += e - b;
    std::cout << absl::StrFormat("%-*s |%s| %8.3f s\n", name_width, row.name,
                                 Bar(row, length, width), total);
  }
  for (const Row& row : rows) {
    for (const auto& [b, e] : row.spans) {
      std::cout << absl::StrFormat("%-*s %9.3f s .. %9.3f s\n", name_width, row.name, b, e);
    }
  }
  return kExitOk;
}

}  // namespace qstrr::cli
