// SPDX-License-Identifier: Apache-2.0
// Euclidean and translational minimum Hamiltonian paths (paper Sec. IV, Lemma "Length of
// TMHP tour", after Hammar & Nilsson) and the capture tour of the upper-bound proof.
// EMHP: exact Held-Karp DP for small m, otherwise greedy-edge construction, then
// Lin-Kernighan-style local search (variable-depth 2-opt chains with Lin and Kernighan's
// alternate 3-opt first step, Or-opt, k-d tree neighbour lists, don't-look bits) with
// chained local double-bridge kicks, under a kick count or a wall-time budget. Pure functions on
// value types; thread-safe; no global state.
#ifndef EVASION_TOUR_H_
#define EVASION_TOUR_H_

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "evasion/interrupt.h"
#include "evasion/model.h"

namespace evasion {

// Held-Karp refuses more points than this (2^(m-1) (m-1) doubles of memory).
inline constexpr std::size_t kHeldKarpMaxPoints = 16;
// Upper limit of TourOptions::kicks_per_point (and of the API's max_passes, which sets it).
inline constexpr double kMaxKicksPerPoint = 100.0;
// Upper limit of TourOptions::time_limit_seconds (one day).
inline constexpr double kMaxTourTimeLimitSeconds = 86400.0;

// Search effort of the EMHP solver, shared by the TMHP and capture-tour solvers.
struct TourOptions {
  // Held-Karp (proven optimal) when m <= this. REQUIRES: <= kHeldKarpMaxPoints.
  // Default: 12.
  std::size_t exact_max_points = 12;
  // Neighbour-list size for the local search. REQUIRES: 2 <= neighbours <= 64. Default: 10.
  int neighbours = 10;
  // Chained Lin-Kernighan kicks after the first local optimum (a local double bridge,
  // then local search from its endpoints, undone unless the objective improves), as a
  // multiple of max(m, 100). 0 disables them. Not used when time_limit_seconds > 0.
  // REQUIRES: finite, 0 <= kicks_per_point <= kMaxKicksPerPoint. Default: 0.1 (about 0.2 s of
  // CPU at m = 10^4 and 1.8 s at 10^5 on an idle core, L/sqrt(mA) 0.728 and 0.724;
  // docs/benchmarks.md).
  double kicks_per_point = 0.1;
  // A kick count kicks_per_point * max(m, 100) above this is refused (ResourceExhausted
  // naming kicks_per_point), never silently capped. Default: no limit.
  std::size_t max_kicks = std::numeric_limits<std::size_t>::max();
  // Seed of the kick positions; the same seed gives the same path. Default: 1.
  uint64_t seed = 1;
  // Optional; polled during construction and local search.
  Interrupt interrupt;
  // Wall-time budget of each EMHP solve in seconds, from the start of the call (of the
  // whole call for ComputeCaptureTour, which splits it between its two solves); 0 means
  // none. When > 0 the kicks go on until the time is up (kicks_per_point is not used) and
  // the search returns its best path at the limit. Held-Karp (m <= exact_max_points)
  // ignores it. REQUIRES: finite, 0 <= time_limit_seconds <= kMaxTourTimeLimitSeconds.
  // Default: 0.
  double time_limit_seconds = 0.0;

  absl::Status Validate() const;
};

// An EMHP problem: the search effort plus the end-point rules.
struct EmhpOptions : TourOptions {
  // Index of the fixed first point. REQUIRES: < points.size(). Default: 0.
  std::size_t start = 0;
  // When set, the path must end at this index (REQUIRES: != start unless m == 1).
  // Default: free end.
  std::optional<std::size_t> end;
  // Free end only: the objective is length + end_weight_y * points[last].y. TMHP uses
  // v (the drift term v (y_f - y_s)/(1-v^2) in mapped coordinates). REQUIRES: finite,
  // |end_weight_y| < 1 (keeps the objective a metric-like path cost). Default: 0.
  double end_weight_y = 0.0;

