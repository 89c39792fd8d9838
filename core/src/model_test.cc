// SPDX-License-Identifier: Apache-2.0
// Closed forms of the intercept-time lemmas against the stage evaluator, and the stage
// evaluator against an independent step-by-step simulation of Manhattan pursuit.
#include "evasion/model.h"

#include <cmath>
#include <cstddef>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include "evasion/closed_form.h"
#include "evasion/field_error.h"
#include "evasion/plan.h"
#include "evasion/strategy.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "internal/test_util.h"

namespace evasion {
namespace {

// Lemma "Time to intercept a single evader".
double LemmaSingle(Point P, Point e, double v) {
  const double dx = std::abs(P.x - e.x);
  if (dx > (P.y - e.y) / v) return (dx + e.y - P.y) / (1 - v);
  return (dx + P.y - e.y) / (1 + v);
}

// Lemma "Time to intercept E_k" (k >= 2): prev is E_k-1's start, sum is the capture time of
// E_k-1, v_prev its speed.
double LemmaK(Point prev, double v_prev, double sum, Point e, double v) {
  const double dx = std::abs(prev.x - e.x);
  if (dx > ((prev.y - e.y) + (v_prev - v) * sum) / v) {
    return (dx + (e.y - prev.y) + (v - v_prev) * sum) / (1 - v);
  }
  return (dx + (prev.y - e.y) + (v_prev - v) * sum) / (1 + v);
}

// Independent time-stepped simulation of Definition 1 with step dt: the pursuer moves along X
// to the evader's x, then along Y toward the evader's current position.
double SimulateManhattan(Point P, double t, Point e0, double v, double dt) {
  double px = P.x, py = P.y;
  const double start = t;
  for (int step = 0; step < 100'000'000; ++step) {
    const double ey = e0.y + v * t;
    if (px != e0.x) {
      const double d = e0.x - px;
      px = std::abs(d) <= dt ? e0.x : px + std::copysign(dt, d);
    } else {
      const double gap = ey - py;
      // Capture when the pursuer reaches the evader within this step.
      if (gap >= 0 && gap <= dt * (1 - v)) return t - start + gap / (1 - v);
      if (gap < 0 && -gap <= dt * (1 + v)) return t - start + (-gap) / (1 + v);
      py += gap > 0 ? dt : -dt;
    }
    t += dt;
  }
  return NAN;
}

TEST(ManhattanStage, MatchesSingleEvaderLemma) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 20000; ++trial) {
    const Point P{Uniform(rng, -10, 10), Uniform(rng, -10, 10)};
    const Point e{Uniform(rng, -10, 10), Uniform(rng, -10, 10)};
    const double v = Uniform(rng, 0.01, 0.99);
    const Stage s = ManhattanStage(PursuerState{0.0, P}, e, v);
    ASSERT_TRUE(RelNear(LemmaSingle(P, e, v), s.duration, 1e-12)) << trial;
    ASSERT_TRUE(RelNear(e.y + v * s.duration, s.point.y, 1e-12));
    ASSERT_EQ(s.point.x, e.x);
  }
}

TEST(ManhattanStage, MatchesKthEvaderLemmaAlongRandomChains) {
  std::mt19937_64 rng(12);
  for (int trial = 0; trial < 2000; ++trial) {
    const Scenario sc = RandomScenario(rng, 12);
    std::vector<double> speeds;
    for (std::size_t i = 0; i < sc.evaders.size(); ++i) {
      speeds.push_back(Uniform(rng, sc.u_min, sc.u_max));
    }
    absl::StatusOr<Schedule> schedule =
        Evaluate(sc.pursuer, sc.evaders, speeds, Pursuit::kManhattan);
    ASSERT_TRUE(schedule.ok()) << schedule.status();
    const auto& in = schedule->intercepts;
    ASSERT_TRUE(
        RelNear(LemmaSingle(sc.pursuer, sc.evaders[0], speeds[0]), in[0].stage_time, 1e-12));
    for (std::size_t k = 1; k < in.size(); ++k) {
      const double closed =
          LemmaK(sc.evaders[k - 1], speeds[k - 1], in[k - 1].time, sc.evaders[k], speeds[k]);
      ASSERT_TRUE(RelNear(closed, in[k].stage_time, 1e-9)) << "trial " << trial << " k " << k;
      ASSERT_TRUE(RelNear(in[k - 1].time + in[k].stage_time, in[k].time, 1e-12));
    }
    ASSERT_DOUBLE_EQ(in.back().time, schedule->total_time);
  }
}

