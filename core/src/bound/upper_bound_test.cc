// SPDX-License-Identifier: Apache-2.0
#include "evasion/upper_bound.h"

#include <cmath>
#include <optional>
#include <random>
#include <vector>

#include "absl/status/status.h"
#include "evasion/testing/status_matchers.h"
#include "evasion/tour.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace evasion {
namespace {

using ::evasion::testing::StatusIs;
using ::testing::HasSubstr;

UpperBoundParams Params(uint32_t n, double u_min, double u_max, double area = 100.0,
                        double dx = 0.0, double dy = 0.0) {
  UpperBoundParams p;
  p.n = n;
  p.u_min = u_min;
  p.u_max = u_max;
  p.area_max = p.area_min = area;
  p.delta_x = dx;
  p.delta_y = dy;
  return p;
}

// The theorem's formulas typed in again, literally, in long double.
long double Literal(const UpperBoundParams& p, uint32_t n_max) {
  const long double wmax = 1.0L - (long double)p.u_max * p.u_max;
  const long double wmin = 1.0L - (long double)p.u_min * p.u_min;
  const long double tn = std::sqrt(2.0L * p.area_max * n_max / std::pow(wmax, 1.5L));
  long double total = tn;
  const long double n_min = (long double)p.n - n_max;
  if (n_min >= 1) {
    const long double g = p.delta_y + ((long double)p.u_min - p.u_max) * tn;
    total += p.u_min / wmin * g +
             std::sqrt((long double)p.delta_x * p.delta_x / wmin + g * g / (wmin * wmin));
  }
  if (n_min >= 2) total += std::sqrt(2.0L * p.area_min * (n_min - 1) / std::pow(wmin, 1.5L));
  return total;
}

TEST(EvaluateUpperBound, MatchesTheLiteralFormulas) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0.01, 0.99), d(-20.0, 20.0), a(0.5, 500.0);
  for (int trial = 0; trial < 500; ++trial) {
    double u1 = u(rng), u2 = u(rng);
    if (u1 > u2) std::swap(u1, u2);
    if (u2 - u1 < 1e-3) continue;
    UpperBoundParams p = Params(2 + rng() % 5000, u1, u2, a(rng), d(rng), d(rng));
    p.area_min = a(rng);
    const uint32_t k = rng() % (p.n + 1);
    const BoundTerms t = EvaluateUpperBound(p, k);
    EXPECT_NEAR(t.total, t.t_nmax + t.t_transition + t.t_nmin, 1e-12 * t.total);
    EXPECT_NEAR(t.total, (double)Literal(p, k), 1e-9 * t.total) << "trial " << trial;
  }
}

TEST(EvaluateUpperBound, UsesTheDocumentedConventionsAtTheEnds) {
  const UpperBoundParams p = Params(10, 0.2, 0.6, 50.0, 3.0, -4.0);
  const BoundTerms zero = EvaluateUpperBound(p, 0);
  EXPECT_EQ(zero.t_nmax, 0.0);
  // With T_nmax = 0 the transition is the Euclidean stage to offset (3, -4) at u_min.
  const double w = 1 - 0.04;
  EXPECT_NEAR(zero.t_transition, 0.2 * -4.0 / w + std::sqrt(9.0 / w + 16.0 / (w * w)), 1e-12);
  EXPECT_NEAR(zero.t_nmin, std::sqrt(2 * 50.0 * 9 / std::pow(w, 1.5)), 1e-12);
  const BoundTerms last_slow = EvaluateUpperBound(p, 9);  // n_min = 1: no T_nmin
  EXPECT_EQ(last_slow.t_nmin, 0.0);
  EXPECT_GT(last_slow.t_transition, 0.0);
  const BoundTerms all_fast = EvaluateUpperBound(p, 10);  // n_min = 0
  EXPECT_EQ(all_fast.t_transition, 0.0);
  EXPECT_EQ(all_fast.t_nmin, 0.0);
  EXPECT_NEAR(all_fast.total, std::sqrt(2 * 50.0 * 10 / std::pow(1 - 0.36, 1.5)), 1e-12);
}

