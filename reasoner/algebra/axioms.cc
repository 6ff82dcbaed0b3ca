#include "reasoner/algebra/axioms.h"

#include <algorithm>
#include <deque>
#include <map>
#include <set>
#include <utility>

#include "absl/container/flat_hash_map.h"
#include "absl/container/flat_hash_set.h"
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

// The edges x -> y of type(x, y) that single assertions give. S(a, b) gives type(a, b) when S
// specialises type, and type(b, a) when S specialises a symmetric J that specialises type, or a
// J whose converse specialises type.
AxiomClosure::Graph AxiomClosure::Build(const RelationType& type) const {
  Graph g;
  struct Use {
    bool forward = false;
    std::string reverse_rule;  // empty: no reversed edge
  };
  absl::flat_hash_map<std::string, Use> uses;  // per asserted relation name
  auto use_of = [&](const std::string& s) -> const Use& {
    auto it = uses.find(s);
    if (it != uses.end()) return it->second;
    Use u;
    u.forward = ontology_->Specializes(s, type.name);
    for (const RelationType& j : ontology_->relation_types()) {
      if (!ontology_->Specializes(s, j.name)) continue;
      if (u.forward && j.symmetric && ontology_->Specializes(j.name, type.name)) {
        u.reverse_rule = "symmetric";
        break;
      }
      if (!j.inverse_of.empty() && ontology_->Specializes(j.inverse_of, type.name)) {
        u.reverse_rule = absl::StrCat("inverse of ", j.name);
        break;
      }
    }
    return uses.emplace(s, std::move(u)).first->second;
  };
  auto node = [&](const std::string& id) {
    auto [it, added] = g.ids.emplace(id, static_cast<int>(g.names.size()));
    if (added) {
      g.names.push_back(id);
      g.out.emplace_back();
      g.in.emplace_back();
    }
    return it->second;
  };
  auto add = [&](const std::string& from, const std::string& to, std::size_t a, std::string rule) {
    const int f = node(from), t = node(to);
    g.out[f].push_back(static_cast<int>(g.edges.size()));
    g.in[t].push_back(static_cast<int>(g.edges.size()));
    g.edges.push_back({f, t, a, std::move(rule)});
  };
  for (std::size_t i = 0; i < assertions_.size(); ++i) {
    const ontology::RelationAssertion& a = assertions_[i];
    const Use& u = use_of(a.relation);
    if (u.forward) {
      add(a.subject_id, a.object_id, i,
          a.relation == type.name ? "asserted" : absl::StrCat("asserted as ", a.relation));
    }
    if (!u.reverse_rule.empty()) add(a.object_id, a.subject_id, i, u.reverse_rule);
  }
  return g;
}

// The types whose chains are facts of `type`: itself when transitive, and its transitive
// specialisations (lifted(a, b), lifted(b, c) give higher(a, c) for lifted under higher).
std::vector<const RelationType*> AxiomClosure::Chaining(const RelationType& type) const {
  std::vector<const RelationType*> out;
  for (const std::string& name : ontology_->Subrelations(type.name, /*include_self=*/true)) {
    const RelationType* t = ontology_->FindRelationType(name);
    if (t != nullptr && t->transitive) out.push_back(t);
  }
  return out;
}

Fact AxiomClosure::ToFact(const Graph& g, const std::string& relation,
                          const std::vector<int>& path) const {
  Fact f;
  f.subject = g.names[g.edges[path.front()].from];
  f.relation = relation;
  f.object = g.names[g.edges[path.back()].to];
  for (int e : path) f.assertion_ids.push_back(assertions_[g.edges[e].assertion].id);
  f.rule = path.size() == 1 ? g.edges[path.front()].rule : "transitive";
  return f;
}

// Breadth-first from `start` along out-edges (forward) or in-edges: the shortest chain to every
// node reached, as edge paths in subject-to-object order. `transitive` false: one step only.
std::vector<std::vector<int>> AxiomClosure::Reach(const Graph& g, const std::string& start,
                                                  bool forward, bool transitive) {
  std::vector<std::vector<int>> paths;
  auto it = g.ids.find(start);
  if (it == g.ids.end()) return paths;
  const int s = it->second;
  std::vector<int> via(g.names.size(), -1);  // the edge that first reached a node
  std::vector<int> order;
  std::deque<int> queue{s};
  while (!queue.empty()) {
    const int x = queue.front();
    queue.pop_front();
    for (int e : forward ? g.out[x] : g.in[x]) {
      const int y = forward ? g.edges[e].to : g.edges[e].from;
      if (via[y] != -1 || y == s) continue;
      via[y] = e;
      order.push_back(y);
      if (transitive) queue.push_back(y);
    }
  }
  for (int y : order) {
    std::vector<int> path;
    for (int at = y; at != s;) {
      const int e = via[at];
      path.push_back(e);
      at = forward ? g.edges[e].from : g.edges[e].to;
    }
    if (forward) std::reverse(path.begin(), path.end());
    paths.push_back(std::move(path));
  }
  return paths;
}