TEST(ManhattanStage, MatchesTimeSteppedSimulation) {
  std::mt19937_64 rng(13);
  const double dt = 1e-4;
  for (int trial = 0; trial < 60; ++trial) {
    const Point P{Uniform(rng, -5, 5), Uniform(rng, -5, 5)};
    const Point e{Uniform(rng, -5, 5), Uniform(rng, -5, 5)};
    const double v = Uniform(rng, 0.05, 0.9);
    const double t0 = Uniform(rng, 0, 3);
    const Stage s = ManhattanStage(PursuerState{t0, P}, e, v);
    const double sim = SimulateManhattan(P, t0, e, v, dt);
    // The X leg is quantised to dt, and an error of dt in the Y leg start moves the gap by
    // at most v dt: the total error is a few dt.
    EXPECT_NEAR(s.duration, sim, 5 * dt / (1 - v)) << "trial " << trial;
  }
}

TEST(ManhattanStage, GapZeroMeansCaptureAtEndOfXLeg) {
  // Evader starts at y=-2, moves 0.5: after the X leg of 4 time units it is at y=0 = Y.
  const Stage s = ManhattanStage(PursuerState{0.0, {0, 0}}, {4, -2}, 0.5);
  EXPECT_DOUBLE_EQ(s.duration, 4.0);
  EXPECT_FALSE(s.above);
  EXPECT_DOUBLE_EQ(s.point.y, 0.0);
}

// A pursuer state, an evader and its speed for a stage, drawn uniformly: time in [0, 10),
// positions in [-10, 10)^2, the speed in [0.01, 0.99).
struct StageInput {
  PursuerState from;
  Point evader;
  double v;
};
StageInput RandomStage(std::mt19937_64& rng) {
  const PursuerState from{Uniform(rng, 0, 10), {Uniform(rng, -10, 10), Uniform(rng, -10, 10)}};
  const Point e{Uniform(rng, -10, 10), Uniform(rng, -10, 10)};
  return {from, e, Uniform(rng, 0.01, 0.99)};
}

TEST(EuclideanStage, InterceptPointIsReachedAtUnitSpeed) {
  std::mt19937_64 rng(14);
  for (int trial = 0; trial < 20000; ++trial) {
    const auto [from, e, v] = RandomStage(rng);
    const Stage s = EuclideanStage(from, e, v);
    ASSERT_GE(s.duration, 0.0);
    // The intercept point is on the evader's track at the capture time...
    ASSERT_TRUE(RelNear(e.y + v * (from.time + s.duration), s.point.y, 1e-12));
    // ...and the straight-line distance to it equals the stage time (unit speed).
    const double dist = std::hypot(s.point.x - from.position.x, s.point.y - from.position.y);
    ASSERT_TRUE(RelNear(dist, s.duration, 1e-9)) << trial;
    // The Remark's printed formula, evaluated directly.
    const double g = e.y + v * from.time - from.position.y;
    const double dx = e.x - from.position.x;
    const double w = 1 - v * v;
    const double remark = g * v / w + std::sqrt(dx * dx / w + g * g / (w * w));
    ASSERT_TRUE(RelNear(remark, s.duration, 1e-9));
  }
}

TEST(EuclideanStage, NeverSlowerThanManhattan) {
  std::mt19937_64 rng(15);
  for (int trial = 0; trial < 20000; ++trial) {
    const auto [from, e, v] = RandomStage(rng);
    ASSERT_LE(EuclideanStage(from, e, v).duration,
              ManhattanStage(from, e, v).duration * (1 + 1e-12) + 1e-12);
  }
}

TEST(Evaluate, RejectsSpeedCountMismatch) {
  const std::vector<Point> evaders{{1, 1}, {2, 2}};
  const std::vector<double> speeds{0.5};
  EXPECT_THAT(Evaluate({0, 0}, evaders, speeds, Pursuit::kManhattan).status(),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("speeds must have one entry per evader (got 1 speeds for 2")));
}

TEST(Evaluate, RejectsSpeedOutsideUnitInterval) {
  const std::vector<Point> evaders{{1, 1}, {2, 2}};
  for (double bad : {0.0, 1.0, -0.1}) {
    const std::vector<double> speeds{0.5, bad};
    EXPECT_THAT(
        Evaluate({0, 0}, evaders, speeds, Pursuit::kManhattan).status(),
        StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("speeds[1] must be in (0, 1)")));
  }
  // Non-finite speeds get the finiteness message that InterceptTime always gave (the
  // check now lives here only).
  for (double bad : {double(NAN), double(INFINITY)}) {
    const std::vector<double> speeds{0.5, bad};
    EXPECT_THAT(
        Evaluate({0, 0}, evaders, speeds, Pursuit::kManhattan).status(),
        StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("speeds[1] must be finite")));
  }
}

