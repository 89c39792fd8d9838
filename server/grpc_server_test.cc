// SPDX-License-Identifier: Apache-2.0
// In-process gRPC tests against a real EvasionServer on free loopback ports: every RPC
// matches the api handler it wraps, every error code reaches the client, deadlines and
// cancellation stop the server's work, health, metrics and the graceful shutdown.
#include <future>
#include <random>
#include <thread>

#include "api/handlers.h"
#include "evasion/v1/evasion.grpc.pb.h"
#include "gmock/gmock.h"
#include "google/protobuf/util/message_differencer.h"
#include "google/rpc/error_details.pb.h"
#include "google/rpc/status.pb.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "grpcpp/generic/generic_stub.h"
#include "grpcpp/grpcpp.h"
#include "grpcpp/support/error_details.h"
#include "gtest/gtest.h"
#include "server/server_test_util.h"

namespace evasion::server {
namespace {

using ::testing::AnyOf;
using ::testing::HasSubstr;
using namespace evasion::server::testing;  // NOLINT

class GrpcServerTest : public ::testing::Test {
 protected:
  void StartWith(const ServerOptions& o) {
    options_ = o;
    server_ = StartServer(o);
    channel_ = grpc::CreateChannel("127.0.0.1:" + std::to_string(server_->grpc_port()),
                                   grpc::InsecureChannelCredentials());
    stub_ = v1::EvasionService::NewStub(channel_);
  }
  void SetUp() override { StartWith(TestOptions()); }

  static void SetDeadline(grpc::ClientContext* ctx, int ms = 20'000) {
    ctx->set_deadline(std::chrono::system_clock::now() + std::chrono::milliseconds(ms));
  }

  // One unary call on a fresh context with a deadline of `ms` milliseconds.
  template <class Request, class Response>
  grpc::Status Call(grpc::Status (v1::EvasionService::Stub::*method)(grpc::ClientContext*,
                                                                     const Request&, Response*),
                    const Request& request, Response* response, int ms = 20'000) {
    grpc::ClientContext ctx;
    SetDeadline(&ctx, ms);
    return (stub_.get()->*method)(&ctx, request, response);
  }

