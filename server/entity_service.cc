#include "server/entity_service.h"

#include <string>
#include <utility>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/strip.h"
#include "ontology/limits.h"
#include "ontology/validate.h"
#include "server/convert.h"
#include "server/request_limits.h"
#include "server/status.h"

namespace qstrr::server {
namespace {

using ontology::kTimeMax;
using ontology::TimeNs;

// An optional valid time: kTimeMax when unset (the record time, or the latest version).
absl::StatusOr<TimeNs> ValidTime(bool has, const google::protobuf::Timestamp& t,
                                 absl::string_view field) {
  if (!has) return kTimeMax;
  return FromProto(t, field);
}

// A status about the entity at `index` of a batch, named by its path in the request: the
// conversion's and the knowledge base's "entity.shape.box: ..." (the knowledge base prefixes
// "entities[i]: ") become "entities[i].shape.box: ...".
absl::Status AtIndex(int index, const absl::Status& s) {
  const std::string at = absl::StrCat("entities[", index, "]");
  absl::string_view message = s.message();
  absl::ConsumePrefix(&message, absl::StrCat(at, ": "));
  if (absl::ConsumePrefix(&message, "entity.")) {
    return absl::Status(s.code(), absl::StrCat(at, ".", message));
  }
  return absl::Status(s.code(), absl::StrCat(at, ": ", message));
}

// The index a knowledge-base error of a batch names ("entities[i]: ..."); -1 for none.
int IndexOf(const absl::Status& s) {
  absl::string_view message = s.message();
  int index = -1;
  if (!absl::ConsumePrefix(&message, "entities[")) return -1;
  const std::size_t end = message.find(']');
  if (end == absl::string_view::npos || !absl::SimpleAtoi(message.substr(0, end), &index)) {
    return -1;
  }
  return index;
}

}  // namespace

void EntityService::ToProto(const ontology::EntityVersion& v, v1::Entity* out) const {
  server::ToProto(v, kb_->QualitativeTypeOf(v.entity.concept_name), out);
}

grpc::Status EntityService::CreateEntity(grpc::ServerContext*, const v1::CreateEntityRequest* r,
                                         v1::Entity* out) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  if (auto s = CheckShapeSize(r->entity().shape(), shape_limits_, "entity.shape"); !s.ok()) {
    return ToGrpcStatus(s);
  }
  auto valid_from = ValidTime(r->has_valid_time(), r->valid_time(), "valid_time");
  if (!valid_from.ok()) return ToGrpcStatus(valid_from.status());
  auto entity = FromProto(r->entity());
  if (!entity.ok()) return ToGrpcStatus(entity.status());
  auto created = kb_->CreateEntity(*std::move(entity), *valid_from);
  if (!created.ok()) return ToGrpcStatus(created.status());
  ToProto(*created, out);
  return grpc::Status::OK;
}

