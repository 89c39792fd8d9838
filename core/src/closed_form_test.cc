// SPDX-License-Identifier: Apache-2.0
// The paper's closed forms (evasion/closed_form.h) against exact stage-by-stage
// evaluation (evasion/model.h). Every loop is seeded; counts are printed so that
// docs/paper-notes.md can quote them. Cases within kMargin of a decision boundary (where
// rounding, not the formula, decides) are excluded and counted.
#include "evasion/closed_form.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <tuple>
#include <vector>

#include "evasion/model.h"
#include "evasion/strategy.h"
#include "internal/test_util.h"

namespace evasion::paper {
namespace {

using evasion::testing::RandomScenario;
using evasion::testing::RelNear;
using evasion::testing::Uniform;

// Relative distance from a decision boundary below which a case is not scored.
constexpr double kMargin = 1e-9;

double Scale(const Scenario& sc) {
  double s = 1.0 + std::abs(sc.pursuer.x) + std::abs(sc.pursuer.y);
  for (const Point& e : sc.evaders) s = std::max(s, 1.0 + std::abs(e.x) + std::abs(e.y));
  return s;
}

PursuerState StepM(const PursuerState& from, Point e, double v) {
  const Stage s = ManhattanStage(from, e, v);
  return {from.time + s.duration, s.point};
}

// ---------------------------------------------------------------------------------------
// Intercept-time lemmas.

TEST(InterceptTimeLemma, SingleEvaderMatchesManhattanStage) {
  std::mt19937_64 rng(101);
  for (int i = 0; i < 20000; ++i) {
    const Scenario sc = RandomScenario(rng, 1);
    const double v = Uniform(rng, sc.u_min, sc.u_max);
    const double expected = ManhattanStage({0.0, sc.pursuer}, sc.evaders[0], v).duration;
    ASSERT_TRUE(RelNear(expected, InterceptTimeE1(sc.pursuer, sc.evaders[0], v), 1e-12))
        << "case " << i;
  }
}

TEST(InterceptTimeLemma, SecondEvaderMatchesEvaluate) {
  std::mt19937_64 rng(102);
  for (int i = 0; i < 20000; ++i) {
    const Scenario sc = RandomScenario(rng, 2);
    const std::vector<double> v = {Uniform(rng, sc.u_min, sc.u_max),
                                   Uniform(rng, sc.u_min, sc.u_max)};
    auto schedule = Evaluate(sc.pursuer, sc.evaders, v, Pursuit::kManhattan);
    ASSERT_TRUE(schedule.ok()) << schedule.status();
    const double t1 = InterceptTimeE1(sc.pursuer, sc.evaders[0], v[0]);
    ASSERT_TRUE(RelNear(schedule->intercepts[0].stage_time, t1, 1e-12)) << "case " << i;
    const double t2 = InterceptTimeE2(sc.evaders[0], sc.evaders[1], v[0], v[1], t1);
    ASSERT_TRUE(RelNear(schedule->intercepts[1].stage_time, t2, 1e-11)) << "case " << i;
    // The condition (eq:2evader-condition) is the "above" branch of the evaluation.
    const bool cond = TwoEvaderCondition(sc.evaders[0], sc.evaders[1], v[0], v[1], t1);
    const Intercept& c1 = schedule->intercepts[0];
    const double gap = sc.evaders[1].y +
                       v[1] * (c1.time + std::abs(sc.evaders[0].x - sc.evaders[1].x)) - c1.point.y;
    if (std::abs(gap) > 1e-9 * Scale(sc)) {
      ASSERT_EQ(cond, schedule->intercepts[1].above) << "case " << i;
    }
  }
}

TEST(InterceptTimeLemma, KthEvaderMatchesEvaluateForEveryStage) {
  std::mt19937_64 rng(103);
  int stages = 0;
  for (int i = 0; i < 4000; ++i) {
    const std::size_t n = 1 + rng() % 10;
    const Scenario sc = RandomScenario(rng, n);
    std::vector<double> v(n);
    for (double& s : v)
      s = (rng() % 3 == 0) ? Uniform(rng, sc.u_min, sc.u_max) : (rng() % 2 ? sc.u_max : sc.u_min);
    auto schedule = Evaluate(sc.pursuer, sc.evaders, v, Pursuit::kManhattan);
    ASSERT_TRUE(schedule.ok()) << schedule.status();
    // k = 1 is the lemma with E_0 := (X, Y), v_0 := 0, elapsed 0.
    Point prev = sc.pursuer;
    double v_prev = 0.0;
    double elapsed = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      const double tk = InterceptTimeEk(prev, sc.evaders[k], v_prev, v[k], elapsed);
      // The closed form subtracts sums of order T (which grows geometrically), so the
      // absolute error is relative to the elapsed time, not to the stage time.
      const double tol = 1e-12 * std::max({1.0, elapsed, Scale(sc)});
      ASSERT_NEAR(schedule->intercepts[k].stage_time, tk, tol) << "case " << i << " k " << k;
      elapsed = schedule->intercepts[k].time;  // the exact sum, so errors do not compound
      prev = sc.evaders[k];
      v_prev = v[k];
      ++stages;
    }
  }
  std::printf("[ counts ] Lemma 'Time to intercept E_k': %d stages in 4000 instances agree\n",
              stages);
}

// ---------------------------------------------------------------------------------------
// Greedy thresholds against the best own-stage choice.

TEST(GreedyLemma, SingleEvaderThresholdIsTheBestSpeedOverTheWholeInterval) {
  std::mt19937_64 rng(201);
  int scored = 0, skipped = 0;
  for (int i = 0; i < 20000; ++i) {
    const Scenario sc = RandomScenario(rng, 1);
    const Point e = sc.evaders[0];
    const PursuerState start{0.0, sc.pursuer};
    const double t_min = ManhattanStage(start, e, sc.u_min).duration;
    const double t_max = ManhattanStage(start, e, sc.u_max).duration;
    if (std::abs(t_min - t_max) < kMargin * Scale(sc)) {
      ++skipped;
      continue;
    }
    ++scored;
    const double best = t_max > t_min ? sc.u_max : sc.u_min;
    ASSERT_EQ(SingleEvaderOptimalSpeed(sc.pursuer, e, sc.u_min, sc.u_max), best) << i;
    // Theorem: optimal over [u_min, u_max], not only over the extremes.
    const double t_best = std::max(t_min, t_max);
    for (int j = 0; j <= 64; ++j) {
      const double v = sc.u_min + (sc.u_max - sc.u_min) * j / 64.0;
      ASSERT_LE(ManhattanStage(start, e, v).duration, t_best * (1 + 1e-12)) << i;
    }
  }
  std::printf("[ counts ] Theorem 'Single evader optimal strategy': %d/%d agree (%d skipped)\n",
              scored, scored, skipped);
  EXPECT_GT(scored, 19000);
}

TEST(GreedyLemma, SecondEvaderThresholdMatchesBestOwnStage) {
  std::mt19937_64 rng(202);
  int scored = 0, skipped = 0, umax_count = 0;
  for (int i = 0; i < 20000; ++i) {
    const Scenario sc = RandomScenario(rng, 2);
    const double v1g = SingleEvaderOptimalSpeed(sc.pursuer, sc.evaders[0], sc.u_min, sc.u_max);
    const PursuerState s1 = StepM({0.0, sc.pursuer}, sc.evaders[0], v1g);
    const double t_min = ManhattanStage(s1, sc.evaders[1], sc.u_min).duration;
    const double t_max = ManhattanStage(s1, sc.evaders[1], sc.u_max).duration;
    if (std::abs(t_min - t_max) < kMargin * std::max(Scale(sc), s1.time)) {
      ++skipped;
      continue;
    }
    ++scored;
    const double best = t_max > t_min ? sc.u_max : sc.u_min;
    umax_count += best == sc.u_max;
    ASSERT_EQ(E2GreedySpeed(sc.evaders[0], sc.evaders[1], v1g, s1.time, sc.u_min, sc.u_max), best)
        << "case " << i;
  }
  std::printf("[ counts ] Lemma \"E_2's greedy strategy\": %d/%d agree (%d u_max, %d skipped)\n",
              scored, scored, umax_count, skipped);
  EXPECT_GT(scored, 19000);
}

// The lemma is stated for a greedy prefix; the threshold holds for any prefix speeds.
TEST(GreedyLemma, KthEvaderThresholdMatchesBestOwnStageForAnyPrefix) {
  std::mt19937_64 rng(203);
  int scored = 0, skipped = 0;
  for (int i = 0; i < 5000; ++i) {
    const std::size_t n = 2 + rng() % 10;
    const Scenario sc = RandomScenario(rng, n);
    const bool greedy_prefix = i % 2 == 0;
    PursuerState state{0.0, sc.pursuer};
    Point prev = sc.pursuer;
    double v_prev = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      const Point e = sc.evaders[k];
      const double t_min = ManhattanStage(state, e, sc.u_min).duration;
      const double t_max = ManhattanStage(state, e, sc.u_max).duration;
      const double formula = KEvaderGreedySpeed(prev, e, v_prev, state.time, sc.u_min, sc.u_max);
      if (std::abs(t_min - t_max) < kMargin * std::max(Scale(sc), state.time)) {
        ++skipped;
      } else {
        ++scored;
        ASSERT_EQ(formula, t_max > t_min ? sc.u_max : sc.u_min) << "case " << i << " k " << k;
      }
      const double v = greedy_prefix ? formula : (rng() % 2 ? sc.u_max : sc.u_min);
      state = StepM(state, e, v);
      prev = e;
      v_prev = v;
    }
  }
  std::printf("[ counts ] Lemma \"Evader k's greedy strategy\": %d/%d stages agree (%d skipped)\n",
              scored, scored, skipped);
  EXPECT_GT(scored, 20000);
}

