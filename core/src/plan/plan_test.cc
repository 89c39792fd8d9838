// SPDX-License-Identifier: Apache-2.0
// PlanCapture against brute force over every capture order and every assignment to
// pursuers (each order scored independently by ComputeStrategy(EXACT) or Evaluate), the
// heuristic against EXACT, determinism, bounds and errors.
#include "evasion/plan.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include "evasion/field_error.h"
#include "evasion/strategy.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "internal/test_util.h"

namespace evasion {
namespace {

// The capture time of one order, computed without the planner's code: EXACT of the
// reordered scenario (worst case) or Evaluate at the known speeds.
double IndependentRouteTime(const PlanProblem& p, std::size_t j,
                            const std::vector<std::size_t>& order) {
  if (order.empty()) return 0.0;
  Scenario sc;
  sc.pursuer = p.pursuers[j];
  sc.u_min = p.u_min;
  sc.u_max = p.u_max;
  std::vector<double> speeds;
  for (std::size_t e : order) {
    sc.evaders.push_back(p.evaders[e]);
    if (p.known_speeds()) speeds.push_back(p.speeds[e]);
  }
  if (p.known_speeds()) {
    absl::StatusOr<Schedule> s = Evaluate(sc.pursuer, sc.evaders, speeds, p.pursuit);
    return s.ok() ? s->total_time : INFINITY;
  }
  StrategyOptions so;
  so.pursuit = p.pursuit;
  absl::StatusOr<StrategyResult> r = ComputeStrategy(sc, so);
  return r.ok() ? r->schedule.total_time : INFINITY;
}

// min over every order of the subset `mask` for pursuer j (all |S|! permutations).
double BestOrder(const PlanProblem& p, std::size_t j, unsigned mask) {
  std::vector<std::size_t> order;
  for (std::size_t e = 0; e < p.evaders.size(); ++e) {
    if (mask >> e & 1u) order.push_back(e);
  }
  double best = INFINITY;
  do {
    best = std::min(best, IndependentRouteTime(p, j, order));
  } while (std::next_permutation(order.begin(), order.end()));
  return order.empty() ? 0.0 : best;
}

// Brute force: every assignment of evaders to (at most two) pursuers, every order of each.
double BruteForce(const PlanProblem& p) {
  const std::size_t n = p.evaders.size();
  const unsigned full = (1u << n) - 1;
  if (p.pursuers.size() == 1) return BestOrder(p, 0, full);
  std::vector<double> b0(full + 1), b1(full + 1);
  for (unsigned s = 0; s <= full; ++s) {
    b0[s] = BestOrder(p, 0, s);
    b1[s] = BestOrder(p, 1, s);
  }
  double best = INFINITY;
  for (unsigned s = 0; s <= full; ++s) best = std::min(best, std::max(b0[s], b1[full & ~s]));
  return best;
}

PlanProblem RandomProblem(std::mt19937_64& rng, std::size_t n, std::size_t k, bool known,
                          Pursuit pursuit) {
  const Scenario sc = RandomScenario(rng, n);
  PlanProblem p;
  p.pursuers.push_back(sc.pursuer);
  for (std::size_t j = 1; j < k; ++j)
    p.pursuers.push_back({Uniform(rng, -10, 10), Uniform(rng, -10, 10)});
  p.evaders = sc.evaders;
  p.u_min = sc.u_min;
  p.u_max = sc.u_max;
  p.pursuit = pursuit;
  if (known) {
    for (std::size_t e = 0; e < n; ++e) p.speeds.push_back(Uniform(rng, p.u_min, p.u_max));
  }
  return p;
}

// Checks that the plan is a partition, and each route's time is its order's time.
void ExpectConsistent(const PlanProblem& p, const PlanResult& r) {
  ASSERT_EQ(r.routes.size(), p.pursuers.size());
  std::vector<int> seen(p.evaders.size(), 0);
  double makespan = 0.0;
  for (std::size_t j = 0; j < r.routes.size(); ++j) {
    const PursuerRoute& route = r.routes[j];
    EXPECT_EQ(route.pursuer, j);
    for (std::size_t e : route.order) ++seen[e];
    EXPECT_EQ(route.speeds.size(), route.order.size());
    EXPECT_TRUE(RelNear(IndependentRouteTime(p, j, route.order), route.total_time, 1e-9));
    for (std::size_t q = 0; q < route.order.size(); ++q) {
      EXPECT_EQ(route.schedule.intercepts[q].evader, route.order[q]);
    }
    makespan = std::max(makespan, route.total_time);
  }
  for (int c : seen) EXPECT_EQ(c, 1);
  EXPECT_DOUBLE_EQ(makespan, r.makespan);
  EXPECT_LE(r.lower_bound, r.makespan * (1 + 1e-12));
}

TEST(PlanExact, EqualsBruteForceOnThousandsOfInstances) {
  std::mt19937_64 rng(1010);
  int checked = 0;
  for (int i = 0; i < 2400; ++i) {
    const std::size_t n = 1 + static_cast<std::size_t>(i % 7);
    const std::size_t k = 1 + static_cast<std::size_t>((i / 7) % 2);
    const bool known = (i / 14) % 2 == 1;
    const Pursuit pursuit = (i % 5 == 4) ? Pursuit::kEuclidean : Pursuit::kManhattan;
    PlanProblem p = RandomProblem(rng, n, k, known, pursuit);
    if (k == 2 && i % 10 == 3) p.pursuers[1] = p.pursuers[0];  // identical pursuers
    PlanOptions opt;
    opt.method = PlanMethod::kExact;
    opt.seed = static_cast<uint64_t>(i);
    absl::StatusOr<PlanResult> r = PlanCapture(p, opt);
    ASSERT_TRUE(r.ok()) << r.status();
    const double brute = BruteForce(p);
    ASSERT_TRUE(RelNear(brute, r->makespan, 1e-9))
        << "instance " << i << " n=" << n << " k=" << k << " known=" << known;
    ASSERT_NO_FATAL_FAILURE(ExpectConsistent(p, *r));
    EXPECT_EQ(r->method_used, PlanMethod::kExact);
    EXPECT_EQ(r->proven_optimal, pursuit == Pursuit::kManhattan || known);
    EXPECT_TRUE(RelNear(r->makespan, r->lower_bound, 1e-12));
    ++checked;
  }
  EXPECT_EQ(checked, 2400);
}

TEST(PlanExact, OnePursuerAtTwelveEvadersBeatsOrMatchesEveryHeuristicStart) {
  std::mt19937_64 rng(7);
  for (int i = 0; i < 10; ++i) {
    const PlanProblem p = RandomProblem(rng, 12, 1, false, Pursuit::kManhattan);
    PlanOptions opt;
    opt.method = PlanMethod::kExact;
    absl::StatusOr<PlanResult> r = PlanCapture(p, opt);
    ASSERT_TRUE(r.ok()) << r.status();
    ExpectConsistent(p, *r);
    EXPECT_LE(r->makespan, r->heuristic_makespan * (1 + 1e-12));
    std::vector<std::size_t> given(12);
    std::iota(given.begin(), given.end(), 0);
    EXPECT_LE(r->makespan, IndependentRouteTime(p, 0, given) * (1 + 1e-12));
    EXPECT_LE(
        r->makespan,
        IndependentRouteTime(p, 0, NearestNeighbourOrder(p.pursuers[0], p.evaders)) * (1 + 1e-12));
  }
}

TEST(PlanHeuristic, NeverBeatsExactAndStaysClose) {
  std::mt19937_64 rng(99);
  double ratio_sum = 0.0;
  int count = 0;
  for (int i = 0; i < 40; ++i) {
    const std::size_t n = 8 + static_cast<std::size_t>(i % 3);
    const std::size_t k = 1 + static_cast<std::size_t>(i % 2);
    const PlanProblem p = RandomProblem(rng, n, k, i % 4 >= 2, Pursuit::kManhattan);
    PlanOptions opt;
    opt.method = PlanMethod::kExact;
    absl::StatusOr<PlanResult> ex = PlanCapture(p, opt);
    opt.method = PlanMethod::kHeuristic;
    absl::StatusOr<PlanResult> he = PlanCapture(p, opt);
    ASSERT_TRUE(ex.ok() && he.ok());
    ExpectConsistent(p, *he);
    EXPECT_GE(he->makespan, ex->makespan * (1 - 1e-9)) << i;
    EXPECT_FALSE(he->proven_optimal);
    ratio_sum += he->makespan / ex->makespan;
    ++count;
  }
  // A loose guard only; the measured ratio is in docs/plan.md (evasion experiment plan).
  EXPECT_LT(ratio_sum / count, 1.1);
}

TEST(PlanHeuristic, SameSeedSamePlan) {
  std::mt19937_64 rng(5);
  const PlanProblem p = RandomProblem(rng, 60, 3, false, Pursuit::kManhattan);
  PlanOptions opt;
  opt.method = PlanMethod::kHeuristic;
  opt.seed = 42;
  absl::StatusOr<PlanResult> a = PlanCapture(p, opt);
  absl::StatusOr<PlanResult> b = PlanCapture(p, opt);
  ASSERT_TRUE(a.ok() && b.ok());
  ExpectConsistent(p, *a);
  for (std::size_t j = 0; j < 3; ++j) EXPECT_EQ(a->routes[j].order, b->routes[j].order);
  EXPECT_EQ(a->makespan, b->makespan);
}

TEST(PlanHeuristic, NoWorseThanGivenAndNearestNeighbourOrders) {
  std::mt19937_64 rng(17);
  for (int i = 0; i < 5; ++i) {
    PlanProblem p = RandomProblem(rng, 80, 1, i % 2 == 1, Pursuit::kManhattan);
    PlanOptions opt;
    opt.method = PlanMethod::kHeuristic;
    absl::StatusOr<PlanResult> r = PlanCapture(p, opt);
    ASSERT_TRUE(r.ok()) << r.status();
    ExpectConsistent(p, *r);
    std::vector<std::size_t> given(80);
    std::iota(given.begin(), given.end(), 0);
    absl::StatusOr<double> g = RouteTime(p, 0, given);
    absl::StatusOr<double> nn = RouteTime(p, 0, NearestNeighbourOrder(p.pursuers[0], p.evaders));
    ASSERT_TRUE(g.ok() && nn.ok());
    EXPECT_LE(r->makespan, *g);
    EXPECT_LE(r->makespan, *nn);
    EXPECT_GT(r->lower_bound, 0.0);
  }
}

TEST(PlanKnownSpeeds, WorstCaseIsNoShorterThanTheKnownSpeeds) {
  std::mt19937_64 rng(23);
  for (int i = 0; i < 50; ++i) {
    const PlanProblem p =
        RandomProblem(rng, 6, 1 + static_cast<std::size_t>(i % 2), true, Pursuit::kManhattan);
    absl::StatusOr<PlanResult> r = PlanCapture(p, PlanOptions{});
    ASSERT_TRUE(r.ok()) << r.status();
    EXPECT_GE(r->worst_case_ratio, 1.0 - 1e-12);
    EXPECT_GE(r->worst_case_makespan, r->makespan * (1 - 1e-12));
    for (const PursuerRoute& route : r->routes) {
      for (std::size_t q = 0; q < route.order.size(); ++q) {
        EXPECT_EQ(route.speeds[q], p.speeds[route.order[q]]);
      }
    }
  }
}

TEST(PlanCapture, AutomaticMethodFollowsTheLimits) {
  std::mt19937_64 rng(3);
  PlanProblem p = RandomProblem(rng, 10, 1, false, Pursuit::kManhattan);
  PlanOptions opt;
  opt.max_exact_evaders = 10;
  absl::StatusOr<PlanResult> r = PlanCapture(p, opt);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->method_used, PlanMethod::kExact);
  opt.max_exact_evaders = 9;
  r = PlanCapture(p, opt);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->method_used, PlanMethod::kHeuristic);
  opt.method = PlanMethod::kExact;
  EXPECT_THAT(PlanCapture(p, opt).status(),
              StatusIs(absl::StatusCode::kResourceExhausted, HasSubstr("at most 9 evaders")));
}

