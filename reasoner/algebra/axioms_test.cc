#include "reasoner/algebra/axioms.h"

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "reasoner/test_ontology.h"

namespace qstrr::reasoner {
namespace {

using ::testing::ElementsAre;
using ::testing::IsEmpty;
using ::testing::UnorderedElementsAre;

ontology::Ontology DefaultOntology() {
  ontology::Ontology o = DefaultOntologyForTests();
  // A specialisation of above, to check that its assertions count as above.
  ontology::RelationType directly;
  directly.name = "directly_above";
  directly.parents = {"above"};
  EXPECT_TRUE(o.AddRelationType(directly).ok());
  return o;
}

ontology::RelationType Type(std::string name, std::vector<std::string> parents) {
  ontology::RelationType t;
  t.name = std::move(name);
  t.parents = std::move(parents);
  return t;
}

ontology::Ontology ExtendedOntology() {
  ontology::Ontology o = DefaultOntologyForTests();
  // higher (not transitive) > lifted (transitive); linked > joined (symmetric) > welded;
  // lower > lo (inverse of hi) ; hi > directly_hi.
  ontology::RelationType higher = Type("higher", {});
  higher.family = ontology::RelationFamily::kSemantic;
  EXPECT_TRUE(o.AddRelationType(higher).ok());
  ontology::RelationType lifted = Type("lifted", {"higher"});
  lifted.transitive = true;
  EXPECT_TRUE(o.AddRelationType(lifted).ok());
  ontology::RelationType linked = Type("linked", {});
  linked.family = ontology::RelationFamily::kSemantic;
  EXPECT_TRUE(o.AddRelationType(linked).ok());
  ontology::RelationType joined = Type("joined", {"linked"});
  joined.symmetric = true;
  EXPECT_TRUE(o.AddRelationType(joined).ok());
  EXPECT_TRUE(o.AddRelationType(Type("welded", {"joined"})).ok());
  ontology::RelationType lower = Type("lower", {});
  lower.family = ontology::RelationFamily::kSemantic;
  EXPECT_TRUE(o.AddRelationType(lower).ok());
  ontology::RelationType hi = Type("hi", {});
  hi.family = ontology::RelationFamily::kSemantic;
  EXPECT_TRUE(o.AddRelationType(hi).ok());
  ontology::RelationType lo = Type("lo", {"lower"});
  lo.inverse_of = "hi";
  EXPECT_TRUE(o.AddRelationType(lo).ok());
  EXPECT_TRUE(o.AddRelationType(Type("directly_hi", {"hi"})).ok());
  return o;
}

ontology::RelationAssertion A(std::string id, std::string s, std::string r, std::string o) {
  ontology::RelationAssertion a;
  a.id = std::move(id);
  a.subject_id = std::move(s);
  a.relation = std::move(r);
  a.object_id = std::move(o);
  return a;
}

// "subject relation object" of each fact.
std::vector<std::string> Triples(const std::vector<Fact>& facts) {
  std::vector<std::string> out;
  for (const Fact& f : facts) out.push_back(f.subject + " " + f.relation + " " + f.object);
  return out;
}

TEST(AxiomClosure, InverseTransitiveAndHierarchy) {
  const ontology::Ontology o = DefaultOntology();
  AxiomClosure c(&o, {A("1", "roof", "directly_above", "ceiling"),
                      A("2", "floor", "under", "ceiling"), A("3", "slab", "under", "floor"),
                      A("4", "room", "NTPP", "storey")});  // topological: not this module's
  auto above = c.Holds("above", "roof", "");
  ASSERT_TRUE(above.ok());
  EXPECT_THAT(Triples(*above),
              ElementsAre("roof above ceiling", "roof above floor", "roof above slab"));
  EXPECT_THAT(above->back().assertion_ids, ElementsAre("1", "2", "3"));
  EXPECT_EQ(above->back().rule, "transitive");
  EXPECT_EQ(above->front().rule, "asserted as directly_above");
  auto under = c.Holds("under", "", "ceiling");
  ASSERT_TRUE(under.ok());
  EXPECT_THAT(Triples(*under), UnorderedElementsAre("floor under ceiling", "slab under ceiling"));
  // directly_above is not transitive and has no inverse: only its own assertion.
  EXPECT_THAT(Triples(*c.Holds("directly_above", "", "")),
              ElementsAre("roof directly_above ceiling"));
  EXPECT_THAT(c.Violations(), IsEmpty());
}

TEST(AxiomClosure, SymmetricAndNotTransitive) {
  const ontology::Ontology o = DefaultOntology();
  AxiomClosure c(&o, {A("1", "w1", "parallel", "w2"), A("2", "w2", "parallel", "w3")});
  EXPECT_THAT(Triples(*c.Holds("parallel", "w2", "")),
              UnorderedElementsAre("w2 parallel w1", "w2 parallel w3"));
  // parallel is not declared transitive, so w1 parallel w3 is not inferred.
  EXPECT_THAT(Triples(*c.Holds("parallel", "w1", "")), ElementsAre("w1 parallel w2"));
  EXPECT_EQ((*c.Holds("parallel", "w2", "w1")).front().rule, "symmetric");
}

TEST(AxiomClosure, ViolationsOfIrreflexiveAndAsymmetric) {
  const ontology::Ontology o = DefaultOntology();
  AxiomClosure cycle(
      &o, {A("1", "a", "above", "b"), A("2", "b", "above", "c"), A("3", "c", "above", "a")});
  auto v = cycle.Violations();
  ASSERT_EQ(v.size(), 1u);  // one set of assertions, reported once
  EXPECT_EQ(v.front().axiom, "irreflexive");
  EXPECT_THAT(v.front().assertion_ids, UnorderedElementsAre("1", "2", "3"));
  // above(a, b) with under(a, b): b above a by the inverse, so both directions hold (and, above
  // being transitive, a above a: reported as that).
  AxiomClosure both(&o, {A("1", "a", "above", "b"), A("2", "a", "under", "b")});
  auto w = both.Violations();
  ASSERT_EQ(w.size(), 1u);
  EXPECT_THAT(w.front().assertion_ids, UnorderedElementsAre("1", "2"));
  EXPECT_THAT(AxiomClosure(&o, {A("1", "a", "above", "b")}).Violations(), IsEmpty());
}

TEST(AxiomClosure, RefusesTopologicalAndUnknownRelations) {
  const ontology::Ontology o = DefaultOntology();
  AxiomClosure c(&o, {});
  EXPECT_EQ(c.Holds("P", "", "").status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(c.Holds("nearby", "", "").status().code(), absl::StatusCode::kInvalidArgument);
}

TEST(AxiomClosure, AboutListsEveryRelationOfAnEntity) {
  const ontology::Ontology o = DefaultOntology();
  AxiomClosure c(&o, {A("1", "a", "above", "b"), A("2", "b", "parallel", "c")});
  EXPECT_THAT(Triples(c.About("b")),
              UnorderedElementsAre("a above b", "b under a", "b parallel c", "c parallel b"));
}

TEST(AxiomHierarchy, TransitiveSubrelationOfANonTransitiveType) {
  const ontology::Ontology o = ExtendedOntology();
  AxiomClosure c(&o, {A("1", "a", "lifted", "b"), A("2", "b", "lifted", "c")});
  EXPECT_THAT(Triples(*c.Holds("higher", "a", "")),
              UnorderedElementsAre("a higher b", "a higher c"));  // lifted(a, c) => higher(a, c)
}

TEST(AxiomHierarchy, SymmetricIntermediateAncestor) {
  const ontology::Ontology o = ExtendedOntology();
  AxiomClosure c(&o, {A("1", "w1", "welded", "w2")});
  EXPECT_THAT(Triples(*c.Holds("linked", "w2", "")), UnorderedElementsAre("w2 linked w1"));
}

TEST(AxiomHierarchy, InverseOfAnAncestor) {
  const ontology::Ontology o = ExtendedOntology();
  AxiomClosure c(&o, {A("1", "a", "directly_hi", "b")});
  EXPECT_THAT(Triples(*c.Holds("lower", "b", "")), UnorderedElementsAre("b lower a"));
}

TEST(AxiomHierarchy, ReflexiveRelationsListNoSelfFacts) {
  const ontology::Ontology o = ExtendedOntology();
  AxiomClosure c(&o, {A("1", "a", "equal_height", "b")});
  EXPECT_THAT(Triples(*c.Holds("equal_height", "a", "a")), IsEmpty());
}

// A chain of 400 above assertions: a question about one entity searches from it only.
TEST(AxiomHierarchy, LongChains) {
  const ontology::Ontology o = ExtendedOntology();
  std::vector<ontology::RelationAssertion> chain;
  for (int i = 0; i < 400; ++i) {
    chain.push_back(
        A("h" + std::to_string(i), "f" + std::to_string(i), "above", "f" + std::to_string(i + 1)));
  }
  AxiomClosure c(&o, std::move(chain));
  EXPECT_THAT(c.About("nobody"), IsEmpty());
  auto above = c.Holds("above", "f0", "");
  ASSERT_TRUE(above.ok());
  EXPECT_EQ(above->size(), 400u);
  auto last =
      std::find_if(above->begin(), above->end(), [](const Fact& f) { return f.object == "f400"; });
  ASSERT_NE(last, above->end());
  EXPECT_EQ(last->assertion_ids.size(), 400u);  // f0 above f400 through every link
  EXPECT_THAT(c.Violations(), IsEmpty());
}

}  // namespace
}  // namespace qstrr::reasoner
