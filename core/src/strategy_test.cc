// SPDX-License-Identifier: Apache-2.0
// GREEDY against the paper's closed-form thresholds, SEQ_GREC's pair decisions,
// RANDOM_SAMPLING's sample count and reproducibility, limits, interrupts and bad input.
#include "evasion/strategy.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "internal/test_util.h"

namespace evasion {
namespace {

StrategyResult Solve(const Scenario& sc, Algorithm a, StrategyOptions opt = {}) {
  opt.algorithm = a;
  absl::StatusOr<StrategyResult> r = ComputeStrategy(sc, opt);
  EXPECT_TRUE(r.ok()) << r.status();
  return r.ok() ? *r : StrategyResult{};
}

double V(const Scenario& sc) { return (sc.u_min + sc.u_max) / (2 + sc.u_min - sc.u_max); }

TEST(Greedy, SingleEvaderFollowsTheTheorem) {
  // Theorem "Single evader optimal strategy": u_min iff y1 < Y - Δx V.
  std::mt19937_64 rng(31);
  int checked = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const Scenario sc = RandomScenario(rng, 1);
    const double dx = std::abs(sc.pursuer.x - sc.evaders[0].x);
    const double threshold = sc.pursuer.y - dx * V(sc);
    if (std::abs(sc.evaders[0].y - threshold) < 1e-9) continue;  // measure-zero tie
    const double expected = sc.evaders[0].y < threshold ? sc.u_min : sc.u_max;
    const StrategyResult g = Solve(sc, Algorithm::kGreedy);
    ASSERT_EQ(g.speeds[0], expected) << trial;
    // For one evader greedy is optimal.
    ASSERT_TRUE(
        RelNear(Solve(sc, Algorithm::kExact).schedule.total_time, g.schedule.total_time, 1e-12));
    ++checked;
  }
  EXPECT_GT(checked, 19900);
}

TEST(Greedy, EveryEvaderFollowsTheKthEvaderLemma) {
  // Lemma "Evader k's greedy strategy" (and "E_2's greedy strategy" for k = 2):
  // u_max iff y_k >= y_k-1 - Δx V + (v_k-1 - V) sum_{i<k} T_i.
  std::mt19937_64 rng(32);
  int checked = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const Scenario sc = RandomScenario(rng, 10);
    const StrategyResult g = Solve(sc, Algorithm::kGreedy);
    const auto& in = g.schedule.intercepts;
    for (std::size_t k = 1; k < in.size(); ++k) {
      const double dx = std::abs(sc.evaders[k - 1].x - sc.evaders[k].x);
      const double threshold =
          sc.evaders[k - 1].y - dx * V(sc) + (g.speeds[k - 1] - V(sc)) * in[k - 1].time;
      if (std::abs(sc.evaders[k].y - threshold) < 1e-7 * std::max(1.0, in[k - 1].time)) continue;
      const double expected = sc.evaders[k].y >= threshold ? sc.u_max : sc.u_min;
      ASSERT_EQ(g.speeds[k], expected) << "trial " << trial << " k " << k;
      ++checked;
    }
  }
  EXPECT_GT(checked, 26000);
}

TEST(Greedy, MaximisesEachOwnStageOverContinuousSpeeds) {
  std::mt19937_64 rng(33);
  for (int trial = 0; trial < 500; ++trial) {
    const Scenario sc = RandomScenario(rng, 6);
    const StrategyResult g = Solve(sc, Algorithm::kGreedy);
    PursuerState state{0.0, sc.pursuer};
    for (std::size_t k = 0; k < sc.evaders.size(); ++k) {
      const double own = ManhattanStage(state, sc.evaders[k], g.speeds[k]).duration;
      for (int i = 0; i <= 50; ++i) {
        const double v = sc.u_min + (sc.u_max - sc.u_min) * i / 50;
        ASSERT_LE(ManhattanStage(state, sc.evaders[k], v).duration, own * (1 + 1e-12) + 1e-12);
      }
      state = PursuerState{g.schedule.intercepts[k].time, g.schedule.intercepts[k].point};
    }
  }
}

