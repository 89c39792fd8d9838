// SPDX-License-Identifier: Apache-2.0
// In-process HTTP/JSON tests against a real EvasionServer on free loopback ports: each
// endpoint answers like its api handler, every error status with a JSON body, deadlines,
// a client that hangs up, health endpoints and the drain-deadline path.
#include <future>

#include "api/json.h"
#include "gmock/gmock.h"
#include "google/protobuf/util/message_differencer.h"
#include "gtest/gtest.h"
#include "server/http_test_client.h"
#include "server/server_test_util.h"

namespace evasion::server {
namespace {

using ::testing::HasSubstr;
using namespace evasion::server::testing;  // NOLINT

class HttpServerTest : public ::testing::Test {
 protected:
  void StartWith(const ServerOptions& o) {
    options_ = o;
    server_ = StartServer(o);
    client_ = std::make_unique<HttpClient>("127.0.0.1", server_->http_port());
    client_->set_read_timeout(60, 0);
  }
  void SetUp() override { StartWith(TestOptions()); }

  HttpResult Post(const std::string& path, const std::string& body,
                  const HttpHeaders& headers = {}) {
    return client_->Post(path.c_str(), headers, body, "application/json");
  }

  double InFlight() const {
    return MetricValue(server_->metrics(), "evasion_requests_in_flight", {{"transport", "http"}});
  }

  ServerOptions options_;
  std::unique_ptr<EvasionServer> server_;
  std::unique_ptr<HttpClient> client_;
};

TEST_F(HttpServerTest, StrategyAnswersLikeTheHandler) {
  const v1::ComputeStrategyRequest request = StrategyRequest(6, v1::ALGORITHM_EXACT);
  auto res = Post("/v1/strategy", api::ToJson(request));
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200) << res->body;
  EXPECT_EQ(res->get_header_value("Content-Type"), "application/json");
  v1::ComputeStrategyResponse got;
  ASSERT_TRUE(api::ParseJson(res->body, &got).ok()) << res->body;
  ExpectSameIgnoringTime(got, *api::ComputeStrategy(request, options_.limits));
  EXPECT_THAT(res->body, HasSubstr("\"compute_seconds\""));
  EXPECT_THAT(res->body, HasSubstr("\"algorithm_used\""));
}

TEST_F(HttpServerTest, LargeBodyIsAcceptedWhateverItsContentType) {
  // curl -d sends application/x-www-form-urlencoded; such bodies must not hit httplib's
  // 8 KiB form limit.
  const v1::ComputeStrategyRequest request = StrategyRequest(400, v1::ALGORITHM_GREEDY);
  const std::string body = api::ToJson(request);
  ASSERT_GT(body.size(), 8192u);
  auto res = client_->Post("/v1/strategy", body, "application/x-www-form-urlencoded");
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200) << res->body;
  v1::ComputeStrategyResponse got;
  ASSERT_TRUE(api::ParseJson(res->body, &got).ok());
  EXPECT_EQ(got.speeds_size(), 400);
}

TEST_F(HttpServerTest, InterceptTimeOfOneEvaderIsTheClosedForm) {
  auto res = Post("/v1/intercept-time", api::ToJson(SingleEvaderIntercept()));
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200) << res->body;
  v1::InterceptTimeResponse got;
  ASSERT_TRUE(api::ParseJson(res->body, &got).ok()) << res->body;
  EXPECT_NEAR(got.total_time(), kSingleEvaderTime, 1e-12);
}

