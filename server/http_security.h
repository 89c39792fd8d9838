// SPDX-License-Identifier: Apache-2.0
// HttpSecurity: TLS (optionally mutual) and an authorization hook for the HTTP/JSON port.
// A plain value type filled by whoever reads the security flags; HttpService reads it once
// at Start(). `authorize` must be thread-safe: it runs on the HTTP I/O threads.
#ifndef EVASION_SERVER_HTTP_SECURITY_H_
#define EVASION_SERVER_HTTP_SECURITY_H_

#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "absl/status/status.h"

namespace evasion::server {

struct HttpTlsConfig {
  // PEM text (not file names): the server's certificate chain and its private key.
  // REQUIRES: both non-empty and matching.
  std::string cert_chain_pem;
  std::string private_key_pem;
  // PEM CA certificates. Non-empty: mutual TLS; every client must present a certificate
  // that verifies against them, or the handshake fails. Default: empty (no client
  // certificate asked for).
  std::string client_ca_pem;
};

struct HttpSecurity {
  // TLS on the HTTP port. Default: none (plaintext).
  std::optional<HttpTlsConfig> tls;
  // Runs before every /v1/ route (never for /healthz, /readyz) with the request's
  // Authorization header ("" when absent). A non-OK status refuses the request with
  // HTTP 401, code UNAUTHENTICATED, and the status's message. Default: empty (allow all).
  std::function<absl::Status(std::string_view authorization_header)> authorize;
};

}  // namespace evasion::server

#endif  // EVASION_SERVER_HTTP_SECURITY_H_
