// SPDX-License-Identifier: Apache-2.0
// The per-request pipeline shared by the gRPC and HTTP transports: admit the call (every
// count and size limit, api/admission.h, checked before it waits), queue it for a compute
// slot (ComputePool: `workers` threads, at most `max_queued` calls and `max_queued_bytes`
// bytes of requests waiting, the rest shed with UNAVAILABLE), run the api handler with the call's
// Interrupt, then record metrics, write the one log line and hand the result back to the transport.
// Holds no mathematics; thread-safe.
#ifndef EVASION_SERVER_DISPATCH_H_
#define EVASION_SERVER_DISPATCH_H_

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "api/admission.h"
#include "api/handlers.h"
#include "evasion/v1/evasion.pb.h"
#include "server/compute_pool.h"
#include "server/interrupt.h"
#include "server/memory_release.h"
#include "server/metrics.h"

namespace evasion::server {

enum class Transport { kGrpc = 0, kHttp = 1 };  // values index Metrics' series
std::string_view TransportName(Transport t);

// Per-method facts: name, HTTP path, the api handler, evader count, algorithm label, and
// Inline(): whether the call's cost is bounded small enough (~10 us) to compute on the
// transport's own thread when a compute slot is free (no hand-off to a worker).
template <class Request>
struct MethodTraits;

// What every method shares: the response type, the api handler, and the defaults (n =
// evaders_size(), never inline, algorithm label "NONE"). A specialisation adds its name
// and path and overrides only what differs.
template <class Request, class ResponseType,
          absl::StatusOr<ResponseType> (*Handler)(const Request&, const api::Limits&,
                                                  const Interrupt&, api::Admission)>
struct MethodTraitsBase {
  using Response = ResponseType;
  // Runs the handler on a request Submit has admitted and leaves its response in `*out`
  // (swapped in, not copied).
  static absl::Status CallInto(const Request& r, const api::Limits& l, const Interrupt& i,
                               Response* out) {
    absl::StatusOr<Response> result = Handler(r, l, i, api::Admission::kDone);
    if (!result.ok()) return result.status();
    out->Swap(&*result);
    return absl::OkStatus();
  }
  static std::size_t Evaders(const Request& r) {
    return static_cast<std::size_t>(r.evaders_size());
  }
  // What a waiting call counts against --max-queued-bytes: its encoded size, which is
  // close to its wire size (walks the message once; only for calls that are queued).
  static int64_t QueuedBytes(const Request& r) { return static_cast<int64_t>(r.ByteSizeLong()); }
  static bool Inline(const Request&) { return false; }
  // The algorithm label of the call's metrics and log line (`Out`: what CallInto filled).
  template <class Out>
  static std::string_view Algorithm(const Request&, const absl::Status&, const Out&) {
    return "NONE";
  }
};

template <>
struct MethodTraits<v1::ComputeStrategyRequest>
    : MethodTraitsBase<v1::ComputeStrategyRequest, v1::ComputeStrategyResponse,
                       &api::ComputeStrategy> {
  static constexpr std::string_view kName = "ComputeStrategy";
  static constexpr std::string_view kHttpPath = "/v1/strategy";
  // EXACT and GREEDY are linear (~140 and ~80 ns per evader): at most ~10 us up to 64.
  static bool Inline(const v1::ComputeStrategyRequest& r) {
    const v1::Algorithm a = r.algorithm();
    return r.evaders_size() <= 64 && (a == v1::ALGORITHM_UNSPECIFIED || a == v1::ALGORITHM_EXACT ||
                                      a == v1::ALGORITHM_GREEDY);
  }
  // The algorithm used when known, else the one asked for, without the enum's prefix
  // (UNSPECIFIED means EXACT; INVALID for a number the enum does not define).
  static std::string_view Algorithm(const v1::ComputeStrategyRequest& r, const absl::Status& status,
                                    const Response& response);
};

template <>
struct MethodTraits<v1::InterceptTimeRequest>
    : MethodTraitsBase<v1::InterceptTimeRequest, v1::InterceptTimeResponse, &api::InterceptTime> {
  static constexpr std::string_view kName = "InterceptTime";
  static constexpr std::string_view kHttpPath = "/v1/intercept-time";
  // One closed-form pass: with its validation and the gRPC encoding about 220
  // instructions per evader (callgrind, 22 k at n = 100), so at most ~15 us up to 256
  // evaders, less than handing the call to a worker and back costs (at n = 100 inline,
  // 0.54-0.57x the health Check's throughput; through a worker, 0.38-0.43x).
  static bool Inline(const v1::InterceptTimeRequest& r) { return r.evaders_size() <= 256; }
  static absl::Status CallInto(const v1::InterceptTimeRequest& r, const api::Limits& l,
                               const Interrupt& i, Response* out) {
    return api::InterceptTime(r, l, i, out, api::Admission::kDone);
  }
  // The gRPC path: the result before it becomes a message, which api/wire.h encodes
  // without building the response's 2n messages (server/grpc_service.cc).
  static absl::Status CallInto(const v1::InterceptTimeRequest& r, const api::Limits& l,
                               const Interrupt& i, api::InterceptTimeResult* out) {
    return api::InterceptTime(r, l, i, out, api::Admission::kDone);
  }
};

template <>
struct MethodTraits<v1::UpperBoundRequest>
    : MethodTraitsBase<v1::UpperBoundRequest, v1::UpperBoundResponse, &api::UpperBound> {
  static constexpr std::string_view kName = "UpperBound";
  static constexpr std::string_view kHttpPath = "/v1/upper-bound";
  static std::size_t Evaders(const v1::UpperBoundRequest& r) { return r.n(); }
};

template <>
struct MethodTraits<v1::CaptureTourRequest>
    : MethodTraitsBase<v1::CaptureTourRequest, v1::CaptureTourResponse, &api::CaptureTour> {
  static constexpr std::string_view kName = "CaptureTour";
  static constexpr std::string_view kHttpPath = "/v1/capture-tour";
};

template <>
struct MethodTraits<v1::PlanCaptureRequest>
    : MethodTraitsBase<v1::PlanCaptureRequest, v1::PlanCaptureResponse, &api::PlanCapture> {
  static constexpr std::string_view kName = "PlanCapture";
  static constexpr std::string_view kHttpPath = "/v1/plan";
  // The plan method used when known (EXACT, HEURISTIC), else the one asked for, without
  // the enum's prefix as ComputeStrategy's label: AUTO for PLAN_METHOD_UNSPECIFIED,
  // INVALID for a number the enum does not define.
  static std::string_view Algorithm(const v1::PlanCaptureRequest& r, const absl::Status& status,
                                    const Response& response);
};

class Dispatcher final {
 public:
  // `metrics` must outlive the dispatcher. REQUIRES: workers >= 1, max_queued >= 0,
  // max_queued_bytes >= 0.
  Dispatcher(const api::Limits& limits, int workers, int max_queued, Metrics* metrics,
             int64_t max_queued_bytes = INT64_MAX)
      : limits_(limits), pool_(workers, max_queued, max_queued_bytes), metrics_(metrics) {}
  Dispatcher(const Dispatcher&) = delete;
  Dispatcher& operator=(const Dispatcher&) = delete;

