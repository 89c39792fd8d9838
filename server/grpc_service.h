// evasion.v1.EvasionService over gRPC (callback API): each RPC builds a CallControl from
// its CallbackServerContext (deadline, IsCancelled), submits the request to the
// Dispatcher's compute queue and returns; the worker that computes it finishes the call.
// No gRPC thread waits for a computation. Thread-safe; holds only pointers.
#ifndef EVASION_SERVER_GRPC_SERVICE_H_
#define EVASION_SERVER_GRPC_SERVICE_H_

#include <atomic>
#include <cstdint>

#include "evasion/v1/evasion.grpc.pb.h"
#include "server/auth.h"
#include "server/dispatch.h"

namespace evasion::server {

class EvasionGrpcService final : public v1::EvasionService::CallbackService {
 public:
  // `dispatcher` and `abort` must outlive the service. Deadlines beyond
  // `max_deadline_ms` are shortened to it. With `tokens` (which must outlive the service)
  // every call needs metadata `authorization: Bearer <token>` (health and reflection are
  // other services and stay open).
  EvasionGrpcService(Dispatcher* dispatcher, const std::atomic<bool>* abort,
                     int64_t max_deadline_ms, const TokenSet* tokens = nullptr)
      : dispatcher_(dispatcher),
        abort_(abort),
        max_deadline_ms_(max_deadline_ms),
        tokens_(tokens) {}

  grpc::ServerUnaryReactor* ComputeStrategy(grpc::CallbackServerContext* context,
                                            const v1::ComputeStrategyRequest* request,
                                            v1::ComputeStrategyResponse* response) override;
  grpc::ServerUnaryReactor* InterceptTime(grpc::CallbackServerContext* context,
                                          const v1::InterceptTimeRequest* request,
                                          v1::InterceptTimeResponse* response) override;
  grpc::ServerUnaryReactor* UpperBound(grpc::CallbackServerContext* context,
                                       const v1::UpperBoundRequest* request,
                                       v1::UpperBoundResponse* response) override;
  grpc::ServerUnaryReactor* CaptureTour(grpc::CallbackServerContext* context,
                                        const v1::CaptureTourRequest* request,
                                        v1::CaptureTourResponse* response) override;
  grpc::ServerUnaryReactor* PlanCapture(grpc::CallbackServerContext* context,
                                        const v1::PlanCaptureRequest* request,
                                        v1::PlanCaptureResponse* response) override;

 private:
  template <class Request, class Response>
  grpc::ServerUnaryReactor* Serve(grpc::CallbackServerContext* context,
                                  const Request* request, Response* response);
  CallControl ControlFor(grpc::CallbackServerContext* context) const;

  Dispatcher* dispatcher_;
  const std::atomic<bool>* abort_;
  int64_t max_deadline_ms_;
  const TokenSet* tokens_;
};

}  // namespace evasion::server

#endif  // EVASION_SERVER_GRPC_SERVICE_H_
