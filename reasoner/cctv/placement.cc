// Poses and occluders of the CCTV evaluation (placement.h).
#include "reasoner/cctv/placement.h"

#include <utility>

#include "geometry/shapes.h"
#include "reasoner/shape_solid.h"

namespace qstrr::reasoner::cctv {

bool IsIdentity(const geometry::Pose& pose) {
  return pose.translation.isZero(0) && pose.rotation.isApprox(Eigen::Quaterniond::Identity(), 0);
}

absl::StatusOr<geometry::Solid> Placed(const geometry::Solid& solid, const geometry::Pose& pose) {
  if (IsIdentity(pose)) return solid;
  geometry::TriangleMesh moved = solid.mesh();
  for (auto& p : moved.vertices) p = pose * p;
  return geometry::SolidFromMesh(std::move(moved));
}

absl::StatusOr<std::vector<Occluder>> Occluders(KnowledgeBase* kb, const std::string& building,
                                                ontology::TimeNs t, ontology::ReadOptions read) {
  auto onto = kb->GetOntology(read);
  if (!onto.ok()) return onto.status();
  std::vector<Occluder> out;
  ontology::EntityQuery q;
  q.valid_time = t;
  q.read = read;
  q.building = building;
  q.limit = 1000;
  while (true) {
    auto page = kb->ListEntities(q);
    if (!page.ok()) return page.status();
    for (const ontology::EntityVersion& v : page->entities) {
      const ontology::Concept* c = onto->FindConcept(v.entity.concept_name);
      const bool opaque =
          v.entity.attributes.opaque.value_or(c != nullptr && c->opaque.value_or(false));
      if (!opaque) continue;
      auto solid = ToSolid(v.entity.shape);
      if (!solid.ok() || !*solid) continue;  // nothing to block with (checked when stored)
      auto motion = kb->MotionOf(v.entity.id, t, t, read);
      if (!motion.ok()) return motion.status();
      auto placed = Placed(**solid, motion->trajectory().At(t));
      if (!placed.ok()) return placed.status();
      out.push_back({v.entity.id, *std::move(placed)});
    }
    if (page->next_after_id.empty()) break;
    q.after_id = page->next_after_id;
  }
  return out;
}

}  // namespace qstrr::reasoner::cctv
