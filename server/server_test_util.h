// SPDX-License-Identifier: Apache-2.0
// Helpers for the in-process server tests: start an EvasionServer on free loopback ports,
// read its Prometheus metrics, build requests, wait (bounded) for a condition.
// Not thread-safe beyond what the server itself guarantees.
#ifndef EVASION_TESTS_SERVER_SERVER_TEST_UTIL_H_
#define EVASION_TESTS_SERVER_SERVER_TEST_UTIL_H_

#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <thread>

#include "api/handlers.h"
#include "evasion/v1/evasion.pb.h"
#include "google/protobuf/util/message_differencer.h"
#include "gtest/gtest.h"
#include "prometheus/metric_family.h"
#include "server/metrics.h"
#include "server/options.h"
#include "server/request_log.h"
#include "server/server.h"

namespace evasion::server::testing {

// Options with every port free (0), loopback only, quiet logs. The metrics listener is
// off (tests read the registry directly; civetweb takes ~1 s to stop); tests of the
// /metrics endpoint turn it on.
inline ServerOptions TestOptions() {
  ServerOptions o;
  o.bind_address = "127.0.0.1";
  o.grpc_port = 0;
  o.http_port = 0;
  o.metrics_port = -1;
  o.workers = 2;
  o.log_level = "error";
  return o;
}

inline std::unique_ptr<EvasionServer> StartServer(const ServerOptions& o) {
  EXPECT_TRUE(ConfigureLogging("text", o.log_level).ok());
  auto server = std::make_unique<EvasionServer>(o);
  const absl::Status s = server->Start();
  EXPECT_TRUE(s.ok()) << s;
  return server;
}

// Value of the counter/gauge sample (or a histogram's sample count) in family `name`
// whose labels include all of `labels`; 0 when there is no such series yet.
inline double MetricValue(const Metrics& metrics, const std::string& name,
                          const std::map<std::string, std::string>& labels) {
  double total = 0.0;
  for (const prometheus::MetricFamily& f : metrics.registry()->Collect()) {
    if (f.name != name) continue;
    for (const prometheus::ClientMetric& m : f.metric) {
      bool match = true;
      for (const auto& [k, v] : labels) {
        bool found = false;
        for (const auto& l : m.label) found |= (l.name == k && l.value == v);
        match &= found;
      }
      if (!match) continue;
      switch (f.type) {
        case prometheus::MetricType::Counter:
          total += m.counter.value;
          break;
        case prometheus::MetricType::Gauge:
          total += m.gauge.value;
          break;
        case prometheus::MetricType::Histogram:
          total += static_cast<double>(m.histogram.sample_count);
          break;
        default:
          break;
      }
    }
  }
  return total;
}

inline double Requests(const Metrics& m, const std::string& method, const std::string& code,
                       const std::string& transport) {
  return MetricValue(m, "evasion_requests_total",
                     {{"method", method}, {"code", code}, {"transport", transport}});
}

// Polls `done` every 5 ms for at most `limit`; true once it holds.
inline bool WaitFor(const std::function<bool()>& done,
                    std::chrono::milliseconds limit = std::chrono::seconds(20)) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return done();
}

inline v1::Point P(double x, double y) {
  v1::Point p;
  p.set_x(x);
  p.set_y(y);
  return p;
}

// n evaders on a fixed pseudo-random layout (seeded, reproducible).
inline v1::ComputeStrategyRequest StrategyRequest(int n, v1::Algorithm algorithm) {
  v1::ComputeStrategyRequest r;
  *r.mutable_pursuer() = P(0, 0);
  uint64_t state = 12345;
  auto next = [&state]() {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) / static_cast<double>(1ULL << 53);
  };
  for (int i = 0; i < n; ++i) *r.add_evaders() = P(20 * next() - 10, 20 * next() - 10);
  r.set_u_min(0.2);
  r.set_u_max(0.6);
  r.set_algorithm(algorithm);
  return r;
}

// One evader at (3, 4) with speed 0.5 under Manhattan pursuit from the origin: the X leg
// takes 3, the evader is then at 5.5 above the pursuer, closed at 1 - 0.5: 3 + 11 = 14.
inline v1::InterceptTimeRequest SingleEvaderIntercept() {
  v1::InterceptTimeRequest r;
  *r.mutable_pursuer() = P(0, 0);
  *r.add_evaders() = P(3, 4);
  r.add_speeds(0.5);
  r.set_pursuit(v1::PURSUIT_MANHATTAN);
  return r;
}
inline constexpr double kSingleEvaderTime = 14.0;

inline v1::UpperBoundRequest BoundRequest() {
  v1::UpperBoundRequest r;
  r.set_n(50);
  r.set_u_min(0.2);
  r.set_u_max(0.6);
  r.set_area(100.0);
  r.set_delta_x(1.0);
  r.set_delta_y(1.0);
  return r;
}

inline v1::CaptureTourRequest TourRequest(int n) {
  v1::CaptureTourRequest r;
  const v1::ComputeStrategyRequest s = StrategyRequest(n, v1::ALGORITHM_EXACT);
  *r.mutable_pursuer() = s.pursuer();
  *r.mutable_evaders() = s.evaders();
  r.set_u_min(0.2);
  r.set_u_max(0.6);
  for (int i = 0; i < n; ++i) r.add_fast(i % 2 == 0);
  return r;
}

// An EXHAUSTIVE size whose in-process run takes about `seconds` on this machine
// (measured at n = 14, then doubling per evader), in [14, 26].
inline int CalibratedExhaustiveN(double seconds) {
  api::Limits limits;
  limits.max_exhaustive_n = 30;
  const auto start = std::chrono::steady_clock::now();
  const auto r = api::ComputeStrategy(StrategyRequest(14, v1::ALGORITHM_EXHAUSTIVE), limits);
  EXPECT_TRUE(r.ok()) << r.status();
  const double t14 = std::max(
      1e-4, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  const int n = 14 + static_cast<int>(std::ceil(std::log2(seconds / t14)));
  return std::clamp(n, 14, 26);
}

// Responses from two paths (transport vs direct handler call) must be identical except for
// the measured computation time.
template <class M>
void ExpectSameIgnoringTime(M got, M want) {
  got.set_compute_seconds(0);
  want.set_compute_seconds(0);
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(got, want))
      << "got:\n"
      << got.DebugString() << "want:\n"
      << want.DebugString();
}

}  // namespace evasion::server::testing

#endif  // EVASION_TESTS_SERVER_SERVER_TEST_UTIL_H_
