#include "reasoner/knowledge_base.h"

#include <algorithm>
#include <random>
#include <utility>

#include "absl/container/flat_hash_map.h"
#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "geometry/pose.h"
#include "ontology/ontology_format.h"
#include "ontology/validate.h"
#include "reasoner/shape_solid.h"

namespace qstrr::reasoner {

using ontology::EntityVersion;
using ontology::FormatTime;
using ontology::kTimeMax;
using ontology::Ontology;
using ontology::OntologyChange;
using ontology::TimeNs;

namespace {

absl::Status Prefixed(absl::string_view prefix, const absl::Status& s) {
  return absl::Status(s.code(), absl::StrCat(prefix, s.message()));
}

// Applies one stored definition line to `ontology`.
absl::Status ApplyDefinition(Ontology& ontology, const std::string& line,
                             const std::string& where) {
  auto defs = ontology::ParseOntologyText(line, where);
  if (!defs.ok()) return defs.status();
  for (auto& c : defs->concepts) {
    if (auto s = ontology.AddConcept(std::move(c)); !s.ok()) return s;
  }
  for (auto& r : defs->relation_types) {
    if (auto s = ontology.AddRelationType(std::move(r)); !s.ok()) return s;
  }
  for (auto& e : defs->event_types) {
    if (auto s = ontology.AddEventType(std::move(e)); !s.ok()) return s;
  }
  return absl::OkStatus();
}

absl::StatusOr<Ontology> Replay(const ontology::Definitions& base,
                                const std::vector<OntologyChange>& changes) {
  auto ontology = Ontology::Build(base);
  if (!ontology.ok()) return ontology.status();
  for (const OntologyChange& change : changes) {
    std::string where = absl::StrCat("stored ontology change ", change.version);
    if (auto s = ApplyDefinition(*ontology, change.definition, where); !s.ok()) {
      return absl::FailedPreconditionError(
          absl::StrCat("the ontology extension recorded as version ", change.version, " (",
                       change.definition, ") no longer fits the ontology file: ", s.message()));
    }
    ontology->set_version(change.version);
  }
  return ontology;
}

absl::Status CheckEntityContent(const Ontology& ontology, const ontology::Entity& e,
                                EntityFields fields) {
  if (fields.concept_name) {
    if (e.concept_name.empty()) return absl::InvalidArgumentError("entity.concept_name is empty");
    if (ontology.FindConcept(e.concept_name) == nullptr) {
      return absl::InvalidArgumentError(
          absl::StrCat("entity.concept_name: unknown concept '", e.concept_name, "'"));
    }
  }
  if (fields.label && e.label.size() > 1024) {
    return absl::InvalidArgumentError("entity.label is longer than 1024 bytes");
  }
  if (fields.attributes) {
    if (auto s = ontology::ValidateAttributes(e.attributes); !s.ok()) {
      return Prefixed("entity.attributes: ", s);
    }
  }
  if (fields.shape) {
    if (auto s = ontology::ValidateShape(e.shape); !s.ok()) return Prefixed("entity.shape: ", s);
  }
  return absl::OkStatus();
}

// Only a Building has a placement on the site (its frame), a valid pose (normalised here);
// `concept_name` is the entity's.
absl::Status CheckPlacement(const Ontology& ontology, ontology::Entity* entity,
                            const std::string& concept_name) {
  const ontology::Entity& e = *entity;
  if (!e.placement) return absl::OkStatus();
  if (auto s = ontology::ValidatePose(*entity->placement); !s.ok()) {
    return Prefixed("entity.placement: ", s);
  }
  if (ontology.IsA(concept_name, ontology::kBuildingConcept)) return absl::OkStatus();
  return absl::InvalidArgumentError(absl::StrCat(
      "entity.placement: only a ", ontology::kBuildingConcept, " has a placement on the site ('",
      e.id, "' is a ", concept_name, "): the others are placed in their building's frame"));
}

// The building an entity names: a valid id, and none for a Building (its own scope).
absl::Status CheckBuildingId(const Ontology& ontology, const ontology::Entity& e) {
  if (e.building_id.empty()) return absl::OkStatus();
  if (auto s = ontology::ValidateId(e.building_id); !s.ok()) {
    return Prefixed("entity.building_id: ", s);
  }
  if (ontology.IsA(e.concept_name, ontology::kBuildingConcept)) {
    return absl::InvalidArgumentError(
        absl::StrCat("entity.building_id: a ", e.concept_name, " is its own building (its scope); "
                     "leave building_id empty, not '", e.building_id, "'"));
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<std::unique_ptr<KnowledgeBase>> KnowledgeBase::Open(ontology::Definitions base,
                                                                   ontology::Store* store,
                                                                   KnowledgeBaseOptions options) {
  auto changes = store->ListOntologyChanges({});
  if (!changes.ok()) return changes.status();
  auto current = Replay(base, *changes);
  if (!current.ok()) return current.status();
  std::unique_ptr<KnowledgeBase> kb(new KnowledgeBase(std::move(base), *std::move(current), store));
  kb->options_ = options;
  auto latest = store->LatestEventSeq();
  if (!latest.ok()) return latest.status();
  kb->events_ = std::make_unique<EventHub>(*latest, options.watchers);
  absl::MutexLock lock(&kb->monitor_mutex_);
  if (auto s = kb->LoadMonitor(); !s.ok()) {
    return absl::Status(s.code(), absl::StrCat("loading the monitor: ", s.message()));
  }
  // A long replay is not repeated on the next open.
  if (kb->updates_since_checkpoint_ >= kb->options_.checkpoint_every) {
    if (auto s = kb->CheckpointNow(); !s.ok()) {
      return absl::Status(s.code(), absl::StrCat("writing the monitor's checkpoint: ", s.message()));
    }
  }
  return kb;
}

absl::StatusOr<Ontology> KnowledgeBase::GetOntology(ontology::ReadOptions read) const {
  if (read.as_of == kTimeMax) {
    absl::ReaderMutexLock lock(&mutex_);
    return current_;
  }
  auto changes = store_->ListOntologyChanges(read);
  if (!changes.ok()) return changes.status();
  return Replay(base_, *changes);
}

template <typename Def>
absl::Status KnowledgeBase::CheckNew(absl::string_view kind, const std::string& name,
                                     const Def* (Ontology::*find)(absl::string_view) const) const {
  absl::ReaderMutexLock lock(&mutex_);
  const Def* existing = (current_.*find)(name);
  if (existing == nullptr) return absl::OkStatus();
  return absl::AlreadyExistsError(absl::StrCat(kind, " '", name, "' already exists (defined at ",
                                               existing->location.ToString(), ")"));
}

std::optional<ontology::QualitativeType> KnowledgeBase::QualitativeTypeOf(
    const std::string& concept_name) const {
  absl::ReaderMutexLock lock(&mutex_);
  const ontology::Concept* c = current_.FindConcept(concept_name);
  if (c == nullptr) return std::nullopt;
  return c->qualitative_type;
}

absl::StatusOr<OntologyChange> KnowledgeBase::Extend(
    const std::string& definition, const std::function<absl::Status(Ontology&)>& add) {
  absl::MutexLock lock(&mutex_);
  Ontology next = current_;
  if (auto s = add(next); !s.ok()) return s;
  auto change = store_->AppendOntologyChange(definition);
  if (!change.ok()) return change.status();
  next.set_version(change->version);
  current_ = std::move(next);
  return change;
}

absl::StatusOr<OntologyChange> KnowledgeBase::AddConcept(ontology::Concept c) {
  c.location = {};
  if (auto s = CheckNew("concept", c.name, &Ontology::FindConcept); !s.ok()) return s;
  std::string line = ontology::FormatConcept(c);
  return Extend(line, [&](Ontology& o) { return o.AddConcept(c); });
}

absl::StatusOr<OntologyChange> KnowledgeBase::AddRelationType(ontology::RelationType r) {
  r.location = {};
  if (auto s = CheckNew("relation type", r.name, &Ontology::FindRelationType); !s.ok()) return s;
  std::string line = ontology::FormatRelationType(r);
  return Extend(line, [&](Ontology& o) { return o.AddRelationType(r); });
}

absl::StatusOr<OntologyChange> KnowledgeBase::AddEventType(ontology::EventType e) {
  e.location = {};
  if (auto s = CheckNew("event type", e.name, &Ontology::FindEventType); !s.ok()) return s;
  std::string line = ontology::FormatEventType(e);
  return Extend(line, [&](Ontology& o) { return o.AddEventType(e); });
}

absl::Status KnowledgeBase::CheckWholeEntity(ontology::Entity* entity) const {
  {
    absl::ReaderMutexLock lock(&mutex_);
    if (auto s = CheckEntityContent(current_, *entity, EntityFields::All()); !s.ok()) return s;
    if (auto s = CheckBuildingId(current_, *entity); !s.ok()) return s;
    if (auto s = CheckPlacement(current_, entity, entity->concept_name); !s.ok()) return s;
  }
  if (auto s = ValidateAndRepairShape(&entity->shape, &entity->attributes); !s.ok()) {
    return Prefixed("entity.shape.", s);
  }
  return absl::OkStatus();
}

absl::Status KnowledgeBase::PrepareNewEntity(ontology::Entity* entity) const {
  if (auto s = CheckWholeEntity(entity); !s.ok()) return s;
  if (entity->id.empty()) {
    entity->id = ontology::GenerateId(entity->concept_name);
  } else if (auto s = ontology::ValidateId(entity->id); !s.ok()) {
    return Prefixed("entity.id: ", s);
  }
  return absl::OkStatus();
}

std::string KnowledgeBase::ScopeOf(const ontology::Entity& e) const {
  absl::ReaderMutexLock lock(&mutex_);
  return ScopeOfLocked(e);
}

std::string KnowledgeBase::ScopeOfLocked(const ontology::Entity& e) const {
  if (!e.building_id.empty()) return e.building_id;
  return current_.IsA(e.concept_name, ontology::kBuildingConcept) ? e.id : std::string();
}

absl::Status KnowledgeBase::CheckBuildingsAreBuildings(
    const std::vector<ontology::Entity>& entities, TimeNs valid_from) const {
  absl::flat_hash_map<absl::string_view, const ontology::Entity*> in_batch;
  for (const ontology::Entity& e : entities) in_batch[e.id] = &e;
  absl::flat_hash_map<std::string, std::string> concept_of;  // of the buildings in the store
  for (std::size_t i = 0; i < entities.size(); ++i) {
    const std::string& b = entities[i].building_id;
    if (b.empty()) continue;
    std::string concept_name;
    if (auto it = in_batch.find(b); it != in_batch.end()) {
      concept_name = it->second->concept_name;
    } else if (auto c = concept_of.find(b); c != concept_of.end()) {
      concept_name = c->second;
    } else {
      auto v = store_->GetEntity(b, valid_from, {});
      if (!v.ok()) continue;  // the store's check in the write says what is missing
      concept_name = concept_of[b] = v->entity.concept_name;
    }
    absl::ReaderMutexLock lock(&mutex_);
    if (!current_.IsA(concept_name, ontology::kBuildingConcept)) {
      return absl::InvalidArgumentError(absl::StrCat(
          entities.size() > 1 ? absl::StrCat("entities[", i, "].") : std::string("entity."),
          "building_id: '", b, "' is a ", concept_name, ", not a ", ontology::kBuildingConcept));
    }
  }
  return absl::OkStatus();
}

absl::Status KnowledgeBase::CheckWithinOneBuilding(
    const std::vector<ontology::RelationAssertion>& relations,
    const std::vector<ontology::Entity>& batch) const {
  if (relations.empty()) return absl::OkStatus();
  absl::flat_hash_map<std::string, std::pair<std::string, bool>> known;  // scope, is a Building
  for (const ontology::Entity& e : batch) {
    if (e.id.empty()) continue;
    absl::ReaderMutexLock lock(&mutex_);
    known[e.id] = {ScopeOfLocked(e), current_.IsA(e.concept_name, ontology::kBuildingConcept)};
  }
  // A stored entity's scope at valid time t (it may have moved between buildings).
  absl::flat_hash_map<std::pair<std::string, TimeNs>, std::pair<std::string, bool>> stored;
  auto scope_of = [&](const std::string& id,
                      TimeNs t) -> std::optional<std::pair<std::string, bool>> {
    if (auto it = known.find(id); it != known.end()) return it->second;
    if (auto it = stored.find({id, t}); it != stored.end()) return it->second;
    auto v = store_->GetEntity(id, t, {});
    if (!v.ok() || v->deleted) return std::nullopt;  // the store's write says what is missing
    absl::ReaderMutexLock lock(&mutex_);
    return stored[{id, t}] = {ScopeOfLocked(v->entity),
                              current_.IsA(v->entity.concept_name, ontology::kBuildingConcept)};
  };
  auto name = [](const std::string& scope) {
    return scope.empty() ? std::string("the default building")
                         : absl::StrCat("building '", scope, "'");
  };
  for (std::size_t i = 0; i < relations.size(); ++i) {
    const ontology::RelationAssertion& a = relations[i];
    // At its beginning and at its end (its last instant; the latest versions for one that
    // holds on): an entity that moved between buildings in between is in two.
    const TimeNs last = a.valid.end ? *a.valid.end - 1 : ontology::kTimeMax;
    for (const TimeNs t : {a.valid.begin, last}) {
      const auto s = scope_of(a.subject_id, t);
      const auto o = scope_of(a.object_id, t);
      if (!s || !o || s->first == o->first) continue;
      if (s->second && o->second) continue;  // two buildings, related on their site
      return absl::FailedPreconditionError(absl::StrCat(
          relations.size() > 1 || !batch.empty() ? absl::StrCat("relations[", i, "]: ")
                                                 : std::string(),
          "'", a.subject_id, "' belongs to ", name(s->first), " and '", a.object_id, "' to ",
          name(o->first), t == last && last != a.valid.begin ? " at its end" : "",
          ": relations hold between entities of one building (or between two buildings)"));
    }
  }
  return absl::OkStatus();
}

absl::StatusOr<EntityVersion> KnowledgeBase::CreateEntity(ontology::Entity entity,
                                                          TimeNs valid_from) {
  if (auto s = PrepareNewEntity(&entity); !s.ok()) return s;
  if (auto s = CheckBuildingsAreBuildings({entity}, valid_from); !s.ok()) return s;
  auto created = store_->CreateEntity(entity, valid_from);
  if (created.ok()) MonitorEntity(*created);
  return created;
}

absl::StatusOr<ontology::ChangeSetResult> KnowledgeBase::CreateEntitiesAndRelations(
    std::vector<ontology::Entity> entities, TimeNs valid_from,
    std::vector<ontology::RelationAssertion> relations) {
  ontology::ChangeSet set;
  set.valid_from = valid_from;
  set.entities.reserve(entities.size());
  for (ontology::Entity& e : entities) {
    set.entities.push_back({ontology::EntityChange::Kind::kCreate, std::move(e)});
  }
  set.relations = std::move(relations);
  return ApplyChanges(std::move(set));
}

absl::Status KnowledgeBase::PrepareUpdate(ontology::Entity* entity, TimeNs valid_from) const {
  if (auto s = ontology::ValidateId(entity->id); !s.ok()) return Prefixed("entity.id: ", s);
  if (auto s = CheckWholeEntity(entity); !s.ok()) return s;
  return CheckStaysInScope(entity->id, entity->concept_name, valid_from, nullptr);
}

absl::Status KnowledgeBase::CheckStaysInScope(const std::string& id,
                                              const std::string& concept_name, TimeNs valid_from,
                                              std::string* checked_concept) const {
  auto before = store_->GetEntity(id, valid_from, {});
  if (!before.ok() || before->deleted) return absl::OkStatus();  // the store says what is wrong
  absl::ReaderMutexLock lock(&mutex_);
  const bool was = current_.IsA(before->entity.concept_name, ontology::kBuildingConcept);
  if (was != current_.IsA(concept_name, ontology::kBuildingConcept)) {
    return absl::FailedPreconditionError(absl::StrCat(
        "entity.concept_name: '", id, "' is a ", before->entity.concept_name,
        "; it cannot become a ", concept_name,
        " (a building is a scope from its creation: create another)"));
  }
  if (checked_concept != nullptr) *checked_concept = before->entity.concept_name;
  return absl::OkStatus();
}

absl::StatusOr<ontology::ChangeSetResult> KnowledgeBase::ApplyChanges(ontology::ChangeSet set) {
  using Kind = ontology::EntityChange::Kind;
  // What the building checks read of each entity, without its shape: in the set's order (a
  // deletion names none) for CheckBuildingsAreBuildings, the created ones for
  // CheckWithinOneBuilding (an updated one's scope is the stored one: a revision does not move
  // entities, and the store refuses an update that names another building); and the created
  // ones whole, by id, for the attachments.
  std::vector<ontology::Entity> named(set.entities.size()), created;
  absl::flat_hash_map<std::string, const ontology::Entity*> created_by_id;
  for (std::size_t i = 0; i < set.entities.size(); ++i) {
    ontology::EntityChange& c = set.entities[i];
    absl::Status s;
    switch (c.kind) {
      case Kind::kCreate:
        s = PrepareNewEntity(&c.entity);
        created_by_id[c.entity.id] = &c.entity;
        break;
      case Kind::kUpdate:
        s = PrepareUpdate(&c.entity, set.valid_from);
        break;
      case Kind::kDelete:
        s = ontology::ValidateId(c.entity.id);
        if (!s.ok()) s = Prefixed("entity.id: ", s);
        break;
    }
    if (c.expected_version < 0) {
      s = absl::InvalidArgumentError(
          absl::StrCat("expected_version: ", c.expected_version, " is negative"));
    }
    if (!s.ok()) return Prefixed(absl::StrCat("entities[", i, "]: "), s);
    if (c.kind == Kind::kDelete) continue;
    named[i].id = c.entity.id;
    named[i].concept_name = c.entity.concept_name;
    named[i].building_id = c.entity.building_id;
    if (c.kind == Kind::kCreate) created.push_back(named[i]);
  }
  for (std::size_t i = 0; i < set.retractions.size(); ++i) {
    if (auto s = CheckRetractable(set.retractions[i]); !s.ok()) {
      return Prefixed(absl::StrCat("retractions[", i, "]: "), s);
    }
  }
  // Attachments may attach the entities the set creates (doors on their walls, as an import
  // makes them); each kept with its joint's kind, to be followed once written.
  absl::flat_hash_map<std::string, std::string> parent_of;
  std::vector<std::pair<std::size_t, geometry::Joint::Kind>> attachments;
  for (std::size_t i = 0; i < set.relations.size(); ++i) {
    auto kind = PrepareAssertion(&set.relations[i]);
    if (!kind.ok()) return Prefixed(absl::StrCat("relations[", i, "]: "), kind.status());
    if (!*kind) continue;
    if (auto s = PrepareBatchAttachment(set.relations[i], **kind, created_by_id, &parent_of);
        !s.ok()) {
      return Prefixed(absl::StrCat("relations[", i, "]: "), s);
    }
    attachments.emplace_back(i, **kind);
  }
  if (auto s = CheckBuildingsAreBuildings(named, set.valid_from); !s.ok()) return s;
  if (auto s = CheckWithinOneBuilding(set.relations, created); !s.ok()) return s;
  auto done = store_->ApplyChanges(set);
  if (done.ok()) {
    {
      // Known before the monitor takes the entities: adding the child (or its parent) attaches
      // them there (ApplyEntity).
      absl::MutexLock lock(&attachments_mutex_);
      for (const auto& [i, kind] : attachments) {
        const ontology::RelationAssertion& a = done->relations[i];
        attachments_[a.subject_id] = {a.id, a.subject_id,   a.object_id,      *a.attachment,
                                      kind, a.valid.begin, done->record_time};
      }
    }
    for (const EntityVersion& v : done->entities) {
      if (v.deleted) {
        ForgetEntity(v.entity.id);
      } else {
        MonitorEntity(v);
      }
    }
  }
  return done;
}

absl::StatusOr<EntityVersion> KnowledgeBase::UpdateEntity(ontology::Entity entity,
                                                          EntityFields fields, TimeNs valid_from) {
  if (auto s = ontology::ValidateId(entity.id); !s.ok()) return Prefixed("entity.id: ", s);
  {
    absl::ReaderMutexLock lock(&mutex_);
    if (auto s = CheckEntityContent(current_, entity, fields); !s.ok()) return s;
  }
  if (fields.shape) {
    // Mass properties are filled only when the attributes are written together with the shape.
    if (auto s =
            ValidateAndRepairShape(&entity.shape, fields.attributes ? &entity.attributes : nullptr);
        !s.ok()) {
      return Prefixed("entity.shape.", s);
    }
  }
  // No entity becomes a Building or stops being one. Checked here, not in the store's callback:
  // that runs on the store's writer thread, which must not wait for mutex_ (Extend holds it
  // while it waits for the writer). The callback only checks the concept is still the one.
  std::string checked_concept;
  if (fields.concept_name) {
    if (auto s = CheckStaysInScope(entity.id, entity.concept_name, valid_from, &checked_concept);
        !s.ok()) {
      return s;
    }
  }
  if (fields.building) {
    {
      absl::ReaderMutexLock lock(&mutex_);
      if (auto s = CheckBuildingId(current_, entity); !s.ok()) return s;
    }
    // A new building: the entity moves there at the valid time.
    const TimeNs at = valid_from == ontology::kTimeMax ? ontology::Now() : valid_from;
    auto before = store_->GetEntity(entity.id, at, {});
    if (before.ok() && !before->deleted && before->entity.building_id != entity.building_id) {
      return MoveEntity(std::move(entity), fields, at, *before, checked_concept);
    }
  }
  if (fields.placement && entity.placement) {
    // Whether it is a Building does not change (above), so its concept now tells.
    std::string concept_name = entity.concept_name;
    if (!fields.concept_name) {
      auto before = store_->GetEntity(entity.id, valid_from, {});
      if (before.ok()) concept_name = before->entity.concept_name;  // else the store says why
    }
    if (!concept_name.empty()) {
      absl::ReaderMutexLock lock(&mutex_);
      if (auto s = CheckPlacement(current_, &entity, concept_name); !s.ok()) return s;
    }
  }
  auto updated = store_->UpdateEntity(entity.id, valid_from, [&](ontology::Entity& e) {
    if (!checked_concept.empty() && e.concept_name != checked_concept) {
      return absl::AbortedError(absl::StrCat("entity '", entity.id,
                                             "' changed its concept meanwhile; retry the update"));
    }
    if (fields.concept_name) e.concept_name = entity.concept_name;
    if (fields.label) e.label = entity.label;
    if (fields.attributes) e.attributes = entity.attributes;
    if (fields.shape) e.shape = entity.shape;
    if (fields.placement) e.placement = entity.placement;
    if (fields.building) e.building_id = entity.building_id;  // the same (else MoveEntity)
    return absl::OkStatus();
  });
  // A new shape; with occlusion, also a concept or attributes that may make it opaque or not.
  if (updated.ok() &&
      (fields.shape || (options_.occlusion && (fields.concept_name || fields.attributes)))) {
    MonitorEntity(*updated);
  }
  return updated;
}

absl::StatusOr<EntityVersion> KnowledgeBase::MoveEntity(ontology::Entity entity,
                                                        EntityFields fields, TimeNs valid_from,
                                                        const EntityVersion& before,
                                                        const std::string& checked_concept) {
  const std::string& id = entity.id;
  const std::string to = entity.building_id;
  auto name = [](const std::string& b) {
    return b.empty() ? std::string("the default building") : absl::StrCat("building '", b, "'");
  };
  const std::string where = absl::StrCat("entity '", id, "' cannot move from ",
                                         name(before.entity.building_id), " to ", name(to),
                                         " at ", FormatTime(valid_from), ": ");
  ontology::Entity after = before.entity;
  if (fields.concept_name) after.concept_name = entity.concept_name;
  after.building_id = to;
  {
    absl::ReaderMutexLock lock(&mutex_);
    if (current_.IsA(after.concept_name, ontology::kBuildingConcept)) {
      return absl::FailedPreconditionError(
          absl::StrCat(where, "it is a ", after.concept_name,
                       ", its own scope: it belongs to no other building"));
    }
  }
  // The building it enters, there then (the store checks it again in the write).
  if (!to.empty()) {
    if (auto b = store_->GetEntity(to, kTimeMax, {}); absl::IsNotFound(b.status())) {
      return absl::NotFoundError(absl::StrCat("entity.building_id: no building '", to, "'"));
    }
    if (auto b = store_->GetEntity(to, valid_from, {}); !b.ok() || b->deleted) {
      return absl::FailedPreconditionError(
          absl::StrCat("entity.building_id: building '", to, "' does not exist at ",
                       FormatTime(valid_from), " (entity '", id, "')"));
    }
  }
  if (auto s = CheckBuildingsAreBuildings({after}, valid_from); !s.ok()) return s;
  // What moves with it is not followed across buildings: attachments hold within one.
  if (std::optional<AttachmentInfo> a = AttachmentOf(id, {})) {
    return absl::FailedPreconditionError(absl::StrCat(
        where, "it is attached to '", a->parent, "' (relation '", a->assertion_id,
        "'); retract the attachment first"));
  }
  {
    absl::MutexLock lock(&attachments_mutex_);
    for (const auto& [child, a] : attachments_) {
      if (a.parent != id) continue;
      return absl::FailedPreconditionError(absl::StrCat(
          where, "'", child, "' is attached to it (relation '", a.assertion_id,
          "'); retract the attachment first"));
    }
  }
  // Asserted relations hold within one building: none with another building's entity may
  // hold after the move.
  ontology::RelationQuery query;
  query.entity_id = id;
  query.window = {valid_from, std::nullopt};
  query.limit = 1000;
  while (true) {
    auto page = store_->ListRelations(query);
    if (!page.ok()) return page.status();
    for (const ontology::RelationAssertion& a : page->assertions) {
      if (a.retracted_at || !a.valid.Overlaps({valid_from + 1, std::nullopt})) continue;
      const std::string& other = a.subject_id == id ? a.object_id : a.subject_id;
      auto o = store_->GetEntity(other, std::max(valid_from, a.valid.begin), {});
      if (!o.ok() || o->deleted) continue;
      if (ScopeOf(o->entity) == to) continue;
      return absl::FailedPreconditionError(absl::StrCat(
          where, "its relation '", a.id, "' (", a.subject_id, " ", a.relation, " ", a.object_id,
          ") holds ", a.valid.end ? absl::StrCat("until ", FormatTime(*a.valid.end)) : "on",
          ", and '", other, "' belongs to ", name(o->entity.building_id),
          " (relations hold within one building): end it at ", FormatTime(valid_from),
          " first"));
    }
    if (page->next_after_id.empty()) break;
    query.after_id = page->next_after_id;
  }

  MonitorLock lock(this);
  ontology::DerivedFacts derived;
  bool moved = false;
  bool reshaped = false;  // the monitor has the new shape
  if (options_.monitor && monitor_->Contains(id)) {
    if (valid_from < monitor_->horizon()) {
      Log("monitor: a building change reaches before the correction window: replaying the "
          "history");
      if (auto s = LoadMonitor(/*from_history=*/true); !s.ok()) return s;
    }
    auto history = store_->EntityHistory(id, {});
    if (!history.ok()) return history.status();
    if (fields.shape) {
      // In the frame of the building it enters: the pairs there meet it with this shape.
      auto solid = ToSolid(entity.shape);
      if (!solid.ok()) return Prefixed("entity.shape: ", solid.status());
      if (*solid) {
        if (auto s = monitor_->UpdateSolid(id, **std::move(solid)); !s.ok()) return s;
        reshaped = true;
      }
    }
    EntityVersion written{after, valid_from, {}, false};
    const auto scopes = ScopesOverTime(*history, &written);
    absl::ReaderMutexLock ontology(&mutex_);
    auto update = monitor_->SetScopes(id, scopes);
    if (!update.ok()) return update.status();
    moved = true;
    went_back_ = update->went_back;
    AddDerived(*update, &derived);
  }
  std::optional<EntityVersion> version;
  auto record_time = Commit(moved || reshaped, &derived, [&]() -> absl::StatusOr<TimeNs> {
    auto v = store_->UpdateEntity(
        id, valid_from,
        [&](ontology::Entity& e) {
          if (!checked_concept.empty() && e.concept_name != checked_concept) {
            return absl::AbortedError(absl::StrCat(
                "entity '", id, "' changed its concept meanwhile; retry the update"));
          }
          if (e.building_id != before.entity.building_id) {
            return absl::AbortedError(absl::StrCat(
                "entity '", id, "' changed its building meanwhile; retry the update"));
          }
          if (fields.concept_name) e.concept_name = entity.concept_name;
          if (fields.label) e.label = entity.label;
          if (fields.attributes) e.attributes = entity.attributes;
          if (fields.shape) e.shape = entity.shape;
          e.building_id = to;
          return absl::OkStatus();
        },
        derived);
    if (!v.ok()) return v.status();
    version = *std::move(v);
    return version->record.record_time;
  });
  if (!record_time.ok()) return record_time.status();
  // A shape it did not have (or lost): the monitor takes it as any update's.
  if (fields.shape && !reshaped) MonitorEntity(*version);
  return *std::move(version);
}

absl::StatusOr<EntityVersion> KnowledgeBase::DeleteEntity(const std::string& id,
                                                          TimeNs valid_from) {
  if (auto s = ontology::ValidateId(id); !s.ok()) return Prefixed("id: ", s);
  auto deleted = store_->DeleteEntity(id, valid_from);
  if (deleted.ok()) ForgetEntity(id);
  return deleted;
}

absl::StatusOr<EntityVersion> KnowledgeBase::GetEntity(const std::string& id, TimeNs valid_time,
                                                       ontology::ReadOptions read) {
  if (auto s = ontology::ValidateId(id); !s.ok()) return Prefixed("id: ", s);
  return store_->GetEntity(id, valid_time, read);
}

absl::Status KnowledgeBase::CheckBuildingFilter(const std::string& building,
                                                ontology::ReadOptions read) const {
  if (building.empty()) return absl::OkStatus();  // the default building
  if (auto s = ontology::ValidateId(building); !s.ok()) {
    return absl::Status(s.code(), absl::StrCat("building_id: ", s.message()));
  }
  // Its latest version; a building deleted since (no latest version) from its history: it still
  // lists what it held.
  std::string concept_name;
  if (auto now = store_->GetEntity(building, ontology::kTimeMax, read); now.ok()) {
    concept_name = now->entity.concept_name;
  } else {
    auto history = store_->EntityHistory(building, read);
    if (absl::IsNotFound(history.status()) || (history.ok() && history->empty())) {
      return absl::NotFoundError(absl::StrCat("building_id: no building '", building, "'"));
    }
    if (!history.ok()) return history.status();
    concept_name = history->front().entity.concept_name;
  }
  absl::ReaderMutexLock lock(&mutex_);
  if (!current_.IsA(concept_name, ontology::kBuildingConcept)) {
    return absl::InvalidArgumentError(absl::StrCat("building_id: '", building, "' is a ",
                                                   concept_name, ", not a ",
                                                   ontology::kBuildingConcept));
  }
  return absl::OkStatus();
}

absl::Status KnowledgeBase::PrepareEntityQuery(ontology::EntityQuery* query) const {
  if (query->building) {
    if (auto s = CheckBuildingFilter(*query->building, query->read); !s.ok()) return s;
  }
  if (query->concepts.size() > 1) {
    return absl::InvalidArgumentError("at most one concept filter");
  }
  if (!query->concepts.empty()) {
    absl::ReaderMutexLock lock(&mutex_);
    const std::string name = query->concepts[0];
    if (current_.FindConcept(name) == nullptr) {
      return absl::InvalidArgumentError(absl::StrCat("concept_name: unknown concept '", name, "'"));
    }
    query->concepts = current_.Subconcepts(name, /*include_self=*/true);
  }
  return absl::OkStatus();
}

absl::StatusOr<ontology::EntityPage> KnowledgeBase::ListEntities(ontology::EntityQuery query) {
  if (auto s = PrepareEntityQuery(&query); !s.ok()) return s;
  return store_->ListEntities(query);
}

absl::StatusOr<std::vector<std::string>> KnowledgeBase::EntityIds(
    const std::string& concept_name, TimeNs valid_time, ontology::ReadOptions read,
    std::optional<std::string> building) {
  ontology::EntityQuery q;
  q.building = std::move(building);
  if (!concept_name.empty()) q.concepts = {concept_name};
  q.valid_time = valid_time;
  q.read = read;
  q.without_shapes = true;
  q.limit = 1000;
  if (auto s = PrepareEntityQuery(&q); !s.ok()) return s;  // once, not every page
  std::vector<std::string> ids;
  while (true) {
    auto page = store_->ListEntities(q);
    if (!page.ok()) return page.status();
    for (const auto& v : page->entities) ids.push_back(v.entity.id);
    if (page->next_after_id.empty()) return ids;
    q.after_id = page->next_after_id;
  }
}

absl::StatusOr<std::vector<EntityVersion>> KnowledgeBase::EntityHistory(
    const std::string& id, ontology::ReadOptions read) {
  if (auto s = ontology::ValidateId(id); !s.ok()) return Prefixed("id: ", s);
  return store_->EntityHistory(id, read);
}

absl::StatusOr<TimeNs> KnowledgeBase::AppendPoses(ontology::PoseBatch batch) {
  if (batch.samples.empty()) return absl::InvalidArgumentError("samples is empty");
  absl::flat_hash_map<absl::string_view, TimeNs> last;
  for (size_t i = 0; i < batch.samples.size(); ++i) {
    ontology::PoseSample& s = batch.samples[i];
    auto where = [&](absl::string_view field) {
      return absl::StrCat("samples[", i, "].", field, ": ");
    };
    if (auto st = ontology::ValidateId(s.entity_id); !st.ok())
      return Prefixed(where("entity_id"), st);
    if (auto st = ontology::ValidateFrameId(s.frame_id); !st.ok()) {
      return Prefixed(where("frame_id"), st);
    }
    if (auto st = ontology::ValidatePose(s.pose); !st.ok()) return Prefixed(where("pose"), st);
    auto [it, first] = last.emplace(s.entity_id, s.valid_time);
    if (first) {
      if (std::optional<AttachmentInfo> a = AttachmentOf(s.entity_id, {})) {
        return absl::FailedPreconditionError(absl::StrCat(
            "samples[", i, "]: entity '", s.entity_id, "' is attached to '", a->parent,
            "' (assertion '", a->assertion_id, "'): it moves with its parent, send the ",
            "parent's poses", a->kind == geometry::Joint::Kind::kFixed ? "" : " or joint values"));
      }
    }
    if (!first) {
      if (s.valid_time <= it->second) {
        return absl::InvalidArgumentError(absl::StrCat(
            where("valid_time"), FormatTime(s.valid_time), " is not after the batch's previous ",
            "sample of entity '", s.entity_id, "' at ", FormatTime(it->second),
            " (valid times must increase per entity within a batch)"));
      }
      it->second = s.valid_time;
    }
  }
  MonitorLock lock(this);
  bool moved = false;
  const absl::Status derived = Derive(&batch, &moved);
  return Commit(moved, &batch.derived, [&]() -> absl::StatusOr<TimeNs> {
    if (!derived.ok()) return derived;
    return store_->AppendPoses(batch);
  });
}

absl::StatusOr<PoseAt> KnowledgeBase::GetPose(const std::string& entity_id, TimeNs t,
                                              ontology::ReadOptions read) {
  if (auto s = ontology::ValidateId(entity_id); !s.ok()) return Prefixed("entity_id: ", s);
  if (AttachmentOf(entity_id, read)) {
    // Composed from its parent's motion and its joint; a root without samples is at rest.
    auto motion = MotionOf(entity_id, t, t, read);
    if (!motion.ok()) return motion.status();
    const geometry::Trajectory& root = *motion->chain.front();
    if (motion->sampled && t < root.samples().front().first) {
      return absl::OutOfRangeError(absl::StrCat(
          "entity '", entity_id, "' has no pose at ", FormatTime(t), ": it moves with '",
          motion->root, "', whose first sample is at ", FormatTime(root.samples().front().first)));
    }
    PoseAt out;
    out.sample.entity_id = entity_id;
    out.sample.valid_time = t;
    out.sample.frame_id = motion->frame_id;
    out.sample.record_time = motion->record_time;
    out.sample.pose = FromGeometryPose(motion->trajectory().At(t));
    out.interpolated = true;
    return out;
  }
  auto around = store_->GetPoseNeighbours(entity_id, t, read);
  if (!around.ok()) return around.status();
  if (!around->at_or_before) {
    if (!around->after) {
      return absl::OutOfRangeError(absl::StrCat("entity '", entity_id, "' has no pose samples"));
    }
    return absl::OutOfRangeError(absl::StrCat("entity '", entity_id, "' has no pose at ",
                                              FormatTime(t), ": its first sample is at ",
                                              FormatTime(around->after->valid_time)));
  }
  const ontology::PoseSample& a = *around->at_or_before;
  if (a.valid_time == t || !around->after) return PoseAt{a, false};
  const ontology::PoseSample& b = *around->after;
  if (a.frame_id != b.frame_id) {
    return absl::FailedPreconditionError(absl::StrCat(
        "entity '", entity_id, "': the samples around ", FormatTime(t),
        " are in different frames ('", a.frame_id, "' at ", FormatTime(a.valid_time), ", '",
        b.frame_id, "' at ", FormatTime(b.valid_time), "); there is no motion to interpolate"));
  }
  const double fraction =
      static_cast<double>(static_cast<long double>(t - a.valid_time) /
                          static_cast<long double>(b.valid_time - a.valid_time));
  PoseAt out{a, true};
  out.sample.valid_time = t;
  out.sample.record_time = std::max(a.record_time, b.record_time);
  out.sample.pose = FromGeometryPose(
      geometry::Interpolate(ToGeometryPose(a.pose), ToGeometryPose(b.pose), fraction));
  return out;
}

absl::StatusOr<ontology::PosePage> KnowledgeBase::ListPoses(const ontology::PoseQuery& query) {
  if (auto s = ontology::ValidateId(query.entity_id); !s.ok()) return Prefixed("entity_id: ", s);
  if (query.end < query.begin) {
    return absl::InvalidArgumentError("window: end precedes begin");
  }
  return store_->ListPoses(query);
}

absl::StatusOr<std::optional<geometry::Joint::Kind>> KnowledgeBase::PrepareAssertion(
    ontology::RelationAssertion* assertion) const {
  ontology::RelationAssertion& a = *assertion;
  if (auto s = ontology::ValidateId(a.subject_id); !s.ok()) return Prefixed("subject_id: ", s);
  if (auto s = ontology::ValidateId(a.object_id); !s.ok()) return Prefixed("object_id: ", s);
  if (a.valid.end && *a.valid.end <= a.valid.begin) {
    return absl::InvalidArgumentError(
        absl::StrCat("valid: end ", FormatTime(*a.valid.end), " is not after begin ",
                     FormatTime(a.valid.begin), " (intervals are half-open and not empty)"));
  }
  if (a.source.size() > 1024) return absl::InvalidArgumentError("source is longer than 1024 bytes");
  std::optional<geometry::Joint::Kind> kind;
  {
    absl::ReaderMutexLock lock(&mutex_);
    const ontology::RelationType* type = current_.FindRelationType(a.relation);
    if (type == nullptr) {
      return absl::InvalidArgumentError(
          absl::StrCat("relation: unknown relation type '", a.relation, "'"));
    }
    if (type->irreflexive && a.subject_id == a.object_id) {
      return absl::InvalidArgumentError(absl::StrCat(
          "relation '", a.relation, "' is irreflexive: an entity cannot be in it with itself"));
    }
    kind = AttachmentKind(a.relation);
  }
  if (a.attachment && !kind) {
    return absl::InvalidArgumentError(absl::StrCat(
        "attachment: relation '", a.relation, "' is not an attachment (origins_locked, ",
        "free_rotation_around_axis, sliding, or a subrelation of one of them)"));
  }
  if (a.id.empty()) {
    a.id = ontology::GenerateId(a.relation);
  } else if (auto s = ontology::ValidateId(a.id); !s.ok()) {
    return Prefixed("id: ", s);
  }
  return kind;
}

absl::StatusOr<ontology::RelationAssertion> KnowledgeBase::AssertRelation(
    ontology::RelationAssertion a) {
  auto kind = PrepareAssertion(&a);
  if (!kind.ok()) return kind.status();
  if (auto s = CheckWithinOneBuilding({a}, {}); !s.ok()) return s;
  if (*kind) return Attach(std::move(a), **kind);
  return store_->AssertRelation(a, {});
}

absl::Status KnowledgeBase::CheckRetractable(const std::string& id) const {
  if (auto s = ontology::ValidateId(id); !s.ok()) return Prefixed("id: ", s);
  absl::MutexLock lock(&attachments_mutex_);
  for (const auto& [child, a] : attachments_) {
    if (a.assertion_id == id) {
      return absl::FailedPreconditionError(absl::StrCat(
          "relation assertion '", id, "' attaches '", child, "' to '", a.parent,
          "': detaching is not supported (delete the child to take it away)"));
    }
  }
  return absl::OkStatus();
}

absl::StatusOr<TimeNs> KnowledgeBase::RetractRelation(const std::string& id) {
  if (auto s = CheckRetractable(id); !s.ok()) return s;
  return store_->RetractRelation(id);
}

absl::StatusOr<ontology::RelationPage> KnowledgeBase::ListRelations(ontology::RelationQuery query) {
  if (!query.entity_id.empty()) {
    if (auto s = ontology::ValidateId(query.entity_id); !s.ok()) return Prefixed("entity_id: ", s);
  }
  if (query.window.end && *query.window.end < query.window.begin) {
    return absl::InvalidArgumentError("window: end precedes begin");
  }
  if (query.building) {
    if (auto s = CheckBuildingFilter(*query.building, query.read); !s.ok()) return s;
  }
  if (query.relations.size() > 1) return absl::InvalidArgumentError("at most one relation filter");
  if (!query.relations.empty()) {
    absl::ReaderMutexLock lock(&mutex_);
    const std::string name = query.relations[0];
    if (current_.FindRelationType(name) == nullptr) {
      return absl::InvalidArgumentError(
          absl::StrCat("relation: unknown relation type '", name, "'"));
    }
    query.relations = current_.Subrelations(name, /*include_self=*/true);
  }
  return store_->ListRelations(query);
}

}  // namespace qstrr::reasoner
