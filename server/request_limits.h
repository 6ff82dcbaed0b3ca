// The limits every request is held to before it is converted (docs/api.md, "Limits"): the
// length of each of its strings, and the size of its shapes. Checked first by each handler, so
// that no later message quotes an oversized string and no oversized shape reaches geometry.
#ifndef QSTRR_SERVER_REQUEST_LIMITS_H_
#define QSTRR_SERVER_REQUEST_LIMITS_H_

#include <cstddef>
#include <cstdint>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "google/protobuf/message.h"
#include "grpcpp/support/status.h"
#include "qstrr/v1/shape.pb.h"

namespace qstrr::server {

// The most bytes a string field of that name may hold: ontology::kMaxOntologyTextLength for
// `text`, kMaxDocLength for `doc` and `page_token`, kMaxLabelLength for `label`, `source` and
// `material`, kMaxIdLength for `id` and fields ending in `_id` or `_ids` (but `frame_id`), and
// kMaxNameLength for every other one.
std::size_t MaxStringLength(absl::string_view field_name);

// OK when every string in `request` (nested messages and repeated fields included, bytes
// fields aside) is within MaxStringLength of its field; else INVALID_ARGUMENT naming the field
// by its path ("entity.concept_name", "reports[2].label") with the length, the limit and a
// bounded prefix of the string.
absl::Status CheckStringLimits(const google::protobuf::Message& request);

// The same as a grpc::Status, for the first line of a handler.
grpc::Status CheckRequest(const google::protobuf::Message& request);

// The most vertices (points, for a convex hull and the rings of a polygon) and triangles a
// shape may have (qstrrd --max_shape_points, --max_shape_triangles).
struct ShapeLimits {
  int64_t max_points = 1'000'000;
  int64_t max_triangles = 1'000'000;
};

// OK when `shape` is within `limits`; else RESOURCE_EXHAUSTED naming `field`, the count and
// the limit. Counts only (no copy of the data): cheap enough to run before the conversion.
absl::Status CheckShapeSize(const v1::Shape& shape, const ShapeLimits& limits,
                            absl::string_view field);

}  // namespace qstrr::server

#endif  // QSTRR_SERVER_REQUEST_LIMITS_H_
