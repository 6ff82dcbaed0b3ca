// The instance base IB = <I_C, I_R, I_E> as plain values: entities with their shapes and physical
// attributes, pose samples, and asserted relations, with the bitemporal metadata the store adds.
// The shapes here are descriptions as the API gives them; geometry/ turns them into meshes.
#ifndef QSTRR_ONTOLOGY_INSTANCE_H_
#define QSTRR_ONTOLOGY_INSTANCE_H_

#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "ontology/time.h"

namespace qstrr::ontology {

struct Vec3 {
  double x = 0, y = 0, z = 0;
  bool operator==(const Vec3&) const = default;
};

// A unit quaternion (w, x, y, z).
struct Quat {
  double w = 1, x = 0, y = 0, z = 0;
  bool operator==(const Quat&) const = default;
};

// A rigid transform: local point p maps to orientation * p + position (metres; REP 103 frames).
struct Pose {
  Vec3 position;
  Quat orientation;
  bool operator==(const Pose&) const = default;
};

// A closed triangle mesh: xyz triples and three indices per triangle. single_precision records
// that the client sent float32 coordinates (kept so the shape round-trips as sent).
struct MeshShape {
  std::vector<double> vertices;
  std::vector<uint32_t> indices;
  bool single_precision = false;
  bool operator==(const MeshShape&) const = default;
};

struct BoxShape {
  Vec3 min, max;
  bool operator==(const BoxShape&) const = default;
};

struct OrientedBoxShape {
  Pose center;
  Vec3 half_extents;
  bool operator==(const OrientedBoxShape&) const = default;
};

struct ConvexHullShape {
  std::vector<double> points;  // xyz triples
  bool operator==(const ConvexHullShape&) const = default;
};

struct Ring {
  std::vector<double> xy;  // x, y pairs; the first point is not repeated
  bool operator==(const Ring&) const = default;
};

struct PolygonWithHoles {
  Ring outer;
  std::vector<Ring> holes;
  bool operator==(const PolygonWithHoles&) const = default;
};

struct ExtrudedPolygonShape {
  std::vector<PolygonWithHoles> polygons;
  double z_min = 0, z_max = 0;
  bool operator==(const ExtrudedPolygonShape&) const = default;
};

// Apex at apex.position, looking along the apex frame's +x; full fields of view in radians.
// A camera's range space may carry its sensor's resolution (pixels across the fields of view;
// both 0: not known), from which its DORI zones follow (reasoner/cctv/dori.h).
struct FrustumShape {
  Pose apex;
  double horizontal_fov = 0, vertical_fov = 0, near = 0, far = 0;
  uint32_t horizontal_pixels = 0, vertical_pixels = 0;
  bool operator==(const FrustumShape&) const = default;
};

// monostate: the entity has no shape (yet).
using Shape = std::variant<std::monostate, MeshShape, BoxShape, OrientedBoxShape, ConvexHullShape,
                           ExtrudedPolygonShape, FrustumShape>;

struct PhysicalAttributes {
  std::optional<double> mass;          // kg
  std::optional<Vec3> center_of_mass;  // m, local frame
  std::vector<double> inertia;         // kg m^2, row-major 3x3, or empty
  std::string material;
  std::optional<double> friction;
  std::optional<double> restitution;
  // Whether it blocks the cameras' view, overriding its concept's `opaque` (a glass wall, an
  // open shelf); unset: as its concept says.
  std::optional<bool> opaque;
  bool operator==(const PhysicalAttributes&) const = default;
};

struct Entity {
  std::string id;
  std::string concept_name;
  std::string label;
  PhysicalAttributes attributes;
  Shape shape;
  // The building (an entity of the concept Building or a subconcept) this one belongs to: the
  // scope of its relations and events. Empty: the default building, of data that names none.
  // A Building's own is empty: it is the scope of itself.
  std::string building_id;
  // A Building's placement on the site: where its frame (the coordinates of its entities)
  // lies in the site's. Unset: at the site's origin. Only a Building has one.
  std::optional<Pose> placement;
  bool operator==(const Entity&) const = default;
};

// The concept whose entities are the scopes of the others (Entity::building_id).
inline constexpr char kBuildingConcept[] = "Building";

// What the store adds to every record.
struct RecordInfo {
  TimeNs record_time = 0;
  int64_t version = 0;
};

// One version of an entity: it holds from valid_from until the next version's valid_from.
struct EntityVersion {
  Entity entity;
  TimeNs valid_from = 0;
  RecordInfo record;
  bool deleted = false;  // a tombstone
};

struct PoseSample {
  std::string entity_id;
  TimeNs valid_time = 0;
  std::string frame_id;
  Pose pose;
  TimeNs record_time = 0;  // set by the store
};

// A value of an attached entity's joint (radians for a hinge, metres for a slider).
struct JointValue {
  std::string entity_id;
  TimeNs valid_time = 0;
  double value = 0;
  TimeNs record_time = 0;  // set by the store
};

// How the subject of an attachment relation moves with its object (proto Attachment):
// pose(t) = object(t) * offset * joint(t), the joint turning about or sliding along `axis`.
struct Attachment {
  std::optional<Pose> offset;  // unset in a request: where the child is (KnowledgeBase fills it)
  std::optional<Vec3> axis;  // a hinge's or a slider's; unset for a rigid attachment
  bool operator==(const Attachment&) const = default;
};

struct RelationAssertion {
  std::string id;
  std::string subject_id;
  std::string relation;
  std::string object_id;
  Interval valid;
  std::string source;
  RecordInfo record;                   // set by the store
  std::optional<TimeNs> retracted_at;  // set by the store
  std::optional<Attachment> attachment;
};

}  // namespace qstrr::ontology

#endif  // QSTRR_ONTOLOGY_INSTANCE_H_
