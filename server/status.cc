#include "server/status.h"

#include "absl/strings/escaping.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "openssl/crypto.h"
#include "openssl/evp.h"
#include "openssl/hmac.h"

namespace qstrr::server {

grpc::Status ToGrpcStatus(const absl::Status& status) {
  if (status.ok()) return grpc::Status::OK;
  return grpc::Status(static_cast<grpc::StatusCode>(status.code()), std::string(status.message()));
}

std::string PageTokens::Mac(absl::string_view payload) const {
  unsigned char mac[EVP_MAX_MD_SIZE];
  unsigned int size = 0;
  ::HMAC(EVP_sha256(), key_.data(), static_cast<int>(key_.size()),
         reinterpret_cast<const unsigned char*>(payload.data()), payload.size(), mac, &size);
  return std::string(reinterpret_cast<const char*>(mac), size);
}

std::string PageTokens::Encode(absl::string_view kind, absl::string_view position) const {
  const std::string payload = absl::StrCat(kind, ":", position);
  return absl::StrCat(absl::WebSafeBase64Escape(payload), ".",
                      absl::WebSafeBase64Escape(Mac(payload)));
}

absl::StatusOr<std::string> PageTokens::Decode(absl::string_view kind,
                                               absl::string_view token) const {
  const std::size_t dot = token.find('.');
  std::string payload, mac;
  // Only the canonical encoding: base64 leaves bits unused in a last character, and a token
  // with them changed would decode to the same bytes.
  if (dot == absl::string_view::npos ||
      !absl::WebSafeBase64Unescape(token.substr(0, dot), &payload) ||
      !absl::WebSafeBase64Unescape(token.substr(dot + 1), &mac) ||
      absl::WebSafeBase64Escape(payload) != token.substr(0, dot) ||
      absl::WebSafeBase64Escape(mac) != token.substr(dot + 1)) {
    return absl::InvalidArgumentError("page_token: not a token this server issued");
  }
  const std::string expected = Mac(payload);
  if (mac.size() != expected.size() ||
      CRYPTO_memcmp(mac.data(), expected.data(), mac.size()) != 0) {
    return absl::InvalidArgumentError("page_token: not a token this server issued");
  }
  const std::string prefix = absl::StrCat(kind, ":");
  if (!absl::StartsWith(payload, prefix)) {
    return absl::InvalidArgumentError(
        "page_token: not a token from a previous page of this listing");
  }
  return payload.substr(prefix.size());
}

absl::StatusOr<int> PageSize(int requested, int fallback, int max) {
  if (requested == 0) return fallback;
  if (requested < 0 || requested > max) {
    return absl::InvalidArgumentError(
        absl::StrCat("page_size ", requested, " is outside [1, ", max, "]"));
  }
  return requested;
}

}  // namespace qstrr::server
