// qstrrd: the qstrr knowledge-base service.
//
//   qstrrd [--listen HOST:PORT] [--db PATH] [--ontology FILE] [--max_map_points N]
//          [--max_shape_points N] [--max_shape_triangles N] [--shutdown_grace_ms MS]
//
// Flags are spelled with underscores, as abseil defines them; --help lists them.
// Stops on SIGTERM or SIGINT: finishes the calls in flight, closes the store, exits 0.
#include <signal.h>

#include <algorithm>
#include <cstdio>
#include <thread>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "absl/flags/usage_config.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/time/time.h"
#include "server/server.h"

ABSL_FLAG(std::string, listen, "127.0.0.1:50051", "HOST:PORT to serve on (port 0: any free)");
ABSL_FLAG(std::string, db, "var/qstrr.db", "the SQLite database file (created if missing)");
ABSL_FLAG(std::string, ontology, "",
          "an ontology file (docs/ontology-format.md); default: the built-in default ontology");
ABSL_FLAG(int64_t, max_map_points, 500'000'000,
          "the most points a map upload may hold (more is RESOURCE_EXHAUSTED)");
ABSL_FLAG(int64_t, watch_window, 100'000,
          "how many recent events are kept in memory for watchers (older ones are read from the "
          "store)");
ABSL_FLAG(int64_t, watch_backlog, 20'000,
          "how many matching events a watcher may leave undelivered before it is ended with "
          "RESOURCE_EXHAUSTED (it resumes from the seq the message names)");
ABSL_FLAG(int32_t, watch_threads, 2,
          "the threads all WatchEvents streams share to read catch-up pages and start writes "
          "(a stream holds none while it waits)");
ABSL_FLAG(int32_t, max_readers, 4,
          "the most store reads that run at once, each on a connection of its own; more wait "
          "their turn (the writer keeps its share of the CPU)");
ABSL_FLAG(int32_t, call_nice, 10,
          "added to the nice value of the threads serving calls other than StreamPoses and "
          "WatchEvents: on a busy machine the ingest stream keeps its share of the CPU; 0: the "
          "same priority for all");
ABSL_FLAG(int64_t, checkpoint_every, 50'000,
          "write a checkpoint of the monitor every this many samples followed: reopening the "
          "store replays at most about this many");
ABSL_FLAG(bool, occlusion, false,
          "follow each camera at rest with what it can see past the opaque entities of its "
          "building (its visible volume), not its whole frustum: events and relations do not "
          "see through walls; costs ingest throughput where many things move in cameras' "
          "views (docs/events.md)");
ABSL_FLAG(absl::Duration, correction_window, absl::Minutes(2),
          "how far behind the newest samples a correction stays cheap (kept in memory); one "
          "reaching further back replays the history from the store first");
ABSL_FLAG(int64_t, max_shape_points, 1'000'000,
          "the most vertices (points) one shape may have (more is RESOURCE_EXHAUSTED)");
ABSL_FLAG(int64_t, max_shape_triangles, 1'000'000,
          "the most triangles one mesh may have (more is RESOURCE_EXHAUSTED)");
ABSL_FLAG(int, shutdown_grace_ms, 5000,
          "on SIGTERM/SIGINT, how long calls in flight may take to finish");

int main(int argc, char** argv) {
  absl::SetProgramUsageMessage(
      "the qstrr knowledge-base service (docs/api.md).\n"
      "  qstrrd [--listen HOST:PORT] [--db PATH] [--ontology FILE] [--max_map_points N]\n"
      "         [--max_shape_points N] [--max_shape_triangles N] [--shutdown_grace_ms MS]");
  // abseil's --help lists the flags of a file named after the program (qstrrd.cc); ours are in
  // server/main.cc. --helpfull still lists every flag linked in.
  absl::FlagsUsageConfig usage;
  usage.contains_help_flags = [](absl::string_view file) {
    return absl::EndsWith(file, "server/main.cc");
  };
  usage.contains_helpshort_flags = usage.contains_help_flags;
  absl::SetFlagsUsageConfig(usage);
  absl::ParseCommandLine(argc, argv);
  qstrr::server::TuneProcess();

  // Block the stop signals in every thread; one thread waits for them below.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGTERM);
  sigaddset(&stop_signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  qstrr::server::ServerOptions options;
  options.listen = absl::GetFlag(FLAGS_listen);
  options.db_path = absl::GetFlag(FLAGS_db);
  options.ontology_path = absl::GetFlag(FLAGS_ontology);
  options.max_map_points = absl::GetFlag(FLAGS_max_map_points);
  options.checkpoint_every = std::max<int64_t>(1, absl::GetFlag(FLAGS_checkpoint_every));
  options.correction_window = std::max(absl::ZeroDuration(), absl::GetFlag(FLAGS_correction_window));
  options.occlusion = absl::GetFlag(FLAGS_occlusion);
  options.log = [](absl::string_view message) {
    std::fprintf(stderr, "qstrrd: %.*s\n", static_cast<int>(message.size()), message.data());
  };
  options.watchers.window = std::max<int64_t>(1, absl::GetFlag(FLAGS_watch_window));
  options.watchers.backlog = std::max<int64_t>(1, absl::GetFlag(FLAGS_watch_backlog));
  options.watch_threads = std::max(1, absl::GetFlag(FLAGS_watch_threads));
  options.max_readers = absl::GetFlag(FLAGS_max_readers);
  options.call_nice = std::clamp(absl::GetFlag(FLAGS_call_nice), 0, 19);
  options.max_shape_points = absl::GetFlag(FLAGS_max_shape_points);
  options.max_shape_triangles = absl::GetFlag(FLAGS_max_shape_triangles);
  auto server = qstrr::server::Server::Start(options);
  if (!server.ok()) {
    std::fprintf(stderr, "qstrrd: %s\n", std::string(server.status().message()).c_str());
    return 1;
  }
  std::fprintf(stderr, "qstrrd: serving on %s (port %d), database %s, ontology %s version %lld\n",
               options.listen.c_str(), (*server)->port(), options.db_path.c_str(),
               options.ontology_path.empty() ? "built-in" : options.ontology_path.c_str(),
               static_cast<long long>((*server)->ontology_version()));

  std::thread stopper([&] {
    int signal = 0;
    sigwait(&stop_signals, &signal);
    std::fprintf(stderr, "qstrrd: %s received, shutting down\n", strsignal(signal));
    (*server)->Shutdown(absl::Milliseconds(absl::GetFlag(FLAGS_shutdown_grace_ms)));
  });
  (*server)->Wait();
  stopper.join();
  std::fprintf(stderr, "qstrrd: stopped\n");
  return 0;
}
