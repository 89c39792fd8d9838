// SPDX-License-Identifier: Apache-2.0
// grpc.health.v1.Health over the callback API, in place of gRPC's default service so that
// shutdown can end Watch streams: Shutdown() sends NOT_SERVING to every open Watch, then
// finishes it with OK, so an idle Watch does not hold the server for the whole drain.
// Check and Watch answer from memory on gRPC's thread. Thread-safe.
#ifndef EVASION_SERVER_HEALTH_SERVICE_H_
#define EVASION_SERVER_HEALTH_SERVICE_H_

#include <map>
#include <mutex>
#include <set>
#include <string>

#include "grpc/health/v1/health.grpc.pb.h"

namespace evasion::server {

class HealthService final : public grpc::health::v1::Health::CallbackService {
 public:
  using ServingStatus = grpc::health::v1::HealthCheckResponse::ServingStatus;

  HealthService() = default;
  HealthService(const HealthService&) = delete;
  HealthService& operator=(const HealthService&) = delete;

  // Sets `service`'s status ("" is the server as a whole) and sends it to its Watch
  // streams. Ignored after Shutdown().
  void SetServingStatus(const std::string& service, bool serving);
  // Every known service becomes NOT_SERVING, every Watch stream receives that and is then
  // finished with OK; later Watch calls get NOT_SERVING and end at once.
  void Shutdown();

  grpc::ServerUnaryReactor* Check(grpc::CallbackServerContext* context,
                                  const grpc::health::v1::HealthCheckRequest* request,
                                  grpc::health::v1::HealthCheckResponse* response) override;
  grpc::ServerWriteReactor<grpc::health::v1::HealthCheckResponse>* Watch(
      grpc::CallbackServerContext* context,
      const grpc::health::v1::HealthCheckRequest* request) override;

 private:
  class WatchReactor;
  // The status a Watch on `service` reports: SERVICE_UNKNOWN for a name never set.
  ServingStatus StatusLocked(const std::string& service) const;
  void Remove(WatchReactor* reactor);

  std::mutex mu_;
  std::map<std::string, ServingStatus> statuses_;
  std::set<WatchReactor*> watchers_;
  bool shut_down_ = false;
};

}  // namespace evasion::server

#endif  // EVASION_SERVER_HEALTH_SERVICE_H_
