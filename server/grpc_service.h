// evasion.v1.EvasionService over gRPC (callback API): each RPC builds a CallControl from
// its CallbackServerContext (deadline, IsCancelled), submits the request to the
// Dispatcher's compute queue and returns; the worker that computes it finishes the call.
// No gRPC thread waits for a computation. Thread-safe; holds only pointers.
#ifndef EVASION_SERVER_GRPC_SERVICE_H_
#define EVASION_SERVER_GRPC_SERVICE_H_

#include <atomic>
#include <cstddef>
#include <cstdint>

#include "evasion/v1/evasion.grpc.pb.h"
#include "google/protobuf/arena.h"
#include "grpcpp/support/message_allocator.h"
#include "server/auth.h"
#include "server/dispatch.h"

namespace evasion::server {

// Allocates each call's request on a protobuf Arena whose first block lives in the
// holder itself (one heap allocation per call instead of one per repeated Point). The
// response goes on the same Arena when its handler builds it in place
// (MethodTraits::kWritesInPlace: its repeated messages then cost no heap allocation);
// otherwise on the heap, so that the handler's heap result is swapped in, not copied.
// Thread-safe (stateless).
template <class Request, class Response>
class ArenaRequestAllocator final : public grpc::MessageAllocator<Request, Response> {
 public:
  grpc::MessageHolder<Request, Response>* AllocateMessages() override { return new Holder; }

 private:
  class Holder final : public grpc::MessageHolder<Request, Response> {
   public:
    Holder() : arena_(Options(initial_, sizeof(initial_))) {
      this->set_request(google::protobuf::Arena::CreateMessage<Request>(&arena_));
      if constexpr (MethodTraits<Request>::kWritesInPlace) {
        this->set_response(google::protobuf::Arena::CreateMessage<Response>(&arena_));
      } else {
        this->set_response(&response_);
      }
    }
    void Release() override { delete this; }

   private:
    static google::protobuf::ArenaOptions Options(char* block, std::size_t size) {
      google::protobuf::ArenaOptions options;
      options.initial_block = block;
      options.initial_block_size = size;
      return options;
    }
    // 8 KiB hold a request and an in-place response of about 100 evaders; larger ones
    // continue on the heap.
    alignas(16) char initial_[8192];
    google::protobuf::Arena arena_;
    // Unused (default-constructed, no allocation) when the response is on the Arena.
    Response response_;
  };
};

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
        tokens_(tokens) {
    SetMessageAllocatorFor_ComputeStrategy(&strategy_allocator_);
    SetMessageAllocatorFor_InterceptTime(&intercept_allocator_);
    SetMessageAllocatorFor_UpperBound(&bound_allocator_);
    SetMessageAllocatorFor_CaptureTour(&tour_allocator_);
    SetMessageAllocatorFor_PlanCapture(&plan_allocator_);
  }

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
  ArenaRequestAllocator<v1::ComputeStrategyRequest, v1::ComputeStrategyResponse>
      strategy_allocator_;
  ArenaRequestAllocator<v1::InterceptTimeRequest, v1::InterceptTimeResponse>
      intercept_allocator_;
  ArenaRequestAllocator<v1::UpperBoundRequest, v1::UpperBoundResponse> bound_allocator_;
  ArenaRequestAllocator<v1::CaptureTourRequest, v1::CaptureTourResponse> tour_allocator_;
  ArenaRequestAllocator<v1::PlanCaptureRequest, v1::PlanCaptureResponse> plan_allocator_;
};

}  // namespace evasion::server

#endif  // EVASION_SERVER_GRPC_SERVICE_H_
