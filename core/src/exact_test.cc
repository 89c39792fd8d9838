// SPDX-License-Identifier: Apache-2.0
// EXACT (Pareto-frontier sweep) against EXHAUSTIVE search and against a continuous speed
// grid; the (a, b) stage map of docs/exact.md against the stage formulas.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <utility>
#include <vector>

#include "evasion/model.h"
#include "evasion/strategy.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "internal/test_util.h"

namespace evasion {
namespace {

double Solve(const Scenario& sc, Algorithm a, Pursuit p = Pursuit::kManhattan) {
  StrategyOptions opt;
  opt.algorithm = a;
  opt.pursuit = p;
  absl::StatusOr<StrategyResult> r = ComputeStrategy(sc, opt);
  EXPECT_TRUE(r.ok()) << r.status();
  return r.ok() ? r->schedule.total_time : NAN;
}

double Total(const Scenario& sc, const std::vector<double>& speeds, Pursuit p) {
  absl::StatusOr<Schedule> s = Evaluate(sc.pursuer, sc.evaders, speeds, p);
  return s.ok() ? s->total_time : NAN;
}

TEST(ExactMap, MatchesStageFormulas) {
  std::mt19937_64 rng(21);
  for (int trial = 0; trial < 50000; ++trial) {
    const double t = Uniform(rng, 0, 50);
    const Point from{Uniform(rng, -10, 10), Uniform(rng, -10, 40)};
    const Point e{Uniform(rng, -10, 10), Uniform(rng, -10, 10)};
    const double v = Uniform(rng, 0.01, 0.99);
    const double a = t - from.y, b = t + from.y;
    const double dx = std::abs(from.x - e.x);
    const double a0 = a + dx, b0 = b + dx;
    const double beta = (1 + v) / (1 - v), gamma = (1 - v) / (1 + v);
    const double a1 = std::max(a0, gamma * b0 - 2 * e.y / (1 + v));
    const double b1 = std::max(b0, 2 * e.y / (1 - v) + beta * a0);
    const Stage s = ManhattanStage(PursuerState{t, from}, e, v);
    const double t1 = t + s.duration, p1 = s.point.y;
    ASSERT_NEAR(a1, t1 - p1, 1e-9 * std::max(1.0, std::abs(t1))) << trial;
    ASSERT_NEAR(b1, t1 + p1, 1e-9 * std::max(1.0, std::abs(t1))) << trial;
  }
}

// The dominance lemma behind EXACT (docs/exact.md), tested directly for both pursuits: a
// state that is later by at least its height difference (a2 >= a1 and b2 >= b1) never
// captures the next evader earlier, and the post-capture states stay ordered.
TEST(ExactMap, DominanceIsPreservedByOneStageForBothPursuits) {
  std::mt19937_64 rng(31);
  for (Pursuit pursuit : {Pursuit::kManhattan, Pursuit::kEuclidean}) {
    for (int trial = 0; trial < 50000; ++trial) {
      const double t1 = Uniform(rng, 0, 30);
      const Point p1{Uniform(rng, -10, 10), Uniform(rng, -10, 20)};
      const double dp = Uniform(rng, -5, 5);
      const double t2 = t1 + std::abs(dp) + (trial % 4 == 0 ? 0.0 : Uniform(rng, 0, 3));
      const Point p2{p1.x, p1.y + dp};
      const Point e{Uniform(rng, -10, 10), Uniform(rng, -10, 10)};
      const double v = Uniform(rng, 0.01, 0.99);
      const Stage s1 = PursuitStage(pursuit, PursuerState{t1, p1}, e, v);
      const Stage s2 = PursuitStage(pursuit, PursuerState{t2, p2}, e, v);
      const double T1 = t1 + s1.duration, T2 = t2 + s2.duration;
      const double tol = 1e-9 * std::max(1.0, T2);
      ASSERT_GE(T2 + tol, T1) << PursuitName(pursuit) << " trial " << trial;
      ASSERT_GE((T2 - s2.point.y) + tol, T1 - s1.point.y) << PursuitName(pursuit);
      ASSERT_GE((T2 + s2.point.y) + tol, T1 + s1.point.y) << PursuitName(pursuit);
    }
  }
}

TEST(Exact, EqualsExhaustiveOnThousandsOfInstances) {
  std::mt19937_64 rng(22);
  int count = 0;
  for (int trial = 0; trial < 5000; ++trial) {
    const std::size_t n = 1 + rng() % 14;
    const Scenario sc = RandomScenario(rng, n);
    const double exact = Solve(sc, Algorithm::kExact);
    const double brute = Solve(sc, Algorithm::kExhaustive);
    ASSERT_TRUE(RelNear(brute, exact, 1e-9)) << "trial " << trial << " n " << n;
    ++count;
  }
  EXPECT_EQ(count, 5000);
}

TEST(Exact, EqualsExhaustiveForEuclideanPursuit) {
  std::mt19937_64 rng(23);
  for (int trial = 0; trial < 1500; ++trial) {
    const std::size_t n = 1 + rng() % 12;
    const Scenario sc = RandomScenario(rng, n);
    ASSERT_TRUE(RelNear(Solve(sc, Algorithm::kExhaustive, Pursuit::kEuclidean),
                        Solve(sc, Algorithm::kExact, Pursuit::kEuclidean), 1e-9))
        << "trial " << trial;
  }
}

TEST(Exact, EqualsExhaustiveWhenEvadersShareCoordinates) {
  // Ties and equal coordinates are where a sloppy dominance test loses states.
  std::mt19937_64 rng(24);
  for (int trial = 0; trial < 1000; ++trial) {
    Scenario sc = RandomScenario(rng, 1 + rng() % 12);
    for (auto& e : sc.evaders) e = {std::round(e.x / 5) * 5, std::round(e.y / 5) * 5};
    sc.pursuer = {std::round(sc.pursuer.x / 5) * 5, std::round(sc.pursuer.y / 5) * 5};
    ASSERT_TRUE(RelNear(Solve(sc, Algorithm::kExhaustive), Solve(sc, Algorithm::kExact), 1e-9));
  }
}

// Best total over a grid of continuous speeds with `steps`+1 points per evader.
double GridBest(const Scenario& sc, int steps, Pursuit p) {
  const std::size_t n = sc.evaders.size();
  std::vector<int> idx(n, 0);
  std::vector<double> speeds(n);
  double best = -1;
  while (true) {
    for (std::size_t i = 0; i < n; ++i) {
      speeds[i] = sc.u_min + (sc.u_max - sc.u_min) * idx[i] / steps;
    }
    best = std::max(best, Total(sc, speeds, p));
    std::size_t i = 0;
    while (i < n && ++idx[i] > steps) idx[i++] = 0;
    if (i == n) break;
  }
  return best;
}

TEST(Exact, ExtremesBeatEveryContinuousSpeedOnAGrid) {
  std::mt19937_64 rng(25);
  for (int trial = 0; trial < 300; ++trial) {
    const std::size_t n = 1 + trial % 3;
    const Scenario sc = RandomScenario(rng, n);
    const double exact = Solve(sc, Algorithm::kExact);
    const double grid = GridBest(sc, n == 3 ? 16 : 40, Pursuit::kManhattan);
    // The grid contains the extremes, so it can only tie EXACT from below.
    ASSERT_LE(grid, exact * (1 + 1e-12)) << "trial " << trial;
    ASSERT_TRUE(RelNear(exact, grid, 1e-9)) << "trial " << trial;
  }
}

TEST(Exact, EuclideanExtremesAlsoBeatTheGridEmpirically) {
  // Not proven (docs/exact.md): recorded here so a counterexample would be noticed.
  std::mt19937_64 rng(26);
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t n = 1 + trial % 3;
    const Scenario sc = RandomScenario(rng, n);
    const double exact = Solve(sc, Algorithm::kExact, Pursuit::kEuclidean);
    ASSERT_LE(GridBest(sc, n == 3 ? 12 : 30, Pursuit::kEuclidean), exact * (1 + 1e-12));
  }
}

// For larger n than a full grid allows: no single evader can improve EXACT's answer by
// moving to any of 33 continuous speeds. For Manhattan this follows from the proof; for
// Euclidean it is the evidence behind "no counterexample found" in docs/exact.md.
TEST(Exact, NoSingleContinuousSpeedChangeImprovesTheAnswer) {
  std::mt19937_64 rng(32);
  for (Pursuit pursuit : {Pursuit::kManhattan, Pursuit::kEuclidean}) {
    for (int trial = 0; trial < 150; ++trial) {
      const Scenario sc = RandomScenario(rng, 4 + trial % 7);
      StrategyOptions opt;
      opt.pursuit = pursuit;
      absl::StatusOr<StrategyResult> r = ComputeStrategy(sc, opt);
      ASSERT_TRUE(r.ok()) << r.status();
      const double best = r->schedule.total_time;
      std::vector<double> speeds = r->speeds;
      for (std::size_t i = 0; i < speeds.size(); ++i) {
        const double keep = speeds[i];
        for (int j = 0; j <= 32; ++j) {
          speeds[i] = sc.u_min + (sc.u_max - sc.u_min) * j / 32;
          ASSERT_LE(Total(sc, speeds, pursuit), best * (1 + 1e-12))
              << PursuitName(pursuit) << " trial " << trial << " evader " << i;
        }
        speeds[i] = keep;
      }
    }
  }
}

TEST(Exact, ReportsProvenOptimalOnlyForManhattan) {
  std::mt19937_64 rng(27);
  const Scenario sc = RandomScenario(rng, 6);
  StrategyOptions opt;
  absl::StatusOr<StrategyResult> m = ComputeStrategy(sc, opt);
  ASSERT_TRUE(m.ok());
  EXPECT_TRUE(m->proven_optimal);
  EXPECT_EQ(m->algorithm_used, Algorithm::kExact);
  EXPECT_GE(m->frontier_max, 1u);
  opt.pursuit = Pursuit::kEuclidean;
  absl::StatusOr<StrategyResult> e = ComputeStrategy(sc, opt);
  ASSERT_TRUE(e.ok());
  EXPECT_FALSE(e->proven_optimal);
  EXPECT_THAT(e->optimality_note, HasSubstr("Manhattan pursuit only"));
}

TEST(Exact, DominatesEveryHeuristicOnLargeInstances) {
  std::mt19937_64 rng(28);
  for (int trial = 0; trial < 20; ++trial) {
    const Scenario sc = RandomScenario(rng, 40 + rng() % 60);
    const double exact = Solve(sc, Algorithm::kExact);
    for (Algorithm a : {Algorithm::kGreedy, Algorithm::kSeqGreC, Algorithm::kRandomSampling}) {
      EXPECT_LE(Solve(sc, a), exact * (1 + 1e-12)) << AlgorithmName(a);
    }
  }
}

// Brute force over all 2^(k+1) extreme assignments after evader k: the states
// (a, b) = (T - P, T + P) and two counts that bracket the sweep's frontier. By the
// dominance lemma the frontier after evader k is the Pareto set of those states; in
// floating point the same state reached along two paths can differ in the last bits, so
//   lower = clusters (within rel 1e-9) of the states no other state beats by more than
//           that tolerance: each is a real trade-off the sweep must keep;
//   upper = the number of such states: the sweep keeps no state that another beats by
//           more than rounding.
struct FrontierBracket {
  std::size_t lower = 0, upper = 0;  // maxima over k
};

FrontierBracket BruteForceFrontier(const Scenario& sc, Pursuit pursuit) {
  struct State {
    double t, p;
  };
  std::vector<State> states{{0.0, sc.pursuer.y}};
  double from_x = sc.pursuer.x;
  FrontierBracket out;
  for (const Point& e : sc.evaders) {
    std::vector<State> next;
    next.reserve(2 * states.size());
    for (const State& s : states) {
      for (double v : {sc.u_min, sc.u_max}) {
        const Stage st = PursuitStage(pursuit, PursuerState{s.t, Point{from_x, s.p}}, e, v);
        next.push_back({s.t + st.duration, st.point.y});
      }
    }
    std::vector<std::pair<double, double>> ab;
    for (const State& s : next) ab.emplace_back(s.t - s.p, s.t + s.p);
    std::sort(ab.begin(), ab.end());
    ab.erase(std::unique(ab.begin(), ab.end()), ab.end());
    const auto tol = [](double x) { return 1e-9 * std::max(1.0, std::abs(x)); };
    std::vector<std::pair<double, double>> kept;  // not beaten by more than rounding
    for (const auto& q : ab) {
      bool beaten = false;
      for (const auto& o : ab) {
        if (o.first >= q.first && o.second >= q.second &&
            (o.first > q.first + tol(q.first) || o.second > q.second + tol(q.second))) {
          beaten = true;
          break;
        }
      }
      if (!beaten) kept.push_back(q);
    }
    std::vector<std::pair<double, double>> clusters;
    for (const auto& q : kept) {
      bool near = false;
      for (const auto& c : clusters) {
        near = near || (std::abs(c.first - q.first) <= tol(q.first) &&
                        std::abs(c.second - q.second) <= tol(q.second));
      }
      if (!near) clusters.push_back(q);
    }
    out.lower = std::max(out.lower, clusters.size());
    out.upper = std::max(out.upper, kept.size());
    states = std::move(next);
    from_x = e.x;
  }
  return out;
}

TEST(Exact, FrontierIsTheParetoSetOfAllExtremeAssignments) {
  std::mt19937_64 rng(29);
  std::size_t trade_offs = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Scenario sc = RandomScenario(rng, 1 + rng() % 10);
    for (Pursuit pursuit : {Pursuit::kManhattan, Pursuit::kEuclidean}) {
      StrategyOptions opt;
      opt.pursuit = pursuit;
      absl::StatusOr<StrategyResult> r = ComputeStrategy(sc, opt);
      ASSERT_TRUE(r.ok()) << r.status();
      const FrontierBracket brute = BruteForceFrontier(sc, pursuit);
      ASSERT_GE(r->frontier_max, brute.lower) << "trial " << trial << " " << PursuitName(pursuit);
      ASSERT_LE(r->frontier_max, brute.upper) << "trial " << trial << " " << PursuitName(pursuit);
      trade_offs += brute.lower > 1;
    }
  }
  // Both kinds of instance occur: a single dominating state and real trade-offs.
  EXPECT_GT(trade_offs, 30u);
}