TEST(PlanCapture, BadInputNamesTheField) {
  std::mt19937_64 rng(4);
  PlanProblem p = RandomProblem(rng, 4, 1, false, Pursuit::kManhattan);
  PlanProblem none = p;
  none.pursuers.clear();
  EXPECT_THAT(PlanCapture(none, {}).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("pursuers")));
  PlanProblem wrong = p;
  wrong.speeds = {p.u_min, p.u_max};
  EXPECT_THAT(PlanCapture(wrong, {}).status(),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("speeds must be empty (worst case) or have one entry per evader "
                                 "(got 2 for 4 evaders)")));
  EXPECT_EQ(ErrorField(PlanCapture(wrong, {}).status()), "speeds");
  PlanProblem fast = p;
  fast.speeds.assign(4, p.u_max + 0.01);
  EXPECT_THAT(PlanCapture(fast, {}).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("speeds[0]")));
  PlanProblem nan = p;
  nan.pursuers[0].y = NAN;
  EXPECT_THAT(PlanCapture(nan, {}).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("pursuers[0].y")));
  PlanOptions few;
  few.max_pursuers = 1;
  PlanProblem two = p;
  two.pursuers.push_back({0, 0});
  EXPECT_THAT(PlanCapture(two, few).status(),
              StatusIs(absl::StatusCode::kResourceExhausted, HasSubstr("pursuers: at most 1")));
  PlanOptions tiny;
  tiny.max_exact_frontiers = 3;
  tiny.method = PlanMethod::kExact;
  EXPECT_THAT(PlanCapture(p, tiny).status(),
              StatusIs(absl::StatusCode::kResourceExhausted, HasSubstr("max_exact_frontiers")));
}