// ---------------------------------------------------------------------------------------
// Cooperation conditions against exact evaluation of the pair.

// Outcome of exact evaluation of T_{k-1} + T_k from `state`:
//  - `eval`: the decision rule of SEQ_GREC (core/src/seq_grec.cc): case 1 (u_min, u_max)
//    or case 2 (u_max, u_min) if it is not the greedy pair and strictly beats it;
//  - `optimum`: the best of the 4 extreme pairs, labelled kNone when the greedy pair is
//    optimal, kCase1/kCase2 for those pairs, kOther for (u_min,u_min)/(u_max,u_max) when
//    they are strictly better than the greedy pair.
enum class Optimum { kNone, kCase1, kCase2, kOther };
constexpr std::array<const char*, 4> kOptimumNames = {"none", "case1", "case2", "other"};

struct PairOutcome {
  Cooperation eval = Cooperation::kNone;
  Optimum optimum = Optimum::kNone;
  // True when a deciding difference is neither a tie (|diff| <= kTie * scale: structural,
  // e.g. two captures above give the same total whatever v_{k-1}) nor clear
  // (|diff| > kMargin * scale). Such cases are not scored.
  bool ambiguous = false;
  // A cooperative candidate ties the greedy pair within rounding (structural: e.g. both
  // captures above give the same total whatever v_{k-1}).
  bool cooperative_tie = false;
};

