// The text of `qstrr help`, `qstrr AREA --help` and `qstrr AREA VERB --help`, generated from the
// command table so that it cannot drift from what the parser accepts.
#ifndef QSTRR_CLIENTS_CLI_HELP_H_
#define QSTRR_CLIENTS_CLI_HELP_H_

#include <ostream>
#include <string>
#include <vector>

#include "clients/cli/command.h"

namespace qstrr::cli {

// Every command of the client.
std::vector<CommandSpec> AllCommands();

// "qstrr entity get ID [FLAGS]": the required flags spelled out, the rest as [FLAGS].
std::string UsageLine(const CommandSpec& command);

// The global flags, every command with its summary, times and exit codes.
void PrintOverview(const std::vector<CommandSpec>& commands, std::ostream& out);
// The commands of one area with their usage lines and summaries.
void PrintArea(const std::vector<CommandSpec>& commands, const std::string& area,
               std::ostream& out);
// One command: usage line, summary, flags, details.
void PrintCommand(const CommandSpec& command, std::ostream& out);

}  // namespace qstrr::cli

#endif  // QSTRR_CLIENTS_CLI_HELP_H_
