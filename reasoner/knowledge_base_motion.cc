// The knowledge base's motion beyond pose samples (knowledge_base.h): attachments (an attachment
// relation's subject moves with its object through a joint), joint values, planned paths, and
// the motion of an entity as the monitor and the reasoner see it.
#include <cmath>
#include <utility>
#include <variant>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "geometry/motion.h"
#include "ontology/validate.h"
#include "reasoner/knowledge_base.h"
#include "reasoner/shape_solid.h"

namespace qstrr::reasoner {

using geometry::Joint;
using ontology::FormatTime;
using ontology::TimeNs;
using ontology::WithField;

namespace {

constexpr const char* kRigid = "origins_locked";
constexpr const char* kHinge = "free_rotation_around_axis";
constexpr const char* kSlider = "sliding";

const char* JointName(Joint::Kind kind) {
  switch (kind) {
    case Joint::Kind::kFixed:
      return "a rigid attachment";
    case Joint::Kind::kHinge:
      return "a hinge";
    case Joint::Kind::kSlider:
      return "a slider";
  }
  return "";
}

// Attachments nest: a chain longer than this is refused (and a stored one is not followed).
constexpr int kMaxDepth = 64;

}  // namespace

Joint KnowledgeBase::JointOf(const AttachmentInfo& a,
                             std::vector<std::pair<geometry::Instant, double>> values) {
  Joint joint;
  joint.kind = a.kind;
  if (a.attachment.axis) {
    joint.axis = {a.attachment.axis->x, a.attachment.axis->y, a.attachment.axis->z};
  }
  joint.values = std::move(values);
  return joint;
}

std::optional<Joint::Kind> KnowledgeBase::AttachmentKind(const std::string& relation) const {
  for (auto [name, kind] : {std::pair{kRigid, Joint::Kind::kFixed},
                            std::pair{kHinge, Joint::Kind::kHinge},
                            std::pair{kSlider, Joint::Kind::kSlider}}) {
    if (current_.FindRelationType(name) != nullptr && current_.Specializes(relation, name)) {
      return kind;
    }
  }
  return std::nullopt;
}

absl::Status KnowledgeBase::LoadAttachments() {
  ontology::RelationQuery query;
  {
    absl::ReaderMutexLock lock(&mutex_);
    for (const char* name : {kRigid, kHinge, kSlider}) {
      if (current_.FindRelationType(name) == nullptr) continue;
      for (std::string& r : current_.Subrelations(name, /*include_self=*/true)) {
        query.relations.push_back(std::move(r));
      }
    }
  }
  absl::flat_hash_map<std::string, AttachmentInfo> loaded;
  if (!query.relations.empty()) {
    query.limit = 1000;
    while (true) {
      auto page = store_->ListRelations(query);
      if (!page.ok()) return page.status();
      for (const ontology::RelationAssertion& a : page->assertions) {
        if (!a.attachment || !a.attachment->offset) continue;  // asserted before it attached
        absl::ReaderMutexLock lock(&mutex_);
        std::optional<Joint::Kind> kind = AttachmentKind(a.relation);
        if (!kind) continue;
        loaded[a.subject_id] = {a.id,    a.subject_id,  a.object_id,         *a.attachment,
                                 *kind, a.valid.begin, a.record.record_time};
      }
      if (page->next_after_id.empty()) break;
      query.after_id = page->next_after_id;
    }
  }
  absl::MutexLock lock(&attachments_mutex_);
  attachments_ = std::move(loaded);
  return absl::OkStatus();
}

std::optional<KnowledgeBase::AttachmentInfo> KnowledgeBase::AttachmentOf(
    const std::string& child, ontology::ReadOptions read) const {
  absl::MutexLock lock(&attachments_mutex_);
  auto it = attachments_.find(child);
  if (it == attachments_.end() || it->second.record_time > read.as_of) return std::nullopt;
  return it->second;
}

absl::Status KnowledgeBase::CheckJointSpec(ontology::RelationAssertion& a, Joint::Kind kind) {
  if (a.valid.end) {
    return absl::InvalidArgumentError(
        "valid.end: an attachment holds for good (detaching is not supported): leave it unset");
  }
  if (a.subject_id == a.object_id) {
    return absl::InvalidArgumentError(
        absl::StrCat("an entity cannot be attached to itself ('", a.subject_id, "')"));
  }
  ontology::Attachment& at = a.attachment ? *a.attachment : a.attachment.emplace();
  if (kind == Joint::Kind::kFixed) {
    if (at.axis) {
      return absl::InvalidArgumentError(absl::StrCat(
          "attachment.axis: '", a.relation, "' is a rigid attachment; it has no axis"));
    }
  } else {
    if (!at.axis) {
      return absl::InvalidArgumentError(absl::StrCat("attachment.axis: required for ",
                                                     JointName(kind), " ('", a.relation, "')"));
    }
    const ontology::Vec3 v = *at.axis;
    const double norm = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
    if (!std::isfinite(norm) || norm < 1e-9) {
      return absl::InvalidArgumentError(
          "attachment.axis: must be a finite vector that is not zero");
    }
    at.axis = ontology::Vec3{v.x / norm, v.y / norm, v.z / norm};
  }
  if (at.offset) {
    if (auto s = ontology::ValidatePose(*at.offset); !s.ok()) {
      return WithField("attachment.offset", s);
    }
  }
  return absl::OkStatus();
}

absl::Status KnowledgeBase::SetDefaultOffset(ontology::RelationAssertion& a) {
  ontology::Attachment& at = *a.attachment;
  if (at.offset) return absl::OkStatus();
  // Where the child is: at its shape as given (it has no samples), so the offset undoes the
  // parent's pose when the attachment begins.
  auto parent = MotionOf(a.object_id, a.valid.begin, a.valid.begin, {});
  if (!parent.ok()) return WithField("object_id", parent.status());
  at.offset = FromGeometryPose(geometry::Inverse(parent->trajectory().At(a.valid.begin)));
  for (double* v : {&at.offset->position.x, &at.offset->position.y, &at.offset->position.z,
                    &at.offset->orientation.w, &at.offset->orientation.x,
                    &at.offset->orientation.y, &at.offset->orientation.z}) {
    *v += 0.0;  // no negative zeros from inverting an identity
  }
  return absl::OkStatus();
}

absl::Status KnowledgeBase::PrepareAttachment(ontology::RelationAssertion& a, Joint::Kind kind) {
  if (auto s = CheckJointSpec(a, kind); !s.ok()) return s;
  // The entities: both exist, the parent of a child with a shape has one too (the monitor
  // follows entities with shapes), the child has no samples of its own and no parent yet, and
  // no cycle closes.
  bool shaped[2] = {false, false};
  for (int i = 0; i < 2; ++i) {
    const std::string& id = i == 0 ? a.subject_id : a.object_id;
    auto version = store_->GetEntity(id, ontology::kTimeMax, {});
    if (!version.ok()) return WithField(i == 0 ? "subject_id" : "object_id", version.status());
    shaped[i] = !std::holds_alternative<std::monostate>(version->entity.shape);
  }
  if (shaped[0] && !shaped[1]) {
    return absl::FailedPreconditionError(absl::StrCat(
        "object_id: entity '", a.object_id, "' has no shape, and only entities with shapes are ",
        "followed as they move, so '", a.subject_id, "' could not move with it: give it one ",
        "(its bounding box will do)"));
  }
  if (auto existing = AttachmentOf(a.subject_id, {})) {
    return absl::FailedPreconditionError(
        absl::StrCat("'", a.subject_id, "' is attached to '", existing->parent,
                     "' already (assertion '", existing->assertion_id, "')"));
  }
  ontology::PoseQuery samples;
  samples.entity_id = a.subject_id;
  samples.limit = 1;
  auto own = store_->ListPoses(samples);
  if (!own.ok()) return own.status();
  if (!own->samples.empty()) {
    return absl::FailedPreconditionError(absl::StrCat(
        "'", a.subject_id, "' has pose samples of its own (the first at ",
        FormatTime(own->samples[0].valid_time), "): only an entity without them can be attached"));
  }
  if (auto s = CheckChain(a, {}); !s.ok()) return s;
  return SetDefaultOffset(a);
}

absl::Status KnowledgeBase::CheckChain(
    const ontology::RelationAssertion& a,
    const absl::flat_hash_map<std::string, std::string>& batch) const {
  std::vector<std::string> chain = {a.subject_id, a.object_id};
  std::string up = a.object_id;
  while (true) {
    std::string next;
    if (auto in_batch = batch.find(up); in_batch != batch.end()) {
      next = in_batch->second;
    } else if (auto stored = AttachmentOf(up, {})) {
      next = stored->parent;
    } else {
      return absl::OkStatus();
    }
    chain.push_back(next);
    if (next == a.subject_id) {
      return absl::FailedPreconditionError(
          absl::StrCat("attaching '", a.subject_id, "' to '", a.object_id,
                       "' would close a cycle of attachments: ", absl::StrJoin(chain, " -> ")));
    }
    if (static_cast<int>(chain.size()) > kMaxDepth) {
      return absl::FailedPreconditionError(
          absl::StrCat("attachments nest at most ", kMaxDepth, " deep"));
    }
    up = next;
  }
}

absl::Status KnowledgeBase::PrepareBatchAttachment(
    ontology::RelationAssertion& a, Joint::Kind kind,
    const absl::flat_hash_map<std::string, const ontology::Entity*>& created,
    absl::flat_hash_map<std::string, std::string>* parent_of) {
  if (auto s = CheckJointSpec(a, kind); !s.ok()) return s;
  auto child = created.find(a.subject_id);
  if (child == created.end()) {
    return absl::InvalidArgumentError(absl::StrCat(
        "'", a.relation, "' attaches its subject: in a batch, only an entity the batch creates "
        "can be attached ('", a.subject_id, "' is not one; attach it with AssertRelation)"));
  }
  if (auto twice = parent_of->find(a.subject_id); twice != parent_of->end()) {
    return absl::FailedPreconditionError(absl::StrCat(
        "'", a.subject_id, "' is attached twice in the batch (to '", twice->second, "' too)"));
  }
  bool parent_shaped = false;
  const bool parent_created = created.contains(a.object_id);
  if (parent_created) {
    parent_shaped =
        !std::holds_alternative<std::monostate>(created.at(a.object_id)->shape);
  } else {
    auto parent = store_->GetEntity(a.object_id, ontology::kTimeMax, {});
    if (!parent.ok()) return WithField("object_id", parent.status());
    parent_shaped = !std::holds_alternative<std::monostate>(parent->entity.shape);
  }
  if (!std::holds_alternative<std::monostate>(child->second->shape) && !parent_shaped) {
    return absl::FailedPreconditionError(absl::StrCat(
        "object_id: entity '", a.object_id, "' has no shape, and only entities with shapes are ",
        "followed as they move, so '", a.subject_id, "' could not move with it: give it one ",
        "(its bounding box will do)"));
  }
  // Up from the parent: through the batch's attachments, then the stored ones.
  if (auto s = CheckChain(a, *parent_of); !s.ok()) return s;
  (*parent_of)[a.subject_id] = a.object_id;
  // A parent the batch creates has no samples yet: the child's shape is where it is.
  if (parent_created && !a.attachment->offset) {
    a.attachment->offset = ontology::Pose{};
    return absl::OkStatus();
  }
  return SetDefaultOffset(a);
}

absl::StatusOr<MonitorUpdate> KnowledgeBase::AttachInMonitor(
    const AttachmentInfo& a, bool follow, std::optional<geometry::Instant> values_up_to,
    std::vector<std::pair<geometry::Instant, double>>* tail) {
  Unocclude(a.child);  // it moves with its parent now
  std::vector<std::pair<geometry::Instant, double>> values;
  if (a.kind != Joint::Kind::kFixed) {
    ontology::JointQuery q;
    q.entity_id = a.child;
    q.limit = 10000;
    while (true) {
      auto page = store_->ListJointValues(q);
      if (!page.ok()) return page.status();
      for (const auto& v : page->values) {
        if (values_up_to && v.valid_time > *values_up_to) {
          if (tail != nullptr) tail->push_back({v.valid_time, v.value});
        } else {
          values.push_back({v.valid_time, v.value});
        }
      }
      if (!page->next_begin) break;
      q.begin = *page->next_begin;
    }
  }
  absl::ReaderMutexLock lock(&mutex_);
  return monitor_->Attach(a.child, a.parent, ToGeometryPose(*a.attachment.offset),
                          JointOf(a, std::move(values)), a.begin, follow);
}

absl::StatusOr<ontology::RelationAssertion> KnowledgeBase::Attach(ontology::RelationAssertion a,
                                                                  Joint::Kind kind) {
  MonitorLock lock(this);
  if (auto s = PrepareAttachment(a, kind); !s.ok()) return s;
  // The monitor first: the child's pairs followed past the attachment's begin are followed
  // again, and what that derives is written with the assertion.
  AttachmentInfo info{a.id, a.subject_id, a.object_id, *a.attachment, kind, a.valid.begin, 0};
  ontology::DerivedFacts derived;
  bool moved = false;
  if (options_.monitor && monitor_->Contains(a.subject_id) && monitor_->Contains(a.object_id)) {
    if (a.valid.begin < monitor_->horizon()) {
      Log("monitor: an attachment reaches before the correction window: replaying the history");
      if (auto s = LoadMonitor(/*from_history=*/true); !s.ok()) return s;
    }
    auto update = AttachInMonitor(info, /*follow=*/true);
    if (!update.ok()) return update.status();
    went_back_ = update->went_back;
    moved = true;
    AddDerived(*update, &derived);
  }
  std::optional<ontology::RelationAssertion> stored;
  auto record_time = Commit(moved, &derived, [&]() -> absl::StatusOr<TimeNs> {
    auto s = store_->AssertRelation(a, derived);
    if (!s.ok()) return s.status();
    stored = *std::move(s);
    return stored->record.record_time;
  });
  if (!record_time.ok()) return record_time.status();
  info.record_time = *record_time;
  absl::MutexLock attachments(&attachments_mutex_);
  attachments_[stored->subject_id] = std::move(info);
  return *std::move(stored);
}

absl::StatusOr<KnowledgeBase::Motion> KnowledgeBase::MotionOf(const std::string& entity_id,
                                                             TimeNs begin, TimeNs end,
                                                             ontology::ReadOptions read) {
  // The chain from the entity up to its root.
  std::vector<AttachmentInfo> up;
  std::string root = entity_id;
  for (std::optional<AttachmentInfo> a = AttachmentOf(root, read); a;
       a = AttachmentOf(root, read)) {
    if (static_cast<int>(up.size()) == kMaxDepth) {
      return absl::FailedPreconditionError(
          absl::StrCat("entity '", entity_id, "': attachments nest deeper than ", kMaxDepth));
    }
    root = a->parent;
    up.push_back(*std::move(a));
  }
  Motion motion;
  motion.root = root;
  // The root's samples in [begin, end], with the one before and the one after.
  std::vector<std::pair<geometry::Instant, geometry::Pose>> samples;
  std::optional<ontology::PoseSample> other_frame;
  auto add = [&](const ontology::PoseSample& s) {
    if (!samples.empty() && s.valid_time <= samples.back().first) return;
    if (samples.empty()) motion.frame_id = s.frame_id;
    if (s.frame_id != motion.frame_id && !other_frame) other_frame = s;
    samples.push_back({s.valid_time, ToGeometryPose(s.pose)});
    motion.record_time = std::max(motion.record_time, s.record_time);
  };
  auto around = store_->GetPoseNeighbours(root, begin, read);
  if (!around.ok()) return around.status();
  if (around->at_or_before) add(*around->at_or_before);
  ontology::PoseQuery window;
  window.entity_id = root;
  window.begin = begin;
  window.end = end;
  window.read = read;
  window.limit = 10000;
  while (begin < end) {
    auto page = store_->ListPoses(window);
    if (!page.ok()) return page.status();
    for (const auto& s : page->samples) add(s);
    if (!page->next_begin) break;
    window.begin = *page->next_begin;
  }
  if (auto after = store_->GetPoseNeighbours(root, end, read); !after.ok()) {
    return after.status();
  } else {
    if (after->at_or_before) add(*after->at_or_before);
    if (after->after) add(*after->after);
  }
  if (other_frame) {
    return absl::FailedPreconditionError(absl::StrCat(
        "entity '", root, "': its samples around ", FormatTime(begin), " .. ", FormatTime(end),
        " are in different frames ('", motion.frame_id, "', then '", other_frame->frame_id,
        "' at ", FormatTime(other_frame->valid_time), "); there is no motion to interpolate"));
  }
  if (samples.empty()) {
    motion.chain.push_back(std::make_unique<geometry::Trajectory>());
  } else {
    auto t = geometry::Trajectory::FromSamples(std::move(samples));
    if (!t.ok()) return t.status();
    motion.chain.push_back(std::make_unique<geometry::Trajectory>(*std::move(t)));
    motion.sampled = true;
  }
  // Down the chain: each child through its joint, whose values around the window it reads.
  for (auto it = up.rbegin(); it != up.rend(); ++it) {
    Joint joint = JointOf(*it, {});
    if (joint.kind != Joint::Kind::kFixed) {
      ontology::JointQuery q;
      q.entity_id = it->child;
      q.begin = begin;
      q.end = end;
      q.read = read;
      q.limit = 10000;
      q.with_neighbours = true;
      while (true) {
        auto values = store_->ListJointValues(q);
        if (!values.ok()) return values.status();
        for (const ontology::JointValue& v : values->values) {
          if (!joint.values.empty() && v.valid_time <= joint.values.back().first) continue;
          joint.values.push_back({v.valid_time, v.value});
          motion.record_time = std::max(motion.record_time, v.record_time);
        }
        if (!values->next_begin) break;
        q.begin = *values->next_begin;
      }
    }
    motion.record_time = std::max(motion.record_time, it->record_time);
    // At rest (its shape as given) before the attachment began.
    auto t = geometry::Trajectory::Attached(motion.chain.back().get(),
                                            ToGeometryPose(*it->attachment.offset),
                                            std::move(joint), it->begin);
    if (!t.ok()) return t.status();
    motion.chain.push_back(std::make_unique<geometry::Trajectory>(*std::move(t)));
  }
  return motion;
}

absl::StatusOr<TimeNs> KnowledgeBase::AppendPath(const std::string& entity_id,
                                                 const std::string& frame_id, TimeNs start,
                                                 std::vector<ontology::Pose> waypoints,
                                                 double speed, bool correction) {
  if (auto s = ontology::ValidateId(entity_id); !s.ok()) return WithField("entity_id", s);
  if (auto s = ontology::ValidateFrameId(frame_id); !s.ok()) return WithField("frame_id", s);
  std::vector<geometry::Pose> poses;
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    if (auto s = ontology::ValidatePose(waypoints[i]); !s.ok()) {
      return WithField(absl::StrCat("waypoints[", i, "]"), s);
    }
    poses.push_back(ToGeometryPose(waypoints[i]));
  }
  auto path = geometry::PlannedPath(start, poses, speed);
  if (!path.ok()) return path.status();
  ontology::PoseBatch batch;
  batch.correction = correction;
  for (const auto& [t, pose] : path->samples()) {
    batch.samples.push_back({entity_id, t, frame_id, FromGeometryPose(pose)});
  }
  return AppendPoses(std::move(batch));
}

absl::StatusOr<ontology::JointPage> KnowledgeBase::ListJointValues(
    const ontology::JointQuery& query) {
  if (auto s = ontology::ValidateId(query.entity_id); !s.ok()) return WithField("entity_id", s);
  if (query.end < query.begin) return absl::InvalidArgumentError("window: end precedes begin");
  return store_->ListJointValues(query);
}

}  // namespace qstrr::reasoner
