#include "ontology/ontology_format.h"

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/match.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace qstrr::ontology {
namespace {

using ::testing::Contains;
using ::testing::ElementsAre;
using ::testing::IsEmpty;
using ::testing::IsSupersetOf;
using ::testing::Not;
using ::testing::UnorderedElementsAre;

// Definitions compared as written, without where they came from.
void ExpectSameDefinitions(const Definitions& a, const Definitions& b) {
  ASSERT_EQ(a.concepts.size(), b.concepts.size());
  for (size_t i = 0; i < a.concepts.size(); ++i) {
    const Concept &x = a.concepts[i], &y = b.concepts[i];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.parents, y.parents) << x.name;
    EXPECT_EQ(x.qualitative_type, y.qualitative_type) << x.name;
    EXPECT_EQ(x.doc, y.doc) << x.name;
  }
  ASSERT_EQ(a.relation_types.size(), b.relation_types.size());
  for (size_t i = 0; i < a.relation_types.size(); ++i) {
    const RelationType &x = a.relation_types[i], &y = b.relation_types[i];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.parents, y.parents) << x.name;
    EXPECT_EQ(x.family, y.family) << x.name;
    EXPECT_EQ(x.transitive, y.transitive) << x.name;
    EXPECT_EQ(x.symmetric, y.symmetric) << x.name;
    EXPECT_EQ(x.reflexive, y.reflexive) << x.name;
    EXPECT_EQ(x.irreflexive, y.irreflexive) << x.name;
    EXPECT_EQ(x.asymmetric, y.asymmetric) << x.name;
    EXPECT_EQ(x.inverse_of, y.inverse_of) << x.name;
    EXPECT_EQ(x.doc, y.doc) << x.name;
  }
  ASSERT_EQ(a.event_types.size(), b.event_types.size());
  for (size_t i = 0; i < a.event_types.size(); ++i) {
    const EventType &x = a.event_types[i], &y = b.event_types[i];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.sequence, y.sequence) << x.name;
    EXPECT_EQ(x.subject_concept, y.subject_concept) << x.name;
    EXPECT_EQ(x.object_concept, y.object_concept) << x.name;
    EXPECT_EQ(x.doc, y.doc) << x.name;
  }
}

TEST(OntologyFormatTest, ParsesEachKindOfDefinition) {
  constexpr char kText[] =
      "# A comment line\n"
      "\n"
      "concept Chair is_a=Furniture,OPI type=real_physical_object doc=\"A seat for one.\"\n"
      "   relation TPP  is_a=PP family=topological axioms=irreflexive,asymmetric inverse=TPPi\n"
      "event onEnter sequence=DC,EC,PO subject=PhysicalObject object=Space doc=\"in\"  # enters\n"
      "relation all family=semantic axioms=transitive,symmetric,reflexive\n"
      "relation none family=quantitative axioms=irreflexive,asymmetric\n";
  auto parsed = ParseOntologyText(kText, "onto/x.qont");
  ASSERT_TRUE(parsed.ok()) << parsed.status();

  ASSERT_EQ(parsed->concepts.size(), 1u);
  const Concept& chair = parsed->concepts[0];
  EXPECT_EQ(chair.name, "Chair");
  EXPECT_THAT(chair.parents, ElementsAre("Furniture", "OPI"));
  EXPECT_EQ(chair.qualitative_type, QualitativeType::kRealPhysicalObject);
  EXPECT_EQ(chair.doc, "A seat for one.");
  EXPECT_EQ(chair.location.ToString(), "onto/x.qont:3");

  ASSERT_EQ(parsed->relation_types.size(), 3u);
  const RelationType& tpp = parsed->relation_types[0];
  EXPECT_EQ(tpp.name, "TPP");
  EXPECT_THAT(tpp.parents, ElementsAre("PP"));
  EXPECT_EQ(tpp.family, RelationFamily::kTopological);
  EXPECT_TRUE(tpp.irreflexive);
  EXPECT_TRUE(tpp.asymmetric);
  EXPECT_FALSE(tpp.transitive || tpp.symmetric || tpp.reflexive);
  EXPECT_EQ(tpp.inverse_of, "TPPi");
  EXPECT_EQ(tpp.location.ToString(), "onto/x.qont:4");
  const RelationType& all = parsed->relation_types[1];
  EXPECT_TRUE(all.transitive && all.symmetric && all.reflexive);
  EXPECT_FALSE(all.irreflexive || all.asymmetric);
  EXPECT_EQ(all.family, RelationFamily::kSemantic);
  EXPECT_EQ(parsed->relation_types[2].family, RelationFamily::kQuantitative);

  ASSERT_EQ(parsed->event_types.size(), 1u);
  const EventType& enter = parsed->event_types[0];
  EXPECT_EQ(enter.name, "onEnter");
  EXPECT_THAT(enter.sequence, ElementsAre("DC", "EC", "PO"));
  EXPECT_EQ(enter.subject_concept, "PhysicalObject");
  EXPECT_EQ(enter.object_concept, "Space");
  EXPECT_EQ(enter.doc, "in");
  EXPECT_EQ(enter.location.ToString(), "onto/x.qont:5");
}