  // Admits `request` (api::Admit, the call's one admission: a call over a count or size
  // limit ends at once with RESOURCE_EXHAUSTED), queues it for a compute slot and
  // returns at once. The handler writes its
  // answer into `*response` (the method's Response, or another type its
  // MethodTraits::CallInto accepts), then `done(absl::Status)` is called exactly once: on
  // a worker thread with the handler's status, on the queue's watcher when the call ends
  // while it waits, or before Submit returns when the call is shed (UNAVAILABLE) or was
  // cheap (Inline) and a slot was free, so it ran on the caller's thread. `*response` is
  // meaningful only when the status is OK. `request` and `response` must stay valid until
  // `done` has been called. `request_bytes` is what the call counts against
  // --max-queued-bytes while it waits; < 0 means MethodTraits::QueuedBytes(*request).
  // gRPC passes the message's wire size, which also decides the memory release after a
  // large call (server/memory_release.h).
  template <class Request, class Out, class Done>
  void Submit(Transport transport, const Request* request, Out* response, CallControl control,
              Done done, int64_t request_bytes = -1);

  // Counts and logs a request on `method` that never reached its handler (unparsable
  // body, body over the size limit, bad deadline header, refused authorization).
  void RecordRejected(std::string_view method, Transport transport, const absl::Status& status,
                      Clock::time_point started) const;
  // Counts and logs a call whose work went through Submit item by item (a batch call as a
  // whole, with its final status; `items`: how many it carried, the log line's n).
  void RecordCall(std::string_view method, Transport transport, std::size_t items,
                  const absl::Status& status, Clock::time_point started) const {
    Finish(metrics_->ForMethod(method), method, transport, items, "NONE", status, started);
  }
  Metrics* mutable_metrics() const { return metrics_; }