grpc::Status EntityService::CreateEntities(grpc::ServerContext*,
                                           const v1::CreateEntitiesRequest* r,
                                           v1::CreateEntitiesResponse* out) {
  if (r->entities_size() > kMaxEntitiesPerBatch) {
    return ToGrpcStatus(absl::ResourceExhaustedError(absl::StrCat(
        "entities: ", r->entities_size(), " in one request; at most ", kMaxEntitiesPerBatch)));
  }
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  for (int i = 0; i < r->entities_size(); ++i) {
    if (auto s = CheckShapeSize(r->entities(i).shape(), shape_limits_,
                                absl::StrCat("entities[", i, "].shape"));
        !s.ok()) {
      return ToGrpcStatus(s);
    }
  }
  auto valid_from = ValidTime(r->has_valid_time(), r->valid_time(), "valid_time");
  if (!valid_from.ok()) return ToGrpcStatus(valid_from.status());
  std::vector<ontology::Entity> entities;
  entities.reserve(r->entities_size());
  for (int i = 0; i < r->entities_size(); ++i) {
    auto entity = FromProto(r->entities(i));
    if (!entity.ok()) return ToGrpcStatus(AtIndex(i, entity.status()));
    entities.push_back(*std::move(entity));
  }
  if (r->relations_size() > kMaxRelationsPerBatch) {
    return ToGrpcStatus(absl::ResourceExhaustedError(absl::StrCat(
        "relations: ", r->relations_size(), " in one request; at most ", kMaxRelationsPerBatch)));
  }
  std::vector<ontology::RelationAssertion> relations;
  relations.reserve(r->relations_size());
  for (int i = 0; i < r->relations_size(); ++i) {
    auto a = FromProto(r->relations(i));
    if (!a.ok()) {
      return ToGrpcStatus(absl::Status(a.status().code(),
                                       absl::StrCat("relations[", i, "]: ", a.status().message())));
    }
    relations.push_back(*std::move(a));
  }
  auto created =
      kb_->CreateEntitiesAndRelations(std::move(entities), *valid_from, std::move(relations));
  if (!created.ok()) {
    const int i = IndexOf(created.status());
    return ToGrpcStatus(i < 0 ? created.status() : AtIndex(i, created.status()));
  }
  out->mutable_entities()->Reserve(created->entities.size());
  for (ontology::EntityVersion& v : created->entities) {
    v.entity.shape = {};  // the request has them; GetEntity reads one back
    ToProto(v, out->add_entities());
  }
  for (const ontology::RelationAssertion& a : created->relations) {
    ::qstrr::server::ToProto(a, out->add_relations());  // not this file's ToProto of an entity
  }
  return grpc::Status::OK;
}

grpc::Status EntityService::ApplyChanges(grpc::ServerContext*, const v1::ApplyChangesRequest* r,
                                         v1::ApplyChangesResponse* out) {
  using Kind = ontology::EntityChange::Kind;
  if (r->entities_size() > kMaxEntitiesPerBatch) {
    return ToGrpcStatus(absl::ResourceExhaustedError(absl::StrCat(
        "entities: ", r->entities_size(), " in one request; at most ", kMaxEntitiesPerBatch)));
  }
  for (const auto& [name, n] : {std::pair<const char*, int>{"retractions", r->retractions_size()},
                                {"relations", r->relations_size()}}) {
    if (n > kMaxRelationsPerBatch) {
      return ToGrpcStatus(absl::ResourceExhaustedError(
          absl::StrCat(name, ": ", n, " in one request; at most ", kMaxRelationsPerBatch)));
    }
  }
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  auto valid_from = ValidTime(r->has_valid_time(), r->valid_time(), "valid_time");
  if (!valid_from.ok()) return ToGrpcStatus(valid_from.status());
  ontology::ChangeSet set;
  set.valid_from = *valid_from;
  set.entities.reserve(r->entities_size());
  for (int i = 0; i < r->entities_size(); ++i) {
    const v1::EntityChange& c = r->entities(i);
    ontology::EntityChange change;
    change.expected_version = c.expected_version();
    if (c.has_create() || c.has_update()) {
      const v1::Entity& e = c.has_create() ? c.create() : c.update();
      if (auto s = CheckShapeSize(e.shape(), shape_limits_, absl::StrCat("entities[", i, "].shape"));
          !s.ok()) {
        return ToGrpcStatus(s);
      }
      auto entity = FromProto(e);
      if (!entity.ok()) return ToGrpcStatus(AtIndex(i, entity.status()));
      change.kind = c.has_create() ? Kind::kCreate : Kind::kUpdate;
      change.entity = *std::move(entity);
    } else if (c.change_case() == v1::EntityChange::kDeleteId) {
      change.kind = Kind::kDelete;
      change.entity.id = c.delete_id();
    } else {
      return ToGrpcStatus(absl::InvalidArgumentError(
          absl::StrCat("entities[", i, "]: none of create, update, delete_id is set")));
    }
    if (change.kind == Kind::kCreate && change.expected_version != 0) {
      return ToGrpcStatus(absl::InvalidArgumentError(absl::StrCat(
          "entities[", i, "].expected_version: a created entity has no version to expect")));
    }
    set.entities.push_back(std::move(change));
  }
  set.retractions.assign(r->retractions().begin(), r->retractions().end());
  set.relations.reserve(r->relations_size());
  for (int i = 0; i < r->relations_size(); ++i) {
    auto a = FromProto(r->relations(i));
    if (!a.ok()) {
      return ToGrpcStatus(absl::Status(a.status().code(),
                                       absl::StrCat("relations[", i, "]: ", a.status().message())));
    }
    set.relations.push_back(*std::move(a));
  }
  auto done = kb_->ApplyChanges(std::move(set));
  if (!done.ok()) {
    const int i = IndexOf(done.status());
    return ToGrpcStatus(i < 0 ? done.status() : AtIndex(i, done.status()));
  }
  out->mutable_entities()->Reserve(done->entities.size());
  for (ontology::EntityVersion& v : done->entities) {
    v.entity.shape = {};  // the request has them; GetEntity reads one back
    v1::EntityVersion* version = out->add_entities();
    ToProto(v, version->mutable_entity());
    version->set_deleted(v.deleted);
  }
  for (const ontology::RelationAssertion& a : done->relations) {
    ::qstrr::server::ToProto(a, out->add_relations());  // not this file's ToProto of an entity
  }
  *out->mutable_record_time() = ::qstrr::server::ToProto(done->record_time);
  return grpc::Status::OK;
}

