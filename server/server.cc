// SPDX-License-Identifier: Apache-2.0
#include "server/server.h"

#include <netdb.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "grpc/compression.h"
#include "grpcpp/ext/proto_server_reflection_plugin.h"
#include "grpcpp/grpcpp.h"
#include "grpcpp/resource_quota.h"
#include "prometheus/exposer.h"
#include "server/dispatch.h"
#include "server/grpc_service.h"
#include "server/health_service.h"
#include "server/http_service.h"
#include "server/listener_check.h"
#include "server/metrics.h"
#include "server/request_log.h"

#ifndef EVASION_VERSION
#define EVASION_VERSION "unknown"
#endif
#ifndef EVASION_GIT_REVISION
#define EVASION_GIT_REVISION "unknown"
#endif

namespace evasion::server {
namespace {

// Opens and closes one TCP connection to address:port (the wildcard addresses mean
// loopback); errors are ignored. Used to wake a listener blocked in poll.
void Knock(const std::string& address, int port) {
  const std::string host = address == "0.0.0.0" ? "127.0.0.1" : address == "::" ? "::1" : address;
  addrinfo hints{};
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_NUMERICHOST | AI_NUMERICSERV;
  addrinfo* found = nullptr;
  if (getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &found) != 0) return;
  const int fd = socket(found->ai_family, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd >= 0) {
    (void)connect(fd, found->ai_addr, found->ai_addrlen);
    close(fd);
  }
  freeaddrinfo(found);
}

// The gRPC port's transport settings: message sizes, streams per connection, keepalive,
// compression, the memory quota and the sync pool of the reflection service.
void ConfigureGrpcTransport(const ServerOptions& options, int workers,
                            grpc::ServerBuilder& builder) {
  builder.SetMaxReceiveMessageSize(static_cast<int>(options.max_message_bytes));
  // The handlers refuse, before any work, a response that could pass this (api/budget.h);
  // this is the backstop.
  builder.SetMaxSendMessageSize(static_cast<int>(options.max_message_bytes));
  // The service uses the callback API: no gRPC thread waits for a computation, the
  // dispatcher queues up to --max-queued calls and sheds the rest with UNAVAILABLE.
  // Advertising workers + max_queued streams per connection, plus kHealthStreamHeadroom
  // for health checks and reflection, lets a client on one connection hold itself back
  // before the server would shed its calls, and leaves a health check on a connection
  // full of computing calls a stream of its own (docs/service.md, "Sizing a client").
  builder.AddChannelArgument(GRPC_ARG_MAX_CONCURRENT_STREAMS,
                             workers + options.max_queued + kHealthStreamHeadroom);
  // Keepalive: clients may ping every 10 s (Kubernetes' common advice), with or without
  // calls in flight; 5 s leaves room for timer jitter. A client pinging faster still gets
  // GOAWAY after GRPC_ARG_HTTP2_MAX_PING_STRIKES bad pings.
  builder.AddChannelArgument(GRPC_ARG_HTTP2_MIN_RECV_PING_INTERVAL_WITHOUT_DATA_MS, 5000);
  builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_PERMIT_WITHOUT_CALLS, 1);
  builder.AddChannelArgument(GRPC_ARG_HTTP2_MAX_PING_STRIKES, 2);
  // Compression: grpc 1.51 inflates a whole message before it checks the size limit (a
  // 1 MB gzip bomb cost 1 GB of RSS and 5.6 s of CPU), so by default only identity is
  // enabled and a compressed message is refused, by its grpc-encoding header, before it
  // is read (UNIMPLEMENTED "Compression algorithm 'gzip' is disabled.").
  if (!options.grpc_accept_compression) {
    builder.AddChannelArgument(GRPC_COMPRESSION_CHANNEL_ENABLED_ALGORITHMS_BITSET,
                               1 << GRPC_COMPRESS_NONE);
  }
  // Transport memory (read buffers, frames, messages in flight). grpc 1.51 has no cap on
  // the number of connections; under this quota's pressure it drops new ones.
  grpc::ResourceQuota quota("evasion-grpc");
  quota.Resize(static_cast<std::size_t>(options.ResolvedGrpcMemoryBytes()));
  builder.SetResourceQuota(quota);
  // The reflection service is synchronous; it alone uses gRPC's sync thread pool.
  builder.SetSyncServerOption(grpc::ServerBuilder::SyncServerOption::NUM_CQS, 1);
  builder.SetSyncServerOption(grpc::ServerBuilder::SyncServerOption::MIN_POLLERS, 1);
  builder.SetSyncServerOption(grpc::ServerBuilder::SyncServerOption::MAX_POLLERS, 2);
}

}  // namespace

EvasionServer::EvasionServer(ServerOptions options) : options_(std::move(options)) {}

EvasionServer::~EvasionServer() { Shutdown(); }

