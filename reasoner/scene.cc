#include "reasoner/scene.h"

#include <algorithm>
#include <functional>
#include <utility>

#include "absl/container/flat_hash_set.h"
#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "geometry/motion.h"
#include "geometry/relate.h"
#include "reasoner/algebra/axioms.h"
#include "reasoner/algebra/network_closure.h"
#include "reasoner/algebra/rcc8_horn.h"
#include "reasoner/shape_solid.h"

namespace qstrr::reasoner {
namespace {

using ontology::RelationAssertion;
using ontology::TimeNs;

std::string Text(const RelationAssertion& a) {
  return absl::StrCat("assertion '", a.id, "' (", a.subject_id, " ", a.relation, " ", a.object_id,
                      ")");
}

std::string Text(const TopologicalRelation& r) {
  return absl::StrCat("the measured relation ", r.subject, " ",
                      geometry::Rcc8Name(r.relations.relations().front()), " ", r.object);
}

// QuickXplain (Junker, AAAI 2004): a subset D of `items` with fails(D) (the background is
// fails' own), minimal while the budget of checks lasts; past it each open part is kept whole,
// so D is sound but may be larger than needed, and *cut is set. \pre fails(items).
template <typename Fails>
std::vector<int> QuickXplain(const std::vector<int>& items, const Fails& fails, bool* cut) {
  int budget = 64;
  std::function<std::vector<int>(const std::vector<int>&, bool, const std::vector<int>&)> qx =
      [&](const std::vector<int>& base, bool added, const std::vector<int>& c) {
        if (added) {
          if (budget-- <= 0) {
            *cut = true;
            return c;
          }
          if (fails(base)) return std::vector<int>();
        }
        if (c.size() <= 1) return c;
        const std::vector<int> c1(c.begin(), c.begin() + c.size() / 2);
        const std::vector<int> c2(c.begin() + c.size() / 2, c.end());
        std::vector<int> with_c1 = base;
        with_c1.insert(with_c1.end(), c1.begin(), c1.end());
        const std::vector<int> d2 = qx(with_c1, !c1.empty(), c2);
        std::vector<int> with_d2 = base;
        with_d2.insert(with_d2.end(), d2.begin(), d2.end());
        std::vector<int> d1 = qx(with_d2, !d2.empty(), c1);
        d1.insert(d1.end(), d2.begin(), d2.end());
        return d1;
      };
  if (fails({})) return {};
  std::vector<int> d = qx({}, false, items);
  std::sort(d.begin(), d.end());
  return d;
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
    scene->requirements_.push_back({&a, RequiredSet(scene->ontology_, a.relation)});
  }
  return scene;
}

Rcc8Set RequiredSet(const ontology::Ontology& ontology, const std::string& relation) {
  if (auto named = NamedRcc8Set(ontology, relation); named.ok()) return *named;
  // A type no base relation specialises (sealed_inside under NTPP): what its ancestors allow.
  Rcc8Set allowed = Rcc8Set::All();
  const ontology::RelationType* type = ontology.FindRelationType(relation);
  if (type == nullptr) return allowed;
  for (const std::string& parent : type->parents) allowed = allowed & RequiredSet(ontology, parent);
  return allowed;
}

std::vector<std::string> Scene::Component(const std::vector<std::string>& seeds) const {
  absl::flat_hash_map<std::string, std::vector<std::string>> adjacent;
  for (const Requirement& r : requirements_) {
    adjacent[r.assertion->subject_id].push_back(r.assertion->object_id);
    adjacent[r.assertion->object_id].push_back(r.assertion->subject_id);
  }
  std::vector<std::string> out;
  absl::flat_hash_set<std::string> seen;
  for (const std::string& seed : seeds) {
    if (!seen.insert(seed).second) continue;
    out.push_back(seed);
    for (std::size_t next = out.size() - 1; next < out.size(); ++next) {
      auto it = adjacent.find(out[next]);
      if (it == adjacent.end()) continue;
      for (const std::string& other : it->second) {
        if (seen.insert(other).second) out.push_back(other);
      }
    }
  }
  return out;
}

absl::StatusOr<const PlacedEntity*> Scene::Entity(const std::string& id, bool require_exists) {
  auto it = entities_.find(id);
  if (it == entities_.end()) {
    auto version = kb_->GetEntity(id, context_.valid_time, context_.read);
    if (!version.ok() && version.status().code() != absl::StatusCode::kNotFound) {
      return version.status();
    }
    auto placed = Place(id, version.ok() ? &*version : nullptr);
    if (!placed.ok()) return placed.status();
    it = entities_.emplace(id, *std::move(placed)).first;
  }
  if (require_exists && !it->second->exists) {
    return absl::NotFoundError(absl::StrCat("entity '", id, "' does not exist at ",
                                            ontology::FormatTime(context_.valid_time)));
  }
  return it->second.get();
}

absl::StatusOr<std::unique_ptr<PlacedEntity>> Scene::Place(const std::string& id,
                                                           const ontology::EntityVersion* version) {
  auto placed = std::make_unique<PlacedEntity>();
  placed->id = id;
  if (version != nullptr) {
    placed->exists = true;
    placed->concept_name = version->entity.concept_name;
    placed->scope = kb_->ScopeOf(version->entity);
    auto solid = ToSolid(version->entity.shape);
    if (solid.ok()) placed->solid = *std::move(solid);
  }
  if (!placed->solid) return placed;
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
    // FAILED_PRECONDITION: the samples around t are in two frames, so there is no pose at t
    // to measure with; the entity takes part unmeasured.
    return pose.status();
  }
  if (placed->placed)
    placed->world_bounds = geometry::Transformed(placed->solid->bounds(), placed->pose);
  return placed;
}