TEST(SeqGreC, TwoEvadersPickTheBestOfGreedyAndBothCooperations) {
  std::mt19937_64 rng(34);
  for (int trial = 0; trial < 5000; ++trial) {
    const Scenario sc = RandomScenario(rng, 2);
    const StrategyResult g = Solve(sc, Algorithm::kGreedy);
    const StrategyResult s = Solve(sc, Algorithm::kSeqGreC);
    auto total = [&](double a, double b) {
      return Evaluate(sc.pursuer, sc.evaders, std::vector<double>{a, b}, Pursuit::kManhattan)
          ->total_time;
    };
    const double best =
        std::max({g.schedule.total_time, total(sc.u_min, sc.u_max), total(sc.u_max, sc.u_min)});
    ASSERT_TRUE(RelNear(best, s.schedule.total_time, 1e-12)) << trial;
    ASSERT_GE(s.schedule.total_time, g.schedule.total_time * (1 - 1e-12));
    ASSERT_LE(s.passes, 2);
  }
}

TEST(SeqGreC, OneEvaderIsGreedy) {
  std::mt19937_64 rng(35);
  const Scenario sc = RandomScenario(rng, 1);
  EXPECT_EQ(Solve(sc, Algorithm::kSeqGreC).speeds, Solve(sc, Algorithm::kGreedy).speeds);
}

TEST(SeqGreC, PassLimitIsRespected) {
  std::mt19937_64 rng(36);
  StrategyOptions opt;
  opt.seq_grec_max_passes = 1;
  for (int trial = 0; trial < 200; ++trial) {
    EXPECT_LE(Solve(RandomScenario(rng, 30), Algorithm::kSeqGreC, opt).passes, 1);
  }
}

TEST(RandomSampling, SampleCountIsTheCeilingOfTheFormula) {
  EXPECT_EQ(RandomSampleCount(10, 0.1), 300u);   // 10*10*ln(20) = 299.57
  EXPECT_EQ(RandomSampleCount(1, 0.5), 14u);     // 10*ln(4) = 13.86
  EXPECT_EQ(RandomSampleCount(50, 0.1), 1498u);  // 500*ln(20) = 1497.87
  std::mt19937_64 rng(37);
  const Scenario sc = RandomScenario(rng, 10);
  EXPECT_EQ(Solve(sc, Algorithm::kRandomSampling).samples, 300u);
}

TEST(RandomSampling, IsReproducibleForASeed) {
  std::mt19937_64 rng(38);
  const Scenario sc = RandomScenario(rng, 40);
  StrategyOptions a;
  a.seed = 7;
  StrategyOptions b = a;
  const StrategyResult r1 = Solve(sc, Algorithm::kRandomSampling, a);
  const StrategyResult r2 = Solve(sc, Algorithm::kRandomSampling, b);
  EXPECT_EQ(r1.speeds, r2.speeds);
  EXPECT_EQ(r1.schedule.total_time, r2.schedule.total_time);
  // Different seeds explore different samples; over several seeds the answers differ.
  int differing = 0;
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    StrategyOptions c;
    c.seed = seed;
    differing += Solve(sc, Algorithm::kRandomSampling, c).speeds != r1.speeds;
  }
  EXPECT_GE(differing, 5);
}

TEST(RandomSampling, FindsTheOptimumWhenSamplesOutnumberAssignments) {
  // n = 4: 16 assignments and 120 samples; missing the optimum has probability < 0.05.
  std::mt19937_64 rng(39);
  int found = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const Scenario sc = RandomScenario(rng, 4);
    StrategyOptions opt;
    opt.seed = trial;
    found += RelNear(Solve(sc, Algorithm::kExact).schedule.total_time,
                     Solve(sc, Algorithm::kRandomSampling, opt).schedule.total_time, 1e-12)
                 ? 1
                 : 0;
  }
  EXPECT_GE(found, 95);
}

TEST(ComputeStrategy, RefusesExhaustiveAboveTheLimit) {
  std::mt19937_64 rng(40);
  StrategyOptions opt;
  opt.algorithm = Algorithm::kExhaustive;
  EXPECT_THAT(ComputeStrategy(RandomScenario(rng, 25), opt).status(),
              StatusIs(absl::StatusCode::kResourceExhausted,
                       HasSubstr("evaders: 25 exceeds the limit of 24 for EXHAUSTIVE")));
  opt.max_exhaustive_n = 10;
  EXPECT_THAT(
      ComputeStrategy(RandomScenario(rng, 11), opt).status(),
      StatusIs(absl::StatusCode::kResourceExhausted, HasSubstr("limit of 10 for EXHAUSTIVE")));
}

TEST(ComputeStrategy, RefusesSamplingAboveTheWorkLimit) {
  std::mt19937_64 rng(41);
  StrategyOptions opt;
  opt.algorithm = Algorithm::kRandomSampling;
  opt.max_sampling_work = 1000;
  EXPECT_THAT(ComputeStrategy(RandomScenario(rng, 20), opt).status(),
              StatusIs(absl::StatusCode::kResourceExhausted, HasSubstr("over the limit of 1000")));
}