// The facts type(start, y) (forward) or type(x, start), shortest chain per other end, sorted
// by it; none with the other end equal to start (x R x is not listed).
std::vector<Fact> AxiomClosure::From(const RelationType& type, const std::string& start,
                                     bool forward) const {
  std::map<std::string, Fact> best;
  auto keep = [&](Fact f) {
    const std::string& other = forward ? f.object : f.subject;
    auto it = best.find(other);
    if (it == best.end() || f.assertion_ids.size() < it->second.assertion_ids.size()) {
      best[other] = std::move(f);
    }
  };
  const Graph g = Build(type);
  for (const auto& path : Reach(g, start, forward, /*transitive=*/false)) {
    keep(ToFact(g, type.name, path));
  }
  for (const RelationType* t : Chaining(type)) {
    const Graph chain = t == &type ? Graph() : Build(*t);
    const Graph& cg = t == &type ? g : chain;
    for (const auto& path : Reach(cg, start, forward, /*transitive=*/true)) {
      keep(ToFact(cg, type.name, path));
    }
  }
  std::vector<Fact> facts;
  for (auto& [other, f] : best) facts.push_back(std::move(f));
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
  std::vector<Fact> facts;
  if (!subject.empty()) {
    facts = From(*type, std::string(subject), /*forward=*/true);
    if (!object.empty()) std::erase_if(facts, [&](const Fact& f) { return f.object != object; });
  } else if (!object.empty()) {
    facts = From(*type, std::string(object), /*forward=*/false);
  } else {
    const Graph g = Build(*type);
    for (const std::string& s : g.names) {
      for (Fact& f : From(*type, s, /*forward=*/true)) facts.push_back(std::move(f));
    }
  }
  return facts;
}

std::vector<Fact> AxiomClosure::About(absl::string_view entity) const {
  std::vector<Fact> facts;
  const std::string e(entity);
  for (const RelationType& type : ontology_->relation_types()) {
    if (type.family == RelationFamily::kTopological) continue;
    for (bool forward : {true, false}) {
      for (Fact& f : From(type, e, forward)) facts.push_back(std::move(f));
    }
  }
  return facts;
}

namespace {

// Strongly connected components (Tarjan, iterative): the component of every node.
std::vector<int> Components(int n, const std::vector<std::vector<int>>& out,
                            const std::vector<int>& edge_to) {
  std::vector<int> index(n, -1), low(n, 0), comp(n, -1), stack;
  std::vector<bool> on_stack(n, false);
  int counter = 0, components = 0;
  for (int root = 0; root < n; ++root) {
    if (index[root] != -1) continue;
    std::vector<std::pair<int, std::size_t>> frames{{root, 0}};
    index[root] = low[root] = counter++;
    stack.push_back(root);
    on_stack[root] = true;
    while (!frames.empty()) {
      auto& [v, next] = frames.back();
      if (next < out[v].size()) {
        const int w = edge_to[out[v][next++]];
        if (index[w] == -1) {
          index[w] = low[w] = counter++;
          stack.push_back(w);
          on_stack[w] = true;
          frames.push_back({w, 0});
        } else if (on_stack[w]) {
          low[v] = std::min(low[v], index[w]);
        }
        continue;
      }
      if (low[v] == index[v]) {
        int w;
        do {
          w = stack.back();
          stack.pop_back();
          on_stack[w] = false;
          comp[w] = components;
        } while (w != v);
        ++components;
      }
      const int done = v;
      frames.pop_back();
      if (!frames.empty()) low[frames.back().first] = std::min(low[frames.back().first], low[done]);
    }
  }
  return comp;
}

}  // namespace

