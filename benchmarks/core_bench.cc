// SPDX-License-Identifier: Apache-2.0
// Google Benchmark programs for the core (paper Sec. III): Evaluate, EXACT, GREEDY,
// SEQ_GREC and EXHAUSTIVE on seeded random scenarios. Prints, after the usual lines,
// per-n time ratios measured in this one run (see docs/benchmarks.md).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "benchmark/benchmark.h"
#include "evasion/model.h"
#include "evasion/plan.h"
#include "evasion/strategy.h"
#include "evasion/tour.h"
#include "ratio_reporter.h"
#include "scenarios.h"
#include "tour/array_tour.h"
#include "tour/emhp_internal.h"
#include "tour/two_level_tour.h"

namespace evasion::bench {
namespace {

// Several instances per n, cycled, so one lucky scenario does not decide the numbers.
constexpr int kInstances = 8;

std::vector<Scenario> Instances(std::size_t n) {
  std::vector<Scenario> v;
  for (int i = 0; i < kInstances; ++i) v.push_back(RandomScenario(n, 1000 * n + i));
  return v;
}

void BM_Evaluate(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto scenarios = Instances(n);
  std::vector<std::vector<double>> speeds;
  for (int i = 0; i < kInstances; ++i) speeds.push_back(RandomExtremeSpeeds(scenarios[i], i));
  int i = 0;
  for (auto _ : state) {
    const auto& s = scenarios[i];
    auto schedule = Evaluate(s.pursuer, s.evaders, speeds[i], Pursuit::kManhattan);
    if (!schedule.ok()) {
      state.SkipWithError(std::string(schedule.status().message()).c_str());
      break;
    }
    benchmark::DoNotOptimize(schedule->total_time);
    i = (i + 1) % kInstances;
  }
  state.SetComplexityN(state.range(0));
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

// Runs one algorithm; reports the largest EXACT frontier and the mean total time.
void RunStrategy(benchmark::State& state, Algorithm algorithm) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto scenarios = Instances(n);
  StrategyOptions options;
  options.algorithm = algorithm;
  int i = 0;
  double frontier_max = 0.0;
  for (auto _ : state) {
    auto result = ComputeStrategy(scenarios[i], options);
    if (!result.ok()) {
      state.SkipWithError(std::string(result.status().message()).c_str());
      break;
    }
    benchmark::DoNotOptimize(result->schedule.total_time);
    frontier_max = std::max(frontier_max, static_cast<double>(result->frontier_max));
    i = (i + 1) % kInstances;
  }
  state.SetComplexityN(state.range(0));
  state.SetItemsProcessed(state.iterations() * state.range(0));
  if (algorithm == Algorithm::kExact) state.counters["frontier_max"] = frontier_max;
}

void BM_Exact(benchmark::State& state) { RunStrategy(state, Algorithm::kExact); }
void BM_Greedy(benchmark::State& state) { RunStrategy(state, Algorithm::kGreedy); }
void BM_SeqGrec(benchmark::State& state) { RunStrategy(state, Algorithm::kSeqGreC); }

// Small n: every algorithm, EXHAUSTIVE included, on the same instances; the counter
// `of_optimum` is the mean of total_time / EXACT's total_time (1 = optimal).
void RunSmall(benchmark::State& state, Algorithm algorithm) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto scenarios = Instances(n);
  StrategyOptions options;
  options.algorithm = algorithm;
  double quality = 0.0;
  for (const auto& s : scenarios) {
    auto exact = ComputeStrategy(s, StrategyOptions{});
    auto mine = ComputeStrategy(s, options);
    if (!exact.ok() || !mine.ok()) {
      state.SkipWithError("a strategy failed on a benchmark instance");
      return;
    }
    quality += mine->schedule.total_time / exact->schedule.total_time;
  }
  int i = 0;
  for (auto _ : state) {
    auto result = ComputeStrategy(scenarios[i], options);
    benchmark::DoNotOptimize(result);
    i = (i + 1) % kInstances;
  }
  state.SetComplexityN(state.range(0));
  state.counters["of_optimum"] = quality / kInstances;
}

void BM_Small_Exact(benchmark::State& state) { RunSmall(state, Algorithm::kExact); }
void BM_Small_Greedy(benchmark::State& state) { RunSmall(state, Algorithm::kGreedy); }
void BM_Small_SeqGrec(benchmark::State& state) { RunSmall(state, Algorithm::kSeqGreC); }
void BM_Small_Exhaustive(benchmark::State& state) { RunSmall(state, Algorithm::kExhaustive); }

// PlanCapture (docs/plan.md), one pursuer at the origin, u in [0.2, 0.3]. Counters: the
// mean makespan over the instances, the EXACT nodes explored, and (heuristic) the mean of
// makespan / EXACT's makespan where EXACT fits (n <= 12), else the mean of makespan / the
// given order's time and / the nearest-neighbour order's time.
PlanProblem PlanInstance(std::size_t n, int i, std::size_t pursuers) {
  const Scenario s = RandomScenario(n, 7000 * n + static_cast<uint64_t>(i));
  PlanProblem p;
  p.pursuers.push_back(s.pursuer);
  if (pursuers > 1) p.pursuers.push_back(Point{50.0, -50.0});
  p.evaders = s.evaders;
  p.u_min = s.u_min;
  p.u_max = s.u_max;
  return p;
}

void RunPlan(benchmark::State& state, PlanMethod method) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto k = static_cast<std::size_t>(state.range(1));
  constexpr int kPlanInstances = 4;
  PlanOptions options;
  options.method = method;
  options.max_exact_evaders = 24;
  options.max_exact_evaders_multi = 20;
  std::vector<PlanProblem> problems;
  for (int i = 0; i < kPlanInstances; ++i) problems.push_back(PlanInstance(n, i, k));
  int i = 0;
  double makespan = 0.0, nodes = 0.0;
  int runs = 0;
  for (auto _ : state) {
    auto result = PlanCapture(problems[i], options);
    if (!result.ok()) {
      state.SkipWithError(std::string(result.status().message()).c_str());
      return;
    }
    makespan += result->makespan;
    nodes += static_cast<double>(result->nodes_explored);
    ++runs;
    i = (i + 1) % kPlanInstances;
  }
  state.counters["makespan"] = makespan / runs;
  state.counters["nodes"] = nodes / runs;
  if (method != PlanMethod::kHeuristic) return;
  double vs_exact = 0.0, vs_given = 0.0, vs_nn = 0.0;
  for (const PlanProblem& p : problems) {
    auto mine = PlanCapture(p, options);
    if (!mine.ok()) return;
    if (n <= 12) {
      PlanOptions ex = options;
      ex.method = PlanMethod::kExact;
      auto best = PlanCapture(p, ex);
      if (best.ok()) vs_exact += mine->makespan / best->makespan;
    }
    if (k == 1) {
      std::vector<std::size_t> given(n);
      for (std::size_t q = 0; q < n; ++q) given[q] = q;
      auto g = RouteTime(p, 0, given);
      auto nn = RouteTime(p, 0, NearestNeighbourOrder(p.pursuers[0], p.evaders));
      if (g.ok()) vs_given += mine->makespan / *g;
      if (nn.ok()) vs_nn += mine->makespan / *nn;
    }
  }
  if (n <= 12) state.counters["of_exact"] = vs_exact / kPlanInstances;
  if (k == 1) {
    state.counters["of_given"] = vs_given / kPlanInstances;
    state.counters["of_nn"] = vs_nn / kPlanInstances;
  }
}

