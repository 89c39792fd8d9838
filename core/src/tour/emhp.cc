// SPDX-License-Identifier: Apache-2.0
// EMHP entry points (evasion/tour.h): option checks, dispatch to Held-Karp
// (emhp_held_karp.cc) or the heuristic: greedy-edge construction (emhp_construct.cc), a
// 2-opt + Or-opt descent, then Lin-Kernighan with chained double-bridge kicks
// (emhp_search.cc) under a kick count or a wall-time budget, on an array tour or, from
// kTwoLevelMinPoints on, a two-level list (two_level_tour.h).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "evasion/checks.h"
#include "evasion/tour.h"
#include "internal/solvers.h"
#include "tour/emhp_internal.h"
#include "tour/emhp_search.h"
#include "tour/two_level_tour.h"

namespace evasion {
namespace tour_internal {
namespace {

absl::Status ValidatePoints(absl::Span<const Point> points) {
  if (points.empty()) return absl::InvalidArgumentError("points must not be empty");
  return evasion::ValidatePoints(points, "points");
}

}  // namespace

absl::Status ValidateEmhp(absl::Span<const Point> points, const EmhpOptions& options) {
  EVASION_RETURN_IF_ERROR(options.Validate());
  EVASION_RETURN_IF_ERROR(ValidatePoints(points));
  if (options.start >= points.size()) {
    return absl::InvalidArgumentError(absl::StrCat("start must be < the number of points (",
                                                   points.size(), ", got ", options.start, ")"));
  }
  if (options.end.has_value()) {
    if (*options.end >= points.size()) {
      return absl::InvalidArgumentError(absl::StrCat("end must be < the number of points (",
                                                     points.size(), ", got ", *options.end, ")"));
    }
    if (*options.end == options.start && points.size() > 1) {
      return absl::InvalidArgumentError(
          absl::StrCat("end must differ from start (both ", options.start, ")"));
    }
  }
  return absl::OkStatus();
}

double EmhpObjective(absl::Span<const Point> points, absl::Span<const std::size_t> order,
                     const EmhpOptions& options) {
  double value = PathLength(points, order);
  if (!options.end.has_value()) value += options.end_weight_y * points[order.back()].y;
  return value;
}

EmhpPath FinishEmhp(absl::Span<const Point> points, std::vector<std::size_t> order,
                    const EmhpOptions& options, bool optimal) {
  EmhpPath path;
  path.length = PathLength(points, order);
  path.objective = EmhpObjective(points, order, options);
  path.order = std::move(order);
  path.optimal = optimal;
  return path;
}

EmhpPath TinyEmhp(absl::Span<const Point> points, const EmhpOptions& options) {
  const std::size_t m = points.size();
  std::vector<std::size_t> rest;
  for (std::size_t i = 0; i < m; ++i) {
    if (i != options.start && (!options.end || i != *options.end)) rest.push_back(i);
  }
  std::vector<std::size_t> best;
  double best_value = kInf;
  do {
    std::vector<std::size_t> order{options.start};
    order.insert(order.end(), rest.begin(), rest.end());
    if (options.end && m > 1) order.push_back(*options.end);
    const double value = EmhpObjective(points, order, options);
    // The first order is kept even when its value is not finite (coordinates near the
    // range of double): an empty `best` crashed FinishEmhp (found by fuzz_proto_request).
    if (best.empty() || value < best_value) {
      best_value = value;
      best = order;
    }
  } while (std::next_permutation(rest.begin(), rest.end()));
  return FinishEmhp(points, std::move(best), options, true);
}

namespace {

// The local search on the greedy start, then `kicks` chained-LK kicks (until the deadline).
template <class Tour>
absl::StatusOr<std::vector<std::size_t>> Search(
    const std::vector<Point>& pts, const std::vector<uint32_t>& nbr, std::size_t k,
    std::size_t start, std::size_t end, double end_weight_y,
    const std::vector<std::size_t>& initial, std::size_t kicks, uint64_t seed,
    internal::InterruptPoller& poller, Deadline& deadline, SearchCounters& counters) {
  PathSearch<Tour> search(pts, nbr, k, start, end, end_weight_y);
  search.Load(initial);
  // A cheap 2-opt + Or-opt descent first, then Lin-Kernighan from every node.
  search.QueueAll();
  EVASION_RETURN_IF_ERROR(search.Optimize(false, poller, deadline));
  search.QueueAll();
  EVASION_RETURN_IF_ERROR(search.Optimize(true, poller, deadline));
  std::mt19937_64 rng(seed);
  for (std::size_t i = 0; i < kicks && !deadline.Expired(); ++i) {
    EVASION_RETURN_IF_ERROR(search.Kick(rng, poller, deadline));
  }
  counters = search.counters();
  return search.Path();
}

}  // namespace

}  // namespace tour_internal

using tour_internal::Dist;
using tour_internal::kNone;
using tour_internal::ValidateEmhp;

absl::Status EmhpOptions::Validate() const {
  if (!std::isfinite(end_weight_y) || !(std::abs(end_weight_y) < 1.0)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "end_weight_y must be finite with |end_weight_y| < 1 (got ", end_weight_y, ")"));
  }
  if (end.has_value() && end_weight_y != 0.0) {
    return absl::InvalidArgumentError(
        absl::StrCat("end_weight_y must be 0 when end is fixed (got ", end_weight_y, ")"));
  }
  return TourOptions::Validate();
}

