// SPDX-License-Identifier: Apache-2.0
// PlanCapture handler: validation, limits, conversion, interrupts and agreement with the
// core.
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "api/budget.h"
#include "api/handlers.h"
#include "api/json.h"
#include "evasion/plan.h"
#include "evasion/testing/status_matchers.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace evasion::api {
namespace {

using ::evasion::testing::StatusIs;
using ::testing::HasSubstr;

v1::PlanCaptureRequest PlanRequest(int n, int k, uint64_t seed = 3) {
  std::mt19937_64 rng(seed);
  auto u = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53 * 20.0 - 10.0; };
  v1::PlanCaptureRequest r;
  for (int j = 0; j < k; ++j) {
    v1::Point* p = r.add_pursuers();
    p->set_x(u());
    p->set_y(u());
  }
  for (int i = 0; i < n; ++i) {
    v1::Point* p = r.add_evaders();
    p->set_x(u());
    p->set_y(u());
  }
  r.set_u_min(0.2);
  r.set_u_max(0.5);
  return r;
}

TEST(PlanCaptureHandler, AgreesWithTheCore) {
  const v1::PlanCaptureRequest r = PlanRequest(7, 2);
  absl::StatusOr<v1::PlanCaptureResponse> got = PlanCapture(r, Limits{});
  ASSERT_TRUE(got.ok()) << got.status();
  PlanProblem p;
  for (const v1::Point& q : r.pursuers()) p.pursuers.push_back({q.x(), q.y()});
  for (const v1::Point& q : r.evaders()) p.evaders.push_back({q.x(), q.y()});
  p.u_min = 0.2;
  p.u_max = 0.5;
  absl::StatusOr<PlanResult> want = evasion::PlanCapture(p, PlanOptions{});
  ASSERT_TRUE(want.ok());
  EXPECT_DOUBLE_EQ(got->makespan(), want->makespan);
  EXPECT_EQ(got->method_used(), v1::PLAN_METHOD_EXACT);
  EXPECT_TRUE(got->proven_optimal());
  EXPECT_DOUBLE_EQ(got->lower_bound(), got->makespan());
  ASSERT_EQ(got->plans_size(), 2);
  int captured = 0;
  for (int j = 0; j < 2; ++j) {
    const v1::PursuerPlan& plan = got->plans(j);
    EXPECT_EQ(plan.pursuer_index(), static_cast<uint32_t>(j));
    ASSERT_EQ(plan.order_size(), plan.intercepts_size());
    ASSERT_EQ(plan.order_size(), plan.speeds_size());
    for (int q = 0; q < plan.order_size(); ++q) {
      EXPECT_EQ(plan.intercepts(q).evader_index(), plan.order(q));
      EXPECT_EQ(plan.intercepts(q).speed(), plan.speeds(q));
    }
    if (plan.order_size() > 0) {
      EXPECT_DOUBLE_EQ(plan.intercepts(plan.order_size() - 1).time(), plan.total_time());
    }
    captured += plan.order_size();
  }
  EXPECT_EQ(captured, 7);
  EXPECT_GE(got->compute_seconds(), 0.0);
}

TEST(PlanCaptureHandler, KnownSpeedsReportTheWorstCaseGap) {
  v1::PlanCaptureRequest r = PlanRequest(6, 1);
  for (int i = 0; i < 6; ++i) r.add_speeds(i % 2 ? 0.5 : 0.2);
  absl::StatusOr<v1::PlanCaptureResponse> got = PlanCapture(r, Limits{});
  ASSERT_TRUE(got.ok()) << got.status();
  EXPECT_GE(got->worst_case_makespan(), got->makespan());
  EXPECT_NEAR(got->worst_case_ratio(), got->worst_case_makespan() / got->makespan(), 1e-12);
  for (int q = 0; q < 6; ++q) {
    EXPECT_EQ(got->plans(0).speeds(q), got->plans(0).order(q) % 2 ? 0.5 : 0.2);
  }
}

TEST(PlanCaptureHandler, JsonRoundTrip) {
  v1::PlanCaptureRequest r;
  ASSERT_TRUE(ParseJson(R"({"pursuers": [{"x": 0, "y": 0}], "evaders": [{"x": 1, "y": 2},
      {"x": -3, "y": 1}, {"x": 2, "y": -2}], "u_min": 0.1, "u_max": 0.4,
      "method": "PLAN_METHOD_HEURISTIC", "seed": "5"})",
                        &r)
                  .ok());
  absl::StatusOr<v1::PlanCaptureResponse> got = PlanCapture(r, Limits{});
  ASSERT_TRUE(got.ok()) << got.status();
  EXPECT_EQ(got->method_used(), v1::PLAN_METHOD_HEURISTIC);
  EXPECT_FALSE(got->proven_optimal());
  EXPECT_LE(got->lower_bound(), got->makespan());
  EXPECT_THAT(ToJson(*got), HasSubstr("\"makespan\""));
}