void BM_PlanExact(benchmark::State& state) { RunPlan(state, PlanMethod::kExact); }
void BM_PlanHeuristic(benchmark::State& state) { RunPlan(state, PlanMethod::kHeuristic); }

BENCHMARK(BM_Evaluate)->RangeMultiplier(4)->Range(16, 4096)->Complexity(benchmark::oN);
BENCHMARK(BM_Exact)->RangeMultiplier(2)->Range(16, 2048)->Complexity(benchmark::oN);
BENCHMARK(BM_Greedy)->RangeMultiplier(4)->Range(16, 1024)->Complexity();
BENCHMARK(BM_SeqGrec)->RangeMultiplier(2)->Range(16, 256)->Complexity();
BENCHMARK(BM_Small_Exact)->DenseRange(4, 20, 4);
BENCHMARK(BM_Small_Greedy)->DenseRange(4, 20, 4);
BENCHMARK(BM_Small_SeqGrec)->DenseRange(4, 20, 4);
BENCHMARK(BM_Small_Exhaustive)->DenseRange(4, 20, 4)->Complexity([](benchmark::IterationCount n) {
  return static_cast<double>(n) * std::pow(2.0, static_cast<double>(n));
});

// The evaders of `evasion generate --n m --seed 1 --side 1` (the CLI's generator: the
// first two draws are the pursuer, coordinates rounded to 1e-6), so BM_Path/<m> and
// `evasion path` see the same instances.
std::vector<Point> GeneratedPoints(std::size_t m) {
  std::mt19937_64 rng(1);
  auto u = [&rng] { return std::round(static_cast<double>(rng() >> 11) * 0x1.0p-53 * 1e6) / 1e6; };
  u();
  u();
  std::vector<Point> pts(m);
  for (Point& p : pts) {
    p.x = u();
    p.y = u();
  }
  return pts;
}

