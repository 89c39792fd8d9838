// evasion.v1.EvasionService over gRPC (callback API): each RPC builds a CallControl from
// its CallbackServerContext (deadline, IsCancelled), submits the request to the
// Dispatcher's compute queue and returns; the worker that computes it finishes the call.
// No gRPC thread waits for a computation. InterceptTime is served raw: its response is
// encoded by api/wire.h from the core's result. Thread-safe; holds only pointers.
#ifndef EVASION_SERVER_GRPC_SERVICE_H_
#define EVASION_SERVER_GRPC_SERVICE_H_

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>

#include "evasion/v1/evasion.grpc.pb.h"
#include "google/protobuf/arena.h"
#include "grpcpp/support/byte_buffer.h"
#include "grpcpp/support/message_allocator.h"
#include "server/auth.h"
#include "server/dispatch.h"

namespace evasion::server {

// A request on a protobuf Arena whose first block lives in this object: one heap
// allocation per call instead of one per repeated Point. 8 KiB hold a request of about
// 200 evaders; larger ones continue on the heap. Not copyable or movable (the Arena
// points into it).
template <class Request>
class ArenaRequest {
 public:
  ArenaRequest()
      : arena_(Options(block_, sizeof(block_))),
        request_(google::protobuf::Arena::CreateMessage<Request>(&arena_)) {}
  ArenaRequest(const ArenaRequest&) = delete;
  ArenaRequest& operator=(const ArenaRequest&) = delete;
  Request* get() const { return request_; }

 private:
  static google::protobuf::ArenaOptions Options(char* block, std::size_t size) {
    google::protobuf::ArenaOptions options;
    options.initial_block = block;
    options.initial_block_size = size;
    return options;
  }
  alignas(16) char block_[8192];
  google::protobuf::Arena arena_;
  Request* request_;
};

// Gives each call's request an ArenaRequest. The response stays on the heap, so that the
// handler's heap result is swapped in (an Arena message would turn the swap into a deep
// copy). Thread-safe (stateless).
template <class Request, class Response>
class ArenaRequestAllocator final : public grpc::MessageAllocator<Request, Response> {
 public:
  grpc::MessageHolder<Request, Response>* AllocateMessages() override { return new Holder; }

 private:
  class Holder final : public grpc::MessageHolder<Request, Response> {
   public:
    Holder() {
      this->set_request(request_.get());
      this->set_response(&response_);
    }
    void Release() override { delete this; }

   private:
    ArenaRequest<Request> request_;
    Response response_;
  };
};

// The service: every method through the generated callback API, but InterceptTime raw
// (its request and response as bytes), so that its answer is encoded straight from the
// core's result (api/wire.h) rather than built as a message of 2n sub-messages and then
// serialized: that took about a third of a call's instructions at n = 100.
using EvasionServiceBase = v1::EvasionService::WithCallbackMethod_ComputeStrategy<
    v1::EvasionService::WithRawCallbackMethod_InterceptTime<
        v1::EvasionService::WithCallbackMethod_UpperBound<
            v1::EvasionService::WithCallbackMethod_CaptureTour<
                v1::EvasionService::WithCallbackMethod_PlanCapture<
                    v1::EvasionService::Service>>>>>;

class EvasionGrpcService final : public EvasionServiceBase {
 public:
  // `dispatcher` and `abort` must outlive the service. Deadlines beyond
  // `max_deadline_ms` are shortened to it (however large the grpc-timeout); a call without
  // a deadline gets `default_deadline_ms`. With `tokens` (which must outlive the service)
  // every call needs metadata `authorization: Bearer <token>` (health and reflection are
  // other services and stay open).
  EvasionGrpcService(Dispatcher* dispatcher, const std::atomic<bool>* abort,
                     int64_t max_deadline_ms, int64_t default_deadline_ms,
                     const TokenSet* tokens = nullptr)
      : dispatcher_(dispatcher),
        abort_(abort),
        max_deadline_ms_(max_deadline_ms),
        default_deadline_ms_(std::min(default_deadline_ms, max_deadline_ms)),
        tokens_(tokens) {
    SetMessageAllocatorFor_ComputeStrategy(&strategy_allocator_);
    SetMessageAllocatorFor_UpperBound(&bound_allocator_);
    SetMessageAllocatorFor_CaptureTour(&tour_allocator_);
    SetMessageAllocatorFor_PlanCapture(&plan_allocator_);
  }

  grpc::ServerUnaryReactor* ComputeStrategy(grpc::CallbackServerContext* context,
                                            const v1::ComputeStrategyRequest* request,
                                            v1::ComputeStrategyResponse* response) override;
  // Raw: parses the request itself (INVALID_ARGUMENT when the bytes are no
  // InterceptTimeRequest) and answers with api::WriteWire's bytes.
  grpc::ServerUnaryReactor* InterceptTime(grpc::CallbackServerContext* context,
                                          const grpc::ByteBuffer* request,
                                          grpc::ByteBuffer* response) override;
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
  // With tokens set, checks the call's `authorization` metadata; a refusal is recorded
  // against `method` and the status returned.
  absl::Status Authorize(grpc::CallbackServerContext* context, std::string_view method) const;

  Dispatcher* dispatcher_;
  const std::atomic<bool>* abort_;
  int64_t max_deadline_ms_;
  int64_t default_deadline_ms_;
  const TokenSet* tokens_;
  ArenaRequestAllocator<v1::ComputeStrategyRequest, v1::ComputeStrategyResponse>
      strategy_allocator_;
  ArenaRequestAllocator<v1::UpperBoundRequest, v1::UpperBoundResponse> bound_allocator_;
  ArenaRequestAllocator<v1::CaptureTourRequest, v1::CaptureTourResponse> tour_allocator_;
  ArenaRequestAllocator<v1::PlanCaptureRequest, v1::PlanCaptureResponse> plan_allocator_;
};

}  // namespace evasion::server

#endif  // EVASION_SERVER_GRPC_SERVICE_H_
