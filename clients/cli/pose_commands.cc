// qstrr pose ...: pose samples over time (PoseService).
#include <condition_variable>
#include <deque>
#include <fstream>
#include <iostream>
#include <mutex>
#include <regex>
#include <thread>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "clients/cli/command.h"
#include "clients/cli/output.h"
#include "clients/cli/pose_csv.h"
#include "clients/cli/shape_flags.h"
#include "clients/cli/values.h"
#include "qstrr/v1/pose.grpc.pb.h"

namespace qstrr::cli {
namespace {

using qstrr::v1::PoseSample;
using qstrr::v1::PoseService;

std::unique_ptr<PoseService::Stub> Stub(Context& ctx) {
  return PoseService::NewStub(ctx.channel());
}

std::vector<std::string> SampleRow(const PoseSample& s) {
  return {TimeOrDash(s.has_valid_time(), s.valid_time()), s.frame_id(),
          FormatVector(s.pose().position()),
          FormatQuaternion(s.pose().has_orientation(), s.pose().orientation()),
          TimeOrDash(s.has_record_time(), s.record_time())};
}

int RunAppend(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  qstrr::v1::AppendPosesRequest req;
  req.set_correction(r.Has("--correction"));
  PoseSample* s = req.add_samples();
  s->set_entity_id(r.Positional(0));
  if (auto t = r.Time("--time")) *s->mutable_valid_time() = *t;
  s->set_frame_id(r.NonEmpty("--frame").value_or(""));
  std::vector<double> p = r.Numbers("--position", 3);
  std::vector<double> q = r.Numbers("--orientation", 4);
  if (!r.ok()) return ctx.UsageError(r.status());
  SetVector(p, 0, s->mutable_pose()->mutable_position());
  if (!q.empty()) SetQuaternion(q, 0, s->mutable_pose()->mutable_orientation());
  qstrr::v1::AppendPosesResponse resp;
  auto stub = Stub(ctx);
  if (auto st = Call(ctx, *stub, &PoseService::Stub::AppendPoses, req, &resp); !st.ok()) {
    return ctx.RpcError(st);
  }
  if (ctx.json()) {
    PrintJson(resp, std::cout);
  } else {
    std::cout << "appended " << resp.accepted() << " sample" << (resp.accepted() == 1 ? "" : "s")
              << " to " << s->entity_id() << " (recorded "
              << TimeOrDash(resp.has_record_time(), resp.record_time()) << ")\n";
  }
  return kExitOk;
}

// The acknowledgements of a pose stream, shared by the writing and the reading thread.
struct StreamState {
  std::mutex mu;
  std::condition_variable acknowledged;  // an ack came, or the stream ended
  // The line numbers of the samples of each batch sent and not yet acknowledged, oldest first.
  std::deque<std::vector<int>> in_flight;
  bool ended = false;  // no more acks come
  int64_t batches = 0;
  int64_t accepted = 0;
};

// The sample a server error names, "samples[K]" or "sample K" (in the oldest batch not
// acknowledged: the one that failed).
const std::regex kSampleItem(R"(samples\[(\d+)\]|\bsample (\d+)\b)");

int RunStream(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  const std::string path = r.Positional(0);
  const std::string name = path == "-" ? "<stdin>" : path;
  int64_t batch_size = r.Int("--batch", 1, 100000).value_or(1000);
  const size_t window = static_cast<size_t>(r.Int("--window", 1, 64).value_or(32));
  bool correction = r.Has("--correction");
  std::ifstream file;
  if (r.ok() && path != "-") {
    file.open(path);
    if (!file) r.Fail(absl::StrCat("cannot open ", path));
  }
  if (!r.ok()) return ctx.UsageError(r.status());
  std::istream& in = path == "-" ? std::cin : file;

  auto stub = Stub(ctx);
  grpc::ClientContext call;
  ctx.SetStreamDeadline(&call);
  // Opened with the first full batch, so that a bad first line contacts no server.
  std::unique_ptr<
      grpc::ClientReaderWriter<qstrr::v1::AppendPosesRequest, qstrr::v1::AppendPosesResponse>>
      stream;
  StreamState state;
  std::thread reader;
  auto open = [&] {
    stream = stub->StreamPoses(&call);
    reader = std::thread([&] {
      qstrr::v1::AppendPosesResponse resp;
      while (stream->Read(&resp)) {
        std::lock_guard<std::mutex> lock(state.mu);
        if (!state.in_flight.empty()) state.in_flight.pop_front();
        ++state.batches;
        state.accepted += resp.accepted();
        if (ctx.json()) PrintJson(resp, std::cout);
        state.acknowledged.notify_all();
      }
      std::lock_guard<std::mutex> lock(state.mu);
      state.ended = true;
      state.acknowledged.notify_all();
    });
  };

  qstrr::v1::AppendPosesRequest batch;
  std::vector<int> lines;
  uint64_t next_batch_id = 1;
  bool broken = false;
  auto send = [&] {
    if (batch.samples().empty() || broken) return;
    if (stream == nullptr) open();
    batch.set_batch_id(next_batch_id++);
    batch.set_correction(correction);
    {
      // At most `window` batches sent and not acknowledged: the next waits for an ack.
      std::unique_lock<std::mutex> lock(state.mu);
      state.acknowledged.wait(lock,
                              [&] { return state.ended || state.in_flight.size() < window; });
      if (state.ended) {
        broken = true;  // the server ended the stream (a rejected batch); Finish() says why
        return;
      }
      state.in_flight.push_back(std::move(lines));
    }
    // false: the server ended the stream (a rejected batch); Finish() says why.
    broken = !stream->Write(batch);
    batch.clear_samples();
    lines.clear();
  };

  absl::Status input_error;
  std::string text;
  const absl::Time now = absl::Now();
  for (int number = 1; !broken && std::getline(in, text); ++number) {
    PoseSample sample;
    absl::StatusOr<bool> parsed = ParsePoseCsvLine(text, now, &sample);
    if (!parsed.ok()) {
      input_error = absl::InvalidArgumentError(
          absl::StrCat(name, ":", number, ": ", parsed.status().message()));
      break;
    }
    if (!*parsed) continue;
    *batch.add_samples() = std::move(sample);
    lines.push_back(number);
    if (batch.samples_size() >= batch_size) send();
  }
  if (input_error.ok() && in.bad()) {
    input_error = absl::InvalidArgumentError(absl::StrCat("cannot read ", name));
  }
  if (input_error.ok()) send();  // the last, partial batch

  grpc::Status status = grpc::Status::OK;
  if (stream != nullptr) {
    stream->WritesDone();
    reader.join();
    status = stream->Finish();
  }
  if (ctx.json()) {
    // The acknowledgements were printed as they came, one JSON document a line.
  } else {
    std::cout << "acknowledged " << state.accepted << " sample" << (state.accepted == 1 ? "" : "s")
              << " in " << state.batches << " batch" << (state.batches == 1 ? "" : "es") << "\n";
  }
  if (!status.ok()) {
    // Only a refusal of the batch's content is about its lines (not UNAVAILABLE, CANCELLED ...).
    using grpc::StatusCode;
    StatusCode code = status.error_code();
    bool about_input = code == StatusCode::INVALID_ARGUMENT || code == StatusCode::NOT_FOUND ||
                       code == StatusCode::FAILED_PRECONDITION ||
                       code == StatusCode::OUT_OF_RANGE || code == StatusCode::ALREADY_EXISTS ||
                       code == StatusCode::RESOURCE_EXHAUSTED;
    std::string where = !about_input || state.in_flight.empty()
                            ? ""
                            : WhereInInput(status.error_message(), kSampleItem, state.in_flight.front(), name);
    return ctx.RpcError(grpc::Status(status.error_code(), status.error_message() + where));
  }
  if (!input_error.ok()) {
    std::cerr << "qstrr: " << input_error.message() << " (this line and the rest not sent)\n";
    return kExitUsage;
  }
  return kExitOk;
}

int RunGet(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  qstrr::v1::GetPoseRequest req;
  req.set_entity_id(r.Positional(0));
  if (auto t = r.Time("--time")) *req.mutable_time() = *t;
  if (auto t = r.Time("--as-of")) *req.mutable_read()->mutable_as_of() = *t;
  if (!r.ok()) return ctx.UsageError(r.status());
  qstrr::v1::GetPoseResponse resp;
  auto stub = Stub(ctx);
  if (auto s = Call(ctx, *stub, &PoseService::Stub::GetPose, req, &resp); !s.ok()) {
    return ctx.RpcError(s);
  }
  if (ctx.json()) {
    PrintJson(resp, std::cout);
    return kExitOk;
  }
  Table table({"TIME", "FRAME", "POSITION", "ORIENTATION", "RECORDED", "INTERPOLATED"});
  std::vector<std::string> row = SampleRow(resp.sample());
  row.push_back(resp.interpolated() ? "yes" : "no");
  table.Add(std::move(row));
  table.Print(std::cout);
  return kExitOk;
}

int RunList(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  qstrr::v1::ListPosesRequest req;
  req.set_entity_id(r.Positional(0));
  if (auto t = r.Time("--from")) *req.mutable_window()->mutable_begin() = *t;
  if (auto t = r.Time("--to")) *req.mutable_window()->mutable_end() = *t;
  if (auto t = r.Time("--as-of")) *req.mutable_read()->mutable_as_of() = *t;
  std::optional<int64_t> limit = r.Int("--limit", 1, INT64_MAX);
  if (!r.ok()) return ctx.UsageError(r.status());
  auto stub = Stub(ctx);
  qstrr::v1::ListPosesResponse all;
  grpc::Status s = FetchAll(
      limit, 100000, r.String("--page-token"),
      [&](int32_t page_size, const std::string& token, qstrr::v1::ListPosesResponse* page) {
        req.set_page_size(page_size);
        req.set_page_token(token);
        return Call(ctx, *stub, &PoseService::Stub::ListPoses, req, page);
      },
      [](qstrr::v1::ListPosesResponse& resp) { return resp.mutable_samples(); }, &all);
  if (!s.ok()) return ctx.RpcError(s);
  if (ctx.json()) {
    PrintJson(all, std::cout);
    return kExitOk;
  }
  Table table({"TIME", "FRAME", "POSITION", "ORIENTATION", "RECORDED"});
  for (const PoseSample& sample : all.samples()) table.Add(SampleRow(sample));
  table.Print(std::cout);
  return kExitOk;
}

}  // namespace

int RunJoint(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  qstrr::v1::AppendJointValuesRequest req;
  qstrr::v1::JointValue* v = req.add_values();
  v->set_entity_id(r.Positional(0));
  if (auto t = r.Time("--time")) *v->mutable_valid_time() = *t;
  if (auto value = r.Double("--value")) v->set_value(*value);
  if (!r.ok()) return ctx.UsageError(r.status());
  qstrr::v1::AppendJointValuesResponse resp;
  auto stub = Stub(ctx);
  if (auto st = Call(ctx, *stub, &PoseService::Stub::AppendJointValues, req, &resp); !st.ok()) {
    return ctx.RpcError(st);
  }
  if (ctx.json()) {
    PrintJson(resp, std::cout);
  } else {
    std::cout << "appended 1 joint value (recorded "
              << TimeOrDash(resp.has_record_time(), resp.record_time()) << ")\n";
  }
  return kExitOk;
}

int RunPath(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  qstrr::v1::AppendPathRequest req;
  req.set_entity_id(r.Positional(0));
  if (auto t = r.Time("--start")) *req.mutable_start() = *t;
  req.set_frame_id(r.NonEmpty("--frame").value_or(""));
  if (auto speed = r.Double("--speed")) req.set_speed(*speed);
  req.set_correction(r.Has("--correction"));
  std::vector<double> w = r.NumberMultiple("--waypoints", 3);
  if (!r.ok()) return ctx.UsageError(r.status());
  for (size_t i = 0; i < w.size(); i += 3) {
    SetVector(w, i, req.add_waypoints()->mutable_position());
  }
  qstrr::v1::AppendPosesResponse resp;
  auto stub = Stub(ctx);
  if (auto st = Call(ctx, *stub, &PoseService::Stub::AppendPath, req, &resp); !st.ok()) {
    return ctx.RpcError(st);
  }
  if (ctx.json()) {
    PrintJson(resp, std::cout);
  } else {
    std::cout << "appended " << resp.accepted() << " samples along the path (recorded "
              << TimeOrDash(resp.has_record_time(), resp.record_time()) << ")\n";
  }
  return kExitOk;
}

std::vector<CommandSpec> PoseCommands() {
  const FlagSpec correction = {"--correction", "",
                               "allow samples older than the entity's newest (they supersede "
                               "or insert into the past; history is kept)"};
  // A table, one command per entry.
  // clang-format off
  return {
      {"pose", "append", "ENTITY", 1, 1,
       {{"--time", "T", "the valid time (the sensor's stamp)", true},
        {"--frame", "FRAME", "the frame the pose is in, e.g. map", true},
        {"--position", "x,y,z", "metres", true},
        {"--orientation", "w,x,y,z", "a unit quaternion (default 1,0,0,0)"},
        correction},
       "append one pose sample", "", RunAppend},
      {"pose", "stream", "FILE|-", 1, 1,
       {{"--batch", "N", "samples per batch (default 1000, at most 100000)"},
        {"--window", "N",
         "batches sent ahead of their acknowledgements (default 32, at most 64; 1 waits for "
         "each)"},
        correction},
       "stream pose samples from a CSV file (- for stdin) and print how many were acknowledged",
       "Each line is  entity,time,frame,x,y,z,qw,qx,qy,qz  (the orientation may be left out: "
       "entity,time,frame,x,y,z); blank lines and lines starting with # are skipped. The "
       "samples go as batches over one StreamPoses stream, up to --window of them sent before "
       "their acknowledgements; each batch is applied atomically and acknowledged once "
       "durable. A bad line stops the reading: the batches before it are sent and "
       "acknowledged, the rest is not (exit 2). A batch the server rejects ends the stream "
       "(exit 1): the batches before it stay, none after it is applied; the error names the "
       "input line.\n"
       "With --json, prints each qstrr.v1.AppendPosesResponse as it arrives, one a line.",
       RunStream},
      {"pose", "path", "ENTITY", 1, 1,
       {{"--start", "T", "when the entity is at the first waypoint", true},
        {"--speed", "M/S", "metres per second along the path", true},
        {"--waypoints", "x,y,z,...", "the positions it passes through, three numbers each", true},
        {"--frame", "FRAME", "the frame the positions are in, e.g. map", true},
        correction},
       "drive an entity through waypoints at a constant speed (one sample per waypoint)",
       "Each waypoint becomes a pose sample at the time the distance along the path so far "
       "takes at --speed; the orientation is the identity. All go as one batch.", RunPath},
      {"pose", "joint", "ENTITY", 1, 1,
       {{"--time", "T", "the valid time", true},
        {"--value", "V", "the hinge's angle (radians) or the slider's distance (metres)", true}},
       "append a joint value of an entity attached by a hinge or a slider",
       "See qstrr relation attach.", RunJoint},
      {"pose", "get", "ENTITY", 1, 1,
       {{"--time", "T", "the valid time: interpolated between samples, held after the newest",
         true},
        AsOfFlag()},
       "print the pose of an entity at a time", "", RunGet},
      {"pose", "list", "ENTITY", 1, 1,
       {{"--from", "T", "samples at or after T"},
        {"--to", "T", "samples before T"},
        AsOfFlag(),
        LimitFlag(),
        PageTokenFlag()},
       "list the pose samples of an entity, one a line",
       "With --json, prints one qstrr.v1.ListPosesResponse holding the samples of all the pages "
       "read.",
       RunList},
  };
  // clang-format on
}

}  // namespace qstrr::cli
