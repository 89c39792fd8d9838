// SPDX-License-Identifier: Apache-2.0
// PlanCapture: the pursuers' side. Chooses which pursuer takes which evader and in which
// order, minimising the makespan when the evaders best-respond with constant speeds in
// [u_min, u_max] (max_j EXACT(order_j), docs/exact.md) or move at known speeds. EXACT is a
// subset DP over Pareto frontiers with branch and bound (docs/plan.md proves it);
// HEURISTIC is construction + local search scored by EXACT. Pure; thread-safe.
#ifndef EVASION_PLAN_H_
#define EVASION_PLAN_H_

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "evasion/interrupt.h"
#include "evasion/model.h"

namespace evasion {

enum class PlanMethod { kAuto, kExact, kHeuristic };

const char* PlanMethodName(PlanMethod m);

struct PlanProblem {
  // REQUIRES: at least one; finite coordinates.
  std::vector<Point> pursuers;
  // REQUIRES: at least one; finite coordinates. Any order: the plan chooses.
  std::vector<Point> evaders;
  // REQUIRES: 0 < u_min < u_max < 1 (also in known-speeds mode, where the worst case of
  // the plan is reported beside the makespan).
  double u_min = 0.0;
  double u_max = 0.0;
  // Default: Manhattan.
  Pursuit pursuit = Pursuit::kManhattan;
  // Empty: worst case over [u_min, u_max]. Else one per evader, each in [u_min, u_max].
  std::vector<double> speeds;

  bool known_speeds() const { return !speeds.empty(); }
  // Names the field: "pursuers", "speeds", "evaders[3].y", "u_max", ...
  absl::Status Validate() const;
};

struct PlanOptions {
  // Default: automatic (EXACT when the instance fits the EXACT limits, else HEURISTIC).
  PlanMethod method = PlanMethod::kAuto;
  // Seed of the heuristic's perturbations; the same seed gives the same plan. Default: 0.
  uint64_t seed = 0;
  // EXACT refuses more evaders than this with one pursuer. REQUIRES: 1..24. Default: 16.
  std::size_t max_exact_evaders = 16;
  // EXACT refuses more evaders than this with two or more pursuers (one subset DP per
  // distinct pursuer position, then a 3^n combination). REQUIRES: 1..20. Default: 12.
  std::size_t max_exact_evaders_multi = 12;
  // EXACT refuses to keep more than this many frontiers in all (memory bound: 8 bytes of
  // back-pointer each, plus two layers of states). Default: 2^25.
  std::size_t max_exact_frontiers = std::size_t{1} << 25;
  // HEURISTIC refuses more evaders than this. Default: 20000.
  std::size_t max_heuristic_evaders = 20'000;
  // Any method refuses more pursuers than this. Default: 64.
  std::size_t max_pursuers = 64;
  // HEURISTIC effort: perturbation rounds ("kicks") after the first local optimum (at most
  // max(8, 30000 / n^2) of them; 30 when only bounding EXACT), and a
  // cap on stage evaluations (a work budget rather than a clock, so that a seed always
  // gives the same plan). Default: 300 kicks, 2e8 stage evaluations.
  std::size_t heuristic_kicks = 300;
  uint64_t heuristic_work = 200'000'000;
  // Neighbour-list size of the local search on large instances. REQUIRES: 2..64.
  // Default: 10.
  int neighbours = 10;
  // Optional; polled during the search. When it fires, its status is returned.
  Interrupt interrupt;

  absl::Status Validate() const;
};

struct PursuerRoute {
  std::size_t pursuer = 0;         // index into PlanProblem::pursuers
  std::vector<std::size_t> order;  // evader indices, capture order
  std::vector<double> speeds;      // evaders' speeds against this route, capture order
  Schedule schedule;               // Evaluate() of order/speeds; Intercept::evader is
                                   // the original evader index
  double total_time = 0.0;         // schedule.total_time (0 with no evaders)
  double worst_case_time = 0.0;    // EXACT of this order (equals total_time in the
                                   // worst-case mode)
};

struct PlanResult {
  std::vector<PursuerRoute> routes;  // one per pursuer, in pursuer order
  double makespan = 0.0;             // max of total_time
  bool proven_optimal = false;
  std::string optimality_note;
  double lower_bound = 0.0;  // proven lower bound on the optimal makespan
  PlanMethod method_used = PlanMethod::kExact;
  // Known-speeds mode: max of worst_case_time over routes, and its ratio to the makespan
  // (how much worse this plan fares if the evaders play their best constant speeds).
  double worst_case_makespan = 0.0;
  double worst_case_ratio = 0.0;
  // Diagnostics.
  double construction_makespan = 0.0;  // best constructed plan, before local search
  double heuristic_makespan = 0.0;     // after local search (EXACT's upper bound)
  uint64_t nodes_explored = 0;         // EXACT: frontiers built; HEURISTIC: moves scored
  uint64_t frontiers_kept = 0;         // EXACT: frontiers kept after dominance and bounds
  double construction_seconds = 0.0;
  double search_seconds = 0.0;
  double exact_seconds = 0.0;
};

absl::StatusOr<PlanResult> PlanCapture(const PlanProblem& problem, const PlanOptions& options);

// The value of one route as the plan scores it: the EXACT worst case, or in known-speeds
// mode the capture time at the given speeds. `order` indexes problem.evaders. An empty
// order gives 0. Used for baselines (the given order, nearest neighbour) and tests.
absl::StatusOr<double> RouteTime(const PlanProblem& problem, std::size_t pursuer,
                                 absl::Span<const std::size_t> order);

// Nearest-neighbour order by Euclidean distance between initial positions, from `start`
// (ties: lower index). The baseline of `evasion experiment plan`.
std::vector<std::size_t> NearestNeighbourOrder(Point start, absl::Span<const Point> evaders);

}  // namespace evasion

#endif  // EVASION_PLAN_H_