grpc::Status EntityService::UpdateEntity(grpc::ServerContext*, const v1::UpdateEntityRequest* r,
                                         v1::Entity* out) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  if (auto s = CheckShapeSize(r->entity().shape(), shape_limits_, "entity.shape"); !s.ok()) {
    return ToGrpcStatus(s);
  }
  auto valid_from = ValidTime(r->has_valid_time(), r->valid_time(), "valid_time");
  if (!valid_from.ok()) return ToGrpcStatus(valid_from.status());
  reasoner::EntityFields fields;
  if (r->update_mask().paths_size() == 0) fields = reasoner::EntityFields::All();
  for (const std::string& path : r->update_mask().paths()) {
    if (path == "concept_name") {
      fields.concept_name = true;
    } else if (path == "label") {
      fields.label = true;
    } else if (path == "attributes") {
      fields.attributes = true;
    } else if (path == "shape") {
      fields.shape = true;
    } else if (path == "placement") {
      fields.placement = true;
    } else if (path == "building_id") {
      fields.building = true;
    } else {
      return ToGrpcStatus(absl::InvalidArgumentError(
          absl::StrCat("update_mask: unknown path ", ontology::Quote(path),
                       " (one of: concept_name, label, attributes, shape, placement, "
                       "building_id)")));
    }
  }
  auto entity = FromProto(r->entity());
  if (!entity.ok()) return ToGrpcStatus(entity.status());
  auto updated = kb_->UpdateEntity(*std::move(entity), fields, *valid_from);
  if (!updated.ok()) return ToGrpcStatus(updated.status());
  ToProto(*updated, out);
  return grpc::Status::OK;
}

grpc::Status EntityService::DeleteEntity(grpc::ServerContext*, const v1::DeleteEntityRequest* r,
                                         v1::DeleteEntityResponse* out) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  auto valid_from = ValidTime(r->has_valid_time(), r->valid_time(), "valid_time");
  if (!valid_from.ok()) return ToGrpcStatus(valid_from.status());
  auto deleted = kb_->DeleteEntity(r->id(), *valid_from);
  if (!deleted.ok()) return ToGrpcStatus(deleted.status());
  *out->mutable_record()->mutable_record_time() = server::ToProto(deleted->record.record_time);
  out->mutable_record()->set_version(deleted->record.version);
  return grpc::Status::OK;
}

