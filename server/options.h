// SPDX-License-Identifier: Apache-2.0
// Server configuration: ports, limits, deadlines, logging and shutdown policy, each with a
// command-line flag (CLI11). A plain value type; Validate() names the offending flag.
// Thread-safe to read after construction.
#ifndef EVASION_SERVER_OPTIONS_H_
#define EVASION_SERVER_OPTIONS_H_

#include <atomic>
#include <cstdint>
#include <string>

#include "CLI/CLI.hpp"
#include "absl/status/status.h"
#include "api/handlers.h"
#include "server/http_security.h"

namespace evasion::server {

struct ServerOptions {
  // Address every listener binds to. Default: 0.0.0.0.
  std::string bind_address = "0.0.0.0";
  // Address of the metrics listener; empty means --bind-address. Default: empty.
  std::string metrics_bind_address;
  // 0 picks a free port (the bound port is logged and returned by EvasionServer).
  // Default: 50051 / 8080 / 9464. REQUIRES: 0 <= port <= 65535; -1 disables HTTP/metrics.
  int grpc_port = 50051;
  int http_port = 8080;
  int metrics_port = 9464;

  // Computations run at once (both transports share these slots); I/O threads are
  // sized from it. 0 means the number of cores (at least 2). Default: 0.
  int workers = 0;

  // Calls that may wait for a compute slot (both transports); past it a call is refused
  // at once with UNAVAILABLE (HTTP 503 + Retry-After). gRPC advertises
  // MAX_CONCURRENT_STREAMS = workers + max_queued per connection. Default: 128.
  // REQUIRES: 0 <= max_queued <= 100000.
  int max_queued = 128;
  // ComputeStrategyBatch (gRPC stream and POST /v1/strategy:batch, docs/service.md "Batch
  // stream"): items one call holds at once, read but not yet answered (0 means 2 x
  // workers), and items one call may carry; the next one ends the call with
  // RESOURCE_EXHAUSTED (HTTP 413). Defaults: 0 and 1000000.
  // REQUIRES: 0 <= batch_read_ahead <= 4096; 1 <= batch_max_items <= 10^9.
  int batch_read_ahead = 0;
  int64_t batch_max_items = 1'000'000;

  // HTTP connections held open at once; a connection past it is answered 503 and closed.
  // Default: 10000. REQUIRES: 1 <= http_max_connections <= 1000000.
  int http_max_connections = 10'000;
  // A request's header (and TLS handshake) must arrive within this. Default: 10 s.
  int64_t http_header_timeout_ms = 10'000;
  // A request's body must arrive within this after its header. Default: 30 s.
  int64_t http_body_timeout_ms = 30'000;
  // A kept-alive connection with no request for this long is closed. Default: 60 s.
  int64_t http_idle_timeout_ms = 60'000;

