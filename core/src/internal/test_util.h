// SPDX-License-Identifier: Apache-2.0
// Test-only helpers: seeded random scenarios and uniform points; the status matcher is
// evasion/testing/status_matchers.h. Header-only.
#ifndef EVASION_INTERNAL_TEST_UTIL_H_
#define EVASION_INTERNAL_TEST_UTIL_H_

#include <cmath>
#include <random>
#include <vector>

#include "absl/status/status.h"
#include "evasion/model.h"
#include "evasion/testing/status_matchers.h"
#include "gmock/gmock.h"

namespace evasion::testing {

// Uniform double in [lo, hi) from the top 53 bits (portable across standard libraries).
inline double Uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

// n evaders and the pursuer uniform in [-side/2, side/2]^2; speeds uniform with
// 0.02 <= u_min < u_max <= 0.95 and u_max - u_min >= 0.05.
inline Scenario RandomScenario(std::mt19937_64& rng, std::size_t n, double side = 20.0) {
  Scenario sc;
  sc.pursuer = {Uniform(rng, -side / 2, side / 2), Uniform(rng, -side / 2, side / 2)};
  for (std::size_t i = 0; i < n; ++i) {
    sc.evaders.push_back({Uniform(rng, -side / 2, side / 2), Uniform(rng, -side / 2, side / 2)});
  }
  sc.u_min = Uniform(rng, 0.02, 0.85);
  sc.u_max = Uniform(rng, sc.u_min + 0.05, 0.95);
  return sc;
}

// m points uniform in [0, side)^2 (the tour tests' instances).
inline std::vector<Point> UniformPoints(std::mt19937_64& rng, std::size_t m, double side) {
  std::uniform_real_distribution<double> u(0.0, side);
  std::vector<Point> pts(m);
  for (Point& p : pts) p = {u(rng), u(rng)};
  return pts;
}

inline ::testing::AssertionResult RelNear(double expected, double actual, double rel) {
  const double scale = std::max({1.0, std::abs(expected), std::abs(actual)});
  if (std::abs(expected - actual) <= rel * scale) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "expected " << expected << " got " << actual << " (rel tol " << rel << ")";
}

}  // namespace evasion::testing

// The helpers' short names in every core test (namespace evasion and the namespaces in
// it), with gMock's HasSubstr: one list instead of a using block per test file.
namespace evasion {
using ::evasion::testing::RandomScenario;
using ::evasion::testing::RelNear;
using ::evasion::testing::StatusIs;
using ::evasion::testing::Uniform;
using ::evasion::testing::UniformPoints;
using ::testing::HasSubstr;
}  // namespace evasion

#endif  // EVASION_INTERNAL_TEST_UTIL_H_
