// SPDX-License-Identifier: Apache-2.0
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

#include "../internal/test_util.h"
#include "absl/status/status.h"
#include "evasion/tour.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace evasion {
namespace {

using ::evasion::testing::StatusIs;
using ::testing::HasSubstr;

using ::evasion::testing::UniformPoints;

// Independent of EuclideanStage: the earliest tau with |target(t0 + tau) - P| = tau, by
// bisection on tau - distance, which increases strictly because v < 1.
double BisectStage(Point pursuer, double t0, Point target0, double v) {
  auto f = [&](double tau) {
    const double dx = target0.x - pursuer.x;
    const double dy = target0.y + v * (t0 + tau) - pursuer.y;
    return tau - std::sqrt(dx * dx + dy * dy);
  };
  double lo = 0.0, hi = 1.0;
  while (f(hi) < 0.0) hi *= 2.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) < 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double BisectTour(Point pursuer, const std::vector<Point>& targets,
                  const std::vector<double>& speeds, const std::vector<std::size_t>& order) {
  double t = 0.0;
  Point p = pursuer;
  for (std::size_t i : order) {
    const double tau = BisectStage(p, t, targets[i], speeds[i]);
    t += tau;
    p = {targets[i].x, targets[i].y + speeds[i] * t};
  }
  return t;
}

TEST(TranslationalMap, ScalesXAndYAsInTheLemma) {
  const Point c = TranslationalMap({3.0, 2.0}, 0.6);
  EXPECT_NEAR(c.x, 3.0 / 0.8, 1e-15);
  EXPECT_NEAR(c.y, 2.0 / 0.64, 1e-15);
}

TEST(TmhpTime, EqualsDirectSimulationForAnyOrder) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> speed(0.05, 0.95);
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t m = 1 + rng() % 15;
    const std::vector<Point> pts = UniformPoints(rng, m, 10.0);
    const Point start = UniformPoints(rng, 1, 10.0)[0];
    const double v = speed(rng);
    std::vector<std::size_t> order(m);
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    const double formula = TmhpTime(start, pts, order, v);
    const std::vector<double> speeds(m, v);
    absl::StatusOr<Schedule> sim = SimulateTour(start, pts, speeds, order);
    ASSERT_TRUE(sim.ok()) << sim.status();
    EXPECT_NEAR(formula, sim->total_time, 1e-9 * sim->total_time) << "trial " << trial;
    EXPECT_NEAR(formula, BisectTour(start, pts, speeds, order), 1e-9 * formula);
  }
}

TEST(SolveTmhp, ExactOrderIsTheBestOverAllOrdersBySimulation) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> speed(0.1, 0.9);
  for (int trial = 0; trial < 40; ++trial) {
    const std::size_t m = 1 + rng() % 7;
    const std::vector<Point> pts = UniformPoints(rng, m, 5.0);
    const Point start = UniformPoints(rng, 1, 5.0)[0];
    const double v = speed(rng);
    absl::StatusOr<TmhpPath> tour = SolveTmhp(start, pts, v, TourOptions{});
    ASSERT_TRUE(tour.ok()) << tour.status();
    EXPECT_TRUE(tour->optimal);
    EXPECT_NEAR(tour->time, tour->drift + tour->emhp_length, 1e-12 * tour->time);
    std::vector<std::size_t> order(m);
    std::iota(order.begin(), order.end(), 0);
    double best = std::numeric_limits<double>::infinity();
    do {
      best = std::min(best, BisectTour(start, pts, std::vector<double>(m, v), order));
    } while (std::next_permutation(order.begin(), order.end()));
    EXPECT_NEAR(tour->time, best, 1e-9 * best) << "trial " << trial;
  }
}

TEST(SolveTmhp, HeuristicTimeMatchesSimulationOnLargeSets) {
  std::mt19937_64 rng(8);
  const std::vector<Point> pts = UniformPoints(rng, 2000, 30.0);
  absl::StatusOr<TmhpPath> tour = SolveTmhp({15.0, -5.0}, pts, 0.4, TourOptions{});
  ASSERT_TRUE(tour.ok()) << tour.status();
  EXPECT_FALSE(tour->optimal);
  absl::StatusOr<Schedule> sim =
      SimulateTour({15.0, -5.0}, pts, std::vector<double>(pts.size(), 0.4), tour->order);
  ASSERT_TRUE(sim.ok());
  EXPECT_NEAR(tour->time, sim->total_time, 1e-9 * sim->total_time);
}