TEST(Evaluate, ReportsTheEvaderWhereTimeOverflows) {
  const std::vector<Point> evaders{{1, 1}, {2, 2}, {1e308, 0}};
  const std::vector<double> speeds{0.5, 0.5, 0.5};
  EXPECT_THAT(Evaluate({0, 0}, evaders, speeds, Pursuit::kManhattan).status(),
              StatusIs(absl::StatusCode::kOutOfRange, HasSubstr("at evader 2 (evaders[2])")));
}

TEST(ValidatePoints, NamesTheFirstNonFiniteElementAndItsCoordinate) {
  std::vector<Point> points(1000, Point{1.0, 2.0});
  EXPECT_TRUE(ValidatePoints(points, "targets").ok());
  EXPECT_TRUE(ValidatePoints({}, "targets").ok());
  points[417].y = -INFINITY;
  points[903].x = NAN;
  const absl::Status s = ValidatePoints(points, "targets");
  EXPECT_THAT(s, StatusIs(absl::StatusCode::kInvalidArgument,
                          HasSubstr("targets[417].y must be finite (got -inf)")));
  EXPECT_EQ(ErrorField(s), "targets[417].y");
  points[417].y = 0.0;
  EXPECT_THAT(
      ValidatePoints(points, "pursuers"),
      StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("pursuers[903].x must be finite")));
}

TEST(Scenario, ValidateNamesTheField) {
  Scenario sc{{0, 0}, {{1, 1}}, 0.2, 0.6};
  EXPECT_TRUE(sc.Validate().ok());
  auto with = [&](auto mutate) {
    Scenario copy = sc;
    mutate(copy);
    return copy.Validate();
  };
  EXPECT_THAT(with([](Scenario& s) { s.u_min = 0; }),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("u_min must be > 0 (got 0)")));
  EXPECT_THAT(
      with([](Scenario& s) { s.u_max = 1.2; }),
      StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("u_max must be < 1 (got 1.2)")));
  EXPECT_THAT(with([](Scenario& s) { s.u_min = 0.6; }),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("u_min must be < u_max")));
  EXPECT_THAT(with([](Scenario& s) { s.u_max = NAN; }),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("u_max must be finite")));
  EXPECT_THAT(
      with([](Scenario& s) { s.evaders.clear(); }),
      StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("evaders must contain at least 1")));
  EXPECT_THAT(with([](Scenario& s) { s.evaders[0].y = INFINITY; }),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("evaders[0].y must be finite (got inf)")));
  EXPECT_THAT(with([](Scenario& s) { s.pursuer.x = NAN; }),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("pursuer.x must be finite")));
}

// Each value of an enum prints as its row says, and a number cast into the enum as
// `fallback`.
template <class E, std::size_t N>
void ExpectNames(const char* (*name)(E), const std::pair<E, const char*> (&rows)[N],
                 const char* fallback) {
  for (const auto& [value, expected] : rows) EXPECT_STREQ(name(value), expected);
  EXPECT_STREQ(name(static_cast<E>(99)), fallback);
}

// The names logs, metrics and the CLI print (core/src/internal/enum_names.h).
TEST(EnumNames, EveryValueHasItsNameAndAnUndefinedOneTheFallback) {
  const std::pair<Pursuit, const char*> pursuits[] = {{Pursuit::kManhattan, "MANHATTAN"},
                                                      {Pursuit::kEuclidean, "EUCLIDEAN"}};
  ExpectNames(&PursuitName, pursuits, "UNKNOWN");
  const std::pair<Algorithm, const char*> algorithms[] = {
      {Algorithm::kExact, "EXACT"},
      {Algorithm::kSeqGreC, "SEQ_GREC"},
      {Algorithm::kGreedy, "GREEDY"},
      {Algorithm::kRandomSampling, "RANDOM_SAMPLING"},
      {Algorithm::kExhaustive, "EXHAUSTIVE"}};
  ExpectNames(&AlgorithmName, algorithms, "UNKNOWN");
  const std::pair<PlanMethod, const char*> methods[] = {{PlanMethod::kAuto, "AUTO"},
                                                        {PlanMethod::kExact, "EXACT"},
                                                        {PlanMethod::kHeuristic, "HEURISTIC"}};
  ExpectNames(&PlanMethodName, methods, "?");
  const std::pair<paper::Cooperation, const char*> cooperations[] = {
      {paper::Cooperation::kNone, "none"},
      {paper::Cooperation::kCase1, "case1(u_min,u_max)"},
      {paper::Cooperation::kCase2, "case2(u_max,u_min)"}};
  ExpectNames(&paper::CooperationName, cooperations, "unknown");
}

}  // namespace
}  // namespace evasion
