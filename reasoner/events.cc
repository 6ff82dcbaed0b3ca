#include "reasoner/events.h"

#include <algorithm>

namespace qstrr::reasoner {

std::vector<EventPattern> EventPatterns(const ontology::Ontology& ontology,
                                        const std::string& subject_concept,
                                        const std::string& object_concept) {
  std::vector<EventPattern> out;
  for (const ontology::EventType& e : ontology.event_types()) {
    if (!e.subject_concept.empty() && !ontology.IsA(subject_concept, e.subject_concept)) continue;
    if (!e.object_concept.empty() && !ontology.IsA(object_concept, e.object_concept)) continue;
    EventPattern p{e.name, {}};
    bool ok = !e.sequence.empty();
    for (const std::string& name : e.sequence) {
      std::optional<geometry::Rcc8> r = geometry::Rcc8FromName(name);
      if (!r) {
        ok = false;
        break;
      }
      p.sequence.push_back(*r);
    }
    if (ok) out.push_back(std::move(p));
  }
  return out;
}

std::vector<DerivedEvent> PairHistory::Advance(const std::vector<Transition>& transitions,
                                               const std::vector<EventPattern>& patterns) {
  std::size_t longest = 1;
  for (const EventPattern& p : patterns) longest = std::max(longest, p.sequence.size());
  std::vector<DerivedEvent> events;
  for (const Transition& t : transitions) {
    if (states_.empty()) states_.push_back(t.from);
    states_.push_back(t.to);
    for (const EventPattern& p : patterns) {
      const std::size_t k = p.sequence.size();
      if (k < 2 || states_.size() < k) continue;  // a pattern needs a change to happen
      if (std::equal(p.sequence.begin(), p.sequence.end(), states_.end() - k)) {
        events.push_back({p.type, t.time});
      }
    }
    if (states_.size() > longest) states_.erase(states_.begin(), states_.end() - longest);
  }
  return events;
}

}  // namespace qstrr::reasoner
