// SPDX-License-Identifier: Apache-2.0
// UpperBound and CaptureTour handlers: validation, limits, interrupts and agreement with
// the core.
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "api/handlers.h"
#include "api/test_util.h"
#include "evasion/testing/status_matchers.h"
#include "evasion/tour.h"
#include "evasion/upper_bound.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace evasion::api {
namespace {

using ::evasion::testing::HasErrorField;
using ::evasion::testing::StatusIs;
using ::testing::HasSubstr;

v1::UpperBoundRequest BoundRequest() {
  v1::UpperBoundRequest r;
  r.set_n(200);
  r.set_u_min(0.1);
  r.set_u_max(0.5);
  r.set_area(100.0);
  r.set_delta_x(1.0);
  r.set_delta_y(-2.0);
  return r;
}

v1::CaptureTourRequest TourRequest(int n, uint64_t seed = 3) {
  std::mt19937_64 rng(seed);
  v1::CaptureTourRequest r;
  ::evasion::api::testing::FillRandomPositions(rng, n, &r,
                                               [&](int) { r.add_fast(rng() % 2 == 0); });
  r.set_u_min(0.2);
  r.set_u_max(0.6);
  return r;
}

TEST(UpperBoundHandler, AgreesWithTheCore) {
  v1::UpperBoundRequest r = BoundRequest();
  r.set_n_max(40);
  r.set_include_curve(true);
  absl::StatusOr<v1::UpperBoundResponse> got = UpperBound(r, Limits{});
  ASSERT_TRUE(got.ok()) << got.status();
  UpperBoundParams p;
  p.n = 200;
  p.u_min = 0.1;
  p.u_max = 0.5;
  p.area_max = p.area_min = 100.0;
  p.delta_x = 1.0;
  p.delta_y = -2.0;
  absl::StatusOr<UpperBoundResult> want = ComputeUpperBound(p, 40u, true);
  ASSERT_TRUE(want.ok());
  EXPECT_EQ(got->n_max_star(), want->at_star.n_max);
  EXPECT_DOUBLE_EQ(got->bound(), want->at_star.total);
  EXPECT_EQ(got->n_max_argmax(), want->at_argmax.n_max);
  EXPECT_DOUBLE_EQ(got->bound_argmax(), want->at_argmax.total);
  EXPECT_DOUBLE_EQ(got->n_max_star_real(), want->n_max_star_real);
  EXPECT_EQ(got->at_n_max().n_max(), 40u);
  EXPECT_DOUBLE_EQ(got->at_n_max().total(), want->at_n_max->total);
  ASSERT_EQ(got->curve_size(), 201);
  EXPECT_DOUBLE_EQ(got->curve(73).t_transition(), want->curve[73].t_transition);
  EXPECT_GT(got->bound_argmax(), got->bound());
  EXPECT_GE(got->compute_seconds(), 0.0);
}

TEST(UpperBoundHandler, SeparateAreasOverrideArea) {
  v1::UpperBoundRequest r = BoundRequest();
  r.set_area(0.0);
  r.set_area_max(10.0);
  r.set_area_min(1000.0);
  absl::StatusOr<v1::UpperBoundResponse> got = UpperBound(r, Limits{});
  ASSERT_TRUE(got.ok()) << got.status();
  EXPECT_NEAR(got->at_argmax().t_nmax(),
              std::sqrt(2 * 10.0 * got->n_max_argmax() / std::pow(0.75, 1.5)), 1e-9);
}

TEST(UpperBoundHandler, RejectsBadRequestsNamingTheField) {
  v1::UpperBoundRequest r = BoundRequest();
  r.set_n(1);
  EXPECT_THAT(UpperBound(r, Limits{}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("n must be >= 2 (got 1)")));
  r = BoundRequest();
  r.set_area(-1.0);
  EXPECT_THAT(UpperBound(r, Limits{}), StatusIs(absl::StatusCode::kInvalidArgument,
                                                HasSubstr("area must be finite and > 0 (got -1)")));
  r = BoundRequest();
  r.set_area_max(std::numeric_limits<double>::quiet_NaN());
  EXPECT_THAT(UpperBound(r, Limits{}),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("area_max must be finite and > 0 (got nan)")));
  r = BoundRequest();
  r.set_delta_y(std::numeric_limits<double>::infinity());
  EXPECT_THAT(UpperBound(r, Limits{}), StatusIs(absl::StatusCode::kInvalidArgument,
                                                HasSubstr("delta_y must be finite (got inf)")));
  r = BoundRequest();
  r.set_u_max(1.0);
  EXPECT_THAT(UpperBound(r, Limits{}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("u_max must be < 1 (got 1)")));
  r = BoundRequest();
  r.set_n_max(201);
  EXPECT_THAT(UpperBound(r, Limits{}), StatusIs(absl::StatusCode::kInvalidArgument,
                                                HasSubstr("n_max must be <= n (200, got 201)")));
  r = BoundRequest();
  Limits limits;
  limits.max_bound_n = 100;
  EXPECT_THAT(UpperBound(r, limits), StatusIs(absl::StatusCode::kResourceExhausted,
                                              HasSubstr("n: 200 exceeds the limit of 100")));
}

