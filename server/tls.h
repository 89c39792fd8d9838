// SPDX-License-Identifier: Apache-2.0
// TLS for the gRPC and HTTP listeners (--tls-cert, --tls-key, --tls-client-ca): the PEM
// files are read and checked once at start (the key matches the certificate, the CA
// parses), then handed to gRPC's SSL server credentials and to the HTTP server. They are
// not reloaded (docs/security.md: restart to rotate certificates). Value type;
// thread-safe to read.
#ifndef EVASION_SERVER_TLS_H_
#define EVASION_SERVER_TLS_H_

#include <memory>
#include <string>

#include "absl/status/statusor.h"

namespace grpc {
class ServerCredentials;
}  // namespace grpc

namespace evasion::server {

struct ServerOptions;

struct TlsFiles {
  std::string cert_path, key_path, client_ca_path;  // client_ca_path empty: no mutual TLS
  std::string cert_pem, key_pem, client_ca_pem;
  bool mutual() const { return !client_ca_path.empty(); }
};

// The files of `options`, read and checked; nullopt-like empty pointer when TLS is off.
// Errors: InvalidArgument naming the flag and the path (unreadable, not PEM, key does not
// match the certificate).
absl::StatusOr<std::shared_ptr<const TlsFiles>> LoadTlsFiles(const ServerOptions& options);

// gRPC server credentials: SSL with `files` (client certificates required and verified
// when mutual), or insecure when `files` is null.
std::shared_ptr<grpc::ServerCredentials> GrpcServerCredentials(const TlsFiles* files);

}  // namespace evasion::server

#endif  // EVASION_SERVER_TLS_H_
