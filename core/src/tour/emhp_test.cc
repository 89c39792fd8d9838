// SPDX-License-Identifier: Apache-2.0
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

#include "../internal/test_util.h"
#include "absl/status/status.h"
#include "evasion/tour.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace evasion {
namespace {

using ::testing::HasSubstr;

using ::evasion::testing::UniformPoints;

// Brute force over all orders: start first, optional fixed end last.
double BruteForce(const std::vector<Point>& pts, const EmhpOptions& o) {
  std::vector<std::size_t> rest;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (i != o.start && (!o.end || i != *o.end)) rest.push_back(i);
  }
  double best = std::numeric_limits<double>::infinity();
  do {
    std::vector<std::size_t> order{o.start};
    order.insert(order.end(), rest.begin(), rest.end());
    if (o.end) order.push_back(*o.end);
    double value = PathLength(pts, order);
    if (!o.end) value += o.end_weight_y * pts[order.back()].y;
    best = std::min(best, value);
  } while (std::next_permutation(rest.begin(), rest.end()));
  return best;
}

void ExpectValidPath(const EmhpPath& path, const std::vector<Point>& pts, const EmhpOptions& o) {
  ASSERT_EQ(path.order.size(), pts.size());
  std::vector<std::size_t> sorted = path.order;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < sorted.size(); ++i) ASSERT_EQ(sorted[i], i);
  EXPECT_EQ(path.order.front(), o.start);
  if (o.end) {
    EXPECT_EQ(path.order.back(), *o.end);
  }
  EXPECT_NEAR(path.length, PathLength(pts, path.order), 1e-9 * (1 + path.length));
  const double objective = path.length + (o.end ? 0.0 : o.end_weight_y * pts[path.order.back()].y);
  EXPECT_NEAR(path.objective, objective, 1e-9 * (1 + std::abs(objective)));
}

TEST(HeldKarpEmhp, MatchesBruteForceWithFreeAndFixedEnds) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> w(-0.9, 0.9);
  for (std::size_t m = 1; m <= 8; ++m) {
    for (int trial = 0; trial < 25; ++trial) {
      const std::vector<Point> pts = UniformPoints(rng, m, 10.0);
      EmhpOptions o;
      o.start = rng() % m;
      if (trial % 2 == 0 && m > 1) {
        do {
          o.end = rng() % m;
        } while (*o.end == o.start);
      } else {
        o.end_weight_y = w(rng);
      }
      absl::StatusOr<EmhpPath> path = HeldKarpEmhp(pts, o);
      ASSERT_TRUE(path.ok()) << path.status();
      ExpectValidPath(*path, pts, o);
      EXPECT_TRUE(path->optimal);
      EXPECT_NEAR(path->objective, BruteForce(pts, o), 1e-9) << "m=" << m << " trial=" << trial;
    }
  }
}

TEST(HeuristicEmhp, StaysCloseToHeldKarpOnSmallSets) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> w(-0.8, 0.8);
  double sum_excess = 0.0, max_excess = 0.0;
  int count = 0, optimal_hits = 0;
  for (std::size_t m = 6; m <= 12; ++m) {
    for (int trial = 0; trial < 30; ++trial) {
      const std::vector<Point> pts = UniformPoints(rng, m, 1.0);
      EmhpOptions o;
      o.start = rng() % m;
      if (trial % 3 == 0) {
        do {
          o.end = rng() % m;
        } while (*o.end == o.start);
      } else {
        o.end_weight_y = trial % 3 == 1 ? 0.0 : w(rng);
      }
      o.seed = trial;
      absl::StatusOr<EmhpPath> exact = HeldKarpEmhp(pts, o);
      absl::StatusOr<EmhpPath> heur = HeuristicEmhp(pts, o);
      ASSERT_TRUE(exact.ok()) << exact.status();
      ASSERT_TRUE(heur.ok()) << heur.status();
      ExpectValidPath(*heur, pts, o);
      EXPECT_FALSE(heur->optimal);
      ASSERT_GE(heur->objective, exact->objective - 1e-9);
      // The objective with a signed end term can be near zero; compare excess to length.
      const double excess = (heur->objective - exact->objective) / exact->length;
      sum_excess += excess;
      max_excess = std::max(max_excess, excess);
      optimal_hits += excess < 1e-9;
      ++count;
    }
  }
  const double mean_excess = sum_excess / count;
  std::printf(
      "heuristic vs Held-Karp on %d sets (m = 6..12): mean excess %.4f%%, max %.4f%%, "
      "optimal in %d\n",
      count, 100 * mean_excess, 100 * max_excess, optimal_hits);
  EXPECT_LT(mean_excess, 0.01);
  EXPECT_LT(max_excess, 0.10);
}