  // Largest request message (gRPC) or body (HTTP). Default: 4 MiB.
  int64_t max_message_bytes = 4 * 1024 * 1024;
  // Bytes of HTTP request bodies held at once, server-wide (being received, or waiting
  // for and in computation); past it a request is answered 503 + Retry-After. 0 means
  // min(memory / 8, 256 MiB) (MemTotal, or the cgroup's memory.max when lower), at least
  // max_message_bytes. Default: 0.
  // REQUIRES: 0, or max_message_bytes <= it <= 2^40.
  int64_t http_max_body_bytes_in_flight = 0;
  // Deadline of an HTTP request without an X-Request-Timeout-Ms header. Default: 30 s.
  int64_t http_deadline_ms = 30'000;
  // Cap on any deadline (gRPC or HTTP header); longer ones are shortened. Default: 10 min.
  int64_t max_deadline_ms = 600'000;
  // Deadline of a gRPC call that carries none (no grpc-timeout); 0 means --http-deadline-ms.
  // Longer work asks for its deadline explicitly, up to --max-deadline-ms. Default: 0.
  // REQUIRES: 0 <= grpc_default_deadline_ms <= max_deadline_ms.
  int64_t grpc_default_deadline_ms = 0;
  // Encoded bytes (gRPC: the request's ByteSizeLong; HTTP: the same of the parsed body) of
  // all calls waiting for a compute slot; past it a call is refused with UNAVAILABLE (HTTP
  // 503 + Retry-After). 0 means 1/16 of physical memory, at least 64 MiB. Default: 0.
  // REQUIRES: 0 or >= max_message_bytes.
  int64_t max_queued_bytes = 0;
  // gRPC transport memory (grpc::ResourceQuota: read buffers, frames, messages being
  // received); under its pressure gRPC drops new connections. 0 means 1/4 of physical
  // memory, at least 256 MiB. Default: 0. REQUIRES: 0 or >= 16 MiB.
  int64_t grpc_memory_bytes = 0;
  // Accept gzip/deflate-compressed gRPC request messages. Off, a compressed message is
  // refused by gRPC before it is inflated (UNIMPLEMENTED; docs/security.md: with it on,
  // a small message may inflate to far more than --max-message-bytes before it is
  // refused). Default: false.
  bool grpc_accept_compression = false;
  // Every interval the gRPC listener must answer a fresh loopback connection's HTTP/2
  // preface (or TLS ClientHello) within the interval; after this many failures in a row,
  // /healthz, /readyz and gRPC health report not serving (a supervisor restarts the
  // process). 0 disables the check. Default: 2000 ms and 3.
  // REQUIRES: interval 0 or in [100, 600000]; failures in [1, 1000].
  int64_t listener_check_interval_ms = 2'000;
  int listener_check_failures = 3;
  // On SIGTERM/SIGINT, in-flight calls get this long to finish before being cancelled.
  // Default: 10 s.
  double drain_seconds = 10.0;

  // "json" or "text". Default: text.
  std::string log_format = "text";
  // trace, debug, info, warn, error, critical, off. Default: info.
  std::string log_level = "info";

  // Policy limits handed to every api handler. The server sets
  // limits.max_response_bytes to max_message_bytes (see HandlerLimits()).
  api::Limits limits;

  // TLS and authentication (docs/security.md). PEM files; empty means off.
  // tls_cert and tls_key go together; tls_client_ca REQUIRES them.
  std::string tls_cert;
  std::string tls_key;
  std::string tls_client_ca;
  // Bearer tokens, one per line; empty means no authentication. SIGHUP reloads it.
  std::string auth_token_file;

  // `limits` with the response bound tied to --max-message-bytes.
  api::Limits HandlerLimits() const;

  // TLS and authorization of the HTTP port; set by code (the flags that fill it live
  // with the security options). Default: plaintext, no authorization.
  HttpSecurity http_security;

  // Resolved worker count (workers, or the number of cores, at least 2).
  int ResolvedWorkers() const;
  // batch_read_ahead with 0 resolved (2 x ResolvedWorkers()).
  int ResolvedBatchReadAhead() const;
  // grpc_default_deadline_ms, max_queued_bytes and grpc_memory_bytes with 0 resolved.
  int64_t ResolvedGrpcDefaultDeadlineMs() const;
  int64_t ResolvedMaxQueuedBytes() const;
  int64_t ResolvedGrpcMemoryBytes() const;

  // Set by code: false once the gRPC listener's self-check has failed (the HTTP port's
  // /healthz and /readyz then answer 503). May be null (no check).
  const std::atomic<bool>* grpc_listener_ok = nullptr;

  absl::Status Validate() const;
};

// Registers every flag of `options` on `app` (`--grpc-port`, `--max-exhaustive-n`, ...).
// `options` must outlive the parse.
void AddFlags(CLI::App& app, ServerOptions* options);

}  // namespace evasion::server

#endif  // EVASION_SERVER_OPTIONS_H_
