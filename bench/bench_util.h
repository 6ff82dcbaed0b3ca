// What the benchmarks share: fresh folders and qstrrd running in process on a loopback port.
#ifndef QSTRR_BENCH_BENCH_UTIL_H_
#define QSTRR_BENCH_BENCH_UTIL_H_

#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"
#include "grpcpp/grpcpp.h"
#include "qstrr/v1/entity.grpc.pb.h"
#include "qstrr/v1/event.grpc.pb.h"
#include "qstrr/v1/pose.grpc.pb.h"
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

// `watch_window`: the server's --watch_window (0: its default).
inline absl::StatusOr<InProcess> StartServer(const std::filesystem::path& dir,
                                             bool monitor = true, int64_t watch_window = 0) {
  server::TuneProcess();  // as qstrrd does
  server::ServerOptions options;
  options.listen = "127.0.0.1:0";
  options.db_path = (dir / "kb.db").string();
  options.monitor = monitor;
  if (watch_window > 0) options.watchers.window = watch_window;
  if (std::getenv("QSTRR_BENCH_LOG") != nullptr) {
    options.log = [](absl::string_view m) {
      std::fprintf(stderr, "qstrrd: %.*s\n", static_cast<int>(m.size()), m.data());
    };
  }
  auto started = server::Server::Start(options);
  if (!started.ok()) return started.status();
  grpc::ChannelArguments args;
  args.SetMaxSendMessageSize(64 << 20);
  args.SetMaxReceiveMessageSize(64 << 20);
  auto channel = grpc::CreateCustomChannel("127.0.0.1:" + std::to_string((*started)->port()),
                                           grpc::InsecureChannelCredentials(), args);
  return InProcess{*std::move(started), std::move(channel)};
}