  // The end-point rules, then TourOptions::Validate().
  absl::Status Validate() const;
};

struct EmhpPath {
  std::vector<std::size_t> order;    // every index once; order.front() == start
  double length = 0.0;               // Euclidean length of the path
  double objective = 0.0;            // length (+ end_weight_y * y_last for a free end)
  bool optimal = false;              // Held-Karp, or m <= 3
  double construction_length = 0.0;  // heuristic only: greedy-edge path length
  std::size_t improving_moves = 0;   // heuristic only
  std::size_t kicks = 0;             // heuristic only
};

// Dispatches to Held-Karp when m <= exact_max_points, else the heuristic.
// Errors: InvalidArgument for an empty set, non-finite points or bad options.
absl::StatusOr<EmhpPath> SolveEmhp(absl::Span<const Point> points, const EmhpOptions& options);
// Exact; refuses m > kHeldKarpMaxPoints (ResourceExhausted).
absl::StatusOr<EmhpPath> HeldKarpEmhp(absl::Span<const Point> points, const EmhpOptions& options);
// Heuristic for any m >= 1 (never claims optimality for m > 3).
absl::StatusOr<EmhpPath> HeuristicEmhp(absl::Span<const Point> points, const EmhpOptions& options);

double PathLength(absl::Span<const Point> points, absl::Span<const std::size_t> order);

// C_v(x, y) = (x / sqrt(1 - v^2), y / (1 - v^2)). REQUIRES: 0 <= v < 1.
Point TranslationalMap(Point p, double v);

// A TMHP from a fixed start (a point translating with the targets, or the pursuer's
// position at the moment the chase starts) through every target, free end.
struct TmhpPath {
  std::vector<std::size_t> order;  // indices into the targets, capture order
  double drift = 0.0;              // v (y_f - y_s) / (1 - v^2), initial coordinates
  double emhp_length = 0.0;        // L_E of the mapped path
  double time = 0.0;               // drift + emhp_length
  bool optimal = false;            // the EMHP was solved exactly
  std::size_t kicks = 0;           // the EMHP heuristic's kicks (0 when exact)
};

// The lemma's time for a given order: v (y_f - y_s)/(1 - v^2) + L_E(C_v(...)). For
// straight-line (time-optimal) intercepts this is exact, not only a bound: in the frame
// moving with the targets each leg is the Euclidean stage with a constant offset, and
// the v*dy terms telescope (docs/upper-bound.md). An empty order gives 0.
double TmhpTime(Point start, absl::Span<const Point> targets, absl::Span<const std::size_t> order,
                double v);

// Minimises the TMHP time (the drift term depends on the free end, so it is part of the
// EMHP objective through EmhpOptions::end_weight_y = v). REQUIRES: 0 < v < 1.
absl::StatusOr<TmhpPath> SolveTmhp(Point start, absl::Span<const Point> targets, double v,
                                   const TourOptions& options);

// Direct simulation: the pursuer starts at `pursuer` at time 0 and intercepts
// evaders[order[k]] (initial position at time 0, speed speeds[order[k]]) in turn by
// straight-line pursuit: Evaluate(kEuclidean) of the evaders in capture order, so the
// stages are evasion::EuclideanStage. Intercept::evader is the original index. Errors:
// InvalidArgument for indices (names "order"), then Evaluate's errors, whose indices are
// positions in `order`. An empty order gives an empty schedule.
absl::StatusOr<Schedule> SimulateTour(Point pursuer, absl::Span<const Point> evaders,
                                      absl::Span<const double> speeds,
                                      absl::Span<const std::size_t> order);

// The capture tour of the upper-bound proof.
struct CaptureTourResult {
  std::vector<std::size_t> order;  // fast group, then slow group
  std::size_t n_fast = 0;
  double t_fast = 0.0;        // TMHP time of the u_max group from the pursuer's start
  double t_transition = 0.0;  // first u_min capture after the fast group
  double t_slow = 0.0;        // TMHP time of the remaining u_min evaders
  double total_time = 0.0;    // t_fast + t_transition + t_slow (lemma formulas)
  Schedule simulated;         // SimulateTour of `order`; simulated.total_time
  bool fast_optimal = false;
  bool slow_optimal = false;
  std::size_t kicks = 0;  // kicks of both groups' EMHP heuristics (0 when both exact)
};

// fast[i] says evader i moves at u_max (else u_min). The u_max group is taken by TMHP from
// the pursuer's start (free end); the pursuer's position at the end of it, shifted back
// by u_min * t_fast, is the start of the u_min group's TMHP (free end), whose first leg
// is the transition. options.time_limit_seconds > 0 is the budget of the whole call:
// the u_max group's solve gets time_limit_seconds * n_fast / n, the u_min group's what is
// left of it (at least 1 ns). Errors: InvalidArgument (sizes, finiteness, speed rules,
// Scenario::Validate wording), the interrupt's status when it fires.
absl::StatusOr<CaptureTourResult> ComputeCaptureTour(Point pursuer, absl::Span<const Point> evaders,
                                                     const std::vector<bool>& fast, double u_min,
                                                     double u_max, const TourOptions& options);

}  // namespace evasion

#endif  // EVASION_TOUR_H_