TEST_F(HttpServerTest, UpperBoundAndCaptureTourAnswerLikeTheHandlers) {
  auto bound = Post("/v1/upper-bound", api::ToJson(BoundRequest()));
  ASSERT_TRUE(bound);
  ASSERT_EQ(bound->status, 200) << bound->body;
  v1::UpperBoundResponse b;
  ASSERT_TRUE(api::ParseJson(bound->body, &b).ok());
  ExpectSameIgnoringTime(b, *api::UpperBound(BoundRequest(), options_.limits));

  auto tour = Post("/v1/capture-tour", api::ToJson(TourRequest(7)));
  ASSERT_TRUE(tour);
  ASSERT_EQ(tour->status, 200) << tour->body;
  v1::CaptureTourResponse t;
  ASSERT_TRUE(api::ParseJson(tour->body, &t).ok());
  ExpectSameIgnoringTime(t, *api::CaptureTour(TourRequest(7), options_.limits));
}

TEST_F(HttpServerTest, MalformedBodyIs400InvalidArgument) {
  auto res = Post("/v1/strategy", "{\"pursuer\": {\"x\": 1,");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 400);
  EXPECT_THAT(res->body, HasSubstr("\"code\": \"INVALID_ARGUMENT\""));
  EXPECT_THAT(res->body, HasSubstr("ComputeStrategyRequest"));
  EXPECT_EQ(Requests(server_->metrics(), "ComputeStrategy", "INVALID_ARGUMENT", "http"), 1.0);
}

TEST_F(HttpServerTest, UnknownFieldIs400NamingTheField) {
  auto res = Post("/v1/intercept-time", R"({"pursuer": {"x": 0, "y": 0}, "bogus_field": 1})");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 400);
  EXPECT_THAT(res->body, HasSubstr("bogus_field"));
}

TEST_F(HttpServerTest, BadValueIs400NamingTheField) {
  v1::ComputeStrategyRequest request = StrategyRequest(3, v1::ALGORITHM_EXACT);
  request.set_u_max(1.2);
  auto res = Post("/v1/strategy", api::ToJson(request));
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 400);
  EXPECT_THAT(res->body, HasSubstr("u_max"));
  // CaptureTour's budget, by its JSON name.
  v1::CaptureTourRequest tour = TourRequest(7);
  tour.set_time_limit_seconds(-2.0);
  const std::string json = api::ToJson(tour);
  ASSERT_THAT(json, HasSubstr("\"time_limit_seconds\""));
  res = Post("/v1/capture-tour", json);
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 400);
  EXPECT_THAT(res->body, HasSubstr("time_limit_seconds must be in [0, 86400] (got -2)"));
  EXPECT_THAT(res->body, HasSubstr("\"field\": \"time_limit_seconds\""));
}

TEST_F(HttpServerTest, BodyOverMaxMessageBytesIs413) {
  ServerOptions o = TestOptions();
  o.max_message_bytes = 2048;
  server_.reset();
  StartWith(o);
  const std::string body = api::ToJson(StrategyRequest(200, v1::ALGORITHM_GREEDY));
  ASSERT_GT(body.size(), 2048u);
  auto res = Post("/v1/strategy", body);
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 413);
  EXPECT_THAT(res->body, HasSubstr("RESOURCE_EXHAUSTED"));
  EXPECT_THAT(res->body, HasSubstr("2048"));
  EXPECT_THAT(res->body, HasSubstr("(got " + std::to_string(body.size()) + ")"));
  EXPECT_EQ(Requests(server_->metrics(), "ComputeStrategy", "RESOURCE_EXHAUSTED", "http"), 1.0);
}

TEST_F(HttpServerTest, LimitOverrunIs413NamingTheLimit) {
  auto res = Post("/v1/strategy", api::ToJson(StrategyRequest(25, v1::ALGORITHM_EXHAUSTIVE)));
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 413);
  EXPECT_THAT(res->body, HasSubstr("\"code\": \"RESOURCE_EXHAUSTED\""));
  EXPECT_THAT(res->body, HasSubstr("24"));
}

TEST_F(HttpServerTest, DeadlineHeaderGives504) {
  auto res = Post("/v1/strategy", api::ToJson(StrategyRequest(24, v1::ALGORITHM_EXHAUSTIVE)),
                  {{"X-Request-Timeout-Ms", "50"}});
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 504);
  EXPECT_THAT(res->body, HasSubstr("\"code\": \"DEADLINE_EXCEEDED\""));
  EXPECT_THAT(res->body, HasSubstr("50 ms"));
}

