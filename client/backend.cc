// SPDX-License-Identifier: Apache-2.0
#include "client/backend.h"

#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <thread>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "evasion/field_error.h"
#include "evasion/v1/evasion.grpc.pb.h"
#include "google/rpc/error_details.pb.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "grpcpp/grpcpp.h"

namespace evasion::cli {
namespace {

constexpr double kMaxTimeoutSeconds = 86'400.0;
// Large requests answer with one Intercept per evader; allow far more than gRPC's 4 MB.
constexpr int kMaxReceiveBytes = 512 * 1024 * 1024;

using Clock = std::chrono::steady_clock;

// The same words in-process and remote, so the two print the same error line.
absl::Status DeadlineError(double seconds) {
  return absl::DeadlineExceededError(
      absl::StrCat("deadline of ", seconds, " s (--timeout) exceeded"));
}

class LocalBackend final : public Backend {
 public:
  LocalBackend(const api::Limits& limits, double timeout_seconds)
      : limits_(limits), timeout_seconds_(timeout_seconds) {}

  absl::StatusOr<v1::ComputeStrategyResponse> ComputeStrategy(
      const v1::ComputeStrategyRequest& request) override {
    return api::ComputeStrategy(request, limits_, MakeInterrupt());
  }
  absl::StatusOr<v1::InterceptTimeResponse> InterceptTime(
      const v1::InterceptTimeRequest& request) override {
    return api::InterceptTime(request, limits_, MakeInterrupt());
  }
  absl::StatusOr<v1::UpperBoundResponse> UpperBound(const v1::UpperBoundRequest& request) override {
    return api::UpperBound(request, limits_, MakeInterrupt());
  }
  absl::StatusOr<v1::CaptureTourResponse> CaptureTour(
      const v1::CaptureTourRequest& request) override {
    return api::CaptureTour(request, limits_, MakeInterrupt());
  }
  absl::StatusOr<v1::PlanCaptureResponse> PlanCapture(
      const v1::PlanCaptureRequest& request) override {
    return api::PlanCapture(request, limits_, MakeInterrupt());
  }
  absl::Status ComputeStrategyBatch(const std::vector<v1::ComputeStrategyRequest>& requests,
                                    const BatchItemFn& on_item) override {
    const Interrupt interrupt = MakeInterrupt();  // one deadline for the whole batch
    for (std::size_t i = 0; i < requests.size(); ++i) {
      absl::StatusOr<v1::ComputeStrategyResponse> r =
          api::ComputeStrategy(requests[i], limits_, interrupt);
      // As the server ends its stream: the deadline ends the call, not one item.
      if (r.status().code() == absl::StatusCode::kDeadlineExceeded) return r.status();
      v1::ComputeStrategyBatchItem item;
      item.set_index(i);
      if (r.ok()) {
        item.mutable_result()->Swap(&*r);
      } else {
        google::rpc::Status* error = item.mutable_error();
        error->set_code(static_cast<int>(r.status().code()));
        error->set_message(std::string(r.status().message()));
        if (const std::string field = ErrorField(r.status()); !field.empty()) {
          google::rpc::BadRequest bad;
          google::rpc::BadRequest::FieldViolation* v = bad.add_field_violations();
          v->set_field(field);
          v->set_description(error->message());
          error->add_details()->PackFrom(bad);
        }
      }
      on_item(item);
    }
    return absl::OkStatus();
  }

 private:
  Interrupt MakeInterrupt() const {
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(timeout_seconds_));
    const double seconds = timeout_seconds_;
    return [deadline, seconds]() -> absl::Status {
      if (Clock::now() >= deadline) return DeadlineError(seconds);
      return absl::OkStatus();
    };
  }

  api::Limits limits_;
  double timeout_seconds_;
};

// gRPC and absl share the canonical code numbers. The client's own deadline expiry carries
// gRPC's generic text; say which flag set it instead.
absl::Status FromGrpc(const grpc::Status& status, double timeout_seconds) {
  if (status.ok()) return absl::OkStatus();
  if (status.error_code() == grpc::StatusCode::DEADLINE_EXCEEDED &&
      status.error_message() == "Deadline Exceeded") {
    return DeadlineError(timeout_seconds);
  }
  return absl::Status(static_cast<absl::StatusCode>(status.error_code()), status.error_message());
}

// --lb round_robin: spread calls over every address the target resolves to (e.g.
// dns:///evasion:50051 with one A record per replica) and retry a call that failed with
// UNAVAILABLE (a replica stopping or gone) or CANCELLED on another one. All the RPCs are
// idempotent computations, so a retry is always safe; CANCELLED is included because a
// replica that shuts down resets the streams it had accepted but not yet started
// (HTTP/2 RST_STREAM CANCEL, seen in the compose suite's replica stop). A call the client
// itself cancels is over and is never retried.
constexpr char kRoundRobinServiceConfig[] = R"json({
  "loadBalancingConfig": [{"round_robin": {}}],
  "methodConfig": [{
    "name": [{"service": "evasion.v1.EvasionService"}, {"service": "grpc.health.v1.Health"}],
    "retryPolicy": {
      "maxAttempts": 5,
      "initialBackoff": "0.1s",
      "maxBackoff": "1s",
      "backoffMultiplier": 2,
      "retryableStatusCodes": ["UNAVAILABLE", "CANCELLED"]
    }
  }]
})json";

