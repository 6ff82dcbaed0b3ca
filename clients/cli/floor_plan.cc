// Floor coverage in the terminal and as an SVG plan (floor_plan.h).
#include "clients/cli/floor_plan.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "clients/cli/output.h"

namespace qstrr::cli {
namespace {

using Polygons = google::protobuf::RepeatedPtrField<qstrr::v1::Polygon>;

std::string Percent(double part, double whole) {
  return whole > 0 ? absl::StrFormat("%.1f %%", 100 * part / whole) : "-";
}

std::string Area(double a) { return absl::StrFormat("%.2f", a); }

std::string Escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// The plan's frame: metres to pixels, y turned up.
struct Frame {
  double min_x = std::numeric_limits<double>::infinity(), max_x = -min_x;
  double min_y = min_x, max_y = -min_x;
  double scale = 20, pad = 20, top = 40;
  void Extend(double x, double y) {
    min_x = std::min(min_x, x);
    max_x = std::max(max_x, x);
    min_y = std::min(min_y, y);
    max_y = std::max(max_y, y);
  }
  void Extend(const Polygons& ps) {
    for (const auto& p : ps) {
      for (int i = 0; i + 1 < p.outer().xy_size(); i += 2)
        Extend(p.outer().xy(i), p.outer().xy(i + 1));
    }
  }
  double X(double x) const { return pad + (x - min_x) * scale; }
  double Y(double y) const { return top + (max_y - y) * scale; }
  double Width() const { return 2 * pad + (max_x - min_x) * scale; }
  double Height() const { return top + (max_y - min_y) * scale; }
};

// One path for polygons with holes (even-odd fill).
std::string Path(const Frame& f, const Polygons& ps) {
  std::string d;
  auto ring = [&](const qstrr::v1::Ring& r) {
    for (int i = 0; i + 1 < r.xy_size(); i += 2) {
      absl::StrAppendFormat(&d, "%s%.2f,%.2f ", i == 0 ? "M" : "L", f.X(r.xy(i)), f.Y(r.xy(i + 1)));
    }
    if (r.xy_size() >= 6) d += "Z ";
  };
  for (const auto& p : ps) {
    ring(p.outer());
    for (const auto& h : p.holes()) ring(h);
  }
  return d;
}

const char* kPalette[] = {"#1e88e5", "#43a047", "#fb8c00", "#8e24aa", "#00acc1",
                          "#c0ca33", "#6d4c41", "#3949ab", "#d81b60", "#00897b"};

}  // namespace

std::string FloorTitle(const qstrr::v1::GetFloorCoverageRequest& req,
                       const qstrr::v1::GetFloorCoverageResponse& resp) {
  std::string title =
      absl::StrFormat("floor coverage of %s at %g m above its floor (z = %.3f)", req.region_id(),
                      req.has_height() ? req.height() : 1.0, resp.z());
  if (req.level() != qstrr::v1::DORI_LEVEL_UNSPECIFIED) {
    absl::StrAppend(&title, ", at ",
                    absl::AsciiStrToLower(qstrr::v1::DoriLevel_Name(req.level()).substr(5)));
  }
  if (req.ignore_occlusion()) absl::StrAppend(&title, ", without occlusion");
  return title;
}

void PrintFloorCoverage(const qstrr::v1::GetFloorCoverageRequest& req,
                        const qstrr::v1::GetFloorCoverageResponse& resp, std::ostream& out) {
  out << FloorTitle(req, resp) << "\n";
  Table summary({"", "AREA m2", "SHARE"});
  summary.Add({"floor", Area(resp.floor_area()), "100.0 %"});
  summary.Add({"seen", Area(resp.seen_area()), Percent(resp.seen_area(), resp.floor_area())});
  summary.Add({"blind", Area(resp.blind_area()), Percent(resp.blind_area(), resp.floor_area())});
  summary.Add({"redundant", Area(resp.redundant_area()),
               Percent(resp.redundant_area(), resp.floor_area())});
  summary.Print(out);
  out << "\n";
  Table cameras({"CAMERA", "SEEN m2", "SHARE"});
  for (const auto& c : resp.cameras()) {
    cameras.Add(
        {c.range_space_id(), Area(c.seen_area()), Percent(c.seen_area(), resp.floor_area())});
  }
  if (cameras.size() > 0) {
    cameras.Print(out);
  } else {
    out << "no cameras\n";
  }
  if (resp.rooms_size() > 0) {
    out << "\n";
    Table rooms({"ROOM", "LABEL", "AREA m2", "SEEN m2", "SEEN", "BLIND m2", "REDUNDANT m2"});
    for (const auto& r : resp.rooms()) {
      rooms.Add({r.entity_id(), r.label().empty() ? "-" : r.label(), Area(r.area()),
                 Area(r.seen_area()), Percent(r.seen_area(), r.area()),
                 Area(std::max(0.0, r.area() - r.seen_area())), Area(r.redundant_area())});
    }
    rooms.Print(out);
  }
  if (resp.parts_size() > 0) {
    out << "\n";
    Table parts({"SEEN BY", "AREA m2"});
    for (const auto& p : resp.parts()) {
      parts.Add({absl::StrJoin(p.range_space_ids(), ","), Area(p.area())});
    }
    parts.Print(out);
  }
}

std::string FloorPlanSvg(const qstrr::v1::GetFloorCoverageRequest& req,
                         const qstrr::v1::GetFloorCoverageResponse& resp) {
  Frame f;
  f.Extend(resp.floor());
  for (const auto& o : resp.obstacles()) f.Extend(o.section());
  for (const auto& c : resp.cameras()) f.Extend(c.center().x(), c.center().y());
  if (!std::isfinite(f.min_x)) f.Extend(0, 0);
  f.min_x -= 1;
  f.min_y -= 1;
  f.max_x += 1;
  f.max_y += 1;
  f.scale = std::clamp(1200 / std::max(1.0, f.max_x - f.min_x), 2.0, 60.0);
  const int legend_rows = 4 + resp.cameras_size();
  const double width = std::max(f.Width(), 520.0);
  const double height = f.Height() + 20 + 18 * legend_rows;
  std::string svg = absl::StrFormat(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
      "viewBox=\"0 0 %.0f %.0f\" font-family=\"sans-serif\" font-size=\"12\">\n"
      "<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n",
      width, height, width, height);
  absl::StrAppendFormat(&svg, "<text x=\"%.0f\" y=\"24\" font-size=\"14\">%s</text>\n", f.pad,
                        Escape(FloorTitle(req, resp)));
  absl::StrAppendFormat(&svg,
                        "<path class=\"floor\" d=\"%s\" fill=\"#eeeeee\" stroke=\"#888888\" "
                        "fill-rule=\"evenodd\"/>\n",
                        Path(f, resp.floor()));
  absl::StrAppendFormat(&svg,
                        "<path class=\"blind\" d=\"%s\" fill=\"#e53935\" fill-opacity=\"0.55\" "
                        "fill-rule=\"evenodd\"/>\n",
                        Path(f, resp.blind()));
  for (int i = 0; i < resp.cameras_size(); ++i) {
    const auto& c = resp.cameras(i);
    const char* color = kPalette[i % (sizeof(kPalette) / sizeof(kPalette[0]))];
    absl::StrAppendFormat(&svg,
                          "<path class=\"seen\" data-camera=\"%s\" d=\"%s\" fill=\"%s\" "
                          "fill-opacity=\"0.35\" stroke=\"%s\" fill-rule=\"evenodd\"/>\n",
                          Escape(c.range_space_id()), Path(f, c.seen()), color, color);
  }
  absl::StrAppendFormat(&svg,
                        "<path class=\"redundant\" d=\"%s\" fill=\"none\" stroke=\"#222222\" "
                        "stroke-dasharray=\"4,3\" fill-rule=\"evenodd\"/>\n",
                        Path(f, resp.redundant()));
  for (const auto& o : resp.obstacles()) {
    absl::StrAppendFormat(&svg,
                          "<path class=\"obstacle\" data-entity=\"%s\" d=\"%s\" fill=\"#333333\" "
                          "fill-rule=\"evenodd\"/>\n",
                          Escape(o.entity_id()), Path(f, o.section()));
  }
  for (int i = 0; i < resp.cameras_size(); ++i) {
    const auto& c = resp.cameras(i);
    const char* color = kPalette[i % (sizeof(kPalette) / sizeof(kPalette[0]))];
    const double x = f.X(c.center().x()), y = f.Y(c.center().y());
    absl::StrAppendFormat(&svg,
                          "<circle class=\"camera\" cx=\"%.2f\" cy=\"%.2f\" r=\"4\" fill=\"%s\" "
                          "stroke=\"black\"/>\n<text x=\"%.2f\" y=\"%.2f\">%s</text>\n",
                          x, y, color, x + 6, y - 6, Escape(c.range_space_id()));
  }
  double y = f.Height() + 24;
  auto line = [&](const std::string& swatch, const std::string& text) {
    absl::StrAppendFormat(&svg,
                          "<rect x=\"%.0f\" y=\"%.0f\" width=\"14\" height=\"12\" %s/>"
                          "<text x=\"%.0f\" y=\"%.0f\">%s</text>\n",
                          f.pad, y - 10, swatch, f.pad + 20, y, Escape(text));
    y += 18;
  };
  line("fill=\"#eeeeee\" stroke=\"#888888\"",
       absl::StrCat("floor ", Area(resp.floor_area()), " m2"));
  line("fill=\"#1e88e5\" fill-opacity=\"0.35\"",
       absl::StrCat("seen ", Area(resp.seen_area()), " m2 (",
                    Percent(resp.seen_area(), resp.floor_area()), ")"));
  line("fill=\"#e53935\" fill-opacity=\"0.55\"",
       absl::StrCat("blind ", Area(resp.blind_area()), " m2 (",
                    Percent(resp.blind_area(), resp.floor_area()), ")"));
  line("fill=\"none\" stroke=\"#222222\" stroke-dasharray=\"4,3\"",
       absl::StrCat("seen by two cameras or more ", Area(resp.redundant_area()), " m2"));
  for (int i = 0; i < resp.cameras_size(); ++i) {
    const auto& c = resp.cameras(i);
    line(absl::StrCat("fill=\"", kPalette[i % (sizeof(kPalette) / sizeof(kPalette[0]))],
                      "\" fill-opacity=\"0.35\""),
         absl::StrCat(c.range_space_id(), " ", Area(c.seen_area()), " m2"));
  }
  svg += "</svg>\n";
  return svg;
}

}  // namespace qstrr::cli
