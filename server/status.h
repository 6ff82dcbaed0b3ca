// The one place where absl::Status becomes grpc::Status, and the page tokens every listing uses.
#ifndef QSTRR_SERVER_STATUS_H_
#define QSTRR_SERVER_STATUS_H_

#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "grpcpp/support/status.h"

namespace qstrr::server {

// The canonical codes match one to one; the message is kept.
grpc::Status ToGrpcStatus(const absl::Status& status);

// Page tokens are opaque to clients: `kind` and the position, base64url-encoded.
std::string EncodePageToken(absl::string_view kind, absl::string_view position);
// The position; INVALID_ARGUMENT when the token was not made by EncodePageToken for `kind`.
absl::StatusOr<std::string> DecodePageToken(absl::string_view kind, absl::string_view token);

// A page size: `requested` if in [1, max], `fallback` when 0; INVALID_ARGUMENT otherwise.
absl::StatusOr<int> PageSize(int requested, int fallback, int max);

}  // namespace qstrr::server

#endif  // QSTRR_SERVER_STATUS_H_