TEST(Exact, LargeRandomInstancesFinishOrReportOverflow) {
  // Records the largest frontier on n = 100 (docs/exact.md quotes it; not asserted: the
  // frontier has no proven bound). Exponential growth may overflow double: OutOfRange.
  std::mt19937_64 rng(29);
  std::size_t largest = 0;
  int finished = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Scenario sc = RandomScenario(rng, 100);
    StrategyOptions opt;
    absl::StatusOr<StrategyResult> r = ComputeStrategy(sc, opt);
    if (!r.ok()) {
      ASSERT_EQ(r.status().code(), absl::StatusCode::kOutOfRange) << r.status();
      continue;
    }
    largest = std::max(largest, r->frontier_max);
    ++finished;
  }
  std::printf("EXACT on %d finite instances of n=100: largest frontier %zu\n", finished, largest);
  EXPECT_GE(finished, 150);
}

TEST(Exact, OverflowNamesTheEvader) {
  // Cooperation makes the total grow geometrically: evaders alternately far above and far
  // below drive the pursuer up and down; with u close to 1 this passes 1e308 quickly.
  Scenario sc;
  sc.pursuer = {0, 0};
  sc.u_min = 0.01;
  sc.u_max = 0.999;
  for (int i = 0; i < 4000; ++i)
    sc.evaders.push_back({(i % 2) ? 1.0 : -1.0, (i % 2) ? 100.0 : -100.0});
  StrategyOptions opt;
  absl::StatusOr<StrategyResult> r = ComputeStrategy(sc, opt);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.status(), StatusIs(absl::StatusCode::kOutOfRange,
                                   HasSubstr("exceeds the range of double at evader")));
}

TEST(Exact, RunsOnAHundredThousandEvaders) {
  std::mt19937_64 rng(30);
  Scenario sc = RandomScenario(rng, 100000, 1.0);
  sc.u_min = 0.001;  // slow growth keeps the total finite
  sc.u_max = 0.002;
  StrategyOptions opt;
  absl::StatusOr<StrategyResult> r = ComputeStrategy(sc, opt);
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->speeds.size(), 100000u);
  EXPECT_TRUE(std::isfinite(r->schedule.total_time));
  EXPECT_GE(r->schedule.total_time, Solve(sc, Algorithm::kGreedy) * (1 - 1e-12));
}

}  // namespace
}  // namespace evasion
