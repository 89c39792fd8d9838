// SPDX-License-Identifier: Apache-2.0
// Internals of the EMHP solver (evasion/tour.h), shared by its files: validation and
// result helpers (emhp.cc), k-d tree neighbour lists and the greedy-edge construction
// (emhp_construct.cc). Pure functions on value types; thread-safe.
#ifndef EVASION_TOUR_EMHP_INTERNAL_H_
#define EVASION_TOUR_EMHP_INTERNAL_H_

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "evasion/tour.h"
#include "internal/solvers.h"

namespace evasion::tour_internal {

inline constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
inline constexpr double kInf = std::numeric_limits<double>::infinity();

inline double Dist(Point a, Point b) {
  const double dx = a.x - b.x;
  const double dy = a.y - b.y;
  return std::sqrt(dx * dx + dy * dy);
}

// Points, options and the end-point indices (the InvalidArgument messages of SolveEmhp).
absl::Status ValidateEmhp(absl::Span<const Point> points, const EmhpOptions& options);

// length (+ end_weight_y * y_last for a free end).
double EmhpObjective(absl::Span<const Point> points, absl::Span<const std::size_t> order,
                     const EmhpOptions& options);

// The result for `order`, with length and objective recomputed from it.
EmhpPath FinishEmhp(absl::Span<const Point> points, std::vector<std::size_t> order,
                    const EmhpOptions& options, bool optimal);

// The tour representation of the local search (PathSearch, emhp_search.h). kAuto takes the
// two-level list (two_level_tour.h) from kTwoLevelMinPoints points on and the array
// (array_tour.h) below: where the flips are short the array's two memory reads per Next
// beat the list's three, and from about 5 * 10^5 points the list's cheaper long flips
// give more kicks per second (BM_PathTour in benchmarks/core_bench.cc measures it;
// docs/benchmarks.md). The other two are for that benchmark.
enum class TourChoice { kAuto, kArray, kTwoLevel };
inline constexpr std::size_t kTwoLevelMinPoints = 500000;

// HeuristicEmhp (evasion/tour.h) on the given tour representation.
absl::StatusOr<EmhpPath> HeuristicEmhpOn(absl::Span<const Point> points, const EmhpOptions& options,
                                         TourChoice tour);

// Paths with at most 3 points, by enumeration (optimal).
EmhpPath TinyEmhp(absl::Span<const Point> points, const EmhpOptions& options);

// The points' bounding box (infinite bounds the wrong way round for no points).
struct Box {
  double xmin = kInf, xmax = -kInf, ymin = kInf, ymax = -kInf;
};
inline Box BoundingBox(const std::vector<Point>& pts) {
  Box b;
  for (const Point& p : pts) {
    b.xmin = std::min(b.xmin, p.x);
    b.xmax = std::max(b.xmax, p.x);
    b.ymin = std::min(b.ymin, p.y);
    b.ymax = std::max(b.ymax, p.y);
  }
  return b;
}

// A permutation of 0..m-1 (new index -> old index) that sorts the points along a Hilbert
// curve over their bounding box (ties by index), so that points near in the plane get near
// indices and the search's arrays are read with cache locality (Bartholdi and Platzman's
// space-filling-curve order, used here as a numbering, not as a tour).
std::vector<std::size_t> HilbertOrder(const std::vector<Point>& pts);

// k nearest other points of every point (k-d tree), nearest first, ties by index, as a
// flat m*k array. REQUIRES: 1 <= k < pts.size().
std::vector<uint32_t> NeighbourLists(const std::vector<Point>& pts, std::size_t k);

// Greedy-edge path: greedy matching on the candidate edges (start and a fixed end keep
// degree <= 1, no cycles, the start and end fragments are never joined early), then the
// fragments chained by nearest free endpoint from the start, the end's fragment last.
// `end` is kNone for a free end. Returns the path, start first (end last when fixed).
absl::StatusOr<std::vector<std::size_t>> GreedyPath(const std::vector<Point>& pts,
                                                    const std::vector<uint32_t>& nbr, std::size_t k,
                                                    std::size_t start, std::size_t end,
                                                    internal::InterruptPoller& poller);

}  // namespace evasion::tour_internal

#endif  // EVASION_TOUR_EMHP_INTERNAL_H_
