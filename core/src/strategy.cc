// SPDX-License-Identifier: Apache-2.0
#include "evasion/strategy.h"

#include <cmath>
#include <limits>
#include <random>
#include <utility>

#include "absl/strings/str_cat.h"
#include "evasion/checks.h"
#include "evasion/field_error.h"
#include "internal/enum_names.h"
#include "internal/solvers.h"

namespace evasion {
namespace {

using internal::InterruptPoller;
using internal::Step;

// Total time of one complete assignment given as bits (bit i set = u_max), or
// OutOfRange at the first evader whose capture time is not finite.
absl::StatusOr<double> TotalForBits(const Scenario& sc, Pursuit pursuit,
                                    const std::vector<uint8_t>& bits) {
  PursuerState state{0.0, sc.pursuer};
  for (std::size_t i = 0; i < sc.evaders.size(); ++i) {
    state = Step(pursuit, state, sc.evaders[i], bits[i] ? sc.u_max : sc.u_min);
    if (!std::isfinite(state.time) || !std::isfinite(state.position.y)) {
      return OverflowError(i);
    }
  }
  return state.time;
}

std::vector<double> SpeedsFromBits(const Scenario& sc, const std::vector<uint8_t>& bits) {
  std::vector<double> speeds(bits.size());
  for (std::size_t i = 0; i < bits.size(); ++i) speeds[i] = bits[i] ? sc.u_max : sc.u_min;
  return speeds;
}

std::vector<double> Greedy(const Scenario& sc, Pursuit pursuit) {
  std::vector<double> speeds(sc.evaders.size());
  PursuerState state{0.0, sc.pursuer};
  for (std::size_t i = 0; i < sc.evaders.size(); ++i) {
    speeds[i] = internal::GreedySpeed(pursuit, state, sc.evaders[i], sc.u_min, sc.u_max);
    state = Step(pursuit, state, sc.evaders[i], speeds[i]);
  }
  return speeds;
}

absl::StatusOr<std::vector<uint8_t>> RandomSampling(const Scenario& sc, const StrategyOptions& opt,
                                                    uint64_t samples) {
  const std::size_t n = sc.evaders.size();
  std::mt19937_64 rng(opt.seed);
  InterruptPoller poller(opt.interrupt);
  std::vector<uint8_t> bits(n), best;
  double best_total = -1.0;
  for (uint64_t s = 0; s < samples; ++s) {
    EVASION_RETURN_IF_ERROR(poller.Tick(n));
    uint64_t word = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (i % 64 == 0) word = rng();
      bits[i] = static_cast<uint8_t>((word >> (i % 64)) & 1u);
    }
    absl::StatusOr<double> total = TotalForBits(sc, opt.pursuit, bits);
    if (!total.ok()) return total.status();
    if (*total > best_total) {
      best_total = *total;
      best = bits;
    }
  }
  return best;
}

// Depth-first search over the binary tree of extreme assignments; each node is one stage,
// so the cost is about 2^(n+1) stage evaluations. Ties keep the first assignment found in
// the order u_min before u_max.
absl::StatusOr<std::vector<uint8_t>> Exhaustive(const Scenario& sc, const StrategyOptions& opt) {
  const std::size_t n = sc.evaders.size();
  InterruptPoller poller(opt.interrupt);
  std::vector<PursuerState> stack(n + 1);
  std::vector<uint8_t> bits(n, 0), best(n, 0);
  stack[0] = PursuerState{0.0, sc.pursuer};
  double best_total = -1.0;
  // Iterative DFS: `depth` is the number of decided evaders.
  std::size_t depth = 0;
  std::vector<uint8_t> next(n + 1, 0);  // next child to try at each depth (0, 1, 2=done)
  while (true) {
    if (depth == n) {
      const double total = stack[n].time;
      if (total > best_total) {
        best_total = total;
        best = bits;
      }
      --depth;
      continue;
    }
    if (next[depth] == 2) {
      next[depth] = 0;
      if (depth == 0) break;
      --depth;
      continue;
    }
    EVASION_RETURN_IF_ERROR(poller.Tick());
    const uint8_t bit = next[depth]++;
    bits[depth] = bit;
    stack[depth + 1] =
        Step(opt.pursuit, stack[depth], sc.evaders[depth], bit ? sc.u_max : sc.u_min);
    if (!std::isfinite(stack[depth + 1].time) || !std::isfinite(stack[depth + 1].position.y)) {
      return OverflowError(depth);
    }
    ++depth;
  }
  return best;
}

}  // namespace

const char* AlgorithmName(Algorithm a) {
  static constexpr internal::EnumName<Algorithm> kNames[] = {
      {Algorithm::kExact, "EXACT"},           {Algorithm::kSeqGreC, "SEQ_GREC"},
      {Algorithm::kGreedy, "GREEDY"},         {Algorithm::kRandomSampling, "RANDOM_SAMPLING"},
      {Algorithm::kExhaustive, "EXHAUSTIVE"},
  };
  return internal::NameOf(kNames, a, "UNKNOWN");
}

