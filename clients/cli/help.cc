#include "clients/cli/help.h"

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"

namespace qstrr::cli {
namespace {

constexpr char kSynopsis[] =
    "usage: qstrr [--server ADDR] [--json] [--timeout SECONDS] AREA VERB [ARGS] [FLAGS]\n";

constexpr char kNotes[] =
    "Times: RFC 3339 (2026-12-12T08:00:00.5Z, 2026-12-12T09:00:00+01:00), \"now\", or\n"
    "@UNIX_SECONDS[.FRACTION]; printed as RFC 3339 in UTC. Lists follow the pages to the end.\n"
    "--json prints each response as protobuf JSON on one line; a list prints one response\n"
    "holding all the pages read.\n"
    "Exit status: 0 success, 1 the server refused or failed a request (\"qstrr: CODE: message\"\n"
    "on stderr), 2 a usage error (nothing was sent). relate and shape check read mesh files and\n"
    "compute here, without a server; they exit 1 when a file cannot be read or is not a valid "
    "solid.\n";

constexpr size_t kWidth = 100;

// Words of `text` in lines of at most kWidth columns; the first line starts at column `start`,
// the others at `indent` (with `indent` blanks written).
std::string Wrap(absl::string_view text, size_t start, size_t indent) {
  std::string out;
  size_t column = start;
  for (absl::string_view word : absl::StrSplit(text, ' ', absl::SkipEmpty())) {
    if (column > indent && column + 1 + word.size() > kWidth) {
      out += "\n" + std::string(indent, ' ');
      column = indent;
    } else if (column > indent || (column == indent && !out.empty())) {
      out += ' ';
      ++column;
    }
    absl::StrAppend(&out, word);
    column += word.size();
  }
  return out;
}

// Paragraphs wrapped; lines that start with two blanks (examples) are kept as they are.
std::string WrapParagraphs(absl::string_view text) {
  std::string out;
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    if (absl::StartsWith(line, "  ")) {
      absl::StrAppend(&out, line, "\n");
    } else {
      absl::StrAppend(&out, Wrap(line, 0, 0), "\n");
    }
  }
  return out;
}

void PrintFlags(const std::vector<FlagSpec>& flags, std::ostream& out) {
  constexpr size_t kColumn = 30;
  for (const FlagSpec& f : flags) {
    std::string left = absl::StrCat("  ", f.name);
    if (!f.value_name.empty()) absl::StrAppend(&left, " ", f.value_name);
    if (left.size() + 2 > kColumn) {
      out << left << "\n" << std::string(kColumn, ' ');
    } else {
      out << left << std::string(kColumn - left.size(), ' ');
    }
    out << Wrap(absl::StrCat(f.help, f.required ? " (required)" : ""), kColumn, kColumn) << "\n";
  }
}

std::string CommandName(const CommandSpec& c) {
  return c.verb.empty() ? c.area : absl::StrCat(c.area, " ", c.verb);
}

}  // namespace

std::vector<CommandSpec> AllCommands() {
  std::vector<CommandSpec> all;
  for (auto area : {HealthCommands, OntologyCommands, EntityCommands, PoseCommands,
                    RelationCommands, EventCommands, CoverageCommands, ScenarioCommands,
                    MapCommands, GeometryCommands, ImportCommands, ExportCommands, ReasonCommands,
                    ReasoningCommands}) {
    for (CommandSpec& c : area()) all.push_back(std::move(c));
  }
  return all;
}

std::string UsageLine(const CommandSpec& c) {
  std::string line = absl::StrCat("qstrr ", CommandName(c));
  if (!c.args.empty()) absl::StrAppend(&line, " ", c.args);
  bool optional = false;
  for (const FlagSpec& f : c.flags) {
    if (f.required) {
      absl::StrAppend(&line, " ", f.name, f.value_name.empty() ? "" : " ", f.value_name);
    } else {
      optional = true;
    }
  }
  if (optional) absl::StrAppend(&line, " [FLAGS]");
  return line;
}

void PrintOverview(const std::vector<CommandSpec>& commands, std::ostream& out) {
  out << "qstrr: the command-line client of the qstrr knowledge base (qstrrd).\n\n"
      << kSynopsis << "\nGlobal flags (also accepted after the verb):\n";
  PrintFlags(GlobalFlags(), out);
  out << "\nCommands:\n";
  size_t width = 0;
  for (const CommandSpec& c : commands) width = std::max(width, CommandName(c).size());
  std::string area;
  for (const CommandSpec& c : commands) {
    if (c.area != area && !area.empty()) out << "\n";
    area = c.area;
    std::string name = CommandName(c);
    out << "  " << name << std::string(width + 2 - name.size(), ' ')
        << Wrap(c.summary, width + 4, width + 4) << "\n";
  }
  out << "\n"
      << kNotes
      << "\nRun 'qstrr AREA --help' or 'qstrr AREA VERB --help' for the arguments and flags of "
         "a command;\ndocs/cli.md has the full manual.\n";
}

void PrintArea(const std::vector<CommandSpec>& commands, const std::string& area,
               std::ostream& out) {
  out << "usage: qstrr " << area << " VERB [ARGS] [FLAGS]\n\n";
  for (const CommandSpec& c : commands) {
    if (c.area != area) continue;
    out << "  " << UsageLine(c) << "\n      " << Wrap(c.summary, 6, 6) << "\n";
  }
  out << "\nRun 'qstrr " << area << " VERB --help' for the flags of a verb, 'qstrr help' for "
      << "the global flags.\n";
}

void PrintCommand(const CommandSpec& c, std::ostream& out) {
  out << "usage: " << UsageLine(c) << "\n\n" << Wrap(c.summary, 0, 0) << "\n";
  if (!c.flags.empty()) {
    out << "\nFlags:\n";
    PrintFlags(c.flags, out);
  }
  if (!c.details.empty()) out << "\n" << WrapParagraphs(c.details);
  out << "\nGlobal flags: --server ADDR, --json, --timeout SECONDS (see 'qstrr help').\n";
}

}  // namespace qstrr::cli
