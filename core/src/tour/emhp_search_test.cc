// SPDX-License-Identifier: Apache-2.0
// The Lin-Kernighan path search (emhp_search.h) directly: after every phase and during
// the kicks the tour cost recomputed from the array equals the start cost plus the
// search's own bookkeeping (also over chains that began with the alternate 3-opt step),
// the path keeps its fixed ends, and it never gets longer than the greedy start. Seeded
// random sets, fixed and free ends, signed end weights. Also the Hilbert-curve numbering
// (HilbertOrder) against the curve's adjacency property.
#include "tour/emhp_search.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "evasion/tour.h"
#include "gtest/gtest.h"
#include "internal/solvers.h"
#include "internal/test_util.h"
#include "tour/emhp_internal.h"
#include "tour/two_level_tour.h"

namespace evasion::tour_internal {
namespace {

using ::evasion::testing::Uniform;

double Objective(const std::vector<Point>& pts, const std::vector<std::size_t>& order,
                 bool free_end, double w) {
  double l = PathLength(pts, order);
  return free_end ? l + w * pts[order.back()].y : l;
}

void ExpectPath(const std::vector<std::size_t>& order, std::size_t m, std::size_t start,
                std::size_t end) {
  ASSERT_EQ(order.size(), m);
  std::vector<uint8_t> seen(m, 0);
  for (std::size_t i : order) {
    ASSERT_LT(i, m);
    ASSERT_FALSE(seen[i]);
    seen[i] = 1;
  }
  ASSERT_EQ(order.front(), start);
  if (end != kNone) {
    ASSERT_EQ(order.back(), end);
  }
}

// Both tests run on both tour representations. The two-level list's segments hold about
// 0.25 sqrt(m + 1) nodes, at least 8, so at these sizes most moves cross segment
// boundaries.
template <class Tour>
class PathSearchTest : public ::testing::Test {};
using Tours = ::testing::Types<ArrayTour, TwoLevelTour>;
TYPED_TEST_SUITE(PathSearchTest, Tours);

TYPED_TEST(PathSearchTest, BookkeepingMatchesRecomputationAndEndsStayFixed) {
  std::mt19937_64 rng(424242);
  Interrupt none;
  std::size_t alternate_moves = 0;
  for (int trial = 0; trial < 16; ++trial) {
    const std::size_t m = 10 + rng() % 1200;
    std::vector<Point> pts(m);
    // Some trials on a coarse grid: many equal distances and collinear points.
    const bool grid = trial % 4 == 1;
    for (Point& p : pts) {
      p = grid ? Point{std::floor(Uniform(rng, 0, 12)), std::floor(Uniform(rng, 0, 12))}
               : Point{Uniform(rng, 0, 1), Uniform(rng, 0, 1)};
    }
    const std::size_t start = rng() % m;
    std::size_t end = kNone;
    double w = 0.0;
    if (trial % 3 != 2) {
      end = rng() % m;
      if (end == start) end = (end + 1) % m;
    } else {
      w = Uniform(rng, -0.9, 0.9);
    }
    const std::size_t k = 8;
    const std::vector<uint32_t> nbr = NeighbourLists(pts, k);
    internal::InterruptPoller poller(none);
    absl::StatusOr<std::vector<std::size_t>> greedy = GreedyPath(pts, nbr, k, start, end, poller);
    ASSERT_TRUE(greedy.ok()) << greedy.status();
    const double start_objective = Objective(pts, *greedy, end == kNone, w);

    PathSearch<TypeParam> search(pts, nbr, k, start, end, w);
    search.Load(*greedy);
    const double c0 = search.TourCost();
    auto check = [&](const char* phase) {
      SCOPED_TRACE(::testing::Message() << "trial " << trial << " m=" << m << " " << phase);
      EXPECT_NEAR(search.TourCost(), c0 + search.objective_delta(), 1e-9 * (1 + c0));
      const std::vector<std::size_t> order = search.Path();
      ExpectPath(order, m, start, end);
      EXPECT_LE(Objective(pts, order, end == kNone, w), start_objective + 1e-9 * (1 + c0));
    };
    Deadline never;
    search.QueueAll();
    ASSERT_TRUE(search.Optimize(false, poller, never).ok());
    check("2-opt + Or-opt");
    const double after_descent = search.objective_delta();
    search.QueueAll();
    ASSERT_TRUE(search.Optimize(true, poller, never).ok());
    check("Lin-Kernighan");
    EXPECT_LE(search.objective_delta(), after_descent + 1e-12);
    std::mt19937_64 kick_rng(trial);
    double last = search.objective_delta();
    for (std::size_t i = 0; i < m; ++i) {
      ASSERT_TRUE(search.Kick(kick_rng, poller, never).ok());
      // A kick is kept only when it shortens the tour.
      ASSERT_LE(search.objective_delta(), last + 1e-12);
      last = search.objective_delta();
      if (i % 500 == 0) check("kicks");
    }
    check("after kicks");
    EXPECT_EQ(search.counters().kicks, m);
    alternate_moves += search.counters().alternate_moves;
  }
  // The checks above covered LK chains that began with the alternate (3-opt) first step.
  EXPECT_GT(alternate_moves, 100u);
}

// An expired deadline stops the search with a valid path (no error).
TYPED_TEST(PathSearchTest, AnExpiredDeadlineLeavesAValidPath) {
  std::mt19937_64 rng(5);
  const std::size_t m = 4000;
  std::vector<Point> pts(m);
  for (Point& p : pts) p = {Uniform(rng, 0, 1), Uniform(rng, 0, 1)};
  const std::vector<uint32_t> nbr = NeighbourLists(pts, 8);
  Interrupt none;
  internal::InterruptPoller poller(none);
  absl::StatusOr<std::vector<std::size_t>> greedy = GreedyPath(pts, nbr, 8, 7, 9, poller);
  ASSERT_TRUE(greedy.ok());
  PathSearch<TypeParam> search(pts, nbr, 8, 7, 9, 0.0);
  search.Load(*greedy);
  Deadline past(std::chrono::steady_clock::now() - std::chrono::seconds(1));
  search.QueueAll();
  ASSERT_TRUE(search.Optimize(true, poller, past).ok());
  ExpectPath(search.Path(), m, 7, 9);
  EXPECT_NEAR(search.TourCost(), PathLength(pts, *greedy) + search.objective_delta(), 1e-9);
}

// GreedyPath against a plain re-implementation: the candidate pairs (every pair for
// k = m - 1, else the union of the k-nearest lists) sorted by length, an edge taken when both ends
// have room (the start and a fixed end take one) and it closes no cycle and joins no start fragment
// to the end fragment, then the fragments chained from the start by the nearest usable endpoint,
// the end's fragment last. Seeded random sets, free and fixed ends; the orders must be equal (the
// solver sorts float lengths with ties by index, which the reference's doubles match on
// sets without near-equal lengths).
std::vector<std::size_t> ReferenceGreedy(const std::vector<Point>& pts,
                                         const std::vector<uint32_t>& nbr, std::size_t k,
                                         std::size_t start, std::size_t end) {
  const std::size_t m = pts.size();
  std::vector<std::array<std::size_t, 2>> pairs;
  for (std::size_t i = 0; i < m; ++i) {
    for (std::size_t j = i + 1; j < m; ++j) {
      const bool listed = std::count(&nbr[i * k], &nbr[i * k] + k, j) > 0 ||
                          std::count(&nbr[j * k], &nbr[j * k] + k, i) > 0;
      if (listed) pairs.push_back({i, j});
    }
  }
  std::stable_sort(pairs.begin(), pairs.end(), [&](const auto& a, const auto& b) {
    return Dist(pts[a[0]], pts[a[1]]) < Dist(pts[b[0]], pts[b[1]]);
  });
  std::vector<std::size_t> comp(m);
  for (std::size_t i = 0; i < m; ++i) comp[i] = i;
  auto relabel = [&](std::size_t from, std::size_t to) {
    for (std::size_t& c : comp) c = c == from ? to : c;
  };
  std::vector<std::vector<std::size_t>> adj(m);
  auto room = [&](std::size_t v) { return adj[v].size() < ((v == start || v == end) ? 1u : 2u); };
  for (const auto& [a, b] : pairs) {
    if (!room(a) || !room(b) || comp[a] == comp[b]) continue;
    if (end != kNone && ((comp[a] == comp[start] && comp[b] == comp[end]) ||
                         (comp[a] == comp[end] && comp[b] == comp[start]))) {
      continue;
    }
    adj[a].push_back(b);
    adj[b].push_back(a);
    relabel(comp[a], comp[b]);
  }
  std::vector<std::size_t> path;
  std::vector<uint8_t> used(m, 0);  // by component label
  auto walk = [&](std::size_t q) {
    std::size_t prev = kNone, cur = q;
    while (cur != kNone) {
      path.push_back(cur);
      std::size_t next = kNone;
      for (std::size_t w : adj[cur]) next = w != prev ? w : next;
      prev = cur;
      cur = next;
    }
    used[comp[q]] = 1;
  };
  walk(start);
  while (path.size() < m) {
    std::size_t best = kNone;
    std::size_t left = 0;
    for (std::size_t v = 0; v < m; ++v) left += !used[comp[v]] && comp[v] == v;
    for (std::size_t v = 0; v < m; ++v) {
      if (used[comp[v]] || adj[v].size() >= 2 || (v == end && adj[v].size() == 1)) continue;
      if (end != kNone && comp[v] == comp[end] && left > 1) continue;
      if (best == kNone || Dist(pts[path.back()], pts[v]) < Dist(pts[path.back()], pts[best])) {
        best = v;
      }
    }
    walk(best);
  }
  return path;
}

TEST(GreedyPath, EqualsAReferenceGreedyOnTheCandidateEdges) {
  std::mt19937_64 rng(2026);
  Interrupt none;
  internal::InterruptPoller poller(none);
  for (int trial = 0; trial < 60; ++trial) {
    const std::size_t m = 6 + rng() % 60;
    std::vector<Point> pts(m);
    for (Point& p : pts) p = {Uniform(rng, 0, 1), Uniform(rng, 0, 1)};
    const std::size_t start = rng() % m;
    std::size_t end = trial % 2 == 0 ? kNone : rng() % m;
    if (end == start) end = (end + 1) % m;
    const std::size_t k = trial % 3 == 0 ? m - 1 : 2 + trial % 4;
    const std::vector<uint32_t> nbr = NeighbourLists(pts, k);
    absl::StatusOr<std::vector<std::size_t>> got = GreedyPath(pts, nbr, k, start, end, poller);
    ASSERT_TRUE(got.ok()) << got.status();
    EXPECT_EQ(*got, ReferenceGreedy(pts, nbr, k, start, end))
        << "trial " << trial << " m=" << m << " k=" << k;
  }
}

// HilbertOrder on a shuffled 2^j x 2^j grid: a permutation whose consecutive points are
// grid neighbours (the Hilbert curve's defining property: it steps between adjacent cells),
// starting in a corner; on uniform points its open tour is short (Platzman and Bartholdi:
// about 25 % above the optimal tour, so below 0.7124 * 1.4 * sqrt(mA)); degenerate sets
// (one repeated point, a vertical line) still give permutations.
TEST(HilbertOrder, StepsBetweenAdjacentCellsAndIsAPermutation) {
  std::mt19937_64 rng(11);
  for (const std::size_t side : {2, 4, 8, 32}) {
    std::vector<Point> pts;
    for (std::size_t i = 0; i < side; ++i) {
      for (std::size_t j = 0; j < side; ++j) {
        pts.push_back({static_cast<double>(i), static_cast<double>(j)});
      }
    }
    std::shuffle(pts.begin(), pts.end(), rng);
    const std::vector<std::size_t> order = HilbertOrder(pts);
    ExpectPath(order, pts.size(), order.front(), kNone);
    for (std::size_t i = 1; i < order.size(); ++i) {
      ASSERT_DOUBLE_EQ(Dist(pts[order[i - 1]], pts[order[i]]), 1.0) << "side " << side;
    }
    const Point first = pts[order.front()];
    EXPECT_TRUE((first.x == 0 || first.x == side - 1) && (first.y == 0 || first.y == side - 1));
  }
  const std::size_t m = 20000;
  std::vector<Point> pts(m);
  for (Point& p : pts) p = {Uniform(rng, 0, 1), Uniform(rng, 0, 1)};
  const std::vector<std::size_t> order = HilbertOrder(pts);
  ExpectPath(order, m, order.front(), kNone);
  EXPECT_LT(PathLength(pts, order), 0.7124 * 1.4 * std::sqrt(static_cast<double>(m)));
  for (const std::vector<Point>& odd :
       {std::vector<Point>(7, Point{2, 3}), std::vector<Point>{{0, 5}, {0, 1}, {0, 3}}}) {
    ExpectPath(HilbertOrder(odd), odd.size(), HilbertOrder(odd).front(), kNone);
  }
}

}  // namespace
}  // namespace evasion::tour_internal