  const Metrics& metrics() const { return *metrics_; }
  int workers() const { return pool_.workers(); }
  int max_queued() const { return pool_.max_queued(); }
  int64_t max_queued_bytes() const { return pool_.max_queued_bytes(); }
  const api::Limits& limits() const { return limits_; }

 private:
  void Finish(Metrics::Method* m, std::string_view method, Transport transport, std::size_t n,
              std::string_view algorithm, const absl::Status& status,
              Clock::time_point started) const;

  const api::Limits limits_;
  ComputePool pool_;
  Metrics* metrics_;
};

template <class Request, class Out, class Done>
void Dispatcher::Submit(Transport transport, const Request* request, Out* response,
                        CallControl control, Done done, int64_t request_bytes) {
  using Traits = MethodTraits<Request>;
  const Clock::time_point started = Clock::now();
  Metrics::Method* m = metrics_->ForMethod(Traits::kName);
  prometheus::Gauge* in_flight = metrics_->in_flight(static_cast<int>(transport));
  in_flight->Increment();
  const std::size_t n = Traits::Evaders(*request);
  m->RecordEvaders(n);

  auto job = [this, m, in_flight, transport, request, response, n, started, request_bytes,
              done = std::move(done)](const CallControl& c, const absl::Status& ready) mutable {
    const absl::Status status =
        ready.ok() ? Traits::CallInto(
                         *request, limits_, [&c] { return CheckCall(c); }, response)
                   : ready;
    Finish(m, Traits::kName, transport, n, Traits::Algorithm(*request, status, *response), status,
           started);
    in_flight->Decrement();
    // The HTTP path releases its bodies itself (HttpService); a large gRPC message (its
    // wire size, `request_bytes`) is freed once `done` has finished the call.
    const std::size_t grpc_bytes = transport == Transport::kGrpc && request_bytes > 0
                                       ? static_cast<std::size_t>(request_bytes)
                                       : std::size_t{0};
    pool_.ReleaseSlot();  // before the answer: the client may send its next call at once
    done(status);
    ReleaseMemoryAfter(grpc_bytes);
  };
  // Before the call waits: an over-limit request would otherwise hold its memory in the
  // queue until a worker refused it.
  if (absl::Status admitted = api::Admit(*request, limits_); !admitted.ok()) {
    job(control, admitted);
    return;
  }
  if (Traits::Inline(*request) && pool_.TryTakeSlot()) {
    job(control, CheckCall(control));
    pool_.ReleaseSlot();
    return;
  }
  ComputePool::Job pooled(std::move(job));
  const absl::Status accepted =
      pool_.Submit(std::move(control), std::move(pooled),
                   request_bytes >= 0 ? request_bytes : Traits::QueuedBytes(*request));
  if (!accepted.ok()) {
    // Refused: Submit left `control` and `pooled` untouched; end the call here.
    m->RecordShed(static_cast<int>(transport), accepted.code());
    pooled(control, accepted);
  }
}

}  // namespace evasion::server

#endif  // EVASION_SERVER_DISPATCH_H_
