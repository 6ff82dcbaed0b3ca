#include "clients/cli/point_cloud_io.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <limits>
#include <cmath>
#include <cstring>
#include <optional>

#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"

namespace qstrr::cli {
namespace {

// Which of our arrays a property feeds: x, y, z, nx, ny, nz, intensity, label.
enum Slot { kX, kY, kZ, kNx, kNy, kNz, kIntensity, kLabel, kNone };

Slot SlotOf(absl::string_view name) {
  const std::string n = absl::AsciiStrToLower(name);
  if (n == "x") return kX;
  if (n == "y") return kY;
  if (n == "z") return kZ;
  if (n == "nx" || n == "normal_x") return kNx;
  if (n == "ny" || n == "normal_y") return kNy;
  if (n == "nz" || n == "normal_z") return kNz;
  if (n == "intensity" || n == "scalar_intensity") return kIntensity;
  if (n == "label" || n == "labels" || n == "class" || n == "scalar_label") return kLabel;
  return kNone;
}

// A scalar type of PLY or PCD: its size, and how to read it as a double.
struct Type {
  int size = 0;
  bool is_float = false;
  bool is_signed = false;
};

std::optional<Type> PlyType(absl::string_view t) {
  if (t == "char" || t == "int8") return Type{1, false, true};
  if (t == "uchar" || t == "uint8") return Type{1, false, false};
  if (t == "short" || t == "int16") return Type{2, false, true};
  if (t == "ushort" || t == "uint16") return Type{2, false, false};
  if (t == "int" || t == "int32") return Type{4, false, true};
  if (t == "uint" || t == "uint32") return Type{4, false, false};
  if (t == "float" || t == "float32") return Type{4, true, true};
  if (t == "double" || t == "float64") return Type{8, true, true};
  return std::nullopt;
}

double Decode(const char* p, Type t, bool big_endian) {
  unsigned char b[8];
  std::memcpy(b, p, t.size);
  if (big_endian) std::reverse(b, b + t.size);
  if (t.is_float) {
    if (t.size == 4) {
      float f;
      std::memcpy(&f, b, 4);
      return f;
    }
    double d;
    std::memcpy(&d, b, 8);
    return d;
  }
  uint64_t u = 0;
  std::memcpy(&u, b, t.size);
  if (t.is_signed && t.size < 8 && (u >> (8 * t.size - 1)) & 1) {
    u |= ~uint64_t{0} << (8 * t.size);  // sign-extend
  }
  return t.is_signed ? static_cast<double>(static_cast<int64_t>(u)) : static_cast<double>(u);
}

// Collects the values of one point into the cloud.
struct Builder {
  PointCloud cloud;
  bool has[kNone] = {};