TEST(ComputeCaptureTour, PartsAddUpAndMatchSimulation) {
  std::mt19937_64 rng(13);
  for (int trial = 0; trial < 60; ++trial) {
    const std::size_t n = 1 + rng() % 40;
    const std::vector<Point> pts = UniformPoints(rng, n, 10.0);
    const Point pursuer = UniformPoints(rng, 1, 10.0)[0];
    std::vector<bool> fast(n);
    for (std::size_t i = 0; i < n; ++i) fast[i] = trial % 5 == 0 ? true : (rng() % 2 == 1);
    if (trial % 5 == 1) fast.assign(n, false);
    absl::StatusOr<CaptureTourResult> tour =
        ComputeCaptureTour(pursuer, pts, fast, 0.2, 0.7, TourOptions{});
    ASSERT_TRUE(tour.ok()) << tour.status();
    ASSERT_EQ(tour->order.size(), n);
    std::size_t n_fast = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const bool is_fast = fast[tour->order[k]];
      EXPECT_EQ(is_fast, k < tour->n_fast) << "fast group first";
      n_fast += is_fast;
    }
    EXPECT_EQ(n_fast, tour->n_fast);
    EXPECT_NEAR(tour->total_time, tour->t_fast + tour->t_transition + tour->t_slow, 1e-12);
    EXPECT_NEAR(tour->total_time, tour->simulated.total_time, 1e-9 * tour->total_time);
    std::vector<double> speeds(n);
    for (std::size_t i = 0; i < n; ++i) speeds[i] = fast[i] ? 0.7 : 0.2;
    EXPECT_NEAR(tour->total_time, BisectTour(pursuer, pts, speeds, tour->order),
                1e-9 * tour->total_time);
    if (n_fast > 0 && n_fast < n) {
      // The transition is the first u_min stage of the simulation.
      EXPECT_NEAR(tour->t_transition, tour->simulated.intercepts[n_fast].stage_time,
                  1e-9 * tour->total_time);
    }
    if (n_fast == n) {
      EXPECT_EQ(tour->t_transition, 0.0);
      EXPECT_EQ(tour->t_slow, 0.0);
    }
    if (n_fast == 0) {
      EXPECT_EQ(tour->t_fast, 0.0);
    }
  }
}

TEST(ComputeCaptureTour, RejectsBadInputNamingTheField) {
  const std::vector<Point> pts{{0, 1}, {2, 3}};
  absl::Status s = ComputeCaptureTour({0, 0}, pts, {true}, 0.2, 0.5, TourOptions{}).status();
  EXPECT_THAT(s, StatusIs(absl::StatusCode::kInvalidArgument,
                          HasSubstr("fast must have one entry per evader (got 1 for 2")));
  s = ComputeCaptureTour({0, 0}, pts, {true, false}, 0.2, 1.2, TourOptions{}).status();
  EXPECT_THAT(s, StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("u_max")));
  s = SolveTmhp({0, 0}, pts, 1.0, TourOptions{}).status();
  EXPECT_THAT(
      s, StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("v must be in (0, 1) (got 1)")));
  s = SimulateTour({0, 0}, pts, {0.5, 0.5}, std::vector<std::size_t>{1, 1}).status();
  EXPECT_THAT(s,
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("order[1] repeats evader 1")));
}

// The budget is the whole call's: a budget over before the construction ends leaves both
// groups without a kick, where the default effort kicks 0.1 times per point in each.
TEST(ComputeCaptureTour, TimeLimitIsTheBudgetOfBothSolves) {
  std::mt19937_64 rng(4);
  const std::vector<Point> pts = UniformPoints(rng, 2000, 10.0);
  std::vector<bool> fast(2000);
  for (std::size_t i = 0; i < fast.size(); ++i) fast[i] = i % 2 == 0;
  absl::StatusOr<CaptureTourResult> full =
      ComputeCaptureTour({0, 0}, pts, fast, 0.2, 0.5, TourOptions{});
  ASSERT_TRUE(full.ok()) << full.status();
  EXPECT_EQ(full->kicks, 200u);  // 0.1 * 1000 in each group
  TourOptions o;
  o.time_limit_seconds = 1e-9;
  absl::StatusOr<CaptureTourResult> cut = ComputeCaptureTour({0, 0}, pts, fast, 0.2, 0.5, o);
  ASSERT_TRUE(cut.ok()) << cut.status();
  EXPECT_EQ(cut->kicks, 0u);
  EXPECT_EQ(cut->order.size(), 2000u);
  EXPECT_GT(cut->total_time, full->total_time);
  EXPECT_NEAR(cut->total_time, cut->simulated.total_time, 1e-9 * cut->total_time);
}

TEST(ComputeCaptureTour, StopsWhenInterrupted) {
  std::mt19937_64 rng(2);
  const std::vector<Point> pts = UniformPoints(rng, 5000, 10.0);
  TourOptions o;
  o.interrupt = []() { return absl::DeadlineExceededError("deadline exceeded"); };
  absl::Status s =
      ComputeCaptureTour({0, 0}, pts, std::vector<bool>(5000, true), 0.2, 0.5, o).status();
  EXPECT_THAT(s, StatusIs(absl::StatusCode::kDeadlineExceeded, ::testing::_));
}

}  // namespace
}  // namespace evasion
