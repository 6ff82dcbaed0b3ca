// qstrr: the command-line client of qstrrd. This file reads the global flags, finds the command
// and runs it; the commands live in *_commands.cc, their table in help.cc. See docs/cli.md.
#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "clients/cli/command.h"
#include "clients/cli/command_line.h"
#include "clients/cli/help.h"
#include "clients/cli/values.h"

namespace qstrr::cli {
namespace {

struct Globals {
  std::string server;
  bool json = false;
  std::optional<absl::Duration> timeout;
};

// Applies the global flags of `args` on top of *globals. Errors: InvalidArgument.
absl::Status ApplyGlobals(const ParsedArgs& args, Globals* globals) {
  if (auto it = args.flags.find("--server"); it != args.flags.end()) {
    if (it->second.empty()) return absl::InvalidArgumentError("--server: the address is empty");
    globals->server = it->second;
  }
  if (args.flags.contains("--json")) globals->json = true;
  if (auto it = args.flags.find("--timeout"); it != args.flags.end()) {
    absl::StatusOr<double> s = ParseDouble(it->second);
    if (!s.ok() || *s <= 0 || *s > 1e7) {
      return absl::InvalidArgumentError(absl::StrCat(
          "--timeout: \"", it->second, "\" is not a number of seconds greater than 0"));
    }
    globals->timeout = absl::Seconds(*s);
  }
  return absl::OkStatus();
}

bool IsHelp(const std::string& arg) { return arg == "--help" || arg == "-h"; }

bool WantsHelp(const std::vector<std::string>& args) {
  for (const std::string& arg : args) {
    if (arg == "--") return false;
    if (IsHelp(arg)) return true;
  }
  return false;
}

// `flags` followed by the global flags (--help is handled before parsing).
std::vector<FlagSpec> FlagsWithGlobals(std::vector<FlagSpec> flags) {
  for (FlagSpec& g : GlobalFlags()) {
    if (g.name != "--help") flags.push_back(std::move(g));
  }
  return flags;
}

int Main(const std::vector<std::string>& argv) {
  const std::vector<CommandSpec> commands = AllCommands();
  Context usage_ctx("", false, std::nullopt);  // reports usage errors before the real one exists

  // The global flags before AREA (and between AREA and VERB) are collected here; those after
  // the verb are parsed with the command's own flags.
  std::vector<FlagSpec> globals_only = FlagsWithGlobals({});
  std::vector<std::string> before;
  size_t i = 0;
  auto take_globals = [&] {
    while (i < argv.size() && argv[i].size() > 1 && argv[i][0] == '-' && !IsHelp(argv[i])) {
      const std::string flag = argv[i++];
      before.push_back(flag);
      for (const FlagSpec& f : globals_only) {
        // "--server ADDR": the value is the next argument ("--server=ADDR" carries its own).
        if (f.name == flag && !f.value_name.empty() && i < argv.size()) {
          before.push_back(argv[i++]);
        }
      }
    }
  };
  take_globals();
  if (i < argv.size() && IsHelp(argv[i])) {
    PrintOverview(commands, std::cout);
    return kExitOk;
  }
  if (absl::StatusOr<ParsedArgs> early = ParseArgs(before, globals_only, 0, 0); !early.ok()) {
    return usage_ctx.UsageError(early.status());
  }

  if (i >= argv.size()) {
    PrintOverview(commands, std::cerr);
    return kExitUsage;
  }
  const std::string area = argv[i++];
  if (area == "help") {
    std::vector<std::string> topic(argv.begin() + i, argv.end());
    if (topic.empty()) {
      PrintOverview(commands, std::cout);
      return kExitOk;
    }
    for (const CommandSpec& c : commands) {
      bool whole_area = topic.size() == 1 && c.area == topic[0];
      if ((whole_area && c.verb.empty()) ||
          (topic.size() == 2 && c.area == topic[0] && c.verb == topic[1])) {
        PrintCommand(c, std::cout);
        return kExitOk;
      }
      if (whole_area) {
        PrintArea(commands, topic[0], std::cout);
        return kExitOk;
      }
    }
    return usage_ctx.UsageError(absl::InvalidArgumentError(
        absl::StrCat("no help on \"", absl::StrJoin(topic, " "), "\"; try 'qstrr help'")));
  }

  std::vector<std::string> areas;
  const CommandSpec* command = nullptr;
  for (const CommandSpec& c : commands) {
    if (areas.empty() || areas.back() != c.area) areas.push_back(c.area);
    if (c.area == area && c.verb.empty()) command = &c;
  }
  // An area with a command of its own may have verbs too (`qstrr coverage SUBJECT` and `qstrr
  // coverage area`): a verb of the area's names the verb's command.
  if (command != nullptr && i < argv.size()) {
    for (const CommandSpec& c : commands) {
      if (c.area == area && !c.verb.empty() && c.verb == argv[i]) {
        command = &c;
        ++i;
        break;
      }
    }
  }
  if (std::find(areas.begin(), areas.end(), area) == areas.end()) {
    return usage_ctx.UsageError(absl::InvalidArgumentError(
        absl::StrCat("unknown area \"", area, "\" (one of ", absl::StrJoin(areas, ", "),
                     "); try 'qstrr help'")));
  }
  if (command == nullptr) {
    take_globals();
    if (i >= argv.size()) {
      std::cerr << "qstrr: " << area << ": missing verb\n";
      PrintArea(commands, area, std::cerr);
      return kExitUsage;
    }
    const std::string verb = argv[i++];
    if (IsHelp(verb) || verb == "help") {
      PrintArea(commands, area, std::cout);
      return kExitOk;
    }
    std::vector<std::string> verbs;
    for (const CommandSpec& c : commands) {
      if (c.area != area) continue;
      verbs.push_back(c.verb);
      if (c.verb == verb) command = &c;
    }
    if (command == nullptr) {
      return usage_ctx.UsageError(absl::InvalidArgumentError(
          absl::StrCat("unknown verb \"", verb, "\" for ", area, " (one of ",
                       absl::StrJoin(verbs, ", "), "); try 'qstrr ", area, " --help'")));
    }
  }
  const std::string name = command->verb.empty() ? area : absl::StrCat(area, " ", command->verb);
  usage_ctx.set_command(name);

  absl::StatusOr<ParsedArgs> leading = ParseArgs(before, globals_only, 0, 0);
  if (!leading.ok()) return usage_ctx.UsageError(leading.status());
  std::vector<std::string> rest(argv.begin() + i, argv.end());
  if (WantsHelp(rest)) {
    PrintCommand(*command, std::cout);
    return kExitOk;
  }
  std::vector<std::string> arg_names = absl::StrSplit(command->args, ' ', absl::SkipEmpty());
  absl::StatusOr<ParsedArgs> parsed =
      ParseArgs(rest, FlagsWithGlobals(command->flags), command->min_positional,
                command->max_positional, arg_names);
  if (!parsed.ok()) return usage_ctx.UsageError(parsed.status());

  Globals globals;
  const char* env = std::getenv("QSTRR_SERVER");
  globals.server = env != nullptr && *env != '\0' ? env : kDefaultServer;
  for (const ParsedArgs* args : {&*leading, &*parsed}) {
    if (absl::Status s = ApplyGlobals(*args, &globals); !s.ok()) return usage_ctx.UsageError(s);
  }
  Context ctx(globals.server, globals.json, globals.timeout);
  ctx.set_command(name);
  return command->run(ctx, *parsed);
}

}  // namespace
}  // namespace qstrr::cli

int main(int argc, char** argv) {
  std::ios::sync_with_stdio(false);
  return qstrr::cli::Main(std::vector<std::string>(argv + 1, argv + argc));
}