  absl::Status Start(absl::string_view name, bool any_xyz) {
    if (!(has[kX] && has[kY] && has[kZ]) || !any_xyz) {
      return absl::InvalidArgumentError(absl::StrCat(name, ": the points have no x, y and z"));
    }
    return absl::OkStatus();
  }
  void Add(const double v[kNone]) {
    cloud.xyz.insert(cloud.xyz.end(), {float(v[kX]), float(v[kY]), float(v[kZ])});
    if (has[kNx] && has[kNy] && has[kNz]) {
      cloud.normals.insert(cloud.normals.end(), {float(v[kNx]), float(v[kNy]), float(v[kNz])});
    }
    if (has[kIntensity]) cloud.intensity.push_back(float(v[kIntensity]));
    if (has[kLabel]) cloud.labels.push_back(static_cast<uint32_t>(v[kLabel]));
  }
};

// Splits the text into lines, keeping their numbers.
struct Lines {
  absl::string_view text;
  std::size_t pos = 0;
  int number = 0;
  bool Next(absl::string_view* line) {
    if (pos >= text.size()) return false;
    std::size_t end = text.find('\n', pos);
    if (end == absl::string_view::npos) end = text.size();
    *line = text.substr(pos, end - pos);
    if (!line->empty() && line->back() == '\r') line->remove_suffix(1);
    pos = end + 1;
    ++number;
    return true;
  }
};

std::vector<absl::string_view> Words(absl::string_view line) {
  return absl::StrSplit(line, absl::ByAnyChar(" \t,"), absl::SkipEmpty());
}

absl::Status LineError(absl::string_view name, int line, absl::string_view what) {
  return absl::InvalidArgumentError(absl::StrCat(name, ":", line, ": ", what));
}

// --- PLY ---------------------------------------------------------------------------------------

struct PlyProperty {
  Slot slot = kNone;
  Type type;
  std::optional<Type> list_count;  // a list property: the count's type (`type` is the items')
};

struct PlyElement {
  std::string name;
  int64_t count = 0;
  std::vector<PlyProperty> properties;
};

absl::StatusOr<PointCloud> ReadPly(absl::string_view bytes, absl::string_view name) {
  Lines lines{bytes};
  absl::string_view line;
  if (!lines.Next(&line) || absl::StripAsciiWhitespace(line) != "ply") {
    return LineError(name, 1, "not a PLY file (it does not begin with 'ply')");
  }
  enum { kAscii, kLittle, kBig } format = kAscii;
  bool have_format = false;
  std::vector<PlyElement> elements;
  while (true) {
    if (!lines.Next(&line)) return LineError(name, lines.number, "the header has no end_header");
    std::vector<absl::string_view> w = Words(line);
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "end_header") break;
    if (w[0] == "format") {
      if (w.size() != 3) return LineError(name, lines.number, "expected 'format TYPE 1.0'");
      if (w[1] == "ascii") {
        format = kAscii;
      } else if (w[1] == "binary_little_endian") {
        format = kLittle;
      } else if (w[1] == "binary_big_endian") {
        format = kBig;
      } else {
        return LineError(name, lines.number, absl::StrCat("unknown PLY format '", w[1], "'"));
      }
      have_format = true;
    } else if (w[0] == "element") {
      int64_t count = 0;
      if (w.size() != 3 || !absl::SimpleAtoi(w[2], &count) || count < 0) {
        return LineError(name, lines.number, "expected 'element NAME COUNT'");
      }
      elements.push_back({std::string(w[1]), count, {}});
    } else if (w[0] == "property") {
      if (elements.empty()) return LineError(name, lines.number, "a property before any element");
      PlyProperty p;
      if (w.size() == 5 && w[1] == "list") {
        auto count = PlyType(w[2]);
        auto item = PlyType(w[3]);
        if (!count || !item || count->is_float) {
          return LineError(name, lines.number, "expected 'property list COUNT_TYPE TYPE NAME'");
        }
        p.list_count = *count;
        p.type = *item;
      } else if (w.size() == 3) {
        auto t = PlyType(w[1]);
        if (!t) return LineError(name, lines.number, absl::StrCat("unknown type '", w[1], "'"));
        p.type = *t;
        if (elements.back().name == "vertex") p.slot = SlotOf(w[2]);
      } else {
        return LineError(name, lines.number, "expected 'property TYPE NAME'");
      }
      elements.back().properties.push_back(p);
    } else {
      return LineError(name, lines.number, absl::StrCat("unknown header line '", w[0], "'"));
    }
  }
  if (!have_format) return LineError(name, lines.number, "the header has no format line");
  Builder builder;
  const PlyElement* vertex = nullptr;
  for (const PlyElement& e : elements) {
    if (e.name != "vertex") continue;
    vertex = &e;
    for (const PlyProperty& p : e.properties) {
      if (p.slot != kNone && !p.list_count) builder.has[p.slot] = true;
    }
  }
  if (vertex == nullptr) return absl::InvalidArgumentError(absl::StrCat(name, ": no vertex element"));
  if (auto s = builder.Start(name, true); !s.ok()) return s;
  std::size_t offset = lines.pos;
  for (const PlyElement& e : elements) {
    for (int64_t i = 0; i < e.count; ++i) {
      double v[kNone] = {};
      if (format == kAscii) {
        if (!lines.Next(&line)) {
          return LineError(name, lines.number,
                           absl::StrCat("the file ends in element '", e.name, "' ", i, " of ",
                                        e.count));
        }
        std::vector<absl::string_view> w = Words(line);
        std::size_t k = 0;
        for (const PlyProperty& p : e.properties) {
          std::size_t n = 1;
          if (p.list_count) {
            int64_t count = 0;
            if (k >= w.size() || !absl::SimpleAtoi(w[k], &count) || count < 0) {
              return LineError(name, lines.number, "a list without its count");
            }
            ++k;
            n = static_cast<std::size_t>(count);
          }
          for (std::size_t j = 0; j < n; ++j, ++k) {
            double d = 0;
            if (k >= w.size() || !absl::SimpleAtod(w[k], &d)) {
              return LineError(name, lines.number,
                               absl::StrCat("expected ", e.properties.size(), " numbers"));
            }
            if (!p.list_count && p.slot != kNone) v[p.slot] = d;
          }
        }
      } else {
        for (const PlyProperty& p : e.properties) {
          std::size_t n = 1;
          if (p.list_count) {
            if (offset + p.list_count->size > bytes.size()) {
              return absl::InvalidArgumentError(
                  absl::StrCat(name, ": the file ends at byte ", bytes.size(), " in element '",
                               e.name, "' ", i, " of ", e.count));
            }
            const double count = Decode(bytes.data() + offset, *p.list_count, format == kBig);
            if (count < 0) {
              return absl::InvalidArgumentError(absl::StrCat(
                  name, ": byte ", offset, ": a list of ", count, " items in element '", e.name,
                  "' ", i));
            }
            n = static_cast<std::size_t>(count);
            offset += p.list_count->size;
          }
          if (offset + n * p.type.size > bytes.size()) {
            return absl::InvalidArgumentError(
                absl::StrCat(name, ": the file ends at byte ", bytes.size(), " in element '",
                             e.name, "' ", i, " of ", e.count));
          }
          if (!p.list_count && p.slot != kNone) {
            v[p.slot] = Decode(bytes.data() + offset, p.type, format == kBig);
          }
          offset += n * p.type.size;
        }
      }
      if (&e == vertex) builder.Add(v);
    }
  }
  // What the header said is all there is: more means it lied about the counts.
  if (format != kAscii && offset != bytes.size()) {
    return absl::InvalidArgumentError(absl::StrCat(
        name, ": ", bytes.size() - offset, " bytes after the elements the header declares"));
  }
  if (format == kAscii) {
    while (lines.Next(&line)) {
      if (!absl::StripAsciiWhitespace(line).empty()) {
        return LineError(name, lines.number, "more lines than the header's element counts");
      }
    }
  }
  return std::move(builder.cloud);
}

// --- PCD ---------------------------------------------------------------------------------------

absl::StatusOr<PointCloud> ReadPcd(absl::string_view bytes, absl::string_view name) {
  Lines lines{bytes};
  absl::string_view line;
  std::vector<std::string> fields;
  std::vector<int> sizes, counts;
  std::vector<char> types;
  int64_t points = -1;
  std::string data;
  while (data.empty()) {
    if (!lines.Next(&line)) return LineError(name, lines.number, "the header has no DATA line");
    std::vector<absl::string_view> w = Words(line);
    if (w.empty() || w[0][0] == '#') continue;
    const std::string key = absl::AsciiStrToUpper(w[0]);
    auto numbers = [&](std::vector<int>* out) -> absl::Status {
      for (std::size_t i = 1; i < w.size(); ++i) {
        int n = 0;
        if (!absl::SimpleAtoi(w[i], &n) || n < 1) {
          return LineError(name, lines.number, absl::StrCat("'", w[i], "' is not a count"));
        }
        out->push_back(n);
      }
      return absl::OkStatus();
    };
    if (key == "FIELDS") {
      for (std::size_t i = 1; i < w.size(); ++i) fields.emplace_back(w[i]);
    } else if (key == "SIZE") {
      if (auto s = numbers(&sizes); !s.ok()) return s;
    } else if (key == "COUNT") {
      if (auto s = numbers(&counts); !s.ok()) return s;
    } else if (key == "TYPE") {
      for (std::size_t i = 1; i < w.size(); ++i) types.push_back(w[i][0]);
    } else if (key == "POINTS") {
      if (w.size() != 2 || !absl::SimpleAtoi(w[1], &points) || points < 0) {
        return LineError(name, lines.number, "expected 'POINTS N'");
      }
    } else if (key == "DATA") {
      if (w.size() != 2) return LineError(name, lines.number, "expected 'DATA ascii|binary'");
      data = absl::AsciiStrToLower(w[1]);
      if (data != "ascii" && data != "binary") {
        return LineError(name, lines.number,
                         absl::StrCat("DATA ", w[1], " is not supported (ascii or binary)"));
      }
    }  // VERSION, WIDTH, HEIGHT, VIEWPOINT: not needed
  }
  if (counts.empty()) counts.assign(fields.size(), 1);
  if (fields.empty() || sizes.size() != fields.size() || types.size() != fields.size() ||
      counts.size() != fields.size()) {
    return LineError(name, lines.number,
                     "FIELDS, SIZE, TYPE and COUNT must name as many fields each");
  }
  if (points < 0) return LineError(name, lines.number, "the header has no POINTS line");
  Builder builder;
  std::vector<Type> field_types;
  for (std::size_t f = 0; f < fields.size(); ++f) {
    const char t = static_cast<char>(absl::ascii_toupper(types[f]));
    if ((t != 'F' && t != 'I' && t != 'U') || (t == 'F' && sizes[f] != 4 && sizes[f] != 8) ||
        (sizes[f] != 1 && sizes[f] != 2 && sizes[f] != 4 && sizes[f] != 8)) {
      return absl::InvalidArgumentError(
          absl::StrCat(name, ": field '", fields[f], "' has type ", std::string(1, types[f]), sizes[f]));
    }
    field_types.push_back({sizes[f], t == 'F', t != 'U'});
    if (counts[f] == 1 && SlotOf(fields[f]) != kNone) builder.has[SlotOf(fields[f])] = true;
  }
  if (auto s = builder.Start(name, true); !s.ok()) return s;
  std::size_t offset = lines.pos;
  for (int64_t i = 0; i < points; ++i) {
    double v[kNone] = {};
    if (data == "ascii") {
      if (!lines.Next(&line)) {
        return LineError(name, lines.number, absl::StrCat("the file ends at point ", i, " of ",
                                                          points));
      }
      std::vector<absl::string_view> w = Words(line);
      std::size_t k = 0;
      for (std::size_t f = 0; f < fields.size(); ++f) {
        for (int c = 0; c < counts[f]; ++c, ++k) {
          double d = 0;
          if (k >= w.size()) return LineError(name, lines.number, "too few values");
          if (!absl::SimpleAtod(w[k], &d)) {
            const std::string lower = absl::AsciiStrToLower(w[k]);
            if (lower != "nan") {
              return LineError(name, lines.number, absl::StrCat("'", w[k], "' is not a number"));
            }
            d = std::numeric_limits<double>::quiet_NaN();
          }
          if (counts[f] == 1 && SlotOf(fields[f]) != kNone) v[SlotOf(fields[f])] = d;
        }
      }
    } else {
      for (std::size_t f = 0; f < fields.size(); ++f) {
        const std::size_t n = static_cast<std::size_t>(sizes[f]) * counts[f];
        if (offset + n > bytes.size()) {
          return absl::InvalidArgumentError(absl::StrCat(
              name, ": the file ends at byte ", bytes.size(), " in point ", i, " of ", points));
        }
        if (counts[f] == 1 && SlotOf(fields[f]) != kNone) {
          v[SlotOf(fields[f])] = Decode(bytes.data() + offset, field_types[f], false);
        }
        offset += n;
      }
    }
    // Organised clouds mark missing points with NaN: they are no points.
    if (std::isnan(v[kX]) || std::isnan(v[kY]) || std::isnan(v[kZ])) continue;
    builder.Add(v);
  }
  if (data == "binary" && offset != bytes.size()) {
    return absl::InvalidArgumentError(absl::StrCat(
        name, ": ", bytes.size() - offset, " bytes after the POINTS the header declares"));
  }
  if (data == "ascii") {
    while (lines.Next(&line)) {
      if (!absl::StripAsciiWhitespace(line).empty()) {
        return LineError(name, lines.number, "more points than the header's POINTS");
      }
    }
  }
  return std::move(builder.cloud);
}

// --- XYZ ---------------------------------------------------------------------------------------

absl::StatusOr<PointCloud> ReadXyz(absl::string_view bytes, absl::string_view name) {
  Lines lines{bytes};
  absl::string_view line;
  PointCloud cloud;
  std::optional<std::size_t> columns;
  while (lines.Next(&line)) {
    const std::size_t hash = line.find('#');
    if (hash != absl::string_view::npos) line = line.substr(0, hash);
    std::vector<absl::string_view> w = Words(line);
    if (w.empty()) continue;
    if (w.size() != 3 && w.size() != 6) {
      return LineError(name, lines.number, absl::StrCat("expected 'x y z' or 'x y z nx ny nz', ",
                                                        "not ", w.size(), " values"));
    }
    if (columns && *columns != w.size()) {
      return LineError(name, lines.number, absl::StrCat(w.size(), " values after lines of ",
                                                        *columns));
    }
    columns = w.size();
    for (std::size_t i = 0; i < w.size(); ++i) {
      double d = 0;
      if (!absl::SimpleAtod(w[i], &d)) {
        return LineError(name, lines.number, absl::StrCat("'", w[i], "' is not a number"));
      }
      (i < 3 ? cloud.xyz : cloud.normals).push_back(static_cast<float>(d));
    }
  }
  return cloud;
}

void AppendRaw(std::string* out, const void* p, std::size_t n) {
  out->append(static_cast<const char*>(p), n);
}

}  // namespace

