// SPDX-License-Identifier: Apache-2.0
// Where the CLI's requests are answered: in-process through the api handlers, or remotely
// over gRPC (evasion.v1.EvasionService). Both return the api's absl::Status codes and
// messages unchanged, so output and exit codes match. Every call carries a deadline
// (--timeout): remote as the gRPC deadline, in-process as the core's Interrupt.
// A Backend is used from one thread.
#ifndef EVASION_CLIENT_BACKEND_H_
#define EVASION_CLIENT_BACKEND_H_

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "api/handlers.h"
#include "evasion/v1/evasion.pb.h"

namespace evasion::cli {

class Backend {
 public:
  virtual ~Backend() = default;
  virtual absl::StatusOr<v1::ComputeStrategyResponse> ComputeStrategy(
      const v1::ComputeStrategyRequest& request) = 0;
  virtual absl::StatusOr<v1::InterceptTimeResponse> InterceptTime(
      const v1::InterceptTimeRequest& request) = 0;
  virtual absl::StatusOr<v1::UpperBoundResponse> UpperBound(
      const v1::UpperBoundRequest& request) = 0;
  virtual absl::StatusOr<v1::CaptureTourResponse> CaptureTour(
      const v1::CaptureTourRequest& request) = 0;
  virtual absl::StatusOr<v1::PlanCaptureResponse> PlanCapture(
      const v1::PlanCaptureRequest& request) = 0;
  // ComputeStrategyBatch: remote, one stream carrying every request (docs/service.md,
  // "Batch stream"); in-process, the requests one after the other. `on_item` gets each
  // item in request order as it arrives (its result, or its error as a google.rpc.Status
  // with a BadRequest detail naming the field). The status is the call's own: OK, or why
  // it ended early (deadline, --batch-max-items, ...); an item's error is not it. --timeout
  // bounds the whole call.
  using BatchItemFn = std::function<void(const v1::ComputeStrategyBatchItem&)>;
  virtual absl::Status ComputeStrategyBatch(const std::vector<v1::ComputeStrategyRequest>& requests,
                                            const BatchItemFn& on_item) = 0;
};

// How to reach a server. Plaintext unless a CA or a client certificate is given; then
// TLS, trusting `ca_pem` (the system roots when empty). A non-empty token goes with every
// call as metadata `authorization: Bearer <token>`.
struct RemoteTarget {
  std::string server;  // HOST:PORT
  bool tls = false;
  std::string ca_pem;             // --tls-ca
  std::string cert_pem, key_pem;  // --tls-cert, --tls-key (client certificate)
  std::string token;              // --token-file or EVASION_TOKEN
  // --lb: "round_robin" balances over every address of `server` (e.g. dns:///HOST:PORT,
  // one A record per replica) and retries UNAVAILABLE; "pick_first" (gRPC's default) uses
  // one address.
  std::string lb_policy = "pick_first";
};

// Reads the files named by the CLI's flags into a RemoteTarget. The token comes from
// `token_file` (its first non-blank line) or else from `env_token`. Errors: InvalidArgument
// naming the flag (unreadable file, --tls-cert without --tls-key, ...); never the token.
absl::StatusOr<RemoteTarget> LoadRemoteTarget(const std::string& server, const std::string& tls_ca,
                                              const std::string& tls_cert,
                                              const std::string& tls_key,
                                              const std::string& token_file, const char* env_token);

// REQUIRES: timeout_seconds > 0 and finite (see ValidateTimeout).
std::unique_ptr<Backend> MakeLocalBackend(const api::Limits& limits, double timeout_seconds);
std::unique_ptr<Backend> MakeRemoteBackend(const RemoteTarget& target, double timeout_seconds);
// `target` is HOST:PORT; the channel is plaintext (loopback / trusted network).
std::unique_ptr<Backend> MakeRemoteBackend(const std::string& target, double timeout_seconds);

// grpc.health.v1.Health/Check against `target`. Returns the serving status name
// ("SERVING", "NOT_SERVING", ...) or the RPC error.
absl::StatusOr<std::string> CheckHealth(const RemoteTarget& target, const std::string& service,
                                        double timeout_seconds);
absl::StatusOr<std::string> CheckHealth(const std::string& target, const std::string& service,
                                        double timeout_seconds,
                                        const std::string& lb_policy = "pick_first");

// --timeout must be finite and > 0 (and at most a day, so the deadline is representable).
absl::Status ValidateTimeout(double timeout_seconds);
// --server must look like HOST:PORT with a port in 1..65535.
absl::Status ValidateServer(const std::string& target);

}  // namespace evasion::cli

#endif  // EVASION_CLIENT_BACKEND_H_