TEST(HeuristicEmhp, UniformPathConstantIsNearTheTourConstant) {
  std::mt19937_64 rng(3);
  const std::size_t m = 3000;
  const std::vector<Point> pts = UniformPoints(rng, m, 2.0);
  EmhpOptions o;
  absl::StatusOr<EmhpPath> path = HeuristicEmhp(pts, o);
  ASSERT_TRUE(path.ok()) << path.status();
  ExpectValidPath(*path, pts, o);
  const double c = path->length / std::sqrt(m * 4.0);
  std::printf("m=%zu greedy %.4f -> final %.4f (moves %zu, kicks %zu)\n", m,
              path->construction_length / std::sqrt(m * 4.0), c, path->improving_moves,
              path->kicks);
  EXPECT_LT(path->length, path->construction_length);
  // BHH: the optimal tour is ~0.7124 sqrt(mA) (plus a boundary term ~0.55 sqrt(A m)/m^..).
  EXPECT_GT(c, 0.68);
  EXPECT_LT(c, 0.80);
}

TEST(HeuristicEmhp, KicksDoNotMakeThePathWorse) {
  std::mt19937_64 rng(5);
  const std::vector<Point> pts = UniformPoints(rng, 800, 1.0);
  EmhpOptions plain;
  plain.kicks_per_point = 0.0;
  EmhpOptions kicked;
  kicked.kicks_per_point = 2.0;
  absl::StatusOr<EmhpPath> a = HeuristicEmhp(pts, plain);
  absl::StatusOr<EmhpPath> b = HeuristicEmhp(pts, kicked);
  ASSERT_TRUE(a.ok() && b.ok());
  ExpectValidPath(*b, pts, kicked);
  EXPECT_LE(b->objective, a->objective + 1e-9);
}

TEST(HeuristicEmhp, HandlesFixedEndAndDuplicatePoints) {
  std::vector<Point> pts(50, Point{1.0, 1.0});
  for (std::size_t i = 0; i < 25; ++i) pts[i] = {static_cast<double>(i), 0.0};
  EmhpOptions o;
  o.start = 3;
  o.end = 40;
  absl::StatusOr<EmhpPath> path = HeuristicEmhp(pts, o);
  ASSERT_TRUE(path.ok()) << path.status();
  ExpectValidPath(*path, pts, o);
}

TEST(HeuristicEmhp, IsDeterministicForASeed) {
  std::mt19937_64 rng(9);
  const std::vector<Point> pts = UniformPoints(rng, 500, 1.0);
  EmhpOptions o;
  o.seed = 42;
  absl::StatusOr<EmhpPath> a = HeuristicEmhp(pts, o);
  absl::StatusOr<EmhpPath> b = HeuristicEmhp(pts, o);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->order, b->order);
}

TEST(SolveEmhp, RejectsBadInputNamingTheField) {
  EXPECT_THAT(
      SolveEmhp({}, EmhpOptions{}).status(),
      ::testing::AllOf(
          ::testing::Property(&absl::Status::code, absl::StatusCode::kInvalidArgument),
          ::testing::Property(&absl::Status::message, HasSubstr("points must not be empty"))));
  std::vector<Point> pts{{0, 0}, {1, std::nan("")}};
  absl::Status s = SolveEmhp(pts, EmhpOptions{}).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("points[1].y must be finite"));
  pts[1].y = 2;
  EmhpOptions o;
  o.start = 5;
  s = SolveEmhp(pts, o).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("start must be < the number of points (2, got 5)"));
  o = EmhpOptions{};
  o.neighbours = 1;
  s = SolveEmhp(pts, o).status();
  EXPECT_THAT(s.message(), HasSubstr("neighbours must be in [2, 64] (got 1)"));
  o = EmhpOptions{};
  o.end_weight_y = 1.0;
  s = SolveEmhp(pts, o).status();
  EXPECT_THAT(s.message(), HasSubstr("|end_weight_y| < 1 (got 1)"));
  o = EmhpOptions{};
  o.exact_max_points = 17;
  s = SolveEmhp(pts, o).status();
  EXPECT_THAT(s.message(), HasSubstr("exact_max_points must be <= 16 (got 17)"));
  std::vector<Point> many(17);
  for (std::size_t i = 0; i < many.size(); ++i) many[i] = {double(i), 0};
  s = HeldKarpEmhp(many, EmhpOptions{}).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(s.message(), HasSubstr("m <= 16 points (got 17)"));
}

// For inputs whose every path overflows: `path` is OK, a permutation of 0..m-1 that
// starts (and ends) where `o` asks, and its length is not finite.
void ExpectAnyValidOrderOfInfiniteLength(const absl::StatusOr<EmhpPath>& path, std::size_t m,
                                         const EmhpOptions& o) {
  ASSERT_TRUE(path.ok()) << path.status();
  ASSERT_EQ(path->order.size(), m);
  EXPECT_EQ(path->order.front(), o.start);
  if (o.end) {
    EXPECT_EQ(path->order.back(), *o.end);
  }
  std::vector<std::size_t> sorted = path->order;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < sorted.size(); ++i) EXPECT_EQ(sorted[i], i);
  EXPECT_FALSE(std::isfinite(path->length));
}

