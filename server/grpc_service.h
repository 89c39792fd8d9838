// evasion.v1.EvasionService over gRPC (synchronous API): each RPC builds a CallControl
// from its ServerContext (deadline, IsCancelled) and hands the request to the Dispatcher.
// Thread-safe; holds only pointers to the shared dispatcher and shutdown flag.
#ifndef EVASION_SERVER_GRPC_SERVICE_H_
#define EVASION_SERVER_GRPC_SERVICE_H_

#include <atomic>
#include <cstdint>

#include "evasion/v1/evasion.grpc.pb.h"
#include "server/dispatch.h"

namespace evasion::server {

class EvasionGrpcService final : public v1::EvasionService::Service {
 public:
  // `dispatcher` and `abort` must outlive the service. Deadlines beyond
  // `max_deadline_ms` are shortened to it.
  EvasionGrpcService(Dispatcher* dispatcher, const std::atomic<bool>* abort,
                     int64_t max_deadline_ms)
      : dispatcher_(dispatcher), abort_(abort), max_deadline_ms_(max_deadline_ms) {}

  grpc::Status ComputeStrategy(grpc::ServerContext* context,
                               const v1::ComputeStrategyRequest* request,
                               v1::ComputeStrategyResponse* response) override;
  grpc::Status InterceptTime(grpc::ServerContext* context,
                             const v1::InterceptTimeRequest* request,
                             v1::InterceptTimeResponse* response) override;
  grpc::Status UpperBound(grpc::ServerContext* context, const v1::UpperBoundRequest* request,
                          v1::UpperBoundResponse* response) override;
  grpc::Status CaptureTour(grpc::ServerContext* context,
                           const v1::CaptureTourRequest* request,
                           v1::CaptureTourResponse* response) override;
  grpc::Status PlanCapture(grpc::ServerContext* context,
                           const v1::PlanCaptureRequest* request,
                           v1::PlanCaptureResponse* response) override;

 private:
  template <class Request, class Response>
  grpc::Status Serve(grpc::ServerContext* context, const Request& request,
                     Response* response);
  CallControl ControlFor(grpc::ServerContext* context) const;

  Dispatcher* dispatcher_;
  const std::atomic<bool>* abort_;
  int64_t max_deadline_ms_;
};

}  // namespace evasion::server

#endif  // EVASION_SERVER_GRPC_SERVICE_H_
