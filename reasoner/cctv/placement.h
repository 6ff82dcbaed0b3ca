// Where the CCTV evaluation's entities are at a valid time: their poses, and the opaque
// entities (Concept.opaque) that block the cameras' view, placed where they are then. Shared by
// the coverage of a moving subject (evaluation.h) and the floor coverage (floor_coverage.h).
#ifndef QSTRR_REASONER_CCTV_PLACEMENT_H_
#define QSTRR_REASONER_CCTV_PLACEMENT_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "geometry/pose.h"
#include "geometry/solid.h"
#include "ontology/time.h"
#include "reasoner/knowledge_base.h"

namespace qstrr::reasoner::cctv {

// Exactly the identity: the entity is where its shape says.
bool IsIdentity(const geometry::Pose& pose);

// `solid` moved by `pose` (itself when the pose is the identity), validated again.
absl::StatusOr<geometry::Solid> Placed(const geometry::Solid& solid, const geometry::Pose& pose);

struct Occluder {
  std::string id;
  geometry::Solid solid;  // where it is at the valid time asked (a door as its hinge turned it)
};

// The opaque entities of `building` at valid time t with their shapes, placed.
absl::StatusOr<std::vector<Occluder>> Occluders(KnowledgeBase* kb, const std::string& building,
                                                ontology::TimeNs t, ontology::ReadOptions read);

}  // namespace qstrr::reasoner::cctv

#endif  // QSTRR_REASONER_CCTV_PLACEMENT_H_
