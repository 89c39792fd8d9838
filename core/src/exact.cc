// SPDX-License-Identifier: Apache-2.0
// EXACT: forward sweep over the Pareto frontier of reachable pursuer states.
//
// After capture k write the state as (a, b) = (T - P, T + P). One Manhattan stage at speed
// v maps (a, b) to (max(a0, γ_v b0 - 2y/(1+v)), max(b0, β_v a0 + 2y/(1-v))) with
// a0 = a + Δx, b0 = b + Δx; the map is non-decreasing in a and b and T_n = (a + b) / 2, so a
// state dominated in both coordinates can never lead to a longer total, and only the two
// extreme speeds need to be branched on (docs/exact.md has the proof, which also covers
// Euclidean pursuit for the dominance step). The frontier is usually tiny (<= 3 states).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "absl/strings/str_cat.h"
#include "evasion/checks.h"
#include "evasion/field_error.h"
#include "internal/solvers.h"

namespace evasion::internal {
namespace {

struct Node {
  double t;         // capture time T
  double p;         // pursuer height P
  double a;         // T - P
  double b;         // T + P
  uint32_t parent;  // index into the previous stage's frontier
  uint8_t bit;      // 0 = u_min, 1 = u_max
};

}  // namespace

absl::StatusOr<FrontierResult> FrontierSweep(const Scenario& sc, const StrategyOptions& opt) {
  const std::size_t n = sc.evaders.size();
  InterruptPoller poller(opt.interrupt);
  // Every stage's frontier, back to back; stage k starts at offsets[k]. One flat vector
  // keeps the sweep free of per-stage allocations.
  std::vector<Node> history;
  std::vector<std::size_t> offsets(n + 1, 0);
  history.reserve(3 * n);
  std::vector<Node> frontier{{0.0, sc.pursuer.y, -sc.pursuer.y, sc.pursuer.y, 0, 0}};
  std::vector<Node> candidates;
  Point from{sc.pursuer.x, 0.0};
  FrontierResult result;
  for (std::size_t k = 0; k < n; ++k) {
    const Point e = sc.evaders[k];
    candidates.clear();
    for (uint32_t i = 0; i < frontier.size(); ++i) {
      EVASION_RETURN_IF_ERROR(poller.Tick());
      const double t = frontier[i].t;
      const double p = frontier[i].p;
      for (uint8_t bit = 0; bit < 2; ++bit) {
        const double v = bit ? sc.u_max : sc.u_min;
        // Stepping through the stage formula (rather than the (a, b) map) keeps EXACT and
        // Evaluate() on the same arithmetic path, so their totals agree to rounding.
        const Stage s = PursuitStage(opt.pursuit, PursuerState{t, Point{from.x, p}}, e, v);
        const double t2 = t + s.duration;
        const double p2 = s.point.y;
        if (!std::isfinite(t2) || !std::isfinite(p2) || !std::isfinite(t2 + std::abs(p2))) {
          return OverflowError(k);
        }
        candidates.push_back(Node{t2, p2, t2 - p2, t2 + p2, i, bit});
      }
    }
    // Keep the states not dominated in both coordinates: sort by a descending (b descending
    // on ties) and keep each state whose b beats every b seen so far.
    std::sort(candidates.begin(), candidates.end(),
              [](const Node& x, const Node& y) { return x.a != y.a ? x.a > y.a : x.b > y.b; });
    frontier.clear();
    double best_b = -INFINITY;
    for (const Node& c : candidates) {
      if (c.b > best_b) {
        frontier.push_back(c);
        best_b = c.b;
      }
    }
    if (frontier.size() > opt.max_frontier) {
      return FieldError(
          absl::StatusCode::kResourceExhausted, "evaders",
          absl::StrCat("evaders: EXACT frontier reached ", frontier.size(), " states at evader ", k,
                       ", over the limit of ", opt.max_frontier));
    }
    result.frontier_max = std::max(result.frontier_max, frontier.size());
    offsets[k] = history.size();
    history.insert(history.end(), frontier.begin(), frontier.end());
    from = Point{e.x, 0.0};
  }
  // T_n = (a + b) / 2: the frontier state with the latest capture time wins.
  uint32_t best = 0;
  for (uint32_t i = 1; i < frontier.size(); ++i) {
    if (frontier[i].t > frontier[best].t) best = i;
  }
  result.choice.assign(n, 0);
  for (std::size_t k = n; k-- > 0;) {
    const Node& node = history[offsets[k] + best];
    result.choice[k] = node.bit;
    best = node.parent;
  }
  return result;
}

}  // namespace evasion::internal