TEST(ComputeStrategy, RejectsDeltaOutsideTheOpenUnitInterval) {
  std::mt19937_64 rng(42);
  for (double delta : {0.0, 1.0, -0.5, 2.0}) {
    StrategyOptions opt;
    opt.algorithm = Algorithm::kRandomSampling;
    opt.delta = delta;
    EXPECT_THAT(ComputeStrategy(RandomScenario(rng, 3), opt).status(),
                StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("delta must be in (0, 1)")));
  }
  // NaN gets the finiteness message the service always gave (one check now, here).
  StrategyOptions opt;
  opt.delta = NAN;
  EXPECT_THAT(
      ComputeStrategy(RandomScenario(rng, 3), opt).status(),
      StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("delta must be finite (got nan)")));
}

// Found by the api robustness test: delta = 5e-324 made 2/delta overflow and the sample
// count an undefined float-to-integer conversion (0 samples, then no speeds at all).
TEST(ComputeStrategy, ATinyDeltaIsOverTheSamplingLimitNotUndefined) {
  EXPECT_EQ(RandomSampleCount(2, 5e-324), std::numeric_limits<uint64_t>::max());
  EXPECT_EQ(RandomSampleCount(2, 1e-300), static_cast<uint64_t>(std::ceil(20 * std::log(2e300))));
  std::mt19937_64 rng(44);
  StrategyOptions opt;
  opt.algorithm = Algorithm::kRandomSampling;
  opt.delta = 5e-324;
  EXPECT_THAT(ComputeStrategy(RandomScenario(rng, 2), opt).status(),
              StatusIs(absl::StatusCode::kResourceExhausted, HasSubstr("over the limit of")));
}

TEST(ComputeStrategy, RejectsAnInvalidScenarioForEveryAlgorithm) {
  Scenario sc{{0, 0}, {{1, 1}, {2, NAN}}, 0.2, 0.5};
  for (Algorithm a : {Algorithm::kExact, Algorithm::kSeqGreC, Algorithm::kGreedy,
                      Algorithm::kRandomSampling, Algorithm::kExhaustive}) {
    StrategyOptions opt;
    opt.algorithm = a;
    EXPECT_THAT(
        ComputeStrategy(sc, opt).status(),
        StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("evaders[1].y must be finite")));
  }
}

TEST(ComputeStrategy, StopsWhenInterrupted) {
  std::mt19937_64 rng(43);
  const Scenario sc = RandomScenario(rng, 22);
  int polls = 0;
  StrategyOptions opt;
  opt.algorithm = Algorithm::kExhaustive;
  opt.interrupt = [&polls]() {
    return ++polls >= 3 ? absl::CancelledError("client cancelled") : absl::OkStatus();
  };
  EXPECT_THAT(ComputeStrategy(sc, opt).status(),
              StatusIs(absl::StatusCode::kCancelled, HasSubstr("client cancelled")));
  EXPECT_EQ(polls, 3);
  opt.algorithm = Algorithm::kRandomSampling;
  polls = 0;
  opt.interrupt = [&polls]() {
    return ++polls >= 2 ? absl::DeadlineExceededError("deadline") : absl::OkStatus();
  };
  EXPECT_THAT(ComputeStrategy(RandomScenario(rng, 500), opt).status(),
              StatusIs(absl::StatusCode::kDeadlineExceeded, HasSubstr("deadline")));
}

TEST(ComputeStrategy, ScheduleMatchesEvaluateOfTheSpeeds) {
  std::mt19937_64 rng(44);
  for (Algorithm a : {Algorithm::kExact, Algorithm::kSeqGreC, Algorithm::kGreedy,
                      Algorithm::kRandomSampling, Algorithm::kExhaustive}) {
    const Scenario sc = RandomScenario(rng, 12);
    const StrategyResult r = Solve(sc, a);
    ASSERT_EQ(r.speeds.size(), 12u);
    for (double v : r.speeds) ASSERT_TRUE(v == sc.u_min || v == sc.u_max);
    absl::StatusOr<Schedule> s = Evaluate(sc.pursuer, sc.evaders, r.speeds, Pursuit::kManhattan);
    ASSERT_TRUE(s.ok());
    EXPECT_EQ(s->total_time, r.schedule.total_time) << AlgorithmName(a);
    EXPECT_EQ(r.algorithm_used, a);
  }
}

}  // namespace
}  // namespace evasion
