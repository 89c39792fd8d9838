// SPDX-License-Identifier: Apache-2.0
#include "server/dispatch.h"

#include "server/request_log.h"
#include "server/status_mapping.h"

namespace evasion::server {

std::string_view TransportName(Transport t) { return t == Transport::kGrpc ? "grpc" : "http"; }

namespace {

// A valid enum value's name without `prefix`. `name` must outlive the label (a cached
// metric series): the *_Name functions return strings the descriptor pool keeps for the
// life of the process.
std::string_view WithoutPrefix(std::string_view name, std::string_view prefix) {
  if (name.substr(0, prefix.size()) == prefix) name.remove_prefix(prefix.size());
  return name.empty() ? std::string_view("INVALID") : name;
}

}  // namespace

std::string_view MethodTraits<v1::ComputeStrategyRequest>::Algorithm(
    const v1::ComputeStrategyRequest& r, const absl::Status& status, const Response& response) {
  v1::Algorithm a = status.ok() ? response.algorithm_used() : r.algorithm();
  if (a == v1::ALGORITHM_UNSPECIFIED) a = v1::ALGORITHM_EXACT;
  if (!v1::Algorithm_IsValid(a)) return "INVALID";
  return WithoutPrefix(v1::Algorithm_Name(a), "ALGORITHM_");
}

std::string_view MethodTraits<v1::PlanCaptureRequest>::Algorithm(const v1::PlanCaptureRequest& r,
                                                                 const absl::Status& status,
                                                                 const Response& response) {
  const v1::PlanMethod m = status.ok() ? response.method_used() : r.method();
  if (m == v1::PLAN_METHOD_UNSPECIFIED) return "AUTO";
  if (!v1::PlanMethod_IsValid(m)) return "INVALID";
  return WithoutPrefix(v1::PlanMethod_Name(m), "PLAN_METHOD_");
}

void Dispatcher::RecordRejected(std::string_view method, Transport transport,
                                const absl::Status& status, Clock::time_point started) const {
  Finish(metrics_->ForMethod(method), method, transport, 0, "NONE", status, started);
}

void Dispatcher::Finish(Metrics::Method* m, std::string_view method, Transport transport,
                        std::size_t n, std::string_view algorithm, const absl::Status& status,
                        Clock::time_point started) const {
  const double seconds = std::chrono::duration<double>(Clock::now() - started).count();
  m->RecordRequest(static_cast<int>(transport), status.code(), algorithm, seconds);
  const spdlog::level::level_enum level = status.ok() ? spdlog::level::info
                                          : (status.code() == absl::StatusCode::kInternal ||
                                             status.code() == absl::StatusCode::kUnknown ||
                                             status.code() == absl::StatusCode::kDataLoss)
                                              ? spdlog::level::err
                                              : spdlog::level::warn;
  // Nothing is formatted for a line below the log level.
  if (!spdlog::default_logger_raw()->should_log(level)) return;
  const std::string_view code = CodeName(status.code());
  if (status.ok()) {
    LogEvent(spdlog::level::info, "request",
             {{"method", method},
              {"transport", TransportName(transport)},
              {"n", static_cast<int64_t>(n)},
              {"algorithm", algorithm},
              {"status", code},
              {"latency_ms", seconds * 1e3}});
  } else {
    LogEvent(level, "request",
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
