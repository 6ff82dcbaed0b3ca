#include "clients/cli/scenario.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "absl/container/flat_hash_map.h"
#include "absl/status/status.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "clients/cli/values.h"

namespace qstrr::cli {
namespace {

constexpr double kDegree = M_PI / 180;

// Reads the tokens of one statement, with errors that name the line.
class Line {
 public:
  Line(std::vector<std::string> tokens, std::string where)
      : tokens_(std::move(tokens)), where_(std::move(where)) {}

  absl::Status Error(absl::string_view what) const {
    return absl::InvalidArgumentError(absl::StrCat(where_, ": ", what));
  }
  std::size_t size() const { return tokens_.size(); }
  const std::string& operator[](std::size_t i) const { return tokens_[i]; }

  // Comma-separated numbers, exactly `count` of them (or `count` or `count_or` of them).
  absl::StatusOr<std::vector<double>> Numbers(std::size_t i, std::size_t count,
                                              std::size_t count_or = 0) const {
    std::vector<double> out;
    for (absl::string_view part : absl::StrSplit(tokens_[i], ',')) {
      double v;
      if (!absl::SimpleAtod(part, &v) || !std::isfinite(v)) {
        return Error(absl::StrCat("'", tokens_[i], "' is not a list of numbers"));
      }
      out.push_back(v);
    }
    if (out.size() != count && (count_or == 0 || out.size() != count_or)) {
      return Error(absl::StrCat("'", tokens_[i], "' has ", out.size(), " numbers, expected ", count,
                                count_or ? absl::StrCat(" or ", count_or) : ""));
    }
    return out;
  }
  absl::StatusOr<double> Number(std::size_t i) const {
    auto n = Numbers(i, 1);
    if (!n.ok()) return n.status();
    return (*n)[0];
  }
  // key=value options from token `first` on (unknown keys are errors); the indices of the other
  // tokens go to *positional.
  absl::StatusOr<absl::flat_hash_map<std::string, double>> Options(
      std::size_t first, std::vector<std::string> known,
      std::vector<std::size_t>* positional) const {
    absl::flat_hash_map<std::string, double> out;
    for (std::size_t i = first; i < size(); ++i) {
      const std::size_t eq = tokens_[i].find('=');
      if (eq == std::string::npos) {
        positional->push_back(i);
        continue;
      }
      const std::string key = tokens_[i].substr(0, eq);
      if (std::find(known.begin(), known.end(), key) == known.end()) {
        return Error(absl::StrCat("unknown option '", key, "'"));
      }
      double v;
      if (!absl::SimpleAtod(tokens_[i].substr(eq + 1), &v) || !std::isfinite(v)) {
        return Error(absl::StrCat("option '", key, "' needs a number, not '",
                                  tokens_[i].substr(eq + 1), "'"));
      }
      out[key] = v;
    }
    return out;
  }

 private:
  std::vector<std::string> tokens_;
  std::string where_;

