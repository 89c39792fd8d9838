// SPDX-License-Identifier: Apache-2.0
// evasion.v1.EvasionService over gRPC (callback API): each RPC builds a CallControl from
// its CallbackServerContext (deadline, IsCancelled), submits the request to the
// Dispatcher's compute queue and returns; the worker that computes it finishes the call.
// No gRPC thread waits for a computation. Every method is served raw (the service parses
// the request's bytes and encodes the response's); InterceptTime's response is encoded
// by api/wire.h from the core's result. ComputeStrategyBatch is a bidirectional stream
// (a ServerBidiReactor, server/batch_window.h's flow control): each item goes through the
// same admission, queue and budgets as a ComputeStrategy call. Thread-safe; holds only
// pointers.
#ifndef EVASION_SERVER_GRPC_SERVICE_H_
#define EVASION_SERVER_GRPC_SERVICE_H_

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>

#include "evasion/v1/evasion.grpc.pb.h"
#include "google/protobuf/arena.h"
#include "grpcpp/support/byte_buffer.h"
#include "server/auth.h"
#include "server/dispatch.h"

namespace evasion::server {

// Streams per gRPC connection advertised beyond workers + max_queued, for calls that
// never take a compute slot (health checks, reflection). gRPC calls may also queue this
// many beyond --max-queued (CallControl::extra_queued), so that a client on one
// connection, which can never have more calls open than advertised, is never shed.
inline constexpr int kHealthStreamHeadroom = 8;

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

// The service: every method registered raw (its request and response as bytes), so
// that the service parses each request itself and a malformed one is answered
// INVALID_ARGUMENT naming its message type, counted and logged like any other refusal
// (through the generated path it was UNIMPLEMENTED with an empty message). The request
// is parsed onto an ArenaRequest. InterceptTime's answer is encoded straight from the
// core's result (api/wire.h) rather than built as a message of 2n sub-messages and then
// serialized: that took about a third of a call's instructions at n = 100.
using EvasionServiceBase = v1::EvasionService::WithRawCallbackMethod_ComputeStrategy<
    v1::EvasionService::WithRawCallbackMethod_InterceptTime<
        v1::EvasionService::WithRawCallbackMethod_UpperBound<
            v1::EvasionService::WithRawCallbackMethod_CaptureTour<
                v1::EvasionService::WithRawCallbackMethod_PlanCapture<
                    v1::EvasionService::WithRawCallbackMethod_ComputeStrategyBatch<
                        v1::EvasionService::Service>>>>>>;

// The limits of one ComputeStrategyBatch call (--batch-read-ahead, --batch-max-items).
struct BatchLimits {
  int read_ahead = 16;
  int64_t max_items = 1'000'000;
};

class EvasionGrpcService final : public EvasionServiceBase {
 public:
  // `dispatcher` and `abort` must outlive the service. Deadlines beyond
  // `max_deadline_ms` are shortened to it (however large the grpc-timeout); a call without
  // a deadline gets `default_deadline_ms`. With `tokens` (which must outlive the service)
  // every call needs metadata `authorization: Bearer <token>` (health and reflection are
  // other services and stay open).
  EvasionGrpcService(Dispatcher* dispatcher, const std::atomic<bool>* abort,
                     int64_t max_deadline_ms, int64_t default_deadline_ms,
                     const TokenSet* tokens = nullptr, BatchLimits batch = {})
      : dispatcher_(dispatcher),
        abort_(abort),
        max_deadline_ms_(max_deadline_ms),
        default_deadline_ms_(std::min(default_deadline_ms, max_deadline_ms)),
        tokens_(tokens),
        batch_(batch) {}

  // Each parses its bytes (INVALID_ARGUMENT when they are no valid request message of the
  // method's type) and answers with its response's bytes.
  grpc::ServerUnaryReactor* ComputeStrategy(grpc::CallbackServerContext* context,
                                            const grpc::ByteBuffer* request,
                                            grpc::ByteBuffer* response) override;
  // The answer is api::WriteWire's bytes.
  grpc::ServerUnaryReactor* InterceptTime(grpc::CallbackServerContext* context,
                                          const grpc::ByteBuffer* request,
                                          grpc::ByteBuffer* response) override;
  grpc::ServerUnaryReactor* UpperBound(grpc::CallbackServerContext* context,
                                       const grpc::ByteBuffer* request,
                                       grpc::ByteBuffer* response) override;
  grpc::ServerUnaryReactor* CaptureTour(grpc::CallbackServerContext* context,
                                        const grpc::ByteBuffer* request,
                                        grpc::ByteBuffer* response) override;
  grpc::ServerUnaryReactor* PlanCapture(grpc::CallbackServerContext* context,
                                        const grpc::ByteBuffer* request,
                                        grpc::ByteBuffer* response) override;

  // The stream of docs/service.md "Batch stream": reads at most batch.read_ahead items
  // ahead, answers each (result or google.rpc.Status) in request order; the item past
  // batch.max_items ends the call with RESOURCE_EXHAUSTED, the call's deadline or
  // cancellation with DEADLINE_EXCEEDED or CANCELLED.
  grpc::ServerBidiReactor<grpc::ByteBuffer, grpc::ByteBuffer>* ComputeStrategyBatch(
      grpc::CallbackServerContext* context) override;

  // Shutdown: every later call is refused with UNAVAILABLE (counted and logged), and
  // CallsInFlight() counts down to 0 as the accepted ones call Finish.
  void StopAccepting() { accepting_.store(false); }
  int CallsInFlight() const { return calls_.load(); }

 private:
  // Authorizes, parses and submits one call. `Call` holds the parsed request (`request`,
  // an ArenaRequest) and what the handler fills (`result`); `Call::Encode(result)` makes
  // the response's bytes.
  template <class Call>
  grpc::ServerUnaryReactor* Serve(grpc::CallbackServerContext* context,
                                  const grpc::ByteBuffer* request, grpc::ByteBuffer* response);
  class BatchReactor;
  CallControl ControlFor(grpc::CallbackServerContext* context) const;
  // With tokens set, checks the call's `authorization` metadata; a refusal is recorded
  // against `method` and the status returned.
  absl::Status Authorize(grpc::CallbackServerContext* context, std::string_view method) const;

  Dispatcher* dispatcher_;
  const std::atomic<bool>* abort_;
  int64_t max_deadline_ms_;
  int64_t default_deadline_ms_;
  const TokenSet* tokens_;
  const BatchLimits batch_;
  std::atomic<bool> accepting_{true};
  std::atomic<int> calls_{0};  // accepted calls that have not called Finish yet
};

}  // namespace evasion::server

#endif  // EVASION_SERVER_GRPC_SERVICE_H_