// The EMHP solver on GeneratedPoints(m): BM_Path/<m>/<budget_ms>/<fixed>. budget_ms 0 is
// the default effort (0.1 kick per point), else --time-limit budget_ms / 1000 s (the
// issue-21 budgets: 600 ms and 7 s at 10^4, 10 s at 10^5); fixed 1 pins the end at m-1
// (start 0 either way). Counters: length / sqrt(m A) with A = 1, and the kicks done.
void RunPath(benchmark::State& state, std::size_t m, const EmhpOptions& options,
             tour_internal::TourChoice tour) {
  const std::vector<Point> pts = GeneratedPoints(m);
  double ratio = 0.0, kicks = 0.0;
  for (auto _ : state) {
    absl::StatusOr<EmhpPath> path = tour == tour_internal::TourChoice::kAuto
                                        ? SolveEmhp(pts, options)
                                        : tour_internal::HeuristicEmhpOn(pts, options, tour);
    if (!path.ok()) {
      state.SkipWithError(std::string(path.status().message()).c_str());
      return;
    }
    ratio = path->length / std::sqrt(static_cast<double>(m));
    kicks = static_cast<double>(path->kicks);
  }
  state.counters["length_over_sqrt_mA"] = ratio;
  state.counters["kicks"] = kicks;
}

void BM_Path(benchmark::State& state) {
  const std::size_t m = static_cast<std::size_t>(state.range(0));
  EmhpOptions options;
  options.time_limit_seconds = static_cast<double>(state.range(1)) / 1000.0;
  if (state.range(2) != 0) options.end = m - 1;
  RunPath(state, m, options, tour_internal::TourChoice::kAuto);
}

// The crossover behind tour_internal::kTwoLevelMinPoints: the same solve on the array tour
// (tour 0) and on the two-level list (tour 1), BM_PathTour/<m>/<budget_ms>/<tour>; compare
// the kicks done in the same budget (and length_over_sqrt_mA). About 4 minutes.
void BM_PathTour(benchmark::State& state) {
  const std::size_t m = static_cast<std::size_t>(state.range(0));
  EmhpOptions options;
  options.time_limit_seconds = static_cast<double>(state.range(1)) / 1000.0;
  RunPath(state, m, options,
          state.range(2) == 0 ? tour_internal::TourChoice::kArray
                              : tour_internal::TourChoice::kTwoLevel);
}