TEST(OntologyFormatTest, OmittedAttributesStayUnset) {
  auto parsed = ParseOntologyText("concept Room is_a=Space\nrelation O is_a=C\n", "f");
  ASSERT_TRUE(parsed.ok()) << parsed.status();
  EXPECT_EQ(parsed->concepts[0].qualitative_type, std::nullopt);
  EXPECT_EQ(parsed->concepts[0].doc, "");
  EXPECT_EQ(parsed->relation_types[0].family, std::nullopt);
  EXPECT_EQ(parsed->relation_types[0].inverse_of, "");
}

TEST(OntologyFormatTest, QuotedValues) {
  auto parsed = ParseOntologyText(
      "concept A type=empty_space doc=\"say \\\"hi\\\" # not a comment, a\\\\b\"\n"
      "concept B type=empty_space doc=\"\"\n"
      "concept C type=empty_space doc=\"crlf\"\r\n",
      "f");
  ASSERT_TRUE(parsed.ok()) << parsed.status();
  EXPECT_EQ(parsed->concepts[0].doc, "say \"hi\" # not a comment, a\\b");
  EXPECT_EQ(parsed->concepts[1].doc, "");
  EXPECT_EQ(parsed->concepts[2].doc, "crlf");
}

TEST(OntologyFormatTest, EmptyListsAndCommentsOnly) {
  auto parsed = ParseOntologyText("# nothing\n   \n\t# still nothing\n", "f");
  ASSERT_TRUE(parsed.ok()) << parsed.status();
  EXPECT_THAT(parsed->concepts, IsEmpty());
  EXPECT_THAT(parsed->relation_types, IsEmpty());
  EXPECT_THAT(parsed->event_types, IsEmpty());

  parsed = ParseOntologyText("concept A is_a= type=empty_space\nconcept B is_a=A,,\n", "f");
  ASSERT_TRUE(parsed.ok()) << parsed.status();
  EXPECT_THAT(parsed->concepts[0].parents, IsEmpty());
  EXPECT_THAT(parsed->concepts[1].parents, ElementsAre("A"));
}

