#include "reasoner/spatial_reasoner.h"

#include <algorithm>
#include <utility>

#include "absl/container/flat_hash_set.h"
#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "reasoner/scene.h"

namespace qstrr::reasoner {
namespace {

// The requirements' entities, then `more`.
std::vector<std::string> Participants(const Scene& scene, const ReasoningContext& context,
                                      std::initializer_list<const std::string*> more) {
  std::vector<std::string> ids = scene.RequirementEntities();
  ids.insert(ids.end(), context.entity_ids.begin(), context.entity_ids.end());
  for (const std::string* id : more) ids.push_back(*id);
  return ids;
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
    const ReasoningContext& context) {
  auto scene = Scene::Load(kb_, context);
  if (!scene.ok()) return scene.status();
  for (const std::string& id : context.entity_ids) {
    if (auto e = (*scene)->Entity(id, /*require_exists=*/true); !e.ok()) return e.status();
  }
  return (*scene)->Check(Participants(**scene, context, {}));
}

absl::StatusOr<SpatialReasoner::Inference> SpatialReasoner::InferRelation(
    const std::string& subject, const std::string& object, const ReasoningContext& context) {
  auto scene = Scene::Load(kb_, context);
  if (!scene.ok()) return scene.status();
  auto a = (*scene)->Entity(subject, /*require_exists=*/true);
  if (!a.ok()) return a.status();
  auto b = (*scene)->Entity(object, /*require_exists=*/true);
  if (!b.ok()) return b.status();
  auto network = (*scene)->BuildNetwork(Participants(**scene, context, {&subject, &object}));
  if (!network.ok()) return network.status();
  const int i = *network->net.Find(subject), j = *network->net.Find(object);
  Inference out;
  TopologicalRelation& r = out.relation;
  r = (*scene)->Describe(*network, i, j);
  if (r.basis != Basis::kMeasured) {
    const Rcc8Set minimal = MinimalLabel(network->net, i, j);
    if (minimal != r.relations) r.basis = Basis::kInferred;
    r.relations = minimal;
  }
  r.holds = HoldingRelations((*scene)->ontology(), r.relations);
  for (Fact& f : AxiomClosure(&(*scene)->ontology(), (*scene)->assertions()).About(subject)) {
    if (f.subject == object || f.object == object) out.facts.push_back(std::move(f));
  }
  return out;
}

absl::StatusOr<SpatialReasoner::Inferred> SpatialReasoner::ListInferred(
    const std::string& entity, const ReasoningContext& context) {
  auto scene = Scene::Load(kb_, context);
  if (!scene.ok()) return scene.status();
  auto e = (*scene)->Entity(entity, /*require_exists=*/true);
  if (!e.ok()) return e.status();
  std::vector<std::string> ids = Participants(**scene, context, {&entity});
  // Measured entities it touches or overlaps take part; the ones it is DC from are not listed.
  auto everything = (*scene)->Entities("");
  if (!everything.ok()) return everything.status();
  for (const PlacedEntity* other : *everything) {
    if (other->id == entity) continue;
    auto r = (*scene)->Measured(**e, *other);
    if (!r.ok()) return r.status();
    if (*r && **r != Rcc8::kDC) ids.push_back(other->id);
  }
  auto network = (*scene)->BuildNetwork(ids);
  if (!network.ok()) return network.status();
  Inferred out;
  const int i = *network->net.Find(entity);
  for (int j = 0; j < network->net.size(); ++j) {
    if (j == i || network->net.Get(i, j).universal()) continue;
    out.topological.push_back((*scene)->Describe(*network, i, j));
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
  auto scene = Scene::Load(kb_, context);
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
  auto e = (*scene)->Entity(entity, /*require_exists=*/true);
  if (!e.ok()) return e.status();
  auto candidates = (*scene)->Entities(concept_name);
  if (!candidates.ok()) return candidates.status();
  Related out;
  if (type->family != ontology::RelationFamily::kTopological) {
    absl::flat_hash_set<std::string> of_concept;
    for (const PlacedEntity* c : *candidates) of_concept.insert(c->id);
    AxiomClosure axioms(&onto, (*scene)->assertions());
    auto facts =
        entity_is_subject ? axioms.Holds(relation, entity, "") : axioms.Holds(relation, "", entity);
    if (!facts.ok()) return facts.status();
    for (Fact& f : *facts) {
      const std::string& other = entity_is_subject ? f.object : f.subject;
      if (other != entity && of_concept.contains(other)) out.facts.push_back(std::move(f));
    }
    std::sort(out.facts.begin(), out.facts.end(), [&](const Fact& x, const Fact& y) {
      return (entity_is_subject ? x.object < y.object : x.subject < y.subject);
    });
    return out;
  }
  auto allowed = NamedRcc8Set(onto, relation);
  if (!allowed.ok())
    return absl::InvalidArgumentError(absl::StrCat("relation: ", allowed.status().message()));
  // x qualifies when relation(x, entity) (or (entity, x)) can only be one of `allowed`.
  auto qualifies = [&](const TopologicalRelation& r) {
    return !r.relations.empty() && r.relations.SubsetOf(*allowed);
  };
  // Measured pairs need no network; the others are inferred in one.
  std::vector<std::string> ids = Participants(**scene, context, {&entity});
  std::vector<const PlacedEntity*> inferred;
  for (const PlacedEntity* c : *candidates) {
    if (c->id == entity) continue;
    auto r = entity_is_subject ? (*scene)->Measured(**e, *c) : (*scene)->Measured(*c, **e);
    if (!r.ok()) return r.status();
    if (*r) {
      TopologicalRelation m(entity_is_subject ? entity : c->id, entity_is_subject ? c->id : entity,
                            **r, Basis::kMeasured);
      if (qualifies(m)) out.topological.push_back(std::move(m));
    } else {
      inferred.push_back(c);
      ids.push_back(c->id);
    }
  }
  if (!inferred.empty()) {
    auto network = (*scene)->BuildNetwork(ids);
    if (!network.ok()) return network.status();
    const int i = *network->net.Find(entity);
    for (const PlacedEntity* c : inferred) {
      const int j = *network->net.Find(c->id);
      TopologicalRelation r = entity_is_subject ? (*scene)->Describe(*network, i, j)
                                                : (*scene)->Describe(*network, j, i);
      if (qualifies(r)) out.topological.push_back(std::move(r));
    }
  }
  std::sort(out.topological.begin(), out.topological.end(), [&](const auto& x, const auto& y) {
    return entity_is_subject ? x.object < y.object : x.subject < y.subject;
  });
  Annotate(onto, &out.topological);
  return out;
}

}  // namespace qstrr::reasoner
