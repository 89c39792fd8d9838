// SPDX-License-Identifier: Apache-2.0
// The paper's Monte Carlo experiments (Sec. V): "sims" (SEQ_GREC vs RANDOM_SAMPLING, plus
// GREEDY and EXACT, the paper's Fig. 3) and "upperbound" (capture-tour time with n_max
// uniform at random vs the theorem's bound, the paper's Fig. 4). Their CSV and SVG output is
// the CLI's (client/render.h).
// Deterministic for a seed: every (n, trial) draws from its own generator seeded from
// (seed, n, trial), so rows do not depend on the range or on other rows. Thread-safe.
// A sweep can be split into shards (Shard: for Kubernetes Indexed Jobs and the like): each
// shard returns its trials' raw totals, and Summarise* turns all of them into the same rows,
// bit for bit, as the unsharded run (which is itself Run*Trials + Summarise*).
#ifndef EVASION_EXPERIMENTS_H_
#define EVASION_EXPERIMENTS_H_

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "evasion/interrupt.h"
#include "evasion/model.h"

namespace evasion {

// Called after every trial with (trials done, trials in total).
using Progress = std::function<void(std::size_t, std::size_t)>;

struct ExperimentOptions {
  // n = n_min, n_min + n_step, ..., <= n_max. REQUIRES: 1 <= n_min <= n_max, n_step >= 1.
  uint32_t n_min = 2;
  uint32_t n_max = 30;
  uint32_t n_step = 2;
  // Monte Carlo trials per n. REQUIRES: >= 1. Default: 50 (the paper's).
  uint32_t trials = 50;
  // REQUIRES: 0 < u_min < u_max < 1.
  double u_min = 0.1;
  double u_max = 0.5;
  // Evaders and pursuer are uniform in [0, side]^2 (area side^2). REQUIRES: > 0, finite.
  double side = 10.0;
  uint64_t seed = 1;
  // sims: RANDOM_SAMPLING's delta. REQUIRES: 0 < delta < 1. Default: 0.1 (the paper's).
  double delta = 0.1;
  // sims: the pursuit of every algorithm. Default: Manhattan (the paper's). Under
  // Euclidean pursuit EXACT is the optimum over extreme speeds only (docs/exact.md).
  Pursuit pursuit = Pursuit::kManhattan;
  // sims: SEQ_GREC's cooperation passes. REQUIRES: >= 1. Default: 2 (the paper's).
  int seq_grec_max_passes = 2;
  // upperbound: the theorem's Delta x, Delta y for the fixed-choice bound (bound_star,
  // bound_argmax; A_max = A_min = side^2). The instance bound takes them, and the areas,
  // from each trial's own tour instead (UpperBoundTrial::instance_bound).
  double delta_x = 0.0;
  double delta_y = 0.0;
  // upperbound: A_max and A_min of the fixed-choice bound; 0 means side^2 (the paper's
  // worst case A_max = A_min = A). REQUIRES: finite and >= 0.
  double area_max = 0.0;
  double area_min = 0.0;
  double AreaMax() const { return area_max > 0.0 ? area_max : side * side; }
  double AreaMin() const { return area_min > 0.0 ? area_min : side * side; }
  // upperbound: EMHP kicks per point (evasion::TourOptions). Default: 1.
  double kicks_per_point = 1.0;
  Interrupt interrupt;
  Progress progress;

  absl::Status Validate() const;
};

struct Stat {
  double mean = 0.0;
  double sd = 0.0;  // sample standard deviation (n - 1); 0 for one trial
  double min = 0.0;
  double max = 0.0;
};

struct SimsRow {
  uint32_t n = 0;
  Stat seq_grec, random_sampling, greedy, exact;
  // Trials where the algorithm's total equals EXACT's (relative 1e-9).
  uint32_t seq_grec_optimal = 0, random_sampling_optimal = 0, greedy_optimal = 0;
  uint64_t samples = 0;  // RANDOM_SAMPLING samples per trial
};

absl::StatusOr<std::vector<SimsRow>> RunSimsExperiment(const ExperimentOptions& options);

struct UpperBoundRow {
  uint32_t n = 0;
  Stat random_nmax;  // capture-tour time, n_max uniform in {0..n}, random fast subset
  double mean_nmax = 0.0;
  Stat at_star;    // capture-tour time with n_max = n_max* fast evaders (random subset)
  Stat at_argmax;  // likewise with the bound's true argmax
  uint32_t n_max_star = 0;
  double bound_star = 0.0;
  uint32_t n_max_argmax = 0;
  double bound_argmax = 0.0;
  double max_rel_sim_gap = 0.0;      // max |formula - simulation| / simulation over all tours
  Stat instance_bound;               // UpperBoundTrial::instance_bound over the trials
  uint32_t over_instance_bound = 0;  // trials whose random-n_max tour exceeds it
};

absl::StatusOr<std::vector<UpperBoundRow>> RunUpperBoundExperiment(
    const ExperimentOptions& options);

// Shard `index` of `count` owns the trials k = n_index * trials + trial with
// k % count == index (strided, so every shard gets every n and about the same work).
struct Shard {
  uint32_t index = 0;
  uint32_t count = 1;  // REQUIRES: 1 <= count <= 1000000, index < count.

  absl::Status Validate() const;
  bool Owns(std::size_t k) const { return k % count == index; }
};

// The raw result of one sims trial: each algorithm's total time.
struct SimsTrial {
  uint32_t n = 0;
  uint32_t trial = 0;
  double seq_grec = 0.0, random_sampling = 0.0, greedy = 0.0, exact = 0.0;
  uint64_t samples = 0;  // RANDOM_SAMPLING samples
};

// The trials of `shard`, ordered by (n, trial).
absl::StatusOr<std::vector<SimsTrial>> RunSimsTrials(const ExperimentOptions& options,
                                                     const Shard& shard);
// The rows from every trial of the sweep (in any order). INVALID_ARGUMENT naming the
// (n, trial) when one is missing, repeated, or outside the options' range.
absl::StatusOr<std::vector<SimsRow>> SummariseSims(const ExperimentOptions& options,
                                                   std::vector<SimsTrial> trials);

// The raw result of one upperbound trial: the three capture-tour times.
struct UpperBoundTrial {
  uint32_t n = 0;
  uint32_t trial = 0;
  uint32_t n_max_random = 0;  // the trial's uniform n_max in {0..n}
  double random_nmax = 0.0, at_star = 0.0, at_argmax = 0.0;
  double max_rel_sim_gap = 0.0;  // over the trial's three tours
  // The theorem "for given initial locations" at the trial's own n_max_random: A_max and
  // A_min the areas of the bounding boxes of its u_max and u_min evaders' initial
  // positions, (Delta x, Delta y) = first u_min evader of its tour minus the last u_max
  // one (minus the pursuer's start when n_max = 0). A group of fewer than two evaders or
  // on one line has area 0; its term is then 0 (the area is taken as DBL_MIN).
  double instance_bound = 0.0;
};

absl::StatusOr<std::vector<UpperBoundTrial>> RunUpperBoundTrials(const ExperimentOptions& options,
                                                                 const Shard& shard);
absl::StatusOr<std::vector<UpperBoundRow>> SummariseUpperBound(const ExperimentOptions& options,
                                                               std::vector<UpperBoundTrial> trials);
}  // namespace evasion

#endif  // EVASION_EXPERIMENTS_H_