TEST(PlanCaptureHandler, BadInputNamesTheField) {
  v1::PlanCaptureRequest r = PlanRequest(4, 1);
  v1::PlanCaptureRequest none = r;
  none.clear_pursuers();
  EXPECT_THAT(PlanCapture(none, Limits{}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("pursuers")));
  v1::PlanCaptureRequest no_evaders = r;
  no_evaders.clear_evaders();
  EXPECT_THAT(PlanCapture(no_evaders, Limits{}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("evaders")));
  v1::PlanCaptureRequest speeds = r;
  speeds.add_speeds(0.3);
  EXPECT_THAT(
      PlanCapture(speeds, Limits{}),
      StatusIs(absl::StatusCode::kInvalidArgument,
               HasSubstr(
                   "speeds must be empty (worst case) or have one entry per evader (got 1 for 4")));
  v1::PlanCaptureRequest slow = r;
  for (int i = 0; i < 4; ++i) slow.add_speeds(0.05);
  EXPECT_THAT(PlanCapture(slow, Limits{}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("speeds[0]")));
  v1::PlanCaptureRequest umax = r;
  umax.set_u_max(1.5);
  EXPECT_THAT(PlanCapture(umax, Limits{}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("u_max")));
  v1::PlanCaptureRequest method = r;
  method.set_method(static_cast<v1::PlanMethod>(9));
  EXPECT_THAT(PlanCapture(method, Limits{}),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("method must be one of "
                                 "PLAN_METHOD_UNSPECIFIED..PLAN_METHOD_HEURISTIC (0..2, got 9)")));
  EXPECT_THAT(PlanCapture(method, Limits{}), ::evasion::testing::HasErrorField("method"));
  v1::PlanCaptureRequest nan = r;
  nan.mutable_evaders(2)->set_x(std::nan(""));
  EXPECT_THAT(PlanCapture(nan, Limits{}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("evaders[2].x")));
}

TEST(PlanCaptureHandler, LimitsGiveResourceExhausted) {
  Limits limits;
  limits.max_plan_exact_evaders = 5;
  limits.max_plan_evaders = 8;
  limits.max_plan_pursuers = 2;
  v1::PlanCaptureRequest exact = PlanRequest(6, 1);
  exact.set_method(v1::PLAN_METHOD_EXACT);
  EXPECT_THAT(PlanCapture(exact, limits),
              StatusIs(absl::StatusCode::kResourceExhausted,
                       HasSubstr("EXACT planning allows at most 5 evaders")));
  EXPECT_THAT(PlanCapture(exact, limits), ::evasion::testing::HasErrorField("evaders"));
  v1::PlanCaptureRequest automatic = PlanRequest(6, 1);
  absl::StatusOr<v1::PlanCaptureResponse> got = PlanCapture(automatic, limits);
  ASSERT_TRUE(got.ok());
  EXPECT_EQ(got->method_used(), v1::PLAN_METHOD_HEURISTIC);
  EXPECT_THAT(PlanCapture(PlanRequest(9, 1), limits),
              StatusIs(absl::StatusCode::kResourceExhausted,
                       HasSubstr("evaders: 9 exceeds the limit of 8")));
  EXPECT_THAT(PlanCapture(PlanRequest(4, 3), limits),
              StatusIs(absl::StatusCode::kResourceExhausted,
                       HasSubstr("pursuers: 3 exceeds the limit of 2")));
  // The field travels as structure too, as in every other limit (CheckLimit).
  EXPECT_THAT(PlanCapture(PlanRequest(9, 1), limits), ::evasion::testing::HasErrorField("evaders"));
  EXPECT_THAT(PlanCapture(PlanRequest(4, 3), limits),
              ::evasion::testing::HasErrorField("pursuers"));
  Limits bad;
  bad.max_plan_exact_evaders = 30;
  EXPECT_THAT(std::string(bad.Validate().message()), HasSubstr("max_plan_exact_evaders"));
}

TEST(PlanCaptureHandler, InterruptIsHonoured) {
  const v1::PlanCaptureRequest r = PlanRequest(200, 2);
  EXPECT_THAT(PlanCapture(r, Limits{}, [] { return absl::CancelledError("cancelled by test"); }),
              StatusIs(absl::StatusCode::kCancelled, HasSubstr("cancelled by test")));
}