absl::StatusOr<std::vector<const PlacedEntity*>> Scene::Entities(const std::string& concept_name) {
  ontology::EntityQuery query;
  if (!concept_name.empty()) query.concepts.push_back(concept_name);
  query.valid_time = context_.valid_time;
  query.read = context_.read;
  query.limit = 1000;
  std::vector<const PlacedEntity*> out;
  while (true) {
    auto page = kb_->ListEntities(query);
    if (!page.ok()) return page.status();
    for (const ontology::EntityVersion& v : page->entities) {
      auto it = entities_.find(v.entity.id);
      if (it == entities_.end()) {
        auto placed = Place(v.entity.id, &v);
        if (!placed.ok()) return placed.status();
        it = entities_.emplace(v.entity.id, *std::move(placed)).first;
      }
      out.push_back(it->second.get());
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
  if (a.scope != b.scope) return std::nullopt;
  if (!a.frame.empty() && !b.frame.empty() && a.frame != b.frame) return std::nullopt;
  const double tol = context_.tolerance;
  if (!a.world_bounds.Inflated(tol).Intersects(b.world_bounds)) return Rcc8::kDC;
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
          absl::StrCat("the requirements connect more than ", SpatialReasoner::kMaxVariables,
                       " entities to the question; fewer context.entity_ids, or requirements "
                       "split into independent groups, make it smaller"));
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
  report.violations = AxiomClosure(&ontology_, assertions_).Violations();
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
  for (const auto& [pair, list] : n->required) {
    in_scope.insert(in_scope.end(), list.begin(), list.end());
  }
  std::sort(in_scope.begin(), in_scope.end());
  report.assertions = static_cast<int>(in_scope.size());
  std::vector<int> accepted;
  // `current` stays closed: each requirement needs only the closure of what follows from its
  // pair, and while every label is in Ĥ8 (measured ones are atomic, the named sets of the
  // hierarchy are in it) a closed network is consistent without search.
  internal::ClosureWorkspace workspace;
  bool all_h8 = true;
  for (int k : in_scope) {
    const Requirement& r = requirements_[k];
    ConstraintNetwork trial = current;
    const int i = *trial.Find(r.assertion->subject_id), j = *trial.Find(r.assertion->object_id);
    const Rcc8Set before = trial.Get(i, j);
    const bool h8 = all_h8 && InH8(r.allowed);
    bool ok = !trial.Constrain(i, j, r.allowed).empty();
    if (ok && trial.Get(i, j) != before) {
      ok = !workspace.CloseFrom(&trial, i, j, nullptr).has_value() && (h8 || Consistent(&trial));
    } else if (ok && !h8) {
      ok = Consistent(&trial);
    }
    if (ok) {
      current = std::move(trial);
      accepted.push_back(k);
      all_h8 = h8;
    } else {
      report.conflicts.push_back(Explain(*n, accepted, k));
    }
  }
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
  // Only requirements connected to the breaking one (through requirements and measured
  // relations) can take part.
  std::vector<int> candidates;
  {
    absl::flat_hash_map<std::string, std::string> parent;
    std::function<std::string(const std::string&)> find = [&](const std::string& x) {
      auto it = parent.find(x);
      if (it == parent.end() || it->second == x) return x;
      return it->second = find(it->second);
    };
    auto join = [&](const std::string& a, const std::string& b) { parent[find(a)] = find(b); };
    for (int k : accepted)
      join(requirements_[k].assertion->subject_id, requirements_[k].assertion->object_id);
    for (const TopologicalRelation& m : network.measured) join(m.subject, m.object);
    const std::string root = find(requirements_[breaking].assertion->subject_id);
    for (int k : accepted) {
      if (find(requirements_[k].assertion->subject_id) == root) candidates.push_back(k);
    }
  }
  std::vector<int> measured = measured_among(entities_of(candidates));
  if (!fails(candidates, measured)) measured = all_measured;
  bool cut = false;
  const std::vector<int> core = QuickXplain(
      candidates, [&](const std::vector<int>& reqs) { return fails(reqs, measured); }, &cut);
  if (std::vector<int> near = measured_among(entities_of(core)); fails(core, near)) {
    measured = std::move(near);
  }
  measured = QuickXplain(
      measured, [&](const std::vector<int>& ms) { return fails(core, ms); }, &cut);
  Conflict c;
  c.minimal = !cut;
  c.assertion = *requirements_[breaking].assertion;
  std::vector<std::string> parts;
  for (int k : core) {
    c.with.push_back(*requirements_[k].assertion);
    parts.push_back(Text(c.with.back()));
  }
  for (int m : measured) {
    c.measured.push_back(network.measured[m]);
    c.measured.back().holds = HoldingRelations(ontology_, c.measured.back().relations);
    parts.push_back(Text(c.measured.back()));
  }
  c.message = absl::StrCat(
      Text(c.assertion), " cannot hold", parts.empty() ? "" : " with ", absl::StrJoin(parts, ", "),
      cut ? " (not minimised: the search for a smaller set was cut short)" : "");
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
