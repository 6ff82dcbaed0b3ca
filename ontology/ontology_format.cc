#include "ontology/ontology_format.h"

#include <fstream>
#include <sstream>
#include <utility>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"
#include "ontology/limits.h"

namespace qstrr::ontology {
namespace {

struct Token {
  std::string key;    // empty for a bare word
  std::string value;  // the word, or the value after '='
};

// Splits a line into bare words and key=value pairs; values may be "quoted" with \" and \\.
absl::StatusOr<std::vector<Token>> Tokenize(absl::string_view line) {
  std::vector<Token> tokens;
  size_t i = 0;
  while (i < line.size()) {
    if (absl::ascii_isspace(line[i])) {
      ++i;
      continue;
    }
    if (line[i] == '#') break;
    Token token;
    size_t start = i;
    while (i < line.size() && !absl::ascii_isspace(line[i]) && line[i] != '=' && line[i] != '"') {
      ++i;
    }
    std::string word(line.substr(start, i - start));
    if (i < line.size() && line[i] == '"') {
      return absl::InvalidArgumentError(
          absl::StrCat("unexpected '\"' at column ", i + 1, " (quotes only follow key=)"));
    }
    if (i < line.size() && line[i] == '=') {
      if (word.empty()) {
        return absl::InvalidArgumentError(absl::StrCat("'=' without a key at column ", i + 1));
      }
      token.key = std::move(word);
      ++i;
      if (i < line.size() && line[i] == '"') {
        size_t open = i++;
        bool closed = false;
        while (i < line.size()) {
          char c = line[i++];
          if (c == '"') {
            closed = true;
            break;
          }
          if (c == '\\' && i < line.size()) c = line[i++];
          token.value.push_back(c);
        }
        if (!closed) {
          return absl::InvalidArgumentError(
              absl::StrCat("unterminated quote opened at column ", open + 1));
        }
      } else {
        size_t vstart = i;
        while (i < line.size() && !absl::ascii_isspace(line[i])) ++i;
        token.value = std::string(line.substr(vstart, i - vstart));
      }
    } else {
      token.value = std::move(word);
    }
    tokens.push_back(std::move(token));
  }
  return tokens;
}

std::vector<std::string> SplitList(absl::string_view value) {
  return absl::StrSplit(value, ',', absl::SkipEmpty());
}

std::string QuoteDoc(absl::string_view text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out.push_back('\\');
    out.push_back(c == '\n' ? ' ' : c);
  }
  out.push_back('"');
  return out;
}

// Parses the attributes of one definition line; `unknown` is called for each unknown key.
absl::Status ParseDefinition(const std::vector<Token>& tokens, const SourceLocation& where,
                             Definitions& out) {
  const std::string& kind = tokens[0].value;
  if (tokens.size() < 2 || !tokens[1].key.empty()) {
    return absl::InvalidArgumentError(absl::StrCat(Quote(kind), " needs a name"));
  }
  const std::string& name = tokens[1].value;
  auto unknown_key = [&](const Token& t) {
    return absl::InvalidArgumentError(
        t.key.empty()
            ? absl::StrCat("unexpected word ", Quote(t.value), " (attributes are key=value)")
            : absl::StrCat("unknown attribute ", Quote(t.key), " for ",
                           kind == "event" ? "an " : "a ", kind));
  };
  auto bad_value = [&](const Token& t, const absl::Status& s) {
    return absl::InvalidArgumentError(absl::StrCat(t.key, "=", t.value, ": ", s.message()));
  };
  if (kind == "concept") {
    Concept c;
    c.name = name;
    c.location = where;
    for (size_t i = 2; i < tokens.size(); ++i) {
      const Token& t = tokens[i];
      if (t.key == "is_a") {
        c.parents = SplitList(t.value);
      } else if (t.key == "type") {
        auto type = ParseQualitativeType(t.value);
        if (!type.ok()) return bad_value(t, type.status());
        c.qualitative_type = *type;
      } else if (t.key == "opaque") {
        if (t.value != "true" && t.value != "false") {
          return bad_value(t, absl::InvalidArgumentError("expected true or false"));
        }
        c.opaque = t.value == "true";
      } else if (t.key == "doc") {
        c.doc = t.value;
      } else {
        return unknown_key(t);
      }
    }
    out.concepts.push_back(std::move(c));
  } else if (kind == "relation") {
    RelationType r;
    r.name = name;
    r.location = where;
    for (size_t i = 2; i < tokens.size(); ++i) {
      const Token& t = tokens[i];
      if (t.key == "is_a") {
        r.parents = SplitList(t.value);
      } else if (t.key == "family") {
        auto family = ParseRelationFamily(t.value);
        if (!family.ok()) return bad_value(t, family.status());
        r.family = *family;
      } else if (t.key == "axioms") {
        for (const std::string& axiom : SplitList(t.value)) {
          if (axiom == "transitive")
            r.transitive = true;
          else if (axiom == "symmetric")
            r.symmetric = true;
          else if (axiom == "reflexive")
            r.reflexive = true;
          else if (axiom == "irreflexive")
            r.irreflexive = true;
          else if (axiom == "asymmetric")
            r.asymmetric = true;
          else {
            return absl::InvalidArgumentError(absl::StrCat(
                "unknown axiom ", Quote(axiom),
                " (one of: transitive, symmetric, reflexive, irreflexive, asymmetric)"));
          }
        }
      } else if (t.key == "inverse") {
        r.inverse_of = t.value;
      } else if (t.key == "doc") {
        r.doc = t.value;
      } else {
        return unknown_key(t);
      }
    }
    out.relation_types.push_back(std::move(r));
  } else if (kind == "event") {
    EventType e;
    e.name = name;
    e.location = where;
    for (size_t i = 2; i < tokens.size(); ++i) {
      const Token& t = tokens[i];
      if (t.key == "sequence") {
        e.sequence = SplitList(t.value);
      } else if (t.key == "subject") {
        e.subject_concept = t.value;
      } else if (t.key == "object") {
        e.object_concept = t.value;
      } else if (t.key == "doc") {
        e.doc = t.value;
      } else {
        return unknown_key(t);
      }
    }
    out.event_types.push_back(std::move(e));
  } else {
    return absl::InvalidArgumentError(
        absl::StrCat("unknown definition ", Quote(kind), " (one of: concept, relation, event)"));
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<Definitions> ParseOntologyText(absl::string_view text, absl::string_view file) {
  Definitions out;
  int line_number = 0;
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    ++line_number;
    SourceLocation where{std::string(file), line_number};
    auto tokens = Tokenize(line);
    absl::Status status = tokens.status();
    if (status.ok() && !tokens->empty()) status = ParseDefinition(*tokens, where, out);
    if (!status.ok()) {
      return absl::InvalidArgumentError(absl::StrCat(where.ToString(), ": ", status.message()));
    }
  }
  return out;
}

absl::StatusOr<Definitions> ReadOntologyFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) return absl::NotFoundError(absl::StrCat("cannot read ontology file ", Quote(path)));
  std::stringstream buffer;
  buffer << in.rdbuf();
  return ParseOntologyText(buffer.str(), path);
}

