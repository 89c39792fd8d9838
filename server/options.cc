// SPDX-License-Identifier: Apache-2.0
#include "server/options.h"

#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <thread>
#include <utility>

#include "absl/strings/str_cat.h"

namespace evasion::server {

int ServerOptions::ResolvedWorkers() const {
  if (workers > 0) return workers;
  const int cores = static_cast<int>(std::thread::hardware_concurrency());
  return std::max(2, cores);
}

int ServerOptions::ResolvedBatchReadAhead() const {
  return batch_read_ahead > 0 ? batch_read_ahead : 2 * ResolvedWorkers();
}

namespace {

// Physical memory, or the cgroup v2 limit of the process when it is lower (a container's
// memory limit is what the kernel enforces).
int64_t MachineMemoryBytes() {
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page = sysconf(_SC_PAGESIZE);
  int64_t bytes = pages > 0 && page > 0 ? int64_t{pages} * page : int64_t{4} << 30;
  std::ifstream cgroup("/sys/fs/cgroup/memory.max");
  int64_t limit = 0;
  if (cgroup >> limit && limit > 0) bytes = std::min(bytes, limit);  // "max" fails to parse
  return bytes;
}

}  // namespace

int64_t ServerOptions::ResolvedGrpcDefaultDeadlineMs() const {
  return grpc_default_deadline_ms > 0 ? grpc_default_deadline_ms : http_deadline_ms;
}

int64_t ServerOptions::ResolvedMaxQueuedBytes() const {
  if (max_queued_bytes > 0) return max_queued_bytes;
  return std::max<int64_t>(int64_t{64} << 20, MachineMemoryBytes() / 16);
}

int64_t ServerOptions::ResolvedGrpcMemoryBytes() const {
  if (grpc_memory_bytes > 0) return grpc_memory_bytes;
  return std::max<int64_t>(int64_t{256} << 20, MachineMemoryBytes() / 4);
}

api::Limits ServerOptions::HandlerLimits() const {
  api::Limits l = limits;
  l.max_response_bytes = static_cast<uint64_t>(max_message_bytes);
  return l;
}

namespace {

absl::Status CheckPort(const char* flag, int port, bool may_disable) {
  const int low = may_disable ? -1 : 0;
  if (port < low || port > 65535) {
    return absl::InvalidArgumentError(
        absl::StrCat(flag, " must be in [", low, ", 65535] (got ", port, ")"));
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status ServerOptions::Validate() const {
  if (auto s = CheckPort("--grpc-port", grpc_port, false); !s.ok()) return s;
  if (auto s = CheckPort("--http-port", http_port, true); !s.ok()) return s;
  if (auto s = CheckPort("--metrics-port", metrics_port, true); !s.ok()) return s;
  if (workers < 0 || workers > 1024) {
    return absl::InvalidArgumentError(
        absl::StrCat("--workers must be in [0, 1024] (got ", workers, ")"));
  }
  if (max_queued < 0 || max_queued > 100'000) {
    return absl::InvalidArgumentError(
        absl::StrCat("--max-queued must be in [0, 100000] (got ", max_queued, ")"));
  }
  if (batch_read_ahead < 0 || batch_read_ahead > 4096) {
    return absl::InvalidArgumentError(
        absl::StrCat("--batch-read-ahead must be in [0, 4096] (got ", batch_read_ahead, ")"));
  }
  if (batch_max_items < 1 || batch_max_items > 1'000'000'000) {
    return absl::InvalidArgumentError(
        absl::StrCat("--batch-max-items must be in [1, 1000000000] (got ", batch_max_items, ")"));
  }
  if (http_max_connections < 1 || http_max_connections > 1'000'000) {
    return absl::InvalidArgumentError(absl::StrCat(
        "--http-max-connections must be in [1, 1000000] (got ", http_max_connections, ")"));
  }
  for (const auto& [flag, ms] :
       {std::pair<const char*, int64_t>{"--http-header-timeout-ms", http_header_timeout_ms},
        {"--http-body-timeout-ms", http_body_timeout_ms},
        {"--http-idle-timeout-ms", http_idle_timeout_ms}}) {
    if (ms < 1 || ms > 3'600'000) {
      return absl::InvalidArgumentError(
          absl::StrCat(flag, " must be in [1, 3600000] (got ", ms, ")"));
    }
  }
  if (max_message_bytes < 1024 || max_message_bytes > (int64_t{1} << 30)) {
    return absl::InvalidArgumentError(
        absl::StrCat("--max-message-bytes must be in [1024, 2^30] (got ", max_message_bytes, ")"));
  }
  if (http_max_body_bytes_in_flight != 0 && (http_max_body_bytes_in_flight < max_message_bytes ||
                                             http_max_body_bytes_in_flight > (int64_t{1} << 40))) {
    return absl::InvalidArgumentError(absl::StrCat(
        "--http-max-body-bytes-in-flight must be 0 (auto) or in [--max-message-bytes = ",
        max_message_bytes, ", 2^40] (got ", http_max_body_bytes_in_flight, ")"));
  }
  if (http_deadline_ms < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("--http-deadline-ms must be >= 1 (got ", http_deadline_ms, ")"));
  }
  if (max_deadline_ms < http_deadline_ms) {
    return absl::InvalidArgumentError(
        absl::StrCat("--max-deadline-ms must be >= --http-deadline-ms (got ", max_deadline_ms,
                     " < ", http_deadline_ms, ")"));
  }
  if (grpc_default_deadline_ms < 0 || grpc_default_deadline_ms > max_deadline_ms) {
    return absl::InvalidArgumentError(absl::StrCat(
        "--grpc-default-deadline-ms must be in [0, --max-deadline-ms = ", max_deadline_ms,
        "] (got ", grpc_default_deadline_ms, ")"));
  }
  if (max_queued_bytes != 0 && max_queued_bytes < max_message_bytes) {
    return absl::InvalidArgumentError(absl::StrCat(
        "--max-queued-bytes must be 0 (auto) or >= --max-message-bytes = ", max_message_bytes,
        " (got ", max_queued_bytes, ")"));
  }
  if (grpc_memory_bytes != 0 && grpc_memory_bytes < (int64_t{16} << 20)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "--grpc-memory-bytes must be 0 (auto) or >= 16777216 (got ", grpc_memory_bytes, ")"));
  }
  if (listener_check_interval_ms != 0 &&
      (listener_check_interval_ms < 100 || listener_check_interval_ms > 600'000)) {
    return absl::InvalidArgumentError(
        absl::StrCat("--listener-check-interval-ms must be 0 (off) or in [100, 600000] (got ",
                     listener_check_interval_ms, ")"));
  }
  if (listener_check_failures < 1 || listener_check_failures > 1000) {
    return absl::InvalidArgumentError(absl::StrCat(
        "--listener-check-failures must be in [1, 1000] (got ", listener_check_failures, ")"));
  }
  if (!(drain_seconds >= 0.0 && drain_seconds <= 3600.0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("--drain-seconds must be in [0, 3600] (got ", drain_seconds, ")"));
  }
  if (log_format != "json" && log_format != "text") {
    return absl::InvalidArgumentError(
        absl::StrCat("--log-format must be json or text (got ", log_format, ")"));
  }
  static constexpr const char* kLevels[] = {"trace", "debug",    "info", "warn",
                                            "error", "critical", "off"};
  if (std::find(std::begin(kLevels), std::end(kLevels), log_level) == std::end(kLevels)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "--log-level must be one of trace, debug, info, warn, error, critical, off (got ",
        log_level, ")"));
  }
  if (tls_cert.empty() != tls_key.empty()) {
    return absl::InvalidArgumentError(tls_cert.empty()
                                          ? "--tls-cert must be set when --tls-key is set"
                                          : "--tls-key must be set when --tls-cert is set");
  }
  if (!tls_client_ca.empty() && tls_cert.empty()) {
    return absl::InvalidArgumentError(
        "--tls-client-ca needs --tls-cert and --tls-key (mutual TLS runs over TLS)");
  }
  return HandlerLimits().Validate();
}

