// The one place where absl::Status becomes grpc::Status, and the page tokens every listing uses.
#ifndef QSTRR_SERVER_STATUS_H_
#define QSTRR_SERVER_STATUS_H_

#include <string>
#include <utility>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "grpcpp/support/status.h"

namespace qstrr::server {

// The canonical codes match one to one; the message is kept.
grpc::Status ToGrpcStatus(const absl::Status& status);

// Page tokens: opaque to clients and authenticated, so that an edited token, or one another
// server (another store) issued, is refused instead of read as some other cursor. A token is
// base64url("kind:position") "." base64url(HMAC-SHA256(key, "kind:position")), the key the
// store's secret (Store::PageTokenKey), so tokens stay valid across restarts.
//
// Thread safety: const after construction; shared by the services.
class PageTokens {
 public:
  // `key`: at least 16 bytes.
  explicit PageTokens(std::string key) : key_(std::move(key)) {}

  std::string Encode(absl::string_view kind, absl::string_view position) const;
  // The position. INVALID_ARGUMENT "page_token: not a token this server issued" for a token
  // whose MAC does not match (edited, truncated, another store's), and "page_token: not a
  // token from a previous page of this listing" for one of another kind of listing.
  absl::StatusOr<std::string> Decode(absl::string_view kind, absl::string_view token) const;

 private:
  std::string Mac(absl::string_view payload) const;
  const std::string key_;
};

// A page size: `requested` if in [1, max], `fallback` when 0; INVALID_ARGUMENT otherwise.
absl::StatusOr<int> PageSize(int requested, int fallback, int max);

}  // namespace qstrr::server

#endif  // QSTRR_SERVER_STATUS_H_