absl::Status EvasionServer::Start() {
  if (started_) return absl::FailedPreconditionError("EvasionServer::Start called twice");
  if (absl::Status s = options_.Validate(); !s.ok()) return s;
  started_ = true;
  absl::StatusOr<std::shared_ptr<const TlsFiles>> tls = LoadTlsFiles(options_);
  if (!tls.ok()) return tls.status();
  tls_ = *std::move(tls);
  if (!options_.auth_token_file.empty()) {
    absl::StatusOr<std::size_t> count = tokens_.Load(options_.auth_token_file);
    if (!count.ok()) return count.status();
    LogEvent(spdlog::level::info, "tokens_loaded",
             {{"path", options_.auth_token_file}, {"tokens", static_cast<int64_t>(*count)}});
  }
  const TokenSet* tokens = options_.auth_token_file.empty() ? nullptr : &tokens_;
  const int workers = options_.ResolvedWorkers();
  metrics_ = std::make_unique<Metrics>(EVASION_VERSION, EVASION_GIT_REVISION);
  dispatcher_ = std::make_unique<Dispatcher>(options_.HandlerLimits(), workers, options_.max_queued,
                                             metrics_.get(), options_.ResolvedMaxQueuedBytes());

  const std::string& metrics_address =
      options_.metrics_bind_address.empty() ? options_.bind_address : options_.metrics_bind_address;
  if (options_.metrics_port >= 0) {
    try {
      // civetweb gives each connection a thread until its request is read: with one
      // thread, one silent connection held every scrape for civetweb's 30 s default.
      // Four threads and a 5 s read/write timeout bound what silent connections cost.
      exposer_ = std::make_unique<prometheus::Exposer>(std::vector<std::string>{
          "listening_ports", absl::StrCat(metrics_address, ":", options_.metrics_port),
          "num_threads", "4", "request_timeout_ms", "5000"});
    } catch (const std::exception& e) {
      return absl::UnavailableError(absl::StrCat("--metrics-port: cannot bind ", metrics_address,
                                                 ":", options_.metrics_port, ": ", e.what()));
    }
    exposer_->RegisterCollectable(metrics_->registry());
    const auto ports = exposer_->GetListeningPorts();
    metrics_port_ = ports.empty() ? options_.metrics_port : ports.front();
  }

  // The project's own Health service (server/health_service.h), not gRPC's default one:
  // that one cannot end its Watch streams, so an open Watch held shutdown for the whole
  // drain and never saw NOT_SERVING.
  grpc::EnableDefaultHealthCheckService(false);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  health_ = std::make_unique<HealthService>();
  grpc_service_ = std::make_unique<EvasionGrpcService>(
      dispatcher_.get(), &abort_, options_.max_deadline_ms,
      options_.ResolvedGrpcDefaultDeadlineMs(), tokens,
      BatchLimits{options_.ResolvedBatchReadAhead(), options_.batch_max_items});
  grpc::ServerBuilder builder;
  builder.AddListeningPort(absl::StrCat(options_.bind_address, ":", options_.grpc_port),
                           GrpcServerCredentials(tls_.get()), &grpc_port_);
  ConfigureGrpcTransport(options_, workers, builder);
  builder.RegisterService(grpc_service_.get());
  builder.RegisterService(health_.get());
  grpc_server_ = builder.BuildAndStart();
  if (grpc_server_ == nullptr || grpc_port_ <= 0) {
    grpc_server_.reset();
    return absl::UnavailableError(absl::StrCat("--grpc-port: cannot bind ", options_.bind_address,
                                               ":", options_.grpc_port, " (in use?)"));
  }
  health_->SetServingStatus(kServiceName, true);
  health_->SetServingStatus("", true);
  if (options_.listener_check_interval_ms > 0) {
    ListenerProbe probe;
    probe.host = options_.bind_address;
    probe.port = grpc_port_;
    probe.tls = tls_ != nullptr;
    probe.timeout_ms = options_.listener_check_interval_ms;
    HealthService* health = health_.get();
    listener_check_ = std::make_unique<ListenerCheck>(
        probe, options_.listener_check_interval_ms, options_.listener_check_failures, [health] {
          health->SetServingStatus(kServiceName, false);
          health->SetServingStatus("", false);
        });
  }

  if (options_.http_port >= 0) {
    // TLS and tokens on the HTTP port through its security hook (server/http_security.h).
    ServerOptions http_options = options_;
    if (tls_ != nullptr) {
      HttpTlsConfig tls;
      tls.cert_chain_pem = tls_->cert_pem;
      tls.private_key_pem = tls_->key_pem;
      tls.client_ca_pem = tls_->client_ca_pem;
      http_options.http_security.tls = std::move(tls);
    }
    if (tokens != nullptr) {
      http_options.http_security.authorize = [tokens](std::string_view header) {
        return tokens->Check(header);
      };
    }
    if (listener_check_) http_options.grpc_listener_ok = listener_check_->healthy_flag();
    http_ = std::make_unique<HttpService>(http_options, dispatcher_.get(), &abort_, &ready_);
    absl::StatusOr<int> port = http_->Start(options_.bind_address, options_.http_port);
    if (!port.ok()) return port.status();
    http_port_ = *port;
  }
  ready_.store(true);
  if (listener_check_) listener_check_->Start();
  LogEvent(spdlog::level::info, "started",
           {{"version", EVASION_VERSION},
            {"revision", EVASION_GIT_REVISION},
            {"grpc_port", static_cast<int64_t>(grpc_port_)},
            {"http_port", static_cast<int64_t>(http_port_)},
            {"metrics_port", static_cast<int64_t>(metrics_port_)},
            {"workers", static_cast<int64_t>(workers)},
            {"max_queued", static_cast<int64_t>(options_.max_queued)},
            {"max_queued_bytes", options_.ResolvedMaxQueuedBytes()},
            {"grpc_memory_bytes", options_.ResolvedGrpcMemoryBytes()},
            {"grpc_default_deadline_ms", options_.ResolvedGrpcDefaultDeadlineMs()},
            {"grpc_compression", options_.grpc_accept_compression ? "accepted" : "refused"},
            {"tls", tls_ == nullptr  ? "off"
                    : tls_->mutual() ? "mutual"
                                     : "on"},
            {"auth", tokens == nullptr ? "off" : "bearer"},
            {"bind_address", options_.bind_address}});
  return absl::OkStatus();
}