TEST(OntologyFormatTest, SyntaxErrorsNameTheLine) {
  struct Case {
    const char* name;
    const char* text;
    const char* message;
  };
  const Case cases[] = {
      {"unterminated quote", "# ok\nconcept A type=empty_space\nconcept B doc=\"open",
       "t.qont:3: unterminated quote opened at column 15"},
      {"unknown concept attribute", "concept A colour=red",
       "t.qont:1: unknown attribute 'colour' for a concept"},
      {"unknown relation attribute", "\nrelation r family=semantic transitive=yes",
       "t.qont:2: unknown attribute 'transitive' for a relation"},
      {"unknown event attribute", "event e sequence=DC,EC when=now",
       "t.qont:1: unknown attribute 'when' for an event"},
      {"unknown kind", "konzept Chair type=real_physical_object",
       "t.qont:1: unknown definition 'konzept' (one of: concept, relation, event)"},
      {"missing name", "concept", "t.qont:1: 'concept' needs a name"},
      {"name given as a key", "relation name=above", "t.qont:1: 'relation' needs a name"},
      {"bare word", "concept A type=empty_space transitive",
       "t.qont:1: unexpected word 'transitive' (attributes are key=value)"},
      {"unknown type", "concept A type=solid",
       "t.qont:1: type=solid: unknown qualitative type 'solid' (one of: real_physical_object, "
       "functional_space, operational_space, range_space, empty_space)"},
      {"unknown family", "relation r family=spatial",
       "t.qont:1: family=spatial: unknown relation family 'spatial' (one of: topological, "
       "semantic, quantitative)"},
      {"unknown axiom", "relation r family=semantic axioms=symmetric,antisymmetric",
       "t.qont:1: unknown axiom 'antisymmetric' (one of: transitive, symmetric, reflexive, "
       "irreflexive, asymmetric)"},
      {"= without a key", "concept A =x", "t.qont:1: '=' without a key at column 11"},
      {"quote without a key", "concept A \"doc\"",
       "t.qont:1: unexpected '\"' at column 11 (quotes only follow key=)"},
  };
  for (const Case& c : cases) {
    auto parsed = ParseOntologyText(c.text, "t.qont");
    ASSERT_FALSE(parsed.ok()) << c.name;
    EXPECT_EQ(parsed.status().code(), absl::StatusCode::kInvalidArgument) << c.name;
    EXPECT_EQ(std::string(parsed.status().message()), c.message) << c.name;
  }
}

TEST(OntologyFormatTest, FormatsOneDefinitionALine) {
  Concept chair;
  chair.name = "Chair";
  chair.parents = {"Furniture", "OPI"};
  chair.doc = "A \"seat\"\nfor one";
  EXPECT_EQ(FormatConcept(chair),
            "concept Chair is_a=Furniture,OPI doc=\"A \\\"seat\\\" for one\"");

  Concept space;
  space.name = "Space";
  space.qualitative_type = QualitativeType::kEmptySpace;
  EXPECT_EQ(FormatConcept(space), "concept Space type=empty_space");

  RelationType p;
  p.name = "P";
  p.parents = {"O"};
  p.family = RelationFamily::kTopological;
  p.reflexive = true;
  p.transitive = true;
  p.inverse_of = "Pi";
  EXPECT_EQ(FormatRelationType(p),
            "relation P is_a=O family=topological axioms=transitive,reflexive inverse=Pi");

  EventType enter;
  enter.name = "onEnter";
  enter.sequence = {"DC", "EC", "PO"};
  enter.object_concept = "Space";
  EXPECT_EQ(FormatEventType(enter), "event onEnter sequence=DC,EC,PO object=Space");
}

TEST(OntologyFormatTest, FormatThenParseGivesTheSameDefinitions) {
  Definitions d;
  Concept a;
  a.name = "Thing";
  a.qualitative_type = QualitativeType::kRealPhysicalObject;
  a.doc = "quotes \" and backslashes \\ and # hashes";
  Concept b;
  b.name = "Chair";
  b.parents = {"Thing", "Seat"};
  Concept c;
  c.name = "Seat";
  c.parents = {"Thing"};
  c.qualitative_type = QualitativeType::kFunctionalSpace;
  d.concepts = {a, b, c};
  RelationType r;
  r.name = "above";
  r.family = RelationFamily::kSemantic;
  r.transitive = r.irreflexive = r.asymmetric = true;
  r.inverse_of = "under";
  r.doc = "higher";
  RelationType s;
  s.name = "near";
  s.parents = {"above"};
  s.symmetric = s.reflexive = true;
  d.relation_types = {r, s};
  EventType e;
  e.name = "onEnter";
  e.sequence = {"DC", "EC", "PO"};
  e.subject_concept = "Thing";
  e.object_concept = "Seat";
  e.doc = "enters";
  EventType f;
  f.name = "bare";
  f.sequence = {"PO", "EC"};
  d.event_types = {e, f};

  const std::string text = FormatOntology(d);
  auto parsed = ParseOntologyText(text, "round-trip");
  ASSERT_TRUE(parsed.ok()) << parsed.status() << "\n" << text;
  ExpectSameDefinitions(*parsed, d);
  // And formatting again gives the same text.
  EXPECT_EQ(FormatOntology(*parsed), text);
}

