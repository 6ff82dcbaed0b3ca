// qstrr export gltf|obj: a building's entities at a valid time, with their shapes as triangle
// meshes, in a file for other tools and for the browser viewer (docs/bim.md, Export). The
// shapes are read from the server (ListEntities) and triangulated here, with the reasoner's
// ToSolid, so that every shape kind comes out as the closed surface the RCC-8 relations are
// computed on.
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "clients/cli/atomic_file.h"
#include "clients/cli/command.h"
#include "clients/cli/export_scene.h"
#include "clients/cli/gltf_writer.h"
#include "clients/cli/json_object.h"
#include "clients/cli/obj_writer.h"
#include "clients/cli/values.h"
#include "qstrr/v1/entity.grpc.pb.h"
#include "qstrr/v1/ontology.grpc.pb.h"
#include "qstrr/v1/pose.grpc.pb.h"
#include "reasoner/shape_solid.h"
#include "server/convert.h"

namespace qstrr::cli {
namespace {

enum class Format { kGltf, kObj };

// Prints "qstrr: MESSAGE" for a failure after the server was asked (exit 1: not a usage error).
int Failure(absl::string_view message) {
  std::cerr << "qstrr: " << message << "\n";
  return kExitRpcError;
}

// " at 2026-07-01T08:00:00Z", or "" for the latest versions.
std::string When(const std::optional<google::protobuf::Timestamp>& at) {
  return at ? absl::StrCat(" at ", FormatTimestamp(*at)) : "";
}

// Checks that `building` names a Building (or a subconcept) at `at`. NOT_FOUND and the like
// come from the server; *message is set for an entity that is no building.
grpc::Status CheckBuilding(Context& ctx, const std::string& building,
                           const std::optional<google::protobuf::Timestamp>& at,
                           std::string* message, std::optional<geometry::Pose>* placement) {
  auto entities = v1::EntityService::NewStub(ctx.channel());
  v1::GetEntityRequest get;
  get.set_id(building);
  if (at) *get.mutable_valid_time() = *at;
  v1::Entity found;
  if (auto s = Call(ctx, *entities, &v1::EntityService::Stub::GetEntity, get, &found); !s.ok()) {
    return s;
  }
  if (found.has_placement()) {
    *placement = reasoner::ToGeometryPose(server::FromProto(found.placement()));
  }
  if (found.concept_name() == ontology::kBuildingConcept) return grpc::Status::OK;
  auto ontology = v1::OntologyService::NewStub(ctx.channel());
  v1::IsARequest is_a;
  is_a.set_concept_name(found.concept_name());
  is_a.set_ancestor(ontology::kBuildingConcept);
  v1::IsAResponse answer;
  if (auto s = Call(ctx, *ontology, &v1::OntologyService::Stub::IsA, is_a, &answer); !s.ok()) {
    return s;
  }
  if (!answer.is_a()) {
    *message = absl::StrCat("--building: '", building, "' is a ", found.concept_name(),
                            ", not a Building");
  }
  return grpc::Status::OK;
}

// The listed entities with their meshes; *without_shape counts those left out.
// Errors: a stored shape that does not make a solid, named by its entity.
absl::StatusOr<ExportScene> ToScene(const std::string& building,
                                    const v1::ListEntitiesResponse& listed,
                                    int64_t* without_shape) {
  ExportScene scene;
  scene.building_id = building;
  for (const v1::Entity& proto : listed.entities()) {
    auto entity = server::FromProto(proto);
    if (!entity.ok()) {
      return absl::InvalidArgumentError(
          absl::StrCat("entity ", proto.id(), ": ", entity.status().message()));
    }
    auto solid = reasoner::ToSolid(entity->shape);
    if (!solid.ok()) {
      return absl::InvalidArgumentError(
          absl::StrCat("entity ", proto.id(), ": ", solid.status().message()));
    }
    if (!solid->has_value()) {
      ++*without_shape;
      continue;
    }
    ExportedEntity e;
    e.id = entity->id;
    e.concept_name = entity->concept_name;
    e.label = entity->label;
    e.space = proto.qualitative_type() != v1::REAL_PHYSICAL_OBJECT;
    e.mesh = (*solid)->mesh();
    scene.entities.push_back(std::move(e));
  }
  return scene;
}

// Sets the pose at `at` of each entity that moves (PoseService.GetPose: its samples, or its
// parent's and its joint's for an attached one) as its ExportedEntity::pose, whatever the
// pose's frame: an entity without samples keeps its shape where it is given, in building
// coordinates. An entity that has samples but no pose at `at` (its first sample is later, or
// the samples around `at` are in two frames) is left out and counted in *without_pose.
grpc::Status PlaceEntities(Context& ctx, const google::protobuf::Timestamp& at, ExportScene* scene,
                           int64_t* without_pose) {
  auto stub = v1::PoseService::NewStub(ctx.channel());
  std::vector<ExportedEntity> placed;
  for (ExportedEntity& e : scene->entities) {
    v1::GetPoseRequest get;
    get.set_entity_id(e.id);
    *get.mutable_time() = at;
    v1::GetPoseResponse pose;
    grpc::Status s = Call(ctx, *stub, &v1::PoseService::Stub::GetPose, get, &pose);
    bool keep = s.ok();
    if (s.ok()) {
      e.pose = reasoner::ToGeometryPose(server::FromProto(pose.sample().pose()));
    } else if (s.error_code() == grpc::StatusCode::OUT_OF_RANGE) {
      // No sample at or before `at`: static when it has none at all.
      v1::ListPosesRequest list;
      list.set_entity_id(e.id);
      list.set_page_size(1);
      v1::ListPosesResponse samples;
      if (auto l = Call(ctx, *stub, &v1::PoseService::Stub::ListPoses, list, &samples); !l.ok()) {
        return l;
      }
      keep = samples.samples().empty();
    } else if (s.error_code() != grpc::StatusCode::FAILED_PRECONDITION) {
      return s;
    }
    if (keep) {
      placed.push_back(std::move(e));
    } else {
      ++*without_pose;
    }
  }
  scene->entities = std::move(placed);
  return grpc::Status::OK;
}

// The MTL file beside an OBJ file: its name with the extension .mtl.
std::string MtlPath(const std::string& obj_path) {
  return std::filesystem::path(obj_path).replace_extension(".mtl").string();
}

int RunExport(Context& ctx, const ParsedArgs& args, Format format) {
  ArgReader r(&args);
  const std::string building = r.NonEmpty("--building").value_or("");
  const std::optional<google::protobuf::Timestamp> at = r.Time("--at");
  const std::string out = r.NonEmpty("--out").value_or("");
  const std::string mtl = format == Format::kObj ? MtlPath(out) : "";
  if (r.ok() && format == Format::kObj && mtl == out) {
    r.Fail(absl::StrCat("--out: ", out, " is the name of the MTL file beside it; give FILE.obj"));
  }
  if (!r.ok()) return ctx.UsageError(r.status());
  // The files are made first, so that an unwritable path is a usage error before any call.
  std::vector<AtomicFile> files;
  for (const std::string& path : {out, mtl}) {
    if (path.empty()) continue;
    auto file = AtomicFile::Create(path);
    if (!file.ok()) {
      return ctx.UsageError(
          absl::InvalidArgumentError(absl::StrCat("--out: ", file.status().message())));
    }
    files.push_back(*std::move(file));
  }

  const bool on_site = r.Has("--site");
  std::string not_a_building;
  std::optional<geometry::Pose> placement;
  if (grpc::Status s = CheckBuilding(ctx, building, at, &not_a_building, &placement); !s.ok()) {
    return ctx.RpcError(s);
  }
  if (!not_a_building.empty()) return Failure(not_a_building);
  auto stub = v1::EntityService::NewStub(ctx.channel());
  v1::ListEntitiesRequest req;
  req.set_building_id(building);
  if (at) *req.mutable_valid_time() = *at;
  v1::ListEntitiesResponse listed;
  grpc::Status s = FetchAll(
      std::nullopt, 1000, "",
      [&](int32_t, const std::string& token, v1::ListEntitiesResponse* page) {
        req.set_page_size(1000);
        req.set_page_token(token);
        return Call(ctx, *stub, &v1::EntityService::Stub::ListEntities, req, page);
      },
      [](v1::ListEntitiesResponse& resp) { return resp.mutable_entities(); }, &listed);
  if (!s.ok()) return ctx.RpcError(s);

  int64_t without_shape = 0;
  auto scene = ToScene(building, listed, &without_shape);
  if (!scene.ok()) return Failure(scene.status().message());
  // The latest versions are placed where they are now.
  auto pose_time = at ? absl::StatusOr<google::protobuf::Timestamp>(*at) : ToTimestamp(absl::Now());
  if (!pose_time.ok()) return Failure(pose_time.status().message());
  int64_t without_pose = 0;
  if (grpc::Status st = PlaceEntities(ctx, *pose_time, &*scene, &without_pose); !st.ok()) {
    return ctx.RpcError(st);
  }
  if (on_site && placement) {
    // In the site's frame: each entity's pose in the building, after the building's on the site.
    for (ExportedEntity& e : scene->entities) {
      e.pose = geometry::Compose(*placement, e.pose.value_or(geometry::Pose::Identity()));
    }
  }
  if (scene->entities.empty()) {
    return Failure(
        absl::StrCat("building ", building, " has no entities with shapes", When(at), " (",
                     without_shape, " without a shape",
                     without_pose > 0 ? absl::StrCat(", ", without_pose, " without a pose") : "",
                     "): nothing to export; ", out, " not written"));
  }
  if (format == Format::kGltf) {
    const GltfDocument doc = BuildGltf(*scene);
    auto glb = PackGlb(doc.json, doc.bin);
    if (!glb.ok()) return Failure(absl::StrCat(out, ": ", glb.status().message()));
    if (auto st = files[0].Commit(*glb); !st.ok()) return Failure(st.message());
  } else {
    const ObjFiles obj = BuildObj(*scene, std::filesystem::path(mtl).filename().string());
    // The materials first: an OBJ file is never there without the MTL file it names.
    if (auto st = files[1].Commit(obj.mtl); !st.ok()) return Failure(st.message());
    if (auto st = files[0].Commit(obj.obj); !st.ok()) return Failure(st.message());
  }

  const size_t vertices = scene->vertex_count();
  const size_t triangles = scene->triangle_count();
  if (ctx.json()) {
    JsonObject o;
    o.AddString("file", out);
    if (!mtl.empty()) o.AddString("materials", mtl);
    o.AddString("format", format == Format::kGltf ? "glb" : "obj");
    o.AddString("building", building);
    o.AddInt("entities", static_cast<int64_t>(scene->entities.size()));
    o.AddInt("withoutShape", without_shape);
    o.AddInt("withoutPose", without_pose);
    o.AddInt("vertices", static_cast<int64_t>(vertices));
    o.AddInt("triangles", static_cast<int64_t>(triangles));
    std::cout << o.ToString() << "\n";
  } else {
    std::cout << "wrote " << out << (mtl.empty() ? "" : absl::StrCat(" and ", mtl)) << ": "
              << scene->entities.size() << " entities (" << without_shape << " without a shape"
              << (without_pose > 0 ? absl::StrCat(", ", without_pose, " without a pose then") : "")
              << " left out), " << vertices << " vertices, " << triangles << " triangles\n";
  }
  return kExitOk;
}

int RunExportGltf(Context& ctx, const ParsedArgs& args) {
  return RunExport(ctx, args, Format::kGltf);
}

int RunExportObj(Context& ctx, const ParsedArgs& args) {
  return RunExport(ctx, args, Format::kObj);
}

std::vector<FlagSpec> ExportFlags(absl::string_view file) {
  return {{"--building", "ID", "the Building to export", true},
          {"--at", "T", "its entities as they were at valid time T (default: latest)"},
          {"--site", "", "in the site's frame: placed by the Building's placement (default: the "
                         "building's own frame)"},
          {"--out", "FILE", std::string(file), true}};
}

}  // namespace

std::vector<CommandSpec> ExportCommands() {
  return {
      {"export", "gltf", "", 0, 0, ExportFlags("the GLB file to write (replaced whole)"),
       "write a building's entities and their shapes as glTF 2.0 binary (GLB)",
       "One node per entity with a shape, named by its id, with extras {id, concept, label, "
       "building}; one mesh each (float32 positions, uint32 indices); one material per concept "
       "(spaces translucent). qstrr's Z-up coordinates become glTF's Y-up: (x, y, z) -> (x, z, "
       "-y), in the vertices. An entity that moves is placed by its pose at T (the node's "
       "transform). Entities without a shape, or with pose samples but none at T, are left out "
       "and counted. The file is "
       "written beside its target under a temporary name and renamed, so a failed export "
       "leaves no half file. docs/bim.md has more.",
       RunExportGltf},
      {"export", "obj", "", 0, 0,
       ExportFlags("the OBJ file to write; its materials go to FILE's name with .mtl"),
       "write a building's entities and their shapes as Wavefront OBJ with an MTL file",
       "One object (o ID) per entity with a shape, its concept and label in a comment, usemtl "
       "CONCEPT; the MTL file beside it has one material per concept. Coordinates as qstrr has "
       "them: metres, Z up; an entity that moves is moved to its pose at T. Entities without a "
       "shape, or with pose samples but none at T, are left out and counted.",
       RunExportObj},
  };
}

}  // namespace qstrr::cli
