// SPDX-License-Identifier: Apache-2.0
// Internal pieces of PlanCapture shared by the EXACT DP and the heuristic: one capture
// stage applied to a whole Pareto frontier of pursuer states (docs/exact.md's sweep, one
// step), the frontier-containment test behind the DP's dominance rule (docs/plan.md,
// Lemma 1), and the two searches. Thread-safe; no state.
#ifndef EVASION_PLAN_PLAN_INTERNAL_H_
#define EVASION_PLAN_PLAN_INTERNAL_H_

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "absl/status/status.h"
#include "absl/types/span.h"
#include "evasion/model.h"
#include "evasion/plan.h"
#include "internal/solvers.h"

namespace evasion::plan_internal {

// Pursuer state right after a capture: time and height (the x is the last evader's).
struct TP {
  double t;
  double p;
  double a() const { return t - p; }
  double b() const { return t + p; }
};

// The speeds an evader may take: {u_min, u_max} in the worst case, {s} when known.
struct SpeedSet {
  double v[2];
  int count;
};

struct Instance {
  std::vector<Point> pursuers;
  std::vector<Point> evaders;
  std::vector<SpeedSet> speeds;  // per evader
  Pursuit pursuit = Pursuit::kManhattan;
};

Instance MakeInstance(const PlanProblem& problem);

// Steps frontier `in` (pursuer at x = from_x) to capture `e` at every speed of `ss` and
// writes the Pareto-maximal states into `out`, sorted by a = T - P descending (so b is
// ascending). Uses the same stage arithmetic as FrontierSweep, so a route's value equals
// EXACT's to the last bit. Returns false if a time is not finite.
inline bool StepFrontier(Pursuit pursuit, double from_x, absl::Span<const TP> in, Point e,
                         const SpeedSet& ss, std::vector<TP>& out) {
  out.clear();
  for (const TP& s : in) {
    for (int k = 0; k < ss.count; ++k) {
      const Stage st = PursuitStage(pursuit, PursuerState{s.t, Point{from_x, s.p}}, e, ss.v[k]);
      const double t2 = s.t + st.duration;
      const double p2 = st.point.y;
      if (!std::isfinite(t2) || !std::isfinite(p2) || !std::isfinite(t2 + std::abs(p2))) {
        return false;
      }
      out.push_back(TP{t2, p2});
    }
  }
  if (out.size() > 1) {
    std::sort(out.begin(), out.end(), [](const TP& x, const TP& y) {
      return x.a() != y.a() ? x.a() > y.a() : x.b() > y.b();
    });
    std::size_t kept = 0;
    double best_b = -INFINITY;
    for (const TP& c : out) {
      if (c.b() > best_b) {
        out[kept++] = c;
        best_b = c.b();
      }
    }
    out.resize(kept);
  }
  return true;
}

inline double MaxT(absl::Span<const TP> f) {
  double m = -INFINITY;
  for (const TP& s : f) m = std::max(m, s.t);
  return m;
}

// True when every state of `lo` is dominated (<= in both a and b) by some state of `hi`,
// i.e. the down-closure of lo lies in that of hi: whatever follows, lo's worst case is no
// later than hi's (docs/plan.md, Lemma 1). Both sorted as StepFrontier leaves them.
inline bool Covers(absl::Span<const TP> hi, absl::Span<const TP> lo) {
  std::size_t q = 0;  // hi[0..q) all have a >= the current lo state's a
  for (const TP& x : lo) {
    while (q < hi.size() && hi[q].a() >= x.a()) ++q;
    // hi is sorted by a descending, so among hi[0..q) the largest b is hi[q-1].b.
    if (q == 0 || hi[q - 1].b() < x.b()) return false;
  }
  return true;
}

// EXACT for one pursuer position over every subset (docs/plan.md, Theorem 2).
struct SubsetDpOptions {
  double upper_bound = INFINITY;  // states whose bound reaches it are pruned
  bool all_subsets = false;       // record opt[S] for every S (several pursuers)
  bool lookahead = false;         // one pursuer: add the farthest remaining evader's
                                  // earliest intercept to the bound
  std::size_t max_frontiers = 0;
};
struct Back {
  uint32_t parent;  // global frontier id, or kNone for the start
  uint32_t last;    // evader captured last
};
inline constexpr uint32_t kNone = 0xffffffffu;
struct SubsetDpResult {
  // Best over the full set: value and frontier id (kNone if nothing beat upper_bound).
  double best = INFINITY;
  uint32_t best_gid = kNone;
  // all_subsets: per mask, the best value and its frontier id (INFINITY / kNone if
  // pruned). opt[0] = 0.
  std::vector<double> opt;
  std::vector<uint32_t> opt_gid;
  std::vector<Back> back;
  uint64_t nodes = 0;
};
absl::Status SubsetDp(const Instance& inst, Point start, const SubsetDpOptions& options,
                      evasion::internal::InterruptPoller& poller, SubsetDpResult* result);
// The capture order that ends in frontier `gid`.
std::vector<std::size_t> OrderOf(const SubsetDpResult& r, uint32_t gid);

// HEURISTIC: routes[j] is pursuer j's order.
struct HeuristicResult {
  std::vector<std::vector<std::size_t>> routes;
  std::vector<double> values;
  double makespan = INFINITY;
  double construction_makespan = INFINITY;
  uint64_t moves = 0;
  double construction_seconds = 0.0;
  double search_seconds = 0.0;
};
absl::StatusOr<HeuristicResult> Heuristic(const Instance& inst, const PlanOptions& options,
                                          std::size_t kicks,
                                          evasion::internal::InterruptPoller& poller);

// Route value (EXACT worst case, or the known-speeds time); INFINITY on overflow.
double RouteValue(const Instance& inst, Point start, absl::Span<const std::size_t> order);

}  // namespace evasion::plan_internal

#endif  // EVASION_PLAN_PLAN_INTERNAL_H_