std::vector<AxiomViolation> AxiomClosure::Violations() const {
  // A cycle of above breaks irreflexivity at each of its entities and asymmetry at each pair,
  // for above and its inverse under: each set of assertions is reported once, irreflexive first.
  std::vector<AxiomViolation> violations;
  std::set<std::vector<std::string>> reported;
  auto add = [&](const std::string& relation, const std::string& axiom,
                 std::vector<std::string> ids, std::string message) {
    std::vector<std::string> key = ids;
    std::sort(key.begin(), key.end());
    key.erase(std::unique(key.begin(), key.end()), key.end());
    if (!reported.insert(key).second) return;
    violations.push_back({relation, axiom, std::move(key), std::move(message)});
  };
  auto ids_of = [&](const Graph& g, const std::vector<int>& path) {
    std::vector<std::string> ids;
    for (int e : path) ids.push_back(assertions_[g.edges[e].assertion].id);
    return ids;
  };
  for (bool irreflexive_pass : {true, false}) {
    for (const RelationType& type : ontology_->relation_types()) {
      if (type.family == RelationFamily::kTopological) continue;
      if (irreflexive_pass ? !type.irreflexive : !type.asymmetric) continue;
      const Graph g = Build(type);
      std::vector<int> edge_to;
      for (const Edge& e : g.edges) edge_to.push_back(e.to);
      // One step: an edge x -> x, or x -> y with y -> x.
      absl::flat_hash_map<std::pair<int, int>, int> by_pair;
      for (int e = 0; e < static_cast<int>(g.edges.size()); ++e) {
        by_pair.emplace(std::make_pair(g.edges[e].from, g.edges[e].to), e);
      }
      for (int e = 0; e < static_cast<int>(g.edges.size()); ++e) {
        const int x = g.edges[e].from, y = g.edges[e].to;
        if (irreflexive_pass && x == y) {
          add(type.name, "irreflexive", ids_of(g, {e}),
              absl::StrCat(type.name, " is irreflexive, but ", type.name, "(", g.names[x], ", ",
                           g.names[x], ") follows from assertion ", ids_of(g, {e})[0]));
        }
        auto back = by_pair.find({y, x});
        if (!irreflexive_pass && x < y && back != by_pair.end()) {
          std::vector<std::string> ids = ids_of(g, {e, back->second});
          add(type.name, "asymmetric", ids,
              absl::StrCat(type.name, " is asymmetric, but both ", type.name, "(", g.names[x], ", ",
                           g.names[y], ") and ", type.name, "(", g.names[y], ", ", g.names[x],
                           ") follow from assertions ", absl::StrJoin(ids, ", ")));
        }
      }
      // Chains: a cycle within a strongly connected component of a chaining type gives
      // type(x, x), and with it type(x, y) and type(y, x) for any two of its nodes.
      for (const RelationType* t : Chaining(type)) {
        const Graph chain = t == &type ? Graph() : Build(*t);
        const Graph& cg = t == &type ? g : chain;
        std::vector<int> to;
        for (const Edge& e : cg.edges) to.push_back(e.to);
        const std::vector<int> comp = Components(static_cast<int>(cg.names.size()), cg.out, to);
        std::set<int> seen;
        for (const Edge& e : cg.edges) {
          if (e.from == e.to || comp[e.from] != comp[e.to] || !seen.insert(comp[e.from]).second) {
            continue;
          }
          // The shortest cycle through e.from: e's target back to its source.
          std::vector<int> cycle;
          for (const auto& path : Reach(cg, cg.names[e.to], /*forward=*/true, true)) {
            if (cg.edges[path.back()].to == e.from) {
              cycle = path;
              break;
            }
          }
          cycle.insert(cycle.begin(), static_cast<int>(&e - cg.edges.data()));
          const std::vector<std::string> ids = ids_of(cg, cycle);
          const std::string& x = cg.names[e.from];
          const std::string& y = cg.names[e.to];
          if (irreflexive_pass) {
            add(type.name, "irreflexive", ids,
                absl::StrCat(type.name, " is irreflexive, but ", type.name, "(", x, ", ", x,
                             ") follows from assertions ", absl::StrJoin(ids, ", ")));
          } else {
            add(type.name, "asymmetric", ids,
                absl::StrCat(type.name, " is asymmetric, but both ", type.name, "(", x, ", ", y,
                             ") and ", type.name, "(", y, ", ", x, ") follow from assertions ",
                             absl::StrJoin(ids, ", ")));
          }
        }
      }
    }
  }
  return violations;
}

}  // namespace qstrr::reasoner
