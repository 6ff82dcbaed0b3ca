// qstrr scenario run FILE: loads a scenario (docs/scenarios.md) into the server, plays its
// motion, and prints the events and the coverage it asks for.
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>

#include "absl/container/flat_hash_set.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "clients/cli/command.h"
#include "clients/cli/atomic_file.h"
#include "clients/cli/coverage_chart.h"
#include "clients/cli/floor_plan.h"
#include "clients/cli/output.h"
#include "clients/cli/scenario.h"
#include "clients/cli/values.h"
#include "qstrr/v1/entity.grpc.pb.h"
#include "qstrr/v1/event.grpc.pb.h"
#include "qstrr/v1/ontology.grpc.pb.h"
#include "qstrr/v1/pose.grpc.pb.h"
#include "qstrr/v1/relation.grpc.pb.h"

namespace qstrr::cli {
namespace {

std::string Json(const google::protobuf::Message& m) {
  std::ostringstream out;
  PrintJson(m, out);
  std::string s = out.str();
  while (!s.empty() && s.back() == '\n') s.pop_back();
  return s;
}

google::protobuf::Timestamp At(absl::Time start, double seconds) {
  return *ToTimestamp(start + absl::Seconds(seconds));
}

// The server's refusal of a statement, naming its FILE:LINE (and what it was about).
grpc::Status AtLine(const grpc::Status& s, absl::string_view where, absl::string_view what) {
  return grpc::Status(s.error_code(), absl::StrCat(where, ": ", what, ": ", s.error_message()));
}

// A refused pose batch names the sample ("samples[17].pose: ..."): the line it came from.
grpc::Status AtSampleLine(const grpc::Status& s, const Scenario& scenario) {
  const std::string& message = s.error_message();
  const std::size_t at = message.find("samples[");
  if (at != std::string::npos) {
    std::size_t i = 0;
    if (absl::SimpleAtoi(message.substr(at + 8, message.find(']', at) - at - 8), &i) &&
        i < scenario.samples.size()) {
      return AtLine(s, scenario.samples[i].where,
                    absl::StrCat("a sample of '", scenario.samples[i].entity_id, "'"));
    }
  }
  return s;
}

// Before anything is written: every concept must be known to the server and every id free, so
// that a scenario the server would refuse for these is refused whole (FILE:LINE), not half
// loaded. Reads only. kExitOk, or the exit code of the error it printed.
int CheckAgainstServer(Context& ctx, const Scenario& scenario,
                       const std::function<std::string(const std::string&)>& id) {
  auto channel = ctx.channel();
  auto entities = qstrr::v1::EntityService::NewStub(channel);
  auto ontology = qstrr::v1::OntologyService::NewStub(channel);
  absl::flat_hash_set<std::string> concepts;
  for (std::size_t i = 0; i < scenario.entities.size(); ++i) {
    const qstrr::v1::Entity& e = scenario.entities[i];
    const std::string& where = scenario.entity_lines[i];
    if (concepts.insert(e.concept_name()).second) {
      qstrr::v1::GetConceptRequest req;
      req.set_name(e.concept_name());
      qstrr::v1::Concept out;
      if (auto s = Call(ctx, *ontology, &qstrr::v1::OntologyService::Stub::GetConcept, req, &out);
          !s.ok()) {
        return ctx.RpcError(AtLine(s, where, absl::StrCat("entity '", e.id(), "'")));
      }
    }
    qstrr::v1::GetEntityRequest get;
    get.set_id(id(e.id()));
    qstrr::v1::Entity existing;
    grpc::Status s =
        Call(ctx, *entities, &qstrr::v1::EntityService::Stub::GetEntity, get, &existing);
    if (s.ok()) {
      return ctx.RpcError(grpc::Status(
          grpc::StatusCode::ALREADY_EXISTS,
          absl::StrCat(where, ": entity '", get.id(),
                       "' exists on the server already (ids are never reused: run the scenario "
                       "under another --prefix)")));
    }
    if (s.error_code() != grpc::StatusCode::NOT_FOUND) {
      return ctx.RpcError(AtLine(s, where, absl::StrCat("entity '", e.id(), "'")));
    }
  }
  return kExitOk;
}

int RunScenario(Context& ctx, const ParsedArgs& args) {
  ArgReader r(&args);
  const std::string path = r.Positional(0);
  const std::string prefix = r.String("--prefix");
  const std::string svg = r.String("--svg");
  const int width = static_cast<int>(r.Int("--width", 10, 1000).value_or(60));
  if (!r.ok()) return ctx.UsageError(r.status());
  std::ifstream file(path);
  if (!file) {
    std::cerr << "qstrr: cannot open " << path << "\n";
    return kExitUsage;
  }
  std::stringstream text;
  text << file.rdbuf();
  auto scenario = ParseScenario(text.str(), path);
  if (!scenario.ok()) {
    std::cerr << "qstrr: " << scenario.status().message() << "\n";
    return kExitRpcError;
  }
  auto id = [&](const std::string& s) { return prefix.empty() ? s : absl::StrCat(prefix, "-", s); };
  auto name = [&](const std::string& s) {
    return prefix.empty() ? s : s.substr(std::min(s.size(), prefix.size() + 1));
  };
  if (int rc = CheckAgainstServer(ctx, *scenario, id); rc != kExitOk) return rc;
  auto channel = ctx.channel();
  auto entities = qstrr::v1::EntityService::NewStub(channel);
  auto ontology = qstrr::v1::OntologyService::NewStub(channel);
  absl::flat_hash_set<std::string> ids;
  std::vector<std::string> range_spaces;
  for (std::size_t i = 0; i < scenario->entities.size(); ++i) {
    const qstrr::v1::Entity& e = scenario->entities[i];
    qstrr::v1::CreateEntityRequest req;
    *req.mutable_entity() = e;
    req.mutable_entity()->set_id(id(e.id()));
    *req.mutable_valid_time() = At(scenario->start, 0);
    qstrr::v1::Entity out;
    if (auto s = Call(ctx, *entities, &qstrr::v1::EntityService::Stub::CreateEntity, req, &out);
        !s.ok()) {
      return ctx.RpcError(
          AtLine(s, scenario->entity_lines[i], absl::StrCat("entity '", e.id(), "'")));
    }
    ids.insert(out.id());
    qstrr::v1::IsARequest is_a;
    is_a.set_concept_name(e.concept_name());
    is_a.set_ancestor("RangeSpace");
    qstrr::v1::IsAResponse answer;
    if (auto s = Call(ctx, *ontology, &qstrr::v1::OntologyService::Stub::IsA, is_a, &answer);
        s.ok() && answer.is_a()) {
      range_spaces.push_back(out.id());
    }
  }
  // Attachments, before any motion: each child keeps where it is at `start` relative to its
  // parent (the inverse of the parent's first pose; the identity for a parent at rest or
  // attached itself, which is at its shape as given then).
  auto relations = qstrr::v1::RelationService::NewStub(channel);
  for (const Scenario::Attachment& a : scenario->attachments) {
    qstrr::v1::AssertRelationRequest req;
    qstrr::v1::RelationAssertion* r = req.mutable_assertion();
    r->set_subject_id(id(a.child));
    r->set_object_id(id(a.parent));
    r->set_relation(a.relation);
    *r->mutable_valid()->mutable_begin() = At(scenario->start, 0);
    r->set_source("qstrr scenario run");
    // offset = inverse(parent at start) * (the pivot): the pivot in the parent's frame.
    qstrr::v1::Pose* offset = r->mutable_attachment()->mutable_offset();
    const Scenario::Sample first =
        FirstSample(*scenario, a.parent).value_or(Scenario::Sample{a.parent, 0, 0, 0, 0, 0, ""});
    const double c = std::cos(first.yaw), s = std::sin(first.yaw);
    const double dx = a.pivot[0] - first.x, dy = a.pivot[1] - first.y;
    offset->mutable_position()->set_x(c * dx + s * dy);
    offset->mutable_position()->set_y(-s * dx + c * dy);
    offset->mutable_position()->set_z(a.pivot[2] - first.z);
    offset->mutable_orientation()->set_w(std::cos(first.yaw / 2));
    offset->mutable_orientation()->set_z(-std::sin(first.yaw / 2));
    if (!a.axis.empty()) {
      auto* axis = r->mutable_attachment()->mutable_axis();
      axis->set_x(a.axis[0]);
      axis->set_y(a.axis[1]);
      axis->set_z(a.axis[2]);
    }
    qstrr::v1::RelationAssertion out;
    if (auto s = Call(ctx, *relations, &qstrr::v1::RelationService::Stub::AssertRelation, req,
                      &out);
        !s.ok()) {
      return ctx.RpcError(AtLine(s, a.where, absl::StrCat("attach '", a.child, "'")));
    }
  }
  // The motion: one batch, each entity's samples in time order.
  qstrr::v1::AppendPosesRequest poses;
  for (const Scenario::Sample& s : scenario->samples) {
    auto* p = poses.add_samples();
    p->set_entity_id(id(s.entity_id));
    *p->mutable_valid_time() = At(scenario->start, s.t);
    p->set_frame_id("map");
    p->mutable_pose()->mutable_position()->set_x(s.x);
    p->mutable_pose()->mutable_position()->set_y(s.y);
    p->mutable_pose()->mutable_position()->set_z(s.z);
    p->mutable_pose()->mutable_orientation()->set_w(std::cos(s.yaw / 2));
    p->mutable_pose()->mutable_orientation()->set_z(std::sin(s.yaw / 2));
  }
  if (poses.samples_size() > 0) {
    auto stub = qstrr::v1::PoseService::NewStub(channel);
    qstrr::v1::AppendPosesResponse ack;
    if (auto s = Call(ctx, *stub, &qstrr::v1::PoseService::Stub::AppendPoses, poses, &ack);
        !s.ok()) {
      return ctx.RpcError(AtSampleLine(s, *scenario));
    }
  }
  if (!scenario->joints.empty()) {
    qstrr::v1::AppendJointValuesRequest joints;
    for (const Scenario::JointSample& j : scenario->joints) {
      auto* v = joints.add_values();
      v->set_entity_id(id(j.entity_id));
      *v->mutable_valid_time() = At(scenario->start, j.t);
      v->set_value(j.value);
    }
    auto stub = qstrr::v1::PoseService::NewStub(channel);
    qstrr::v1::AppendJointValuesResponse ack;
    if (auto s = Call(ctx, *stub, &qstrr::v1::PoseService::Stub::AppendJointValues, joints, &ack);
        !s.ok()) {
      return ctx.RpcError(AtLine(s, scenario->joints.front().where, "the joint values"));
    }
  }
  // The events between the scenario's entities, over its time.
  auto events_stub = qstrr::v1::EventService::NewStub(channel);
  qstrr::v1::ListEventsRequest ereq;
  *ereq.mutable_window()->mutable_begin() = At(scenario->start, 0);
  *ereq.mutable_window()->mutable_end() = At(scenario->start, scenario->end + 1);
  ereq.set_page_size(1000);
  qstrr::v1::ListEventsResponse events;
  while (true) {
    qstrr::v1::ListEventsResponse page;
    if (auto s = Call(ctx, *events_stub, &qstrr::v1::EventService::Stub::ListEvents, ereq, &page);
        !s.ok()) {
      return ctx.RpcError(s);
    }
    for (const auto& e : page.events()) {
      if (ids.contains(e.subject_id()) && ids.contains(e.object_id())) *events.add_events() = e;
    }
    if (page.next_page_token().empty()) break;
    ereq.set_page_token(page.next_page_token());
  }
  std::vector<std::pair<qstrr::v1::GetCoverageRequest, qstrr::v1::GetCoverageResponse>> coverage;
  for (const Scenario::CoverageQuery& q : scenario->coverage) {
    qstrr::v1::GetCoverageRequest creq;
    creq.set_subject_id(id(q.subject));
    if (q.range_spaces.empty()) {
      for (const std::string& rs : range_spaces) creq.add_range_space_ids(rs);
    }
    for (const std::string& rs : q.range_spaces) creq.add_range_space_ids(id(rs));
    if (!q.area.empty()) creq.set_area_id(id(q.area));
    // Checked when parsed; no level asked when empty.
    if (auto level = ParseDoriLevel(q.level); level.ok()) creq.set_level(*level);
    *creq.mutable_window()->mutable_begin() = At(scenario->start, 0);
    *creq.mutable_window()->mutable_end() = At(scenario->start, scenario->end + 1);
    qstrr::v1::GetCoverageResponse cresp;
    if (auto s = Call(ctx, *events_stub, &qstrr::v1::EventService::Stub::GetCoverage, creq, &cresp);
        !s.ok()) {
      return ctx.RpcError(AtLine(s, q.where, absl::StrCat("coverage of '", q.subject, "'")));
    }
    coverage.push_back({creq, cresp});
  }
  // The floors, at the scenario's end (where its motion left the cameras and doors).
  std::vector<std::pair<qstrr::v1::GetFloorCoverageRequest, qstrr::v1::GetFloorCoverageResponse>>
      floors;
  for (const Scenario::FloorQuery& q : scenario->floors) {
    qstrr::v1::GetFloorCoverageRequest freq;
    freq.set_region_id(id(q.area));
    if (q.height) freq.set_height(*q.height);
    for (const std::string& rs : range_spaces) freq.add_range_space_ids(rs);
    // Checked when parsed; no level asked when empty.
    if (auto level = ParseDoriLevel(q.level); level.ok()) freq.set_level(*level);
    *freq.mutable_valid_time() = At(scenario->start, scenario->end);
    qstrr::v1::GetFloorCoverageResponse fresp;
    if (auto s = Call(ctx, *events_stub, &qstrr::v1::EventService::Stub::GetFloorCoverage, freq,
                      &fresp);
        !s.ok()) {
      return ctx.RpcError(AtLine(s, q.where, absl::StrCat("floor coverage of '", q.area, "'")));
    }
    floors.push_back({freq, fresp});
  }
  if (ctx.json()) {
    std::vector<std::string> parts, floor_parts;
    for (const auto& [req, resp] : coverage) {
      parts.push_back(
          absl::StrCat("{\"subject\":\"", req.subject_id(), "\",\"coverage\":", Json(resp), "}"));
    }
    for (const auto& [req, resp] : floors) {
      floor_parts.push_back(absl::StrCat("{\"region\":\"", req.region_id(),
                                         "\",\"floorCoverage\":", Json(resp), "}"));
    }
    std::cout << "{\"events\":" << Json(events) << ",\"coverage\":[" << absl::StrJoin(parts, ",")
              << "],\"floors\":[" << absl::StrJoin(floor_parts, ",") << "]}\n";
    return kExitOk;
  }
  std::cout << absl::StrFormat("%d entities, %d pose samples over %.1f s\n\nevents:\n",
                               scenario->entities.size(), poses.samples_size(), scenario->end);
  Table table({"TIME", "EVENT", "SUBJECT", "OBJECT"});
  const double origin = absl::ToDoubleSeconds(scenario->start - absl::UnixEpoch());
  for (const auto& e : events.events()) {
    const double t = e.valid_time().seconds() + e.valid_time().nanos() * 1e-9 - origin;
    table.Add({absl::StrFormat("%.3f s", t), e.type(), name(e.subject_id()), name(e.object_id())});
  }
  table.Print(std::cout);
  // One chart or plan a file: garage.svg for one statement, garage.1.svg, garage.2.svg ... for
  // more, the coverage charts first.
  const std::size_t files = coverage.size() + floors.size();
  auto file_for = [&](std::size_t i) {
    if (svg.empty() || files == 1) return svg;
    const bool dot_svg = svg.size() > 4 && svg.compare(svg.size() - 4, 4, ".svg") == 0;
    return absl::StrCat(dot_svg ? svg.substr(0, svg.size() - 4) : svg, ".", i + 1, ".svg");
  };
  for (std::size_t i = 0; i < coverage.size(); ++i) {
    std::cout << "\n";
    if (int rc = PrintCoverage(ctx, coverage[i].first, coverage[i].second, file_for(i), width);
        rc != kExitOk) {
      return rc;
    }
  }
  for (std::size_t i = 0; i < floors.size(); ++i) {
    std::cout << "\n";
    PrintFloorCoverage(floors[i].first, floors[i].second, std::cout);
    if (const std::string file = file_for(coverage.size() + i); !file.empty()) {
      auto out = AtomicFile::Create(file);
      absl::Status written = out.ok() ? out->Commit(FloorPlanSvg(floors[i].first, floors[i].second))
                                      : out.status();
      if (!written.ok()) {
        std::cerr << "qstrr: " << written.message() << "\n";
        return kExitRpcError;
      }
    }
  }
  return kExitOk;
}

}  // namespace

std::vector<CommandSpec> ScenarioCommands() {
  // clang-format off
  return {
      {"scenario", "run", "FILE", 1, 1,
       {{"--prefix", "P", "prefix every id with P- (to run a scenario again on one server)"},
        {"--svg", "FILE", "also write the coverage chart as SVG"},
        {"--width", "N", "columns of the coverage charts (default 60)"}},
       "load a scenario (docs/scenarios.md), play its motion, print its events and coverage",
       "Creates the scenario's entities, appends its pose samples (paths become samples at their "
       "speed), then prints the events between its entities and a coverage chart for each "
       "'coverage' statement. Errors in the file name FILE:LINE (exit 1).\n"
       "  qstrr scenario run examples/garage/garage.scenario --prefix run1",
       RunScenario},
  };
  // clang-format on
}

}  // namespace qstrr::cli
