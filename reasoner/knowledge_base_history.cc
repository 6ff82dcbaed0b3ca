// The knowledge base's queries of relations over time (knowledge_base.h): the entities in a
// relation to an entity during a window, with Allen's interval relations.
#include <algorithm>
#include <map>

#include "absl/container/flat_hash_set.h"
#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "ontology/validate.h"
#include "reasoner/knowledge_base.h"
#include "reasoner/algebra/rcc8_algebra.h"

namespace qstrr::reasoner {

using ontology::TimeNs;

namespace {

bool Holds(KnowledgeBase::Allen allen, TimeNs s0, TimeNs s1, TimeNs w0, TimeNs w1) {
  using A = KnowledgeBase::Allen;
  switch (allen) {
    case A::kIntersects:
      return s0 < w1 && w0 < s1;
    case A::kBefore:
      return s1 < w0;
    case A::kMeets:
      return s1 == w0;
    case A::kOverlaps:
      return s0 < w0 && w0 < s1 && s1 < w1;
    case A::kStarts:
      return s0 == w0 && s1 < w1;
    case A::kDuring:
      return w0 < s0 && s1 < w1;
    case A::kFinishes:
      return s1 == w1 && w0 < s0;
    case A::kEquals:
      return s0 == w0 && s1 == w1;
    case A::kFinishedBy:
      return s1 == w1 && s0 < w0;
    case A::kContains:
      return s0 < w0 && w1 < s1;
    case A::kStartedBy:
      return s0 == w0 && w1 < s1;
    case A::kOverlappedBy:
      return w0 < s0 && s0 < w1 && w1 < s1;
    case A::kMetBy:
      return w1 == s0;
    case A::kAfter:
      return w1 < s0;
  }
  return false;
}

}  // namespace

absl::StatusOr<std::vector<KnowledgeBase::RelatedSpan>> KnowledgeBase::ListRelatedOverTime(
    const std::string& entity, const std::string& relation, const std::string& concept_name,
    ontology::Interval window, Allen allen, ontology::ReadOptions read) {
  if (auto s = ontology::ValidateId(entity); !s.ok()) {
    return absl::Status(s.code(), absl::StrCat("entity_id: ", s.message()));
  }
  if (window.end && *window.end < window.begin) {
    return absl::InvalidArgumentError("window: end precedes begin");
  }
  Rcc8Set allowed;
  {
    absl::ReaderMutexLock lock(&mutex_);
    auto named = NamedRcc8Set(current_, relation);
    if (!named.ok()) {
      return absl::InvalidArgumentError(absl::StrCat("relation: ", named.status().message()));
    }
    allowed = *named;
  }
  std::optional<absl::flat_hash_set<std::string>> of_concept;
  if (!concept_name.empty()) {
    auto ids = EntityIds(concept_name, ontology::kTimeMax, read);
    if (!ids.ok()) return ids.status();
    of_concept.emplace(ids->begin(), ids->end());
  }
  auto changes = store_->RelationChangesOf(entity, ontology::kTimeMax, read);
  if (!changes.ok()) return changes.status();
  // Per partner, in time order: x's relation to the entity from each change on.
  std::map<std::string, std::vector<std::pair<TimeNs, geometry::Rcc8>>> by_partner;
  for (const ontology::RelationChange& c : *changes) {
    std::optional<geometry::Rcc8> r = geometry::Rcc8FromName(c.relation);
    if (!r) return absl::InternalError(absl::StrCat("stored relation '", c.relation, "'"));
    const bool subject_is_entity = c.subject == entity;
    const std::string& other = subject_is_entity ? c.object : c.subject;
    if (of_concept && !of_concept->contains(other)) continue;
    by_partner[other].push_back({c.valid_time, subject_is_entity ? geometry::Converse(*r) : *r});
  }
  std::vector<RelatedSpan> out;
  const TimeNs w0 = window.begin, w1 = window.EndOrMax();
  for (const auto& [other, states] : by_partner) {
    std::optional<RelatedSpan> open;
    auto finish = [&](TimeNs until) {
      if (!open) return;
      open->valid.end = until == ontology::kTimeMax ? std::nullopt : std::optional(until);
      if (open->valid.begin < until && Holds(allen, open->valid.begin, until, w0, w1)) {
        out.push_back(*std::move(open));
      }
      open.reset();
    };
    for (std::size_t i = 0; i < states.size(); ++i) {
      const auto& [t, r] = states[i];
      if (allowed.contains(r)) {
        if (!open) open = RelatedSpan{other, {}, {t, std::nullopt}};
        if (std::find(open->relations.begin(), open->relations.end(), r) == open->relations.end()) {
          // A state that held for an instant only (the next change at the same time) is not
          // part of the span's relations.
          if (i + 1 == states.size() || states[i + 1].first > t) open->relations.push_back(r);
        }
      } else {
        finish(t);
      }
    }
    finish(ontology::kTimeMax);
  }
  std::erase_if(out, [](const RelatedSpan& s) { return s.relations.empty(); });
  std::sort(out.begin(), out.end(), [](const RelatedSpan& a, const RelatedSpan& b) {
    return std::tie(a.valid.begin, a.entity_id) < std::tie(b.valid.begin, b.entity_id);
  });
  for (RelatedSpan& s : out) std::sort(s.relations.begin(), s.relations.end());
  return out;
}

}  // namespace qstrr::reasoner
