#include "server/server.h"

#include <malloc.h>

#include <filesystem>
#include <system_error>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/time/clock.h"
#include "absl/synchronization/mutex.h"
#include "grpcpp/ext/proto_server_reflection_plugin.h"
#include "grpcpp/grpcpp.h"
#include "grpcpp/health_check_service_interface.h"
#include "ontology/ontology_format.h"
#include "reasoner/knowledge_base.h"
#include "reasoner/spatial_reasoner.h"
#include "server/call_priority.h"
#include "server/entity_service.h"
#include "server/event_service.h"
#include "server/ingest_service.h"
#include "server/ontology_service.h"
#include "server/pose_service.h"
#include "server/reasoning_service.h"
#include "server/relation_service.h"
#include "server/status.h"
#include "storage/sqlite_store.h"

namespace qstrr::server {

void TuneProcess() {
  // Debian's abseil checks every Mutex acquisition for lock-order cycles, through one
  // process-wide graph under a global lock: with hundreds of watcher threads that serializes
  // them all. The lock order is stated in the code (ABSL_ACQUIRED_BEFORE) and the tests run with
  // the check on.
  absl::SetMutexDeadlockDetectionMode(absl::OnDeadlockCycle::kIgnore);
  // Blocks up to 256 MiB come from the heap and stay there for the next chunk.
  ::mallopt(M_MMAP_THRESHOLD, 256 << 20);
  ::mallopt(M_TRIM_THRESHOLD, 512 << 20);
}

// Destroyed in reverse order: the gRPC server first, the store last.
struct Server::State {
  std::unique_ptr<storage::SqliteStore> store;
  std::unique_ptr<reasoner::KnowledgeBase> kb;
  std::unique_ptr<PageTokens> page_tokens;
  std::unique_ptr<OntologyService> ontology_service;
  std::unique_ptr<EntityService> entity_service;
  std::unique_ptr<PoseService> pose_service;
  std::unique_ptr<RelationService> relation_service;
  std::unique_ptr<reasoner::SpatialReasoner> reasoner;
  std::unique_ptr<ReasoningService> reasoning_service;
  // The WatchEvents streams' steps: drained after the gRPC server, before the knowledge base.
  std::unique_ptr<WorkQueue> watch_work;
  std::unique_ptr<EventService> event_service;
  std::unique_ptr<ingest::MapIngest> map_ingest;
  std::unique_ptr<IngestService> ingest_service;
  std::unique_ptr<grpc::Server> grpc_server;
  int port = 0;
};

absl::StatusOr<std::unique_ptr<Server>> Server::Start(const ServerOptions& options) {
  absl::StatusOr<ontology::Definitions> definitions =
      options.ontology_path.empty()
          ? ontology::ParseOntologyText(kDefaultOntologyText, "built-in default ontology")
          : ontology::ReadOntologyFile(options.ontology_path);
  if (!definitions.ok()) return definitions.status();

  std::filesystem::path db(options.db_path);
  if (db.has_parent_path()) {
    std::error_code error;
    std::filesystem::create_directories(db.parent_path(), error);
    if (error) {
      return absl::FailedPreconditionError(absl::StrCat("cannot create the folder of --db '",
                                                        options.db_path, "': ", error.message()));
    }
  }
  auto state = std::make_unique<State>();
  const absl::Time opening = absl::Now();
  auto store = storage::SqliteStore::Open(options.db_path, {.max_readers = options.max_readers});
  if (!store.ok()) return store.status();
  state->store = *std::move(store);
  if (options.log) {
    options.log(absl::StrFormat("store %s opened in %.3f s", options.db_path,
                                absl::ToDoubleSeconds(absl::Now() - opening)));
  }
  auto kb = reasoner::KnowledgeBase::Open(*std::move(definitions), state->store.get(),
                                          {.monitor = options.monitor,
                                           .watchers = options.watchers,
                                           .checkpoint_every = options.checkpoint_every,
                                           .correction_window = options.correction_window,
                                           .occlusion = options.occlusion,
                                           .log = options.log});
  if (!kb.ok()) return kb.status();
  state->kb = *std::move(kb);
  if (options.log) {
    options.log(absl::StrFormat("knowledge base ready %.3f s after opening the store",
                                absl::ToDoubleSeconds(absl::Now() - opening)));
  }

  state->ontology_service = std::make_unique<OntologyService>(state->kb.get());
  auto page_token_key = state->store->PageTokenKey();
  if (!page_token_key.ok()) return page_token_key.status();
  state->page_tokens = std::make_unique<PageTokens>(*std::move(page_token_key));
  const PageTokens* tokens = state->page_tokens.get();
  const ShapeLimits shape_limits{options.max_shape_points, options.max_shape_triangles};
  state->entity_service = std::make_unique<EntityService>(state->kb.get(), tokens, shape_limits);
  state->pose_service = std::make_unique<PoseService>(state->kb.get(), tokens);
  state->relation_service = std::make_unique<RelationService>(state->kb.get(), tokens);
  state->reasoner = std::make_unique<reasoner::SpatialReasoner>(state->kb.get());
  state->reasoning_service = std::make_unique<ReasoningService>(state->reasoner.get());
  state->watch_work = std::make_unique<WorkQueue>(options.watch_threads);
  state->event_service = std::make_unique<EventService>(state->kb.get(), state->reasoner.get(),
                                                        tokens, state->watch_work.get());
  state->map_ingest = std::make_unique<ingest::MapIngest>(
      state->store.get(), state->kb.get(), ingest::MapIngestOptions{options.max_map_points});
  state->ingest_service = std::make_unique<IngestService>(state->map_ingest.get(),
                                                          state->store.get(), tokens, shape_limits);

  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  // gRPC sets SO_REUSEPORT by default, which would let a second qstrrd share the port.
  builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
  builder.AddListeningPort(options.listen, grpc::InsecureServerCredentials(), &state->port);
  // Meshes and batches can be large; past this gRPC answers RESOURCE_EXHAUSTED.
  builder.SetMaxReceiveMessageSize(64 << 20);
  builder.RegisterService(state->ontology_service.get());
  builder.RegisterService(state->entity_service.get());
  builder.RegisterService(state->pose_service.get());
  builder.RegisterService(state->relation_service.get());
  builder.RegisterService(state->reasoning_service.get());
  builder.RegisterService(state->event_service.get());
  builder.RegisterService(state->ingest_service.get());
  if (options.call_nice > 0) {
    std::vector<std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface>> creators;
    creators.push_back(NewCallPriorityFactory(
        options.call_nice,
        {absl::StrCat("/", v1::PoseService::service_full_name(), "/StreamPoses"),
         absl::StrCat("/", v1::EventService::service_full_name(), "/WatchEvents")}));
    builder.experimental().SetInterceptorCreators(std::move(creators));
  }
  state->grpc_server = builder.BuildAndStart();
  if (state->grpc_server == nullptr || state->port == 0) {
    return absl::UnavailableError(
        absl::StrCat("cannot listen on '", options.listen, "' (in use, or not HOST:PORT)"));
  }
  // The whole server ("") and each of its services by full name, so that a client may ask
  // for one (grpc.health.v1: an unknown name is NOT_FOUND).
  grpc::HealthCheckServiceInterface* health = state->grpc_server->GetHealthCheckService();
  health->SetServingStatus(true);
  for (const char* service :
       {v1::OntologyService::service_full_name(), v1::EntityService::service_full_name(),
        v1::PoseService::service_full_name(), v1::RelationService::service_full_name(),
        v1::ReasoningService::service_full_name(), v1::EventService::service_full_name(),
        v1::IngestService::service_full_name()}) {
    health->SetServingStatus(service, true);
  }
  if (options.log) {
    options.log(absl::StrFormat("serving %.3f s after opening the store",
                                absl::ToDoubleSeconds(absl::Now() - opening)));
  }
  return std::unique_ptr<Server>(new Server(std::move(state)));
}

Server::Server(std::unique_ptr<State> state) : state_(std::move(state)) {}

Server::~Server() = default;

int Server::port() const { return state_->port; }

int64_t Server::ontology_version() const {
  auto o = state_->kb->GetOntology({});
  return o.ok() ? o->version() : 0;
}

void Server::Shutdown(absl::Duration grace) {
  state_->grpc_server->GetHealthCheckService()->SetServingStatus(false);
  state_->grpc_server->Shutdown(std::chrono::system_clock::now() +
                                absl::ToChronoMilliseconds(grace));
}

void Server::Wait() {
  state_->grpc_server->Wait();
  // Every call has returned: close the store (finishing its queued writes).
  state_->grpc_server.reset();
  state_->watch_work.reset();
  state_->kb.reset();
  state_->store.reset();
}

}  // namespace qstrr::server
