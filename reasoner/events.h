// Event derivation: the ontology's event types (a sequence of RCC-8 relations between a subject
// and an object, optionally restricted to concepts) matched against the states a pair passes
// through (transitions.h). onEnter (DC, EC, PO) happens at the instant its last state begins.
#ifndef QSTRR_REASONER_EVENTS_H_
#define QSTRR_REASONER_EVENTS_H_

#include <string>
#include <vector>

#include "ontology/ontology.h"
#include "reasoner/transitions.h"

namespace qstrr::reasoner {

struct DerivedEvent {
  std::string type;
  Instant time;
};

// The event types of `ontology` for a subject of concept `subject_concept` and an object of
// `object_concept` (an event type's concepts match their subconcepts; an unset one matches
// anything), with their sequences as relations. Types whose sequence names a relation that is
// not a base relation are skipped (Ontology::Build refuses them).
struct EventPattern {
  std::string type;
  std::vector<geometry::Rcc8> sequence;
};
std::vector<EventPattern> EventPatterns(const ontology::Ontology& ontology,
                                        const std::string& subject_concept,
                                        const std::string& object_concept);

// The recent states of a pair, oldest first, as long as the longest pattern needs.
class PairHistory {
 public:
  PairHistory() = default;
  explicit PairHistory(geometry::Rcc8 current) { states_.push_back(current); }
  // The states a pair passed through, oldest first (the pattern matching goes on from them).
  explicit PairHistory(std::vector<geometry::Rcc8> states) : states_(std::move(states)) {}

  bool empty() const { return states_.empty(); }
  geometry::Rcc8 current() const { return states_.back(); }
  const std::vector<geometry::Rcc8>& states() const { return states_; }

  // Appends the transitions' states; returns the events whose pattern the states end with at
  // each transition, in time order. \pre transitions start from current() (when not empty).
  std::vector<DerivedEvent> Advance(const std::vector<Transition>& transitions,
                                    const std::vector<EventPattern>& patterns);

 private:
  std::vector<geometry::Rcc8> states_;
};

}  // namespace qstrr::reasoner

#endif  // QSTRR_REASONER_EVENTS_H_
