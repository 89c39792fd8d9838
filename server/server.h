// SPDX-License-Identifier: Apache-2.0
// EvasionServer: owns the three listeners (gRPC with health and reflection, HTTP/JSON,
// Prometheus /metrics), the dispatcher and the metrics, and runs the graceful shutdown
// (stop accepting, drain for --drain-seconds, then cancel what is left). Start() and
// Shutdown() are called from one controlling thread; the listeners are thread-safe.
#ifndef EVASION_SERVER_SERVER_H_
#define EVASION_SERVER_SERVER_H_

#include <atomic>
#include <memory>

#include "absl/status/status.h"
#include "server/auth.h"
#include "server/options.h"
#include "server/tls.h"

namespace grpc {
class Server;
}  // namespace grpc
namespace prometheus {
class Exposer;
}  // namespace prometheus

namespace evasion::server {

class Dispatcher;
class EvasionGrpcService;
class HealthService;
class HttpService;
class ListenerCheck;
class Metrics;

// The service name registered with grpc.health.v1.
inline constexpr char kServiceName[] = "evasion.v1.EvasionService";

class EvasionServer final {
 public:
  explicit EvasionServer(ServerOptions options);
  ~EvasionServer();  // Shutdown() if still running.
  EvasionServer(const EvasionServer&) = delete;
  EvasionServer& operator=(const EvasionServer&) = delete;

  // Validates the options, binds every listener and starts serving.
  absl::Status Start();
  // Stops accepting, waits up to --drain-seconds for in-flight calls, cancels the rest
  // (they end with UNAVAILABLE or CANCELLED) and joins every thread. Idempotent.
  void Shutdown();

  // Reads --auth-token-file again (SIGHUP). On error the previous tokens stay in force.
  // No-op without the flag. Thread-safe.
  absl::Status ReloadTokens();

  // Bound ports (useful with port 0); -1 for a disabled listener.
  int grpc_port() const { return grpc_port_; }
  int http_port() const { return http_port_; }
  int metrics_port() const { return metrics_port_; }
  const Metrics& metrics() const { return *metrics_; }

 private:
  const ServerOptions options_;
  std::atomic<bool> ready_{false};
  std::atomic<bool> abort_{false};
  bool started_ = false;
  bool stopped_ = false;
  int grpc_port_ = -1;
  int http_port_ = -1;
  int metrics_port_ = -1;
  std::shared_ptr<const TlsFiles> tls_;
  TokenSet tokens_;
  std::unique_ptr<Metrics> metrics_;
  std::unique_ptr<Dispatcher> dispatcher_;
  std::unique_ptr<EvasionGrpcService> grpc_service_;
  std::unique_ptr<HealthService> health_;
  std::unique_ptr<grpc::Server> grpc_server_;
  std::unique_ptr<HttpService> http_;
  std::unique_ptr<prometheus::Exposer> exposer_;
  std::unique_ptr<ListenerCheck> listener_check_;  // null with --listener-check-interval-ms 0
};

}  // namespace evasion::server

#endif  // EVASION_SERVER_SERVER_H_