// A valid time in ns since the epoch as a Timestamp.
inline void SetTime(int64_t t, google::protobuf::Timestamp* out) {
  out->set_seconds(t / 1'000'000'000);
  out->set_nanos(static_cast<int32_t>(t % 1'000'000'000));
}

// Adds an entity with the box [min, max] to a CreateEntities request.
inline void AddBox(qstrr::v1::CreateEntitiesRequest* req, const std::string& id,
                   const char* concept_name, const std::array<double, 3>& min,
                   const std::array<double, 3>& max) {
  qstrr::v1::Entity* e = req->add_entities();
  e->set_id(id);
  e->set_concept_name(concept_name);
  auto* b = e->mutable_shape()->mutable_box();
  b->mutable_min()->set_x(min[0]);
  b->mutable_min()->set_y(min[1]);
  b->mutable_min()->set_z(min[2]);
  b->mutable_max()->set_x(max[0]);
  b->mutable_max()->set_y(max[1]);
  b->mutable_max()->set_z(max[2]);
}

// The lane building of the restart and watcher benchmarks: 2,000 rooms (10 m boxes on a
// 50 x 40 grid), 100 robots driving lanes through them at 1 m/s sampled at 10 Hz. Robot m
// drives along y = 10 (m % 40) + 5 (through the rooms' middles), to and fro between x = 0 and
// x = 500, starting at x = 5 (m / 40); it enters and leaves a room every 10 s.
struct LaneBuilding {
  static constexpr int kRoomsX = 50, kRoomsY = 40, kRobots = 100, kHz = 10;
  static constexpr int64_t kStart = 1'700'000'000'000'000'000;  // ns

  static void SetTime(int64_t t, google::protobuf::Timestamp* out) { bench::SetTime(t, out); }

  // The rooms and robots, existing from an hour before the first sample; with `cabinets`, that
  // many 0.5 m boxes too (in the rooms' corners, off the lanes), for a bigger building.
  static absl::Status Create(grpc::Channel& channel, int cabinets = 0) {
    auto stub = qstrr::v1::EntityService::NewStub(
        std::shared_ptr<grpc::Channel>(&channel, [](grpc::Channel*) {}));
    qstrr::v1::CreateEntitiesRequest req;
    SetTime(kStart - 3'600'000'000'000, req.mutable_valid_time());
    auto box = [&](const std::string& id, const char* concept_name, double x0, double y0,
                   double x1, double y1, double z1) {
      AddBox(&req, id, concept_name, {x0, y0, 0}, {x1, y1, z1});
    };
    for (int i = 0; i < kRoomsX * kRoomsY; ++i) {
      const double x = (i % kRoomsX) * 10.0, y = (i / kRoomsX) * 10.0;
      box("room-" + std::to_string(i), "Room", x, y, x + 10, y + 10, 3);
    }
    for (int m = 0; m < kRobots; ++m) {
      box("robot-" + std::to_string(m), "Robot", -0.3, -0.3, 0.3, 0.3, 0.6);
    }
    for (int c = 0; c < cabinets; ++c) {
      const int room = c % (kRoomsX * kRoomsY), corner = c / (kRoomsX * kRoomsY) % 4;
      const double x = (room % kRoomsX) * 10.0 + (corner % 2 ? 8.5 : 1) + 0.1 * (c / 8000);
      const double y = (room / kRoomsX) * 10.0 + (corner / 2 ? 8.5 : 1);
      box("cabinet-" + std::to_string(c), "Cabinet", x, y, x + 0.5, y + 0.5, 1);
    }
    // In batches within CreateEntities' limit.
    for (int begin = 0; begin < req.entities_size(); begin += 10'000) {
      qstrr::v1::CreateEntitiesRequest part;
      *part.mutable_valid_time() = req.valid_time();
      for (int i = begin; i < std::min(req.entities_size(), begin + 10'000); ++i) {
        *part.add_entities() = req.entities(i);
      }
      grpc::ClientContext ctx;
      qstrr::v1::CreateEntitiesResponse out;
      grpc::Status st = stub->CreateEntities(&ctx, part, &out);
      if (!st.ok()) return absl::InternalError("CreateEntities: " + st.error_message());
    }
    return absl::OkStatus();
  }

  static double X(int m, int64_t step) {
    const double d = std::fmod(5.0 * (m / kRoomsY) + step * 0.1, 1000.0);
    return d < 500 ? d : 1000 - d;
  }

  // Second `sec` of every robot: one batch of 1,000 samples.
  static qstrr::v1::AppendPosesRequest Batch(int64_t sec) {
    qstrr::v1::AppendPosesRequest req;
    req.set_batch_id(sec);
    for (int m = 0; m < kRobots; ++m) {
      for (int k = 0; k < kHz; ++k) {
        const int64_t step = sec * kHz + k;
        auto* sample = req.add_samples();
        sample->set_entity_id("robot-" + std::to_string(m));
        SetTime(kStart + step * 100'000'000, sample->mutable_valid_time());
        sample->set_frame_id("map");
        sample->mutable_pose()->mutable_position()->set_x(X(m, step));
        sample->mutable_pose()->mutable_position()->set_y(10.0 * (m % kRoomsY) + 5);
        sample->mutable_pose()->mutable_orientation()->set_w(1);
      }
    }
    return req;
  }
};

// Streams `batches` through one StreamPoses stream, each acknowledged before the next is sent;
// returns the samples acknowledged (an error on stderr).
template <typename Batches>
int64_t StreamAcknowledged(grpc::Channel& channel, const Batches& batches) {
  auto poses = qstrr::v1::PoseService::NewStub(
      std::shared_ptr<grpc::Channel>(&channel, [](grpc::Channel*) {}));
  grpc::ClientContext ctx;
  auto stream = poses->StreamPoses(&ctx);
  qstrr::v1::AppendPosesResponse ack;
  int64_t acknowledged = 0;
  for (const auto& req : batches) {
    if (!stream->Write(req) || !stream->Read(&ack)) break;
    acknowledged += ack.accepted();
  }
  stream->WritesDone();
  if (grpc::Status st = stream->Finish(); !st.ok()) {
    std::fprintf(stderr, "stream: %s\n", st.error_message().c_str());
  }
  return acknowledged;
}

// What a reader of the benchmarks does once, the i-th time: a page of entities, a robot's pose,
// a page of events.
inline void ReadOnce(grpc::Channel& channel, int i) {
  std::shared_ptr<grpc::Channel> shared(&channel, [](grpc::Channel*) {});
  grpc::ClientContext c1, c2, c3;
  qstrr::v1::ListEntitiesRequest list;
  list.set_page_size(100);
  qstrr::v1::ListEntitiesResponse listed;
  qstrr::v1::EntityService::NewStub(shared)->ListEntities(&c1, list, &listed);
  qstrr::v1::GetPoseRequest pose;
  pose.set_entity_id("robot-" + std::to_string(i % LaneBuilding::kRobots));
  LaneBuilding::SetTime(LaneBuilding::kStart + int64_t{i} * 10'000'000, pose.mutable_time());
  qstrr::v1::GetPoseResponse got;
  qstrr::v1::PoseService::NewStub(shared)->GetPose(&c2, pose, &got);
  qstrr::v1::ListEventsRequest ev;
  ev.set_page_size(100);
  qstrr::v1::ListEventsResponse evs;
  qstrr::v1::EventService::NewStub(shared)->ListEvents(&c3, ev, &evs);
}

// Watches robot `robot`'s events until `ctx` is cancelled: `on_event(seq)` for each; `ready`
// counts up once the first message (the end of the catch-up) came. A thread per watcher (the
// sync API); RobotWatchers is the same without.
template <typename OnEvent>
void WatchRobot(grpc::Channel& channel, grpc::ClientContext* ctx, int robot,
                std::atomic<int>* ready, OnEvent on_event) {
  auto stub = qstrr::v1::EventService::NewStub(
      std::shared_ptr<grpc::Channel>(&channel, [](grpc::Channel*) {}));
  qstrr::v1::WatchEventsRequest req;
  req.set_entity_id("robot-" + std::to_string(robot));
  auto reader = stub->WatchEvents(ctx, req);
  qstrr::v1::WatchEventsResponse out;
  bool first = true;
  while (reader->Read(&out)) {
    if (first) ++*ready;
    first = false;
    for (const auto& e : out.events()) on_event(e.seq());
  }
  reader->Finish();
}

// `count` watchers on `channel`, watcher w following robot w % kRobots, as callback streams:
// no thread per watcher (how a control room following a thousand things would write it). Each
// records the seqs it received, in the order received.
class RobotWatchers {
 public:
  RobotWatchers(grpc::Channel& channel, int count)
      : stub_(qstrr::v1::EventService::NewStub(
            std::shared_ptr<grpc::Channel>(&channel, [](grpc::Channel*) {}))) {
    for (int w = 0; w < count; ++w) {
      watchers_.push_back(std::make_unique<Watcher>(this));
      watchers_.back()->Start(*stub_, w % LaneBuilding::kRobots);
    }
  }
  ~RobotWatchers() { Stop(); }

  // Until every watcher had its first message (the end of its catch-up).
  void WaitReady() {
    absl::MutexLock lock(&mu_);
    mu_.Await(absl::Condition(
        +[](RobotWatchers* r) { return r->ready_ == static_cast<int>(r->watchers_.size()); },
        this));
  }
  // How many events watcher w has received so far.
  std::size_t Received(int w) {
    absl::MutexLock lock(&watchers_[w]->mu);
    return watchers_[w]->seqs.size();
  }
  // Cancels every stream and waits until each is done.
  void Stop() {
    for (auto& w : watchers_) w->ctx.TryCancel();
    absl::MutexLock lock(&mu_);
    mu_.Await(absl::Condition(
        +[](RobotWatchers* r) { return r->done_ == static_cast<int>(r->watchers_.size()); },
        this));
  }
  // After Stop: what watcher w received.
  const std::vector<int64_t>& Seqs(int w) const { return watchers_[w]->seqs; }
  int size() const { return static_cast<int>(watchers_.size()); }

 private:
  struct Watcher final : grpc::ClientReadReactor<qstrr::v1::WatchEventsResponse> {
    explicit Watcher(RobotWatchers* owner) : owner(owner) {}
    void Start(qstrr::v1::EventService::Stub& stub, int robot) {
      request.set_entity_id("robot-" + std::to_string(robot));
      stub.async()->WatchEvents(&ctx, &request, this);
      StartRead(&response);
      StartCall();
    }
    void OnReadDone(bool ok) override {
      if (!ok) return;  // OnDone follows
      {
        absl::MutexLock lock(&mu);
        for (const auto& e : response.events()) seqs.push_back(e.seq());
      }
      if (first) {
        first = false;
        absl::MutexLock lock(&owner->mu_);
        ++owner->ready_;
      }
      StartRead(&response);
    }
    void OnDone(const grpc::Status&) override {
      absl::MutexLock lock(&owner->mu_);
      if (first) ++owner->ready_;  // ended before its first message: do not wait for it
      first = false;
      ++owner->done_;
    }
    RobotWatchers* const owner;
    grpc::ClientContext ctx;
    qstrr::v1::WatchEventsRequest request;
    qstrr::v1::WatchEventsResponse response;
    bool first = true;
    absl::Mutex mu;
    std::vector<int64_t> seqs;
  };

  std::unique_ptr<qstrr::v1::EventService::Stub> stub_;
  std::vector<std::unique_ptr<Watcher>> watchers_;
  absl::Mutex mu_;
  int ready_ = 0;
  int done_ = 0;
};

// qstrrd in process on a fresh store holding the lane building (and `cabinets`).
inline absl::StatusOr<InProcess> StartWithLaneBuilding(const std::filesystem::path& dir,
                                                       int cabinets = 0,
                                                       int64_t watch_window = 0) {
  auto server = StartServer(dir, /*monitor=*/true, watch_window);
  if (!server.ok()) return server.status();
  if (auto s = LaneBuilding::Create(*server->channel, cabinets); !s.ok()) return s;
  return server;
}

}  // namespace qstrr::bench

#endif  // QSTRR_BENCH_BENCH_UTIL_H_
