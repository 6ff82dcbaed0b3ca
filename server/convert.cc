#include "server/convert.h"

#include <limits>
#include <variant>

#include "absl/strings/str_cat.h"

namespace qstrr::server {

using namespace ontology;  // NOLINT: this file names every domain type

namespace {

Vec3 FromProto(const v1::Vector3& v) { return {v.x(), v.y(), v.z()}; }

void ToProto(const Vec3& v, v1::Vector3* out) {
  out->set_x(v.x);
  out->set_y(v.y);
  out->set_z(v.z);
}

Ring FromProto(const v1::Ring& r) { return Ring{{r.xy().begin(), r.xy().end()}}; }

void ToProto(const Ring& r, v1::Ring* out) { out->mutable_xy()->Add(r.xy.begin(), r.xy.end()); }

struct ShapeToProto {
  v1::Shape* out;
  void operator()(const std::monostate&) const { out->Clear(); }
  void operator()(const MeshShape& m) const {
    auto* mesh = out->mutable_mesh();
    if (m.single_precision) {
      mesh->mutable_vertices_f32()->Reserve(m.vertices.size());
      for (double v : m.vertices) mesh->add_vertices_f32(static_cast<float>(v));
    } else {
      mesh->mutable_vertices_f64()->Add(m.vertices.begin(), m.vertices.end());
    }
    mesh->mutable_indices()->Add(m.indices.begin(), m.indices.end());
  }
  void operator()(const BoxShape& b) const {
    ToProto(b.min, out->mutable_box()->mutable_min());
    ToProto(b.max, out->mutable_box()->mutable_max());
  }
  void operator()(const OrientedBoxShape& b) const {
    server::ToProto(b.center, out->mutable_oriented_box()->mutable_center());
    ToProto(b.half_extents, out->mutable_oriented_box()->mutable_half_extents());
  }
  void operator()(const ConvexHullShape& h) const {
    out->mutable_convex_hull()->mutable_points()->Add(h.points.begin(), h.points.end());
  }
  void operator()(const ExtrudedPolygonShape& e) const {
    auto* ep = out->mutable_extruded_polygon();
    ep->set_z_min(e.z_min);
    ep->set_z_max(e.z_max);
    for (const auto& p : e.polygons) {
      auto* polygon = ep->add_polygons();
      ToProto(p.outer, polygon->mutable_outer());
      for (const auto& h : p.holes) ToProto(h, polygon->add_holes());
    }
  }
  void operator()(const FrustumShape& f) const {
    auto* fr = out->mutable_frustum();
    server::ToProto(f.apex, fr->mutable_apex());
    fr->set_horizontal_fov(f.horizontal_fov);
    fr->set_vertical_fov(f.vertical_fov);
    fr->set_near(f.near);
    fr->set_far(f.far);
    fr->set_horizontal_pixels(f.horizontal_pixels);
    fr->set_vertical_pixels(f.vertical_pixels);
  }
};

}  // namespace

absl::StatusOr<TimeNs> FromProto(const google::protobuf::Timestamp& t, absl::string_view field) {
  constexpr int64_t kMaxSeconds = std::numeric_limits<int64_t>::max() / 1000000000 - 1;
  if (t.nanos() < 0 || t.nanos() > 999999999) {
    return absl::InvalidArgumentError(
        absl::StrCat(field, ": nanos ", t.nanos(), " is outside [0, 999999999]"));
  }
  if (t.seconds() < -kMaxSeconds || t.seconds() > kMaxSeconds) {
    return absl::InvalidArgumentError(
        absl::StrCat(field, ": seconds ", t.seconds(),
                     " is outside the range qstrr keeps (int64 nanoseconds: years 1678 to 2261)"));
  }
  return t.seconds() * 1000000000 + t.nanos();
}

google::protobuf::Timestamp ToProto(TimeNs t) {
  google::protobuf::Timestamp out;
  int64_t seconds = t / 1000000000;
  int64_t nanos = t % 1000000000;
  if (nanos < 0) {
    nanos += 1000000000;
    seconds -= 1;
  }
  out.set_seconds(seconds);
  out.set_nanos(static_cast<int32_t>(nanos));
  return out;
}

absl::StatusOr<ReadOptions> FromProto(const v1::ReadOptions& read, bool has_read) {
  ReadOptions out;
  if (has_read && read.has_as_of()) {
    auto t = FromProto(read.as_of(), "read.as_of");
    if (!t.ok()) return t.status();
    out.as_of = *t;
  }
  return out;
}

absl::StatusOr<Interval> FromProto(const v1::Interval& interval, bool has_interval,
                                   bool begin_required, absl::string_view field) {
  Interval out;
  if (!has_interval || !interval.has_begin()) {
    if (begin_required)
      return absl::InvalidArgumentError(absl::StrCat(field, ".begin is required"));
  } else {
    auto begin = FromProto(interval.begin(), absl::StrCat(field, ".begin"));
    if (!begin.ok()) return begin.status();
    out.begin = *begin;
  }
  if (has_interval && interval.has_end()) {
    auto end = FromProto(interval.end(), absl::StrCat(field, ".end"));
    if (!end.ok()) return end.status();
    out.end = *end;
    if (*out.end < out.begin) {
      return absl::InvalidArgumentError(absl::StrCat(field, ": end precedes begin"));
    }
  }
  return out;
}

void ToProto(const Interval& interval, v1::Interval* out) {
  *out->mutable_begin() = ToProto(interval.begin);
  if (interval.end) *out->mutable_end() = ToProto(*interval.end);
}

Pose FromProto(const v1::Pose& pose) {
  Pose out;
  out.position = FromProto(pose.position());
  if (pose.has_orientation()) {
    const auto& q = pose.orientation();
    out.orientation = {q.w(), q.x(), q.y(), q.z()};
  }
  return out;
}

void ToProto(const Pose& pose, v1::Pose* out) {
  ToProto(pose.position, out->mutable_position());
  auto* q = out->mutable_orientation();
  q->set_w(pose.orientation.w);
  q->set_x(pose.orientation.x);
  q->set_y(pose.orientation.y);
  q->set_z(pose.orientation.z);
}

absl::StatusOr<Shape> FromProto(const v1::Shape& shape, absl::string_view field) {
  switch (shape.kind_case()) {
    case v1::Shape::KIND_NOT_SET:
      return absl::InvalidArgumentError(
          absl::StrCat(field,
                       " has no kind (set one of mesh, box, oriented_box, convex_hull, "
                       "extruded_polygon, frustum)"));
    case v1::Shape::kMesh: {
      const auto& m = shape.mesh();
      MeshShape out;
      if (m.vertices_f32_size() > 0 && m.vertices_f64_size() > 0) {
        return absl::InvalidArgumentError(
            absl::StrCat(field, ".mesh: set vertices_f32 or vertices_f64, not both"));
      }
      out.single_precision = m.vertices_f32_size() > 0;
      if (out.single_precision) {
        out.vertices.assign(m.vertices_f32().begin(), m.vertices_f32().end());
      } else {
        out.vertices.assign(m.vertices_f64().begin(), m.vertices_f64().end());
      }
      out.indices.assign(m.indices().begin(), m.indices().end());
      return out;
    }
    case v1::Shape::kBox:
      return BoxShape{FromProto(shape.box().min()), FromProto(shape.box().max())};
    case v1::Shape::kOrientedBox:
      return OrientedBoxShape{FromProto(shape.oriented_box().center()),
                              FromProto(shape.oriented_box().half_extents())};
    case v1::Shape::kConvexHull:
      return ConvexHullShape{
          {shape.convex_hull().points().begin(), shape.convex_hull().points().end()}};
    case v1::Shape::kExtrudedPolygon: {
      const auto& e = shape.extruded_polygon();
      ExtrudedPolygonShape out;
      out.z_min = e.z_min();
      out.z_max = e.z_max();
      for (const auto& p : e.polygons()) {
        PolygonWithHoles polygon{FromProto(p.outer()), {}};
        for (const auto& h : p.holes()) polygon.holes.push_back(FromProto(h));
        out.polygons.push_back(std::move(polygon));
      }
      return out;
    }
    case v1::Shape::kFrustum: {
      const auto& f = shape.frustum();
      return FrustumShape{FromProto(f.apex()), f.horizontal_fov(), f.vertical_fov(),
                          f.near(),           f.far(),           f.horizontal_pixels(),
                          f.vertical_pixels()};
    }
  }
  return absl::InvalidArgumentError(absl::StrCat(field, ": unknown shape kind"));
}

void ToProto(const Shape& shape, v1::Shape* out) { std::visit(ShapeToProto{out}, shape); }

PhysicalAttributes FromProto(const v1::PhysicalAttributes& a) {
  PhysicalAttributes out;
  if (a.has_mass()) out.mass = a.mass();
  if (a.has_center_of_mass()) out.center_of_mass = FromProto(a.center_of_mass());
  out.inertia.assign(a.inertia().begin(), a.inertia().end());
  out.material = a.material();
  if (a.has_friction()) out.friction = a.friction();
  if (a.has_restitution()) out.restitution = a.restitution();
  if (a.has_opaque()) out.opaque = a.opaque();
  return out;
}

void ToProto(const PhysicalAttributes& a, v1::PhysicalAttributes* out) {
  if (a.mass) out->set_mass(*a.mass);
  if (a.center_of_mass) ToProto(*a.center_of_mass, out->mutable_center_of_mass());
  out->mutable_inertia()->Add(a.inertia.begin(), a.inertia.end());
  out->set_material(a.material);
  if (a.friction) out->set_friction(*a.friction);
  if (a.restitution) out->set_restitution(*a.restitution);
  if (a.opaque) out->set_opaque(*a.opaque);
}

absl::StatusOr<Entity> FromProto(const v1::Entity& e) {
  Entity out;
  out.id = e.id();
  out.concept_name = e.concept_name();
  out.label = e.label();
  out.building_id = e.building_id();
  if (e.has_placement()) out.placement = FromProto(e.placement());
  out.attributes = FromProto(e.attributes());
  if (e.has_shape()) {
    auto shape = FromProto(e.shape(), "entity.shape");
    if (!shape.ok()) return shape.status();
    out.shape = *std::move(shape);
  }
  return out;
}

void ToProto(const EntityVersion& v, std::optional<QualitativeType> type, v1::Entity* out) {
  out->set_id(v.entity.id);
  out->set_concept_name(v.entity.concept_name);
  out->set_label(v.entity.label);
  out->set_building_id(v.entity.building_id);
  if (v.entity.placement) ToProto(*v.entity.placement, out->mutable_placement());
  ToProto(v.entity.attributes, out->mutable_attributes());
  if (!std::holds_alternative<std::monostate>(v.entity.shape)) {
    ToProto(v.entity.shape, out->mutable_shape());
  }
  if (type)
    out->set_qualitative_type(static_cast<v1::QualitativeType>(static_cast<int>(*type) + 1));
  *out->mutable_valid_from() = ToProto(v.valid_from);
  *out->mutable_record()->mutable_record_time() = ToProto(v.record.record_time);
  out->mutable_record()->set_version(v.record.version);
}

absl::StatusOr<PoseSample> FromProto(const v1::PoseSample& s, absl::string_view field) {
  PoseSample out;
  out.entity_id = s.entity_id();
  if (!s.has_valid_time()) {
    return absl::InvalidArgumentError(absl::StrCat(field, ".valid_time is required"));
  }
  auto t = FromProto(s.valid_time(), absl::StrCat(field, ".valid_time"));
  if (!t.ok()) return t.status();
  out.valid_time = *t;
  out.frame_id = s.frame_id();
  if (!s.has_pose()) return absl::InvalidArgumentError(absl::StrCat(field, ".pose is required"));
  out.pose = FromProto(s.pose());
  return out;
}

void ToProto(const PoseSample& s, v1::PoseSample* out) {
  out->set_entity_id(s.entity_id);
  *out->mutable_valid_time() = ToProto(s.valid_time);
  out->set_frame_id(s.frame_id);
  ToProto(s.pose, out->mutable_pose());
  *out->mutable_record_time() = ToProto(s.record_time);
}

absl::StatusOr<RelationAssertion> FromProto(const v1::RelationAssertion& a) {
  RelationAssertion out;
  out.id = a.id();
  out.subject_id = a.subject_id();
  out.relation = a.relation();
  out.object_id = a.object_id();
  out.source = a.source();
  auto valid = FromProto(a.valid(), a.has_valid(), /*begin_required=*/true, "assertion.valid");
  if (!valid.ok()) return valid.status();
  out.valid = *valid;
  if (a.has_attachment()) {
    Attachment& at = out.attachment.emplace();
    if (a.attachment().has_offset()) at.offset = FromProto(a.attachment().offset());
    if (a.attachment().has_axis()) at.axis = FromProto(a.attachment().axis());
  }
  return out;
}

void ToProto(const RelationAssertion& a, v1::RelationAssertion* out) {
  out->set_id(a.id);
  out->set_subject_id(a.subject_id);
  out->set_relation(a.relation);
  out->set_object_id(a.object_id);
  ToProto(a.valid, out->mutable_valid());
  out->set_source(a.source);
  *out->mutable_record()->mutable_record_time() = ToProto(a.record.record_time);
  out->mutable_record()->set_version(a.record.version);
  if (a.retracted_at) *out->mutable_retracted_at() = ToProto(*a.retracted_at);
  if (a.attachment) {
    v1::Attachment* at = out->mutable_attachment();
    if (a.attachment->offset) ToProto(*a.attachment->offset, at->mutable_offset());
    if (a.attachment->axis) ToProto(*a.attachment->axis, at->mutable_axis());
  }
}

void ToProto(const ontology::Event& e, v1::Event* p) {
  p->set_seq(e.seq);
  p->set_type(e.type);
  p->set_subject_id(e.subject);
  p->set_object_id(e.object);
  *p->mutable_valid_time() = ToProto(e.valid_time);
  *p->mutable_record_time() = ToProto(e.record_time);
  p->set_supersedes_seq(e.supersedes);
  p->set_building_id(e.scope);
}

absl::StatusOr<JointValue> FromProto(const v1::JointValue& v, absl::string_view field) {
  JointValue out;
  out.entity_id = v.entity_id();
  if (!v.has_valid_time()) {
    return absl::InvalidArgumentError(absl::StrCat(field, ".valid_time: required"));
  }
  auto t = FromProto(v.valid_time(), absl::StrCat(field, ".valid_time"));
  if (!t.ok()) return t.status();
  out.valid_time = *t;
  out.value = v.value();
  return out;
}

void ToProto(const JointValue& v, v1::JointValue* out) {
  out->set_entity_id(v.entity_id);
  *out->mutable_valid_time() = ToProto(v.valid_time);
  out->set_value(v.value);
  *out->mutable_record_time() = ToProto(v.record_time);
}

absl::StatusOr<Concept> FromProto(const v1::Concept& c) {
  Concept out;
  out.name = c.name();
  out.parents.assign(c.parents().begin(), c.parents().end());
  if (c.qualitative_type() != v1::QUALITATIVE_TYPE_UNSPECIFIED) {
    if (!v1::QualitativeType_IsValid(c.qualitative_type())) {
      return absl::InvalidArgumentError(
          absl::StrCat("concept.qualitative_type: unknown value ", c.qualitative_type()));
    }
    out.qualitative_type = static_cast<QualitativeType>(c.qualitative_type() - 1);
  }
  if (c.has_opaque()) out.opaque = c.opaque();
  out.doc = c.doc();
  return out;
}

void ToProto(const Concept& c, v1::Concept* out) {
  out->set_name(c.name);
  for (const auto& p : c.parents) out->add_parents(p);
  if (c.qualitative_type) {
    out->set_qualitative_type(
        static_cast<v1::QualitativeType>(static_cast<int>(*c.qualitative_type) + 1));
  }
  if (c.opaque) out->set_opaque(*c.opaque);
  out->set_doc(c.doc);
}

absl::StatusOr<RelationType> FromProto(const v1::RelationType& r) {
  RelationType out;
  out.name = r.name();
  out.parents.assign(r.parents().begin(), r.parents().end());
  if (r.family() != v1::RELATION_FAMILY_UNSPECIFIED) {
    if (!v1::RelationFamily_IsValid(r.family())) {
      return absl::InvalidArgumentError(
          absl::StrCat("relation_type.family: unknown value ", r.family()));
    }
    out.family = static_cast<RelationFamily>(r.family() - 1);
  }
  out.transitive = r.transitive();
  out.symmetric = r.symmetric();
  out.reflexive = r.reflexive();
  out.irreflexive = r.irreflexive();
  out.asymmetric = r.asymmetric();
  out.inverse_of = r.inverse_of();
  out.doc = r.doc();
  return out;
}

void ToProto(const RelationType& r, v1::RelationType* out) {
  out->set_name(r.name);
  for (const auto& p : r.parents) out->add_parents(p);
  if (r.family) out->set_family(static_cast<v1::RelationFamily>(static_cast<int>(*r.family) + 1));
  out->set_transitive(r.transitive);
  out->set_symmetric(r.symmetric);
  out->set_reflexive(r.reflexive);
  out->set_irreflexive(r.irreflexive);
  out->set_asymmetric(r.asymmetric);
  out->set_inverse_of(r.inverse_of);
  out->set_doc(r.doc);
}

EventType FromProto(const v1::EventType& e) {
  EventType out;
  out.name = e.name();
  out.sequence.assign(e.sequence().begin(), e.sequence().end());
  out.subject_concept = e.subject_concept();
  out.object_concept = e.object_concept();
  out.doc = e.doc();
  return out;
}

void ToProto(const EventType& e, v1::EventType* out) {
  out->set_name(e.name);
  for (const auto& s : e.sequence) out->add_sequence(s);
  out->set_subject_concept(e.subject_concept);
  out->set_object_concept(e.object_concept);
  out->set_doc(e.doc);
}

}  // namespace qstrr::server
