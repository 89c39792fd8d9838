// SPDX-License-Identifier: Apache-2.0
// Bounded work per request (api/budget.h): every response's encoded size is at most its
// budget (seeded random requests of every type, measured with ByteSizeLong), requests
// just inside the limits are answered and those just past them are refused before any
// work with RESOURCE_EXHAUSTED naming the field and the flag, include_intercepts: false
// changes nothing but the intercepts, and a sampled curve holds exactly the full curve's
// rows at its n_max values.
#include "api/budget.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <random>
#include <string>

#include "absl/status/status.h"
#include "api/handlers.h"
#include "evasion/testing/status_matchers.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace evasion::api {
namespace {

using ::evasion::testing::StatusIs;
using ::testing::HasSubstr;

template <class Request>
void FillEvaders(Request* r, int n, std::mt19937_64& rng, double side = 20.0) {
  std::uniform_real_distribution<double> u(-side, side);
  r->mutable_pursuer()->set_x(u(rng));
  r->mutable_pursuer()->set_y(u(rng));
  for (int i = 0; i < n; ++i) {
    v1::Point* p = r->add_evaders();
    p->set_x(u(rng));
    p->set_y(u(rng));
  }
}

v1::ComputeStrategyRequest Strategy(int n, std::mt19937_64& rng) {
  v1::ComputeStrategyRequest r;
  FillEvaders(&r, n, rng);
  r.set_u_min(0.2);
  r.set_u_max(0.6);
  return r;
}

// The largest n whose ComputeStrategy (with intercepts) budget fits `bytes`.
int LargestStrategyN(uint64_t bytes) {
  v1::ComputeStrategyRequest r;
  int lo = 1, hi = 1 << 20;
  while (lo < hi) {  // BudgetOf grows with n; find the last n that fits
    const int mid = lo + (hi - lo + 1) / 2;
    r.clear_evaders();
    for (int i = 0; i < mid; ++i) r.add_evaders();
    if (BudgetOf(r).response_bytes <= bytes)
      lo = mid;
    else
      hi = mid - 1;
  }
  return lo;
}

TEST(Budget, EveryResponseEncodesWithinItsBudget) {
  std::mt19937_64 rng(20261214);
  const Limits limits;
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 1 + static_cast<int>(rng() % 200);
    const bool intercepts = rng() % 2 == 0;
    {
      v1::ComputeStrategyRequest r = Strategy(n, rng);
      r.set_include_intercepts(intercepts);
      r.set_algorithm(trial % 3 == 0 ? v1::ALGORITHM_SEQ_GREC : v1::ALGORITHM_EXACT);
      auto got = ComputeStrategy(r, limits);
      ASSERT_TRUE(got.ok()) << got.status();
      EXPECT_LE(got->ByteSizeLong(), BudgetOf(r).response_bytes) << "n=" << n;
      EXPECT_EQ(got->intercepts_size(), intercepts ? n : 0);
    }
    {
      v1::InterceptTimeRequest r;
      FillEvaders(&r, n, rng);
      for (int i = 0; i < n; ++i)
        r.add_speeds(0.1 + 0.8 * static_cast<double>(rng() % 1000) / 1000);
      r.set_include_intercepts(intercepts);
      auto got = InterceptTime(r, limits);
      ASSERT_TRUE(got.ok()) << got.status();
      EXPECT_LE(got->ByteSizeLong(), BudgetOf(r).response_bytes);
    }
    {
      v1::CaptureTourRequest r;
      FillEvaders(&r, n, rng);
      for (int i = 0; i < n; ++i) r.add_fast(rng() % 2 == 0);
      r.set_u_min(0.2);
      r.set_u_max(0.6);
      r.set_include_intercepts(intercepts);
      auto got = CaptureTour(r, limits);
      ASSERT_TRUE(got.ok()) << got.status();
      EXPECT_LE(got->ByteSizeLong(), BudgetOf(r).response_bytes);
      EXPECT_EQ(got->order_size(), n);
    }
    {
      v1::UpperBoundRequest r;
      r.set_n(2 + static_cast<uint32_t>(rng() % 100000));
      r.set_u_min(0.2);
      r.set_u_max(0.6);
      r.set_area(1.0 + static_cast<double>(rng() % 1000));
      r.set_delta_x(1.5);
      r.set_delta_y(-0.5);
      r.set_n_max(r.n() / 2);
      r.set_include_curve(true);
      r.set_curve_points(static_cast<uint32_t>(rng() % 3000));
      if (r.curve_points() == 1) r.set_curve_points(2);
      auto got = UpperBound(r, limits);
      ASSERT_TRUE(got.ok()) << got.status();
      EXPECT_EQ(static_cast<uint64_t>(got->curve_size()), CurveRows(r));
      EXPECT_LE(got->ByteSizeLong(), BudgetOf(r).response_bytes);
    }
  }
}

