#include "server/server.h"

#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>

#include "absl/strings/str_cat.h"
#include "grpcpp/ext/proto_server_reflection_plugin.h"
#include "grpcpp/grpcpp.h"
#include "grpcpp/health_check_service_interface.h"
#include "grpcpp/resource_quota.h"
#include "grpc/compression.h"
#include "grpc/health/v1/health.pb.h"
#include "prometheus/exposer.h"
#include "server/dispatch.h"
#include "server/grpc_service.h"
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
  dispatcher_ = std::make_unique<Dispatcher>(options_.HandlerLimits(), workers,
                                             options_.max_queued, metrics_.get(),
                                             options_.ResolvedMaxQueuedBytes());

  const std::string& metrics_address = options_.metrics_bind_address.empty()
                                           ? options_.bind_address
                                           : options_.metrics_bind_address;
  if (options_.metrics_port >= 0) {
    try {
      exposer_ = std::make_unique<prometheus::Exposer>(
          absl::StrCat(metrics_address, ":", options_.metrics_port), 1);
    } catch (const std::exception& e) {
      return absl::UnavailableError(absl::StrCat("--metrics-port: cannot bind ",
                                                 metrics_address, ":",
                                                 options_.metrics_port, ": ", e.what()));
    }
    exposer_->RegisterCollectable(metrics_->registry());
    const auto ports = exposer_->GetListeningPorts();
    metrics_port_ = ports.empty() ? options_.metrics_port : ports.front();
  }

  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  // grpc++'s health service does not register grpc/health/v1/health.proto with the
  // generated pool; touching one of its generated messages links that file in (from
  // evasion_third_party_proto), so reflection resolves the Health service it lists.
  (void)grpc::health::v1::HealthCheckRequest::descriptor();
  grpc_service_ = std::make_unique<EvasionGrpcService>(
      dispatcher_.get(), &abort_, options_.max_deadline_ms,
      options_.ResolvedGrpcDefaultDeadlineMs(), tokens);
  grpc::ServerBuilder builder;
  builder.AddListeningPort(absl::StrCat(options_.bind_address, ":", options_.grpc_port),
                           GrpcServerCredentials(tls_.get()), &grpc_port_);
  builder.SetMaxReceiveMessageSize(static_cast<int>(options_.max_message_bytes));
  // The handlers refuse, before any work, a response that could pass this (api/budget.h);
  // this is the backstop.
  builder.SetMaxSendMessageSize(static_cast<int>(options_.max_message_bytes));
  // The service uses the callback API: no gRPC thread waits for a computation, the
  // dispatcher queues up to --max-queued calls and sheds the rest with UNAVAILABLE.
  // Advertising workers + max_queued streams per connection lets a client on one
  // connection hold itself back before the server would shed its calls.
  builder.AddChannelArgument(GRPC_ARG_MAX_CONCURRENT_STREAMS, workers + options_.max_queued);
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
  if (!options_.grpc_accept_compression) {
    builder.AddChannelArgument(GRPC_COMPRESSION_CHANNEL_ENABLED_ALGORITHMS_BITSET,
                               1 << GRPC_COMPRESS_NONE);
  }
  // Transport memory (read buffers, frames, messages in flight). grpc 1.51 has no cap on
  // the number of connections; under this quota's pressure it drops new ones.
  grpc::ResourceQuota quota("evasion-grpc");
  quota.Resize(static_cast<std::size_t>(options_.ResolvedGrpcMemoryBytes()));
  builder.SetResourceQuota(quota);
  // The reflection service is synchronous; it alone uses gRPC's sync thread pool.
  builder.SetSyncServerOption(grpc::ServerBuilder::SyncServerOption::NUM_CQS, 1);
  builder.SetSyncServerOption(grpc::ServerBuilder::SyncServerOption::MIN_POLLERS, 1);
  builder.SetSyncServerOption(grpc::ServerBuilder::SyncServerOption::MAX_POLLERS, 2);
  builder.RegisterService(grpc_service_.get());
  grpc_server_ = builder.BuildAndStart();
  if (grpc_server_ == nullptr || grpc_port_ <= 0) {
    grpc_server_.reset();
    return absl::UnavailableError(absl::StrCat("--grpc-port: cannot bind ",
                                               options_.bind_address, ":",
                                               options_.grpc_port, " (in use?)"));
  }
  grpc::HealthCheckServiceInterface* health = grpc_server_->GetHealthCheckService();
  health->SetServingStatus(kServiceName, true);
  health->SetServingStatus(true);
  if (options_.listener_check_interval_ms > 0) {
    ListenerProbe probe;
    probe.host = options_.bind_address;
    probe.port = grpc_port_;
    probe.tls = tls_ != nullptr;
    probe.timeout_ms = options_.listener_check_interval_ms;
    listener_check_ = std::make_unique<ListenerCheck>(
        probe, options_.listener_check_interval_ms, options_.listener_check_failures,
        [health] {
          health->SetServingStatus(kServiceName, false);
          health->SetServingStatus(false);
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
            {"tls", tls_ == nullptr ? "off" : tls_->mutual() ? "mutual" : "on"},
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
    grpc_server_->GetHealthCheckService()->SetServingStatus(kServiceName, false);
    ++running;
    grpc_thread = std::thread([&] {
      // Refuses new calls now; cancels calls still running at the deadline.
      grpc_server_->Shutdown(std::chrono::system_clock::now() +
                             std::chrono::duration_cast<std::chrono::system_clock::duration>(
                                 drain));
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
  exposer_.reset();
  LogEvent(spdlog::level::info, "stopped", {});
}

}  // namespace evasion::server