  // Restarts the server with `o` and starts, on another thread, an EXHAUSTIVE call of n
  // evaders with a 2 min deadline.
  std::future<grpc::Status> RestartAndCallExhaustive(const ServerOptions& o, int n,
                                                     grpc::ClientContext* ctx,
                                                     v1::ComputeStrategyResponse* response) {
    server_.reset();
    StartWith(o);
    SetDeadline(ctx, 120'000);
    return std::async(std::launch::async, [this, n, ctx, response] {
      return stub_->ComputeStrategy(ctx, StrategyRequest(n, v1::ALGORITHM_EXHAUSTIVE), response);
    });
  }

  double InFlight() const {
    return MetricValue(server_->metrics(), "evasion_requests_in_flight", {{"transport", "grpc"}});
  }

  ServerOptions options_;
  std::unique_ptr<EvasionServer> server_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::EvasionService::Stub> stub_;
};

TEST_F(GrpcServerTest, ComputeStrategyMatchesTheHandlerForEveryAlgorithm) {
  for (v1::Algorithm a :
       {v1::ALGORITHM_UNSPECIFIED, v1::ALGORITHM_EXACT, v1::ALGORITHM_SEQ_GREC,
        v1::ALGORITHM_GREEDY, v1::ALGORITHM_RANDOM_SAMPLING, v1::ALGORITHM_EXHAUSTIVE}) {
    SCOPED_TRACE(v1::Algorithm_Name(a));
    const v1::ComputeStrategyRequest request = StrategyRequest(8, a);
    v1::ComputeStrategyResponse response;
    const grpc::Status s = Call(&v1::EvasionService::Stub::ComputeStrategy, request, &response);
    ASSERT_TRUE(s.ok()) << s.error_message();
    const auto want = api::ComputeStrategy(request, options_.limits);
    ASSERT_TRUE(want.ok()) << want.status();
    ExpectSameIgnoringTime(response, *want);
    EXPECT_NE(response.algorithm_used(), v1::ALGORITHM_UNSPECIFIED);
    EXPECT_GE(response.compute_seconds(), 0.0);
    EXPECT_EQ(response.speeds_size(), 8);
    EXPECT_GT(response.total_time(), 0.0);
  }
}

TEST_F(GrpcServerTest, InterceptTimeOfOneEvaderIsTheClosedForm) {
  v1::InterceptTimeResponse response;
  const grpc::Status s =
      Call(&v1::EvasionService::Stub::InterceptTime, SingleEvaderIntercept(), &response);
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_NEAR(response.total_time(), kSingleEvaderTime, 1e-12);
  ASSERT_EQ(response.intercepts_size(), 1);
  EXPECT_NEAR(response.intercepts(0).point().y(), 4 + 0.5 * 14, 1e-12);
  EXPECT_GE(response.compute_seconds(), 0.0);
}

// InterceptTime is served raw (its bytes encoded by api/wire.h): over seeded requests on
// both sides of the inline limit and of the request Arena's first block, with and without
// intercepts, every pursuit, the answer equals the handler's (its compute time aside).
TEST_F(GrpcServerTest, InterceptTimeMatchesTheHandlerOverSeededRequests) {
  std::mt19937_64 rng(41);
  google::protobuf::util::MessageDifferencer differ;
  differ.IgnoreField(v1::InterceptTimeResponse::descriptor()->FindFieldByName("compute_seconds"));
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 1 + static_cast<int>(rng() % 400);
    std::uniform_real_distribution<double> pos(-30, 30), speed(0.05, 0.9);
    v1::InterceptTimeRequest request;
    *request.mutable_pursuer() = P(pos(rng), pos(rng));
    for (int k = 0; k < n; ++k) {
      *request.add_evaders() = P(pos(rng), pos(rng));
      request.add_speeds(speed(rng));
    }
    request.set_pursuit(static_cast<v1::Pursuit>(rng() % 3));
    if (rng() % 3 == 0) request.set_include_intercepts(false);
    v1::InterceptTimeResponse served;
    const grpc::Status s = Call(&v1::EvasionService::Stub::InterceptTime, request, &served);
    ASSERT_TRUE(s.ok()) << s.error_message();
    auto direct = api::InterceptTime(request, api::Limits{});
    ASSERT_TRUE(direct.ok()) << direct.status();
    std::string diff;
    differ.ReportDifferencesToString(&diff);
    EXPECT_TRUE(differ.Compare(*direct, served)) << "trial " << trial << " n " << n << ": " << diff;
    EXPECT_GE(served.compute_seconds(), 0.0);
  }
}

// Bytes that are no InterceptTimeRequest: INVALID_ARGUMENT naming the message, counted and
// logged like every refusal (every method parses its own bytes: server/grpc_service.h).
TEST_F(GrpcServerTest, UnparsableInterceptTimeBytesAreInvalidArgumentAndCounted) {
  grpc::GenericStub generic(channel_);
  const char garbage[] = {'\x12', '\x7f', '\x01'};  // field 2, length 127, one byte left
  grpc::Slice slice(garbage, sizeof(garbage));
  const grpc::ByteBuffer request(&slice, 1);
  grpc::ByteBuffer reply;
  grpc::ClientContext ctx;
  SetDeadline(&ctx);
  std::promise<grpc::Status> done;
  generic.UnaryCall(&ctx, "/evasion.v1.EvasionService/InterceptTime", grpc::StubOptions(), &request,
                    &reply, [&done](grpc::Status s) { done.set_value(s); });
  const grpc::Status s = done.get_future().get();
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << s.error_message();
  EXPECT_THAT(s.error_message(), HasSubstr("evasion.v1.InterceptTimeRequest"));
  EXPECT_EQ(Requests(server_->metrics(), "InterceptTime", "INVALID_ARGUMENT", "grpc"), 1);
  // An empty message is a valid request (every field at its default): the core refuses it
  // for what it lacks, not as unparsable.
  v1::InterceptTimeResponse answer;
  const grpc::Status s2 =
      Call(&v1::EvasionService::Stub::InterceptTime, v1::InterceptTimeRequest(), &answer);
  EXPECT_THAT(s2.error_message(), ::testing::Not(HasSubstr("not a valid"))) << s2.error_code();
}

TEST_F(GrpcServerTest, UpperBoundMatchesTheHandler) {
  v1::UpperBoundResponse response;
  const grpc::Status s = Call(&v1::EvasionService::Stub::UpperBound, BoundRequest(), &response);
  ASSERT_TRUE(s.ok()) << s.error_message();
  const auto want = api::UpperBound(BoundRequest(), options_.limits);
  ASSERT_TRUE(want.ok()) << want.status();
  ExpectSameIgnoringTime(response, *want);
  EXPECT_GT(response.bound(), 0.0);
}

TEST_F(GrpcServerTest, CaptureTourMatchesTheHandler) {
  v1::CaptureTourResponse response;
  const grpc::Status s = Call(&v1::EvasionService::Stub::CaptureTour, TourRequest(9), &response);
  ASSERT_TRUE(s.ok()) << s.error_message();
  const auto want = api::CaptureTour(TourRequest(9), options_.limits);
  ASSERT_TRUE(want.ok()) << want.status();
  ExpectSameIgnoringTime(response, *want);
  EXPECT_EQ(response.order_size(), 9);
}

TEST_F(GrpcServerTest, CaptureTourTimeLimitReachesTheHandler) {
  v1::CaptureTourRequest request = TourRequest(9);
  request.set_time_limit_seconds(86401.0);
  v1::CaptureTourResponse response;
  grpc::Status s = Call(&v1::EvasionService::Stub::CaptureTour, request, &response);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(s.error_message(), HasSubstr("time_limit_seconds must be in [0, 86400] (got 86401)"));
  request.set_time_limit_seconds(0.5);  // 9 evaders: both groups exact, the budget unused
  s = Call(&v1::EvasionService::Stub::CaptureTour, request, &response);
  ASSERT_TRUE(s.ok()) << s.error_message();
  const auto want = api::CaptureTour(request, options_.limits);
  ASSERT_TRUE(want.ok()) << want.status();
  ExpectSameIgnoringTime(response, *want);
}

TEST_F(GrpcServerTest, BadFieldIsInvalidArgumentNamingTheField) {
  v1::ComputeStrategyRequest request = StrategyRequest(3, v1::ALGORITHM_EXACT);
  request.set_u_max(1.2);
  v1::ComputeStrategyResponse response;
  const grpc::Status s = Call(&v1::EvasionService::Stub::ComputeStrategy, request, &response);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(s.error_message(), HasSubstr("u_max"));
  EXPECT_EQ(Requests(server_->metrics(), "ComputeStrategy", "INVALID_ARGUMENT", "grpc"), 1.0);
  google::rpc::Status details;
  ASSERT_TRUE(grpc::ExtractErrorDetails(s, &details).ok());
  google::rpc::BadRequest bad;
  ASSERT_EQ(details.details_size(), 1);
  ASSERT_TRUE(details.details(0).UnpackTo(&bad));
  ASSERT_EQ(bad.field_violations_size(), 1);
  EXPECT_EQ(bad.field_violations(0).field(), "u_max");
}

TEST_F(GrpcServerTest, ExhaustiveOverItsLimitIsResourceExhaustedNamingTheLimit) {
  v1::ComputeStrategyResponse response;
  const grpc::Status s = Call(&v1::EvasionService::Stub::ComputeStrategy,
                              StrategyRequest(25, v1::ALGORITHM_EXHAUSTIVE), &response);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(s.error_message(), HasSubstr("24"));
  EXPECT_THAT(s.error_message(), HasSubstr("evaders"));
}

TEST_F(GrpcServerTest, MaxEvadersFlagIsEnforced) {
  ServerOptions o = TestOptions();
  o.limits.max_evaders = 5;
  server_.reset();
  StartWith(o);
  v1::ComputeStrategyResponse response;
  const grpc::Status s = Call(&v1::EvasionService::Stub::ComputeStrategy,
                              StrategyRequest(6, v1::ALGORITHM_GREEDY), &response);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(s.error_message(), HasSubstr("5"));
}

TEST_F(GrpcServerTest, MessageOverMaxBytesIsResourceExhausted) {
  ServerOptions o = TestOptions();
  o.max_message_bytes = 2048;
  server_.reset();
  StartWith(o);
  const v1::ComputeStrategyRequest request = StrategyRequest(400, v1::ALGORITHM_GREEDY);
  ASSERT_GT(request.ByteSizeLong(), 2048u);
  v1::ComputeStrategyResponse response;
  const grpc::Status s = Call(&v1::EvasionService::Stub::ComputeStrategy, request, &response);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(s.error_message(), HasSubstr("2048"));
}

TEST_F(GrpcServerTest, DeadlineStopsExhaustiveOnTheServer) {
  v1::ComputeStrategyResponse response;
  const grpc::Status s = Call(&v1::EvasionService::Stub::ComputeStrategy,
                              StrategyRequest(24, v1::ALGORITHM_EXHAUSTIVE), &response, 50);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
  // The server itself ends the call with DEADLINE_EXCEEDED (not OK after finishing).
  EXPECT_TRUE(WaitFor([&] {
    return Requests(server_->metrics(), "ComputeStrategy", "DEADLINE_EXCEEDED", "grpc") == 1.0;
  }));
  EXPECT_TRUE(WaitFor([&] { return InFlight() == 0.0; }));
  EXPECT_EQ(Requests(server_->metrics(), "ComputeStrategy", "OK", "grpc"), 0.0);
}

TEST_F(GrpcServerTest, RandomSamplingStopsAtTheDeadline) {
  ServerOptions o = TestOptions();
  o.limits.max_sampling_work = 50'000'000'000ULL;
  server_.reset();
  StartWith(o);
  v1::ComputeStrategyRequest request = StrategyRequest(2000, v1::ALGORITHM_RANDOM_SAMPLING);
  request.set_delta(1e-9);  // ~ 10 n ln(2e9) = 4.3e5 samples of 2000 evaders: minutes
  v1::ComputeStrategyResponse response;
  const grpc::Status s = Call(&v1::EvasionService::Stub::ComputeStrategy, request, &response, 100);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
  EXPECT_TRUE(WaitFor([&] {
    return Requests(server_->metrics(), "ComputeStrategy", "DEADLINE_EXCEEDED", "grpc") == 1.0;
  }));
}

TEST_F(GrpcServerTest, ClientCancellationStopsServerWork) {
  ServerOptions o = TestOptions();
  o.limits.max_exhaustive_n = 32;  // 2^32 assignments: hours unless the call is stopped
  server_.reset();
  StartWith(o);
  grpc::ClientContext ctx;  // no deadline: only the cancellation can stop it
  v1::ComputeStrategyResponse response;
  std::future<grpc::Status> call = std::async(std::launch::async, [&] {
    return stub_->ComputeStrategy(&ctx, StrategyRequest(32, v1::ALGORITHM_EXHAUSTIVE), &response);
  });
  ASSERT_TRUE(WaitFor([&] { return InFlight() == 1.0; }));
  ctx.TryCancel();
  EXPECT_EQ(call.get().error_code(), grpc::StatusCode::CANCELLED);
  EXPECT_TRUE(WaitFor(
      [&] { return Requests(server_->metrics(), "ComputeStrategy", "CANCELLED", "grpc") == 1.0; }));
  EXPECT_TRUE(WaitFor([&] { return InFlight() == 0.0; }));
}

TEST_F(GrpcServerTest, CallQueuedForAComputeSlotHonoursItsDeadline) {
  ServerOptions o = TestOptions();
  o.workers = 1;
  o.limits.max_exhaustive_n = 32;
  server_.reset();
  StartWith(o);
  grpc::ClientContext slow_ctx;
  v1::ComputeStrategyResponse slow_response;
  std::future<grpc::Status> slow = std::async(std::launch::async, [&] {
    return stub_->ComputeStrategy(&slow_ctx, StrategyRequest(32, v1::ALGORITHM_EXHAUSTIVE),
                                  &slow_response);
  });
  ASSERT_TRUE(WaitFor([&] { return InFlight() == 1.0; }));
  // The one slot is busy: a cheap call waits for it and gives up at its deadline.
  grpc::ClientContext ctx;
  SetDeadline(&ctx, 200);
  v1::InterceptTimeResponse response;
  EXPECT_EQ(stub_->InterceptTime(&ctx, SingleEvaderIntercept(), &response).error_code(),
            grpc::StatusCode::DEADLINE_EXCEEDED);
  EXPECT_TRUE(WaitFor([&] {
    return Requests(server_->metrics(), "InterceptTime", "DEADLINE_EXCEEDED", "grpc") == 1.0;
  }));
  slow_ctx.TryCancel();
  EXPECT_EQ(slow.get().error_code(), grpc::StatusCode::CANCELLED);
  // With the slot free again, the same call succeeds.
  grpc::ClientContext again;
  SetDeadline(&again);
  ASSERT_TRUE(WaitFor([&] { return InFlight() == 0.0; }));
  EXPECT_TRUE(stub_->InterceptTime(&again, SingleEvaderIntercept(), &response).ok());
}

// grpc.health.v1.Health/Check with the stub generated from grpc-proto's health.proto.
grpc::Status HealthCheck(grpc::Channel* channel, const std::string& service,
                         grpc::health::v1::HealthCheckResponse* response) {
  auto stub = grpc::health::v1::Health::NewStub(channel->shared_from_this());
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
  grpc::health::v1::HealthCheckRequest request;
  request.set_service(service);
  return stub->Check(&ctx, request, response);
}

TEST_F(GrpcServerTest, HealthReportsTheServiceAsServing) {
  grpc::health::v1::HealthCheckResponse response;
  const grpc::Status status = HealthCheck(channel_.get(), kServiceName, &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(response.status(), grpc::health::v1::HealthCheckResponse::SERVING);
  ASSERT_TRUE(HealthCheck(channel_.get(), "", &response).ok());
  EXPECT_EQ(response.status(), grpc::health::v1::HealthCheckResponse::SERVING);
  EXPECT_EQ(HealthCheck(channel_.get(), "no.such.Service", &response).error_code(),
            grpc::StatusCode::NOT_FOUND);
}

TEST_F(GrpcServerTest, MetricsCountEveryCallOnce) {
  constexpr int kCalls = 7;
  for (int i = 0; i < kCalls; ++i) {
    grpc::ClientContext ctx;
    SetDeadline(&ctx);
    v1::InterceptTimeResponse response;
    ASSERT_TRUE(stub_->InterceptTime(&ctx, SingleEvaderIntercept(), &response).ok());
  }
  const Metrics& m = server_->metrics();
  EXPECT_EQ(Requests(m, "InterceptTime", "OK", "grpc"), kCalls);
  EXPECT_EQ(MetricValue(m, "evasion_request_duration_seconds", {{"method", "InterceptTime"}}),
            kCalls);
  EXPECT_EQ(MetricValue(m, "evasion_request_evaders", {{"method", "InterceptTime"}}), kCalls);
  EXPECT_EQ(MetricValue(m, "evasion_build_info", {}), 1.0);
  EXPECT_EQ(InFlight(), 0.0);
}

TEST_F(GrpcServerTest, LatencyIsLabelledWithTheAlgorithmUsed) {
  grpc::ClientContext ctx;
  SetDeadline(&ctx);
  v1::ComputeStrategyResponse response;
  ASSERT_TRUE(
      stub_->ComputeStrategy(&ctx, StrategyRequest(5, v1::ALGORITHM_SEQ_GREC), &response).ok());
  EXPECT_EQ(MetricValue(server_->metrics(), "evasion_request_duration_seconds",
                        {{"method", "ComputeStrategy"}, {"algorithm", "SEQ_GREC"}}),
            1.0);
}

TEST_F(GrpcServerTest, ShutdownLetsAnInFlightCallFinish) {
  const int n = CalibratedExhaustiveN(0.8);
  ServerOptions o = TestOptions();
  o.drain_seconds = 60;
  o.limits.max_exhaustive_n = 26;
  grpc::ClientContext ctx;
  v1::ComputeStrategyResponse response;
  std::future<grpc::Status> call = RestartAndCallExhaustive(o, n, &ctx, &response);
  ASSERT_TRUE(WaitFor([&] { return InFlight() == 1.0; }));
  server_->Shutdown();
  const grpc::Status s = call.get();
  EXPECT_TRUE(s.ok()) << "n=" << n << ": " << s.error_message();
  EXPECT_EQ(response.speeds_size(), n);
  // New calls are refused once the server has stopped.
  grpc::ClientContext late;
  SetDeadline(&late, 2000);
  v1::InterceptTimeResponse r2;
  EXPECT_FALSE(stub_->InterceptTime(&late, SingleEvaderIntercept(), &r2).ok());
}

TEST_F(GrpcServerTest, ShutdownCancelsCallsStillRunningAfterTheDrain) {
  ServerOptions o = TestOptions();
  o.drain_seconds = 0.2;
  o.limits.max_exhaustive_n = 32;
  grpc::ClientContext ctx;
  v1::ComputeStrategyResponse response;
  std::future<grpc::Status> call = RestartAndCallExhaustive(o, 32, &ctx, &response);
  ASSERT_TRUE(WaitFor([&] { return InFlight() == 1.0; }));
  server_->Shutdown();  // returns only once the computation has stopped
  EXPECT_THAT(call.get().error_code(),
              AnyOf(grpc::StatusCode::CANCELLED, grpc::StatusCode::UNAVAILABLE));
  EXPECT_EQ(InFlight(), 0.0);
}

}  // namespace
}  // namespace evasion::server
