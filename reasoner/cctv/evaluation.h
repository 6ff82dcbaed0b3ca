// The CCTV evaluation (../shared/DESIGN.md, "Over time"; issue 15): when the cameras' range
// spaces see an entity of the knowledge base as it moves, and when none does. A module of its
// own beside the engine: it reads the knowledge base through its public interface (entities,
// their versions and buildings, motions) and computes with reasoner/cctv/coverage.h.
//
// Thread safety: as the knowledge base's reads (safe to call concurrently).
#ifndef QSTRR_REASONER_CCTV_EVALUATION_H_
#define QSTRR_REASONER_CCTV_EVALUATION_H_

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "ontology/time.h"
#include "reasoner/cctv/dori.h"
#include "reasoner/knowledge_base.h"

namespace qstrr::reasoner::cctv {

struct CoverageReport {
  std::vector<std::pair<std::string, std::vector<ontology::Interval>>> visible;
  std::vector<ontology::Interval> blind;
  std::vector<ontology::Interval> in_area;  // with an area: when the subject is in it
};

class CoverageEvaluator {
 public:
  // `kb` is borrowed and must outlive the evaluator.
  explicit CoverageEvaluator(KnowledgeBase* kb) : kb_(kb) {}

  // The CCTV evaluation over [begin, end): the spans in which the subject's interior overlaps
  // each range space (`range_spaces`; every entity of concept RangeSpace and its subconcepts
  // of the subject's building when empty; INVALID_ARGUMENT for one of a building the subject is
  // not in during the window), and the blind spots, when it overlaps none (coverage.h; to
  // within 1 ms). A subject that moves to another building during the window is seen, in each
  // stretch of it, by the range spaces of the building it is in then. Motions are the
  // entities' pose samples (static without samples). With `area` (an entity's id: the garage,
  // a storey), blind spots only while the subject is in it; INVALID_ARGUMENT for an area of a
  // building the subject is not in during the window. With `level`, each range space is the
  // camera's zone at that DORI level (dori.h; a camera that reaches it nowhere sees nothing);
  // INVALID_ARGUMENT for one that is not a frustum with its sensor's resolution. With
  // `occlusion`, each camera's view is what its optical centre sees past the opaque entities of
  // its building (their concepts' `opaque`; where they are at the end of each stretch:
  // geometry::VisibleVolume); INVALID_ARGUMENT for a range space that is not a camera's frustum
  // or that moves. NOT_FOUND for an unknown id,
  // INVALID_ARGUMENT for an empty window or an entity without a shape, or a subject that has no
  // pose in the window.
  absl::StatusOr<CoverageReport> Evaluate(const std::string& subject,
                                          const std::vector<std::string>& range_spaces,
                                          ontology::TimeNs begin, ontology::TimeNs end,
                                          ontology::ReadOptions read,
                                          const std::string& area = {},
                                          std::optional<DoriLevel> level = std::nullopt,
                                          bool occlusion = false);

 private:
  KnowledgeBase* const kb_;
};

}  // namespace qstrr::reasoner::cctv

#endif  // QSTRR_REASONER_CCTV_EVALUATION_H_