absl::Status StrategyOptions::Validate() const {
  EVASION_RETURN_IF_ERROR(RequireFinite("delta", delta));
  EVASION_RETURN_IF_ERROR(RequireInOpenRange("delta", delta, 0, 1));
  EVASION_RETURN_IF_ERROR(RequireInRange("max_exhaustive_n", max_exhaustive_n, 1, 40));
  EVASION_RETURN_IF_ERROR(RequireAtLeast("seq_grec_max_passes", seq_grec_max_passes, 1));
  return RequireAtLeast("max_frontier", max_frontier, 2);
}

uint64_t RandomSampleCount(std::size_t n, double delta) {
  const double count = std::ceil(10.0 * static_cast<double>(n) * std::log(2.0 / delta));
  // A delta near the smallest double overflows 2/delta: saturate (converting inf or a
  // value >= 2^64 to uint64_t is undefined); the work limit then refuses the request.
  if (!(count < 0x1p64)) return std::numeric_limits<uint64_t>::max();
  return static_cast<uint64_t>(count);
}

absl::StatusOr<StrategyResult> ComputeStrategy(const Scenario& sc, const StrategyOptions& opt) {
  EVASION_RETURN_IF_ERROR(sc.Validate());
  EVASION_RETURN_IF_ERROR(opt.Validate());
  const std::size_t n = sc.evaders.size();
  const bool manhattan = opt.pursuit == Pursuit::kManhattan;

  StrategyResult result;
  result.algorithm_used = opt.algorithm;
  switch (opt.algorithm) {
    case Algorithm::kGreedy:
      result.speeds = Greedy(sc, opt.pursuit);
      result.optimality_note = "greedy: each evader maximises its own stage time in turn";
      break;
    case Algorithm::kSeqGreC: {
      absl::StatusOr<internal::SeqGreCResult> r = internal::SeqGreC(sc, opt);
      if (!r.ok()) return r.status();
      result.speeds = std::move(r->speeds);
      result.passes = r->passes;
      result.optimality_note =
          "heuristic: Algorithm 1 (Seq-GreC), greedy then pairwise cooperation";
      break;
    }
    case Algorithm::kRandomSampling: {
      const uint64_t samples = RandomSampleCount(n, opt.delta);
      const double work = static_cast<double>(samples) * static_cast<double>(n);
      if (work > static_cast<double>(opt.max_sampling_work)) {
        return FieldError(
            absl::StatusCode::kResourceExhausted, "evaders",
            absl::StrCat("evaders: ", n, " with delta ", opt.delta, " needs ", samples,
                         " samples x ", n, " evaders = ", work, " evaluations, over the limit of ",
                         opt.max_sampling_work, " for RANDOM_SAMPLING"));
      }
      absl::StatusOr<std::vector<uint8_t>> bits = RandomSampling(sc, opt, samples);
      if (!bits.ok()) return bits.status();
      result.speeds = SpeedsFromBits(sc, *bits);
      result.samples = samples;
      result.optimality_note =
          absl::StrCat("heuristic: best of ", samples, " uniform samples from {u_min, u_max}^n");
      break;
    }
    case Algorithm::kExhaustive: {
      if (n > static_cast<std::size_t>(opt.max_exhaustive_n)) {
        return FieldError(absl::StatusCode::kResourceExhausted, "evaders",
                          absl::StrCat("evaders: ", n, " exceeds the limit of ",
                                       opt.max_exhaustive_n, " for EXHAUSTIVE (2^n assignments)"));
      }
      absl::StatusOr<std::vector<uint8_t>> bits = Exhaustive(sc, opt);
      if (!bits.ok()) return bits.status();
      result.speeds = SpeedsFromBits(sc, *bits);
      result.samples = uint64_t{1} << n;
      result.proven_optimal = manhattan;
      result.optimality_note =
          manhattan ? "optimal: all 2^n extreme assignments searched, and extremes suffice "
                      "under Manhattan pursuit (docs/exact.md)"
                    : "optimal over {u_min, u_max}^n; that extremes suffice is proven for "
                      "Manhattan pursuit only (docs/exact.md)";
      break;
    }
    case Algorithm::kExact: {
      absl::StatusOr<internal::FrontierResult> r = internal::FrontierSweep(sc, opt);
      if (!r.ok()) return r.status();
      result.speeds = SpeedsFromBits(sc, r->choice);
      result.frontier_max = r->frontier_max;
      result.proven_optimal = manhattan;
      result.optimality_note =
          manhattan ? "optimal: Pareto-frontier sweep over (T-P, T+P) states, exact over all "
                      "speeds in [u_min, u_max] (docs/exact.md)"
                    : "optimal over {u_min, u_max}^n (the Pareto sweep is exact there); that "
                      "extremes suffice is proven for Manhattan pursuit only (docs/exact.md)";
      break;
    }
  }
  absl::StatusOr<Schedule> schedule = Evaluate(sc.pursuer, sc.evaders, result.speeds, opt.pursuit);
  if (!schedule.ok()) return schedule.status();
  result.schedule = std::move(*schedule);
  return result;
}

}  // namespace evasion