absl::StatusOr<Ontology> LoadOntologyFile(const std::string& path) {
  auto definitions = ReadOntologyFile(path);
  if (!definitions.ok()) return definitions.status();
  return Ontology::Build(*std::move(definitions));
}

std::string FormatConcept(const Concept& c) {
  std::string line = absl::StrCat("concept ", c.name);
  if (!c.parents.empty()) absl::StrAppend(&line, " is_a=", absl::StrJoin(c.parents, ","));
  if (c.qualitative_type) {
    absl::StrAppend(&line, " type=", QualitativeTypeName(*c.qualitative_type));
  }
  if (c.opaque) absl::StrAppend(&line, " opaque=", *c.opaque ? "true" : "false");
  if (!c.doc.empty()) absl::StrAppend(&line, " doc=", QuoteDoc(c.doc));
  return line;
}

std::string FormatRelationType(const RelationType& r) {
  std::string line = absl::StrCat("relation ", r.name);
  if (!r.parents.empty()) absl::StrAppend(&line, " is_a=", absl::StrJoin(r.parents, ","));
  if (r.family) absl::StrAppend(&line, " family=", RelationFamilyName(*r.family));
  std::vector<absl::string_view> axioms;
  if (r.transitive) axioms.push_back("transitive");
  if (r.symmetric) axioms.push_back("symmetric");
  if (r.reflexive) axioms.push_back("reflexive");
  if (r.irreflexive) axioms.push_back("irreflexive");
  if (r.asymmetric) axioms.push_back("asymmetric");
  if (!axioms.empty()) absl::StrAppend(&line, " axioms=", absl::StrJoin(axioms, ","));
  if (!r.inverse_of.empty()) absl::StrAppend(&line, " inverse=", r.inverse_of);
  if (!r.doc.empty()) absl::StrAppend(&line, " doc=", QuoteDoc(r.doc));
  return line;
}

std::string FormatEventType(const EventType& e) {
  std::string line = absl::StrCat("event ", e.name, " sequence=", absl::StrJoin(e.sequence, ","));
  if (!e.subject_concept.empty()) absl::StrAppend(&line, " subject=", e.subject_concept);
  if (!e.object_concept.empty()) absl::StrAppend(&line, " object=", e.object_concept);
  if (!e.doc.empty()) absl::StrAppend(&line, " doc=", QuoteDoc(e.doc));
  return line;
}

std::string FormatOntology(const Definitions& definitions) {
  std::string out = "# Concepts\n";
  for (const Concept& c : definitions.concepts) absl::StrAppend(&out, FormatConcept(c), "\n");
  absl::StrAppend(&out, "\n# Relation types\n");
  for (const RelationType& r : definitions.relation_types) {
    absl::StrAppend(&out, FormatRelationType(r), "\n");
  }
  absl::StrAppend(&out, "\n# Event types\n");
  for (const EventType& e : definitions.event_types) {
    absl::StrAppend(&out, FormatEventType(e), "\n");
  }
  return out;
}

}  // namespace qstrr::ontology
