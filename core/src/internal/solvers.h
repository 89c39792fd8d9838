// SPDX-License-Identifier: Apache-2.0
// Internal solvers and helpers shared by the strategy implementations: the EXACT
// Pareto-frontier sweep (docs/exact.md) and SEQ_GREC (the paper's Algorithm 1), plus
// stepping the pursuer one capture at a time, the greedy extreme-speed choice (Lemma
// "Evader k's greedy strategy") and interrupt polling. Thread-safe; no state.
#ifndef EVASION_INTERNAL_SOLVERS_H_
#define EVASION_INTERNAL_SOLVERS_H_

#include <cmath>
#include <cstdint>

#include "absl/status/status.h"
#include "evasion/model.h"
#include "evasion/strategy.h"

namespace evasion::internal {

// State after capturing `evader0` at speed v from `from`.
inline PursuerState Step(Pursuit pursuit, const PursuerState& from, Point evader0, double v) {
  const Stage s = PursuitStage(pursuit, from, evader0, v);
  return PursuerState{from.time + s.duration, s.point};
}

// Greedy choice of Lemma "Evader k's greedy strategy": the extreme speed with the longer
// own stage time; ties go to u_max (the lemma's ">=").
inline double GreedySpeed(Pursuit pursuit, const PursuerState& from, Point evader0, double u_min,
                          double u_max) {
  const double t_min = PursuitStage(pursuit, from, evader0, u_min).duration;
  const double t_max = PursuitStage(pursuit, from, evader0, u_max).duration;
  return t_max >= t_min ? u_max : u_min;
}

// Polls `interrupt` every `period` calls.
class InterruptPoller {
 public:
  explicit InterruptPoller(const Interrupt& interrupt, uint64_t period = 4096)
      : interrupt_(interrupt), period_(period) {}
  absl::Status Tick(uint64_t work = 1) {
    count_ += work;
    if (!interrupt_ || count_ < next_) return absl::OkStatus();
    next_ = count_ + period_;
    return interrupt_();
  }
  absl::Status Check() { return interrupt_ ? interrupt_() : absl::OkStatus(); }

 private:
  const Interrupt& interrupt_;
  uint64_t period_;
  uint64_t count_ = 0;
  uint64_t next_ = 0;
};

// Pareto-frontier sweep over extreme speeds (docs/exact.md). Returns the best assignment
// as indices (0 = u_min, 1 = u_max) and the largest frontier size.
struct FrontierResult {
  std::vector<uint8_t> choice;
  std::size_t frontier_max = 0;
};
absl::StatusOr<FrontierResult> FrontierSweep(const Scenario& scenario,
                                             const StrategyOptions& options);

// Algorithm 1 (Seq-GreC) as read in docs/paper-notes.md. Returns speeds and passes run.
struct SeqGreCResult {
  std::vector<double> speeds;
  int passes = 0;
};
absl::StatusOr<SeqGreCResult> SeqGreC(const Scenario& scenario, const StrategyOptions& options);

}  // namespace evasion::internal

#endif  // EVASION_INTERNAL_SOLVERS_H_