std::shared_ptr<grpc::Channel> MakeChannel(const RemoteTarget& target) {
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(kMaxReceiveBytes);
  args.SetMaxSendMessageSize(-1);
  if (target.lb_policy == "round_robin") {
    args.SetServiceConfigJSON(kRoundRobinServiceConfig);
    args.SetInt(GRPC_ARG_ENABLE_RETRIES, 1);
    // Notice a replica that is back (or has a new address) within seconds, not minutes.
    args.SetInt(GRPC_ARG_DNS_MIN_TIME_BETWEEN_RESOLUTIONS_MS, 1000);
    args.SetInt(GRPC_ARG_MAX_RECONNECT_BACKOFF_MS, 2000);
  }
  std::shared_ptr<grpc::ChannelCredentials> credentials = grpc::InsecureChannelCredentials();
  if (target.tls) {
    grpc::SslCredentialsOptions ssl;
    ssl.pem_root_certs = target.ca_pem;
    ssl.pem_private_key = target.key_pem;
    ssl.pem_cert_chain = target.cert_pem;
    credentials = grpc::SslCredentials(ssl);
  }
  return grpc::CreateCustomChannel(target.server, credentials, args);
}

// The deadline and, when there is one, the bearer token.
void Prepare(grpc::ClientContext* context, const RemoteTarget& target, double timeout_seconds) {
  context->set_deadline(std::chrono::system_clock::now() +
                        std::chrono::duration_cast<std::chrono::system_clock::duration>(
                            std::chrono::duration<double>(timeout_seconds)));
  if (!target.token.empty()) context->AddMetadata("authorization", "Bearer " + target.token);
}

absl::StatusOr<std::string> ReadFlagFile(const char* flag, const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::InvalidArgumentError(absl::StrCat(flag, " ", path, " cannot be read"));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The first line of `text` that is neither blank nor a '#' comment, trimmed.
std::string FirstToken(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const std::size_t b = line.find_first_not_of(" \t\r");
    if (b == std::string::npos || line[b] == '#') continue;
    const std::size_t e = line.find_last_not_of(" \t\r");
    return line.substr(b, e - b + 1);
  }
  return "";
}

class RemoteBackend final : public Backend {
 public:
  RemoteBackend(const RemoteTarget& target, double timeout_seconds)
      : target_(target),
        stub_(v1::EvasionService::NewStub(MakeChannel(target))),
        timeout_seconds_(timeout_seconds) {}

  absl::StatusOr<v1::ComputeStrategyResponse> ComputeStrategy(
      const v1::ComputeStrategyRequest& request) override {
    return Call<v1::ComputeStrategyResponse>(&v1::EvasionService::Stub::ComputeStrategy, request);
  }
  absl::StatusOr<v1::InterceptTimeResponse> InterceptTime(
      const v1::InterceptTimeRequest& request) override {
    return Call<v1::InterceptTimeResponse>(&v1::EvasionService::Stub::InterceptTime, request);
  }
  absl::StatusOr<v1::UpperBoundResponse> UpperBound(const v1::UpperBoundRequest& request) override {
    return Call<v1::UpperBoundResponse>(&v1::EvasionService::Stub::UpperBound, request);
  }
  absl::StatusOr<v1::CaptureTourResponse> CaptureTour(
      const v1::CaptureTourRequest& request) override {
    return Call<v1::CaptureTourResponse>(&v1::EvasionService::Stub::CaptureTour, request);
  }
  absl::StatusOr<v1::PlanCaptureResponse> PlanCapture(
      const v1::PlanCaptureRequest& request) override {
    return Call<v1::PlanCaptureResponse>(&v1::EvasionService::Stub::PlanCapture, request);
  }
  absl::Status ComputeStrategyBatch(const std::vector<v1::ComputeStrategyRequest>& requests,
                                    const BatchItemFn& on_item) override {
    grpc::ClientContext context;
    Prepare(&context, target_, timeout_seconds_);
    std::unique_ptr<
        grpc::ClientReaderWriter<v1::ComputeStrategyRequest, v1::ComputeStrategyBatchItem>>
        stream = stub_->ComputeStrategyBatch(&context);
    // gRPC's flow control holds the writer back while the server reads ahead its bound; a
    // write fails once the call has ended (the server's limit, the deadline).
    std::thread writer([&stream, &requests] {
      for (const v1::ComputeStrategyRequest& r : requests) {
        if (!stream->Write(r)) return;
      }
      stream->WritesDone();
    });
    v1::ComputeStrategyBatchItem item;
    while (stream->Read(&item)) on_item(item);
    writer.join();
    return FromGrpc(stream->Finish(), timeout_seconds_);
  }

