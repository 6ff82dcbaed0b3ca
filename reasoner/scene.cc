#include "reasoner/scene.h"

#include <algorithm>
#include <utility>

#include "absl/container/flat_hash_set.h"
#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "geometry/relate.h"
#include "reasoner/axioms.h"
#include "reasoner/shape_solid.h"

namespace qstrr::reasoner {
namespace {

using ontology::RelationAssertion;
using ontology::TimeNs;

geometry::Aabb WorldBounds(const geometry::Aabb& local, const geometry::Pose& pose) {
  geometry::Aabb out;
  for (int c = 0; c < 8; ++c) {
    out.Extend(pose * Eigen::Vector3d(c & 1 ? local.max.x() : local.min.x(),
                                      c & 2 ? local.max.y() : local.min.y(),
                                      c & 4 ? local.max.z() : local.min.z()));
  }
  return out;
}

std::string Text(const RelationAssertion& a) {
  return absl::StrCat("assertion '", a.id, "' (", a.subject_id, " ", a.relation, " ", a.object_id,
                      ")");
}

std::string Text(const TopologicalRelation& r) {
  return absl::StrCat("the measured relation ", r.subject, " ",
                      geometry::Rcc8Name(r.relations.relations().front()), " ", r.object);
}

}  // namespace

absl::StatusOr<std::unique_ptr<Scene>> Scene::Load(KnowledgeBase* kb,
                                                   const ReasoningContext& context) {
  std::unique_ptr<Scene> scene(new Scene(kb, context));
  auto ontology = kb->GetOntology(context.read);
  if (!ontology.ok()) return ontology.status();
  scene->ontology_ = *std::move(ontology);
  const TimeNs t = context.valid_time;
  ontology::RelationQuery query;
  query.window = {t, t == ontology::kTimeMax ? t : t + 1};
  query.read = context.read;
  query.limit = 1000;
  while (true) {
    auto page = kb->ListRelations(query);
    if (!page.ok()) return page.status();
    for (RelationAssertion& a : page->assertions) {
      if (a.valid.Contains(t)) scene->assertions_.push_back(std::move(a));
    }
    if (page->next_after_id.empty()) break;
    query.after_id = page->next_after_id;
  }
  std::stable_sort(scene->assertions_.begin(), scene->assertions_.end(),
                   [](const RelationAssertion& a, const RelationAssertion& b) {
                     return a.record.record_time < b.record.record_time;
                   });
  for (const RelationAssertion& a : scene->assertions_) {
    const ontology::RelationType* type = scene->ontology_.FindRelationType(a.relation);
    if (type == nullptr || type->family != ontology::RelationFamily::kTopological) continue;
    auto allowed = NamedRcc8Set(scene->ontology_, a.relation);
    if (!allowed.ok()) continue;  // a topological type that no base relation specialises
    scene->requirements_.push_back({&a, *allowed});
  }
  return scene;
}

absl::StatusOr<const PlacedEntity*> Scene::Entity(const std::string& id, bool require_exists) {
  auto it = entities_.find(id);
  if (it == entities_.end()) {
    auto version = kb_->GetEntity(id, context_.valid_time, context_.read);
    auto placed = std::make_unique<PlacedEntity>();
    placed->id = id;
    if (version.ok()) {
      placed->exists = true;
      placed->concept_name = version->entity.concept_name;
      auto solid = ToSolid(version->entity.shape);
      if (solid.ok()) placed->solid = *std::move(solid);
    } else if (version.status().code() != absl::StatusCode::kNotFound) {
      return version.status();
    }
    if (placed->solid) {
      auto pose = kb_->GetPose(id, context_.valid_time, context_.read);
      if (pose.ok()) {
        placed->placed = true;
        placed->pose = ToGeometryPose(pose->sample.pose);
        placed->frame = pose->sample.frame_id;
      } else if (pose.status().code() == absl::StatusCode::kOutOfRange) {
        // No sample at or before t: static when it has no samples at all, else not yet there.
        ontology::PoseQuery samples{.entity_id = id, .read = context_.read, .limit = 1};
        auto page = kb_->ListPoses(samples);
        if (!page.ok()) return page.status();
        placed->placed = page->samples.empty();
      } else if (pose.status().code() != absl::StatusCode::kFailedPrecondition) {
        return pose.status();
      }
      if (placed->placed) placed->world_bounds = WorldBounds(placed->solid->bounds(), placed->pose);
    }
    it = entities_.emplace(id, std::move(placed)).first;
  }
  if (require_exists && !it->second->exists) {
    return absl::NotFoundError(absl::StrCat("entity '", id, "' does not exist at ",
                                            ontology::FormatTime(context_.valid_time)));
  }
  return it->second.get();
}

absl::StatusOr<std::vector<const PlacedEntity*>> Scene::Entities(const std::string& concept_name) {
  ontology::EntityQuery query;
  if (!concept_name.empty()) query.concepts.push_back(concept_name);
  query.valid_time = context_.valid_time;
  query.read = context_.read;
  query.limit = 1000;
  query.without_shapes = true;  // the shapes are read once per entity by Entity()
  std::vector<const PlacedEntity*> out;
  while (true) {
    auto page = kb_->ListEntities(query);
    if (!page.ok()) return page.status();
    for (const ontology::EntityVersion& v : page->entities) {
      auto e = Entity(v.entity.id);
      if (!e.ok()) return e.status();
      out.push_back(*e);
    }
    if (page->next_after_id.empty()) break;
    query.after_id = page->next_after_id;
  }
  return out;
}

std::vector<std::string> Scene::RequirementEntities() const {
  std::vector<std::string> ids;
  absl::flat_hash_set<std::string> seen;
  for (const Requirement& r : requirements_) {
    for (const std::string* id : {&r.assertion->subject_id, &r.assertion->object_id}) {
      if (seen.insert(*id).second) ids.push_back(*id);
    }
  }
  return ids;
}

absl::StatusOr<std::optional<Rcc8>> Scene::Measured(const PlacedEntity& a, const PlacedEntity& b) {
  if (!a.measured() || !b.measured()) return std::nullopt;
  if (!a.frame.empty() && !b.frame.empty() && a.frame != b.frame) return std::nullopt;
  const double tol = context_.tolerance;
  const Eigen::Vector3d margin = Eigen::Vector3d::Constant(tol);
  if ((a.world_bounds.min.array() > (b.world_bounds.max + margin).array()).any() ||
      (b.world_bounds.min.array() > (a.world_bounds.max + margin).array()).any()) {
    return Rcc8::kDC;
  }
  auto r = geometry::Relate(*a.solid, a.pose, *b.solid, b.pose, {.tolerance = tol});
  if (r.ok()) return *r;
  // A pair geometry cannot decide exactly (docs/rcc8.md) is left to reasoning.
  if (r.status().code() == absl::StatusCode::kUnimplemented) return std::nullopt;
  return absl::Status(r.status().code(), absl::StrCat("relating '", a.id, "' to '", b.id,
                                                      "': ", r.status().message()));
}

absl::StatusOr<Scene::Network> Scene::MeasuredNetwork(const std::vector<std::string>& ids) {
  Network n;
  for (const std::string& id : ids) {
    if (n.net.Find(id)) continue;
    if (n.net.size() == SpatialReasoner::kMaxVariables) {
      return absl::ResourceExhaustedError(
          absl::StrCat("the question involves more than ", SpatialReasoner::kMaxVariables,
                       " entities; narrow it (fewer entity_ids, a more specific concept)"));
    }
    auto e = Entity(id);
    if (!e.ok()) return e.status();
    n.net.Variable(id);
    n.vars.push_back(*e);
  }
  for (int i = 0; i < n.net.size(); ++i) {
    for (int j = i + 1; j < n.net.size(); ++j) {
      auto r = Measured(*n.vars[i], *n.vars[j]);
      if (!r.ok()) return r.status();
      if (!*r) continue;
      n.net.Set(i, j, **r);
      n.measured.emplace_back(n.vars[i]->id, n.vars[j]->id, **r, Basis::kMeasured);
      n.measured_pairs.insert({i, j});
    }
  }
  for (int k = 0; k < static_cast<int>(requirements_.size()); ++k) {
    auto s = n.net.Find(requirements_[k].assertion->subject_id);
    auto o = n.net.Find(requirements_[k].assertion->object_id);
    if (s && o) n.required[{std::min(*s, *o), std::max(*s, *o)}].push_back(k);
  }
  return n;
}

absl::StatusOr<Scene::Network> Scene::BuildNetwork(const std::vector<std::string>& ids) {
  auto n = MeasuredNetwork(ids);
  if (!n.ok()) return n.status();
  for (const auto& [pair, list] : n->required) {
    for (int k : list) {
      const Requirement& r = requirements_[k];
      n->net.Constrain(*n->net.Find(r.assertion->subject_id), *n->net.Find(r.assertion->object_id),
                       r.allowed);
    }
  }
  if (Consistent(&n->net)) return n;  // and closed
  auto report = Check(ids);
  if (!report.ok()) return report.status();
  const std::string first =
      report->conflicts.empty() ? "no consistent scenario" : report->conflicts.front().message;
  return absl::FailedPreconditionError(
      absl::StrCat("the requirements at ", ontology::FormatTime(context_.valid_time),
                   " are inconsistent: ", first, " (CheckConsistency lists every conflict)"));
}

absl::StatusOr<ConsistencyReport> Scene::Check(const std::vector<std::string>& ids) {
  auto n = MeasuredNetwork(ids);
  if (!n.ok()) return n.status();
  ConsistencyReport report;
  report.entities = n->net.size();
  report.measured = static_cast<int>(n->measured.size());
  ConstraintNetwork current = n->net;
  if (!Consistent(&current)) {
    // Exact geometry is always consistent; within a tolerance it need not be.
    Conflict c;
    c.measured = n->measured;
    c.message = absl::StrCat("the measured relations are inconsistent within the tolerance ",
                             context_.tolerance, " m; use a smaller one");
    report.conflicts.push_back(std::move(c));
    report.consistent = false;
    return report;
  }
  std::vector<int> in_scope;
  for (const auto& [pair, list] : n->required)
    in_scope.insert(in_scope.end(), list.begin(), list.end());
  std::sort(in_scope.begin(), in_scope.end());
  report.assertions = static_cast<int>(in_scope.size());
  std::vector<int> accepted;
  for (int k : in_scope) {
    const Requirement& r = requirements_[k];
    ConstraintNetwork trial = current;
    trial.Constrain(*trial.Find(r.assertion->subject_id), *trial.Find(r.assertion->object_id),
                    r.allowed);
    if (Consistent(&trial)) {
      current = std::move(trial);
      accepted.push_back(k);
    } else {
      report.conflicts.push_back(Explain(*n, accepted, k));
    }
  }
  report.violations = AxiomClosure(&ontology_, assertions_).Violations();
  report.consistent = report.conflicts.empty() && report.violations.empty();
  return report;
}

Conflict Scene::Explain(const Network& network, const std::vector<int>& accepted,
                        int breaking) const {
  // Whether the measured relations `measured` (indices into network.measured), the requirements
  // `reqs` and the breaking one leave no scenario; variables nothing constrains are left out.
  auto fails = [&](const std::vector<int>& reqs, const std::vector<int>& measured) {
    ConstraintNetwork net;
    for (int m : measured) {
      const TopologicalRelation& r = network.measured[m];
      net.Set(net.Variable(r.subject), net.Variable(r.object), r.relations);
    }
    std::vector<int> all = reqs;
    all.push_back(breaking);
    for (int k : all) {
      const RelationAssertion& a = *requirements_[k].assertion;
      const int s = net.Variable(a.subject_id), o = net.Variable(a.object_id);
      if (net.Constrain(s, o, requirements_[k].allowed).empty()) return true;
    }
    return !Consistent(&net);
  };
  auto entities_of = [&](const std::vector<int>& reqs) {
    absl::flat_hash_set<std::string> ids;
    for (int k : reqs) {
      ids.insert(requirements_[k].assertion->subject_id);
      ids.insert(requirements_[k].assertion->object_id);
    }
    ids.insert(requirements_[breaking].assertion->subject_id);
    ids.insert(requirements_[breaking].assertion->object_id);
    return ids;
  };
  auto measured_among = [&](const absl::flat_hash_set<std::string>& ids) {
    std::vector<int> out;
    for (int m = 0; m < static_cast<int>(network.measured.size()); ++m) {
      if (ids.contains(network.measured[m].subject) && ids.contains(network.measured[m].object)) {
        out.push_back(m);
      }
    }
    return out;
  };
  std::vector<int> all_measured(network.measured.size());
  for (int m = 0; m < static_cast<int>(all_measured.size()); ++m) all_measured[m] = m;
  std::vector<int> measured = measured_among(entities_of(accepted));
  if (!fails(accepted, measured)) measured = all_measured;
  // Deletion: drop every constraint without which the conflict stays; what is left is minimal.
  std::vector<int> core = accepted;
  for (std::size_t x = 0; x < core.size();) {
    std::vector<int> without = core;
    without.erase(without.begin() + x);
    if (fails(without, measured)) {
      core = std::move(without);
    } else {
      ++x;
    }
  }
  if (std::vector<int> near = measured_among(entities_of(core)); fails(core, near)) {
    measured = std::move(near);
  }
  constexpr std::size_t kMaxMinimized = 256;  // past this the explanation is sound, not minimal
  if (measured.size() <= kMaxMinimized) {
    for (std::size_t x = 0; x < measured.size();) {
      std::vector<int> without = measured;
      without.erase(without.begin() + x);
      if (fails(core, without)) {
        measured = std::move(without);
      } else {
        ++x;
      }
    }
  }
  Conflict c;
  c.assertion = *requirements_[breaking].assertion;
  std::vector<std::string> parts;
  for (int k : core) {
    c.with.push_back(*requirements_[k].assertion);
    parts.push_back(Text(c.with.back()));
  }
  for (int m : measured) {
    c.measured.push_back(network.measured[m]);
    parts.push_back(Text(c.measured.back()));
  }
  c.message = absl::StrCat(Text(c.assertion), " cannot hold", parts.empty() ? "" : " with ",
                           absl::StrJoin(parts, ", "));
  return c;
}

TopologicalRelation Scene::Describe(const Network& network, int i, int j) const {
  TopologicalRelation out(network.vars[i]->id, network.vars[j]->id, network.net.Get(i, j),
                          Basis::kInferred);
  const std::pair<int, int> key{std::min(i, j), std::max(i, j)};
  if (network.measured_pairs.contains(key)) {
    out.basis = Basis::kMeasured;
  }
  Rcc8Set asserted = Rcc8Set::All();
  if (auto it = network.required.find(key); it != network.required.end()) {
    for (int k : it->second) {
      const Requirement& r = requirements_[k];
      out.assertion_ids.push_back(r.assertion->id);
      asserted =
          asserted & (r.assertion->subject_id == out.subject ? r.allowed : Converse(r.allowed));
    }
    if (out.basis != Basis::kMeasured && asserted == out.relations) out.basis = Basis::kAsserted;
  }
  return out;
}

}  // namespace qstrr::reasoner