BENCHMARK(BM_Path)
    ->Args({1000, 0, 0})
    ->Args({10000, 0, 0})
    ->Args({100000, 0, 0})
    ->Args({10000, 600, 0})
    ->Args({10000, 7000, 0})
    ->Args({10000, 7000, 1})
    ->Args({100000, 10000, 0})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

BENCHMARK(BM_PathTour)
    ->ArgsProduct({{100000}, {10000}, {0, 1}})
    ->ArgsProduct({{200000, 500000}, {15000}, {0, 1}})
    ->ArgsProduct({{1000000}, {60000}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

BENCHMARK(BM_PlanExact)
    ->ArgsProduct({{8, 10, 12, 14, 15, 17}, {1}})
    ->ArgsProduct({{8, 10, 12}, {2}})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlanHeuristic)
    ->ArgsProduct({{9, 10, 11, 12, 100, 1000}, {1}})
    ->ArgsProduct({{9, 10, 11, 12}, {2}})
    ->Unit(benchmark::kMillisecond);

// Tour reversals as Lin-Kernighan makes them (issue 21): BM_TourReverse<Array|TwoLevel>/<n>.
// Nine in ten reverse a local path (from a random node to the node reached by 1 to 50 Next
// steps, as a 2-opt move with a near neighbour that is near in the tour), one in ten a path
// between two random nodes. The tour starts as 0, 1, ..., n-1; the time per iteration is
// one Reverse plus its walk. BM_TourReverseTwoLevelGroup/<n>/<f> is TwoLevel with segments
// of f/100 * sqrt(n) nodes, for the choice of TwoLevelTour::kGroupFactor. Array is the
// search's ArrayTour (array_tour.h), which flips the shorter side.

template <typename Tour>
void RunTourReverse(benchmark::State& state, Tour& tour) {
  const auto n = static_cast<std::size_t>(state.range(0));
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  tour.Load(order);
  std::mt19937_64 rng(42);
  for (auto _ : state) {
    const std::size_t from = rng() % n;
    std::size_t to = from;
    if (rng() % 10 == 0) {
      to = rng() % n;
    } else {
      for (std::size_t k = 1 + rng() % 50; k > 0; --k) to = tour.Next(to);
    }
    if (to != from && tour.Next(to) != from) tour.Reverse(from, to);
    benchmark::DoNotOptimize(to);
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_TourReverseArray(benchmark::State& state) {
  tour_internal::ArrayTour tour;
  RunTourReverse(state, tour);
}
void BM_TourReverseTwoLevel(benchmark::State& state) {
  tour_internal::TwoLevelTour tour;
  RunTourReverse(state, tour);
  state.counters["rebalances"] = static_cast<double>(tour.rebalances());
  state.counters["rebuilds"] = static_cast<double>(tour.rebuilds());
}
void BM_TourReverseTwoLevelGroup(benchmark::State& state) {
  tour_internal::TwoLevelTour tour(static_cast<double>(state.range(1)) / 100.0);
  RunTourReverse(state, tour);
  state.counters["rebalances"] = static_cast<double>(tour.rebalances());
  state.counters["rebuilds"] = static_cast<double>(tour.rebuilds());
}

// 10^3 .. 10^6, and 3 * 10^4 to place the crossover.
BENCHMARK(BM_TourReverseArray)->Arg(1000)->Arg(10000)->Arg(30000)->Arg(100000)->Arg(1000000);
BENCHMARK(BM_TourReverseTwoLevel)->Arg(1000)->Arg(10000)->Arg(30000)->Arg(100000)->Arg(1000000);
BENCHMARK(BM_TourReverseTwoLevelGroup)->ArgsProduct({{10000, 1000000}, {12, 25, 50, 100}});

}  // namespace
}  // namespace evasion::bench

int main(int argc, char** argv) {
  return evasion::bench::RunWithRatios(argc, argv, "BM_Small_Exhaustive");
}
