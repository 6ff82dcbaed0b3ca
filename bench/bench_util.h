// What the benchmarks share: fresh folders and qstrrd running in process on a loopback port.
#ifndef QSTRR_BENCH_BENCH_UTIL_H_
#define QSTRR_BENCH_BENCH_UTIL_H_

#include <unistd.h>

#include <filesystem>
#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "grpcpp/grpcpp.h"
#include "server/server.h"

namespace qstrr::bench {

// An empty folder of its own under the temporary directory.
inline std::filesystem::path FreshDir(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() /
             ("qstrr_bench_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// qstrrd in process on a free loopback port with its database in a folder, and a channel to it
// (messages up to 64 MiB, as qstrrd takes).
struct InProcess {
  std::unique_ptr<server::Server> server;
  std::shared_ptr<grpc::Channel> channel;

  // Stops the server and removes its folder.
  void Stop(const std::filesystem::path& dir) {
    Shutdown();
    std::filesystem::remove_all(dir);
  }
  void Shutdown() {
    server->Shutdown(absl::Seconds(5));
    server->Wait();
    server.reset();
  }
};

inline absl::StatusOr<InProcess> StartServer(const std::filesystem::path& dir,
                                             bool monitor = true) {
  server::ServerOptions options;
  options.listen = "127.0.0.1:0";
  options.db_path = (dir / "kb.db").string();
  options.monitor = monitor;
  auto started = server::Server::Start(options);
  if (!started.ok()) return started.status();
  grpc::ChannelArguments args;
  args.SetMaxSendMessageSize(64 << 20);
  args.SetMaxReceiveMessageSize(64 << 20);
  auto channel = grpc::CreateCustomChannel("127.0.0.1:" + std::to_string((*started)->port()),
                                           grpc::InsecureChannelCredentials(), args);
  return InProcess{*std::move(started), std::move(channel)};
}

}  // namespace qstrr::bench

#endif  // QSTRR_BENCH_BENCH_UTIL_H_
