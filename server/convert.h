// Conversion between the API's messages (qstrr.v1) and the domain types of ontology/:
// ToProto / FromProto. FromProto checks what the message form can get wrong (times out of
// range, a shape with no kind, float and double vertices both set) and names the field; the
// knowledge base checks the content.
#ifndef QSTRR_SERVER_CONVERT_H_
#define QSTRR_SERVER_CONVERT_H_

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "google/protobuf/timestamp.pb.h"
#include "ontology/instance.h"
#include "ontology/ontology.h"
#include "ontology/store.h"
#include "qstrr/v1/common.pb.h"
#include "qstrr/v1/entity.pb.h"
#include "qstrr/v1/event.pb.h"
#include "qstrr/v1/ontology.pb.h"
#include "qstrr/v1/pose.pb.h"
#include "qstrr/v1/relation.pb.h"
#include "qstrr/v1/shape.pb.h"

namespace qstrr::server {

// A Timestamp within int64 nanoseconds (years 1678 to 2261). INVALID_ARGUMENT naming `field`.
absl::StatusOr<ontology::TimeNs> FromProto(const google::protobuf::Timestamp& t,
                                           absl::string_view field);
google::protobuf::Timestamp ToProto(ontology::TimeNs t);

// ReadOptions: an unset as_of is now.
absl::StatusOr<ontology::ReadOptions> FromProto(const v1::ReadOptions& read, bool has_read);
// An interval; `begin_required` makes an unset begin an error, else it is -infinity.
absl::StatusOr<ontology::Interval> FromProto(const v1::Interval& interval, bool has_interval,
                                             bool begin_required, absl::string_view field);
void ToProto(const ontology::Interval& interval, v1::Interval* out);

ontology::Pose FromProto(const v1::Pose& pose);
void ToProto(const ontology::Pose& pose, v1::Pose* out);

absl::StatusOr<ontology::Shape> FromProto(const v1::Shape& shape, absl::string_view field);
void ToProto(const ontology::Shape& shape, v1::Shape* out);

ontology::PhysicalAttributes FromProto(const v1::PhysicalAttributes& attributes);
void ToProto(const ontology::PhysicalAttributes& attributes, v1::PhysicalAttributes* out);

absl::StatusOr<ontology::Entity> FromProto(const v1::Entity& entity);
// `type` is the qualitative type of the entity's concept.
void ToProto(const ontology::EntityVersion& version, std::optional<ontology::QualitativeType> type,
             v1::Entity* out);

absl::StatusOr<ontology::PoseSample> FromProto(const v1::PoseSample& sample,
                                               absl::string_view field);
void ToProto(const ontology::PoseSample& sample, v1::PoseSample* out);

void ToProto(const ontology::Event& event, v1::Event* out);

absl::StatusOr<ontology::JointValue> FromProto(const v1::JointValue& value,
                                               absl::string_view field);
void ToProto(const ontology::JointValue& value, v1::JointValue* out);

absl::StatusOr<ontology::RelationAssertion> FromProto(const v1::RelationAssertion& a);
void ToProto(const ontology::RelationAssertion& a, v1::RelationAssertion* out);

absl::StatusOr<ontology::Concept> FromProto(const v1::Concept& c);
void ToProto(const ontology::Concept& c, v1::Concept* out);
absl::StatusOr<ontology::RelationType> FromProto(const v1::RelationType& r);
void ToProto(const ontology::RelationType& r, v1::RelationType* out);
ontology::EventType FromProto(const v1::EventType& e);
void ToProto(const ontology::EventType& e, v1::EventType* out);

}  // namespace qstrr::server

#endif  // QSTRR_SERVER_CONVERT_H_
