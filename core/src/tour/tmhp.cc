// SPDX-License-Identifier: Apache-2.0
// Translational minimum Hamiltonian paths, the capture tour of the upper-bound proof and
// the direct simulation used to check them (evasion/tour.h).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "evasion/checks.h"
#include "evasion/field_error.h"
#include "evasion/tour.h"

namespace evasion {
namespace {

absl::Status ValidateSpeed(double v, const char* field) {
  return RequireInOpenRange(field, v, 0, 1);  // NaN and the infinities fail too
}

EmhpOptions ToEmhp(const TourOptions& options, double v) {
  EmhpOptions e;
  static_cast<TourOptions&>(e) = options;
  e.start = 0;
  e.end_weight_y = v;
  return e;
}

// One leg of the lemma: from a point co-moving with the target, offset (dx, dy).
double Leg(Point from, Point to, double v) {
  const double w = 1.0 - v * v;
  const Point a = TranslationalMap(from, v), b = TranslationalMap(to, v);
  return v * (to.y - from.y) / w + std::hypot(b.x - a.x, b.y - a.y);
}

}  // namespace

double TmhpTime(Point start, absl::Span<const Point> targets, absl::Span<const std::size_t> order,
                double v) {
  if (order.empty()) return 0.0;
  const double w = 1.0 - v * v;
  double length = 0.0;
  Point prev = TranslationalMap(start, v);
  for (std::size_t i : order) {
    const Point cur = TranslationalMap(targets[i], v);
    length += std::hypot(cur.x - prev.x, cur.y - prev.y);
    prev = cur;
  }
  return v * (targets[order.back()].y - start.y) / w + length;
}

absl::StatusOr<TmhpPath> SolveTmhp(Point start, absl::Span<const Point> targets, double v,
                                   const TourOptions& options) {
  EVASION_RETURN_IF_ERROR(ValidateSpeed(v, "v"));
  EVASION_RETURN_IF_ERROR(options.Validate());
  EVASION_RETURN_IF_ERROR(ValidatePoint(start, "start"));
  EVASION_RETURN_IF_ERROR(ValidatePoints(targets, "targets"));
  TmhpPath out;
  if (targets.empty()) {
    out.optimal = true;
    return out;
  }
  std::vector<Point> mapped;
  mapped.reserve(targets.size() + 1);
  mapped.push_back(TranslationalMap(start, v));
  for (const Point& p : targets) mapped.push_back(TranslationalMap(p, v));
  absl::StatusOr<EmhpPath> path = SolveEmhp(mapped, ToEmhp(options, v));
  if (!path.ok()) return path.status();
  out.order.reserve(targets.size());
  for (std::size_t i = 1; i < path->order.size(); ++i) out.order.push_back(path->order[i] - 1);
  out.emhp_length = path->length;
  out.drift = v * (targets[out.order.back()].y - start.y) / (1.0 - v * v);
  out.time = out.drift + out.emhp_length;
  out.optimal = path->optimal;
  out.kicks = path->kicks;
  return out;
}

absl::StatusOr<Schedule> SimulateTour(Point pursuer, absl::Span<const Point> evaders,
                                      absl::Span<const double> speeds,
                                      absl::Span<const std::size_t> order) {
  std::vector<bool> seen(evaders.size(), false);
  for (std::size_t k = 0; k < order.size(); ++k) {
    if (order[k] >= evaders.size()) {
      return InvalidFieldError("order", absl::StrCat("order[", k, "] must be < ", evaders.size(),
                                                     " (got ", order[k], ")"));
    }
    if (seen[order[k]]) {
      return InvalidFieldError("order", absl::StrCat("order[", k, "] repeats evader ", order[k]));
    }
    seen[order[k]] = true;
  }
  if (order.empty()) return Schedule{};
  // Replay is Evaluate on the evaders in capture order (straight-line stages).
  std::vector<Point> chased(order.size());
  std::vector<double> chased_speeds(order.size());
  if (speeds.size() == evaders.size()) {
    for (std::size_t k = 0; k < order.size(); ++k) {
      chased[k] = evaders[order[k]];
      chased_speeds[k] = speeds[order[k]];
    }
  }
  absl::StatusOr<Schedule> schedule =
      speeds.size() == evaders.size()
          ? Evaluate(pursuer, chased, chased_speeds, Pursuit::kEuclidean)
          : Evaluate(pursuer, evaders, speeds, Pursuit::kEuclidean);  // the count error
  if (!schedule.ok()) return schedule.status();
  for (Intercept& ic : schedule->intercepts) ic.evader = order[ic.evader];
  return schedule;
}

absl::StatusOr<CaptureTourResult> ComputeCaptureTour(Point pursuer, absl::Span<const Point> evaders,
                                                     const std::vector<bool>& fast, double u_min,
                                                     double u_max, const TourOptions& options) {
  Scenario scenario;
  scenario.pursuer = pursuer;
  scenario.evaders.assign(evaders.begin(), evaders.end());
  scenario.u_min = u_min;
  scenario.u_max = u_max;
  EVASION_RETURN_IF_ERROR(scenario.Validate());
  if (fast.size() != evaders.size()) {
    return InvalidFieldError(
        "fast", absl::StrCat("fast must have one entry per evader (got ", fast.size(), " for ",
                             evaders.size(), " evaders)"));
  }
  EVASION_RETURN_IF_ERROR(options.Validate());

  std::vector<std::size_t> fast_idx, slow_idx;
  std::vector<Point> fast_pts, slow_pts;
  for (std::size_t i = 0; i < evaders.size(); ++i) {
    (fast[i] ? fast_idx : slow_idx).push_back(i);
    (fast[i] ? fast_pts : slow_pts).push_back(evaders[i]);
  }
  // One budget for the call: the u_max group's share is by point count, the u_min group
  // gets what is left. A share never becomes 0, which would mean no limit.
  const auto started = std::chrono::steady_clock::now();
  const bool timed = options.time_limit_seconds > 0.0;
  constexpr double kMinShareSeconds = 1e-9;
  TourOptions fast_options = options;
  if (timed) {
    fast_options.time_limit_seconds = std::max(
        kMinShareSeconds, options.time_limit_seconds * static_cast<double>(fast_idx.size()) /
                              static_cast<double>(evaders.size()));
  }
  CaptureTourResult out;
  out.n_fast = fast_idx.size();
  Point position = pursuer;
  out.fast_optimal = true;
  if (!fast_pts.empty()) {
    absl::StatusOr<TmhpPath> tour = SolveTmhp(pursuer, fast_pts, u_max, fast_options);
    if (!tour.ok()) return tour.status();
    out.t_fast = tour->time;
    out.fast_optimal = tour->optimal;
    out.kicks += tour->kicks;
    for (std::size_t j : tour->order) out.order.push_back(fast_idx[j]);
    const Point last = fast_pts[tour->order.back()];
    position = Point{last.x, last.y + u_max * out.t_fast};
  }
  out.slow_optimal = true;
  if (!slow_pts.empty()) {
    // The pursuer's position at t_fast, as the initial position of a point that moves
    // with the u_min group: the group's TMHP from there is the rest of the chase.
    const Point start{position.x, position.y - u_min * out.t_fast};
    TourOptions slow_options = options;
    if (timed) {
      const std::chrono::duration<double> spent = std::chrono::steady_clock::now() - started;
      slow_options.time_limit_seconds =
          std::max(kMinShareSeconds, options.time_limit_seconds - spent.count());
    }
    absl::StatusOr<TmhpPath> tour = SolveTmhp(start, slow_pts, u_min, slow_options);
    if (!tour.ok()) return tour.status();
    out.t_transition = Leg(start, slow_pts[tour->order.front()], u_min);
    out.t_slow = tour->time - out.t_transition;
    out.slow_optimal = tour->optimal;
    out.kicks += tour->kicks;
    for (std::size_t j : tour->order) out.order.push_back(slow_idx[j]);
  }
  out.total_time = out.t_fast + out.t_transition + out.t_slow;
  if (!std::isfinite(out.total_time)) {
    return absl::OutOfRangeError(
        absl::StrCat("total_time exceeds the range of double (t_fast = ", out.t_fast,
                     ", t_transition = ", out.t_transition, ", t_slow = ", out.t_slow, ")"));
  }

  std::vector<double> speeds(evaders.size());
  for (std::size_t i = 0; i < evaders.size(); ++i) speeds[i] = fast[i] ? u_max : u_min;
  absl::StatusOr<Schedule> sim = SimulateTour(pursuer, evaders, speeds, out.order);
  if (!sim.ok()) return sim.status();
  out.simulated = *std::move(sim);
  return out;
}

}  // namespace evasion
