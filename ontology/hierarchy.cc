#include "ontology/hierarchy.h"

#include <algorithm>
#include <utility>

#include "absl/container/flat_hash_map.h"
#include "absl/strings/string_view.h"
#include "boost/graph/adjacency_list.hpp"
#include "boost/graph/breadth_first_search.hpp"

namespace qstrr::ontology {

// Vertices are numbered in insertion order (vecS), edges go from a child to a parent.
struct Hierarchy::Impl {
  using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::bidirectionalS, std::string>;
  using Vertex = Graph::vertex_descriptor;

  Graph graph;
  absl::flat_hash_map<std::string, Vertex> index;

  std::optional<Vertex> Find(absl::string_view name) const {
    auto it = index.find(name);
    if (it == index.end()) return std::nullopt;
    return it->second;
  }

  // The vertices reachable from `start` along out-edges (up=true: parents) or in-edges, in
  // vertex order.
  std::vector<std::string> Reach(Vertex start, bool up, bool include_self) const {
    std::vector<bool> seen(boost::num_vertices(graph), false);
    std::vector<Vertex> stack = {start};
    seen[start] = true;
    while (!stack.empty()) {
      Vertex v = stack.back();
      stack.pop_back();
      auto visit = [&](Vertex w) {
        if (!seen[w]) {
          seen[w] = true;
          stack.push_back(w);
        }
      };
      if (up) {
        for (auto [e, end] = boost::out_edges(v, graph); e != end; ++e) {
          visit(boost::target(*e, graph));
        }
      } else {
        for (auto [e, end] = boost::in_edges(v, graph); e != end; ++e) {
          visit(boost::source(*e, graph));
        }
      }
    }
    if (!include_self) seen[start] = false;
    std::vector<std::string> out;
    for (Vertex v = 0; v < seen.size(); ++v) {
      if (seen[v]) out.push_back(graph[v]);
    }
    return out;
  }
};

Hierarchy::Hierarchy() : impl_(std::make_unique<Impl>()) {}
Hierarchy::~Hierarchy() = default;
Hierarchy::Hierarchy(const Hierarchy& other) : impl_(std::make_unique<Impl>(*other.impl_)) {}
Hierarchy& Hierarchy::operator=(const Hierarchy& other) {
  if (this != &other) impl_ = std::make_unique<Impl>(*other.impl_);
  return *this;
}
Hierarchy::Hierarchy(Hierarchy&&) noexcept = default;
Hierarchy& Hierarchy::operator=(Hierarchy&&) noexcept = default;

bool Hierarchy::AddNode(absl::string_view name) {
  if (impl_->index.contains(name)) return false;
  Impl::Vertex v = boost::add_vertex(std::string(name), impl_->graph);
  impl_->index.emplace(std::string(name), v);
  return true;
}

bool Hierarchy::Contains(absl::string_view name) const { return impl_->index.contains(name); }

size_t Hierarchy::size() const { return boost::num_vertices(impl_->graph); }

void Hierarchy::AddEdge(absl::string_view child, absl::string_view parent) {
  boost::add_edge(*impl_->Find(child), *impl_->Find(parent), impl_->graph);
}

std::optional<std::vector<std::string>> Hierarchy::FindCycle() const {
  const auto& g = impl_->graph;
  const size_t n = boost::num_vertices(g);
  enum Color { kWhite, kGrey, kBlack };
  std::vector<Color> color(n, kWhite);
  std::vector<Impl::Vertex> parent(n, 0);
  for (Impl::Vertex root = 0; root < n; ++root) {
    if (color[root] != kWhite) continue;
    // Iterative DFS; each frame is a vertex and the position in its out-edge list.
    std::vector<std::pair<Impl::Vertex, Impl::Graph::out_edge_iterator>> stack;
    color[root] = kGrey;
    stack.emplace_back(root, boost::out_edges(root, g).first);
    while (!stack.empty()) {
      auto& [v, it] = stack.back();
      if (it == boost::out_edges(v, g).second) {
        color[v] = kBlack;
        stack.pop_back();
        continue;
      }
      Impl::Vertex w = boost::target(*it, g);
      ++it;
      if (color[w] == kGrey) {
        std::vector<std::string> cycle = {g[w]};
        for (Impl::Vertex u = v; u != w; u = parent[u]) cycle.push_back(g[u]);
        std::reverse(cycle.begin() + 1, cycle.end());
        cycle.push_back(g[w]);
        return cycle;
      }
      if (color[w] == kWhite) {
        color[w] = kGrey;
        parent[w] = v;
        stack.emplace_back(w, boost::out_edges(w, g).first);
      }
    }
  }
  return std::nullopt;
}

bool Hierarchy::IsA(absl::string_view name, absl::string_view ancestor) const {
  auto v = impl_->Find(name);
  auto a = impl_->Find(ancestor);
  if (!v || !a) return false;
  if (*v == *a) return true;
  // Breadth-first search upwards from v, stopping as soon as the ancestor is found.
  struct Found {};
  struct Visitor : boost::default_bfs_visitor {
    Impl::Vertex goal;
    void discover_vertex(Impl::Vertex u, const Impl::Graph&) const {
      if (u == goal) throw Found{};
    }
  } visitor;
  visitor.goal = *a;
  std::vector<boost::default_color_type> colors(boost::num_vertices(impl_->graph));
  try {
    boost::breadth_first_search(
        impl_->graph, *v,
        boost::visitor(visitor).color_map(boost::make_iterator_property_map(
            colors.begin(), boost::get(boost::vertex_index, impl_->graph))));
  } catch (const Found&) {
    return true;
  }
  return false;
}

std::vector<std::string> Hierarchy::Descendants(absl::string_view name, bool include_self) const {
  auto v = impl_->Find(name);
  if (!v) return {};
  return impl_->Reach(*v, /*up=*/false, include_self);
}

std::vector<std::string> Hierarchy::Ancestors(absl::string_view name, bool include_self) const {
  auto v = impl_->Find(name);
  if (!v) return {};
  return impl_->Reach(*v, /*up=*/true, include_self);
}

std::vector<std::string> Hierarchy::Parents(absl::string_view name) const {
  auto v = impl_->Find(name);
  std::vector<std::string> out;
  if (!v) return out;
  for (auto [e, end] = boost::out_edges(*v, impl_->graph); e != end; ++e) {
    out.push_back(impl_->graph[boost::target(*e, impl_->graph)]);
  }
  return out;
}

std::vector<std::string> Hierarchy::TopologicalOrder() const {
  // Kahn's algorithm over parent edges, taking the lowest-numbered ready vertex first.
  const auto& g = impl_->graph;
  const size_t n = boost::num_vertices(g);
  std::vector<size_t> pending(n);
  for (Impl::Vertex v = 0; v < n; ++v) pending[v] = boost::out_degree(v, g);
  std::vector<std::string> out;
  std::vector<bool> done(n, false);
  while (out.size() < n) {
    bool progressed = false;
    for (Impl::Vertex v = 0; v < n; ++v) {
      if (done[v] || pending[v] != 0) continue;
      done[v] = true;
      out.push_back(g[v]);
      for (auto [e, end] = boost::in_edges(v, g); e != end; ++e) {
        --pending[boost::source(*e, g)];
      }
      progressed = true;
      break;
    }
    if (!progressed) break;  // a cycle: the precondition was broken
  }
  return out;
}

}  // namespace qstrr::ontology