grpc::Status EntityService::CorrectValidFrom(grpc::ServerContext*,
                                             const v1::CorrectValidFromRequest* r,
                                             v1::Entity* out) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  if (!r->has_valid_from()) {
    return ToGrpcStatus(absl::InvalidArgumentError("valid_from: required"));
  }
  auto valid_from = ValidTime(true, r->valid_from(), "valid_from");
  if (!valid_from.ok()) return ToGrpcStatus(valid_from.status());
  auto v = kb_->CorrectValidFrom(r->id(), *valid_from);
  if (!v.ok()) return ToGrpcStatus(v.status());
  ToProto(*v, out);
  return grpc::Status::OK;
}

grpc::Status EntityService::GetEntity(grpc::ServerContext*, const v1::GetEntityRequest* r,
                                      v1::Entity* out) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  auto read = FromProto(r->read(), r->has_read());
  if (!read.ok()) return ToGrpcStatus(read.status());
  auto valid_time = ValidTime(r->has_valid_time(), r->valid_time(), "valid_time");
  if (!valid_time.ok()) return ToGrpcStatus(valid_time.status());
  auto v = kb_->GetEntity(r->id(), *valid_time, *read);
  if (!v.ok()) return ToGrpcStatus(v.status());
  ToProto(*v, out);
  return grpc::Status::OK;
}

grpc::Status EntityService::ListEntities(grpc::ServerContext*, const v1::ListEntitiesRequest* r,
                                         v1::ListEntitiesResponse* out) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  ontology::EntityQuery query;
  auto read = FromProto(r->read(), r->has_read());
  if (!read.ok()) return ToGrpcStatus(read.status());
  query.read = *read;
  auto valid_time = ValidTime(r->has_valid_time(), r->valid_time(), "valid_time");
  if (!valid_time.ok()) return ToGrpcStatus(valid_time.status());
  query.valid_time = *valid_time;
  auto limit = PageSize(r->page_size(), 100, 1000);
  if (!limit.ok()) return ToGrpcStatus(limit.status());
  query.limit = *limit;
  if (!r->page_token().empty()) {
    auto after = tokens_->Decode("entities", r->page_token());
    if (!after.ok()) return ToGrpcStatus(after.status());
    query.after_id = *after;
  }
  if (!r->concept_name().empty()) query.concepts.push_back(r->concept_name());
  query.without_shapes = r->without_shapes();
  if (!r->building_id().empty()) {
    if (auto s = ontology::ValidateId(r->building_id()); !s.ok()) {
      return ToGrpcStatus(ontology::WithField("building_id", s));
    }
    query.building = r->building_id();
  }
  auto page = kb_->ListEntities(std::move(query));
  if (!page.ok()) return ToGrpcStatus(page.status());
  for (const auto& v : page->entities) ToProto(v, out->add_entities());
  if (!page->next_after_id.empty()) {
    out->set_next_page_token(tokens_->Encode("entities", page->next_after_id));
  }
  return grpc::Status::OK;
}

grpc::Status EntityService::GetEntityHistory(grpc::ServerContext*,
                                             const v1::GetEntityHistoryRequest* r,
                                             v1::GetEntityHistoryResponse* out) {
  if (grpc::Status s = CheckRequest(*r); !s.ok()) return s;
  auto read = FromProto(r->read(), r->has_read());
  if (!read.ok()) return ToGrpcStatus(read.status());
  auto versions = kb_->EntityHistory(r->id(), *read);
  if (!versions.ok()) return ToGrpcStatus(versions.status());
  for (const auto& v : *versions) {
    auto* version = out->add_versions();
    ToProto(v, version->mutable_entity());
    version->set_deleted(v.deleted);
  }
  return grpc::Status::OK;
}

}  // namespace qstrr::server