TEST(ComputeUpperBound, ArgmaxIsTheBruteForceMaximiserAndStarIsTheRoundedClosedForm) {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(0.02, 0.98), d(-10.0, 10.0);
  for (int trial = 0; trial < 100; ++trial) {
    double u1 = u(rng), u2 = u(rng);
    if (u1 > u2) std::swap(u1, u2);
    if (u2 - u1 < 1e-3) continue;
    const UpperBoundParams p = Params(2 + rng() % 3000, u1, u2, 100.0, d(rng), d(rng));
    absl::StatusOr<UpperBoundResult> r = ComputeUpperBound(p, std::nullopt, true);
    ASSERT_TRUE(r.ok()) << r.status();
    ASSERT_EQ(r->curve.size(), p.n + 1u);
    uint32_t best = 0;
    for (uint32_t k = 1; k <= p.n; ++k) {
      if (Literal(p, k) > Literal(p, best) * (1 + 1e-15L)) best = k;
    }
    EXPECT_NEAR(r->at_argmax.total, (double)Literal(p, best), 1e-9 * r->at_argmax.total);
    for (const BoundTerms& t : r->curve) EXPECT_LE(t.total, r->at_argmax.total);
    // The closed form, recomputed here from the printed expression.
    const double du2 = (u1 - u2) * (u1 - u2);
    const double star = du2 * p.n / (std::sqrt(1 - u1 * u1) * std::pow(1 - u2 * u2, 1.5) + du2);
    EXPECT_NEAR(r->n_max_star_real, star, 1e-9 * (1 + star));
    EXPECT_EQ(r->at_star.n_max, static_cast<uint32_t>(std::lround(star)));
    EXPECT_LE(r->at_star.total, r->at_argmax.total);
  }
}

// The proof's derivative formulas agree with a central difference of T; this checks that
// the implemented T is the function the proof differentiates.
TEST(EvaluateUpperBound, PaperDerivativesMatchFiniteDifferences) {
  const UpperBoundParams p = Params(100000, 0.2, 0.7, 40.0, 2.0, 1.0);
  const double wmax = 1 - 0.49, wmin = 1 - 0.04, du = 0.2 - 0.7;
  // T extended to real n_max (same formulas).
  auto T = [&](double k) {
    const double tn = std::sqrt(2 * p.area_max * k / std::pow(wmax, 1.5));
    const double g = p.delta_y + du * tn;
    return tn + 0.2 / wmin * g + std::sqrt(p.delta_x * p.delta_x / wmin + g * g / (wmin * wmin)) +
           std::sqrt(2 * p.area_min * (p.n - k - 1) / std::pow(wmin, 1.5));
  };
  for (double k : {100.0, 5000.0, 50000.0, 90000.0}) {
    const double dtn = std::sqrt(p.area_max) / (std::pow(wmax, 0.75) * std::sqrt(2 * k));
    const double dts =
        -std::sqrt(p.area_min) / (std::pow(wmin, 0.75) * std::sqrt(2 * (p.n - k - 1)));
    const double tn = std::sqrt(2 * p.area_max * k / std::pow(wmax, 1.5));
    const double g = p.delta_y + du * tn;
    const double root = std::sqrt(p.delta_x * p.delta_x / wmin + g * g / (wmin * wmin));
    const double dtr = 0.2 / wmin * du * dtn + g * du * dtn / (wmin * wmin * root);
    const double h = 1e-3 * k;
    EXPECT_NEAR(dtn + dtr + dts, (T(k + h) - T(k - h)) / (2 * h), 1e-6) << "k=" << k;
  }
}

// Under the proof's own approximations (T_nmax large, so the transition grows like
// T_nmax |du| / (1 + u_min)), stationarity gives n_max / (n - 1) -> K^2 b / (a + K^2 b)
// with K = 1 + |du|/(1 + u_min), a = (1-u_max^2)^{3/2}, b = (1-u_min^2)^{3/2}. The true
// argmax follows it; the printed n_max* does not (docs/upper-bound.md).
TEST(ComputeUpperBound, ArgmaxFollowsTheCorrectedStationaryPoint) {
  for (auto [u1, u2] : {std::pair{0.1, 0.5}, {0.2, 0.8}, {0.3, 0.6}, {0.5, 0.9}}) {
    const UpperBoundParams p = Params(200000, u1, u2);
    absl::StatusOr<UpperBoundResult> r = ComputeUpperBound(p, std::nullopt, false);
    ASSERT_TRUE(r.ok());
    const double K = 1 + (u2 - u1) / (1 + u1);
    const double a = std::pow(1 - u2 * u2, 1.5), b = std::pow(1 - u1 * u1, 1.5);
    const double predicted = K * K * b / (a + K * K * b) * (p.n - 1);
    EXPECT_NEAR(r->at_argmax.n_max, predicted, 2.0) << u1 << "," << u2;
    EXPECT_GT(std::abs(double(r->at_argmax.n_max) - r->n_max_star_real), 0.05 * p.n);
  }
}

