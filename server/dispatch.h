// The per-request pipeline shared by the gRPC and HTTP transports: wait for a compute slot
// (the worker pool, sized to the cores), run the api handler with the call's Interrupt,
// then record metrics and write the one log line. Holds no mathematics and no mutable
// state besides the slot counter and the metrics; thread-safe.
#ifndef EVASION_SERVER_DISPATCH_H_
#define EVASION_SERVER_DISPATCH_H_

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <string>
#include <string_view>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "api/handlers.h"
#include "evasion/v1/evasion.pb.h"
#include "server/interrupt.h"
#include "server/metrics.h"

namespace evasion::server {

enum class Transport { kGrpc, kHttp };
std::string_view TransportName(Transport t);

// A counting semaphore whose wait can be cut short by a call's deadline or cancellation.
class ComputeSlots final {
 public:
  explicit ComputeSlots(int slots) : free_(slots) {}
  ComputeSlots(const ComputeSlots&) = delete;
  ComputeSlots& operator=(const ComputeSlots&) = delete;

  // Blocks until a slot is free, or returns the call's status once it is not OK.
  absl::Status Acquire(const CallControl& control);
  void Release();

  // Releases an acquired slot on scope exit.
  class Held final {
   public:
    explicit Held(ComputeSlots& slots) : slots_(slots) {}
    ~Held() { slots_.Release(); }
    Held(const Held&) = delete;
    Held& operator=(const Held&) = delete;

   private:
    ComputeSlots& slots_;
  };

 private:
  std::mutex mu_;
  std::condition_variable cv_;
  int free_;
};

// Per-method facts: name, HTTP path, the api handler, evader count, algorithm label.
template <class Request>
struct MethodTraits;

template <>
struct MethodTraits<v1::ComputeStrategyRequest> {
  using Response = v1::ComputeStrategyResponse;
  static constexpr std::string_view kName = "ComputeStrategy";
  static constexpr std::string_view kHttpPath = "/v1/strategy";
  static absl::StatusOr<Response> Call(const v1::ComputeStrategyRequest& r,
                                       const api::Limits& l, const Interrupt& i) {
    return api::ComputeStrategy(r, l, i);
  }
  static std::size_t Evaders(const v1::ComputeStrategyRequest& r) {
    return static_cast<std::size_t>(r.evaders_size());
  }
  // The algorithm used when known, else the one asked for (UNSPECIFIED means EXACT).
  static std::string Algorithm(const v1::ComputeStrategyRequest& r,
                               const absl::StatusOr<Response>& response);
};

template <>
struct MethodTraits<v1::InterceptTimeRequest> {
  using Response = v1::InterceptTimeResponse;
  static constexpr std::string_view kName = "InterceptTime";
  static constexpr std::string_view kHttpPath = "/v1/intercept-time";
  static absl::StatusOr<Response> Call(const v1::InterceptTimeRequest& r,
                                       const api::Limits& l, const Interrupt& i) {
    return api::InterceptTime(r, l, i);
  }
  static std::size_t Evaders(const v1::InterceptTimeRequest& r) {
    return static_cast<std::size_t>(r.evaders_size());
  }
  static std::string Algorithm(const v1::InterceptTimeRequest&,
                               const absl::StatusOr<Response>&) {
    return "NONE";
  }
};

template <>
struct MethodTraits<v1::UpperBoundRequest> {
  using Response = v1::UpperBoundResponse;
  static constexpr std::string_view kName = "UpperBound";
  static constexpr std::string_view kHttpPath = "/v1/upper-bound";
  static absl::StatusOr<Response> Call(const v1::UpperBoundRequest& r, const api::Limits& l,
                                       const Interrupt& i) {
    return api::UpperBound(r, l, i);
  }
  static std::size_t Evaders(const v1::UpperBoundRequest& r) { return r.n(); }
  static std::string Algorithm(const v1::UpperBoundRequest&,
                               const absl::StatusOr<Response>&) {
    return "NONE";
  }
};

template <>
struct MethodTraits<v1::CaptureTourRequest> {
  using Response = v1::CaptureTourResponse;
  static constexpr std::string_view kName = "CaptureTour";
  static constexpr std::string_view kHttpPath = "/v1/capture-tour";
  static absl::StatusOr<Response> Call(const v1::CaptureTourRequest& r,
                                       const api::Limits& l, const Interrupt& i) {
    return api::CaptureTour(r, l, i);
  }
  static std::size_t Evaders(const v1::CaptureTourRequest& r) {
    return static_cast<std::size_t>(r.evaders_size());
  }
  static std::string Algorithm(const v1::CaptureTourRequest&,
                               const absl::StatusOr<Response>&) {
    return "NONE";
  }
};

template <>
struct MethodTraits<v1::PlanCaptureRequest> {
  using Response = v1::PlanCaptureResponse;
  static constexpr std::string_view kName = "PlanCapture";
  static constexpr std::string_view kHttpPath = "/v1/plan";
  static absl::StatusOr<Response> Call(const v1::PlanCaptureRequest& r,
                                       const api::Limits& l, const Interrupt& i) {
    return api::PlanCapture(r, l, i);
  }
  static std::size_t Evaders(const v1::PlanCaptureRequest& r) {
    return static_cast<std::size_t>(r.evaders_size());
  }
  // The plan method used when known, else the one asked for.
  static std::string Algorithm(const v1::PlanCaptureRequest& r,
                               const absl::StatusOr<Response>& response) {
    return v1::PlanMethod_Name(response.ok() ? response->method_used() : r.method());
  }
};

class Dispatcher final {
 public:
  // `metrics` must outlive the dispatcher.
  Dispatcher(const api::Limits& limits, int workers, Metrics* metrics)
      : limits_(limits), slots_(workers), metrics_(metrics) {}
  Dispatcher(const Dispatcher&) = delete;
  Dispatcher& operator=(const Dispatcher&) = delete;

  template <class Request>
  absl::StatusOr<typename MethodTraits<Request>::Response> Run(
      Transport transport, const Request& request, const CallControl& control);

  // Counts and logs a request on `method` that never reached its handler (unparsable
  // body, body over the size limit, bad deadline header).
  void RecordRejected(std::string_view method, Transport transport,
                      const absl::Status& status, Clock::time_point started) const;

  const Metrics& metrics() const { return *metrics_; }

 private:
  void Finish(std::string_view method, Transport transport, std::size_t n,
              std::string_view algorithm, const absl::Status& status,
              Clock::time_point started) const;

  const api::Limits limits_;
  ComputeSlots slots_;
  Metrics* metrics_;
};

template <class Request>
absl::StatusOr<typename MethodTraits<Request>::Response> Dispatcher::Run(
    Transport transport, const Request& request, const CallControl& control) {
  using Traits = MethodTraits<Request>;
  const Clock::time_point started = Clock::now();
  Metrics::InFlight in_flight(*metrics_, TransportName(transport));
  const std::size_t n = Traits::Evaders(request);
  metrics_->RecordEvaders(Traits::kName, n);

  absl::StatusOr<typename Traits::Response> response = [&]() {
    absl::Status acquired = slots_.Acquire(control);
    if (!acquired.ok()) return absl::StatusOr<typename Traits::Response>(acquired);
    ComputeSlots::Held held(slots_);
    return Traits::Call(request, limits_, MakeInterrupt(control));
  }();
  Finish(Traits::kName, transport, n, Traits::Algorithm(request, response),
         response.status(), started);
  return response;
}

}  // namespace evasion::server

#endif  // EVASION_SERVER_DISPATCH_H_
