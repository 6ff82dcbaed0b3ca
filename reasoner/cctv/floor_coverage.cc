// Floor coverage (floor_coverage.h).
#include "reasoner/cctv/floor_coverage.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>
#include <variant>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "geometry/section.h"
#include "ontology/validate.h"
#include "reasoner/cctv/placement.h"
#include "reasoner/shape_solid.h"

namespace qstrr::reasoner::cctv {
namespace {

using geometry::Region2;

struct Placed3 {
  ontology::Entity entity;
  geometry::Pose pose;
  geometry::Solid solid;  // placed
};

// The entity at valid time t with its shape placed where its motion puts it then.
absl::StatusOr<Placed3> Load(KnowledgeBase* kb, const std::string& field, const std::string& id,
                             ontology::TimeNs t, ontology::ReadOptions read) {
  auto version = kb->GetEntity(id, t, read);
  if (!version.ok()) return ontology::WithField(field, version.status());
  auto solid = ToSolid(version->entity.shape);
  if (!solid.ok()) return ontology::WithField(field, solid.status());
  if (!*solid) {
    return absl::InvalidArgumentError(
        absl::StrCat(field, ": entity '", id, "' has no shape: it has no floor to see"));
  }
  auto motion = kb->MotionOf(id, t, t, read);
  if (!motion.ok()) return ontology::WithField(field, motion.status());
  const geometry::Pose pose = motion->trajectory().At(t);
  auto placed = Placed(**solid, pose);
  if (!placed.ok()) return ontology::WithField(field, placed.status());
  return Placed3{std::move(version->entity), pose, *std::move(placed)};
}

absl::StatusOr<Region2> SectionAt(const geometry::Solid& solid, double z, const std::string& id) {
  auto s = geometry::Section(solid, z);
  if (!s.ok()) {
    return absl::Status(s.status().code(), absl::StrCat("'", id, "': ", s.status().message()));
  }
  return *std::move(s);
}

struct Box2 {
  Eigen::Vector2d min = Eigen::Vector2d::Constant(INFINITY);
  Eigen::Vector2d max = Eigen::Vector2d::Constant(-INFINITY);
  void Extend(const Eigen::Vector2d& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  bool Meets(const Box2& b) const {
    return (min.array() <= b.max.array()).all() && (b.min.array() <= max.array()).all();
  }
};

Box2 BoundsOf(const Region2& r) {
  Box2 b;
  for (const auto& p : r) {
    for (const auto& q : p.outer) b.Extend(q);
  }
  return b;
}

// What `occluders` hide of the plane z from `center`, near `view` (the camera's view there): the
// shadow of each convex occluder, or of each face of another that faces the centre.
std::vector<geometry::Ring2> Shadows(const Eigen::Vector3d& center, const Region2& view, double z,
                                     const std::vector<Occluder>& occluders,
                                     const std::string& skip) {
  // What a segment from the centre to the view can pass through.
  Box2 flat = BoundsOf(view);
  const Box2 view_box = flat;
  flat.Extend(center.head<2>());
  geometry::Aabb reach{{flat.min.x(), flat.min.y(), std::min(z, center.z())},
                       {flat.max.x(), flat.max.y(), std::max(z, center.z())}};
  std::vector<geometry::Ring2> out;
  auto cast = [&](const std::vector<Eigen::Vector3d>& points) {
    geometry::Ring2 shadow = geometry::ShadowOnPlane(center, points, z);
    if (shadow.empty()) return;
    Box2 b;
    for (const auto& p : shadow) b.Extend(p);
    if (b.Meets(view_box)) out.push_back(std::move(shadow));
  };
  for (const Occluder& o : occluders) {
    if (o.id == skip || !o.solid.bounds().Intersects(reach)) continue;
    const geometry::TriangleMesh& m = o.solid.mesh();
    if (o.solid.convex()) {
      cast(m.vertices);
      continue;
    }
    for (const auto& t : m.triangles) {
      const Eigen::Vector3d& a = m.vertices[t[0]];
      const Eigen::Vector3d& b = m.vertices[t[1]];
      const Eigen::Vector3d& c = m.vertices[t[2]];
      if ((b - a).cross(c - a).dot(a - center) >= 0) continue;  // turned away or edge-on
      geometry::Aabb box;
      box.Extend(a);
      box.Extend(b);
      box.Extend(c);
      if (box.Intersects(reach)) cast({a, b, c});
    }
  }
  return out;
}

absl::Status Named(const std::string& id, const absl::Status& s) {
  return absl::Status(s.code(), absl::StrCat("range space '", id, "': ", s.message()));
}

}  // namespace

absl::StatusOr<FloorCoverage> ComputeFloorCoverage(KnowledgeBase* kb, const FloorCoverageQuery& q) {
  if (!std::isfinite(q.height) || q.height <= 0) {
    return absl::InvalidArgumentError(absl::StrCat(
        "height: ", q.height, " m: must be a positive height above the floor, in metres"));
  }
  if (q.region.empty()) return absl::InvalidArgumentError("region_id: required");
  auto region = Load(kb, "region_id", q.region, q.valid_time, q.read);
  if (!region.ok()) return region.status();
  const std::string building = kb->ScopeOf(region->entity);
  const geometry::Aabb& box = region->solid.bounds();
  FloorCoverage out;
  out.z = box.min.z() + q.height;
  if (out.z >= box.max.z()) {
    return absl::InvalidArgumentError(absl::StrCat("height: ", q.height, " m is not within '",
                                                   q.region, "' (its floor is at z = ", box.min.z(),
                                                   ", its top at z = ", box.max.z(), ")"));
  }
  auto onto = kb->GetOntology(q.read);
  if (!onto.ok()) return onto.status();
  auto section = SectionAt(region->solid, out.z, q.region);
  if (!section.ok()) return section.status();

  // The rooms: every BuildingSpace but buildings and storeys whose section meets the region's.
  const bool storey = onto->IsA(region->entity.concept_name, "Storey");
  auto spaces = kb->EntityIds("BuildingSpace", q.valid_time, q.read, building);
  if (!spaces.ok()) return spaces.status();
  std::vector<Region2> room_sections;
  std::vector<std::string> no_opaque{q.region};  // the region and its rooms block nothing
  for (const std::string& id : *spaces) {
    auto room = id == q.region ? absl::StatusOr<Placed3>(*region)
                               : Load(kb, "room", id, q.valid_time, q.read);
    if (!room.ok()) {
      if (absl::IsInvalidArgument(room.status())) continue;  // a room without a shape
      return room.status();
    }
    const std::string& concept_name = room->entity.concept_name;
    if (onto->IsA(concept_name, "Storey") || onto->IsA(concept_name, "Building")) continue;
    auto cut = SectionAt(room->solid, out.z, id);
    if (!cut.ok()) return cut.status();
    if (cut->empty() || !BoundsOf(*cut).Meets(BoundsOf(*section))) continue;
    auto within = geometry::Intersect(*cut, *section);
    if (!within.ok()) return within.status();
    if (geometry::Area(*within) <= 0) continue;
    out.rooms.push_back({id, room->entity.label, 0, 0, 0});  // areas from the overlay
    room_sections.push_back(*std::move(cut));
    no_opaque.push_back(id);
  }
  if (storey && !room_sections.empty()) {
    auto rooms = geometry::Unite(room_sections);
    if (!rooms.ok()) return rooms.status();
    auto floor = geometry::Intersect(*section, *rooms);
    if (!floor.ok()) return floor.status();
    out.floor = *std::move(floor);
  } else {
    out.floor = *std::move(section);
  }
  // The opaque entities: their sections at that height are no floor to stand on (a pillar's,
  // a wall's between two rooms), and they hide what is behind them.
  std::vector<Occluder> occluders;
  {
    auto all = Occluders(kb, building, q.valid_time, q.read);
    if (!all.ok()) return all.status();
    for (Occluder& o : *all) {
      if (std::find(no_opaque.begin(), no_opaque.end(), o.id) == no_opaque.end()) {
        occluders.push_back(std::move(o));
      }
    }
  }
  const Box2 floor_box = BoundsOf(out.floor);
  for (const Occluder& o : occluders) {
    if (!(o.solid.bounds().min.z() < out.z && out.z < o.solid.bounds().max.z())) continue;
    auto cut = SectionAt(o.solid, out.z, o.id);
    if (!cut.ok()) return cut.status();
    if (cut->empty() || !BoundsOf(*cut).Meets(floor_box)) continue;
    out.obstacles.push_back({o.id, *std::move(cut)});
  }
  // The outline (the region, its rooms) less the obstacles; the cameras' views are cut from
  // the outline and the obstacles near each (cheaper than from the whole floor, the same).
  const Region2 outline = out.floor;
  if (!out.obstacles.empty()) {
    Region2 all;
    for (const auto& o : out.obstacles) all.insert(all.end(), o.section.begin(), o.section.end());
    auto free = geometry::Difference(out.floor, all);
    if (!free.ok()) return free.status();
    out.floor = *std::move(free);
  }
  if (!q.occlusion) occluders.clear();
  out.floor_area = geometry::Area(out.floor);
  if (out.floor_area <= 0) {
    return absl::InvalidArgumentError(absl::StrCat("region_id: '", q.region,
                                                   "' has no floor at z = ", out.z, " (", q.height,
                                                   " m above its lowest point)"));
  }

  // The cameras.
  std::vector<std::string> ids = q.range_spaces;
  const bool chosen = !ids.empty();
  if (!chosen) {
    auto all = kb->EntityIds("RangeSpace", q.valid_time, q.read, building);
    if (!all.ok()) return all.status();
    ids = *std::move(all);
  }
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const std::string field = chosen ? absl::StrCat("range_space_ids[", i, "]") : "range space";
    auto version = kb->GetEntity(ids[i], q.valid_time, q.read);
    if (!version.ok()) return ontology::WithField(field, version.status());
    const auto* frustum = std::get_if<ontology::FrustumShape>(&version->entity.shape);
    if (frustum == nullptr) {
      if (!chosen) continue;  // not a camera
      return absl::InvalidArgumentError(
          absl::StrCat(field, ": '", ids[i], "' is not a camera's frustum"));
    }
    if (const std::string scope = kb->ScopeOf(version->entity); scope != building) {
      return absl::InvalidArgumentError(
          absl::StrCat(field, ": '", ids[i], "' is in ",
                       scope.empty() ? "the default building" : scope, ", the region '", q.region,
                       "' in ", building.empty() ? "the default building" : building));
    }
    ontology::FrustumShape zone = *frustum;
    FloorCoverage::Camera camera{ids[i], {}, {}, 0};
    auto motion = kb->MotionOf(ids[i], q.valid_time, q.valid_time, q.read);
    if (!motion.ok()) return ontology::WithField(field, motion.status());
    const geometry::Pose pose = motion->trajectory().At(q.valid_time);
    camera.center = pose * Eigen::Vector3d(frustum->apex.position.x, frustum->apex.position.y,
                                           frustum->apex.position.z);
    bool sees = true;
    if (q.level) {
      auto cut = DoriZone(*frustum, *q.level);
      if (!cut.ok()) {
        return absl::InvalidArgumentError(
            absl::StrCat(field, ": '", ids[i], "': ", cut.status().message()));
      }
      sees = cut->has_value();
      if (sees) zone = **cut;
    }
    if (sees) {
      auto solid = ToSolid(zone);
      if (!solid.ok()) return ontology::WithField(field, solid.status());
      std::vector<Eigen::Vector3d> corners = (*solid)->mesh().vertices;
      for (auto& p : corners) p = pose * p;
      const geometry::Ring2 ring = geometry::ConvexSection(corners, out.z);
      if (!ring.empty()) {
        auto view = geometry::Intersect(outline, {{ring, {}}});
        if (!view.ok()) return Named(ids[i], view.status());
        if (!view->empty()) {
          // What is not floor there (the obstacles' sections) and, with occlusion, what the
          // occluders hide from the camera's centre.
          const Box2 near = BoundsOf(*view);
          Region2 cuts;
          for (const auto& o : out.obstacles) {
            if (!BoundsOf(o.section).Meets(near)) continue;
            cuts.insert(cuts.end(), o.section.begin(), o.section.end());
          }
          if (q.occlusion) {
            for (auto& shadow : Shadows(camera.center, *view, out.z, occluders, ids[i])) {
              cuts.push_back({std::move(shadow), {}});
            }
          }
          view = geometry::Difference(*view, cuts);
          if (!view.ok()) return Named(ids[i], view.status());
        }
        camera.seen = *std::move(view);
        camera.area = geometry::Area(camera.seen);
      }
    }
    out.cameras.push_back(std::move(camera));
  }

