// The pieces every qstrr command shares: the connection settings (Context) and the table of
// commands (CommandSpec) that main() dispatches on and prints the help from.
//
// A command's Run function gets the parsed command line, reads and checks every argument first
// (a bad one exits 2 before any RPC), then makes its calls and prints. It returns the exit code:
// 0 success, 1 an RPC failed (printed as "qstrr: CODE: message"), 2 a usage error.
#ifndef QSTRR_CLIENTS_CLI_COMMAND_H_
#define QSTRR_CLIENTS_CLI_COMMAND_H_

#include <algorithm>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/time/time.h"
#include "clients/cli/command_line.h"
#include "grpcpp/channel.h"
#include "grpcpp/client_context.h"
#include "grpcpp/support/status.h"

namespace qstrr::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitRpcError = 1;
inline constexpr int kExitUsage = 2;

inline constexpr char kDefaultServer[] = "127.0.0.1:50051";
// Applies to each unary RPC and each page of a list unless --timeout is given.
inline constexpr absl::Duration kDefaultTimeout = absl::Seconds(30);

// Connection settings from the global flags. Not thread-safe; one per process.
class Context {
 public:
  Context(std::string server, bool json, std::optional<absl::Duration> timeout)
      : server_(std::move(server)), json_(json), timeout_(timeout) {}

  const std::string& server() const { return server_; }
  bool json() const { return json_; }
  // The channel to the server, created on first use (creating it does not connect).
  std::shared_ptr<grpc::Channel> channel();
  // Sets the deadline of a unary call: --timeout, or kDefaultTimeout.
  void SetDeadline(grpc::ClientContext* ctx) const;
  // Sets the deadline of a stream: --timeout when given; no deadline otherwise.
  void SetStreamDeadline(grpc::ClientContext* ctx) const;

  // The command being run ("entity create"), named in usage errors.
  void set_command(std::string command) { command_ = std::move(command); }
  // Prints "qstrr: MESSAGE" and where to find the usage to stderr; returns kExitUsage.
  int UsageError(const absl::Status& status) const;
  // Prints "qstrr: CODE: MESSAGE" to stderr; returns kExitRpcError.
  int RpcError(const grpc::Status& status) const;

 private:
  std::string server_;
  bool json_;
  std::optional<absl::Duration> timeout_;
  std::shared_ptr<grpc::Channel> channel_;
  std::string command_;
};

struct CommandSpec {
  std::string area;  // "entity"; "health" for the one command without a verb
  std::string verb;  // "create"; empty for `qstrr health`
  std::string args;  // the positional arguments for the usage line: "ID", "FILE|-"
  int min_positional = 0;
  int max_positional = 0;
  std::vector<FlagSpec> flags;
  std::string summary;  // one line
  std::string details;  // more paragraphs for `qstrr AREA VERB --help`; may be empty
  int (*run)(Context& ctx, const ParsedArgs& args) = nullptr;
};

// Makes one unary call with the context's deadline: Call(ctx, *stub, &Stub::GetEntity, req, &resp).
template <typename Stub, typename Request, typename Response>
grpc::Status Call(Context& ctx, Stub& stub,
                  grpc::Status (Stub::*method)(grpc::ClientContext*, const Request&, Response*),
                  const Request& request, Response* response) {
  grpc::ClientContext call;
  ctx.SetDeadline(&call);
  return (stub.*method)(&call, request, response);
}

// Fetches the pages of a list into *merged, following next_page_token from `first_token`, until
// the last page or `limit` items. `fetch(page_size, token, &page)` makes one call (page_size 0
// means the server's default); `items(response)` is the response's mutable repeated field.
// *merged's next_page_token is where a later call would go on ("" after the last page).
template <typename Response, typename FetchPage, typename Items>
grpc::Status FetchAll(std::optional<int64_t> limit, int32_t max_page_size,
                      const std::string& first_token, FetchPage fetch, Items items,
                      Response* merged) {
  std::string token = first_token;
  while (true) {
    int32_t page_size = 0;
    if (limit.has_value()) {
      int64_t remaining = *limit - items(*merged)->size();
      page_size = static_cast<int32_t>(std::min<int64_t>(remaining, max_page_size));
    }
    Response page;
    if (grpc::Status s = fetch(page_size, token, &page); !s.ok()) return s;
    bool empty = items(page)->empty();
    for (auto& item : *items(page)) *items(*merged)->Add() = std::move(item);
    if (limit.has_value() && items(*merged)->size() > *limit) {
      items(*merged)->DeleteSubrange(*limit, items(*merged)->size() - *limit);
    }
    bool stuck = empty && page.next_page_token() == token;  // a server that makes no progress
    token = page.next_page_token();
    merged->set_next_page_token(token);
    if (token.empty() || stuck || (limit.has_value() && items(*merged)->size() >= *limit)) {
      return grpc::Status::OK;
    }
  }
}

// Flags several commands share.
inline FlagSpec AsOfFlag() {
  return {"--as-of", "T", "read what the knowledge base believed at record time T"};
}
inline FlagSpec LimitFlag() {
  return {"--limit", "N", "print at most N (pages are followed until then; default all)"};
}
inline FlagSpec PageTokenFlag() {
  return {"--page-token", "TOKEN", "start at this page (the nextPageToken of a --json list)"};
}

// The commands of each area, in the order the help lists them.
std::vector<CommandSpec> HealthCommands();
std::vector<CommandSpec> OntologyCommands();
std::vector<CommandSpec> EntityCommands();
std::vector<CommandSpec> PoseCommands();
std::vector<CommandSpec> RelationCommands();
// event list, event relation: what the monitor derived (event_commands.cc).
std::vector<CommandSpec> EventCommands();
// coverage: the CCTV evaluation (coverage_command.cc).
std::vector<CommandSpec> CoverageCommands();
// scenario run (scenario_command.cc, scenario.cc).
std::vector<CommandSpec> ScenarioCommands();
// clients/cli/map_commands.cc: map upload|get|list|reference (IngestService).
std::vector<CommandSpec> MapCommands();
// relate, shape check: computed in the client from mesh files, no server (geometry_commands.cc).
std::vector<CommandSpec> GeometryCommands();
// import ifc: a building from an IFC file, read in the client (import_command.cc, bim/).
std::vector<CommandSpec> ImportCommands();
// export gltf, export obj: a building's shapes in a file (export_command.cc).
std::vector<CommandSpec> ExportCommands();
std::vector<CommandSpec> ReasonCommands();
// reason check, infer, inferred, related: the ReasoningService (reasoning_commands.cc).
std::vector<CommandSpec> ReasoningCommands();

// The flags every command accepts, before or after the verb.
std::vector<FlagSpec> GlobalFlags();

}  // namespace qstrr::cli

#endif  // QSTRR_CLIENTS_CLI_COMMAND_H_
