#include "ontology/ontology.h"

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "ontology/ontology_format.h"

namespace qstrr::ontology {
namespace {

using ::testing::ElementsAre;
using ::testing::IsEmpty;
using ::testing::UnorderedElementsAre;

// The definitions of `text` as file "t.qont"; the text must parse.
Definitions Parse(const std::string& text) {
  auto definitions = ParseOntologyText(text, "t.qont");
  EXPECT_TRUE(definitions.ok()) << definitions.status();
  return definitions.ok() ? *definitions : Definitions{};
}

absl::StatusOr<Ontology> BuildText(const std::string& text) { return Ontology::Build(Parse(text)); }

// A small valid ontology appended after each error case, so that the case's lines come first
// (forward references are allowed) and its line numbers are those of the case.
constexpr char kPrelude[] = R"(
concept Thing type=real_physical_object
concept Space type=empty_space
relation C family=topological axioms=reflexive,symmetric
relation DC family=topological axioms=irreflexive,symmetric
relation EC is_a=C axioms=irreflexive,symmetric
relation PO is_a=C axioms=irreflexive,symmetric
relation TPP is_a=C axioms=irreflexive,asymmetric inverse=TPPi
relation TPPi is_a=C axioms=irreflexive,asymmetric
relation NTPP is_a=C axioms=irreflexive,asymmetric inverse=NTPPi
relation NTPPi is_a=C axioms=irreflexive,asymmetric
relation P is_a=C axioms=reflexive,transitive
)";

TEST(OntologyTest, PreludeBuilds) {
  auto ontology = BuildText(kPrelude);
  ASSERT_TRUE(ontology.ok()) << ontology.status();
  EXPECT_EQ(ontology->concepts().size(), 2u);
  EXPECT_EQ(ontology->relation_types().size(), 9u);
}

struct ErrorCase {
  const char* name;
  const char* text;     // followed by kPrelude
  const char* message;  // the whole message
};

const ErrorCase kBuildErrors[] = {
    {"invalid concept name", "concept 1Chair type=real_physical_object",
     "t.qont:1: invalid concept name '1Chair' (letters, digits and _, starting with a letter)"},
    {"concept name with a dash", "concept Trash-Bin is_a=Thing",
     "t.qont:1: invalid concept name 'Trash-Bin' (letters, digits and _, starting with a letter)"},
    {"invalid relation name", "relation 2x family=semantic",
     "t.qont:1: invalid relation type name '2x' (letters, digits and _, starting with a letter)"},
    {"duplicate concept", "concept A is_a=Thing\n\n# again\nconcept A is_a=Space",
     "t.qont:4: duplicate concept 'A', first defined at t.qont:1"},
    {"duplicate of a prelude concept", "concept Space type=range_space",
     "t.qont:3: duplicate concept 'Space', first defined at t.qont:1"},
    {"duplicate relation", "relation near family=semantic\nrelation near family=semantic",
     "t.qont:2: duplicate relation type 'near', first defined at t.qont:1"},
    {"unknown parent", "concept Chair is_a=Furniture",
     "t.qont:1: concept 'Chair' has unknown parent 'Furniture'"},
    {"unknown second parent", "concept Chair is_a=Thing,OPI",
     "t.qont:1: concept 'Chair' has unknown parent 'OPI'"},
    {"unknown relation parent", "relation TP is_a=PP",
     "t.qont:1: relation type 'TP' has unknown parent 'PP'"},
    {"parent twice", "concept Chair is_a=Thing,Thing",
     "t.qont:1: concept 'Chair' lists parent 'Thing' twice"},
    {"concept cycle", "concept A is_a=C\nconcept B is_a=A\nconcept C is_a=B",
     "t.qont:1: cycle in the concept hierarchy: A -> C -> B -> A"},
    {"concept self-cycle", "concept Loop is_a=Loop",
     "t.qont:1: cycle in the concept hierarchy: Loop -> Loop"},
    {"relation cycle", "relation X is_a=Y family=semantic\nrelation Y is_a=X",
     "t.qont:1: cycle in the relation type hierarchy: X -> Y -> X"},
    {"root concept without type", "concept Orphan doc=\"no parent, no type\"",
     "t.qont:1: concept 'Orphan' has no parent, so it needs type="},
    {"root relation without family", "relation near axioms=symmetric",
     "t.qont:1: relation type 'near' has no parent, so it needs family="},
    {"conflicting inherited types", "concept Camera is_a=Thing,Space",
     "t.qont:1: concept 'Camera' inherits qualitative type real_physical_object from 'Thing' and "
     "empty_space from 'Space'; set type= explicitly"},
    {"conflict inherited two levels down",
     "concept Seat is_a=Thing\nconcept SeatArea is_a=Space\nconcept Both is_a=Seat,SeatArea",
     "t.qont:3: concept 'Both' inherits qualitative type real_physical_object from 'Seat' and "
     "empty_space from 'SeatArea'; set type= explicitly"},
    {"conflicting inherited families",
     "relation near family=semantic\nrelation touching is_a=near,EC",
     "t.qont:2: relation type 'touching' inherits family semantic from 'near' and topological "
     "from 'EC'; set family= explicitly"},
    {"reflexive and irreflexive", "relation r family=semantic axioms=reflexive,irreflexive",
     "t.qont:1: relation type 'r' cannot be both reflexive and irreflexive"},
    {"symmetric and asymmetric", "relation r family=semantic axioms=symmetric,asymmetric",
     "t.qont:1: relation type 'r' cannot be both symmetric and asymmetric"},
    {"reflexive and asymmetric", "relation r family=semantic axioms=asymmetric,reflexive",
     "t.qont:1: relation type 'r' cannot be both reflexive and asymmetric"},
    {"unknown inverse", "relation above family=semantic inverse=below",
     "t.qont:1: relation type 'above' is the inverse of 'below', which is not defined"},
    {"inverse claimed twice",
     "relation above family=semantic inverse=under\nrelation over family=semantic inverse=under\n"
     "relation under family=semantic",
     "t.qont:2: relation type 'over' is declared the inverse of 'under', but 'under' is the "
     "inverse of 'above'"},
    {"inverse with another inverse",
     "relation a family=semantic inverse=b\nrelation b family=semantic inverse=c\n"
     "relation c family=semantic",
     "t.qont:1: relation type 'a' is declared the inverse of 'b', but 'b' is the inverse of 'c'"},
    {"inverse of another family", "relation inside family=semantic inverse=TPPi",
     "t.qont:1: relation type 'inside' and its inverse 'TPPi' are of different families"},
    {"inverse taken by a later definition", "relation inside is_a=C inverse=TPPi",
     "t.qont:8: relation type 'TPP' is declared the inverse of 'TPPi', but 'TPPi' is the "
     "inverse of 'inside'"},
    {"symmetric with another inverse",
     "relation beside family=semantic axioms=symmetric inverse=EC",
     "t.qont:1: relation type 'beside' is symmetric, so it is its own inverse, not 'EC'"},
    {"inverse of a symmetric relation declared on the other side",
     "relation next_to family=topological inverse=EC",
     "t.qont:1: relation type 'next_to' is declared the inverse of 'EC', but 'EC' is symmetric, "
     "so it is its own inverse"},
    {"invalid event name", "event 9lives sequence=DC,EC",
     "t.qont:1: invalid event type name '9lives'"},
    {"duplicate event", "event onEnter sequence=DC,EC,PO\nevent onEnter sequence=PO,EC,DC",
     "t.qont:2: duplicate event type 'onEnter', first defined at t.qont:1"},
    {"event of one relation", "event touch sequence=EC",
     "t.qont:1: event type 'touch' needs a sequence of at least two relations"},
    {"event without sequence", "event nothing subject=Thing",
     "t.qont:1: event type 'nothing' needs a sequence of at least two relations"},
    {"event of a non-base relation", "event partOf sequence=PO,P",
     "t.qont:1: event type 'partOf': 'P' is not an RCC-8 base relation of this ontology (one of: "
     "DC EC PO EQ TPP TPPi NTPP NTPPi)"},
    {"event of an unknown relation", "event foo sequence=DC,near",
     "t.qont:1: event type 'foo': 'near' is not an RCC-8 base relation of this ontology (one of: "
     "DC EC PO EQ TPP TPPi NTPP NTPPi)"},
    {"event of a base relation the ontology lacks", "event onEqual sequence=PO,EQ",
     "t.qont:1: event type 'onEqual': 'EQ' is not an RCC-8 base relation of this ontology (one "
     "of: DC EC PO EQ TPP TPPi NTPP NTPPi)"},
    {"event with lower-case base relation", "event onTouch sequence=dc,ec",
     "t.qont:1: event type 'onTouch': 'dc' is not an RCC-8 base relation of this ontology (one "
     "of: DC EC PO EQ TPP TPPi NTPP NTPPi)"},
    {"event repeating a relation", "event stay sequence=DC,EC,EC,PO",
     "t.qont:1: event type 'stay' repeats 'EC' in a row: each step must be a change"},
    {"event of an unknown subject", "event onEnter sequence=DC,EC,PO subject=Robot object=Space",
     "t.qont:1: event type 'onEnter' names unknown concept 'Robot'"},
    {"event of an unknown object", "event onEnter sequence=DC,EC,PO subject=Thing object=Room",
     "t.qont:1: event type 'onEnter' names unknown concept 'Room'"},
};

TEST(OntologyTest, BuildRejectsEachErrorNamingFileAndLine) {
  for (const ErrorCase& c : kBuildErrors) {
    auto ontology = BuildText(absl::StrCat(c.text, kPrelude));
    ASSERT_FALSE(ontology.ok()) << c.name;
    EXPECT_EQ(ontology.status().code(), absl::StatusCode::kInvalidArgument) << c.name;
    EXPECT_EQ(std::string(ontology.status().message()), c.message) << c.name;
  }
}

TEST(OntologyTest, InverseOfASymmetricRelationIsRejectedWhateverTheOrder) {
  // The symmetric side defined first, the one naming it as inverse later.
  auto ontology =
      BuildText(absl::StrCat(kPrelude, "relation next_to family=topological inverse=EC"));
  ASSERT_FALSE(ontology.ok());
  EXPECT_EQ(std::string(ontology.status().message()),
            "t.qont:13: relation type 'next_to' is declared the inverse of 'EC', but 'EC' is "
            "symmetric, so it is its own inverse");
}

TEST(OntologyTest, ASymmetricRelationMayNameItselfAsInverse) {
  auto ontology =
      BuildText(absl::StrCat("relation beside family=semantic axioms=symmetric "
                             "inverse=beside",
                             kPrelude));
  ASSERT_TRUE(ontology.ok()) << ontology.status();
  EXPECT_EQ(ontology->FindRelationType("beside")->inverse_of, "beside");
}

TEST(OntologyTest, DefinitionsMayComeInAnyOrder) {
  auto ontology = BuildText(
      "concept Chair is_a=Furniture,OPI\n"
      "concept Furniture is_a=PhysicalObject\n"
      "concept OPI is_a=PhysicalObject\n"
      "concept PhysicalObject type=real_physical_object\n"
      "event onEnter sequence=DC,EC,PO subject=Chair object=Chair\n"
      "relation EC is_a=C axioms=irreflexive,symmetric\n"
      "relation DC family=topological\n"
      "relation PO is_a=C\n"
      "relation C family=topological\n");
  ASSERT_TRUE(ontology.ok()) << ontology.status();
  EXPECT_TRUE(ontology->IsA("Chair", "PhysicalObject"));
  EXPECT_EQ(ontology->FindConcept("Chair")->qualitative_type, QualitativeType::kRealPhysicalObject);
  EXPECT_EQ(ontology->FindRelationType("PO")->family, RelationFamily::kTopological);
  ASSERT_NE(ontology->FindEventType("onEnter"), nullptr);
  EXPECT_THAT(ontology->FindEventType("onEnter")->sequence, ElementsAre("DC", "EC", "PO"));
}

TEST(OntologyTest, InheritedTypeResolution) {
  auto ontology = BuildText(
      "concept Space type=empty_space\n"
      "concept RangeSpace is_a=Space type=range_space\n"
      "concept CameraRangeSpace is_a=RangeSpace\n"
      "concept WideCameraRangeSpace is_a=CameraRangeSpace\n"
      "concept Thing type=real_physical_object\n"
      "concept Seat is_a=Thing\n"
      "concept OPI is_a=Thing\n"
      "concept Chair is_a=Seat,OPI\n"                                       // both parents agree
      "concept Sensor is_a=Thing,RangeSpace type=real_physical_object\n");  // explicit wins
  ASSERT_TRUE(ontology.ok()) << ontology.status();
  struct Case {
    const char* concept_name;
    QualitativeType type;
  };
  const Case cases[] = {
      {"Space", QualitativeType::kEmptySpace},
      {"RangeSpace", QualitativeType::kRangeSpace},  // overrides its parent
      {"CameraRangeSpace", QualitativeType::kRangeSpace},
      {"WideCameraRangeSpace", QualitativeType::kRangeSpace},
      {"Chair", QualitativeType::kRealPhysicalObject},
      {"Sensor", QualitativeType::kRealPhysicalObject},
  };
  for (const Case& c : cases) {
    const Concept* found = ontology->FindConcept(c.concept_name);
    ASSERT_NE(found, nullptr) << c.concept_name;
    EXPECT_EQ(found->qualitative_type, c.type) << c.concept_name;
  }
  // The declared definitions keep what was written, for export.
  EXPECT_EQ(ontology->definitions().concepts[2].name, "CameraRangeSpace");
  EXPECT_EQ(ontology->definitions().concepts[2].qualitative_type, std::nullopt);
  EXPECT_EQ(ontology->FindConcept("Unknown"), nullptr);
}

// Opaque (whether an entity blocks lines of sight): inherited like the type, false at a root
// that does not say; parents that disagree need the concept to say; the format round-trips it.
TEST(OntologyTest, OpaqueIsInherited) {
  const std::string text =
      "concept Thing type=real_physical_object\n"
      "concept Element is_a=Thing opaque=true\n"
      "concept Wall is_a=Element\n"
      "concept Window is_a=Element opaque=false\n"
      "concept Chair is_a=Thing\n";
  auto ontology = BuildText(text);
  ASSERT_TRUE(ontology.ok()) << ontology.status();
  for (auto [name, opaque] : {std::pair{"Thing", false}, std::pair{"Element", true},
                              std::pair{"Wall", true}, std::pair{"Window", false},
                              std::pair{"Chair", false}}) {
    EXPECT_EQ(ontology->FindConcept(name)->opaque, opaque) << name;
  }
  EXPECT_EQ(ontology->definitions().concepts[2].opaque, std::nullopt);  // as declared
  EXPECT_EQ(FormatConcept(ontology->definitions().concepts[1]),
            "concept Element is_a=Thing opaque=true");
  auto mixed = BuildText(text + "concept GlassDoor is_a=Wall,Window\n");
  ASSERT_FALSE(mixed.ok());
  EXPECT_THAT(std::string(mixed.status().message()),
              ::testing::HasSubstr("concept 'GlassDoor' inherits opaque true from 'Wall' and "
                                   "false from 'Window'; set opaque= explicitly"));
  EXPECT_TRUE(BuildText(text + "concept GlassDoor is_a=Wall,Window opaque=false\n").ok());
  auto bad = ParseOntologyText("concept Thing type=real_physical_object opaque=yes\n", "t.qont");
  ASSERT_FALSE(bad.ok());
  EXPECT_THAT(std::string(bad.status().message()), ::testing::HasSubstr("expected true or false"));
}

TEST(OntologyTest, InheritedFamilyResolution) {
  auto ontology = BuildText(
      "relation C family=topological\n"
      "relation O is_a=C\n"
      "relation P is_a=O\n"
      "relation near family=semantic\n"
      "relation touching is_a=near,C family=semantic\n");
  ASSERT_TRUE(ontology.ok()) << ontology.status();
  EXPECT_EQ(ontology->FindRelationType("P")->family, RelationFamily::kTopological);
  EXPECT_EQ(ontology->FindRelationType("touching")->family, RelationFamily::kSemantic);
  EXPECT_EQ(ontology->definitions().relation_types[2].family, std::nullopt);
}

TEST(OntologyTest, AxiomsAreNotInherited) {
  // O is symmetric, its specialisation P is not.
  auto ontology = BuildText(
      "relation O family=topological axioms=reflexive,symmetric\n"
      "relation PP is_a=O axioms=irreflexive,asymmetric,transitive\n");
  ASSERT_TRUE(ontology.ok()) << ontology.status();
  const RelationType* pp = ontology->FindRelationType("PP");
  EXPECT_FALSE(pp->symmetric);
  EXPECT_FALSE(pp->reflexive);
  EXPECT_TRUE(pp->irreflexive);
  EXPECT_TRUE(pp->asymmetric);
  EXPECT_TRUE(pp->transitive);
}

TEST(OntologyTest, InverseIsFilledInOnBothSides) {
  auto ontology = BuildText(absl::StrCat(
      "relation above family=semantic axioms=transitive,irreflexive,asymmetric inverse=under\n"
      "relation under family=semantic axioms=transitive,irreflexive,asymmetric\n"
      // Declared on both sides, consistently.
      "relation holds family=semantic inverse=held_by\n"
      "relation held_by family=semantic inverse=holds\n",
      kPrelude));
  ASSERT_TRUE(ontology.ok()) << ontology.status();
  EXPECT_EQ(ontology->FindRelationType("above")->inverse_of, "under");
  EXPECT_EQ(ontology->FindRelationType("under")->inverse_of, "above");
  EXPECT_EQ(ontology->FindRelationType("holds")->inverse_of, "held_by");
  EXPECT_EQ(ontology->FindRelationType("held_by")->inverse_of, "holds");
  EXPECT_EQ(ontology->FindRelationType("TPPi")->inverse_of, "TPP");
  EXPECT_EQ(ontology->FindRelationType("C")->inverse_of, "");
  // The declared side only in the definitions as written.
  EXPECT_EQ(ontology->definitions().relation_types[1].name, "under");
  EXPECT_EQ(ontology->definitions().relation_types[1].inverse_of, "");
}

TEST(OntologyTest, HierarchyQueries) {
  auto ontology = BuildText(
      "concept PhysicalObject type=real_physical_object\n"
      "concept Furniture is_a=PhysicalObject\n"
      "concept OPI is_a=PhysicalObject\n"
      "concept Chair is_a=Furniture,OPI\n"
      "concept Table is_a=Furniture\n"
      "concept Box is_a=OPI\n"
      "relation C family=topological\n"
      "relation O is_a=C\n"
      "relation P is_a=O\n"
      "relation Pi is_a=O\n"
      "relation PP is_a=P\n"
      "relation TPP is_a=PP\n"
      "relation EQ is_a=P,Pi\n"
      "relation DC family=topological\n");
  ASSERT_TRUE(ontology.ok()) << ontology.status();
  EXPECT_THAT(ontology->Subconcepts("Furniture", /*include_self=*/false),
              ElementsAre("Chair", "Table"));
  EXPECT_THAT(ontology->Subconcepts("OPI", /*include_self=*/true),
              ElementsAre("OPI", "Chair", "Box"));
  EXPECT_THAT(ontology->Subconcepts("Unknown", true), IsEmpty());
  EXPECT_TRUE(ontology->IsA("Chair", "OPI"));
  EXPECT_TRUE(ontology->IsA("Chair", "Furniture"));
  EXPECT_TRUE(ontology->IsA("Box", "PhysicalObject"));
  EXPECT_FALSE(ontology->IsA("Box", "Furniture"));
  EXPECT_FALSE(ontology->IsA("Chair", "Unknown"));

  EXPECT_THAT(ontology->Subrelations("P", /*include_self=*/false),
              UnorderedElementsAre("PP", "TPP", "EQ"));
  EXPECT_THAT(ontology->Subrelations("C", false),
              UnorderedElementsAre("O", "P", "Pi", "PP", "TPP", "EQ"));
  EXPECT_TRUE(ontology->Specializes("TPP", "P"));
  EXPECT_TRUE(ontology->Specializes("EQ", "Pi"));
  EXPECT_TRUE(ontology->Specializes("TPP", "TPP"));
  EXPECT_FALSE(ontology->Specializes("DC", "C"));
  EXPECT_FALSE(ontology->Specializes("P", "PP"));
  EXPECT_FALSE(ontology->Specializes("TPP", "Unknown"));
  EXPECT_TRUE(ontology->concept_hierarchy().IsA("Chair", "PhysicalObject"));
  EXPECT_THAT(ontology->relation_hierarchy().Parents("EQ"), ElementsAre("P", "Pi"));
}

// ---------------------------------------------------------------------------------------------
// Extensions.

Ontology Base() {
  auto ontology =
      BuildText(absl::StrCat("concept Furniture is_a=Thing\n"
                             "concept Chair is_a=Furniture\n"
                             "concept RangeSpace is_a=Space type=range_space\n"
                             "relation above family=semantic inverse=under\n"
                             "relation under family=semantic\n",
                             kPrelude));
  EXPECT_TRUE(ontology.ok()) << ontology.status();
  return ontology.ok() ? *std::move(ontology) : Ontology();
}

Concept MakeConcept(std::string name, std::vector<std::string> parents,
                    std::optional<QualitativeType> type = std::nullopt) {
  Concept c;
  c.name = std::move(name);
  c.parents = std::move(parents);
  c.qualitative_type = type;
  return c;
}

RelationType MakeRelation(std::string name, std::vector<std::string> parents,
                          std::optional<RelationFamily> family, std::string inverse = "") {
  RelationType r;
  r.name = std::move(name);
  r.parents = std::move(parents);
  r.family = family;
  r.inverse_of = std::move(inverse);
  return r;
}

EventType MakeEvent(std::string name, std::vector<std::string> sequence, std::string subject = "",
                    std::string object = "") {
  EventType e;
  e.name = std::move(name);
  e.sequence = std::move(sequence);
  e.subject_concept = std::move(subject);
  e.object_concept = std::move(object);
  return e;
}

// What a test checks has not changed after a refused extension.
struct Snapshot {
  size_t concepts, relations, events, declared_concepts, declared_relations, declared_events;
  int64_t version;