TEST(OntologyFormatTest, ReadingAMissingFileIsNotFound) {
  auto read = ReadOntologyFile("/nonexistent/dir/missing.qont");
  EXPECT_EQ(read.status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(std::string(read.status().message()),
            "cannot read ontology file '/nonexistent/dir/missing.qont'");
  EXPECT_EQ(LoadOntologyFile("/nonexistent/dir/missing.qont").status().code(),
            absl::StatusCode::kNotFound);
}

TEST(OntologyFormatTest, LoadErrorsNameThePathAndLine) {
  const std::string path = ::testing::TempDir() + "/ontology_format_test_cycle.qont";
  {
    std::ofstream out(path);
    out << "concept Thing type=real_physical_object\n"
           "# a cycle below\n"
           "concept A is_a=B\n"
           "concept B is_a=A\n";
  }
  auto loaded = LoadOntologyFile(path);
  ASSERT_FALSE(loaded.ok());
  EXPECT_EQ(loaded.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(std::string(loaded.status().message()),
            path + ":3: cycle in the concept hierarchy: A -> B -> A");

  {
    std::ofstream out(path);
    out << "concept Thing type=real_physical_object\nconcept A is_a=Thing doc=\"open\n";
  }
  loaded = LoadOntologyFile(path);
  EXPECT_EQ(std::string(loaded.status().message()),
            path + ":2: unterminated quote opened at column 26");
  std::remove(path.c_str());
}

// ---------------------------------------------------------------------------------------------
// The default ontology, ontology/default.qont.

class DefaultOntologyTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto loaded = LoadOntologyFile(QSTRR_DEFAULT_ONTOLOGY);
    ASSERT_TRUE(loaded.ok()) << loaded.status();
    ontology_ = new Ontology(*std::move(loaded));
  }
  static void TearDownTestSuite() {
    delete ontology_;
    ontology_ = nullptr;
  }
  void SetUp() override { ASSERT_NE(ontology_, nullptr); }

  static const Ontology* ontology_;
};

const Ontology* DefaultOntologyTest::ontology_ = nullptr;

TEST_F(DefaultOntologyTest, EveryDefinitionIsDocumentedAndLocated) {
  const Ontology& o = *ontology_;
  EXPECT_GE(o.concepts().size(), 40u);
  for (const Concept& c : o.concepts()) {
    EXPECT_FALSE(c.doc.empty()) << c.name;
    EXPECT_TRUE(c.qualitative_type.has_value()) << c.name;
    EXPECT_TRUE(absl::EndsWith(c.location.file, "default.qont")) << c.location.ToString();
    EXPECT_GT(c.location.line, 0) << c.name;
  }
  for (const RelationType& r : o.relation_types()) {
    EXPECT_FALSE(r.doc.empty()) << r.name;
    EXPECT_TRUE(r.family.has_value()) << r.name;
  }
  for (const EventType& e : o.event_types()) EXPECT_FALSE(e.doc.empty()) << e.name;
}