 private:
  template <typename Response, typename Method, typename Request>
  absl::StatusOr<Response> Call(Method method, const Request& request) {
    grpc::ClientContext context;
    Prepare(&context, target_, timeout_seconds_);
    Response response;
    const grpc::Status status = ((*stub_).*method)(&context, request, &response);
    if (!status.ok()) return FromGrpc(status, timeout_seconds_);
    return response;
  }

  RemoteTarget target_;
  std::unique_ptr<v1::EvasionService::Stub> stub_;
  double timeout_seconds_;
};

}  // namespace

absl::StatusOr<RemoteTarget> LoadRemoteTarget(const std::string& server, const std::string& tls_ca,
                                              const std::string& tls_cert,
                                              const std::string& tls_key,
                                              const std::string& token_file,
                                              const char* env_token) {
  RemoteTarget t;
  t.server = server;
  if (tls_cert.empty() != tls_key.empty()) {
    return absl::InvalidArgumentError(tls_cert.empty()
                                          ? "--tls-cert must be set when --tls-key is set"
                                          : "--tls-key must be set when --tls-cert is set");
  }
  t.tls = !tls_ca.empty() || !tls_cert.empty();
  if (!tls_ca.empty()) {
    absl::StatusOr<std::string> pem = ReadFlagFile("--tls-ca", tls_ca);
    if (!pem.ok()) return pem.status();
    t.ca_pem = *std::move(pem);
  }
  if (!tls_cert.empty()) {
    absl::StatusOr<std::string> cert = ReadFlagFile("--tls-cert", tls_cert);
    if (!cert.ok()) return cert.status();
    absl::StatusOr<std::string> key = ReadFlagFile("--tls-key", tls_key);
    if (!key.ok()) return key.status();
    t.cert_pem = *std::move(cert);
    t.key_pem = *std::move(key);
  }
  if (!token_file.empty()) {
    absl::StatusOr<std::string> text = ReadFlagFile("--token-file", token_file);
    if (!text.ok()) return text.status();
    t.token = FirstToken(*text);
    if (t.token.empty()) {
      return absl::InvalidArgumentError(
          absl::StrCat("--token-file ", token_file, " holds no token"));
    }
  } else if (env_token != nullptr) {
    t.token = FirstToken(env_token);
  }
  for (char c : t.token) {
    if (c <= ' ' || c > '~') {
      return absl::InvalidArgumentError(
          "the token (--token-file or EVASION_TOKEN) holds a space or a non-printable "
          "character");
    }
  }
  return t;
}

std::unique_ptr<Backend> MakeLocalBackend(const api::Limits& limits, double timeout_seconds) {
  return std::make_unique<LocalBackend>(limits, timeout_seconds);
}

std::unique_ptr<Backend> MakeRemoteBackend(const RemoteTarget& target, double timeout_seconds) {
  return std::make_unique<RemoteBackend>(target, timeout_seconds);
}

std::unique_ptr<Backend> MakeRemoteBackend(const std::string& target, double timeout_seconds) {
  RemoteTarget t;
  t.server = target;
  return MakeRemoteBackend(t, timeout_seconds);
}

absl::StatusOr<std::string> CheckHealth(const std::string& target, const std::string& service,
                                        double timeout_seconds) {
  RemoteTarget t;
  t.server = target;
  return CheckHealth(t, service, timeout_seconds);
}

absl::StatusOr<std::string> CheckHealth(const RemoteTarget& target, const std::string& service,
                                        double timeout_seconds) {
  auto stub = grpc::health::v1::Health::NewStub(MakeChannel(target));
  grpc::ClientContext context;
  Prepare(&context, target, timeout_seconds);
  grpc::health::v1::HealthCheckRequest request;
  request.set_service(service);
  grpc::health::v1::HealthCheckResponse response;
  const grpc::Status status = stub->Check(&context, request, &response);
  if (!status.ok()) return FromGrpc(status, timeout_seconds);
  return grpc::health::v1::HealthCheckResponse::ServingStatus_Name(response.status());
}

absl::Status ValidateTimeout(double timeout_seconds) {
  if (!std::isfinite(timeout_seconds) || !(timeout_seconds > 0.0) ||
      timeout_seconds > kMaxTimeoutSeconds) {
    return absl::InvalidArgumentError(absl::StrCat("--timeout must be in (0, ", kMaxTimeoutSeconds,
                                                   "] seconds (got ", timeout_seconds, ")"));
  }
  return absl::OkStatus();
}

absl::Status ValidateServer(const std::string& target) {
  const std::size_t colon = target.rfind(':');
  uint32_t port = 0;
  if (colon == std::string::npos || colon == 0 ||
      !absl::SimpleAtoi(target.substr(colon + 1), &port) || port < 1 || port > 65535) {
    return absl::InvalidArgumentError(
        absl::StrCat("--server must be HOST:PORT with a port in 1..65535 (got '", target, "')"));
  }
  return absl::OkStatus();
}

}  // namespace evasion::cli