TEST(Handlers, BoundAndTourErrorsCarryTheirField) {
  v1::UpperBoundRequest b = BoundRequest();
  b.set_area_max(-1.0);
  EXPECT_THAT(UpperBound(b, Limits{}), HasErrorField("area_max"));
  b = BoundRequest();
  b.set_area(0.0);
  EXPECT_THAT(UpperBound(b, Limits{}), HasErrorField("area"));
  b = BoundRequest();
  b.set_n_max(201);
  EXPECT_THAT(UpperBound(b, Limits{}), HasErrorField("n_max"));
  v1::CaptureTourRequest t = TourRequest(5);
  t.mutable_fast()->RemoveLast();
  EXPECT_THAT(CaptureTour(t, Limits{}), HasErrorField("fast"));
  t = TourRequest(5);
  t.mutable_pursuer()->set_y(std::numeric_limits<double>::infinity());
  EXPECT_THAT(CaptureTour(t, Limits{}), HasErrorField("pursuer.y"));
  Limits limits;
  limits.max_tour_points = 4;
  EXPECT_THAT(CaptureTour(TourRequest(5), limits), HasErrorField("evaders"));
  // curve_points, and the response-size refusal of the curve (issue 18).
  b = BoundRequest();
  b.set_include_curve(true);
  b.set_curve_points(1);
  EXPECT_THAT(UpperBound(b, Limits{}), HasErrorField("curve_points"));
  b = BoundRequest();
  b.set_curve_points(10);
  EXPECT_THAT(UpperBound(b, Limits{}), HasErrorField("curve_points"));
  b = BoundRequest();
  b.set_n(10'000'000);
  b.set_include_curve(true);
  EXPECT_THAT(UpperBound(b, Limits{}),
              StatusIs(absl::StatusCode::kResourceExhausted, HasSubstr("include_curve")));
  EXPECT_THAT(UpperBound(b, Limits{}), HasErrorField("include_curve"));
}

TEST(UpperBoundHandler, StopsWhenInterrupted) {
  v1::UpperBoundRequest r = BoundRequest();
  r.set_n(2'000'000);
  EXPECT_THAT(UpperBound(r, Limits{}, [] { return absl::DeadlineExceededError("late"); }),
              StatusIs(absl::StatusCode::kDeadlineExceeded, HasSubstr("late")));
}

TEST(CaptureTourHandler, ReturnsAConsistentTour) {
  const v1::CaptureTourRequest r = TourRequest(60);
  absl::StatusOr<v1::CaptureTourResponse> got = CaptureTour(r, Limits{});
  ASSERT_TRUE(got.ok()) << got.status();
  ASSERT_EQ(got->order_size(), 60);
  ASSERT_EQ(got->intercepts_size(), 60);
  std::vector<bool> seen(60, false);
  for (int k = 0; k < 60; ++k) {
    const uint32_t i = got->order(k);
    ASSERT_LT(i, 60u);
    EXPECT_FALSE(seen[i]);
    seen[i] = true;
    EXPECT_EQ(r.fast(i), k < static_cast<int>(got->n_fast()));
    EXPECT_EQ(got->intercepts(k).evader_index(), i);
    EXPECT_DOUBLE_EQ(got->intercepts(k).speed(), r.fast(i) ? 0.6 : 0.2);
  }
  EXPECT_NEAR(got->total_time(), got->t_fast() + got->t_transition() + got->t_slow(), 1e-9);
  EXPECT_NEAR(got->total_time(), got->simulated_total_time(), 1e-9 * got->total_time());
  EXPECT_DOUBLE_EQ(got->intercepts(59).time(), got->simulated_total_time());
}

