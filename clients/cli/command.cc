#include "clients/cli/command.h"

#include <chrono>
#include <iostream>

#include "absl/status/status.h"
#include "grpcpp/create_channel.h"
#include "grpcpp/security/credentials.h"
#include "grpcpp/support/channel_arguments.h"

namespace qstrr::cli {

std::shared_ptr<grpc::Channel> Context::channel() {
  if (channel_ == nullptr) {
    grpc::ChannelArguments args;
    args.SetMaxReceiveMessageSize(-1);  // a page of entities with meshes can pass 4 MB
    channel_ = grpc::CreateCustomChannel(server_, grpc::InsecureChannelCredentials(), args);
  }
  return channel_;
}

void Context::SetDeadline(grpc::ClientContext* ctx) const {
  absl::Duration d = timeout_.value_or(kDefaultTimeout);
  ctx->set_deadline(std::chrono::system_clock::now() + absl::ToChronoNanoseconds(d));
}

void Context::SetStreamDeadline(grpc::ClientContext* ctx) const {
  if (timeout_.has_value()) {
    ctx->set_deadline(std::chrono::system_clock::now() + absl::ToChronoNanoseconds(*timeout_));
  }
}

int Context::UsageError(const absl::Status& status) const {
  std::cerr << "qstrr: " << status.message() << "\n";
  if (!command_.empty()) {
    std::cerr << "Run 'qstrr " << command_ << " --help' for usage.\n";
  }
  return kExitUsage;
}

int Context::RpcError(const grpc::Status& status) const {
  // gRPC and abseil share the canonical code numbers.
  std::string code = absl::StatusCodeToString(static_cast<absl::StatusCode>(status.error_code()));
  std::cerr << "qstrr: " << code << ": " << status.error_message();
  if (status.error_code() == grpc::StatusCode::UNAVAILABLE) {
    std::cerr << " (server " << server_ << ")";
  }
  std::cerr << "\n";
  return kExitRpcError;
}

std::vector<FlagSpec> GlobalFlags() {
  return {
      {"--server", "ADDR",
       "the qstrrd address, HOST:PORT (default $QSTRR_SERVER, else 127.0.0.1:50051)"},
      {"--json", "", "print the responses as protobuf JSON, one document per line"},
      {"--timeout", "SECONDS", "deadline of each call (default 30; streams: none)"},
      {"--help", "", "print the usage of the command and exit"},
  };
}

}  // namespace qstrr::cli
