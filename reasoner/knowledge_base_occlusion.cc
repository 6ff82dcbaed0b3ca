// Occlusion in the monitor (reasoner/occlusion.h): cameras at rest are followed with their
// visible volumes among the opaque entities at rest of their buildings.
#include <algorithm>
#include <utility>
#include <variant>

#include "absl/strings/str_cat.h"
#include "geometry/shapes.h"
#include "reasoner/knowledge_base.h"

namespace qstrr::reasoner {

bool KnowledgeBase::OcclusionCandidate(const ontology::Entity& entity) const {
  if (!options_.occlusion) return false;
  absl::ReaderMutexLock lock(&mutex_);
  if (std::holds_alternative<ontology::FrustumShape>(entity.shape) &&
      current_.IsA(entity.concept_name, "RangeSpace")) {
    return true;
  }
  const ontology::Concept* c = current_.FindConcept(entity.concept_name);
  return entity.attributes.opaque.value_or(c != nullptr && c->opaque.value_or(false));
}

bool KnowledgeBase::AtRest(const std::string& id) const {
  {
    absl::MutexLock lock(&attachments_mutex_);
    if (attachments_.contains(id)) return false;
  }
  return !monitor_->Newest(id).has_value();
}

void KnowledgeBase::Occlude(const ontology::EntityVersion& version, const geometry::Solid& solid,
                            bool at_rest, std::vector<std::string>* affected) {
  const std::string& id = version.entity.id;
  if (!at_rest || !OcclusionCandidate(version.entity)) {
    occlusion_.Remove(id, affected);  // moving, or neither a camera nor opaque any more
    return;
  }
  const std::string building = ScopeOf(version.entity);
  if (const auto* f = std::get_if<ontology::FrustumShape>(&version.entity.shape)) {
    occlusion_.SetCamera(id, building, solid,
                         {f->apex.position.x, f->apex.position.y, f->apex.position.z});
    if (std::find(affected->begin(), affected->end(), id) == affected->end()) {
      affected->push_back(id);
    }
    return;
  }
  occlusion_.SetOccluder(id, building, solid, affected);
}

void KnowledgeBase::Unocclude(const std::string& id) {
  if (!occlusion_.Contains(id)) return;
  std::vector<std::string> affected;
  if (const geometry::Solid* frustum = occlusion_.Frustum(id)) {
    // A camera that starts to move takes its whole frustum again.
    geometry::Solid whole = *frustum;
    occlusion_.Remove(id, &affected);
    (void)monitor_->UpdateSolid(id, std::move(whole));
  } else {
    occlusion_.Remove(id, &affected);
  }
  RefreshViews(affected);
}

void KnowledgeBase::RefreshViews(const std::vector<std::string>& cameras) {
  for (const std::string& id : cameras) {
    if (!occlusion_.IsCamera(id) || !monitor_->Contains(id)) continue;
    auto view = occlusion_.View(id);
    geometry::Solid solid = *occlusion_.Frustum(id);
    if (!view.ok()) {
      Log(absl::StrCat("occlusion: camera '", id,
                       "' keeps its whole frustum: ", view.status().message()));
    } else if (!*view) {
      // It sees nothing: its range space shrinks to (a hair around) its optical centre.
      const Eigen::Vector3d& c = *occlusion_.Center(id);
      auto point = geometry::MakeBox(c.array() - 1e-4, c.array() + 1e-4);
      if (point.ok()) solid = *std::move(point);
    } else {
      solid = **std::move(view);
    }
    (void)monitor_->UpdateSolid(id, std::move(solid));
  }
}

}  // namespace qstrr::reasoner