constexpr double kTie = 1e-12;

// Three-way comparison with the tie band; flags the ambiguous band.
class Judge {
 public:
  explicit Judge(double scale) : scale_(scale) {}
  int Compare(double a, double b) {
    const double d = std::abs(a - b);
    if (d <= kTie * scale_) return 0;
    if (d <= kMargin * scale_) ambiguous_ = true;
    return a > b ? 1 : -1;
  }
  bool ambiguous() const { return ambiguous_; }

 private:
  double scale_;
  bool ambiguous_ = false;
};

PairOutcome EvaluatePair(const PursuerState& state, Point a, Point b, double u_min, double u_max,
                         double scale) {
  const double speeds[2] = {u_min, u_max};
  double total[2][2];
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      total[i][j] = StepM(StepM(state, a, speeds[i]), b, speeds[j]).time - state.time;
    }
  }
  Judge judge(scale);
  // Greedy E_{k-1} (ties to u_max, as the lemma), then E_k's greedy response.
  const int gi = judge.Compare(ManhattanStage(state, a, u_max).duration,
                               ManhattanStage(state, a, u_min).duration) >= 0;
  const int gj = judge.Compare(total[gi][1], total[gi][0]) >= 0;
  const double greedy = total[gi][gj];

  PairOutcome out;
  double best = greedy;
  if (!(gi == 0 && gj == 1)) {
    const int cmp = judge.Compare(total[0][1], best);
    out.cooperative_tie = cmp == 0;
    if (cmp > 0) {
      best = total[0][1];
      out.eval = Cooperation::kCase1;
    }
  }
  if (!(gi == 1 && gj == 0)) {
    const int cmp = judge.Compare(total[1][0], best);
    out.cooperative_tie = out.cooperative_tie || cmp == 0;
    if (cmp > 0) out.eval = Cooperation::kCase2;
  }

  int bi = gi, bj = gj;
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      if (judge.Compare(total[i][j], total[bi][bj]) > 0) bi = i, bj = j;
    }
  }
  if (bi == gi && bj == gj) {
    out.optimum = Optimum::kNone;
  } else if (bi == 0 && bj == 1) {
    out.optimum = Optimum::kCase1;
  } else if (bi == 1 && bj == 0) {
    out.optimum = Optimum::kCase2;
  } else {
    out.optimum = Optimum::kOther;
  }
  out.ambiguous = judge.ambiguous();
  return out;
}

// Confusion counts: rows = closed form (none, case1, case2), columns = reference.
struct Confusion {
  int eval[3][3] = {};
  int optimum[3][4] = {};
  int scored = 0;
  int skipped = 0;

  void Add(Cooperation formula, const PairOutcome& ref) {
    ++scored;
    ++eval[static_cast<int>(formula)][static_cast<int>(ref.eval)];
    ++optimum[static_cast<int>(formula)][static_cast<int>(ref.optimum)];
  }
  int EvalAgree() const { return eval[0][0] + eval[1][1] + eval[2][2]; }
  int OptimumAgree() const { return optimum[0][0] + optimum[1][1] + optimum[2][2]; }
  void Print(const char* title) const {
    std::printf("[ counts ] %s: %d scored, %d skipped (boundary)\n", title, scored, skipped);
    std::printf("[ counts ]   vs evaluation: %d agree, %d disagree\n", EvalAgree(),
                scored - EvalAgree());
    for (int f = 0; f < 3; ++f) {
      std::printf("[ counts ]     formula %-18s -> eval none %6d case1 %6d case2 %6d\n",
                  CooperationName(static_cast<Cooperation>(f)), eval[f][0], eval[f][1], eval[f][2]);
    }
    std::printf("[ counts ]   vs optimum of the 4 pairs: %d agree, %d disagree\n", OptimumAgree(),
                scored - OptimumAgree());
    for (int f = 0; f < 3; ++f) {
      std::printf("[ counts ]     formula %-18s ->", CooperationName(static_cast<Cooperation>(f)));
      for (int o = 0; o < 4; ++o) std::printf(" %s %6d", kOptimumNames[o], optimum[f][o]);
      std::printf("\n");
    }
  }
};

