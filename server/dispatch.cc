#include "server/dispatch.h"

#include <algorithm>

#include "server/request_log.h"
#include "server/status_mapping.h"

namespace evasion::server {

std::string_view TransportName(Transport t) {
  return t == Transport::kGrpc ? "grpc" : "http";
}

absl::Status ComputeSlots::Acquire(const CallControl& control) {
  // Re-check the call between short waits so a queued call that times out or whose
  // client leaves gives up its place instead of running later for nobody.
  constexpr auto kPoll = std::chrono::milliseconds(20);
  std::unique_lock<std::mutex> lock(mu_);
  for (;;) {
    if (absl::Status s = CheckCall(control); !s.ok()) return s;
    if (free_ > 0) {
      --free_;
      return absl::OkStatus();
    }
    cv_.wait_until(lock, std::min(control.deadline, Clock::now() + kPoll));
  }
}

void ComputeSlots::Release() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    ++free_;
  }
  cv_.notify_one();
}

std::string MethodTraits<v1::ComputeStrategyRequest>::Algorithm(
    const v1::ComputeStrategyRequest& r, const absl::StatusOr<Response>& response) {
  v1::Algorithm a = response.ok() ? response->algorithm_used() : r.algorithm();
  if (a == v1::ALGORITHM_UNSPECIFIED) a = v1::ALGORITHM_EXACT;
  std::string name = v1::Algorithm_Name(a);
  constexpr std::string_view kPrefix = "ALGORITHM_";
  if (name.rfind(kPrefix, 0) == 0) name.erase(0, kPrefix.size());
  return name.empty() ? "UNKNOWN" : name;
}

void Dispatcher::RecordRejected(std::string_view method, Transport transport,
                                const absl::Status& status,
                                Clock::time_point started) const {
  Finish(method, transport, 0, "NONE", status, started);
}

void Dispatcher::Finish(std::string_view method, Transport transport, std::size_t n,
                        std::string_view algorithm, const absl::Status& status,
                        Clock::time_point started) const {
  const double seconds = std::chrono::duration<double>(Clock::now() - started).count();
  const std::string_view code = CodeName(status.code());
  metrics_->RecordRequest(method, TransportName(transport), code, algorithm, seconds);
  if (status.ok()) {
    LogEvent(spdlog::level::info, "request",
             {{"method", method},
              {"transport", TransportName(transport)},
              {"n", static_cast<int64_t>(n)},
              {"algorithm", algorithm},
              {"status", code},
              {"latency_ms", seconds * 1e3}});
  } else {
    const bool server_fault = status.code() == absl::StatusCode::kInternal ||
                              status.code() == absl::StatusCode::kUnknown ||
                              status.code() == absl::StatusCode::kDataLoss;
    LogEvent(server_fault ? spdlog::level::err : spdlog::level::warn, "request",
             {{"method", method},
              {"transport", TransportName(transport)},
              {"n", static_cast<int64_t>(n)},
              {"algorithm", algorithm},
              {"status", code},
              {"latency_ms", seconds * 1e3},
              {"message", status.message()}});
  }
}

}  // namespace evasion::server
