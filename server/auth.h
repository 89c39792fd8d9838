// SPDX-License-Identifier: Apache-2.0
// Bearer-token authentication (--auth-token-file): the set of accepted tokens, read from a
// file (one per line) at start and again on SIGHUP, and the check of an `authorization`
// header value against it in constant time (SHA-256 of each side, compared with
// CRYPTO_memcmp against every token). Thread-safe: Check() may run on any thread while
// Load() swaps in a new set. No token value is ever logged or put in a message.
#ifndef EVASION_SERVER_AUTH_H_
#define EVASION_SERVER_AUTH_H_

#include <array>
#include <cstddef>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace evasion::server {

class TokenSet final {
 public:
  TokenSet() = default;
  TokenSet(const TokenSet&) = delete;
  TokenSet& operator=(const TokenSet&) = delete;

  // Reads `path`: one token per line; blank lines and lines starting with '#' are skipped,
  // surrounding spaces and a trailing '\r' are trimmed. A token must be 1..4096 printable
  // ASCII characters without spaces. On error (InvalidArgument naming the path and line,
  // never the token) the previous set stays in force. Returns the number of tokens.
  absl::StatusOr<std::size_t> Load(const std::string& path);

  // OK when `authorization` is "Bearer <token>" (scheme case-insensitive) for a token of
  // the set. Otherwise Unauthenticated: a missing header, another scheme, or a token not
  // in the set, each with its own message. Always OK before the first Load().
  absl::Status Check(std::string_view authorization) const;

  bool enabled() const;

 private:
  using Digest = std::array<unsigned char, 32>;
  mutable std::mutex mu_;
  std::shared_ptr<const std::vector<Digest>> digests_;
};

// The tokens of `contents` (the file format of TokenSet::Load); `path` names errors.
absl::StatusOr<std::vector<std::string>> ParseTokenFile(const std::string& contents,
                                                        const std::string& path);

}  // namespace evasion::server

#endif  // EVASION_SERVER_AUTH_H_
