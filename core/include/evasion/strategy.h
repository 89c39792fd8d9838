// SPDX-License-Identifier: Apache-2.0
// Evader speed strategies for a fixed capture order (paper Sec. III): GREEDY (Lemma
// "Evader k's greedy strategy"), SEQ_GREC (Algorithm 1 with the cooperation lemmas),
// RANDOM_SAMPLING (the paper's baseline), EXHAUSTIVE (all 2^n extreme assignments) and
// EXACT, a Pareto-frontier sweep over (T-P, T+P) states that is optimal over all speeds
// in [u_min, u_max] for Manhattan pursuit (docs/exact.md). Thread-safe, no global state.
#ifndef EVASION_STRATEGY_H_
#define EVASION_STRATEGY_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "evasion/interrupt.h"
#include "evasion/model.h"

namespace evasion {

enum class Algorithm { kExact, kSeqGreC, kGreedy, kRandomSampling, kExhaustive };

const char* AlgorithmName(Algorithm a);

struct StrategyOptions {
  // Default: EXACT.
  Algorithm algorithm = Algorithm::kExact;
  // Default: Manhattan.
  Pursuit pursuit = Pursuit::kManhattan;
  // RANDOM_SAMPLING confidence parameter. REQUIRES: 0 < delta < 1. Default: 0.1.
  double delta = 0.1;
  // RANDOM_SAMPLING seed; the same seed gives the same samples. Default: 0.
  uint64_t seed = 0;
  // EXHAUSTIVE refuses n above this (EXACT needs no such limit, for either pursuit).
  // REQUIRES: 1 <= max_exhaustive_n <= 40. Default: 24.
  int max_exhaustive_n = 24;
  // RANDOM_SAMPLING refuses samples * n above this. Default: 2e8.
  uint64_t max_sampling_work = 200'000'000;
  // SEQ_GREC: maximum number of cooperation passes ("repeat from step 2"); it stops
  // earlier at a fixed point. REQUIRES: >= 1. Default: 2 (the paper's "two iterations").
  int seq_grec_max_passes = 2;
  // EXACT refuses to keep more than this many frontier states at one stage.
  // Default: 1'000'000.
  std::size_t max_frontier = 1'000'000;
  // Optional; polled every few thousand evaluations.
  Interrupt interrupt;

  absl::Status Validate() const;
};

struct StrategyResult {
  std::vector<double> speeds;
  Schedule schedule;  // Evaluate() of `speeds`; schedule.total_time is the answer.
  Algorithm algorithm_used = Algorithm::kExact;
  // True only when the answer is proven to be the maximum over all speeds in
  // [u_min, u_max] (EXACT and EXHAUSTIVE under Manhattan pursuit).
  bool proven_optimal = false;
  std::string optimality_note;   // why it is, or is not, proven optimal
  uint64_t samples = 0;          // RANDOM_SAMPLING: samples drawn; EXHAUSTIVE: 2^n
  std::size_t frontier_max = 0;  // EXACT: largest Pareto frontier kept
  int passes = 0;                // SEQ_GREC: cooperation passes run
};

// ceil(10 n ln(2/delta)), the paper's sample count (Sec. V, after Alamo et al.).
uint64_t RandomSampleCount(std::size_t n, double delta);

absl::StatusOr<StrategyResult> ComputeStrategy(const Scenario& scenario,
                                               const StrategyOptions& options);

}  // namespace evasion

#endif  // EVASION_STRATEGY_H_