 public:
  const std::string& where() const { return where_; }
};

absl::Status ParseEntity(const Line& line, Scenario* scenario) {
  if (line.size() < 5) return line.Error("expected 'entity CONCEPT ID SHAPE ...'");
  qstrr::v1::Entity e;
  e.set_concept_name(line[1]);
  e.set_id(line[2]);
  qstrr::v1::Shape* shape = e.mutable_shape();
  const std::string& kind = line[3];
  if (kind == "box") {
    if (line.size() != 5) return line.Error("expected 'box MINX,MINY,MINZ,MAXX,MAXY,MAXZ'");
    auto v = line.Numbers(4, 6);
    if (!v.ok()) return v.status();
    auto* b = shape->mutable_box();
    b->mutable_min()->set_x((*v)[0]);
    b->mutable_min()->set_y((*v)[1]);
    b->mutable_min()->set_z((*v)[2]);
    b->mutable_max()->set_x((*v)[3]);
    b->mutable_max()->set_y((*v)[4]);
    b->mutable_max()->set_z((*v)[5]);
  } else if (kind == "prism") {
    if (line.size() < 9) return line.Error("expected 'prism ZMIN ZMAX X,Y X,Y X,Y ...'");
    auto z0 = line.Number(4), z1 = line.Number(5);
    if (!z0.ok()) return z0.status();
    if (!z1.ok()) return z1.status();
    auto* p = shape->mutable_extruded_polygon();
    p->set_z_min(*z0);
    p->set_z_max(*z1);
    auto* ring = p->add_polygons()->mutable_outer();
    for (std::size_t i = 6; i < line.size(); ++i) {
      auto xy = line.Numbers(i, 2);
      if (!xy.ok()) return xy.status();
      ring->add_xy((*xy)[0]);
      ring->add_xy((*xy)[1]);
    }
  } else if (kind == "camera") {
    auto apex = line.Numbers(4, 3);
    if (!apex.ok()) return apex.status();
    std::vector<std::size_t> extra;
    auto o = line.Options(5, {"yaw", "pitch", "hfov", "vfov", "near", "far", "hpx", "vpx"},
                          &extra);
    if (!o.ok()) return o.status();
    if (!extra.empty()) {
      return line.Error(
          "expected 'camera X,Y,Z [yaw= pitch= hfov= vfov= near= far= hpx= vpx=]'");
    }
    auto get = [&](const char* k, double fallback) {
      auto it = o->find(k);
      return it == o->end() ? fallback : it->second;
    };
    const double yaw = get("yaw", 0) * kDegree, pitch = get("pitch", 0) * kDegree;
    auto* f = shape->mutable_frustum();
    f->mutable_apex()->mutable_position()->set_x((*apex)[0]);
    f->mutable_apex()->mutable_position()->set_y((*apex)[1]);
    f->mutable_apex()->mutable_position()->set_z((*apex)[2]);
    // Looking along yaw, pitched down: q = q_yaw * q_pitch (about the camera's own y).
    const double cy = std::cos(yaw / 2), sy = std::sin(yaw / 2);
    const double cp = std::cos(pitch / 2), sp = std::sin(pitch / 2);
    auto* q = f->mutable_apex()->mutable_orientation();
    q->set_w(cy * cp);
    q->set_x(-sy * sp);
    q->set_y(cy * sp);
    q->set_z(sy * cp);
    f->set_horizontal_fov(get("hfov", 60) * kDegree);
    f->set_vertical_fov(get("vfov", 45) * kDegree);
    f->set_near(get("near", 0.2));
    f->set_far(get("far", 10));
    // The sensor's resolution, for DORI zones: whole pixels (the server checks the rest).
    for (const char* k : {"hpx", "vpx"}) {
      const double px = get(k, 0);
      if (px != std::floor(px) || px < 0 || px > 1e9) {
        return line.Error(absl::StrCat("option '", k, "' needs a whole number of pixels, not ",
                                       px));
      }
    }
    f->set_horizontal_pixels(static_cast<uint32_t>(get("hpx", 0)));
    f->set_vertical_pixels(static_cast<uint32_t>(get("vpx", 0)));
  } else {
    return line.Error(absl::StrCat("unknown shape '", kind, "' (box, prism, camera)"));
  }
  scenario->entities.push_back(std::move(e));
  scenario->entity_lines.push_back(line.where());
  return absl::OkStatus();
}

// The samples of a path at `speed` m/s, `rate` a second, from `from` seconds: positions along the
// polyline, facing along the current leg.
absl::Status ParsePath(const Line& line, Scenario* scenario) {
  std::vector<std::size_t> waypoints;
  auto o = line.Options(2, {"speed", "rate", "from"}, &waypoints);
  if (!o.ok()) return o.status();
  if (line.size() < 2 || !o->contains("speed")) {
    return line.Error("expected 'path ID speed=M/S [rate=HZ] [from=S] X,Y X,Y ...'");
  }
  const double speed = o->at("speed");
  const double rate = o->contains("rate") ? o->at("rate") : 2;
  const double from = o->contains("from") ? o->at("from") : 0;
  if (speed <= 0 || rate <= 0) return line.Error("speed and rate must be positive");
  std::vector<std::vector<double>> points;
  for (std::size_t i : waypoints) {
    auto p = line.Numbers(i, 2, 3);
    if (!p.ok()) return p.status();
    if (p->size() == 2) p->push_back(0);
    points.push_back(*p);
  }
  if (points.size() < 2) return line.Error("a path needs at least two waypoints");
  double t = from;
  for (std::size_t k = 1; k < points.size(); ++k) {
    const auto &a = points[k - 1], &b = points[k];
    const double length = std::hypot(b[0] - a[0], b[1] - a[1], b[2] - a[2]);
    if (length == 0) return line.Error(absl::StrCat("waypoints ", k, " and ", k + 1, " coincide"));
    const double yaw = std::atan2(b[1] - a[1], b[0] - a[0]);
    // Counted before anything is allocated: a leg of 1e9 m would otherwise expand to billions
    // of samples (or overflow the int).
    const double wanted = std::max(1.0, std::round(length / speed * rate));
    if (wanted + static_cast<double>(scenario->samples.size()) > kMaxScenarioSamples) {
      return line.Error(
          absl::StrCat("the path expands to more than ", kMaxScenarioSamples, " pose samples (leg ",
                       k, " is ", length, " m at ", speed, " m/s, ", rate,
                       " samples a second); a scenario holds at most ", kMaxScenarioSamples));
    }
    const int steps = static_cast<int>(wanted);
    for (int i = 0; i < steps; ++i) {
      const double f = static_cast<double>(i) / steps;
      scenario->samples.push_back({line[1], t + f * length / speed, a[0] + f * (b[0] - a[0]),
                                   a[1] + f * (b[1] - a[1]), a[2] + f * (b[2] - a[2]), yaw,
                                   line.where()});
    }
    t += length / speed;
    if (k + 1 == points.size()) {
      scenario->samples.push_back({line[1], t, b[0], b[1], b[2], yaw, line.where()});
    }
  }
  return absl::OkStatus();
}

// Moves a shape of ParseEntity's kinds by -d (into a frame whose origin is at d).
void Recentre(const std::vector<double>& d, qstrr::v1::Shape* shape) {
  auto shift = [&](qstrr::v1::Vector3* v) {
    v->set_x(v->x() - d[0]);
    v->set_y(v->y() - d[1]);
    v->set_z(v->z() - d[2]);
  };
  if (shape->has_box()) {
    shift(shape->mutable_box()->mutable_min());
    shift(shape->mutable_box()->mutable_max());
  } else if (shape->has_extruded_polygon()) {
    auto* p = shape->mutable_extruded_polygon();
    p->set_z_min(p->z_min() - d[2]);
    p->set_z_max(p->z_max() - d[2]);
    for (auto& polygon : *p->mutable_polygons()) {
      auto* xy = polygon.mutable_outer()->mutable_xy();
      for (int i = 0; i + 1 < xy->size(); i += 2) {
        xy->Set(i, xy->Get(i) - d[0]);
        xy->Set(i + 1, xy->Get(i + 1) - d[1]);
      }
    }
  } else if (shape->has_frustum()) {
    shift(shape->mutable_frustum()->mutable_apex()->mutable_position());
  }
}

}  // namespace

std::optional<Scenario::Sample> FirstSample(const Scenario& scenario, const std::string& entity) {
  for (const Scenario::Sample& s : scenario.samples) {
    if (s.entity_id == entity) return s;  // samples of an entity are in time order
  }
  return std::nullopt;
}

absl::StatusOr<Scenario> ParseScenario(absl::string_view text, absl::string_view source) {
  Scenario scenario;
  bool started = false;
  absl::flat_hash_map<std::string, double> newest;  // per entity, seconds
  absl::flat_hash_map<std::string, bool> known;
  absl::flat_hash_map<std::string, std::string> joint_of;  // attached entity -> its relation
  absl::flat_hash_map<std::string, double> newest_joint;
  int number = 0;
  for (absl::string_view raw : absl::StrSplit(text, '\n')) {
    ++number;
    if (const std::size_t hash = raw.find('#'); hash != absl::string_view::npos) {
      raw = raw.substr(0, hash);
    }
    std::vector<std::string> tokens =
        absl::StrSplit(raw, absl::ByAnyChar(" \t\r"), absl::SkipEmpty());
    if (tokens.empty()) continue;
    const Line line(tokens, absl::StrCat(source, ":", number));
    const std::string& verb = tokens[0];
    const std::size_t samples_before = scenario.samples.size();
    if (verb == "start") {
      if (tokens.size() != 2) return line.Error("expected 'start TIME'");
      auto t = ParseTime(tokens[1], absl::Now());
      if (!t.ok()) return line.Error(t.status().message());
      scenario.start = *t;
      started = true;
      continue;
    }
    if (!started) return line.Error("the scenario must begin with 'start TIME'");
    if (verb == "entity") {
      if (auto s = ParseEntity(line, &scenario); !s.ok()) return s;
      if (known.contains(scenario.entities.back().id())) {
        return line.Error(absl::StrCat("entity '", scenario.entities.back().id(), "' twice"));
      }
      known[scenario.entities.back().id()] = true;
    } else if (verb == "attach") {
      constexpr const char* kUsage =
          "expected 'attach CHILD PARENT', 'attach CHILD PARENT hinge AX,AY,AZ PX,PY,PZ' or "
          "'attach CHILD PARENT slider AX,AY,AZ'";
      if (tokens.size() != 3 && tokens.size() != 5 && tokens.size() != 6) {
        return line.Error(kUsage);
      }
      for (std::size_t i : {1, 2}) {
        if (!known.contains(tokens[i])) {
          return line.Error(absl::StrCat("unknown entity '", tokens[i],
                                         "' (declare it with 'entity' first)"));
        }
      }
      if (tokens[1] == tokens[2]) return line.Error("an entity cannot be attached to itself");
      if (joint_of.contains(tokens[1])) {
        return line.Error(absl::StrCat("'", tokens[1], "' is attached already"));
      }
      if (newest.contains(tokens[1])) {
        return line.Error(absl::StrCat("'", tokens[1], "' has samples: it cannot be attached"));
      }
      Scenario::Attachment a{tokens[1], tokens[2], "origins_locked", {}, {0, 0, 0}, line.where()};
      if (tokens.size() > 3) {
        if (tokens[3] != "hinge" && tokens[3] != "slider") {
          return line.Error(absl::StrCat("'", tokens[3], "': expected hinge or slider"));
        }
        if ((tokens[3] == "hinge") != (tokens.size() == 6)) return line.Error(kUsage);
        a.relation = tokens[3] == "hinge" ? "free_rotation_around_axis" : "sliding";
        auto axis = line.Numbers(4, 3);
        if (!axis.ok()) return axis.status();
        a.axis = *axis;
        if (tokens.size() == 6) {
          auto pivot = line.Numbers(5, 3);
          if (!pivot.ok()) return pivot.status();
          a.pivot = *pivot;
          for (qstrr::v1::Entity& e : scenario.entities) {
            if (e.id() == a.child) Recentre(a.pivot, e.mutable_shape());
          }
        }
      }
      joint_of[a.child] = a.relation;
      scenario.attachments.push_back(std::move(a));
    } else if (verb == "joint") {
      if (tokens.size() != 4) return line.Error("expected 'joint ID SECONDS VALUE'");
      auto it = joint_of.find(tokens[1]);
      if (it == joint_of.end() || it->second == "origins_locked") {
        return line.Error(absl::StrCat("'", tokens[1], "' is not attached by a hinge or a slider"));
      }
      auto t = line.Number(2);
      if (!t.ok()) return t.status();
      auto v = line.Number(3);
      if (!v.ok()) return v.status();
      if (auto n = newest_joint.find(tokens[1]); n != newest_joint.end() && *t <= n->second) {
        return line.Error(absl::StrCat("joint value of '", tokens[1], "' at ", *t,
                                       " s is not after its previous one at ", n->second, " s"));
      }
      newest_joint[tokens[1]] = *t;
      const double value = it->second == "sliding" ? *v : *v * kDegree;
      scenario.joints.push_back({tokens[1], *t, value, line.where()});
      scenario.end = std::max(scenario.end, *t);
    } else if (verb == "path" || verb == "pose") {
      if (tokens.size() < 2 || !known.contains(tokens[1])) {
        return line.Error(absl::StrCat("unknown entity '", tokens.size() < 2 ? "" : tokens[1],
                                       "' (declare it with 'entity' first)"));
      }
      if (joint_of.contains(tokens[1])) {
        return line.Error(absl::StrCat("'", tokens[1], "' is attached: it moves with its parent"));
      }
      if (verb == "path") {
        if (auto s = ParsePath(line, &scenario); !s.ok()) return s;
      } else {
        if (tokens.size() < 4) return line.Error("expected 'pose ID SECONDS X,Y,Z [yaw=DEG]'");
        if (scenario.samples.size() >= kMaxScenarioSamples) {
          return line.Error(absl::StrCat("more than ", kMaxScenarioSamples,
                                         " pose samples; a scenario holds at most ",
                                         kMaxScenarioSamples));
        }
        auto t = line.Number(2);
        if (!t.ok()) return t.status();
        auto p = line.Numbers(3, 3);
        if (!p.ok()) return p.status();
        std::vector<std::size_t> extra;
        auto o = line.Options(4, {"yaw"}, &extra);
        if (!o.ok()) return o.status();
        if (!extra.empty()) return line.Error("expected 'pose ID SECONDS X,Y,Z [yaw=DEG]'");
        const double yaw = o->contains("yaw") ? o->at("yaw") * kDegree : 0;
        scenario.samples.push_back({tokens[1], *t, (*p)[0], (*p)[1], (*p)[2], yaw, line.where()});
      }
      for (std::size_t i = samples_before; i < scenario.samples.size(); ++i) {
        const Scenario::Sample& s = scenario.samples[i];
        auto it = newest.find(s.entity_id);
        if (it != newest.end() && s.t <= it->second) {
          return line.Error(absl::StrCat("entity '", s.entity_id, "' at ", s.t,
                                         " s is not after its previous sample at ", it->second,
                                         " s"));
        }
        newest[s.entity_id] = s.t;
        scenario.end = std::max(scenario.end, s.t);
      }
    } else if (verb == "coverage") {
      // coverage SUBJECT [RANGE_SPACE ...] [in AREA] [at LEVEL]
      std::vector<std::string> names(tokens.begin() + 1, tokens.end());
      std::string area, level;
      if (names.size() >= 2 && names[names.size() - 2] == "at") {
        level = names.back();
        names.resize(names.size() - 2);
        if (auto known = ParseDoriLevel(level); !known.ok()) {
          return line.Error(known.status().message());
        }
      }
      if (names.size() >= 2 && names[names.size() - 2] == "in") {
        area = names.back();
        names.resize(names.size() - 2);
      }
      if (names.empty() || std::find(names.begin(), names.end(), "in") != names.end() ||
          std::find(names.begin(), names.end(), "at") != names.end()) {
        return line.Error("expected 'coverage SUBJECT [RANGE_SPACE ...] [in AREA] [at LEVEL]'");
      }
      for (const std::string& n : names) {
        if (!known.contains(n)) return line.Error(absl::StrCat("unknown entity '", n, "'"));
      }
      if (!area.empty() && !known.contains(area)) {
        return line.Error(absl::StrCat("unknown entity '", area, "'"));
      }
      scenario.coverage.push_back(
          {names[0], {names.begin() + 1, names.end()}, area, level, line.where()});
    } else if (verb == "floor") {
      // floor AREA [height H] [at LEVEL]
      Scenario::FloorQuery q;
      q.where = line.where();
      const char* usage = "expected 'floor AREA [height H] [at LEVEL]'";
      if (tokens.size() < 2) return line.Error(usage);
      q.area = tokens[1];
      if (!known.contains(q.area)) return line.Error(absl::StrCat("unknown entity '", q.area, "'"));
      for (std::size_t k = 2; k < tokens.size(); k += 2) {
        if (k + 1 >= tokens.size()) return line.Error(usage);
        if (tokens[k] == "height" && !q.height) {
          auto h = ParseDouble(tokens[k + 1]);
          if (!h.ok() || !(*h > 0)) {
            return line.Error(absl::StrCat("height: '", tokens[k + 1],
                                           "' is not a positive number of metres"));
          }
          q.height = *h;
        } else if (tokens[k] == "at" && q.level.empty()) {
          q.level = tokens[k + 1];
          if (auto known = ParseDoriLevel(q.level); !known.ok()) {
            return line.Error(known.status().message());
          }
        } else {
          return line.Error(usage);
        }
      }
      scenario.floors.push_back(std::move(q));
    } else {
      return line.Error(
          absl::StrCat("unknown statement '", verb,
                       "' (start, entity, attach, path, pose, joint, coverage, floor)"));
    }
  }
  if (!started) {
    return absl::InvalidArgumentError(absl::StrCat(source, ": no 'start TIME' statement"));
  }
  return scenario;
}

}  // namespace qstrr::cli