// Pair instance: a random scenario with its prefix (E_1..E_{k-2}) assigned `prefix_speeds`.
struct PairCase {
  PairPrefix prefix;
  PursuerState state;  // after E_{k-2}
  Point a, b;          // E_{k-1}, E_k
  double scale = 1.0;
};

PairCase MakePairCase(const Scenario& sc, const std::vector<double>& speeds, std::size_t k) {
  // k is 1-based index of the pair's second member (2 <= k <= n).
  PairCase pc;
  pc.state = {0.0, sc.pursuer};
  pc.prefix.prev = sc.pursuer;
  for (std::size_t i = 0; i + 2 < k; ++i) {
    pc.state = StepM(pc.state, sc.evaders[i], speeds[i]);
    pc.prefix = {sc.evaders[i], speeds[i], pc.state.time};
  }
  pc.a = sc.evaders[k - 2];
  pc.b = sc.evaders[k - 1];
  pc.scale = std::max(Scale(sc), pc.state.time);
  return pc;
}

// A random scenario whose first evader is placed in the cooperation band
// u_min Δx <= Y - y_1 <= u_max Δx with probability 1/2 (uniform boxes rarely hit it).
Scenario TwoEvaderScenario(std::mt19937_64& rng) {
  Scenario sc = RandomScenario(rng, 2);
  if (rng() % 2) {
    const double dx = std::abs(sc.pursuer.x - sc.evaders[0].x);
    sc.evaders[0].y = sc.pursuer.y - dx * Uniform(rng, sc.u_min, sc.u_max);
  }
  return sc;
}

TEST(TwoEvaderCooperation, AgreesWithExactPairEvaluation) {
  std::mt19937_64 rng(301);
  Confusion c;
  for (int i = 0; i < 40000; ++i) {
    const Scenario sc = TwoEvaderScenario(rng);
    const CooperationCheck check =
        TwoEvaderCooperation(sc.pursuer, sc.evaders[0], sc.evaders[1], sc.u_min, sc.u_max);
    const PairOutcome ref = EvaluatePair({0.0, sc.pursuer}, sc.evaders[0], sc.evaders[1], sc.u_min,
                                         sc.u_max, Scale(sc));
    if (check.slack < kMargin * Scale(sc) || ref.ambiguous) {
      ++c.skipped;
      continue;
    }
    c.Add(check.decision, ref);
    ASSERT_EQ(check.decision, ref.eval)
        << "case " << i << ": pursuer (" << sc.pursuer.x << "," << sc.pursuer.y << ") e1 ("
        << sc.evaders[0].x << "," << sc.evaders[0].y << ") e2 (" << sc.evaders[1].x << ","
        << sc.evaders[1].y << ") u " << sc.u_min << " " << sc.u_max;
  }
  c.Print("Lemma 'Conditions on cooperation' (2 evaders, seed 301)");
  // Both cases must actually occur, or the agreement says nothing.
  EXPECT_GT(c.eval[1][1], 1000);
  EXPECT_GT(c.eval[2][2], 100);
  EXPECT_GT(c.scored, 39000);
}

// Places E_{k-1} in its cooperation band, P - u_max (t + Δx) <= y_{k-1} <= P - u_min (t + Δx)
// (P, t: pursuer height and time after E_{k-2}), with probability 1/2.
void MaybePlaceInBand(std::mt19937_64& rng, PairCase& pc, const Scenario& sc) {
  if (rng() % 2) return;
  const double dx = std::abs(pc.state.position.x - pc.a.x);
  pc.a.y = pc.state.position.y - (pc.state.time + dx) * Uniform(rng, sc.u_min, sc.u_max);
}

TEST(KEvaderCooperation, CorrectedReducesToTheTwoEvaderLemma) {
  std::mt19937_64 rng(401);
  int compared = 0;
  for (int i = 0; i < 20000; ++i) {
    const Scenario sc = TwoEvaderScenario(rng);
    const CooperationCheck two =
        TwoEvaderCooperation(sc.pursuer, sc.evaders[0], sc.evaders[1], sc.u_min, sc.u_max);
    const CooperationCheck k2 = KEvaderCooperationCorrected({sc.pursuer, 0.0, 0.0}, sc.evaders[0],
                                                            sc.evaders[1], sc.u_min, sc.u_max);
    if (std::min(two.slack, k2.slack) < kMargin * Scale(sc)) continue;
    ++compared;
    ASSERT_EQ(two.decision, k2.decision) << "case " << i;
  }
  EXPECT_GT(compared, 19000);
}