TEST(ComputeUpperBound, EvaluatesTheRequestedNMax) {
  const UpperBoundParams p = Params(50, 0.1, 0.5);
  absl::StatusOr<UpperBoundResult> r = ComputeUpperBound(p, 7u, false);
  ASSERT_TRUE(r.ok());
  ASSERT_TRUE(r->at_n_max.has_value());
  EXPECT_EQ(r->at_n_max->n_max, 7u);
  EXPECT_NEAR(r->at_n_max->total, (double)Literal(p, 7), 1e-9 * r->at_n_max->total);
  EXPECT_TRUE(r->curve.empty());
}

TEST(ComputeUpperBound, RejectsBadParamsNamingTheField) {
  auto code_and = [](const UpperBoundParams& p, const char* text,
                     std::optional<uint32_t> n_max = std::nullopt) {
    const absl::Status s = ComputeUpperBound(p, n_max, false).status();
    EXPECT_THAT(s, StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr(text))) << text;
  };
  code_and(Params(1, 0.1, 0.5), "n must be >= 2 (got 1)");
  code_and(Params(5, 0.1, 1.2), "u_max must be < 1 (got 1.2)");
  code_and(Params(5, 0.6, 0.5), "u_min must be < u_max");
  code_and(Params(5, 0.1, 0.5, 0.0), "area_max must be finite and > 0 (got 0)");
  UpperBoundParams p = Params(5, 0.1, 0.5);
  p.area_min = INFINITY;
  code_and(p, "area_min must be finite and > 0 (got inf)");
  code_and(Params(5, 0.1, 0.5, 1.0, NAN), "delta_x must be finite (got nan)");
  code_and(Params(5, 0.1, 0.5, 1.0, 0.0, INFINITY), "delta_y must be finite (got inf)");
  code_and(Params(5, 0.1, 0.5), "n_max must be <= n (5, got 6)", 6u);
}

TEST(ComputeUpperBound, StopsWhenInterrupted) {
  const UpperBoundParams p = Params(1000000, 0.1, 0.5);
  const absl::Status s = ComputeUpperBound(p, std::nullopt, false, [] {
                           return absl::CancelledError("stop");
                         }).status();
  EXPECT_THAT(s, StatusIs(absl::StatusCode::kCancelled, ::testing::_));
}

// Lemma 4.1 by hand: sqrt(2 l h m) + h + 2.5 l.
TEST(EmhpLengthBound, MatchesTheFormulaByHand) {
  EXPECT_NEAR(*EmhpLengthBound(1.0, 1.0, 2), 2.0 + 1.0 + 2.5, 1e-12);    // sqrt(4) = 2
  EXPECT_NEAR(*EmhpLengthBound(2.0, 8.0, 50), 40.0 + 8.0 + 5.0, 1e-12);  // sqrt(1600) = 40
  EXPECT_NEAR(*EmhpLengthBound(0.5, 2.0, 1), std::sqrt(2.0) + 2.0 + 1.25, 1e-12);
  EXPECT_THAT(EmhpLengthBound(0.0, 1.0, 5).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("l must be finite and > 0")));
  EXPECT_THAT(EmhpLengthBound(1.0, NAN, 5).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("h must be finite and > 0")));
  EXPECT_THAT(EmhpLengthBound(1.0, 1.0, 0).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("m must be >= 1 (got 0)")));
}

// The second way: the EMHP solver's paths (Held-Karp for m <= 12, the heuristic above) on
// seeded uniform points in l x h rectangles stay below the lemma's bound.
TEST(EmhpLengthBound, MeasuredPathsStayBelowIt) {
  std::mt19937_64 rng(4101);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int cases = 0;
  for (double l : {0.5, 1.0, 3.0}) {
    for (double h : {1.0, 4.0}) {
      for (std::size_t m : {2, 5, 9, 12, 40, 200, 1000}) {
        std::vector<Point> pts(m);
        for (Point& p : pts) p = {l * u(rng), h * u(rng)};
        EmhpOptions eo;
        eo.seed = 7;
        absl::StatusOr<EmhpPath> path = SolveEmhp(pts, eo);
        ASSERT_TRUE(path.ok()) << path.status();
        const double bound = *EmhpLengthBound(l, h, m);
        EXPECT_LE(path->length, bound) << "l=" << l << " h=" << h << " m=" << m;
        // Not trivially loose either: uniform points are within a factor 3 of it at m = 1000.
        if (m == 1000) {
          EXPECT_GT(path->length, bound / 3) << "l=" << l << " h=" << h;
        }
        ++cases;
      }
    }
  }
  EXPECT_EQ(cases, 42);
}

}  // namespace
}  // namespace evasion
