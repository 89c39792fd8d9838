// SPDX-License-Identifier: Apache-2.0
// Fixed-end and fixed-start paths on large sets: the regression test of the greedy
// construction's fallback that once dropped the held-back end fragment (SIGSEGV for many
// m >= 3000), and a seeded property test over random m up to 20,000.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <random>
#include <vector>

#include "../internal/test_util.h"
#include "absl/status/statusor.h"
#include "evasion/tour.h"
#include "gtest/gtest.h"

namespace evasion {
namespace {

using ::evasion::testing::Uniform;

// Portable: the same points on every standard library (unlike uniform_real_distribution).
std::vector<Point> UnitSquare(uint64_t seed, std::size_t m) {
  std::mt19937_64 rng(seed);
  std::vector<Point> pts(m);
  for (Point& p : pts) p = {Uniform(rng, 0.0, 1.0), Uniform(rng, 0.0, 1.0)};
  return pts;
}

// A valid Hamiltonian path with the fixed ends and a length that matches its order.
void ExpectValid(const EmhpPath& path, const std::vector<Point>& pts, const EmhpOptions& o) {
  ASSERT_EQ(path.order.size(), pts.size());
  std::vector<uint8_t> seen(pts.size(), 0);
  for (std::size_t i : path.order) {
    ASSERT_LT(i, pts.size());
    ASSERT_EQ(seen[i], 0) << "index " << i << " twice";
    seen[i] = 1;
  }
  EXPECT_EQ(path.order.front(), o.start);
  if (o.end) {
    EXPECT_EQ(path.order.back(), *o.end);
  }
  double length = 0.0;
  for (std::size_t i = 1; i < path.order.size(); ++i) {
    const Point a = pts[path.order[i - 1]], b = pts[path.order[i]];
    length += std::hypot(a.x - b.x, a.y - b.y);
  }
  EXPECT_NEAR(path.length, length, 1e-9 * length);
  // Local search never makes the greedy path longer.
  EXPECT_LE(path.length, path.construction_length * (1 + 1e-12));
}

// The sizes of the original report (3000, 7000, 10000 crashed; 2000, 5000 did not) and
// a sweep around them, every one with a fixed end. Construction only (no kicks): the
// crash was in the construction.
TEST(HeuristicEmhp, FixedEndNeverCrashesOverManySizes) {
  std::vector<std::size_t> sizes{2000, 3000, 5000, 7000, 10000};
  for (std::size_t m = 100; m <= 4000; m += 300) sizes.push_back(m);
  for (std::size_t m : sizes) {
    const std::vector<Point> pts = UnitSquare(m, m);
    EmhpOptions o;
    o.kicks_per_point = 0.0;
    o.start = 0;
    o.end = m - 1;
    absl::StatusOr<EmhpPath> path = HeuristicEmhp(pts, o);
    ASSERT_TRUE(path.ok()) << "m=" << m << ": " << path.status();
    ExpectValid(*path, pts, o);
  }
}

// Seeded property test: random m in [4, 20000], random start, a random fixed end or a
// free end, a few kicks on the smaller sets.
TEST(HeuristicEmhp, RandomFixedStartAndFixedEndPathsAreValid) {
  std::mt19937_64 rng(20260);
  for (int trial = 0; trial < 16; ++trial) {
    const std::size_t m = 4 + rng() % 19997;
    const std::vector<Point> pts = UnitSquare(rng(), m);
    EmhpOptions o;
    o.start = rng() % m;
    if (trial % 4 != 3) {
      std::size_t end = rng() % m;
      if (end == o.start) end = (end + 1) % m;
      o.end = end;
    }
    o.kicks_per_point = m <= 3000 ? 0.5 : 0.0;
    o.seed = rng();
    absl::StatusOr<EmhpPath> path = HeuristicEmhp(pts, o);
    ASSERT_TRUE(path.ok()) << "trial " << trial << " m=" << m << ": " << path.status();
    ExpectValid(*path, pts, o);
  }
}

}  // namespace
}  // namespace evasion
