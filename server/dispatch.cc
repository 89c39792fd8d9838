#include "server/dispatch.h"


#include "server/request_log.h"
#include "server/status_mapping.h"

namespace evasion::server {

std::string_view TransportName(Transport t) {
  return t == Transport::kGrpc ? "grpc" : "http";
}

std::string_view MethodTraits<v1::ComputeStrategyRequest>::Algorithm(
    const v1::ComputeStrategyRequest& r, const absl::Status& status, const Response& response) {
  v1::Algorithm a = status.ok() ? response.algorithm_used() : r.algorithm();
  if (a == v1::ALGORITHM_UNSPECIFIED) a = v1::ALGORITHM_EXACT;
  // Algorithm_Name returns a reference to a string the descriptor pool keeps for the
  // life of the process, so the view stays valid (it labels a cached metric series).
  std::string_view name = v1::Algorithm_Name(a);
  constexpr std::string_view kPrefix = "ALGORITHM_";
  if (name.substr(0, kPrefix.size()) == kPrefix) name.remove_prefix(kPrefix.size());
  return name.empty() ? "UNKNOWN" : name;
}

void Dispatcher::RecordRejected(std::string_view method, Transport transport,
                                const absl::Status& status,
                                Clock::time_point started) const {
  Finish(metrics_->ForMethod(method), method, transport, 0, "NONE", status, started);
}

void Dispatcher::Finish(Metrics::Method* m, std::string_view method, Transport transport,
                        std::size_t n, std::string_view algorithm,
                        const absl::Status& status, Clock::time_point started) const {
  const double seconds = std::chrono::duration<double>(Clock::now() - started).count();
  m->RecordRequest(static_cast<int>(transport), status.code(), algorithm, seconds);
  const spdlog::level::level_enum level =
      status.ok() ? spdlog::level::info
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
