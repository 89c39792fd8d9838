// SPDX-License-Identifier: Apache-2.0
#include "server/grpc_service.h"

#include <algorithm>
#include <chrono>
#include <memory>
#include <string_view>
#include <type_traits>
#include <utility>

#include "absl/strings/str_cat.h"
#include "api/admission.h"
#include "api/wire.h"
#include "grpc/slice.h"
#include "grpc/support/time.h"
#include "grpcpp/support/slice.h"
#include "server/status_mapping.h"

namespace evasion::server {

namespace {

// Milliseconds from now to `deadline`, at least 0 and at most `cap_ms`; -1 when the call
// has none. Works on gRPC's own gpr_timespec: ServerContext::deadline() converts it to a
// system_clock::time_point in nanoseconds, which overflows past the year 2262, so that
// `grpc-timeout: 2600000H` (297 years) came back as a time in the past.
int64_t MillisLeft(gpr_timespec deadline, int64_t cap_ms) {
  if (gpr_time_cmp(deadline, gpr_inf_future(deadline.clock_type)) == 0) return -1;
  const gpr_timespec now = gpr_now(deadline.clock_type);
  if (gpr_time_cmp(deadline, now) <= 0) return 0;
  const gpr_timespec left = gpr_time_sub(deadline, now);
  // tv_sec is at least 0 here; compare before multiplying so nothing overflows.
  if (left.tv_sec >= cap_ms / 1000 + 1) return cap_ms;
  return std::min<int64_t>(cap_ms, left.tv_sec * 1000 + left.tv_nsec / 1'000'000);
}

}  // namespace

CallControl EvasionGrpcService::ControlFor(grpc::CallbackServerContext* context) const {
  CallControl control;
  control.abort = abort_;
  const int64_t left = MillisLeft(context->raw_deadline(), max_deadline_ms_);
  // No grpc-timeout: --grpc-default-deadline-ms, so that a call nobody bounded cannot hold
  // a compute slot up to --max-deadline-ms.
  control.deadline_ms = left < 0 ? default_deadline_ms_ : left;
  control.deadline = DeadlineAfter(control.deadline_ms, max_deadline_ms_);
  // gRPC also marks a call cancelled when its deadline passes (here or, a little
  // earlier, at the client); CheckCall reports that as DEADLINE_EXCEEDED.
  control.client_gone = [context]() { return context->IsCancelled(); };
  return control;
}

absl::Status EvasionGrpcService::Authorize(grpc::CallbackServerContext* context,
                                           std::string_view method) const {
  if (tokens_ == nullptr) return absl::OkStatus();
  const auto& metadata = context->client_metadata();
  const auto it = metadata.find("authorization");
  const std::string_view header = it == metadata.end()
                                      ? std::string_view()
                                      : std::string_view(it->second.data(), it->second.size());
  absl::Status s = tokens_->Check(header);
  if (!s.ok()) dispatcher_->RecordRejected(method, Transport::kGrpc, s, Clock::now());
  return s;
}

namespace {

// Parses the call's bytes as protobuf's own deserializer would, from one contiguous slice,
// after the count limits have been checked on the bytes themselves (api::AdmitWire), so
// that junk of empty evaders is refused without being parsed.
template <class Request>
absl::Status ParseRequest(const grpc::ByteBuffer& bytes, const api::Limits& limits,
                          Request* request) {
  if (!bytes.Valid() || bytes.Length() == 0) return absl::OkStatus();  // all defaults
  grpc::Slice slice;
  if (!bytes.TrySingleSlice(&slice).ok() && !bytes.DumpToSingleSlice(&slice).ok()) {
    return absl::InternalError("request message: its bytes could not be read");
  }
  if (absl::Status s = api::AdmitWire<Request>(
          absl::string_view(reinterpret_cast<const char*>(slice.begin()), slice.size()), limits);
      !s.ok()) {
    return s;
  }
  if (!request->ParseFromArray(slice.begin(), static_cast<int>(slice.size()))) {
    return absl::InvalidArgumentError(
        absl::StrCat("request message is not a valid ", Request::descriptor()->full_name(),
                     " (protobuf wire format, ", slice.size(), " bytes)"));
  }
  return absl::OkStatus();
}

// A message's bytes in one slice.
grpc::ByteBuffer EncodeMessage(const google::protobuf::MessageLite& message) {
  const std::size_t size = message.ByteSizeLong();
  grpc_slice bytes = grpc_slice_malloc(size);
  message.SerializeWithCachedSizesToArray(GRPC_SLICE_START_PTR(bytes));
  grpc::Slice slice(bytes, grpc::Slice::STEAL_REF);
  return grpc::ByteBuffer(&slice, 1);
}

// One call of a method answered with its generated response message, alive from the
// parse to Finish.
template <class Request>
struct MessageCall {
  using Result = typename MethodTraits<Request>::Response;
  // User-provided, so that make_unique's value-initialization does not first zero the
  // whole object, the request's 8 KiB block included (+8 k instructions a call).
  MessageCall() {}  // NOLINT(modernize-use-equals-default)
  static grpc::ByteBuffer Encode(const Result& result) { return EncodeMessage(result); }
  ArenaRequest<Request> request;
  Result result;
};

// One raw InterceptTime call: the handler's result before it becomes a message, encoded
// by api::WriteWire into the response's one slice.
struct InterceptCall {
  using Result = api::InterceptTimeResult;
  InterceptCall() {}  // NOLINT(modernize-use-equals-default)
  static grpc::ByteBuffer Encode(const Result& result) {
    grpc_slice bytes = grpc_slice_malloc(api::WireSize(result));
    api::WriteWire(result, GRPC_SLICE_START_PTR(bytes));
    grpc::Slice slice(bytes, grpc::Slice::STEAL_REF);
    return grpc::ByteBuffer(&slice, 1);
  }
  ArenaRequest<v1::InterceptTimeRequest> request;
  Result result;
};

}  // namespace

template <class Call>
grpc::ServerUnaryReactor* EvasionGrpcService::Serve(grpc::CallbackServerContext* context,
                                                    const grpc::ByteBuffer* request,
                                                    grpc::ByteBuffer* response) {
  using Request = std::remove_pointer_t<decltype(std::declval<Call&>().request.get())>;
  using Traits = MethodTraits<Request>;
  const Clock::time_point started = Clock::now();
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  // Counted before the check, so that Shutdown, which stops accepting and then waits for
  // the count to reach 0, never misses a call that passed it.
  calls_.fetch_add(1);
  const auto refuse = [&](const absl::Status& s) {
    reactor->Finish(ToGrpcStatus(s));
    calls_.fetch_sub(1);
    return reactor;
  };
  if (!accepting_.load()) {
    absl::Status s = absl::UnavailableError(
        "server shutting down: it takes no new calls; retry on another replica");
    dispatcher_->RecordRejected(Traits::kName, Transport::kGrpc, s, started);
    return refuse(s);
  }
  if (absl::Status s = Authorize(context, Traits::kName); !s.ok()) return refuse(s);
  auto call = std::make_unique<Call>();
  if (absl::Status s = ParseRequest(*request, dispatcher_->limits(), call->request.get());
      !s.ok()) {
    dispatcher_->RecordRejected(Traits::kName, Transport::kGrpc, s, started);
    return refuse(s);
  }
  // `call` and `response` live until `done`; Finish may be called from any thread.
  Call* c = call.release();
  // The wire size: the queue's byte count and the memory release after a large call,
  // without walking the parsed message again (ByteSizeLong).
  const auto wire_bytes = static_cast<int64_t>(request->Length());
  CallControl control = ControlFor(context);
  control.extra_queued = kHealthStreamHeadroom;
  dispatcher_->Submit(
      Transport::kGrpc, c->request.get(), &c->result, std::move(control),
      [this, reactor, c, response](const absl::Status& status) {
        if (status.ok()) {
          grpc::ByteBuffer bytes = Call::Encode(c->result);
          response->Swap(&bytes);
        }
        delete c;
        reactor->Finish(status.ok() ? grpc::Status::OK : ToGrpcStatus(status));
        calls_.fetch_sub(1);
      },
      wire_bytes);
  return reactor;
}

grpc::ServerUnaryReactor* EvasionGrpcService::ComputeStrategy(grpc::CallbackServerContext* context,
                                                              const grpc::ByteBuffer* request,
                                                              grpc::ByteBuffer* response) {
  return Serve<MessageCall<v1::ComputeStrategyRequest>>(context, request, response);
}

grpc::ServerUnaryReactor* EvasionGrpcService::InterceptTime(grpc::CallbackServerContext* context,
                                                            const grpc::ByteBuffer* request,
                                                            grpc::ByteBuffer* response) {
  return Serve<InterceptCall>(context, request, response);
}

grpc::ServerUnaryReactor* EvasionGrpcService::UpperBound(grpc::CallbackServerContext* context,
                                                         const grpc::ByteBuffer* request,
                                                         grpc::ByteBuffer* response) {
  return Serve<MessageCall<v1::UpperBoundRequest>>(context, request, response);
}

grpc::ServerUnaryReactor* EvasionGrpcService::CaptureTour(grpc::CallbackServerContext* context,
                                                          const grpc::ByteBuffer* request,
                                                          grpc::ByteBuffer* response) {
  return Serve<MessageCall<v1::CaptureTourRequest>>(context, request, response);
}

grpc::ServerUnaryReactor* EvasionGrpcService::PlanCapture(grpc::CallbackServerContext* context,
                                                          const grpc::ByteBuffer* request,
                                                          grpc::ByteBuffer* response) {
  return Serve<MessageCall<v1::PlanCaptureRequest>>(context, request, response);
}

}  // namespace evasion::server