TEST(Budget, StrategyAtTheResponseLimitIsAnsweredAndOneMoreIsRefused) {
  const Limits limits;  // 4 MiB, the default of --max-message-bytes and of gRPC clients
  const int n = LargestStrategyN(limits.max_response_bytes);
  EXPECT_GT(n, 60000);
  std::mt19937_64 rng(5);
  v1::ComputeStrategyRequest r = Strategy(n, rng);
  // A narrow speed range keeps the capture times of 64,000 evaders finite (they grow like
  // exp(n (u_max - u_min) / (1 - u_max)) when cooperation pays).
  r.set_u_min(0.3);
  r.set_u_max(0.3000001);
  auto got = ComputeStrategy(r, limits);
  ASSERT_TRUE(got.ok()) << got.status();
  EXPECT_LE(got->ByteSizeLong(), uint64_t{4} << 20);
  v1::Point* extra = r.add_evaders();
  extra->set_x(1.0);
  extra->set_y(2.0);
  auto refused = ComputeStrategy(r, limits);
  EXPECT_THAT(refused, StatusIs(absl::StatusCode::kResourceExhausted, HasSubstr("evaders (")));
  EXPECT_THAT(refused,
              StatusIs(absl::StatusCode::kResourceExhausted, HasSubstr("--max-message-bytes")));
  EXPECT_THAT(refused, StatusIs(absl::StatusCode::kResourceExhausted,
                                HasSubstr("include_intercepts: false")));
  // Without intercepts the same request fits, and gives the same speeds and time.
  r.set_include_intercepts(false);
  auto lean = ComputeStrategy(r, limits);
  ASSERT_TRUE(lean.ok()) << lean.status();
  EXPECT_EQ(lean->intercepts_size(), 0);
  EXPECT_EQ(lean->speeds_size(), n + 1);
}

TEST(Budget, MaxEvadersWithoutInterceptsFitsTheDefaultReceiveLimit) {
  const Limits limits;
  std::mt19937_64 rng(9);
  v1::InterceptTimeRequest r;
  FillEvaders(&r, static_cast<int>(limits.max_evaders), rng);
  for (uint32_t i = 0; i < limits.max_evaders; ++i) r.add_speeds(0.4);
  EXPECT_THAT(InterceptTime(r, limits), StatusIs(absl::StatusCode::kResourceExhausted,
                                                 HasSubstr("include_intercepts: false")));
  r.set_include_intercepts(false);
  auto got = InterceptTime(r, limits);
  ASSERT_TRUE(got.ok()) << got.status();
  EXPECT_GT(got->total_time(), 0.0);
  EXPECT_LT(got->ByteSizeLong(), uint64_t{4} << 20);
}

TEST(Budget, InterceptsOffChangesNothingElse) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    v1::ComputeStrategyRequest r = Strategy(1 + static_cast<int>(rng() % 50), rng);
    auto full = ComputeStrategy(r, Limits{});
    r.set_include_intercepts(false);
    auto lean = ComputeStrategy(r, Limits{});
    ASSERT_TRUE(full.ok() && lean.ok());
    EXPECT_EQ(full->total_time(), lean->total_time());
    ASSERT_EQ(full->speeds_size(), lean->speeds_size());
    for (int i = 0; i < full->speeds_size(); ++i) EXPECT_EQ(full->speeds(i), lean->speeds(i));
    EXPECT_EQ(full->intercepts_size(), r.evaders_size());
  }
}

v1::UpperBoundRequest Bound(uint32_t n) {
  v1::UpperBoundRequest r;
  r.set_n(n);
  r.set_u_min(0.2);
  r.set_u_max(0.6);
  r.set_area(100.0);
  return r;
}

TEST(Budget, TheReportedDefectIsRefusedBeforeAnyWork) {
  // POST /v1/upper-bound {"n": 10000000, ..., "include_curve": true} grew to 18 GB.
  v1::UpperBoundRequest r = Bound(10'000'000);
  r.set_include_curve(true);
  auto refused = UpperBound(r, Limits{});
  EXPECT_THAT(refused, StatusIs(absl::StatusCode::kResourceExhausted,
                                HasSubstr("include_curve (n + 1 = 10000001 rows)")));
  EXPECT_THAT(refused, StatusIs(absl::StatusCode::kResourceExhausted, HasSubstr("curve_points")));
  // Sampled, the same n is answered: 1000 rows from 0 to n.
  r.set_curve_points(1000);
  auto got = UpperBound(r, Limits{});
  ASSERT_TRUE(got.ok()) << got.status();
  ASSERT_EQ(got->curve_size(), 1000);
  EXPECT_EQ(got->curve(0).n_max(), 0u);
  EXPECT_EQ(got->curve(999).n_max(), 10'000'000u);
  // Raising --max-message-bytes moves the refusal to the memory limit.
  Limits big;
  big.max_response_bytes = uint64_t{1} << 30;
  r.set_curve_points(0);
  EXPECT_THAT(UpperBound(r, big),
              StatusIs(absl::StatusCode::kResourceExhausted, HasSubstr("--max-call-memory-bytes")));
}

