// A revision of an imported building: what importing a changed IFC file of a building that is
// in the store already must write, so that only what changed gets a new version (reads at an
// earlier valid time, or as of an earlier record time, show the design before the change) and
// the same file imported twice changes nothing.
//
// Entities are matched by id (bim::EntityIdOf: the building and the GlobalId). The building's
// own imported entities are the Building and the members whose ids EntityIdOf made; every
// other member (a robot, a camera placed by a designer) is left alone. An imported entity:
// - in the file, not stored: created;
// - in both, with another concept, label, shape or placement (the Building's, on the site):
//   updated (its attributes kept);
// - stored, no longer in the file: deleted, with the relations it is in ended.
// Relations from the import (source "ifc") are matched by (subject, relation, object): a
// relation of the file not holding at the revision's time is asserted from then; a stored one
// holding then that the file no longer has is ended then (retracted, and asserted again with its
// interval ending at the revision's time: history keeps the first). An attachment (a door's
// hinge) ends only with its child, deleted; one the file drops from an element it keeps, or
// adds to a stored element, is FAILED_PRECONDITION (attachments are not changed).
//
// Two meshes are the same shape when they have the same vertices and triangles, whatever the
// triangles' orientation, or the same vertices (to the micrometre, in any order) bounding the
// same volume with the same area: IFC++'s Carve may triangulate a face with openings
// differently from one run to the next, its coordinates differing in the last bits (the meshes
// compared are oriented outward). Two convex hulls are the same with the same points to the
// micrometre, and so are a mesh and a hull (a mesh of one run may fail the check in another, and
// the element get the hull of its points: the element did not change); boxes and the rest when
// they are equal.
#ifndef QSTRR_BIM_REVISION_H_
#define QSTRR_BIM_REVISION_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "bim/import_plan.h"
#include "ontology/instance.h"
#include "ontology/time.h"

namespace qstrr::bim {

// What the store holds of a building: the newest version of every member not deleted (the
// Building included), and every relation assertion of source "ifc" not retracted that names one
// of them.
struct StoredBuilding {
  std::vector<ontology::EntityVersion> entities;
  std::vector<ontology::RelationAssertion> relations;
};

struct Revision {
  struct Update {
    ontology::Entity entity;       // the new content
    int64_t expected_version = 0;  // the stored version it was computed from
    std::vector<std::string> changed;  // "concept_name", "label", "shape", "placement"
  };
  struct Deletion {
    std::string id;
    int64_t expected_version = 0;
  };
  std::vector<ontology::Entity> creates;
  std::vector<Update> updates;
  std::vector<Deletion> deletions;
  // Relations of the file not holding at the revision's time: to assert from then (without
  // ids; their valid intervals begin then).
  std::vector<ontology::RelationAssertion> asserts;
  // Relations holding then that the file no longer has: the stored assertions, to end then.
  std::vector<ontology::RelationAssertion> ends;

  bool empty() const {
    return creates.empty() && updates.empty() && deletions.empty() && asserts.empty() &&
           ends.empty();
  }
};

// The revision that makes building `building_id` as `stored` holds it what `plan` describes
// from `valid_time` on. FAILED_PRECONDITION when a stored imported entity's newest version, or
// a relation, begins after `valid_time` (a revision comes after the design it revises). A
// relation that begins at `valid_time` itself and is no longer in the file is retracted only
// (`ends` holds it with its interval unchanged).
absl::StatusOr<Revision> PlanRevision(const ImportPlan& plan, const StoredBuilding& stored,
                                      const std::string& building_id,
                                      ontology::TimeNs valid_time);

// Whether two shapes are the same as the revision compares them (above).
bool SameShape(const ontology::Shape& a, const ontology::Shape& b);

}  // namespace qstrr::bim

#endif  // QSTRR_BIM_REVISION_H_