TEST(CaptureTourHandler, RejectsBadRequestsAndRespectsTheLimit) {
  v1::CaptureTourRequest r = TourRequest(5);
  r.mutable_fast()->RemoveLast();
  EXPECT_THAT(CaptureTour(r, Limits{}),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("fast must have one entry per evader (got 4 for 5 evaders)")));
  r = TourRequest(5);
  r.mutable_evaders(2)->set_x(std::numeric_limits<double>::infinity());
  EXPECT_THAT(CaptureTour(r, Limits{}),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("evaders[2].x must be finite (got inf)")));
  r = TourRequest(5);
  r.set_u_min(0.0);
  EXPECT_THAT(CaptureTour(r, Limits{}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("u_min must be > 0 (got 0)")));
  r = TourRequest(5);
  r.set_max_passes(101);
  EXPECT_THAT(CaptureTour(r, Limits{}), StatusIs(absl::StatusCode::kInvalidArgument,
                                                 HasSubstr("max_passes must be <= 100 (got 101)")));
  EXPECT_THAT(CaptureTour(v1::CaptureTourRequest{}, Limits{}),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("evaders must contain at least 1 evader")));
  Limits limits;
  limits.max_tour_points = 4;
  EXPECT_THAT(CaptureTour(TourRequest(5), limits),
              StatusIs(absl::StatusCode::kResourceExhausted,
                       HasSubstr("evaders: 5 exceeds the limit of 4 for CaptureTour")));
}

TEST(CaptureTourHandler, RejectsBadTimeLimits) {
  for (double bad : {-1.0, 86400.5, std::numeric_limits<double>::quiet_NaN(),
                     std::numeric_limits<double>::infinity()}) {
    v1::CaptureTourRequest r = TourRequest(5);
    r.set_time_limit_seconds(bad);
    EXPECT_THAT(CaptureTour(r, Limits{}),
                StatusIs(absl::StatusCode::kInvalidArgument,
                         HasSubstr("time_limit_seconds must be in [0, 86400]")))
        << bad;
    EXPECT_THAT(CaptureTour(r, Limits{}), HasErrorField("time_limit_seconds")) << bad;
  }
  v1::CaptureTourRequest r = TourRequest(5);
  r.set_time_limit_seconds(86400.0);  // the limit itself is allowed (5 points: Held-Karp)
  EXPECT_TRUE(CaptureTour(r, Limits{}).ok());
}

// A budget that is over before the first kick leaves both groups at their construction
// (plus the few moves before the deadline is first read): a longer tour than the default
// effort, whose LK descent and kicks run to the end. If the handler dropped the field,
// both calls would return the same tour.
TEST(CaptureTourHandler, HonoursTheTimeLimit) {
  v1::CaptureTourRequest r = TourRequest(3000);
  r.set_include_intercepts(false);
  absl::StatusOr<v1::CaptureTourResponse> full = CaptureTour(r, Limits{});
  ASSERT_TRUE(full.ok()) << full.status();
  r.set_time_limit_seconds(1e-9);
  absl::StatusOr<v1::CaptureTourResponse> cut = CaptureTour(r, Limits{});
  ASSERT_TRUE(cut.ok()) << cut.status();
  ASSERT_EQ(cut->order_size(), 3000);
  EXPECT_GT(cut->total_time(), full->total_time() * 1.01);
  EXPECT_NEAR(cut->total_time(), cut->simulated_total_time(), 1e-9 * cut->total_time());
}

TEST(CaptureTourHandler, StopsWhenInterrupted) {
  EXPECT_THAT(CaptureTour(TourRequest(3000), Limits{},
                          [] { return absl::CancelledError("client went away"); }),
              StatusIs(absl::StatusCode::kCancelled, HasSubstr("client went away")));
}

}  // namespace
}  // namespace evasion::api