// Runs the n-evader lemma (printed or corrected) on pairs (E_{k-1}, E_k) of random
// instances whose prefix E_1..E_{k-2} has the speeds SEQ_GREC assigns (v_{(k-2)a}^*).
Confusion RunKEvader(uint64_t seed, int instances, bool corrected, bool smallest_report) {
  std::mt19937_64 rng(seed);
  Confusion c;
  double smallest = std::numeric_limits<double>::infinity();
  for (int i = 0; i < instances; ++i) {
    const std::size_t n = 3 + rng() % 8;
    const Scenario sc = RandomScenario(rng, n);
    StrategyOptions opt;
    opt.algorithm = Algorithm::kSeqGreC;
    absl::StatusOr<StrategyResult> seq = ComputeStrategy(sc, opt);
    if (!seq.ok()) {
      ADD_FAILURE() << seq.status();
      return c;
    }
    const std::size_t k = 3 + rng() % (n - 2);  // 3..n: a real prefix of k-2 >= 1 evaders
    PairCase pc = MakePairCase(sc, seq->speeds, k);
    MaybePlaceInBand(rng, pc, sc);
    const CooperationCheck check =
        corrected ? KEvaderCooperationCorrected(pc.prefix, pc.a, pc.b, sc.u_min, sc.u_max)
                  : KEvaderCooperationPrinted(pc.prefix, pc.a, pc.b, sc.u_min, sc.u_max);
    const PairOutcome ref = EvaluatePair(pc.state, pc.a, pc.b, sc.u_min, sc.u_max, pc.scale);
    if (check.slack < kMargin * pc.scale || ref.ambiguous) {
      ++c.skipped;
      continue;
    }
    c.Add(check.decision, ref);
    if (smallest_report && check.decision != ref.eval) {
      // Report the disagreement with the smallest prefix time (easiest to check by hand).
      if (pc.state.time < smallest) {
        smallest = pc.state.time;
        std::printf(
            "[ example ] k=%zu u=[%.4g,%.4g] prev=(%.6g,%.6g) v_prev=%.4g S'=%.6g "
            "E_k-1=(%.6g,%.6g) E_k=(%.6g,%.6g): formula %s, evaluation %s\n",
            k, sc.u_min, sc.u_max, pc.prefix.prev.x, pc.prefix.prev.y, pc.prefix.v_prev,
            pc.prefix.elapsed, pc.a.x, pc.a.y, pc.b.x, pc.b.y, CooperationName(check.decision),
            CooperationName(ref.eval));
      }
    }
  }
  return c;
}

TEST(KEvaderCooperation, PrintedConditionsDisagreeWithExactPairEvaluation) {
  const Confusion c = RunKEvader(402, 20000, /*corrected=*/false, /*smallest_report=*/true);
  c.Print("Lemma 'Cooperation conditions for E_k-1' AS PRINTED (seed 402)");
  const double rate = 1.0 - static_cast<double>(c.EvalAgree()) / c.scored;
  std::printf("[ counts ]   printed disagreement rate %.4f\n", rate);
  EXPECT_GT(c.scored, 19000);
  EXPECT_GT(rate, 0.05);  // measured well above this; the printed form is wrong
}

TEST(KEvaderCooperation, CorrectedConditionsAgreeWithExactPairEvaluation) {
  const Confusion c = RunKEvader(403, 20000, /*corrected=*/true, /*smallest_report=*/true);
  c.Print("Lemma 'Cooperation conditions for E_k-1' CORRECTED (seed 403)");
  EXPECT_GT(c.scored, 19000);
  EXPECT_EQ(c.EvalAgree(), c.scored);
  EXPECT_GT(c.eval[1][1], 1000);
  EXPECT_GT(c.eval[2][2], 100);
}

// The exact totals T_1 + T_2 (Manhattan) of evaders e1, e2 at the greedy speeds and at
// the cooperative ones.
void ExpectPairTotals(Point pursuer, Point e1, Point e2, const std::vector<double>& greedy_speeds,
                      double greedy_total, const std::vector<double>& coop_speeds,
                      double coop_total) {
  auto greedy = Evaluate(pursuer, {e1, e2}, greedy_speeds, Pursuit::kManhattan);
  auto coop = Evaluate(pursuer, {e1, e2}, coop_speeds, Pursuit::kManhattan);
  ASSERT_TRUE(greedy.ok() && coop.ok());
  EXPECT_NEAR(greedy->total_time, greedy_total, 1e-12);
  EXPECT_NEAR(coop->total_time, coop_total, 1e-12);
}