absl::Status TourOptions::Validate() const {
  EVASION_RETURN_IF_ERROR(RequireAtMost("exact_max_points", exact_max_points, kHeldKarpMaxPoints));
  EVASION_RETURN_IF_ERROR(RequireInRange("neighbours", neighbours, 2, 64));
  EVASION_RETURN_IF_ERROR(
      RequireInRange("kicks_per_point", kicks_per_point, 0.0, kMaxKicksPerPoint));
  return RequireInRange("time_limit_seconds", time_limit_seconds, 0.0, kMaxTourTimeLimitSeconds);
}

double PathLength(absl::Span<const Point> points, absl::Span<const std::size_t> order) {
  double length = 0.0;
  for (std::size_t i = 1; i < order.size(); ++i) {
    length += Dist(points[order[i - 1]], points[order[i]]);
  }
  return length;
}

absl::StatusOr<EmhpPath> SolveEmhp(absl::Span<const Point> points, const EmhpOptions& options) {
  EVASION_RETURN_IF_ERROR(ValidateEmhp(points, options));
  if (points.size() <= options.exact_max_points) return HeldKarpEmhp(points, options);
  return HeuristicEmhp(points, options);
}

absl::StatusOr<EmhpPath> HeuristicEmhp(absl::Span<const Point> points, const EmhpOptions& options) {
  return tour_internal::HeuristicEmhpOn(points, options, tour_internal::TourChoice::kAuto);
}

absl::StatusOr<EmhpPath> tour_internal::HeuristicEmhpOn(absl::Span<const Point> points,
                                                        const EmhpOptions& options,
                                                        TourChoice tour) {
  const auto started = std::chrono::steady_clock::now();
  EVASION_RETURN_IF_ERROR(ValidateEmhp(points, options));
  const std::size_t m = points.size();
  if (m <= 3) return tour_internal::TinyEmhp(points, options);
  const bool timed = options.time_limit_seconds > 0.0;
  const double planned =
      options.kicks_per_point * static_cast<double>(std::max<std::size_t>(m, 100));
  if (!timed && planned > static_cast<double>(options.max_kicks)) {
    return absl::ResourceExhaustedError(
        absl::StrCat("kicks_per_point: ", options.kicks_per_point, " * max(m, 100) = ", planned,
                     " kicks exceeds max_kicks (", options.max_kicks, ")"));
  }
  internal::InterruptPoller poller(options.interrupt, 1024);
  EVASION_RETURN_IF_ERROR(poller.Check());
  tour_internal::Deadline deadline;
  if (timed) {
    deadline = tour_internal::Deadline(
        started + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                      std::chrono::duration<double>(options.time_limit_seconds)));
  }
  // The search runs on the points renumbered along a Hilbert curve (cache locality: at
  // 10^5 points its arrays outgrow the caches); `perm` maps its indices back.
  const std::vector<Point> given(points.begin(), points.end());
  const std::vector<std::size_t> perm = tour_internal::HilbertOrder(given);
  std::vector<std::size_t> renumbered(m);
  std::vector<Point> pts(m);
  for (std::size_t i = 0; i < m; ++i) {
    renumbered[perm[i]] = i;
    pts[i] = given[perm[i]];
  }
  const std::size_t start = renumbered[options.start];
  const std::size_t k = std::min<std::size_t>(options.neighbours, m - 1);
  const std::vector<uint32_t> nbr = tour_internal::NeighbourLists(pts, k);
  const std::size_t end = options.end ? renumbered[*options.end] : kNone;
  absl::StatusOr<std::vector<std::size_t>> initial =
      tour_internal::GreedyPath(pts, nbr, k, start, end, poller);
  if (!initial.ok()) return initial.status();

  const std::size_t kicks =
      timed ? std::numeric_limits<std::size_t>::max() : static_cast<std::size_t>(planned);
  tour_internal::SearchCounters counters;
  const double end_weight_y = options.end ? 0.0 : options.end_weight_y;
  absl::StatusOr<std::vector<std::size_t>> searched =
      (tour == tour_internal::TourChoice::kAuto ? m >= tour_internal::kTwoLevelMinPoints
                                                : tour == tour_internal::TourChoice::kTwoLevel)
          ? tour_internal::Search<tour_internal::TwoLevelTour>(
                pts, nbr, k, start, end, end_weight_y, *initial, kicks, options.seed, poller,
                deadline, counters)
          : tour_internal::Search<tour_internal::ArrayTour>(pts, nbr, k, start, end, end_weight_y,
                                                            *initial, kicks, options.seed, poller,
                                                            deadline, counters);
  if (!searched.ok()) return searched.status();
  std::vector<std::size_t> order = *std::move(searched);
  for (std::size_t& v : order) v = perm[v];
  EmhpPath path = tour_internal::FinishEmhp(points, std::move(order), options, false);
  path.construction_length = PathLength(pts, *initial);
  path.improving_moves = counters.improving_moves;
  path.kicks = counters.kicks;
  return path;
}

Point TranslationalMap(Point p, double v) {
  const double w = 1.0 - v * v;
  return Point{p.x / std::sqrt(w), p.y / w};
}

}  // namespace evasion