// Found by fuzz_proto_request (fuzz/regressions/proto_request/held-karp-no-finite-path):
// when every path overflows to infinity the parents stay unset, and walking them read
// past `others`. Now a valid order comes back, with or without a fixed end.
TEST(HeldKarpEmhp, NoFinitePathStillGivesAValidOrder) {
  const std::vector<Point> pts = {
      {0, 0}, {1.7e308, 0}, {-1.7e308, 0}, {1.7e308, 1.7e308}, {-1.7e308, -1.7e308}, {0, 1.7e308}};
  for (int fixed = 0; fixed < 2; ++fixed) {
    EmhpOptions o;
    o.start = 2;
    if (fixed == 1) o.end = 4;
    absl::StatusOr<EmhpPath> path = HeldKarpEmhp(pts, o);
    ExpectAnyValidOrderOfInfiniteLength(path, pts.size(), o);
  }
}

// Three clusters a range of double apart: the greedy fragments inside each are finite,
// every distance between them is infinite. Joining the fragments once followed an unset
// choice past the point list (ASan, fuzz/regressions/proto_request/
// greedy-path-no-finite-distance); any order is as long as any other here, but it must be
// a valid one that starts (and ends) where asked.
TEST(HeuristicEmhp, FragmentsWithNoFiniteDistanceBetweenThemStillGiveAValidOrder) {
  std::vector<Point> pts;
  for (int i = 0; i < 15; ++i) {
    pts.push_back({-1.7e308, static_cast<double>(i)});
    pts.push_back({1.7e308, static_cast<double>(-i)});
    pts.push_back({static_cast<double>(i), 1.7e308});
  }
  for (int fixed = 0; fixed < 2; ++fixed) {
    EmhpOptions o;
    o.start = 4;
    if (fixed == 1) o.end = 9;
    o.kicks_per_point = 0.1;
    absl::StatusOr<EmhpPath> path = HeuristicEmhp(pts, o);
    ExpectAnyValidOrderOfInfiniteLength(path, pts.size(), o);
  }
}

TEST(HeuristicEmhp, HonoursAnExplicitKickCountAndRefusesOneAboveMaxKicks) {
  std::mt19937_64 rng(21);
  const std::vector<Point> pts = UniformPoints(rng, 700, 1.0);
  EmhpOptions o;
  o.kicks_per_point = 3.0;
  absl::StatusOr<EmhpPath> path = HeuristicEmhp(pts, o);
  ASSERT_TRUE(path.ok()) << path.status();
  EXPECT_EQ(path->kicks, 2100u);  // 3 * max(700, 100), not capped
  o.max_kicks = 2000;
  const absl::Status s = HeuristicEmhp(pts, o).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(s.message(), HasSubstr("kicks_per_point"));
  EXPECT_THAT(s.message(), HasSubstr("exceeds max_kicks (2000)"));
}

TEST(HeuristicEmhp, RunsKicksUntilTheTimeLimit) {
  std::mt19937_64 rng(22);
  const std::vector<Point> pts = UniformPoints(rng, 400, 1.0);
  EmhpOptions o;
  o.time_limit_seconds = 1.0;
  o.start = 3;
  o.end = 7;
  absl::StatusOr<EmhpPath> path = HeuristicEmhp(pts, o);
  ASSERT_TRUE(path.ok()) << path.status();
  ExpectValidPath(*path, pts, o);
  // kicks_per_point (default 0.1, 40 kicks) is not used with a time limit.
  EXPECT_GT(path->kicks, 40u);
  for (double bad : {-1.0, std::nan(""), 1e6}) {
    o.time_limit_seconds = bad;
    const absl::Status s = SolveEmhp(pts, o).status();
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
    EXPECT_THAT(s.message(), HasSubstr("time_limit_seconds must be in [0, 86400]"));
  }
}

TEST(HeuristicEmhp, StopsWhenInterrupted) {
  std::mt19937_64 rng(1);
  const std::vector<Point> pts = UniformPoints(rng, 20000, 1.0);
  EmhpOptions o;
  int calls = 0;
  o.interrupt = [&calls]() {
    return ++calls > 3 ? absl::CancelledError("client cancelled") : absl::OkStatus();
  };
  absl::Status s = HeuristicEmhp(pts, o).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kCancelled);
  EXPECT_THAT(s.message(), HasSubstr("client cancelled"));
}

}  // namespace
}  // namespace evasion