TEST(Budget, SampledCurveRowsAreTheFullCurvesRows) {
  for (uint32_t n : {2u, 3u, 17u, 1000u}) {
    v1::UpperBoundRequest r = Bound(n);
    r.set_include_curve(true);
    auto full = UpperBound(r, Limits{});
    ASSERT_TRUE(full.ok());
    ASSERT_EQ(full->curve_size(), static_cast<int>(n) + 1);
    for (uint32_t m : {2u, 3u, 7u, n, n + 1, n + 50}) {
      r.set_curve_points(m);
      auto part = UpperBound(r, Limits{});
      ASSERT_TRUE(part.ok()) << part.status();
      const int rows = static_cast<int>(std::min<uint64_t>(m, uint64_t{n} + 1));
      ASSERT_EQ(part->curve_size(), rows) << "n=" << n << " m=" << m;
      uint32_t previous = 0;
      for (int i = 0; i < rows; ++i) {
        const v1::BoundParts& row = part->curve(i);
        if (i > 0) {
          EXPECT_GT(row.n_max(), previous);
        }
        previous = row.n_max();
        const v1::BoundParts& same = full->curve(static_cast<int>(row.n_max()));
        EXPECT_EQ(row.n_max(), same.n_max());
        EXPECT_EQ(row.total(), same.total());
        EXPECT_EQ(row.t_transition(), same.t_transition());
      }
      EXPECT_EQ(part->curve(rows - 1).n_max(), n);
      EXPECT_EQ(part->bound_argmax(), full->bound_argmax());
    }
  }
}

TEST(Budget, CurvePointsNeedsIncludeCurveAndAtLeastTwo) {
  v1::UpperBoundRequest r = Bound(100);
  r.set_curve_points(10);
  EXPECT_THAT(UpperBound(r, Limits{}), StatusIs(absl::StatusCode::kInvalidArgument,
                                                HasSubstr("curve_points needs include_curve")));
  r.set_include_curve(true);
  r.set_curve_points(1);
  EXPECT_THAT(UpperBound(r, Limits{}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("curve_points must be 0")));
}

TEST(Budget, TourAtMaxPointsIsRefusedWithInterceptsByTheResponseLimit) {
  Limits limits;
  v1::CaptureTourRequest r;
  for (uint32_t i = 0; i < limits.max_tour_points; ++i) {
    r.add_evaders();
    r.add_fast(i % 2 == 0);
  }
  EXPECT_THAT(CaptureTour(r, limits),
              StatusIs(absl::StatusCode::kResourceExhausted,
                       HasSubstr("evaders (200000): the response would be up to")));
  r.set_include_intercepts(false);
  EXPECT_LE(BudgetOf(r).response_bytes, limits.max_response_bytes);
  EXPECT_LE(BudgetOf(r).memory_bytes, limits.max_call_memory_bytes);
}

// Found by fuzz_proto_request (fuzz/regressions/proto_request/): a subnormal delta made
// the sample count inf and its conversion to an integer undefined.
TEST(Budget, ASubnormalDeltaIsRefusedByTheSamplingLimit) {
  std::mt19937_64 rng(3);
  v1::ComputeStrategyRequest r = Strategy(2, rng);
  r.set_algorithm(v1::ALGORITHM_RANDOM_SAMPLING);
  for (double delta : {3.2e-312, std::numeric_limits<double>::denorm_min()}) {
    r.set_delta(delta);
    EXPECT_THAT(ComputeStrategy(r, Limits{}),
                StatusIs(absl::StatusCode::kResourceExhausted, HasSubstr("for RANDOM_SAMPLING")));
  }
}

TEST(Budget, VarintBytesMatchesTheEncoding) {
  EXPECT_EQ(VarintBytes(0), 1u);
  EXPECT_EQ(VarintBytes(127), 1u);
  EXPECT_EQ(VarintBytes(128), 2u);
  EXPECT_EQ(VarintBytes(16383), 2u);
  EXPECT_EQ(VarintBytes(16384), 3u);
  EXPECT_EQ(VarintBytes(~uint64_t{0}), 10u);
}

TEST(Budget, LimitsValidateTheNewFields) {
  Limits l;
  l.max_response_bytes = 100;
  EXPECT_EQ(l.Validate().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(l.Validate().message()), HasSubstr("max_response_bytes"));
  l = Limits{};
  l.max_call_memory_bytes = 1000;
  EXPECT_EQ(l.Validate().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(l.Validate().message()), HasSubstr("max_call_memory_bytes"));
}

}  // namespace
}  // namespace evasion::api
