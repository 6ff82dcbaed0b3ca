// The CCTV evaluation of entities in the knowledge base (evaluation.h).
#include "reasoner/cctv/evaluation.h"

#include <algorithm>
#include <optional>
#include <variant>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "ontology/validate.h"
#include "reasoner/cctv/coverage.h"
#include "geometry/shapes.h"
#include "geometry/visibility.h"
#include "reasoner/cctv/dori.h"
#include "reasoner/cctv/placement.h"
#include "reasoner/shape_solid.h"

namespace qstrr::reasoner::cctv {

namespace {

// The entity's solid and its motion around [begin, end] (KnowledgeBase::MotionOf).
struct Moving {
  std::string id;
  geometry::Solid solid;
  KnowledgeBase::Motion motion;
  std::optional<Eigen::Vector3d> apex;  // a camera's optical centre, in the entity's frame
};

// With `level`, a camera's range space as its zone at that DORI level: nullopt when the
// camera reaches the level nowhere.
absl::StatusOr<std::optional<Moving>> LoadMoving(KnowledgeBase* kb, const std::string& field,
                                                 const std::string& id, ontology::TimeNs begin,
                                                 ontology::TimeNs end, ontology::ReadOptions read,
                                                 std::optional<DoriLevel> level) {
  auto version = kb->GetEntity(id, end - 1, read);
  if (!version.ok()) return ontology::WithField(field, version.status());
  ontology::Shape shape = version->entity.shape;
  if (level) {
    const auto* camera = std::get_if<ontology::FrustumShape>(&shape);
    if (camera == nullptr) {
      return absl::InvalidArgumentError(absl::StrCat(
          field, ": '", id, "' is not a camera's frustum: its ", DoriName(*level),
          " zone is not known"));
    }
    auto zone = DoriZone(*camera, *level);
    if (!zone.ok()) {
      return absl::InvalidArgumentError(
          absl::StrCat(field, ": '", id, "': ", zone.status().message()));
    }
    if (!*zone) return std::optional<Moving>();
    shape = **zone;
  }
  std::optional<Eigen::Vector3d> apex;
  if (const auto* camera = std::get_if<ontology::FrustumShape>(&shape)) {
    apex = Eigen::Vector3d(camera->apex.position.x, camera->apex.position.y,
                           camera->apex.position.z);
  }
  auto solid = ToSolid(shape);
  if (!solid.ok()) return ontology::WithField(field, solid.status());
  if (!*solid) {
    return absl::InvalidArgumentError(
        absl::StrCat(field, ": entity '", id, "' has no shape to see or be seen with"));
  }
  auto motion = kb->MotionOf(id, begin, end, read);
  if (!motion.ok()) return ontology::WithField(field, motion.status());
  return std::optional<Moving>(Moving{id, **std::move(solid), *std::move(motion), apex});
}

absl::StatusOr<Moving> LoadMoving(KnowledgeBase* kb, const std::string& field,
                                  const std::string& id, ontology::TimeNs begin,
                                  ontology::TimeNs end, ontology::ReadOptions read) {
  auto m = LoadMoving(kb, field, id, begin, end, read, std::nullopt);
  if (!m.ok()) return m.status();
  return **std::move(m);
}

}  // namespace

absl::StatusOr<CoverageReport> CoverageEvaluator::Evaluate(
    const std::string& subject, const std::vector<std::string>& range_spaces,
    ontology::TimeNs begin, ontology::TimeNs end, ontology::ReadOptions read,
    const std::string& area, std::optional<DoriLevel> level, bool occlusion) {
  if (end <= begin) {
    return absl::InvalidArgumentError("window: empty (its end is not after its begin)");
  }
  // The subject's buildings over the window (it may move from one to another): a stretch of
  // the window per building, each evaluated with that building's range spaces (only they see
  // what is in it), their spans joined.
  struct Stretch {
    ontology::TimeNs begin, end;
    std::string scope;
  };
  std::vector<Stretch> stretches;
  auto history = kb_->EntityHistory(subject, read);
  if (!history.ok()) return ontology::WithField("subject_id", history.status());
  const auto timeline = kb_->ScopesOverTime(*history);
  for (std::size_t i = 0; i < timeline.size(); ++i) {
    const ontology::TimeNs from = i == 0 ? begin : std::max(begin, timeline[i].first);
    const ontology::TimeNs to =
        i + 1 < timeline.size() ? std::min(end, timeline[i + 1].first) : end;
    if (from < to) stretches.push_back({from, to, timeline[i].second});
  }
  if (stretches.empty()) stretches.push_back({begin, end, {}});  // LoadMoving says what is wrong
  auto name = [](const std::string& s) {
    return s.empty() ? std::string("the default building") : absl::StrCat("building '", s, "'");
  };
  auto scope_at = [&](const std::string& id, ontology::TimeNs t) -> absl::StatusOr<std::string> {
    auto v = kb_->GetEntity(id, t, read);
    if (!v.ok()) return v.status();
    return kb_->ScopeOf(v->entity);
  };
  // The building of `id` when it is in none of the subject's during the window, said as "'id'
  // is in building 'x', the subject 's' in building 'y'"; nullopt when it shares one (or is
  // unknown: LoadMoving below says what is missing).
  auto apart = [&](const std::string& id) -> std::optional<std::string> {
    std::string other;
    for (const Stretch& st : stretches) {
      auto s = scope_at(id, st.end - 1);
      if (!s.ok() || *s == st.scope) return std::nullopt;
      other = *s;
    }
    return absl::StrCat("'", id, "' is in ", name(other), ", the subject '", subject, "' in ",
                        name(stretches.back().scope),
                        stretches.size() > 1 ? " (and others during the window)" : "");
  };
  for (std::size_t i = 0; i < range_spaces.size(); ++i) {
    if (auto why = apart(range_spaces[i])) {
      return absl::InvalidArgumentError(
          absl::StrCat("range_space_ids[", i, "]: ", *why,
                       ": only range spaces of one building see what is in it"));
    }
  }
  if (!area.empty()) {
    if (auto why = apart(area)) {
      return absl::InvalidArgumentError(absl::StrCat(
          "area_id: ", *why, ": the area watched is of the subject's building"));
    }
  }
  CoverageReport out;
  auto interval = [](const TimeSpan& s) { return ontology::Interval{s.begin, s.end}; };
  // Spans in time order: one that begins where the last ended continues it.
  auto add = [](std::vector<ontology::Interval>* spans, ontology::Interval span) {
    if (!spans->empty() && spans->back().end == span.begin) {
      spans->back().end = span.end;
    } else {
      spans->push_back(span);
    }
  };
  for (const Stretch& st : stretches) {
    auto who = LoadMoving(kb_, "subject_id", subject, st.begin, st.end, read);
    if (!who.ok()) return who.status();
    std::vector<std::string> ids;
    if (range_spaces.empty()) {
      auto all = kb_->EntityIds("RangeSpace", st.end - 1, read, st.scope);
      if (!all.ok()) return all.status();
      ids = *std::move(all);
    } else {
      for (const std::string& id : range_spaces) {
        auto s = scope_at(id, st.end - 1);
        if (!s.ok() || *s == st.scope) ids.push_back(id);
      }
    }
    std::vector<Moving> spaces;
    std::vector<std::string> nowhere;  // cameras that reach the DORI level nowhere
    spaces.reserve(ids.size());
    for (const std::string& id : ids) {
      auto at = std::find(range_spaces.begin(), range_spaces.end(), id);
      const std::string field =
          at == range_spaces.end()
              ? std::string("range space")
              : absl::StrCat("range_space_ids[", at - range_spaces.begin(), "]");
      auto m = LoadMoving(kb_, field, id, st.begin, st.end, read, level);
      if (!m.ok()) return m.status();
      if (*m) {
        spaces.push_back(**std::move(m));
      } else {
        nowhere.push_back(id);
      }
    }
    if (occlusion) {
      // Each camera's view less what the opaque entities hide from its optical centre (as they
      // are at the stretch's end; a camera at rest only).
      auto occluders = Occluders(kb_, st.scope, st.end - 1, read);
      if (!occluders.ok()) return occluders.status();
      std::vector<const geometry::Solid*> blocking;
      for (const Occluder& o : *occluders) blocking.push_back(&o.solid);
      std::vector<Moving> occluded;
      for (Moving& m : spaces) {
        if (!m.apex || m.motion.trajectory().moving() ||
            !IsIdentity(m.motion.trajectory().At(st.begin))) {
          return absl::InvalidArgumentError(absl::StrCat(
              "range space '", m.id, "': ",
              m.apex ? "a camera that moves (or is attached) is not occluded yet"
                     : "not a camera's frustum: its view cannot be occluded"));
        }
        auto visible = geometry::VisibleVolume(m.solid, *m.apex, blocking);
        if (!visible.ok()) {
          return absl::Status(visible.status().code(),
                              absl::StrCat("range space '", m.id, "': ",
                                           visible.status().message()));
        }
        if (!*visible) {
          nowhere.push_back(m.id);  // it sees nothing
          continue;
        }
        m.solid = **std::move(visible);
        occluded.push_back(std::move(m));
      }
      spaces = std::move(occluded);
    }
    std::vector<MovingSolid> views;
    for (const Moving& m : spaces) views.push_back({m.id, &m.solid, &m.motion.trajectory()});
    // The area, when it is of this stretch's building; else the subject is not in it then.
    std::optional<Moving> watched;
    MovingSolid watched_solid;
    if (!area.empty()) {
      auto s = scope_at(area, st.end - 1);
      if (!s.ok() || *s == st.scope) {
        auto m = LoadMoving(kb_, "area_id", area, st.begin, st.end, read);
        if (!m.ok()) return m.status();
        watched = *std::move(m);
        watched_solid = {watched->id, &watched->solid, &watched->motion.trajectory()};
      }
    }
    auto coverage = ComputeCoverage({who->id, &who->solid, &who->motion.trajectory()}, views,
                                    st.begin, st.end, {}, watched ? &watched_solid : nullptr);
    if (!coverage.ok()) return coverage.status();
    if (!area.empty() && !watched) {
      coverage->blind.clear();  // out of the area all along
      coverage->in_area.clear();
    }
    if (!area.empty()) {
      for (const TimeSpan& s : coverage->in_area) add(&out.in_area, interval(s));
    }
    for (const std::string& id : nowhere) coverage->per_range_space.push_back({id, {}});
    for (const auto& seen : coverage->per_range_space) {
      auto it = std::find_if(out.visible.begin(), out.visible.end(),
                             [&](const auto& v) { return v.first == seen.range_space; });
      if (it == out.visible.end()) {
        out.visible.push_back({seen.range_space, {}});
        it = out.visible.end() - 1;
      }
      for (const TimeSpan& s : seen.visible) add(&it->second, interval(s));
    }
    for (const TimeSpan& s : coverage->blind) add(&out.blind, interval(s));
  }
  return out;
}


}  // namespace qstrr::reasoner::cctv
