#include "reasoner/spatial_reasoner.h"

#include <algorithm>
#include <utility>

#include "absl/container/flat_hash_map.h"
#include "absl/container/flat_hash_set.h"
#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "ontology/validate.h"
#include "reasoner/scene.h"
#include "reasoner/shape_solid.h"

namespace qstrr::reasoner {
namespace {

// The scene at t with the request's entities checked: NOT_FOUND naming the field for one that
// does not exist at t.
absl::StatusOr<std::unique_ptr<Scene>> Load(
    KnowledgeBase* kb, const ReasoningContext& context,
    std::initializer_list<std::pair<absl::string_view, const std::string*>> named) {
  auto scene = Scene::Load(kb, context);
  if (!scene.ok()) return scene.status();
  for (const auto& [field, id] : named) {
    if (auto e = (*scene)->Entity(*id, /*require_exists=*/true); !e.ok()) {
      return ontology::WithField(field, e.status());
    }
  }
  for (std::size_t i = 0; i < context.entity_ids.size(); ++i) {
    if (auto e = (*scene)->Entity(context.entity_ids[i], /*require_exists=*/true); !e.ok()) {
      return ontology::WithField(absl::StrCat("context.entity_ids[", i, "]"), e.status());
    }
  }
  return scene;
}

// The entities a question about `asked` needs: those and the context's, with everything the
// requirements connect them to. Measured entities outside it relate to them through its
// measured members (OneStep).
std::vector<std::string> Participants(const Scene& scene, const ReasoningContext& context,
                                      std::vector<std::string> asked) {
  asked.insert(asked.end(), context.entity_ids.begin(), context.entity_ids.end());
  return scene.Component(asked);
}

// The minimal label of (i, j) in a closed, consistent network: the base relations some
// consistent scenario gives the pair.
Rcc8Set MinimalLabel(const ConstraintNetwork& net, int i, int j) {
  const Rcc8Set label = net.Get(i, j);
  if (label.atomic()) return label;
  Rcc8Set minimal;
  for (Rcc8 r : label.relations()) {
    ConstraintNetwork trial = net;
    trial.Set(i, j, r);
    if (Consistent(&trial)) minimal = minimal | r;
  }
  return minimal;
}

void Annotate(const ontology::Ontology& ontology, std::vector<TopologicalRelation>* relations) {
  for (TopologicalRelation& r : *relations) r.holds = HoldingRelations(ontology, r.relations);
}

// The relation of a measured entity `x` outside the network to its variable `e`, through the
// network's measured members m: the intersection of R(x, m) o R(m, e). Universal when none
// ties them.
absl::StatusOr<Rcc8Set> OneStep(Scene& scene, const Scene::Network& network, const PlacedEntity& x,
                                int e) {
  Rcc8Set label = Rcc8Set::All();
  for (int m = 0; m < network.net.size(); ++m) {
    if (m == e || !network.vars[m]->measured()) continue;
    const Rcc8Set me = network.net.Get(m, e);
    if (me.universal()) continue;
    auto xm = scene.Measured(x, *network.vars[m]);
    if (!xm.ok()) return xm.status();
    if (*xm) label = label & Compose(**xm, me);
  }
  return label;
}

}  // namespace

std::vector<std::string> HoldingRelations(const ontology::Ontology& ontology, Rcc8Set s) {
  std::vector<std::pair<int, std::string>> found;
  if (s.empty()) return {};
  for (const ontology::RelationType& type : ontology.relation_types()) {
    if (type.family != ontology::RelationFamily::kTopological) continue;
    auto set = NamedRcc8Set(ontology, type.name);
    if (set.ok() && s.SubsetOf(*set)) found.push_back({set->size(), type.name});
  }
  std::sort(found.begin(), found.end());
  std::vector<std::string> names;
  for (auto& [size, name] : found) names.push_back(std::move(name));
  return names;
}

absl::StatusOr<ConsistencyReport> SpatialReasoner::CheckConsistency(
    const ReasoningContext& context, const std::optional<std::string>& building) {
  if (building) {
    if (auto s = kb_->CheckBuildingFilter(*building, context.read); !s.ok()) return s;
  }
  auto scene = Load(kb_, context, {});
  if (!scene.ok()) return scene.status();
  std::vector<std::string> ids = (*scene)->RequirementEntities();
  ids.insert(ids.end(), context.entity_ids.begin(), context.entity_ids.end());
  if (!building) return (*scene)->Check(ids);
  // The building's entities, and what requirements connect them to (planned entities without a
  // version; requirements never join two buildings).
  std::vector<std::string> seeds;
  for (const std::string& id : ids) {
    auto e = (*scene)->Entity(id);
    if (e.ok() && (*e)->exists && (*e)->scope == *building) seeds.push_back(id);
  }
  std::vector<std::string> mine = seeds.empty() ? seeds : (*scene)->Component(seeds);
  auto report = (*scene)->Check(mine);
  if (!report.ok()) return report;
  absl::flat_hash_set<std::string> in_building(mine.begin(), mine.end());
  absl::flat_hash_set<std::string> of_building;  // assertion ids
  for (const ontology::RelationAssertion& a : (*scene)->assertions()) {
    if (in_building.contains(a.subject_id) || in_building.contains(a.object_id)) {
      of_building.insert(a.id);
    }
  }
  std::erase_if(report->violations, [&](const AxiomViolation& v) {
    return std::none_of(v.assertion_ids.begin(), v.assertion_ids.end(),
                        [&](const std::string& id) { return of_building.contains(id); });
  });
  report->consistent = report->conflicts.empty() && report->violations.empty();
  return report;
}

absl::StatusOr<SpatialReasoner::Inference> SpatialReasoner::InferRelation(
    const std::string& subject, const std::string& object, const ReasoningContext& context) {
  auto scene = Load(kb_, context, {{"subject_id", &subject}, {"object_id", &object}});
  if (!scene.ok()) return scene.status();
  Inference out;
  TopologicalRelation& r = out.relation;
  // A measured relation is a fact whatever the requirements say (CheckConsistency tells which
  // of them it breaks); anything else needs them consistent.
  auto measured = (*scene)->Measured(**(*scene)->Entity(subject), **(*scene)->Entity(object));
  if (!measured.ok()) return measured.status();
  if (*measured) {
    r = TopologicalRelation(subject, object, **measured, Basis::kMeasured);
    for (const Requirement& q : (*scene)->requirements()) {
      const ontology::RelationAssertion& a = *q.assertion;
      if ((a.subject_id == subject && a.object_id == object) ||
          (a.subject_id == object && a.object_id == subject)) {
        r.assertion_ids.push_back(a.id);
      }
    }
  } else {
    auto network = (*scene)->BuildNetwork(Participants(**scene, context, {subject, object}));
    if (!network.ok()) return network.status();
    const int i = *network->net.Find(subject), j = *network->net.Find(object);
    r = (*scene)->Describe(*network, i, j);
    const Rcc8Set minimal = MinimalLabel(network->net, i, j);
    if (minimal != r.relations) r.basis = Basis::kInferred;
    r.relations = minimal;
  }
  r.holds = HoldingRelations((*scene)->ontology(), r.relations);
  const AxiomClosure axioms(&(*scene)->ontology(), (*scene)->assertions());
  for (Fact& f : axioms.About(subject)) {
    if (f.subject == object || f.object == object) out.facts.push_back(std::move(f));
  }
  return out;
}

absl::StatusOr<SpatialReasoner::Inferred> SpatialReasoner::ListInferred(
    const std::string& entity, const ReasoningContext& context) {
  auto scene = Load(kb_, context, {{"entity_id", &entity}});
  if (!scene.ok()) return scene.status();
  auto e = (*scene)->Entity(entity);
  if (!e.ok()) return e.status();
  // A measured entity relates to planned ones of any requirement through their measured
  // members, so all requirements take part; a planned one needs only its own.
  std::vector<std::string> ids = Participants(**scene, context, {entity});
  if ((*e)->measured()) {
    for (std::string& id : (*scene)->RequirementEntities()) ids.push_back(std::move(id));
  }
  auto network = (*scene)->BuildNetwork(ids);
  if (!network.ok()) return network.status();
  Inferred out;
  const int i = *network->net.Find(entity);
  for (int j = 0; j < network->net.size(); ++j) {
    if (j == i || network->net.Get(i, j).universal()) continue;
    TopologicalRelation r = (*scene)->Describe(*network, i, j);
    if (r.basis == Basis::kMeasured && r.relations == Rcc8Set(Rcc8::kDC)) continue;
    out.topological.push_back(std::move(r));
  }
  // The measured entities outside the network: measured against a measured entity (DC ones
  // left out), through the network's measured members otherwise.
  auto everything = (*scene)->Entities("");
  if (!everything.ok()) return everything.status();
  for (const PlacedEntity* other : *everything) {
    if (network->net.Find(other->id) || !other->measured()) continue;
    if (other->scope != (*e)->scope) continue;  // another building's
    if ((*e)->measured()) {
      auto r = (*scene)->Measured(**e, *other);
      if (!r.ok()) return r.status();
      if (*r && **r != Rcc8::kDC) {
        out.topological.emplace_back(entity, other->id, **r, Basis::kMeasured);
      }
      continue;
    }
    auto label = OneStep(**scene, *network, *other, i);
    if (!label.ok()) return label.status();
    if (!label->universal()) {
      out.topological.emplace_back(entity, other->id, Converse(*label), Basis::kInferred);
    }
  }
  std::sort(out.topological.begin(), out.topological.end(),
            [](const auto& x, const auto& y) { return x.object < y.object; });
  Annotate((*scene)->ontology(), &out.topological);
  out.facts = AxiomClosure(&(*scene)->ontology(), (*scene)->assertions()).About(entity);
  return out;
}

absl::StatusOr<SpatialReasoner::Related> SpatialReasoner::QueryRelated(
    const std::string& entity, const std::string& relation, const std::string& concept_name,
    bool entity_is_subject, const ReasoningContext& context) {
  auto scene = Load(kb_, context, {{"entity_id", &entity}});
  if (!scene.ok()) return scene.status();
  const ontology::Ontology& onto = (*scene)->ontology();
  const ontology::RelationType* type = onto.FindRelationType(relation);
  if (type == nullptr) {
    return absl::InvalidArgumentError(
        absl::StrCat("relation: unknown relation type '", relation, "'"));
  }
  if (!concept_name.empty() && onto.FindConcept(concept_name) == nullptr) {
    return absl::InvalidArgumentError(
        absl::StrCat("concept_name: unknown concept '", concept_name, "'"));
  }
  auto candidates = (*scene)->Entities(concept_name);
  if (!candidates.ok()) return candidates.status();
  // Only the entity's building: relations never pair entities of two buildings.
  const std::string scope = (*(*scene)->Entity(entity))->scope;
  std::erase_if(*candidates, [&](const PlacedEntity* c) { return c->scope != scope; });
  Related out;
  // The other end of a relation of `entity`, in the asked direction.
  auto other_of = [&](const std::string& s, const std::string& o) -> const std::string& {
    return entity_is_subject ? o : s;
  };
  auto by_other = [&](const auto& x, const auto& y) {
    return entity_is_subject ? x.object < y.object : x.subject < y.subject;
  };
  if (type->family != ontology::RelationFamily::kTopological) {
    absl::flat_hash_set<std::string> of_concept;
    for (const PlacedEntity* c : *candidates) of_concept.insert(c->id);
    AxiomClosure axioms(&onto, (*scene)->assertions());
    auto facts =
        entity_is_subject ? axioms.Holds(relation, entity, "") : axioms.Holds(relation, "", entity);
    if (!facts.ok()) return facts.status();
    for (Fact& f : *facts) {
      if (of_concept.contains(other_of(f.subject, f.object))) out.facts.push_back(std::move(f));
    }
    std::sort(out.facts.begin(), out.facts.end(), by_other);
    return out;
  }
  // The requirements on the entity are checked (a question over inconsistent ones is refused)
  // whatever the candidates.
  auto network = (*scene)->BuildNetwork(Participants(**scene, context, {entity}));
  if (!network.ok()) return network.status();
  const int e = *network->net.Find(entity);
  auto named = NamedRcc8Set(onto, relation);
  if (!named.ok()) {
    // A type that no base relation specialises holds only where it, or a specialisation, is
    // asserted; geometry and composition cannot tell it from its ancestors.
    absl::flat_hash_set<std::string> of_concept;
    for (const PlacedEntity* c : *candidates) of_concept.insert(c->id);
    for (const Requirement& r : (*scene)->requirements()) {
      const ontology::RelationAssertion& a = *r.assertion;
      if (!onto.Specializes(a.relation, relation)) continue;
      if ((entity_is_subject ? a.subject_id : a.object_id) != entity) continue;
      const std::string& other = other_of(a.subject_id, a.object_id);
      if (!of_concept.contains(other)) continue;
      TopologicalRelation t(a.subject_id, a.object_id, r.allowed, Basis::kAsserted);
      t.assertion_ids.push_back(a.id);
      out.topological.push_back(std::move(t));
    }
  } else {
    for (const PlacedEntity* c : *candidates) {
      if (c->id == entity) continue;
      TopologicalRelation r;
      if (auto j = network->net.Find(c->id)) {
        r = entity_is_subject ? (*scene)->Describe(*network, e, *j)
                              : (*scene)->Describe(*network, *j, e);
      } else if (c->measured()) {
        // Outside the requirements: measured against a measured entity, else through the
        // network's measured members.
        Rcc8Set label;
        if (network->vars[e]->measured()) {
          auto m = (*scene)->Measured(*network->vars[e], *c);
          if (!m.ok()) return m.status();
          label = *m ? Rcc8Set(**m) : Rcc8Set::All();
        } else {
          auto one = OneStep(**scene, *network, *c, e);
          if (!one.ok()) return one.status();
          label = Converse(*one);
        }
        r = TopologicalRelation(entity, c->id, label,
                                network->vars[e]->measured() ? Basis::kMeasured : Basis::kInferred);
        if (!entity_is_subject) {
          r = TopologicalRelation(c->id, entity, Converse(label), r.basis);
        }
      } else {
        continue;  // planned, and no requirement ties it to the entity
      }
      if (!r.relations.empty() && r.relations.SubsetOf(*named)) {
        out.topological.push_back(std::move(r));
      }
    }
  }
  std::sort(out.topological.begin(), out.topological.end(), by_other);
  Annotate(onto, &out.topological);
  return out;
}

absl::StatusOr<std::vector<SpatialReasoner::Reachable>> SpatialReasoner::ReachableRooms(
    const std::string& room, const ReasoningContext& context) {
  if (auto s = ontology::ValidateId(room); !s.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("room: ", s.message()));
  }
  auto ontology = kb_->GetOntology(context.read);
  if (!ontology.ok()) return ontology.status();
  auto concept_of = [&](const std::string& id) -> absl::StatusOr<std::string> {
    auto v = kb_->GetEntity(id, context.valid_time, context.read);
    if (!v.ok()) return v.status();
    return v->entity.concept_name;
  };
  auto start = concept_of(room);
  if (!start.ok()) return start.status();
  if (!ontology->IsA(*start, "BuildingSpace")) {
    return absl::InvalidArgumentError(
        absl::StrCat("room: '", room, "' is a ", *start, ", not a BuildingSpace"));
  }
  // Every bounded_by holding at t: doors and openings (a passage without a door), and the
  // spaces they bound.
  absl::flat_hash_map<std::string, std::vector<std::string>> spaces_of_door, doors_of_space;
  absl::flat_hash_map<std::string, bool> is_door;  // by element id
  ontology::RelationQuery query;
  query.relations = {"bounded_by"};
  query.window = {context.valid_time, context.valid_time + 1};
  query.read = context.read;
  query.limit = 1000;
  while (true) {
    auto page = kb_->ListRelations(query);
    if (!page.ok()) return page.status();
    for (const ontology::RelationAssertion& a : page->assertions) {
      auto door = is_door.find(a.object_id);
      if (door == is_door.end()) {
        auto c = concept_of(a.object_id);
        door = is_door.emplace(a.object_id, c.ok() && (ontology->IsA(*c, "Door") ||
                                                      ontology->IsA(*c, "Opening")))
                   .first;
      }
      if (!door->second) continue;
      spaces_of_door[a.object_id].push_back(a.subject_id);
      doors_of_space[a.subject_id].push_back(a.object_id);
    }
    if (page->next_after_id.empty()) break;
    query.after_id = page->next_after_id;
  }
  // Breadth first, the doors and spaces of each step in id order: the same graph gives the same
  // answer.
  for (auto* m : {&spaces_of_door, &doors_of_space}) {
    for (auto& [id, list] : *m) {
      std::sort(list.begin(), list.end());
      list.erase(std::unique(list.begin(), list.end()), list.end());
    }
  }
  absl::flat_hash_map<std::string, std::vector<std::string>> way{{room, {}}};
  std::vector<std::string> frontier{room};
  std::vector<Reachable> out;
  while (!frontier.empty()) {
    std::vector<std::string> next;
    for (const std::string& space : frontier) {
      auto doors = doors_of_space.find(space);
      if (doors == doors_of_space.end()) continue;
      for (const std::string& door : doors->second) {
        for (const std::string& other : spaces_of_door[door]) {
          if (way.contains(other)) continue;
          std::vector<std::string> path = way[space];
          path.push_back(door);
          way[other] = path;
          next.push_back(other);
        }
      }
    }
    std::sort(next.begin(), next.end());
    for (const std::string& space : next) out.push_back({space, way[space]});
    frontier = std::move(next);
  }
  return out;
}

}  // namespace qstrr::reasoner
