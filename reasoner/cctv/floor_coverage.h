// Floor coverage (issue 15): which parts of a floor the cameras see at a height above it (a
// person's torso at 1.0 m), at a DORI level, past the opaque entities; and which parts none
// sees. Exact polygons: each camera's view at that height is the section of its frustum (or DORI
// zone) less the shadows the occluders cast on the plane from its optical centre
// (geometry/section.h), which is the section of its visible volume (geometry/visibility.h); the
// views, the floor and its rooms are overlaid exactly (geometry/plan_regions.h), and every area
// is a sum of the overlay's faces.
//
// Thread safety: as the knowledge base's reads (safe to call concurrently).
#ifndef QSTRR_REASONER_CCTV_FLOOR_COVERAGE_H_
#define QSTRR_REASONER_CCTV_FLOOR_COVERAGE_H_

#include <optional>
#include <string>
#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "geometry/plan_regions.h"
#include "ontology/time.h"
#include "reasoner/cctv/dori.h"
#include "reasoner/knowledge_base.h"

namespace qstrr::reasoner::cctv {

struct FloorCoverageQuery {
  // The region whose floor is watched: a storey (then the floors of its rooms, where it has
  // rooms at that height), a room, any entity with a shape.
  std::string region;
  // Above the region's floor (the lowest point of its shape), in metres: > 0 and below its top.
  double height = 1.0;
  std::optional<DoriLevel> level;  // each camera's zone at that level; unset: its whole frustum
  // The cameras' range spaces (frusta); empty: every RangeSpace entity of the region's building
  // whose shape is a frustum.
  std::vector<std::string> range_spaces;
  bool occlusion = true;  // each camera sees past no opaque entity
  ontology::TimeNs valid_time = 0;
  ontology::ReadOptions read;
};

struct FloorCoverage {
  double z = 0;  // the height of the section, in the building's frame
  // The region's section at z (a storey's: where its rooms are), less the sections of the
  // opaque entities there (pillars, walls): where someone can be.
  geometry::Region2 floor;
  double floor_area = 0;
  struct Camera {
    std::string id;
    Eigen::Vector3d center = Eigen::Vector3d::Zero();  // its optical centre
    geometry::Region2 seen;  // of the floor
    double area = 0;
  };
  std::vector<Camera> cameras;  // in the order given (by id by default)
  geometry::Region2 seen;       // by one camera or more
  geometry::Region2 blind;      // the floor that no camera sees
  geometry::Region2 redundant;  // by two cameras or more
  double seen_area = 0, blind_area = 0, redundant_area = 0;
  // The floor seen by exactly this set of cameras, for each set that sees some of it.
  struct Part {
    std::vector<std::string> cameras;
    geometry::Region2 region;  // where it is
    double area = 0;
  };
  std::vector<Part> parts;
  // The rooms (BuildingSpace entities other than buildings and storeys, the region itself if it
  // is one) whose sections meet the floor, with what of their floor is seen.
  struct Room {
    std::string id;
    std::string label;
    double area = 0, seen_area = 0, redundant_area = 0;
  };
  std::vector<Room> rooms;
  // The sections of the opaque entities at that height that meet the floor's bounds (walls,
  // pillars), for a plan.
  struct Obstacle {
    std::string id;
    geometry::Region2 section;
  };
  std::vector<Obstacle> obstacles;
};

// NOT_FOUND for an unknown region or range space; INVALID_ARGUMENT for a height out of the
// region, a region without a shape, a range space that is not a camera's frustum or is of
// another building, a DORI level for a camera without its sensor's resolution. Each error names
// its field (region_id, height, range_space_ids[i]).
absl::StatusOr<FloorCoverage> ComputeFloorCoverage(KnowledgeBase* kb,
                                                   const FloorCoverageQuery& query);

}  // namespace qstrr::reasoner::cctv

#endif  // QSTRR_REASONER_CCTV_FLOOR_COVERAGE_H_