// Smallest integer counterexamples (grid search over |coordinates| <= 4, u = [0.25, 0.75],
// pursuer on y = 0, ordered by the sum of |coordinates|). k = 2: the prefix is the start.
TEST(KEvaderCooperation, SmallestCounterexampleToThePrintedSign) {
  const double lo = 0.25, hi = 0.75;
  const Point pursuer{-2, 0}, e1{0, -1}, e2{0, 0};
  const PairPrefix start{pursuer, 0.0, 0.0};
  // Exact totals T_1 + T_2: (u_max, u_max) is greedy and gives 8, (u_min, u_max) gives 11.2.
  ASSERT_NO_FATAL_FAILURE(ExpectPairTotals(pursuer, e1, e2, {hi, hi}, 8.0, {lo, hi}, 11.2));
  EXPECT_EQ(TwoEvaderCooperation(pursuer, e1, e2, lo, hi).decision, Cooperation::kCase1);
  EXPECT_EQ(KEvaderCooperationCorrected(start, e1, e2, lo, hi).decision, Cooperation::kCase1);
  // Printed: Δy_2^1 = y_1 - y_2 = -1 > rhs = 0 fails; fixing only the sum does not help.
  EXPECT_EQ(KEvaderCooperationPrinted(start, e1, e2, lo, hi).decision, Cooperation::kNone);
  EXPECT_EQ(KEvaderCooperationVariant(start, e1, e2, lo, hi, false, true).decision,
            Cooperation::kNone);
  EXPECT_EQ(KEvaderCooperationVariant(start, e1, e2, lo, hi, true, false).decision,
            Cooperation::kCase1);
}

TEST(KEvaderCooperation, SmallestCounterexampleToThePrintedSum) {
  const double lo = 0.25, hi = 0.75;
  const Point pursuer{0, 0}, e1{-2, -1}, e2{1, -3};
  const PairPrefix start{pursuer, 0.0, 0.0};
  // Greedy is (u_max, u_min) with 9.6; (u_min, u_max) gives 11.2.
  ASSERT_NO_FATAL_FAILURE(ExpectPairTotals(pursuer, e1, e2, {hi, lo}, 9.6, {lo, hi}, 11.2));
  EXPECT_EQ(KEvaderCooperationCorrected(start, e1, e2, lo, hi).decision, Cooperation::kCase1);
  // Sign fixed but Σ_{i=1}^{k} kept: the extra (u_max - V) T_2 term hides the gain.
  EXPECT_EQ(KEvaderCooperationVariant(start, e1, e2, lo, hi, true, false).decision,
            Cooperation::kNone);
}

TEST(KEvaderCooperation, EachErratumAloneLeavesDisagreements) {
  for (int variant = 0; variant < 2; ++variant) {
    const bool fix_sign = variant == 0;
    std::mt19937_64 rng(404);
    int scored = 0, agree = 0;
    for (int i = 0; i < 20000; ++i) {
      const std::size_t n = 3 + rng() % 8;
      const Scenario sc = RandomScenario(rng, n);
      StrategyOptions opt;
      opt.algorithm = Algorithm::kSeqGreC;
      absl::StatusOr<StrategyResult> seq = ComputeStrategy(sc, opt);
      ASSERT_TRUE(seq.ok()) << seq.status();
      PairCase pc = MakePairCase(sc, seq->speeds, 3 + rng() % (n - 2));
      MaybePlaceInBand(rng, pc, sc);
      const CooperationCheck check =
          KEvaderCooperationVariant(pc.prefix, pc.a, pc.b, sc.u_min, sc.u_max, fix_sign, !fix_sign);
      const PairOutcome ref = EvaluatePair(pc.state, pc.a, pc.b, sc.u_min, sc.u_max, pc.scale);
      if (check.slack < kMargin * pc.scale || ref.ambiguous) continue;
      ++scored;
      agree += check.decision == ref.eval;
    }
    std::printf("[ counts ] n-evader lemma with only the %s fixed: %d/%d agree (seed 404)\n",
                fix_sign ? "sign" : "sum", agree, scored);
    EXPECT_GT(scored, 19000);
    EXPECT_GT(scored - agree, scored / 100);
  }
}

// ---------------------------------------------------------------------------------------
// Algorithm 1 (SEQ_GREC as implemented in core/src/seq_grec.cc) against GREEDY and EXACT,
// and the number of cooperation passes until nothing changes.