absl::Status EvasionServer::ReloadTokens() {
  if (options_.auth_token_file.empty()) return absl::OkStatus();
  absl::StatusOr<std::size_t> count = tokens_.Load(options_.auth_token_file);
  if (!count.ok()) {
    LogEvent(spdlog::level::err, "tokens_reload_failed",
             {{"path", options_.auth_token_file}, {"message", count.status().message()}});
    return count.status();
  }
  LogEvent(spdlog::level::info, "tokens_reloaded",
           {{"path", options_.auth_token_file}, {"tokens", static_cast<int64_t>(*count)}});
  return absl::OkStatus();
}

void EvasionServer::Shutdown() {
  if (!started_ || stopped_) return;
  stopped_ = true;
  ready_.store(false);
  listener_check_.reset();  // joined before health changes below
  const auto drain = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(options_.drain_seconds));
  const auto drain_deadline = std::chrono::steady_clock::now() + drain;
  LogEvent(spdlog::level::info, "shutting_down", {{"drain_seconds", options_.drain_seconds}});

  std::mutex mu;
  std::condition_variable cv;
  int running = 0;
  auto done = [&] {
    std::lock_guard<std::mutex> lock(mu);
    --running;
    cv.notify_all();
  };
  std::thread grpc_thread, http_thread;
  if (grpc_server_) {
    // NOT_SERVING to every Watch stream, which then ends: an idle Watch must not hold
    // the drain below.
    health_->Shutdown();
    grpc_service_->StopAccepting();
    ++running;
    grpc_thread = std::thread([&] {
      // The calls in flight get the drain. Only then grpc's Shutdown, with a short
      // grace for the last answers to leave: with the drain's deadline it would also
      // wait, after its GOAWAY, for every idle client to close its connection (seconds
      // for grpcio; the whole drain for a client that never acknowledges the GOAWAY's
      // ping), then cancel. Past its deadline it cancels what is left and disconnects.
      constexpr auto kGrace = std::chrono::milliseconds(250);
      while (grpc_service_->CallsInFlight() > 0 &&
             std::chrono::steady_clock::now() < drain_deadline) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
      grpc_server_->Shutdown(std::chrono::system_clock::now() + kGrace);
      done();
    });
  }
  if (http_) {
    http_->StopAccepting();
    ++running;
    http_thread = std::thread([&] {
      http_->Join();
      done();
    });
  }
  {
    std::unique_lock<std::mutex> lock(mu);
    if (!cv.wait_until(lock, drain_deadline, [&] { return running == 0; })) {
      // Drain period over: make every remaining computation stop at its next poll.
      abort_.store(true);
      LogEvent(spdlog::level::warn, "drain_deadline_passed", {{"in_progress", int64_t{running}}});
    }
    cv.wait(lock, [&] { return running == 0; });
  }
  if (grpc_thread.joinable()) grpc_thread.join();
  if (http_thread.joinable()) http_thread.join();
  if (grpc_server_) grpc_server_->Wait();
  if (exposer_) {
    // civetweb's listener polls its socket with a 2 s timeout and sees the stop flag only
    // when that poll returns, so closing took 0-2 s; a connection wakes it at once.
    const std::string& address = options_.metrics_bind_address.empty()
                                     ? options_.bind_address
                                     : options_.metrics_bind_address;
    std::atomic<bool> closed{false};
    std::thread knocker([&] {
      while (!closed.load()) {
        Knock(address, metrics_port_);
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    });
    exposer_.reset();
    closed.store(true);
    knocker.join();
  }
  LogEvent(spdlog::level::info, "stopped", {});
}

}  // namespace evasion::server
