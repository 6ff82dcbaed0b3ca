#include "reasoner/axioms.h"

#include <algorithm>
#include <deque>
#include <map>
#include <set>
#include <utility>

#include "absl/container/flat_hash_map.h"
#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"

namespace qstrr::reasoner {

using ontology::RelationFamily;
using ontology::RelationType;

AxiomClosure::AxiomClosure(const ontology::Ontology* ontology,
                           std::vector<ontology::RelationAssertion> assertions)
    : ontology_(ontology) {
  for (auto& a : assertions) {
    const RelationType* type = ontology_->FindRelationType(a.relation);
    if (type == nullptr || type->family == RelationFamily::kTopological) continue;
    assertions_.push_back(std::move(a));
  }
}

// The edges x -> y of relation(x, y) that single assertions give, with the hierarchy, inverses
// and symmetry applied.
std::vector<AxiomClosure::Edge> AxiomClosure::Edges(const RelationType& type) const {
  std::vector<Edge> edges;
  const std::string& r = type.name;
  for (std::size_t i = 0; i < assertions_.size(); ++i) {
    const ontology::RelationAssertion& a = assertions_[i];
    const RelationType* s = ontology_->FindRelationType(a.relation);
    const bool forward = ontology_->Specializes(a.relation, r);
    if (forward) {
      edges.push_back({a.subject_id, a.object_id, i,
                       a.relation == r ? "asserted" : absl::StrCat("asserted as ", a.relation)});
      if (type.symmetric || s->symmetric)
        edges.push_back({a.object_id, a.subject_id, i, "symmetric"});
    }
    // S(a, b) gives R(b, a) when the converse of S is a specialisation of R, or when S is one of
    // R's converse.
    const bool backward =
        (!s->inverse_of.empty() && ontology_->Specializes(s->inverse_of, r)) ||
        (!type.inverse_of.empty() && ontology_->Specializes(a.relation, type.inverse_of));
    if (backward) {
      edges.push_back({a.object_id, a.subject_id, i, absl::StrCat("inverse of ", a.relation)});
    }
  }
  return edges;
}

std::vector<Fact> AxiomClosure::Derive(const RelationType& type) const {
  const std::vector<Edge> edges = Edges(type);
  // Ordered maps keep the output deterministic.
  std::map<std::string, std::vector<const Edge*>> out;
  for (const Edge& e : edges) out[e.from].push_back(&e);
  std::vector<Fact> facts;
  auto chain = [&](const std::vector<const Edge*>& path) {
    Fact f;
    f.subject = path.front()->from;
    f.relation = type.name;
    f.object = path.back()->to;
    for (const Edge* e : path) f.assertion_ids.push_back(assertions_[e->assertion].id);
    f.rule = path.size() == 1 ? path.front()->rule : "transitive";
    return f;
  };
  if (!type.transitive) {
    std::set<std::pair<std::string, std::string>> seen;
    for (const auto& [from, list] : out) {
      for (const Edge* e : list) {
        if (seen.insert({e->from, e->to}).second) facts.push_back(chain({e}));
      }
    }
    return facts;
  }
  // Transitive: breadth-first from every subject gives the shortest chain to every object it
  // reaches (itself too, through a cycle).
  for (const auto& [source, first] : out) {
    std::map<std::string, const Edge*> via;  // the edge that first reached a node
    std::deque<std::string> queue{source};
    std::vector<std::string> order;
    while (!queue.empty()) {
      const std::string x = queue.front();
      queue.pop_front();
      auto it = out.find(x);
      if (it == out.end()) continue;
      for (const Edge* e : it->second) {
        if (via.emplace(e->to, e).second) {
          order.push_back(e->to);
          if (e->to != source) queue.push_back(e->to);
        }
      }
    }
    for (const std::string& y : order) {
      std::vector<const Edge*> path;
      std::string at = y;
      do {
        const Edge* e = via.at(at);
        path.push_back(e);
        at = e->from;
      } while (at != source);
      std::reverse(path.begin(), path.end());
      facts.push_back(chain(path));
    }
  }
  return facts;
}

absl::StatusOr<std::vector<Fact>> AxiomClosure::Holds(absl::string_view relation,
                                                      absl::string_view subject,
                                                      absl::string_view object) const {
  const RelationType* type = ontology_->FindRelationType(relation);
  if (type == nullptr) {
    return absl::InvalidArgumentError(absl::StrCat("unknown relation type '", relation, "'"));
  }
  if (type->family == RelationFamily::kTopological) {
    return absl::InvalidArgumentError(absl::StrCat(
        "'", relation, "' is topological: its axioms are RCC-8's (use the constraint network)"));
  }
  std::vector<Fact> facts = Derive(*type);
  std::erase_if(facts, [&](const Fact& f) {
    return (!subject.empty() && f.subject != subject) || (!object.empty() && f.object != object);
  });
  return facts;
}

std::vector<Fact> AxiomClosure::About(absl::string_view entity) const {
  std::vector<Fact> facts;
  for (const RelationType& type : ontology_->relation_types()) {
    if (type.family == RelationFamily::kTopological) continue;
    for (Fact& f : Derive(type)) {
      if (f.subject == entity || f.object == entity) facts.push_back(std::move(f));
    }
  }
  return facts;
}

std::vector<AxiomViolation> AxiomClosure::Violations() const {
  // One cycle of above breaks irreflexivity at each of its entities and asymmetry at each pair,
  // for above and for its inverse under: each set of assertions is reported once, irreflexive
  // first.
  std::vector<AxiomViolation> violations;
  std::set<std::vector<std::string>> reported;
  auto add = [&](AxiomViolation v) {
    std::vector<std::string> key = v.assertion_ids;
    std::sort(key.begin(), key.end());
    if (reported.insert(std::move(key)).second) violations.push_back(std::move(v));
  };
  std::vector<std::pair<const RelationType*, std::vector<Fact>>> derived;
  for (const RelationType& type : ontology_->relation_types()) {
    if (type.family == RelationFamily::kTopological || (!type.irreflexive && !type.asymmetric)) {
      continue;
    }
    derived.emplace_back(&type, Derive(type));
  }
  for (const auto& [type, facts] : derived) {
    if (!type->irreflexive) continue;
    for (const Fact& f : facts) {
      if (f.subject != f.object) continue;
      add({type->name, "irreflexive", f.assertion_ids,
           absl::StrCat(type->name, " is irreflexive, but ", type->name, "(", f.subject, ", ",
                        f.object, ") follows from assertions ",
                        absl::StrJoin(f.assertion_ids, ", "))});
    }
  }
  for (const auto& [type, facts] : derived) {
    if (!type->asymmetric) continue;
    absl::flat_hash_map<std::pair<std::string, std::string>, const Fact*> by_pair;
    for (const Fact& f : facts) by_pair.emplace(std::make_pair(f.subject, f.object), &f);
    for (const Fact& f : facts) {
      if (f.subject >= f.object) continue;
      auto back = by_pair.find(std::make_pair(f.object, f.subject));
      if (back == by_pair.end()) continue;
      std::vector<std::string> ids = f.assertion_ids;
      for (const std::string& id : back->second->assertion_ids) {
        if (std::find(ids.begin(), ids.end(), id) == ids.end()) ids.push_back(id);
      }
      add({type->name, "asymmetric", ids,
           absl::StrCat(type->name, " is asymmetric, but both ", type->name, "(", f.subject, ", ",
                        f.object, ") and ", type->name, "(", f.object, ", ", f.subject,
                        ") follow from assertions ", absl::StrJoin(ids, ", "))});
    }
  }
  return violations;
}

}  // namespace qstrr::reasoner
