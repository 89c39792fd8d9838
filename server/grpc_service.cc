#include "server/grpc_service.h"

#include <chrono>

#include "server/status_mapping.h"

namespace evasion::server {

CallControl EvasionGrpcService::ControlFor(grpc::CallbackServerContext* context) const {
  CallControl control;
  control.abort = abort_;
  const auto system_deadline = context->deadline();
  if (system_deadline != std::chrono::system_clock::time_point::max()) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        system_deadline - std::chrono::system_clock::now());
    control.deadline_ms = std::max<int64_t>(0, left.count());
  } else {
    control.deadline_ms = max_deadline_ms_;
  }
  control.deadline = DeadlineAfter(control.deadline_ms, max_deadline_ms_);
  control.deadline_ms = std::min(control.deadline_ms, max_deadline_ms_);
  // gRPC also marks a call cancelled when its deadline passes (here or, a little
  // earlier, at the client); CheckCall reports that as DEADLINE_EXCEEDED.
  control.client_gone = [context]() { return context->IsCancelled(); };
  return control;
}

template <class Request, class Response>
grpc::ServerUnaryReactor* EvasionGrpcService::Serve(grpc::CallbackServerContext* context,
                                                    const Request* request,
                                                    Response* response) {
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  if (tokens_ != nullptr) {
    const auto& metadata = context->client_metadata();
    const auto it = metadata.find("authorization");
    const std::string_view header =
        it == metadata.end() ? std::string_view()
                             : std::string_view(it->second.data(), it->second.size());
    if (absl::Status s = tokens_->Check(header); !s.ok()) {
      dispatcher_->RecordRejected(MethodTraits<Request>::kName, Transport::kGrpc, s,
                                  Clock::now());
      reactor->Finish(ToGrpcStatus(s));
      return reactor;
    }
  }
  // `request` and `response` live until Finish; Finish may be called from any thread.
  dispatcher_->Submit(Transport::kGrpc, request, response, ControlFor(context),
                      [reactor](const absl::Status& status) {
                        reactor->Finish(status.ok() ? grpc::Status::OK : ToGrpcStatus(status));
                      });
  return reactor;
}

grpc::ServerUnaryReactor* EvasionGrpcService::ComputeStrategy(
    grpc::CallbackServerContext* context, const v1::ComputeStrategyRequest* request,
    v1::ComputeStrategyResponse* response) {
  return Serve(context, request, response);
}

grpc::ServerUnaryReactor* EvasionGrpcService::InterceptTime(
    grpc::CallbackServerContext* context, const v1::InterceptTimeRequest* request,
    v1::InterceptTimeResponse* response) {
  return Serve(context, request, response);
}

grpc::ServerUnaryReactor* EvasionGrpcService::UpperBound(grpc::CallbackServerContext* context,
                                                         const v1::UpperBoundRequest* request,
                                                         v1::UpperBoundResponse* response) {
  return Serve(context, request, response);
}

grpc::ServerUnaryReactor* EvasionGrpcService::CaptureTour(
    grpc::CallbackServerContext* context, const v1::CaptureTourRequest* request,
    v1::CaptureTourResponse* response) {
  return Serve(context, request, response);
}

grpc::ServerUnaryReactor* EvasionGrpcService::PlanCapture(
    grpc::CallbackServerContext* context, const v1::PlanCaptureRequest* request,
    v1::PlanCaptureResponse* response) {
  return Serve(context, request, response);
}

}  // namespace evasion::server