absl::StatusOr<CloudFormat> CloudFormatOf(const std::string& path, const std::string& named) {
  std::string f = absl::AsciiStrToLower(named);
  if (f.empty()) {
    const std::size_t dot = path.rfind('.');
    if (dot != std::string::npos) f = absl::AsciiStrToLower(path.substr(dot + 1));
  }
  if (f == "ply") return CloudFormat::kPly;
  if (f == "pcd") return CloudFormat::kPcd;
  if (f == "xyz" || f == "txt") return CloudFormat::kXyz;
  return absl::InvalidArgumentError(absl::StrCat(
      "cannot tell the format of '", path, "': name it with --format ply|pcd|xyz"));
}

absl::StatusOr<PointCloud> ReadCloud(absl::string_view bytes, CloudFormat format,
                                     absl::string_view name) {
  switch (format) {
    case CloudFormat::kPly:
      return ReadPly(bytes, name);
    case CloudFormat::kPcd:
      return ReadPcd(bytes, name);
    case CloudFormat::kXyz:
      return ReadXyz(bytes, name);
  }
  return absl::InvalidArgumentError("unknown format");
}

std::string WriteCloud(const PointCloud& c, CloudFormat format, bool ascii) {
  static_assert(std::endian::native == std::endian::little, "binary output is little-endian");
  const std::size_t n = c.size();
  const bool normals = c.normals.size() == 3 * n && n > 0;
  const bool intensity = c.intensity.size() == n && n > 0;
  const bool labels = c.labels.size() == n && n > 0;
  std::string out;
  auto number = [&](float v) {  // the shortest text that reads back as the same float
    char buf[32];
    auto [end, ec] = std::to_chars(buf, buf + sizeof(buf), v);
    out.append(buf, ec == std::errc() ? end : buf);
  };
  auto row = [&](std::size_t i, char sep) {
    for (int k = 0; k < 3; ++k) {
      if (k) out += sep;
      number(c.xyz[3 * i + k]);
    }
    if (normals) {
      for (int k = 0; k < 3; ++k) {
        out += sep;
        number(c.normals[3 * i + k]);
      }
    }
    if (format == CloudFormat::kXyz) return;
    if (intensity) {
      out += sep;
      number(c.intensity[i]);
    }
    if (labels) absl::StrAppend(&out, std::string(1, sep), c.labels[i]);
  };
  auto binary = [&](std::size_t i) {
    AppendRaw(&out, &c.xyz[3 * i], 12);
    if (normals) AppendRaw(&out, &c.normals[3 * i], 12);
    if (intensity) AppendRaw(&out, &c.intensity[i], 4);
    if (labels) AppendRaw(&out, &c.labels[i], 4);
  };
  switch (format) {
    case CloudFormat::kXyz:
      for (std::size_t i = 0; i < n; ++i) {
        row(i, ' ');
        out += '\n';
      }
      return out;
    case CloudFormat::kPly:
      absl::StrAppend(&out, "ply\nformat ", ascii ? "ascii" : "binary_little_endian",
                      " 1.0\ncomment written by qstrr\nelement vertex ", n,
                      "\nproperty float x\nproperty float y\nproperty float z\n");
      if (normals) out += "property float nx\nproperty float ny\nproperty float nz\n";
      if (intensity) out += "property float intensity\n";
      if (labels) out += "property uint label\n";
      out += "end_header\n";
      break;
    case CloudFormat::kPcd: {
      std::string fields = "x y z", sizes = "4 4 4", types = "F F F";
      if (normals) {
        fields += " normal_x normal_y normal_z";
        sizes += " 4 4 4";
        types += " F F F";
      }
      if (intensity) {
        fields += " intensity";
        sizes += " 4";
        types += " F";
      }
      if (labels) {
        fields += " label";
        sizes += " 4";
        types += " U";
      }
      const int k = 3 + (normals ? 3 : 0) + (intensity ? 1 : 0) + (labels ? 1 : 0);
      std::string count;
      for (int i = 0; i < k; ++i) count += i ? " 1" : "1";
      absl::StrAppend(&out, "# .PCD v0.7 - written by qstrr\nVERSION 0.7\nFIELDS ", fields,
                      "\nSIZE ", sizes, "\nTYPE ", types, "\nCOUNT ", count, "\nWIDTH ", n,
                      "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS ", n, "\nDATA ",
                      ascii ? "ascii" : "binary", "\n");
      break;
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (ascii) {
      row(i, ' ');
      out += '\n';
    } else {
      binary(i);
    }
  }
  return out;
}

}  // namespace qstrr::cli
