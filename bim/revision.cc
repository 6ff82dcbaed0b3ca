#include "bim/revision.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <tuple>
#include <variant>

#include "absl/container/flat_hash_map.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "geometry/mass_properties.h"

namespace qstrr::bim {
namespace {

constexpr char kSource[] = "ifc";

geometry::TriangleMesh ToTriangleMesh(const ontology::MeshShape& m) {
  geometry::TriangleMesh out;
  out.vertices.reserve(m.vertices.size() / 3);
  for (std::size_t i = 0; i + 2 < m.vertices.size(); i += 3) {
    out.vertices.emplace_back(m.vertices[i], m.vertices[i + 1], m.vertices[i + 2]);
  }
  out.triangles.reserve(m.indices.size() / 3);
  for (std::size_t i = 0; i + 2 < m.indices.size(); i += 3) {
    out.triangles.push_back({m.indices[i], m.indices[i + 1], m.indices[i + 2]});
  }
  return out;
}

double Area(const geometry::TriangleMesh& m) {
  double area = 0;
  for (const auto& t : m.triangles) {
    if (t[0] >= m.vertices.size() || t[1] >= m.vertices.size() || t[2] >= m.vertices.size()) {
      continue;
    }
    area += 0.5 * (m.vertices[t[1]] - m.vertices[t[0]])
                      .cross(m.vertices[t[2]] - m.vertices[t[0]])
                      .norm();
  }
  return area;
}

// The points rounded to the micrometre, sorted, without repeats: the same for two runs of IFC++
// whose coordinates differ in the last bits (Carve's operations in another order), and for
// points listed in another order.
std::vector<std::array<int64_t, 3>> PointSet(const std::vector<double>& xyz) {
  std::vector<std::array<int64_t, 3>> points;
  points.reserve(xyz.size() / 3);
  for (std::size_t i = 0; i + 2 < xyz.size(); i += 3) {
    points.push_back({std::llround(xyz[i] * 1e6), std::llround(xyz[i + 1] * 1e6),
                      std::llround(xyz[i + 2] * 1e6)});
  }
  std::sort(points.begin(), points.end());
  points.erase(std::unique(points.begin(), points.end()), points.end());
  return points;
}

bool Near(double a, double b, double scale) {
  return std::abs(a - b) <= 1e-9 * std::max(1.0, scale);
}

// The triangles as sets of vertex indices, in order: the same for a mesh some of whose
// triangles were turned about (qstrrd orients a mesh outward).
std::vector<std::array<uint32_t, 3>> Unoriented(const std::vector<uint32_t>& indices) {
  std::vector<std::array<uint32_t, 3>> triangles;
  triangles.reserve(indices.size() / 3);
  for (std::size_t i = 0; i + 2 < indices.size(); i += 3) {
    std::array<uint32_t, 3> t = {indices[i], indices[i + 1], indices[i + 2]};
    std::sort(t.begin(), t.end());
    triangles.push_back(t);
  }
  std::sort(triangles.begin(), triangles.end());
  return triangles;
}

bool SameMesh(const ontology::MeshShape& a, const ontology::MeshShape& b) {
  if (a == b) return true;
  if (a.indices.size() != b.indices.size()) return false;
  if (a.vertices == b.vertices && Unoriented(a.indices) == Unoriented(b.indices)) return true;
  if (PointSet(a.vertices) != PointSet(b.vertices)) return false;
  const geometry::TriangleMesh ma = ToTriangleMesh(a), mb = ToTriangleMesh(b);
  const double va = std::abs(geometry::ComputeMassProperties(ma, 1.0).volume);
  const double vb = std::abs(geometry::ComputeMassProperties(mb, 1.0).volume);
  const double aa = Area(ma), ab = Area(mb);
  return Near(va, vb, va) && Near(aa, ab, aa);
}

using RelationKey = std::tuple<std::string, std::string, std::string>;  // subject, relation, object
RelationKey KeyOf(const ontology::RelationAssertion& a) {
  return {a.subject_id, a.relation, a.object_id};
}

// To the micrometre and the micro-radian, as the file gives them (an unset one is the origin).
bool SamePlacement(const std::optional<ontology::Pose>& a, const std::optional<ontology::Pose>& b) {
  const ontology::Pose pa = a.value_or(ontology::Pose{}), pb = b.value_or(ontology::Pose{});
  const double dq = std::abs(pa.orientation.w * pb.orientation.w +
                             pa.orientation.x * pb.orientation.x +
                             pa.orientation.y * pb.orientation.y +
                             pa.orientation.z * pb.orientation.z);  // q and -q: one rotation
  return std::abs(pa.position.x - pb.position.x) < 1e-6 &&
         std::abs(pa.position.y - pb.position.y) < 1e-6 &&
         std::abs(pa.position.z - pb.position.z) < 1e-6 && dq > 1 - 1e-12;
}

}  // namespace

bool SameShape(const ontology::Shape& a, const ontology::Shape& b) {
  const auto* ma = std::get_if<ontology::MeshShape>(&a);
  const auto* mb = std::get_if<ontology::MeshShape>(&b);
  if (ma != nullptr && mb != nullptr) return SameMesh(*ma, *mb);
  const auto* ha = std::get_if<ontology::ConvexHullShape>(&a);
  const auto* hb = std::get_if<ontology::ConvexHullShape>(&b);
  if (ha != nullptr && hb != nullptr) return PointSet(ha->points) == PointSet(hb->points);
  // The mesh of an element in one run and the hull of the same points in another (the run's
  // mesh failed the check): the element is as it was.
  if (ma != nullptr && hb != nullptr) return PointSet(ma->vertices) == PointSet(hb->points);
  if (ha != nullptr && mb != nullptr) return PointSet(ha->points) == PointSet(mb->vertices);
  return a == b;
}

absl::StatusOr<Revision> PlanRevision(const ImportPlan& plan, const StoredBuilding& stored,
                                      const std::string& building_id,
                                      ontology::TimeNs valid_time) {
  const std::string prefix = EntityIdOf(building_id, "");
  auto imported = [&](const std::string& id) {
    return id == building_id || absl::StartsWith(id, prefix);
  };
  absl::flat_hash_map<std::string, const ontology::EntityVersion*> stored_by_id;
  for (const ontology::EntityVersion& v : stored.entities) {
    if (v.deleted || !imported(v.entity.id)) continue;
    if (v.valid_from > valid_time) {
      return absl::FailedPreconditionError(absl::StrCat(
          "entity '", v.entity.id, "' of building '", building_id, "' was last changed at ",
          ontology::FormatTime(v.valid_from), ", after the revision's valid time ",
          ontology::FormatTime(valid_time), " (a revision comes after the design it revises)"));
    }
    stored_by_id[v.entity.id] = &v;
  }
  Revision out;
  absl::flat_hash_map<std::string, bool> in_file;
  for (const ontology::Entity& e : plan.entities) {
    in_file[e.id] = true;
    auto it = stored_by_id.find(e.id);
    if (it == stored_by_id.end()) {
      out.creates.push_back(e);
      continue;
    }
    const ontology::EntityVersion& before = *it->second;
    Revision::Update update;
    if (before.entity.concept_name != e.concept_name) update.changed.push_back("concept_name");
    if (before.entity.label != e.label) update.changed.push_back("label");
    if (!SameShape(before.entity.shape, e.shape)) update.changed.push_back("shape");
    if (!SamePlacement(before.entity.placement, e.placement)) update.changed.push_back("placement");
    if (update.changed.empty()) continue;
    update.entity = e;
    update.entity.attributes = before.entity.attributes;
    update.entity.building_id = before.entity.building_id;
    update.expected_version = before.record.version;
    out.updates.push_back(std::move(update));
  }
  // Deleted members last, in id order (the Building is never one: the file names it).
  std::vector<const ontology::EntityVersion*> gone;
  for (const auto& [id, v] : stored_by_id) {
    if (!in_file.contains(id)) gone.push_back(v);
  }
  std::sort(gone.begin(), gone.end(), [](const auto* a, const auto* b) {
    return a->entity.id < b->entity.id;
  });
  for (const auto* v : gone) out.deletions.push_back({v->entity.id, v->record.version});

  // Relations: a multiset of the file's, matched against those holding at valid_time.
  std::map<RelationKey, int> wanted;
  for (const ontology::RelationAssertion& a : plan.relations) ++wanted[KeyOf(a)];
  std::vector<const ontology::RelationAssertion*> holding;
  for (const ontology::RelationAssertion& a : stored.relations) {
    if (a.source != kSource || a.retracted_at) continue;
    if (a.valid.end && *a.valid.end <= valid_time) continue;  // ended before: history
    if (a.valid.begin > valid_time) {
      return absl::FailedPreconditionError(absl::StrCat(
          "relation assertion '", a.id, "' (", a.subject_id, " ", a.relation, " ", a.object_id,
          ") begins at ", ontology::FormatTime(a.valid.begin), ", after the revision's valid time ",
          ontology::FormatTime(valid_time), " (a revision comes after the design it revises)"));
    }
    holding.push_back(&a);
  }
  std::sort(holding.begin(), holding.end(), [](const auto* a, const auto* b) { return a->id < b->id; });
  absl::flat_hash_map<std::string, bool> deleted, created;
  for (const Revision::Deletion& d : out.deletions) deleted[d.id] = true;
  for (const ontology::Entity& e : out.creates) created[e.id] = true;
  auto gone_with = [&](const ontology::RelationAssertion& a) {
    return deleted.contains(a.subject_id) || deleted.contains(a.object_id);
  };
  for (const ontology::RelationAssertion* a : holding) {
    auto it = wanted.find(KeyOf(*a));
    if (a->attachment && deleted.contains(a->subject_id)) continue;  // ends with its child
    if (it != wanted.end() && it->second > 0 && !gone_with(*a)) {
      --it->second;  // holds, and the file still has it
    } else if (!a->attachment) {
      out.ends.push_back(*a);
    } else {
      // An attachment ends only with its child (detaching is not supported).
      return absl::FailedPreconditionError(absl::StrCat(
          "'", a->subject_id, "' is attached to '", a->object_id, "' (", a->relation,
          ", assertion '", a->id, "'), which the file no longer says: an attachment cannot be "
          "ended (delete the element in one revision, and import it under a new GlobalId)"));
    }
  }
  for (const ontology::RelationAssertion& a : plan.relations) {
    auto it = wanted.find(KeyOf(a));
    if (it->second == 0 || gone_with(a)) continue;
    --it->second;
    if (a.attachment && !created.contains(a.subject_id)) {
      return absl::FailedPreconditionError(absl::StrCat(
          "the file attaches '", a.subject_id, "' to '", a.object_id, "' (", a.relation,
          "), but the stored '", a.subject_id, "' is not: only an element the revision creates "
          "can be attached (the building was imported without it)"));
    }
    out.asserts.push_back(a);
  }
  return out;
}

}  // namespace qstrr::bim
