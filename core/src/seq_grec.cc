// SPDX-License-Identifier: Apache-2.0
// SEQ_GREC: Algorithm 1 of the paper (Sequential Greedy-Cooperation), read as in
// docs/paper-notes.md. Step 1 assigns greedy speeds (Lemma "Evader k's greedy strategy").
// Step 2 walks the consecutive pairs (E_k, E_k+1) in order; with the speeds before E_k
// fixed, it compares the pair's greedy speeds with the two cooperative assignments of
// Lemma "Cooperation conditions for E_k-1" (case 1: (u_min, u_max), case 2:
// (u_max, u_min)) by exact evaluation of T_k + T_k+1, and keeps the best. An evader that
// already cooperated as the second member of the previous pair keeps its speed (Remark
// "Sandwiched evader"); its partner then moves greedily. Step 3 repeats step 2 until a pass
// changes nothing or seq_grec_max_passes passes have run.
#include <algorithm>
#include <vector>

#include "evasion/checks.h"
#include "internal/solvers.h"

namespace evasion::internal {
namespace {

// T_k + T_k+1 for the pair (vk, vk1) from `state`.
double PairTime(Pursuit pursuit, const PursuerState& state, Point ek, Point ek1, double vk,
                double vk1) {
  const PursuerState s1 = Step(pursuit, state, ek, vk);
  const PursuerState s2 = Step(pursuit, s1, ek1, vk1);
  return s2.time - state.time;
}

}  // namespace

absl::StatusOr<SeqGreCResult> SeqGreC(const Scenario& sc, const StrategyOptions& opt) {
  const std::size_t n = sc.evaders.size();
  const Pursuit pursuit = opt.pursuit;
  InterruptPoller poller(opt.interrupt);
  SeqGreCResult result;
  std::vector<double>& v = result.speeds;
  v.resize(n);
  {
    PursuerState state{0.0, sc.pursuer};
    for (std::size_t i = 0; i < n; ++i) {
      v[i] = GreedySpeed(pursuit, state, sc.evaders[i], sc.u_min, sc.u_max);
      state = Step(pursuit, state, sc.evaders[i], v[i]);
    }
  }
  for (int pass = 1; pass <= opt.seq_grec_max_passes && n >= 2; ++pass) {
    result.passes = pass;
    const std::vector<double> before = v;
    bool previous_cooperated = false;
    PursuerState state{0.0, sc.pursuer};
    for (std::size_t k = 0; k + 1 < n; ++k) {
      EVASION_RETURN_IF_ERROR(poller.Tick());
      const Point ek = sc.evaders[k];
      const Point ek1 = sc.evaders[k + 1];
      double vk = v[k];
      double vk1;
      bool cooperated = false;
      if (previous_cooperated) {
        // Sandwiched: E_k keeps the speed its earlier pair gave it; E_k+1 is greedy.
        vk1 = GreedySpeed(pursuit, Step(pursuit, state, ek, vk), ek1, sc.u_min, sc.u_max);
      } else {
        const double gk = GreedySpeed(pursuit, state, ek, sc.u_min, sc.u_max);
        const double gk1 =
            GreedySpeed(pursuit, Step(pursuit, state, ek, gk), ek1, sc.u_min, sc.u_max);
        const double greedy = PairTime(pursuit, state, ek, ek1, gk, gk1);
        const double case1 = PairTime(pursuit, state, ek, ek1, sc.u_min, sc.u_max);
        const double case2 = PairTime(pursuit, state, ek, ek1, sc.u_max, sc.u_min);
        vk = gk;
        vk1 = gk1;
        double best = greedy;
        // Cooperation must be better by more than rounding: when both captures of the pair
        // are from below, the pair total is the same for either first speed, and a bare
        // `>` would let the last bit decide (and, through the sandwich rule, the rest).
        const double tie = 1e-12 * std::max(1.0, state.time + greedy);
        if (case1 > best + tie && !(gk == sc.u_min && gk1 == sc.u_max)) {
          best = case1;
          vk = sc.u_min;
          vk1 = sc.u_max;
          cooperated = true;
        }
        if (case2 > best + tie && !(gk == sc.u_max && gk1 == sc.u_min)) {
          vk = sc.u_max;
          vk1 = sc.u_min;
          cooperated = true;
        }
      }
      v[k] = vk;
      v[k + 1] = vk1;
      previous_cooperated = cooperated;
      state = Step(pursuit, state, ek, vk);
    }
    if (v == before) break;
  }
  return result;
}

}  // namespace evasion::internal