TEST(PlanCapture, InterruptStopsTheSearch) {
  std::mt19937_64 rng(8);
  const PlanProblem p = RandomProblem(rng, 300, 2, false, Pursuit::kManhattan);
  PlanOptions opt;
  opt.method = PlanMethod::kHeuristic;
  int calls = 0;
  opt.interrupt = [&calls] {
    return ++calls > 3 ? absl::DeadlineExceededError("deadline") : absl::OkStatus();
  };
  EXPECT_THAT(PlanCapture(p, opt).status(),
              StatusIs(absl::StatusCode::kDeadlineExceeded, HasSubstr("deadline")));
}

TEST(PlanCapture, PursuersWithoutEvadersGetEmptyRoutes) {
  PlanProblem p;
  p.pursuers = {{0, 0}, {1000, 0}};
  p.evaders = {{1, 1}, {2, -1}};
  p.u_min = 0.2;
  p.u_max = 0.5;
  absl::StatusOr<PlanResult> r = PlanCapture(p, {});
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->routes.size(), 2u);
  EXPECT_TRUE(r->routes[1].order.empty());
  EXPECT_EQ(r->routes[1].total_time, 0.0);
  EXPECT_EQ(r->routes[0].order.size(), 2u);
}

}  // namespace
}  // namespace evasion