  // The overlay: the floor (0), the rooms (1..), the cameras' views (after them).
  std::vector<Region2> layers{out.floor};
  for (const Region2& r : room_sections) layers.push_back(r);
  const int first_camera = static_cast<int>(layers.size());
  for (const auto& c : out.cameras) layers.push_back(c.seen);
  auto faces = geometry::Overlay(layers);
  if (!faces.ok()) return faces.status();
  struct Shared {
    double area = 0;
    Region2 faces;
  };
  std::map<std::vector<int>, Shared> by_cameras;
  for (const geometry::OverlayFace& f : *faces) {
    if (f.regions.empty() || f.regions[0] != 0) continue;  // not of the floor
    std::vector<int> cams;
    for (int r : f.regions) {
      if (r >= first_camera) cams.push_back(r - first_camera);
    }
    if (!cams.empty()) {
      Shared& shared = by_cameras[cams];
      shared.area += f.area;
      shared.faces.push_back(f.polygon);
      out.seen_area += f.area;
      if (cams.size() >= 2) out.redundant_area += f.area;
    }
    for (int r : f.regions) {
      if (r < 1 || r >= first_camera) continue;
      FloorCoverage::Room& room = out.rooms[r - 1];
      room.area += f.area;
      if (!cams.empty()) room.seen_area += f.area;
      if (cams.size() >= 2) room.redundant_area += f.area;
    }
  }
  out.blind_area = std::max(0.0, out.floor_area - out.seen_area);
  for (const auto& [cams, shared] : by_cameras) {
    FloorCoverage::Part part;
    for (int c : cams) part.cameras.push_back(out.cameras[c].id);
    part.area = shared.area;
    auto region = geometry::Unite({shared.faces});  // the faces joined where they meet
    if (!region.ok()) return region.status();
    part.region = *std::move(region);
    out.parts.push_back(std::move(part));
  }
  std::sort(out.parts.begin(), out.parts.end(),
            [](const auto& a, const auto& b) { return a.area > b.area; });

  // The seen, blind and redundant regions themselves.
  std::vector<Region2> views;
  for (const auto& c : out.cameras) {
    if (!c.seen.empty()) views.push_back(c.seen);
  }
  auto seen = geometry::Unite(views);
  if (!seen.ok()) return seen.status();
  out.seen = *std::move(seen);
  auto blind = geometry::Difference(out.floor, out.seen);
  if (!blind.ok()) return blind.status();
  out.blind = *std::move(blind);
  std::vector<Region2> doubly;
  for (std::size_t a = 0; a < out.cameras.size(); ++a) {
    for (std::size_t b = a + 1; b < out.cameras.size(); ++b) {
      const Region2& x = out.cameras[a].seen;
      const Region2& y = out.cameras[b].seen;
      if (x.empty() || y.empty() || !BoundsOf(x).Meets(BoundsOf(y))) continue;
      auto both = geometry::Intersect(x, y);
      if (!both.ok()) return both.status();
      if (!both->empty()) doubly.push_back(*std::move(both));
    }
  }
  auto redundant = geometry::Unite(doubly);
  if (!redundant.ok()) return redundant.status();
  out.redundant = *std::move(redundant);
  return out;
}

}  // namespace qstrr::reasoner::cctv
