// SPDX-License-Identifier: Apache-2.0
#include "server/grpc_service.h"

#include <algorithm>
#include <chrono>
#include <deque>
#include <memory>
#include <mutex>
#include <string_view>
#include <type_traits>
#include <utility>

#include "absl/strings/str_cat.h"
#include "api/admission.h"
#include "api/wire.h"
#include "grpc/slice.h"
#include "grpc/support/time.h"
#include "grpcpp/alarm.h"
#include "grpcpp/support/slice.h"
#include "server/batch_window.h"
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

// ---------------------------------------------------------------------------------------
// ComputeStrategyBatch.

namespace {

constexpr std::string_view kBatchMethod = "ComputeStrategyBatch";

// An item status that ends the whole call rather than one item: the call's deadline has
// passed or the client has gone (items have no deadline of their own).
bool EndsTheCall(const absl::Status& s) {
  return s.code() == absl::StatusCode::kDeadlineExceeded ||
         s.code() == absl::StatusCode::kCancelled;
}

}  // namespace

// One stream. gRPC runs at most one read and one write at a time; the reactor keeps one
// of each going while the BatchWindow allows, so the client's messages wait in gRPC's
// flow control (HTTP/2 window) once read_ahead items are held. Reactions and the workers'
// completions meet under `mu_`; gRPC operations are started outside it. The reactor
// deletes itself once gRPC has called OnDone and no item is still computing.
class EvasionGrpcService::BatchReactor final
    : public grpc::ServerBidiReactor<grpc::ByteBuffer, grpc::ByteBuffer> {
 public:
  BatchReactor(EvasionGrpcService* service, grpc::CallbackServerContext* context)
      : service_(service),
        context_(context),
        started_(Clock::now()),
        window_(service->batch_.read_ahead, service->batch_.max_items) {
    service_->calls_.fetch_add(1);
  }

  // Checks the call as a whole (shutdown, authorization), then starts reading.
  void Start() {
    absl::Status refused;
    if (!service_->accepting_.load()) {
      refused = absl::UnavailableError(
          "server shutting down: it takes no new calls; retry on another replica");
    } else if (absl::Status s = service_->Authorize(context_, kBatchMethod); !s.ok()) {
      refused = s;  // Authorize recorded it
      recorded_ = true;
    }
    control_ = service_->ControlFor(context_);
    control_.extra_queued = kHealthStreamHeadroom;
    // The context is gone after OnDone while items may still compute: they watch a flag
    // of the reactor's own, set when gRPC cancels the call or the reactor ends it.
    control_.client_gone = [this] { return gone_.load(std::memory_order_relaxed); };
    if (!refused.ok()) {
      std::lock_guard<std::mutex> lock(mu_);
      EndCall(refused);
    } else if (control_.deadline != Clock::time_point::max()) {
      // The deadline ends the call even while nothing is read or computed (a client idle
      // on an open stream, a deadline the server shortened): gRPC cancels only at the
      // client's own deadline.
      {
        std::lock_guard<std::mutex> lock(mu_);
        ++refs_;  // the alarm's callback always runs (ok = false when cancelled)
      }
      alarm_.Set(std::chrono::system_clock::now() + (control_.deadline - Clock::now()),
                 [this](bool fired) {
                   if (fired) {
                     {
                       std::lock_guard<std::mutex> lock(mu_);
                       EndCall(absl::DeadlineExceededError(
                           absl::StrCat("deadline of ", control_.deadline_ms, " ms exceeded")));
                     }
                     gone_.store(true);
                     Pump();
                   }
                   Unref();
                 });
    }
    Pump();
  }

  void OnReadDone(bool ok) override {
    Item* item = nullptr;
    // The bytes leave read_buffer_ under the lock: once reading_ is false, a worker's
    // Pump may start the next read into it.
    grpc::ByteBuffer bytes;
    {
      std::lock_guard<std::mutex> lock(mu_);
      reading_ = false;
      if (ok) bytes.Swap(&read_buffer_);
      if (!ok) {
        // The client ended its input, or the call was cancelled (its deadline, the
        // client gone): OnCancel may come after this, so ask.
        if (context_->IsCancelled()) EndCall(CancelStatus());
        window_.Close();
      } else if (!end_now_ && !window_.closed()) {
        if (!service_->accepting_.load()) {
          // Shutdown: the items read so far are answered, then UNAVAILABLE.
          end_ = absl::UnavailableError(
              "server shutting down: the batch ends after the items read so far; send the "
              "rest to another replica");
          window_.Close();
        } else if (absl::StatusOr<int64_t> index = window_.Add(); !index.ok()) {
          end_ = index.status();  // over --batch-max-items: the held items, then the status
        } else {
          items_.push_back(std::make_unique<Item>());
          item = items_.back().get();
          item->index = *index;
          ++refs_;
        }
      }
    }
    if (item != nullptr) SubmitItem(item, &bytes);
    Pump();
  }

  void OnWriteDone(bool ok) override {
    {
      std::lock_guard<std::mutex> lock(mu_);
      writing_ = false;
      if (!ok) EndCall(absl::CancelledError("the client cancelled the call or disconnected"));
    }
    Pump();
  }

  void OnCancel() override {
    gone_.store(true);
    {
      std::lock_guard<std::mutex> lock(mu_);
      EndCall(CancelStatus());
    }
    Pump();
  }

  void OnDone() override {
    alarm_.Cancel();
    service_->calls_.fetch_sub(1);
    bool last = false;
    {
      std::lock_guard<std::mutex> lock(mu_);
      done_ = true;
      last = refs_ == 0;
    }
    if (last) delete this;
  }

 private:
  struct Item {
    Item() {}  // NOLINT(modernize-use-equals-default): see MessageCall
    int64_t index = 0;
    ArenaRequest<v1::ComputeStrategyRequest> request;
    v1::ComputeStrategyResponse result;
    absl::Status status;
  };

  // Parses the item just read and hands it to the dispatcher, as Serve does a unary call.
  void SubmitItem(Item* item, grpc::ByteBuffer* bytes) {
    Dispatcher* dispatcher = service_->dispatcher_;
    const auto wire_bytes = static_cast<int64_t>(bytes->Length());
    absl::Status parsed = ParseRequest(*bytes, dispatcher->limits(), item->request.get());
    bytes->Clear();
    if (!parsed.ok()) {
      dispatcher->RecordRejected(MethodTraits<v1::ComputeStrategyRequest>::kName, Transport::kGrpc,
                                 parsed, Clock::now());
      return ItemDone(item, parsed);
    }
    dispatcher->Submit(
        Transport::kGrpc, item->request.get(), &item->result, control_,
        [this, item](const absl::Status& status) { ItemDone(item, status); }, wire_bytes);
  }

  // An item's answer is ready (any thread).
  void ItemDone(Item* item, const absl::Status& status) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      item->status = status;
      window_.Complete(item->index);
    }
    Pump();
    Unref();
  }

  // Drops one reference (an item or the alarm); the last one after OnDone deletes.
  void Unref() {
    bool last = false;
    {
      std::lock_guard<std::mutex> lock(mu_);
      last = --refs_ == 0 && done_;
    }
    if (last) delete this;
  }

  // Why gRPC cancelled the call: its deadline passed (within the slack), or the client
  // went away. The client never sees this status (its side ended the call); it is what
  // the call is counted and logged with.
  absl::Status CancelStatus() const {
    const bool past = control_.deadline != Clock::time_point::max() &&
                      Clock::now() + control_.deadline_slack >= control_.deadline;
    return past ? absl::DeadlineExceededError(
                      absl::StrCat("deadline of ", control_.deadline_ms, " ms exceeded"))
                : absl::CancelledError("the client cancelled the call or disconnected");
  }

  // Ends the call as soon as no write is in flight, with `status`, unwritten items
  // dropped. REQUIRES: mu_ held.
  void EndCall(const absl::Status& status) {
    if (end_now_) return;
    end_now_ = true;
    end_ = status;
    window_.Close();
  }

  // Starts what may start now: the next write (the oldest item, once answered), the next
  // read (while fewer than read_ahead items are held), or Finish.
  void Pump() {
    bool read = false;
    bool write = false;
    bool coalesce = false;
    bool finish = false;
    grpc::Status final_status;
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (finished_) return;
      if (!writing_ && !end_now_) {
        if (const std::optional<int64_t> index = window_.TakeNext()) {
          std::unique_ptr<Item> item = std::move(items_.front());
          items_.pop_front();
          if (EndsTheCall(item->status)) {
            EndCall(item->status);
          } else {
            v1::ComputeStrategyBatchItem out;
            out.set_index(static_cast<uint64_t>(*index));
            if (item->status.ok()) {
              out.mutable_result()->Swap(&item->result);
            } else {
              *out.mutable_error() = ToRpcStatus(item->status);
            }
            service_->dispatcher_->mutable_metrics()->RecordBatchItem(
                static_cast<int>(Transport::kGrpc), item->status.code());
            write_buffer_ = EncodeMessage(out);
            writing_ = true;
            write = true;
            // The next answer is ready too: let gRPC hold this one and send both in one
            // frame write (the next StartWrite, or Finish, flushes).
            coalesce = window_.NextReady();
          }
        }
      }
      if (!reading_ && !end_now_ && window_.CanRead()) {
        reading_ = true;
        read = true;
      }
      if (!writing_ && (end_now_ || window_.Drained())) {
        finished_ = true;
        finish = true;
        gone_.store(true);  // items still computing stop at their next check
        if (!recorded_) {
          service_->dispatcher_->RecordCall(kBatchMethod, Transport::kGrpc,
                                            static_cast<std::size_t>(window_.added()), end_,
                                            started_);
        }
        final_status = ToGrpcStatus(end_);
      }
    }
    // Operations start in the order they were decided, and none after Finish (a read
    // decided just before another thread's Finish is dropped). Recursive: gRPC may run a
    // reaction, and so Pump, inline in a Start call on this thread.
    std::lock_guard<std::recursive_mutex> ops(ops_mu_);
    if (finish_sent_) return;
    if (write) {
      StartWrite(&write_buffer_,
                 coalesce ? grpc::WriteOptions().set_buffer_hint() : grpc::WriteOptions());
    }
    if (read) StartRead(&read_buffer_);
    if (finish) {
      finish_sent_ = true;
      Finish(final_status);
    }
  }

  EvasionGrpcService* const service_;
  grpc::CallbackServerContext* const context_;  // valid until OnDone
  const Clock::time_point started_;
  CallControl control_;  // every item's (deadline, watch), set by Start
  std::atomic<bool> gone_{false};
  grpc::Alarm alarm_;              // the call's deadline
  grpc::ByteBuffer read_buffer_;   // only between StartRead and OnReadDone
  grpc::ByteBuffer write_buffer_;  // only between StartWrite and OnWriteDone

  std::recursive_mutex ops_mu_;  // orders Start* and Finish (Pump)
  bool finish_sent_ = false;

  std::mutex mu_;
  BatchWindow window_;
  std::deque<std::unique_ptr<Item>> items_;  // held items, index order (window_'s)
  absl::Status end_;                         // the call's final status
  bool end_now_ = false;                     // end_ ends the call without the held items
  bool recorded_ = false;  // the call was already counted (its authorization failed)
  bool reading_ = false;
  bool writing_ = false;
  bool finished_ = false;
  bool done_ = false;  // gRPC called OnDone
  int refs_ = 0;       // items submitted and not yet through ItemDone, and the alarm
};

grpc::ServerBidiReactor<grpc::ByteBuffer, grpc::ByteBuffer>*
EvasionGrpcService::ComputeStrategyBatch(grpc::CallbackServerContext* context) {
  auto* reactor = new BatchReactor(this, context);
  reactor->Start();
  return reactor;
}

}  // namespace evasion::server