TEST_F(DefaultOntologyTest, ConceptHierarchy) {
  const Ontology& o = *ontology_;
  struct Case {
    const char* concept_name;
    const char* ancestor;
    bool expected;
  };
  const Case cases[] = {
      {"Chair", "Furniture", true},
      {"Chair", "OPI", true},
      {"Chair", "PhysicalObject", true},
      {"Table", "OPI", false},
      {"Desk", "Furniture", true},
      {"Backpack", "OPI", true},
      {"Suitcase", "OPI", true},
      {"Box", "OPI", true},
      {"TrashBin", "OPI", true},
      {"ExtensionCable", "OPI", true},
      {"Battery", "OPI", true},
      {"Car", "Vehicle", true},
      {"Car", "PhysicalObject", true},
      {"Camera", "PhysicalObject", true},
      {"Camera", "Space", false},
      {"CameraRangeSpace", "RangeSpace", true},
      {"CameraRangeSpace", "Space", true},
      {"CameraRangeSpace", "PhysicalObject", false},
      {"Room", "Space", true},
      {"Room", "PhysicalObject", false},
      {"Corridor", "BuildingSpace", true},
      {"Wall", "BuildingElement", true},
      {"Door", "PhysicalObject", true},
      {"DoorSwingSpace", "OperationalSpace", true},
      {"RobotWorkingSpace", "OperationalSpace", true},
      {"SeatingSpace", "FunctionalSpace", true},
      {"ParkingSpace", "FunctionalSpace", true},
      {"Person", "PhysicalObject", true},
      {"Robot", "PhysicalObject", true},
  };
  for (const Case& c : cases) {
    EXPECT_EQ(o.IsA(c.concept_name, c.ancestor), c.expected)
        << c.concept_name << " is-a " << c.ancestor;
  }
  EXPECT_THAT(o.Subconcepts("Furniture", /*include_self=*/false),
              IsSupersetOf({"Chair", "Table", "Cabinet", "Shelf", "Bench"}));
  EXPECT_THAT(o.Subconcepts("OPI", false),
              UnorderedElementsAre("Chair", "Backpack", "Suitcase", "Box", "TrashBin",
                                   "ExtensionCable", "Battery"));
  EXPECT_THAT(o.concept_hierarchy().Parents("Chair"), ElementsAre("Furniture", "OPI"));
  EXPECT_THAT(o.Subconcepts("PhysicalObject", false), Not(Contains("Room")));
}

TEST_F(DefaultOntologyTest, QualitativeTypes) {
  const Ontology& o = *ontology_;
  struct Case {
    const char* concept_name;
    QualitativeType type;
  };
  const Case cases[] = {
      {"PhysicalObject", QualitativeType::kRealPhysicalObject},
      {"Chair", QualitativeType::kRealPhysicalObject},
      {"Camera", QualitativeType::kRealPhysicalObject},
      {"Wall", QualitativeType::kRealPhysicalObject},
      {"Car", QualitativeType::kRealPhysicalObject},
      {"Person", QualitativeType::kRealPhysicalObject},
      {"CameraRangeSpace", QualitativeType::kRangeSpace},
      {"LightRangeSpace", QualitativeType::kRangeSpace},
      {"DoorSwingSpace", QualitativeType::kOperationalSpace},
      {"RobotWorkingSpace", QualitativeType::kOperationalSpace},
      {"Lane", QualitativeType::kOperationalSpace},
      {"SeatingSpace", QualitativeType::kFunctionalSpace},
      {"TableUsageSpace", QualitativeType::kFunctionalSpace},
      {"ParkingSpace", QualitativeType::kFunctionalSpace},
      {"Room", QualitativeType::kEmptySpace},
      {"Building", QualitativeType::kEmptySpace},
      {"EmptySpace", QualitativeType::kEmptySpace},
  };
  for (const Case& c : cases) {
    const Concept* found = o.FindConcept(c.concept_name);
    ASSERT_NE(found, nullptr) << c.concept_name;
    EXPECT_EQ(found->qualitative_type, c.type) << c.concept_name;
  }
  // Every concept under one of the four kinds of space has that kind's type.
  for (auto [kind, type] : {std::pair{"FunctionalSpace", QualitativeType::kFunctionalSpace},
                            std::pair{"OperationalSpace", QualitativeType::kOperationalSpace},
                            std::pair{"RangeSpace", QualitativeType::kRangeSpace},
                            std::pair{"EmptySpace", QualitativeType::kEmptySpace}}) {
    for (const std::string& name : o.Subconcepts(kind, true)) {
      EXPECT_EQ(o.FindConcept(name)->qualitative_type, type) << name << " under " << kind;
    }
  }
  for (const std::string& name : o.Subconcepts("PhysicalObject", true)) {
    EXPECT_EQ(o.FindConcept(name)->qualitative_type, QualitativeType::kRealPhysicalObject) << name;
  }
}