TEST_F(HttpServerTest, DefaultHttpDeadlineApplies) {
  ServerOptions o = TestOptions();
  o.http_deadline_ms = 60;
  server_.reset();
  StartWith(o);
  auto res = Post("/v1/strategy", api::ToJson(StrategyRequest(24, v1::ALGORITHM_EXHAUSTIVE)));
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 504);
  EXPECT_THAT(res->body, HasSubstr("60 ms"));
}

TEST_F(HttpServerTest, BadTimeoutHeaderIs400NamingTheHeader) {
  for (const char* bad : {"abc", "-5", "0", "12x"}) {
    auto res = Post("/v1/intercept-time", api::ToJson(SingleEvaderIntercept()),
                    {{"X-Request-Timeout-Ms", bad}});
    ASSERT_TRUE(res);
    EXPECT_EQ(res->status, 400) << bad;
    EXPECT_THAT(res->body, HasSubstr("X-Request-Timeout-Ms")) << bad;
  }
}

TEST_F(HttpServerTest, UnknownPathIs404WithJsonBody) {
  auto res = Post("/v1/nope", "{}");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 404);
  EXPECT_THAT(res->body, HasSubstr("\"code\": \"NOT_FOUND\""));
  auto get = client_->Get("/nothing/here");
  ASSERT_TRUE(get);
  EXPECT_EQ(get->status, 404);
}

TEST_F(HttpServerTest, WrongMethodIs405WithAllow) {
  auto get = client_->Get("/v1/strategy");
  ASSERT_TRUE(get);
  EXPECT_EQ(get->status, 405);
  EXPECT_EQ(get->get_header_value("Allow"), "POST");
  EXPECT_THAT(get->body, HasSubstr(R"("code": "UNIMPLEMENTED")"));
  auto post = Post("/healthz", "{}");
  ASSERT_TRUE(post);
  EXPECT_EQ(post->status, 405);
  EXPECT_EQ(post->get_header_value("Allow"), "GET");
}

TEST_F(HttpServerTest, HealthAndReadinessAreServing) {
  auto live = client_->Get("/healthz");
  ASSERT_TRUE(live);
  EXPECT_EQ(live->status, 200);
  EXPECT_THAT(live->body, HasSubstr("SERVING"));
  auto ready = client_->Get("/readyz");
  ASSERT_TRUE(ready);
  EXPECT_EQ(ready->status, 200);
}

TEST_F(HttpServerTest, ClientThatHangsUpStopsTheComputation) {
  ServerOptions o = TestOptions();
  o.limits.max_exhaustive_n = 32;
  server_.reset();
  StartWith(o);
  client_->set_read_timeout(0, 300'000);  // gives up after 0.3 s and closes the socket
  auto res = Post("/v1/strategy", api::ToJson(StrategyRequest(32, v1::ALGORITHM_EXHAUSTIVE)),
                  {{"X-Request-Timeout-Ms", "3600000"}});
  EXPECT_FALSE(res);
  client_->stop();
  EXPECT_TRUE(WaitFor(
      [&] { return Requests(server_->metrics(), "ComputeStrategy", "CANCELLED", "http") == 1.0; }));
  EXPECT_TRUE(WaitFor([&] { return InFlight() == 0.0; }));
}

TEST_F(HttpServerTest, CallStillRunningAfterTheDrainGets503) {
  ServerOptions o = TestOptions();
  o.drain_seconds = 0.2;
  o.limits.max_exhaustive_n = 32;
  server_.reset();
  StartWith(o);
  std::future<HttpResult> call = std::async(std::launch::async, [&] {
    return Post("/v1/strategy", api::ToJson(StrategyRequest(32, v1::ALGORITHM_EXHAUSTIVE)));
  });
  ASSERT_TRUE(WaitFor([&] { return InFlight() == 1.0; }));
  server_->Shutdown();
  HttpResult res = call.get();
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 503);
  EXPECT_THAT(res->body, HasSubstr("UNAVAILABLE"));
}

