#include "ontology/hierarchy.h"

#include <string>
#include <utility>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace qstrr::ontology {
namespace {

using ::testing::ElementsAre;
using ::testing::IsEmpty;
using ::testing::Optional;

// Builds a hierarchy from nodes (in insertion order) and child -> parent edges.
Hierarchy Make(const std::vector<std::string>& nodes,
               const std::vector<std::pair<std::string, std::string>>& edges) {
  Hierarchy h;
  for (const std::string& n : nodes) EXPECT_TRUE(h.AddNode(n)) << n;
  for (const auto& [child, parent] : edges) h.AddEdge(child, parent);
  return h;
}

// Chair is-a Furniture and OPI, both of which are PhysicalObjects; Space stands apart. The
// children are inserted before their parents so that insertion order and topological order
// differ.
Hierarchy Diamond() {
  return Make({"Chair", "Furniture", "OPI", "PhysicalObject", "Table", "Space"},
              {{"Chair", "Furniture"},
               {"Chair", "OPI"},
               {"Furniture", "PhysicalObject"},
               {"OPI", "PhysicalObject"},
               {"Table", "Furniture"}});
}

TEST(HierarchyTest, AddNodeRefusesDuplicates) {
  Hierarchy h;
  EXPECT_TRUE(h.AddNode("Room"));
  EXPECT_FALSE(h.AddNode("Room"));
  EXPECT_EQ(h.size(), 1u);
  EXPECT_TRUE(h.Contains("Room"));
  EXPECT_FALSE(h.Contains("room"));
}

TEST(HierarchyTest, DescendantsInInsertionOrder) {
  Hierarchy h = Diamond();
  EXPECT_THAT(h.Descendants("PhysicalObject", /*include_self=*/false),
              ElementsAre("Chair", "Furniture", "OPI", "Table"));
  EXPECT_THAT(h.Descendants("PhysicalObject", /*include_self=*/true),
              ElementsAre("Chair", "Furniture", "OPI", "PhysicalObject", "Table"));
  EXPECT_THAT(h.Descendants("Furniture", false), ElementsAre("Chair", "Table"));
  EXPECT_THAT(h.Descendants("Chair", false), IsEmpty());
  EXPECT_THAT(h.Descendants("Chair", true), ElementsAre("Chair"));
  EXPECT_THAT(h.Descendants("Unknown", true), IsEmpty());
}

TEST(HierarchyTest, AncestorsAcrossMultipleParents) {
  Hierarchy h = Diamond();
  EXPECT_THAT(h.Ancestors("Chair", false), ElementsAre("Furniture", "OPI", "PhysicalObject"));
  EXPECT_THAT(h.Ancestors("Table", true), ElementsAre("Furniture", "PhysicalObject", "Table"));
  EXPECT_THAT(h.Ancestors("Space", false), IsEmpty());
  EXPECT_THAT(h.Ancestors("Unknown", true), IsEmpty());
}

TEST(HierarchyTest, ParentsInTheOrderAdded) {
  Hierarchy h = Diamond();
  EXPECT_THAT(h.Parents("Chair"), ElementsAre("Furniture", "OPI"));
  EXPECT_THAT(h.Parents("PhysicalObject"), IsEmpty());
  EXPECT_THAT(h.Parents("Unknown"), IsEmpty());
}

TEST(HierarchyTest, IsA) {
  Hierarchy h = Diamond();
  struct Case {
    const char* name;
    const char* ancestor;
    bool expected;
  };
  const Case cases[] = {
      {"Chair", "Chair", true},           // reflexive
      {"Chair", "Furniture", true},       // first parent
      {"Chair", "OPI", true},             // second parent
      {"Chair", "PhysicalObject", true},  // through either parent
      {"Table", "PhysicalObject", true},
      {"Table", "OPI", false},        // a sibling's parent
      {"Furniture", "Chair", false},  // downwards
      {"PhysicalObject", "Furniture", false},
      {"Space", "PhysicalObject", false},  // another root
      {"Unknown", "PhysicalObject", false},
      {"Chair", "Unknown", false},
      {"Unknown", "Unknown", false},
  };
  for (const Case& c : cases) {
    EXPECT_EQ(h.IsA(c.name, c.ancestor), c.expected) << c.name << " is-a " << c.ancestor;
  }
}

TEST(HierarchyTest, TopologicalOrderPutsParentsFirst) {
  Hierarchy h = Diamond();
  // Each step takes the lowest-numbered node whose parents are all placed.
  EXPECT_THAT(h.TopologicalOrder(),
              ElementsAre("PhysicalObject", "Furniture", "OPI", "Chair", "Table", "Space"));
}

TEST(HierarchyTest, TopologicalOrderOfALongerChainInsertedBackwards) {
  Hierarchy h =
      Make({"NTPP", "PP", "P", "O", "C"}, {{"NTPP", "PP"}, {"PP", "P"}, {"P", "O"}, {"O", "C"}});
  std::vector<std::string> order = h.TopologicalOrder();
  EXPECT_THAT(order, ElementsAre("C", "O", "P", "PP", "NTPP"));
}

TEST(HierarchyTest, NoCycleInADag) {
  EXPECT_EQ(Diamond().FindCycle(), std::nullopt);
  EXPECT_EQ(Hierarchy().FindCycle(), std::nullopt);
}

TEST(HierarchyTest, FindCycleNamesTheCycleAlongIsAEdges) {
  // A is-a C is-a B is-a A.
  Hierarchy h = Make({"A", "B", "C"}, {{"A", "C"}, {"C", "B"}, {"B", "A"}});
  EXPECT_THAT(h.FindCycle(), Optional(ElementsAre("A", "C", "B", "A")));
}

TEST(HierarchyTest, FindCycleOfASelfLoop) {
  Hierarchy h = Make({"Root", "Loop"}, {{"Loop", "Root"}, {"Loop", "Loop"}});
  EXPECT_THAT(h.FindCycle(), Optional(ElementsAre("Loop", "Loop")));
}

TEST(HierarchyTest, FindCycleBelowAnAcyclicPart) {
  // The cycle X -> Y -> Z -> Y is reached from X, which is not on it; the DAG part before it is
  // explored first.
  Hierarchy h = Make({"Root", "Leaf", "X", "Y", "Z"},
                     {{"Leaf", "Root"}, {"X", "Y"}, {"Y", "Z"}, {"Z", "Y"}, {"Z", "Root"}});
  EXPECT_THAT(h.FindCycle(), Optional(ElementsAre("Y", "Z", "Y")));
}

TEST(HierarchyTest, CopiesAreIndependent) {
  Hierarchy original = Diamond();
  Hierarchy copy = original;
  ASSERT_TRUE(copy.AddNode("Bench"));
  copy.AddEdge("Bench", "Furniture");
  EXPECT_TRUE(copy.IsA("Bench", "PhysicalObject"));
  EXPECT_FALSE(original.Contains("Bench"));
  EXPECT_THAT(original.Descendants("Furniture", false), ElementsAre("Chair", "Table"));

  Hierarchy assigned;
  assigned = copy;
  EXPECT_THAT(assigned.Descendants("Furniture", false), ElementsAre("Chair", "Table", "Bench"));

  Hierarchy moved = std::move(copy);
  EXPECT_EQ(moved.size(), 7u);
  EXPECT_TRUE(moved.IsA("Chair", "OPI"));
}

}  // namespace
}  // namespace qstrr::ontology