TEST(SeqGreC, PassesToFixedPointAndGapToExact) {
  constexpr int kMaxPasses = 24;
  std::mt19937_64 rng(501);
  for (const std::size_t n : {2, 3, 4, 8, 16, 32, 64}) {
    const int instances = 300;
    // Passes that changed something before a pass changed nothing: 0, 1, 2, >=3; or a cycle.
    int fixed[4] = {}, cycles = 0, cycle_period_max = 0;
    int better = 0, worse = 0, equal = 0, optimal2 = 0;
    double ratio_sum = 0.0, ratio_min = 1.0, greedy_ratio_sum = 0.0;
    for (int i = 0; i < instances; ++i) {
      const Scenario sc = RandomScenario(rng, n);
      StrategyOptions opt;
      opt.algorithm = Algorithm::kSeqGreC;
      // after[p] = speeds after p passes (after[0]: GREEDY). A pass is a function of the
      // speeds alone, so after[p] == after[p-1] is a fixed point. (The `passes` field is
      // not used: a pass can change a speed and change it back, see docs/paper-notes.md.)
      std::vector<std::vector<double>> after(kMaxPasses + 1);
      opt.algorithm = Algorithm::kGreedy;
      auto g0 = ComputeStrategy(sc, opt);
      ASSERT_TRUE(g0.ok()) << g0.status();
      after[0] = g0->speeds;
      opt.algorithm = Algorithm::kSeqGreC;
      int converged_after = -1;
      for (int p = 1; p <= kMaxPasses; ++p) {
        opt.seq_grec_max_passes = p;
        auto r = ComputeStrategy(sc, opt);
        ASSERT_TRUE(r.ok()) << r.status();
        after[p] = r->speeds;
        if (after[p] == after[p - 1]) {
          converged_after = p - 1;
          break;
        }
      }
      if (converged_after >= 0) {
        ++fixed[std::min(converged_after, 3)];
      } else {
        // No fixed point: the passes cycle (the state space is finite).
        int period = 0;
        for (int q = 2; q < kMaxPasses / 2 && period == 0; ++q) {
          if (after[kMaxPasses] == after[kMaxPasses - q]) period = q;
        }
        ASSERT_GT(period, 0) << "neither a fixed point nor a short cycle, instance " << i;
        ++cycles;
        cycle_period_max = std::max(cycle_period_max, period);
      }
      opt.seq_grec_max_passes = 2;  // the default, the paper's "two iterations"
      auto seq2 = ComputeStrategy(sc, opt);
      opt.algorithm = Algorithm::kGreedy;
      auto greedy = ComputeStrategy(sc, opt);
      opt.algorithm = Algorithm::kExact;
      auto exact = ComputeStrategy(sc, opt);
      ASSERT_TRUE(seq2.ok() && greedy.ok() && exact.ok());
      const double s2 = seq2->schedule.total_time;
      const double g = greedy->schedule.total_time;
      const double e = exact->schedule.total_time;
      ASSERT_LE(s2, e * (1 + 1e-12)) << "SEQ_GREC above the proven optimum, instance " << i;
      ASSERT_LE(g, e * (1 + 1e-12));
      const double rel = 1e-12;
      if (s2 > g * (1 + rel)) {
        ++better;
      } else if (s2 < g * (1 - rel)) {
        ++worse;
      } else {
        ++equal;
      }
      optimal2 += s2 >= e * (1 - rel);
      ratio_sum += s2 / e;
      ratio_min = std::min(ratio_min, s2 / e);
      greedy_ratio_sum += g / e;
    }
    std::printf(
        "[ counts ] n=%zu (%d instances, seed 501): fixed point after 0/1/2/>=3 "
        "changing passes: %d/%d/%d/%d; cycling (no fixed point): %d (period <= %d)\n",
        n, instances, fixed[0], fixed[1], fixed[2], fixed[3], cycles, cycle_period_max);
    std::printf(
        "[ counts ]   SEQ_GREC (2 passes) vs GREEDY: better %d, equal %d, worse %d; "
        "= EXACT in %d; mean SEQ/EXACT %.4f (min %.4f); mean GREEDY/EXACT %.4f\n",
        better, equal, worse, optimal2, ratio_sum / instances, ratio_min,
        greedy_ratio_sum / instances);
  }
}