// Regression: Shutdown once hung for ever (CI, under load). StopAccepting held the live
// connections while the acceptor closed; when a connection's last read ended in between,
// the io_context ran out of work, its threads returned, and the CloseIfReading handler
// posted next kept that connection alive, so Join waited for it without end. Each round
// answers one call from a compute worker (Connection: close) and then closes the client's
// socket at a varying moment around the start of Shutdown, which must return in time.
// The window is microseconds wide, so this guards rather than proves: the old code hung
// about once in 1000 rounds with the CPUs busy (scripts/hunt_hang.sh is that loop).
TEST_F(HttpServerTest, ShutdownWhileTheLastClientClosesAlwaysReturns) {
  constexpr int kRounds = 200;
  const std::string body = api::ToJson(StrategyRequest(25, v1::ALGORITHM_EXHAUSTIVE));
  const std::string request =
      "POST /v1/strategy HTTP/1.1\r\nHost: 127.0.0.1\r\n"
      "Connection: close\r\nContent-Type: application/json\r\n"
      "Content-Length: " +
      std::to_string(body.size()) + "\r\n\r\n" + body;
  for (int round = 0; round < kRounds; ++round) {
    server_.reset();
    StartWith(TestOptions());
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    ASSERT_GE(fd, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<uint16_t>(server_->http_port()));
    inet_pton(AF_INET, "127.0.0.1", &addr.sin_addr);
    ASSERT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)), 0);
    ASSERT_EQ(::send(fd, request.data(), request.size(), MSG_NOSIGNAL),
              static_cast<ssize_t>(request.size()));
    std::string reply;
    char buf[4096];
    for (ssize_t n; (n = ::recv(fd, buf, sizeof(buf), 0)) > 0;) reply.append(buf, n);
    ASSERT_EQ(reply.rfind("HTTP/1.1 413", 0), 0u) << "round " << round << ": " << reply;
    // The server has half-closed and is discarding input until the client closes.
    const auto jitter = std::chrono::microseconds(25 * (round % 20));
    std::thread closer([fd, jitter] {
      std::this_thread::sleep_for(jitter);
      ::close(fd);
    });
    std::future<void> stopped = std::async(std::launch::async, [&] { server_->Shutdown(); });
    const bool returned = stopped.wait_for(std::chrono::seconds(30)) == std::future_status::ready;
    closer.join();
    if (!returned) {
      // The server cannot be destroyed while Shutdown is stuck: report and stop here.
      ADD_FAILURE() << "Shutdown did not return within 30 s in round " << round;
      std::fflush(nullptr);
      std::_Exit(1);
    }
  }
}

TEST_F(HttpServerTest, MetricsEndpointServesTheCounters) {
  ServerOptions o = TestOptions();
  o.metrics_port = 0;
  server_.reset();
  StartWith(o);
  constexpr int kCalls = 3;
  for (int i = 0; i < kCalls; ++i) {
    auto res = Post("/v1/upper-bound", api::ToJson(BoundRequest()));
    ASSERT_TRUE(res);
    ASSERT_EQ(res->status, 200);
  }
  HttpClient metrics("127.0.0.1", server_->metrics_port());
  auto scrape = metrics.Get("/metrics");
  ASSERT_TRUE(scrape);
  ASSERT_EQ(scrape->status, 200);
  EXPECT_THAT(scrape->body, HasSubstr("evasion_requests_total{code=\"OK\",method=\"UpperBound\","
                                      "transport=\"http\"} 3"));
  EXPECT_THAT(scrape->body, HasSubstr("evasion_build_info{"));
  EXPECT_THAT(scrape->body, HasSubstr("evasion_requests_in_flight{transport=\"http\"} 0"));
}

}  // namespace
}  // namespace evasion::server