// Bounded work (api/budget.h): every plan encodes within its budget, the response limit
// refuses before any work, and EXACT's frontier memory follows --max-call-memory-bytes.
TEST(PlanCaptureHandler, EveryPlanEncodesWithinItsBudget) {
  std::mt19937_64 rng(20261214);
  for (int trial = 0; trial < 24; ++trial) {
    const int n = 1 + static_cast<int>(rng() % 60);
    const int k = 1 + static_cast<int>(rng() % 6);
    v1::PlanCaptureRequest r = PlanRequest(n, k, rng());
    if (trial % 2 == 1) {
      for (int i = 0; i < n; ++i) r.add_speeds(0.2 + 0.3 * static_cast<double>(i % 7) / 6.0);
    }
    if (n > 10) r.set_method(v1::PLAN_METHOD_HEURISTIC);
    absl::StatusOr<v1::PlanCaptureResponse> got = PlanCapture(r, Limits{});
    ASSERT_TRUE(got.ok()) << got.status() << " n=" << n << " k=" << k;
    EXPECT_LE(got->ByteSizeLong(), BudgetOf(r).response_bytes) << "n=" << n << " k=" << k;
  }
}

TEST(PlanCaptureHandler, AtTheResponseLimitIsAnsweredAndOneMoreIsRefused) {
  Limits limits;
  limits.max_response_bytes = 6 * 1024;
  int fits = 1;
  while (true) {
    const v1::PlanCaptureRequest next = PlanRequest(fits + 1, 2);
    if (BudgetOf(next).response_bytes > limits.max_response_bytes) break;
    ++fits;
  }
  ASSERT_GT(fits, 50);
  v1::PlanCaptureRequest r = PlanRequest(fits, 2);
  r.set_method(v1::PLAN_METHOD_HEURISTIC);
  absl::StatusOr<v1::PlanCaptureResponse> got = PlanCapture(r, limits);
  ASSERT_TRUE(got.ok()) << got.status();
  EXPECT_LE(got->ByteSizeLong(), limits.max_response_bytes);
  r = PlanRequest(fits + 1, 2);
  r.set_method(v1::PLAN_METHOD_HEURISTIC);
  EXPECT_THAT(
      PlanCapture(r, limits),
      StatusIs(absl::StatusCode::kResourceExhausted,
               HasSubstr(absl::StrCat("evaders (", fits + 1, "): the response would be up to"))));
  EXPECT_THAT(PlanCapture(r, limits),
              StatusIs(absl::StatusCode::kResourceExhausted, HasSubstr("--max-message-bytes")));
}

TEST(PlanCaptureHandler, ExactFrontierMemoryFollowsTheCallMemoryLimit) {
  const v1::PlanCaptureRequest r = [] {
    v1::PlanCaptureRequest q = PlanRequest(11, 1, 5);
    q.set_method(v1::PLAN_METHOD_EXACT);
    return q;
  }();
  absl::StatusOr<v1::PlanCaptureResponse> full = PlanCapture(r, Limits{});
  ASSERT_TRUE(full.ok()) << full.status();
  ASSERT_GT(full->frontiers_kept(), 100u);
  // Room for exactly half the frontiers this instance keeps: refused, naming the flag.
  Limits tight;
  tight.max_call_memory_bytes =
      BudgetOf(r).memory_bytes + kPlanExactBytesPerFrontier * (full->frontiers_kept() / 2);
  EXPECT_EQ(PlanExactFrontierCap(r, tight), full->frontiers_kept() / 2);
  EXPECT_THAT(PlanCapture(r, tight), StatusIs(absl::StatusCode::kResourceExhausted,
                                              HasSubstr("follows --max-call-memory-bytes")));
  // Room for all of them: the same plan as without the tight limit.
  tight.max_call_memory_bytes =
      BudgetOf(r).memory_bytes + kPlanExactBytesPerFrontier * full->frontiers_kept();
  absl::StatusOr<v1::PlanCaptureResponse> fits = PlanCapture(r, tight);
  ASSERT_TRUE(fits.ok()) << fits.status();
  EXPECT_DOUBLE_EQ(fits->makespan(), full->makespan());
  EXPECT_EQ(fits->frontiers_kept(), full->frontiers_kept());
  // The default limit allows what n = 16 needs (4.2 M frontiers measured; docs/plan.md).
  EXPECT_GE(PlanExactFrontierCap(PlanRequest(16, 1), Limits{}), uint64_t{5'000'000});
}

}  // namespace
}  // namespace evasion::api
