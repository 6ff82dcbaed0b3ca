// qstrrd assembled: the store, the knowledge base and the gRPC server with its services,
// grpc.health.v1 and server reflection. main.cc wraps it in a process; tests start it in process.
//
// Thread safety: Shutdown and Wait may be called from any thread, each once.
#ifndef QSTRR_SERVER_SERVER_H_
#define QSTRR_SERVER_SERVER_H_

#include <functional>
#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "reasoner/event_hub.h"

namespace qstrr::server {

struct ServerOptions {
  // HOST:PORT; port 0 picks a free one (see Server::port()).
  std::string listen = "127.0.0.1:50051";
  std::string db_path = "var/qstrr.db";
  // An ontology file; empty for the built-in default ontology (ontology/default.qont).
  std::string ontology_path;
  // Derive relation changes and events as things move (off only for benchmarks' baselines).
  bool monitor = true;
  // The largest map an upload may hold (RESOURCE_EXHAUSTED above it).
  int64_t max_map_points = 500'000'000;
  // The watchers' window of recent events and each one's backlog (reasoner/event_hub.h).
  reasoner::EventHubOptions watchers;
  // The most store reads that run at once (storage/sqlite_store.h); more wait their turn.
  int max_readers = 4;
  // How much lower the priority (the nice value, added) of the threads serving the calls other
  // than StreamPoses and WatchEvents is (server/call_priority.h); 0: the same.
  int call_nice = 10;
  // The threads every WatchEvents stream shares (server/watch_stream.h).
  int watch_threads = 2;
  // The monitor's checkpoints and correction window (reasoner/knowledge_base.h).
  int64_t checkpoint_every = 50'000;
  // Cameras at rest are followed with their visible volumes (KnowledgeBaseOptions::occlusion).
  bool occlusion = false;
  absl::Duration correction_window = absl::Minutes(2);
  // Progress while opening the store; unset: silent.
  std::function<void(absl::string_view)> log;
  // The most points and triangles one shape may have (RESOURCE_EXHAUSTED above them).
  int64_t max_shape_points = 1'000'000;
  int64_t max_shape_triangles = 1'000'000;
};

// Process-wide settings for qstrrd (its main calls it; so do benchmarks that run the server in
// process): map chunks are buffers of tens of MB, which glibc would otherwise map and unmap (and
// the kernel zero) for every chunk; abseil's check of every lock for cycles is off.
void TuneProcess();

class Server {
 public:
  // Opens the store (creating the database's folder if missing), loads the ontology, starts
  // serving, and reports SERVING on grpc.health.v1. Errors: the store's (a database in use by
  // another qstrrd is FAILED_PRECONDITION), the ontology file's with file and line, UNAVAILABLE
  // when the address cannot be bound.
  static absl::StatusOr<std::unique_ptr<Server>> Start(const ServerOptions& options);
  ~Server();

  int port() const;
  // The ontology version after replaying the stored extensions.
  int64_t ontology_version() const;

  // Stops accepting calls, lets the calls in flight finish for up to `grace` (then cancels
  // them), and closes the store.
  void Shutdown(absl::Duration grace);
  // Blocks until Shutdown has finished.
  void Wait();

 private:
  struct State;
  explicit Server(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

// The text of ontology/default.qont, built into the binary.
extern const char kDefaultOntologyText[];

}  // namespace qstrr::server

#endif  // QSTRR_SERVER_SERVER_H_
