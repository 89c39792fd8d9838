// SPDX-License-Identifier: Apache-2.0
#include "server/auth.h"

#include <openssl/crypto.h>
#include <openssl/sha.h>

#include <fstream>
#include <sstream>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"

namespace evasion::server {
namespace {

constexpr std::size_t kMaxTokenLength = 4096;
constexpr std::string_view kScheme = "Bearer ";

}  // namespace

absl::StatusOr<std::vector<std::string>> ParseTokenFile(const std::string& contents,
                                                        const std::string& path) {
  std::vector<std::string> tokens;
  int line_number = 0;
  for (absl::string_view line : absl::StrSplit(contents, '\n')) {
    ++line_number;
    line = absl::StripAsciiWhitespace(line);
    if (line.empty() || line.front() == '#') continue;
    if (line.size() > kMaxTokenLength) {
      return absl::InvalidArgumentError(absl::StrCat("--auth-token-file ", path, ": line ",
                                                     line_number, " is longer than ",
                                                     kMaxTokenLength, " characters"));
    }
    for (char c : line) {
      if (c <= ' ' || c > '~') {
        return absl::InvalidArgumentError(
            absl::StrCat("--auth-token-file ", path, ": line ", line_number,
                         " holds a space or a non-printable character (one token per line)"));
      }
    }
    tokens.emplace_back(line);
  }
  if (tokens.empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat("--auth-token-file ", path, " holds no token (one per line)"));
  }
  return tokens;
}

absl::StatusOr<std::size_t> TokenSet::Load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return absl::InvalidArgumentError(absl::StrCat("--auth-token-file ", path, " cannot be read"));
  }
  std::ostringstream contents;
  contents << in.rdbuf();
  absl::StatusOr<std::vector<std::string>> tokens = ParseTokenFile(contents.str(), path);
  if (!tokens.ok()) return tokens.status();
  auto digests = std::make_shared<std::vector<Digest>>();
  digests->reserve(tokens->size());
  for (std::string& t : *tokens) {
    Digest d;
    SHA256(reinterpret_cast<const unsigned char*>(t.data()), t.size(), d.data());
    digests->push_back(d);
    OPENSSL_cleanse(t.data(), t.size());
  }
  const std::size_t count = digests->size();
  std::lock_guard<std::mutex> lock(mu_);
  digests_ = std::move(digests);
  return count;
}

bool TokenSet::enabled() const {
  std::lock_guard<std::mutex> lock(mu_);
  return digests_ != nullptr;
}

absl::Status TokenSet::Check(std::string_view authorization) const {
  std::shared_ptr<const std::vector<Digest>> digests;
  {
    std::lock_guard<std::mutex> lock(mu_);
    digests = digests_;
  }
  if (digests == nullptr) return absl::OkStatus();
  if (authorization.empty()) {
    return absl::UnauthenticatedError(
        "missing authorization: send the header 'authorization: Bearer <token>'");
  }
  if (authorization.size() <= kScheme.size() ||
      !absl::EqualsIgnoreCase(absl::string_view(authorization.data(), kScheme.size()),
                              absl::string_view(kScheme.data(), kScheme.size()))) {
    return absl::UnauthenticatedError(
        "authorization must be 'Bearer <token>' (another scheme or no token was sent)");
  }
  const std::string_view token = authorization.substr(kScheme.size());
  Digest got;
  SHA256(reinterpret_cast<const unsigned char*>(token.data()), token.size(), got.data());
  // Compare with every token, without an early exit, so the time does not tell which
  // (or whether a prefix) matched.
  int match = 0;
  for (const Digest& d : *digests) {
    match |= CRYPTO_memcmp(d.data(), got.data(), got.size()) == 0 ? 1 : 0;
  }
  if (match == 0)
    return absl::UnauthenticatedError("authorization: the bearer token is not accepted");
  return absl::OkStatus();
}

}  // namespace evasion::server