void AddFlags(CLI::App& app, ServerOptions* o) {
  app.add_option("--bind-address", o->bind_address, "Address all listeners bind to")
      ->capture_default_str();
  app.add_option("--metrics-bind-address", o->metrics_bind_address,
                 "Address the metrics listener binds to (empty = --bind-address)")
      ->capture_default_str();
  app.add_option("--tls-cert", o->tls_cert,
                 "PEM server certificate (chain): TLS on the gRPC and HTTP ports");
  app.add_option("--tls-key", o->tls_key, "PEM private key of --tls-cert");
  app.add_option("--tls-client-ca", o->tls_client_ca,
                 "PEM CA: require and verify client certificates (mutual TLS) on both ports");
  app.add_option("--auth-token-file", o->auth_token_file,
                 "Bearer tokens, one per line (SIGHUP reloads); calls need "
                 "'authorization: Bearer <token>'");
  app.add_option("--grpc-port", o->grpc_port, "gRPC port (0 = pick a free port)")
      ->capture_default_str();
  app.add_option("--http-port", o->http_port,
                 "HTTP/JSON port (0 = pick a free port, -1 = disabled)")
      ->capture_default_str();
  app.add_option("--metrics-port", o->metrics_port,
                 "Prometheus /metrics port (0 = pick a free port, -1 = disabled)")
      ->capture_default_str();
  app.add_option("--workers", o->workers,
                 "Computations run at once (0 = number of cores, at least 2)")
      ->capture_default_str();
  app.add_option("--max-queued", o->max_queued,
                 "Calls that may wait for a compute slot; past it calls are refused at once "
                 "with UNAVAILABLE (HTTP 503)")
      ->capture_default_str();
  app.add_option("--batch-read-ahead", o->batch_read_ahead,
                 "Items of one ComputeStrategyBatch call read but not yet answered "
                 "(0 = 2 x workers)")
      ->capture_default_str();
  app.add_option("--batch-max-items", o->batch_max_items,
                 "Items one ComputeStrategyBatch call may carry (past it: RESOURCE_EXHAUSTED, "
                 "HTTP 413)")
      ->capture_default_str();
  app.add_option("--http-max-connections", o->http_max_connections,
                 "HTTP connections held open at once (more are answered 503 and closed)")
      ->capture_default_str();
  app.add_option("--http-header-timeout-ms", o->http_header_timeout_ms,
                 "Time a client has to send a request's header (and TLS handshake)")
      ->capture_default_str();
  app.add_option("--http-body-timeout-ms", o->http_body_timeout_ms,
                 "Time a client has to send a request's body after its header")
      ->capture_default_str();
  app.add_option("--http-idle-timeout-ms", o->http_idle_timeout_ms,
                 "A kept-alive HTTP connection with no request for this long is closed")
      ->capture_default_str();
  app.add_option("--max-message-bytes", o->max_message_bytes,
                 "Largest gRPC message or HTTP body in bytes")
      ->capture_default_str();
  app.add_option("--http-max-body-bytes-in-flight", o->http_max_body_bytes_in_flight,
                 "HTTP request bodies held at once, in bytes, server-wide (past it: 503); "
                 "0 means min(memory / 8, 256 MiB), memory = MemTotal or the cgroup's "
                 "memory.max")
      ->capture_default_str();
  app.add_option("--http-deadline-ms", o->http_deadline_ms,
                 "HTTP deadline when the request has no X-Request-Timeout-Ms header")
      ->capture_default_str();
  app.add_option("--max-deadline-ms", o->max_deadline_ms,
                 "Longest deadline any call may run for (longer ones are shortened)")
      ->capture_default_str();
  app.add_option("--grpc-default-deadline-ms", o->grpc_default_deadline_ms,
                 "Deadline of a gRPC call sent without one (0 = --http-deadline-ms); longer "
                 "work sets its own, up to --max-deadline-ms")
      ->capture_default_str();
  app.add_option("--max-queued-bytes", o->max_queued_bytes,
                 "Encoded bytes of all calls waiting for a compute slot; past it calls are "
                 "refused with UNAVAILABLE (HTTP 503) (0 = 1/16 of memory, at least 64 MiB)")
      ->capture_default_str();
  app.add_option("--grpc-memory-bytes", o->grpc_memory_bytes,
                 "gRPC transport memory (ResourceQuota); under its pressure new gRPC "
                 "connections are dropped (0 = 1/4 of memory, at least 256 MiB)")
      ->capture_default_str();
  app.add_flag("--grpc-accept-compression", o->grpc_accept_compression,
               "Accept gzip/deflate gRPC request messages (off: refused with UNIMPLEMENTED "
               "before inflation; on, inflation is not bounded by --max-message-bytes)")
      ->capture_default_str();
  app.add_option("--listener-check-interval-ms", o->listener_check_interval_ms,
                 "Period (and timeout) of the gRPC listener self-check on loopback (0 = off)")
      ->capture_default_str();
  app.add_option("--listener-check-failures", o->listener_check_failures,
                 "Failed self-checks in a row after which /healthz, /readyz and gRPC "
                 "health report not serving")
      ->capture_default_str();
  app.add_option("--drain-seconds", o->drain_seconds,
                 "On SIGTERM/SIGINT, time in-flight calls get before being cancelled")
      ->capture_default_str();
  app.add_option("--log-format", o->log_format, "json or text")->capture_default_str();
  app.add_option("--log-level", o->log_level, "trace, debug, info, warn, error, critical or off")
      ->capture_default_str();
  app.add_option("--max-evaders", o->limits.max_evaders, "Most evaders in any request")
      ->capture_default_str();
  app.add_option("--max-exhaustive-n", o->limits.max_exhaustive_n,
                 "Most evaders for EXHAUSTIVE (2^n assignments)")
      ->capture_default_str();
  app.add_option("--max-sampling-work", o->limits.max_sampling_work,
                 "Largest samples x n for RANDOM_SAMPLING")
      ->capture_default_str();
  app.add_option("--max-bound-n", o->limits.max_bound_n, "Largest n for UpperBound")
      ->capture_default_str();
  app.add_option("--max-tour-points", o->limits.max_tour_points, "Most evaders for CaptureTour")
      ->capture_default_str();
  app.add_option("--max-call-memory-bytes", o->limits.max_call_memory_bytes,
                 "Largest estimated working memory of one call (refused before work)")
      ->capture_default_str();
  app.add_option("--max-seq-grec-passes", o->limits.max_seq_grec_passes,
                 "Largest seq_grec_max_passes for SEQ_GREC")
      ->capture_default_str();
  app.add_option("--max-plan-exact-evaders", o->limits.max_plan_exact_evaders,
                 "Most evaders for EXACT PlanCapture with one pursuer")
      ->capture_default_str();
  app.add_option("--max-plan-exact-evaders-multi", o->limits.max_plan_exact_evaders_multi,
                 "Most evaders for EXACT PlanCapture with several pursuers")
      ->capture_default_str();
  app.add_option("--max-plan-evaders", o->limits.max_plan_evaders,
                 "Most evaders for PlanCapture (any method)")
      ->capture_default_str();
  app.add_option("--max-plan-pursuers", o->limits.max_plan_pursuers,
                 "Most pursuers for PlanCapture")
      ->capture_default_str();
}

}  // namespace evasion::server