TEST_F(DefaultOntologyTest, Rcc8Hierarchy) {
  const Ontology& o = *ontology_;
  for (const std::string& base : Rcc8BaseRelationNames()) {
    const RelationType* r = o.FindRelationType(base);
    ASSERT_NE(r, nullptr) << base;
    EXPECT_EQ(r->family, RelationFamily::kTopological) << base;
    EXPECT_EQ(o.Specializes(base, "C"), base != "DC") << base;
  }
  EXPECT_TRUE(o.Specializes("TPP", "P"));
  EXPECT_TRUE(o.Specializes("TPP", "PP"));
  EXPECT_TRUE(o.Specializes("NTPP", "PP"));
  EXPECT_TRUE(o.Specializes("EQ", "P"));
  EXPECT_TRUE(o.Specializes("EQ", "Pi"));
  EXPECT_TRUE(o.Specializes("PP", "P"));
  EXPECT_TRUE(o.Specializes("PO", "O"));
  EXPECT_TRUE(o.Specializes("TPPi", "PPi"));
  EXPECT_FALSE(o.Specializes("DC", "C"));
  EXPECT_FALSE(o.Specializes("EC", "O"));
  EXPECT_FALSE(o.Specializes("PO", "P"));
  EXPECT_FALSE(o.Specializes("TPPi", "P"));
  EXPECT_THAT(o.Subrelations("P", /*include_self=*/false),
              UnorderedElementsAre("PP", "TPP", "NTPP", "EQ"));
  EXPECT_THAT(o.Subrelations("PPi", false), UnorderedElementsAre("TPPi", "NTPPi"));
  EXPECT_THAT(o.Subrelations("O", false), UnorderedElementsAre("PO", "P", "Pi", "PP", "PPi", "EQ",
                                                               "TPP", "NTPP", "TPPi", "NTPPi"));
  EXPECT_THAT(o.Subrelations("DR", false), UnorderedElementsAre("DC", "EC"));
}

TEST_F(DefaultOntologyTest, Rcc8Axioms) {
  const Ontology& o = *ontology_;
  struct Case {
    const char* name;
    bool reflexive, irreflexive, symmetric, asymmetric, transitive;
    const char* inverse;
  };
  // Randell, Cui and Cohn (1992).
  const Case cases[] = {
      {"C", true, false, true, false, false, ""},
      {"DC", false, true, true, false, false, ""},
      {"EC", false, true, true, false, false, ""},
      {"O", true, false, true, false, false, ""},
      {"PO", false, true, true, false, false, ""},
      {"P", true, false, false, false, true, "Pi"},
      {"Pi", true, false, false, false, true, "P"},
      {"PP", false, true, false, true, true, "PPi"},
      {"PPi", false, true, false, true, true, "PP"},
      {"EQ", true, false, true, false, true, ""},
      {"TPP", false, true, false, true, false, "TPPi"},
      {"TPPi", false, true, false, true, false, "TPP"},
      {"NTPP", false, true, false, true, true, "NTPPi"},
      {"NTPPi", false, true, false, true, true, "NTPP"},
  };
  for (const Case& c : cases) {
    const RelationType* r = o.FindRelationType(c.name);
    ASSERT_NE(r, nullptr) << c.name;
    EXPECT_EQ(r->reflexive, c.reflexive) << c.name;
    EXPECT_EQ(r->irreflexive, c.irreflexive) << c.name;
    EXPECT_EQ(r->symmetric, c.symmetric) << c.name;
    EXPECT_EQ(r->asymmetric, c.asymmetric) << c.name;
    EXPECT_EQ(r->transitive, c.transitive) << c.name;
    EXPECT_EQ(r->inverse_of, c.inverse) << c.name;
  }
}