  explicit Snapshot(const Ontology& o)
      : concepts(o.concepts().size()),
        relations(o.relation_types().size()),
        events(o.event_types().size()),
        declared_concepts(o.definitions().concepts.size()),
        declared_relations(o.definitions().relation_types.size()),
        declared_events(o.definitions().event_types.size()),
        version(o.version()) {}
  bool operator==(const Snapshot&) const = default;
};

TEST(OntologyExtensionTest, AddConceptResolvesAndIsQueryable) {
  Ontology ontology = Base();
  Concept bench = MakeConcept("Bench", {"Furniture"});
  bench.doc = "A long seat.";
  ASSERT_TRUE(ontology.AddConcept(bench).ok());
  ASSERT_TRUE(ontology.AddConcept(MakeConcept("LongBench", {"Bench"})).ok());
  const Concept* found = ontology.FindConcept("LongBench");
  ASSERT_NE(found, nullptr);
  EXPECT_EQ(found->qualitative_type, QualitativeType::kRealPhysicalObject);
  EXPECT_EQ(found->location.ToString(), "api");
  EXPECT_THAT(ontology.Subconcepts("Furniture", false), ElementsAre("Chair", "Bench", "LongBench"));
  EXPECT_TRUE(ontology.IsA("LongBench", "Thing"));
  EXPECT_EQ(ontology.definitions().concepts.back().name, "LongBench");
  EXPECT_EQ(ontology.FindConcept("Bench")->doc, "A long seat.");
}

TEST(OntologyExtensionTest, RefusedConceptsLeaveTheOntologyUnchanged) {
  struct Case {
    const char* name;
    Concept concept_def;
    const char* message;
  };
  const Case cases[] = {
      {"invalid name", MakeConcept("bad name", {"Thing"}),
       "api: invalid concept name 'bad name' (letters, digits and _, starting with a letter)"},
      {"empty name", MakeConcept("", {"Thing"}),
       "api: invalid concept name '' (letters, digits and _, starting with a letter)"},
      {"duplicate", MakeConcept("Chair", {"Thing"}),
       "api: duplicate concept 'Chair', first defined at t.qont:2"},
      {"unknown parent", MakeConcept("Stool", {"Seat"}),
       "api: concept 'Stool' has unknown parent 'Seat'"},
      {"self-cycle", MakeConcept("Loop", {"Loop"}),
       "api: cycle in the concept hierarchy: Loop -> Loop"},
      {"root without type", MakeConcept("Orphan", {}),
       "api: concept 'Orphan' has no parent, so it needs type="},
      {"conflicting types", MakeConcept("Camera", {"Chair", "RangeSpace"}),
       "api: concept 'Camera' inherits qualitative type real_physical_object from 'Chair' and "
       "range_space from 'RangeSpace'; set type= explicitly"},
  };
  for (const Case& c : cases) {
    Ontology ontology = Base();
    const Snapshot before(ontology);
    absl::Status status = ontology.AddConcept(c.concept_def);
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << c.name;
    EXPECT_EQ(std::string(status.message()), c.message) << c.name;
    EXPECT_EQ(Snapshot(ontology), before) << c.name;
    if (!c.concept_def.name.empty() && c.concept_def.name != std::string("Chair")) {
      EXPECT_EQ(ontology.FindConcept(c.concept_def.name), nullptr) << c.name;
      EXPECT_FALSE(ontology.concept_hierarchy().Contains(c.concept_def.name)) << c.name;
    }
    // Still usable: a good extension goes through afterwards.
    EXPECT_TRUE(ontology.AddConcept(MakeConcept("Stool", {"Furniture"})).ok()) << c.name;
    EXPECT_TRUE(ontology.IsA("Stool", "Thing")) << c.name;
  }
}

TEST(OntologyExtensionTest, AddRelationType) {
  Ontology ontology = Base();
  ASSERT_TRUE(ontology.AddRelationType(MakeRelation("holds", {}, RelationFamily::kSemantic)).ok());
  ASSERT_TRUE(
      ontology.AddRelationType(MakeRelation("held_by", {}, RelationFamily::kSemantic, "holds"))
          .ok());
  EXPECT_EQ(ontology.FindRelationType("holds")->inverse_of, "held_by");
  EXPECT_EQ(ontology.FindRelationType("held_by")->inverse_of, "holds");
  ASSERT_TRUE(ontology.AddRelationType(MakeRelation("touches", {"EC"}, std::nullopt)).ok());
  EXPECT_EQ(ontology.FindRelationType("touches")->family, RelationFamily::kTopological);
  EXPECT_TRUE(ontology.Specializes("touches", "C"));
}

TEST(OntologyExtensionTest, RefusedRelationTypesLeaveTheOntologyUnchanged) {
  RelationType contradictory = MakeRelation("r", {}, RelationFamily::kSemantic);
  contradictory.symmetric = true;
  contradictory.asymmetric = true;
  RelationType symmetric_with_inverse =
      MakeRelation("beside", {}, RelationFamily::kSemantic, "under");
  symmetric_with_inverse.symmetric = true;
  struct Case {
    const char* name;
    RelationType relation;
    const char* message;
  };
  const Case cases[] = {
      {"duplicate", MakeRelation("above", {}, RelationFamily::kSemantic),
       "api: duplicate relation type 'above', first defined at t.qont:4"},
      {"unknown parent", MakeRelation("TP", {"PP"}, std::nullopt),
       "api: relation type 'TP' has unknown parent 'PP'"},
      {"no family", MakeRelation("near", {}, std::nullopt),
       "api: relation type 'near' has no parent, so it needs family="},
      {"contradictory axioms", contradictory,
       "api: relation type 'r' cannot be both symmetric and asymmetric"},
      {"unknown inverse", MakeRelation("over", {}, RelationFamily::kSemantic, "beneath"),
       "api: relation type 'over' is the inverse of 'beneath', which is not defined"},
      {"inverse taken", MakeRelation("over", {}, RelationFamily::kSemantic, "under"),
       "api: relation type 'over' is declared the inverse of 'under', but 'under' is the inverse "
       "of 'above'"},
      {"symmetric with inverse", symmetric_with_inverse,
       "api: relation type 'beside' is symmetric, so it is its own inverse, not 'under'"},
  };
  for (const Case& c : cases) {
    Ontology ontology = Base();
    const Snapshot before(ontology);
    absl::Status status = ontology.AddRelationType(c.relation);
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << c.name;
    EXPECT_EQ(std::string(status.message()), c.message) << c.name;
    EXPECT_EQ(Snapshot(ontology), before) << c.name;
    // The converses are as they were.
    EXPECT_EQ(ontology.FindRelationType("under")->inverse_of, "above") << c.name;
    EXPECT_EQ(ontology.FindRelationType("above")->inverse_of, "under") << c.name;
    if (c.relation.name != std::string("above")) {
      EXPECT_EQ(ontology.FindRelationType(c.relation.name), nullptr) << c.name;
    }
  }
}

TEST(OntologyExtensionTest, AddEventType) {
  Ontology ontology = Base();
  ASSERT_TRUE(
      ontology.AddEventType(MakeEvent("onTouch", {"DC", "EC"}, "Chair", "RangeSpace")).ok());
  const EventType* e = ontology.FindEventType("onTouch");
  ASSERT_NE(e, nullptr);
  EXPECT_THAT(e->sequence, ElementsAre("DC", "EC"));
  EXPECT_EQ(e->subject_concept, "Chair");
  EXPECT_EQ(ontology.event_types().size(), 1u);
}

TEST(OntologyExtensionTest, RefusedEventTypesLeaveTheOntologyUnchanged) {
  struct Case {
    const char* name;
    EventType event;
    const char* message;
  };
  const Case cases[] = {
      {"duplicate", MakeEvent("onTouch", {"EC", "DC"}),
       "api: duplicate event type 'onTouch', first defined at api"},
      {"too short", MakeEvent("onX", {"DC"}),
       "api: event type 'onX' needs a sequence of at least two relations"},
      {"not RCC-8", MakeEvent("onX", {"DC", "above"}),
       "api: event type 'onX': 'above' is not an RCC-8 base relation of this ontology (one of: DC "
       "EC PO EQ TPP TPPi NTPP NTPPi)"},
      {"repeat", MakeEvent("onX", {"PO", "PO"}),
       "api: event type 'onX' repeats 'PO' in a row: each step must be a change"},
      {"unknown subject", MakeEvent("onX", {"DC", "EC"}, "Robot", "Space"),
       "api: event type 'onX' names unknown concept 'Robot'"},
  };
  for (const Case& c : cases) {
    Ontology ontology = Base();
    ASSERT_TRUE(ontology.AddEventType(MakeEvent("onTouch", {"DC", "EC"})).ok());
    const Snapshot before(ontology);
    absl::Status status = ontology.AddEventType(c.event);
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << c.name;
    EXPECT_EQ(std::string(status.message()), c.message) << c.name;
    EXPECT_EQ(Snapshot(ontology), before) << c.name;
    EXPECT_EQ(ontology.FindEventType("onX"), nullptr) << c.name;
    EXPECT_THAT(ontology.FindEventType("onTouch")->sequence, ElementsAre("DC", "EC")) << c.name;
  }
}

TEST(OntologyExtensionTest, VersionIsKeptByTheCaller) {
  Ontology ontology = Base();
  EXPECT_EQ(ontology.version(), 0);
  ontology.set_version(3);
  ASSERT_TRUE(ontology.AddConcept(MakeConcept("Stool", {"Furniture"})).ok());
  EXPECT_EQ(ontology.version(), 3);
}

}  // namespace
}  // namespace qstrr::ontology
