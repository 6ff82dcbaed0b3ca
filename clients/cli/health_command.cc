// qstrr health: grpc.health.v1.Health/Check.
#include <iostream>

#include "clients/cli/command.h"
#include "clients/cli/output.h"
#include "grpc/health/v1/health.grpc.pb.h"

namespace qstrr::cli {
namespace {

using grpc::health::v1::Health;
using grpc::health::v1::HealthCheckRequest;
using grpc::health::v1::HealthCheckResponse;

int RunHealth(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  HealthCheckRequest request;
  request.set_service(r.String("--service"));
  if (!r.ok()) return ctx.UsageError(r.status());

  grpc::ClientContext call;
  ctx.SetDeadline(&call);
  // With --wait the call waits for the server to come up, until the deadline.
  call.set_wait_for_ready(r.Has("--wait"));
  HealthCheckResponse response;
  grpc::Status status = Health::NewStub(ctx.channel())->Check(&call, request, &response);
  if (status.error_code() == grpc::StatusCode::NOT_FOUND && !request.service().empty()) {
    // grpc.health.v1: Check answers NOT_FOUND for a service the server does not know.
    response.set_status(HealthCheckResponse::SERVICE_UNKNOWN);
  } else if (!status.ok()) {
    return ctx.RpcError(status);
  }
  if (ctx.json()) {
    PrintJson(response, std::cout);
  } else {
    std::cout << HealthCheckResponse::ServingStatus_Name(response.status()) << "\n";
  }
  return response.status() == HealthCheckResponse::SERVING ? kExitOk : kExitRpcError;
}

}  // namespace

std::vector<CommandSpec> HealthCommands() {
  return {{
      .area = "health",
      .verb = "",
      .args = "",
      .flags = {{"--service", "NAME", "the service to check (default: the whole server)"},
                {"--wait", "", "wait for the server to come up, until the deadline"}},
      .summary = "ask the server whether it is serving (grpc.health.v1)",
      .details = "Prints SERVING, NOT_SERVING or SERVICE_UNKNOWN. Exits 0 when SERVING, 1 "
                 "otherwise, so that scripts can wait for the server with\n"
                 "  qstrr health --wait --timeout 10",
      .run = RunHealth,
  }};
}

}  // namespace qstrr::cli
