// A hierarchy of named nodes (a DAG of "is-a" edges from a child to each of its parents), used
// for the concept hierarchy CH and the relation hierarchy RH. Boost.Graph is kept inside.
//
// Thread safety: const methods may be called concurrently; mutation needs exclusive access.
#ifndef QSTRR_ONTOLOGY_HIERARCHY_H_
#define QSTRR_ONTOLOGY_HIERARCHY_H_

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/strings/string_view.h"

namespace qstrr::ontology {

class Hierarchy {
 public:
  Hierarchy();
  ~Hierarchy();
  Hierarchy(const Hierarchy& other);
  Hierarchy& operator=(const Hierarchy& other);
  Hierarchy(Hierarchy&&) noexcept;
  Hierarchy& operator=(Hierarchy&&) noexcept;

  // Adds a node without edges. Returns false (and changes nothing) if it exists.
  bool AddNode(absl::string_view name);
  bool Contains(absl::string_view name) const;
  size_t size() const;

  // Adds the edge child -> parent. \pre both nodes exist.
  void AddEdge(absl::string_view child, absl::string_view parent);

  // A cycle of edges if there is one, as the names along it with the first repeated at the end
  // ("A", "B", "A"); nullopt for a DAG.
  std::optional<std::vector<std::string>> FindCycle() const;

  // True when `ancestor` is `name` or reachable from it along parent edges. False for unknown
  // names.
  bool IsA(absl::string_view name, absl::string_view ancestor) const;

  // Every node that is-a `name` (it included when include_self), in insertion order. Empty for
  // an unknown name.
  std::vector<std::string> Descendants(absl::string_view name, bool include_self) const;

  // Every node that `name` is-a (it included when include_self), in insertion order.
  std::vector<std::string> Ancestors(absl::string_view name, bool include_self) const;

  // The direct parents of `name`, in the order they were added.
  std::vector<std::string> Parents(absl::string_view name) const;

  // All nodes, parents before their children (ties in insertion order). \pre no cycle.
  std::vector<std::string> TopologicalOrder() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace qstrr::ontology

#endif  // QSTRR_ONTOLOGY_HIERARCHY_H_