// Algorithm 1 driven by the corrected closed forms alone (greedy start, pairs in order,
// the sandwiched rule as in seq_grec.cc) reproduces SEQ_GREC's evaluation-driven speeds.
TEST(SeqGreC, ClosedFormDrivenPassEqualsEvaluationDrivenPass) {
  std::mt19937_64 rng(502);
  int compared = 0, skipped = 0, tied = 0, tied_differ = 0, cooperating = 0;
  for (int i = 0; i < 4000; ++i) {
    const std::size_t n = 2 + rng() % 9;
    const Scenario sc = RandomScenario(rng, n);
    const double scale = Scale(sc);
    std::vector<double> v(n);
    PursuerState state{0.0, sc.pursuer};
    PairPrefix prefix{sc.pursuer, 0.0, 0.0};
    for (std::size_t k = 0; k < n; ++k) {  // step 1: greedy
      v[k] = KEvaderGreedySpeed(prefix.prev, sc.evaders[k], prefix.v_prev, state.time, sc.u_min,
                                sc.u_max);
      state = StepM(state, sc.evaders[k], v[k]);
      prefix = {sc.evaders[k], v[k], state.time};
    }
    bool boundary = false, tie = false, previous_cooperated = false, any = false;
    state = {0.0, sc.pursuer};
    prefix = {sc.pursuer, 0.0, 0.0};
    for (std::size_t k = 0; k + 1 < n; ++k) {
      const Point a = sc.evaders[k], b = sc.evaders[k + 1];
      bool cooperated = false;
      if (previous_cooperated) {
        const PursuerState s1 = StepM(state, a, v[k]);
        v[k + 1] = KEvaderGreedySpeed(a, b, v[k], s1.time, sc.u_min, sc.u_max);
      } else {
        const CooperationCheck c = KEvaderCooperationCorrected(prefix, a, b, sc.u_min, sc.u_max);
        const double sc_k = std::max(scale, state.time);
        // seq_grec.cc compares with a strict '>' and no tolerance, so at a structural tie
        // rounding noise decides; such instances are counted, not scored.
        const PairOutcome ref = EvaluatePair(state, a, b, sc.u_min, sc.u_max, sc_k);
        boundary = boundary || c.slack < kMargin * sc_k || ref.ambiguous;
        tie = tie || ref.cooperative_tie;
        if (c.decision == Cooperation::kNone) {
          v[k] = KEvaderGreedySpeed(prefix.prev, a, prefix.v_prev, state.time, sc.u_min, sc.u_max);
          const PursuerState s1 = StepM(state, a, v[k]);
          v[k + 1] = KEvaderGreedySpeed(a, b, v[k], s1.time, sc.u_min, sc.u_max);
        } else {
          std::tie(v[k], v[k + 1]) = CooperativeSpeeds(c.decision, sc.u_min, sc.u_max);
          cooperated = any = true;
        }
      }
      previous_cooperated = cooperated;
      state = StepM(state, a, v[k]);
      prefix = {a, v[k], state.time};
    }
    if (boundary) {
      ++skipped;
      continue;
    }
    StrategyOptions opt;
    opt.algorithm = Algorithm::kSeqGreC;
    opt.seq_grec_max_passes = 1;
    auto seq = ComputeStrategy(sc, opt);
    ASSERT_TRUE(seq.ok()) << seq.status();
    if (tie) {
      ++tied;
      tied_differ += v != seq->speeds;
      continue;
    }
    ++compared;
    cooperating += any;
    ASSERT_EQ(v, seq->speeds) << "instance " << i << " (n = " << n << ")";
  }
  std::printf(
      "[ counts ] closed-form Algorithm 1 = SEQ_GREC in %d/%d instances (%d with "
      "cooperation; not scored: %d at a boundary, %d with a cooperative candidate "
      "tying the greedy pair within 1e-12, of which %d differ, seed 502)\n",
      compared, compared, cooperating, skipped, tied, tied_differ);
  EXPECT_GT(compared, 1500);
  EXPECT_GT(cooperating, 300);
}

// ---------------------------------------------------------------------------------------
// "The optimal speeds are extremes": a grid over [u_min, u_max]^n never beats the best of
// the 2^n extreme assignments, for Manhattan (proved, docs/exact.md) and Euclidean pursuit
// (the paper's Remark only claims single-stage monotonicity).

double GridGain(const Scenario& sc, Pursuit pursuit, int grid) {
  const std::size_t n = sc.evaders.size();
  auto total = [&](const std::vector<double>& v) {
    PursuerState st{0.0, sc.pursuer};
    for (std::size_t i = 0; i < n; ++i) {
      const Stage s = PursuitStage(pursuit, st, sc.evaders[i], v[i]);
      st = {st.time + s.duration, s.point};
    }
    return st.time;
  };
  std::vector<double> v(n);
  double best_extreme = 0.0;
  for (uint32_t m = 0; m < (1u << n); ++m) {
    for (std::size_t i = 0; i < n; ++i) v[i] = (m >> i) & 1 ? sc.u_max : sc.u_min;
    best_extreme = std::max(best_extreme, total(v));
  }
  double best_grid = 0.0;
  long count = 1;
  for (std::size_t i = 0; i < n; ++i) count *= grid + 1;
  for (long c = 0; c < count; ++c) {
    long r = c;
    for (std::size_t i = 0; i < n; ++i, r /= grid + 1) {
      v[i] = sc.u_min + (sc.u_max - sc.u_min) * static_cast<double>(r % (grid + 1)) / grid;
    }
    best_grid = std::max(best_grid, total(v));
  }
  return (best_grid - best_extreme) / best_extreme;
}

TEST(ExtremeSpeeds, GridNeverBeatsTheBestExtremeAssignment) {
  std::mt19937_64 rng(601);
  for (const Pursuit pursuit : {Pursuit::kManhattan, Pursuit::kEuclidean}) {
    for (const std::size_t n : {1, 2, 3}) {
      const int grid = n == 1 ? 400 : n == 2 ? 64 : 16;
      const int instances = n == 3 ? 200 : 1000;
      int beaten = 0;
      double worst = -1.0;
      for (int i = 0; i < instances; ++i) {
        // Mix of box sizes: clustered, default and spread-out instances.
        const double side = i % 3 == 0 ? 1.0 : (i % 3 == 1 ? 20.0 : 100.0);
        const double gain = GridGain(RandomScenario(rng, n, side), pursuit, grid);
        worst = std::max(worst, gain);
        beaten += gain > 1e-12;
      }
      std::printf(
          "[ counts ] %s n=%zu: grid %d^%zu beats the extremes in %d/%d instances "
          "(max relative gain %.3g, seed 601)\n",
          PursuitName(pursuit), n, grid + 1, n, beaten, instances, worst);
      EXPECT_EQ(beaten, 0);
    }
  }
}

}  // namespace
}  // namespace evasion::paper
