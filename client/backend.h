// Where the CLI's requests are answered: in-process through the api handlers, or remotely
// over gRPC (evasion.v1.EvasionService). Both return the api's absl::Status codes and
// messages unchanged, so output and exit codes match. Every call carries a deadline
// (--timeout): remote as the gRPC deadline, in-process as the core's Interrupt.
// A Backend is used from one thread.
#ifndef EVASION_CLIENT_BACKEND_H_
#define EVASION_CLIENT_BACKEND_H_

#include <memory>
#include <string>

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
};

// REQUIRES: timeout_seconds > 0 and finite (see ValidateTimeout).
std::unique_ptr<Backend> MakeLocalBackend(const api::Limits& limits, double timeout_seconds);
// `target` is HOST:PORT (or a gRPC name such as dns:///HOST:PORT); the channel is insecure
// (loopback / trusted network). lb_policy "round_robin" balances over every address of the
// target and retries UNAVAILABLE (--lb); "pick_first" (gRPC's default) uses one address.
std::unique_ptr<Backend> MakeRemoteBackend(const std::string& target, double timeout_seconds,
                                           const std::string& lb_policy = "pick_first");

// grpc.health.v1.Health/Check against `target`. Returns the serving status name
// ("SERVING", "NOT_SERVING", ...) or the RPC error.
absl::StatusOr<std::string> CheckHealth(const std::string& target, const std::string& service,
                                        double timeout_seconds,
                                        const std::string& lb_policy = "pick_first");

// --timeout must be finite and > 0 (and at most a day, so the deadline is representable).
absl::Status ValidateTimeout(double timeout_seconds);
// --server must look like HOST:PORT with a port in 1..65535.
absl::Status ValidateServer(const std::string& target);

}  // namespace evasion::cli

#endif  // EVASION_CLIENT_BACKEND_H_