TEST_F(DefaultOntologyTest, SemanticAndQuantitativeRelations) {
  const Ontology& o = *ontology_;
  for (const char* name : {"parallel", "orthogonal", "above", "under", "equal_height",
                           "available_inside", "connected_via_joint"}) {
    const RelationType* r = o.FindRelationType(name);
    ASSERT_NE(r, nullptr) << name;
    EXPECT_EQ(r->family, RelationFamily::kSemantic) << name;
  }
  for (const char* name : {"origins_locked", "orientations_locked", "origins_free",
                           "orientations_free", "free_rotation_around_axis", "sliding"}) {
    const RelationType* r = o.FindRelationType(name);
    ASSERT_NE(r, nullptr) << name;
    EXPECT_EQ(r->family, RelationFamily::kQuantitative) << name;
  }
  EXPECT_TRUE(o.FindRelationType("parallel")->symmetric);
  EXPECT_TRUE(o.FindRelationType("orthogonal")->symmetric);
  EXPECT_TRUE(o.FindRelationType("orthogonal")->irreflexive);
  const RelationType* above = o.FindRelationType("above");
  EXPECT_TRUE(above->transitive && above->irreflexive && above->asymmetric);
  EXPECT_EQ(above->inverse_of, "under");
  EXPECT_EQ(o.FindRelationType("under")->inverse_of, "above");
  const RelationType* equal_height = o.FindRelationType("equal_height");
  EXPECT_TRUE(equal_height->reflexive && equal_height->symmetric && equal_height->transitive);
  EXPECT_TRUE(o.FindRelationType("connected_via_joint")->symmetric);
}

TEST_F(DefaultOntologyTest, EventTypes) {
  const Ontology& o = *ontology_;
  struct Case {
    const char* name;
    std::vector<std::string> sequence;
  };
  const Case cases[] = {
      {"onEnter", {"DC", "EC", "PO"}},
      {"onLeave", {"PO", "EC", "DC"}},
      {"onStartInside", {"PO", "TPP", "NTPP"}},
      {"onStopInside", {"NTPP", "TPP", "PO"}},
  };
  EXPECT_EQ(o.event_types().size(), 4u);
  for (const Case& c : cases) {
    const EventType* e = o.FindEventType(c.name);
    ASSERT_NE(e, nullptr) << c.name;
    EXPECT_EQ(e->sequence, c.sequence) << c.name;
    EXPECT_EQ(e->subject_concept, "PhysicalObject") << c.name;
    EXPECT_EQ(e->object_concept, "Space") << c.name;
  }
}

TEST_F(DefaultOntologyTest, RoundTripsThroughTheFormat) {
  const std::string text = FormatOntology(ontology_->definitions());
  auto parsed = ParseOntologyText(text, "formatted");
  ASSERT_TRUE(parsed.ok()) << parsed.status();
  ExpectSameDefinitions(*parsed, ontology_->definitions());
  auto rebuilt = Ontology::Build(*std::move(parsed));
  ASSERT_TRUE(rebuilt.ok()) << rebuilt.status();
  EXPECT_EQ(rebuilt->concepts().size(), ontology_->concepts().size());
  EXPECT_EQ(rebuilt->FindRelationType("PPi")->inverse_of, "PP");
}

TEST_F(DefaultOntologyTest, ExtensionLinesReplayOnTopOfIt) {
  // What the store keeps for an API extension is one line of the format; start-up replays the
  // lines on the loaded file.
  Ontology o = *ontology_;
  Concept forklift;
  forklift.name = "Forklift";
  forklift.parents = {"Vehicle"};
  forklift.doc = "An industrial truck.";
  const std::string line = FormatConcept(forklift);
  auto parsed = ParseOntologyText(line, "api");
  ASSERT_TRUE(parsed.ok()) << parsed.status();
  ASSERT_EQ(parsed->concepts.size(), 1u);
  ASSERT_TRUE(o.AddConcept(parsed->concepts[0]).ok());
  EXPECT_TRUE(o.IsA("Forklift", "PhysicalObject"));
  EXPECT_EQ(o.FindConcept("Forklift")->qualitative_type, QualitativeType::kRealPhysicalObject);
  EXPECT_EQ(ontology_->FindConcept("Forklift"), nullptr);
}

}  // namespace
}  // namespace qstrr::ontology
