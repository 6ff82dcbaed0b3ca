// qstrr reason close / solve: qualitative reasoning over RCC-8 constraint networks read from a
// file (docs/reasoning.md), computed here without a server, so that scripts and design tools can
// check requirements such as "the server room lies inside the basement" against each other.
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "clients/cli/command.h"
#include "reasoner/algebra/constraint_network.h"

namespace qstrr::cli {
namespace {

using reasoner::ConstraintNetwork;
using reasoner::Rcc8Set;

std::string Names(Rcc8Set s) {
  return absl::StrJoin(s.relations(), " ", [](std::string* out, geometry::Rcc8 r) {
    absl::StrAppend(out, geometry::Rcc8Name(r));
  });
}

// The network of FILE ("-": stdin), or exits: 2 when it cannot be opened, 1 when it is invalid.
std::optional<ConstraintNetwork> Load(Context& ctx, const std::string& path, int* exit_code) {
  std::stringstream text;
  if (path == "-") {
    text << std::cin.rdbuf();
  } else {
    std::ifstream file(path);
    if (!file) {
      *exit_code = ctx.UsageError(absl::InvalidArgumentError(absl::StrCat("cannot open ", path)));
      return std::nullopt;
    }
    text << file.rdbuf();
  }
  absl::StatusOr<ConstraintNetwork> net =
      reasoner::ParseNetwork(text.str(), path == "-" ? "<stdin>" : path);
  if (!net.ok()) {
    std::cerr << "qstrr: " << net.status().message() << "\n";
    *exit_code = kExitRpcError;
    return std::nullopt;
  }
  return *std::move(net);
}

void PrintClash(const ConstraintNetwork& net, const reasoner::Clash& c) {
  std::cout << "inconsistent\n";
  if (c.i == c.k && c.k == c.j) {
    std::cout << net.name(c.i) << " " << net.name(c.i) << " (a region is EQ to itself)\n";
    return;
  }
  if (c.k == c.j && c.ij.empty() && c.ik.empty()) {
    std::cout << net.name(c.i) << " " << net.name(c.j)
              << " (its constraints have no relation in common)\n";
    return;
  }
  std::cout << net.name(c.i) << " " << net.name(c.k) << " " << Names(c.ik) << "\n"
            << net.name(c.k) << " " << net.name(c.j) << " " << Names(c.kj) << "\n"
            << net.name(c.i) << " " << net.name(c.j) << " " << Names(c.ij) << "\n";
}

int RunClose(Context& ctx, const ParsedArgs& args) {
  int exit_code = kExitOk;
  std::optional<ConstraintNetwork> net = Load(ctx, args.positional[0], &exit_code);
  if (!net) return exit_code;
  if (std::optional<reasoner::Clash> clash = reasoner::AlgebraicClosure(&*net)) {
    PrintClash(*net, *clash);
    return kExitOk;
  }
  std::cout << "closed\n";
  for (int i = 0; i < net->size(); ++i) {
    for (int j = i + 1; j < net->size(); ++j) {
      if (net->Get(i, j).universal()) continue;
      std::cout << net->name(i) << " " << net->name(j) << " " << Names(net->Get(i, j)) << "\n";
    }
  }
  return kExitOk;
}

int RunSolve(Context& ctx, const ParsedArgs& args) {
  int exit_code = kExitOk;
  std::optional<ConstraintNetwork> net = Load(ctx, args.positional[0], &exit_code);
  if (!net) return exit_code;
  if (!reasoner::Solve(&*net)) {
    std::cout << "inconsistent\n";
    return kExitOk;
  }
  std::cout << "consistent\n";
  for (int i = 0; i < net->size(); ++i) {
    for (int j = i + 1; j < net->size(); ++j) {
      std::cout << net->name(i) << " " << net->name(j) << " " << Names(net->Get(i, j)) << "\n";
    }
  }
  return kExitOk;
}

constexpr char kFormat[] =
    "FILE (\"-\": stdin) holds one constraint a line, \"A B REL [REL ...]\": the relation of A "
    "to B is one of the listed base relations (DC EC PO EQ TPP TPPi NTPP NTPPi, any case). '#' "
    "starts a comment. Names are letters, digits, '_', '-' and '.'. A pair may appear in either "
    "order and more than once: the constraints intersect. An invalid line prints "
    "\"qstrr: FILE:LINE: message\" and exits 1.";

}  // namespace

std::vector<CommandSpec> ReasonCommands() {
  return {
      {
          .area = "reason",
          .verb = "close",
          .args = "FILE",
          .min_positional = 1,
          .max_positional = 1,
          .flags = {},
          .summary = "algebraic closure of an RCC-8 constraint network (no server)",
          .details = absl::StrCat(
              kFormat,
              "\nPrints \"closed\" and then \"A B REL ...\" for every pair whose relation is not "
              "the universal one (names in order of first appearance), or \"inconsistent\" and "
              "the three constraints that clash (A-to-K and K-to-B compose to nothing of "
              "A-to-B). Exits 0 either way.\n"
              "  qstrr reason close requirements.txt"),
          .run = RunClose,
      },
      {
          .area = "reason",
          .verb = "solve",
          .args = "FILE",
          .min_positional = 1,
          .max_positional = 1,
          .flags = {},
          .summary = "a consistent atomic scenario of an RCC-8 network, or \"inconsistent\"",
          .details = absl::StrCat(
              kFormat,
              "\nPrints \"consistent\" and then \"A B REL\" for every pair (one base relation "
              "each, refining the input), or \"inconsistent\" when no scenario exists. Exits 0 "
              "either way.\n"
              "  qstrr reason solve requirements.txt"),
          .run = RunSolve,
      },
  };
}

}  // namespace qstrr::cli
