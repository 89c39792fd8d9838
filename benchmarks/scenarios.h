// SPDX-License-Identifier: Apache-2.0
// Seeded random scenarios for the benchmarks: a pursuer at the origin and n evaders
// uniform in [-side, side]^2. Pure functions; thread-safe. Not part of the paper; the
// distribution matches `evasion generate` in spirit (uniform positions, fixed speeds).
#ifndef EVASION_BENCHMARKS_SCENARIOS_H_
#define EVASION_BENCHMARKS_SCENARIOS_H_

#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

#include "evasion/model.h"

namespace evasion::bench {

inline Scenario RandomScenario(std::size_t n, uint64_t seed, double side = 100.0,
                               double u_min = 0.2, double u_max = 0.3) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> coord(-side, side);
  Scenario s;
  s.pursuer = Point{0.0, 0.0};
  s.evaders.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = coord(rng);
    const double y = coord(rng);
    s.evaders.push_back(Point{x, y});
  }
  s.u_min = u_min;
  s.u_max = u_max;
  return s;
}

// One speed per evader, each u_min or u_max at random (an extreme assignment).
inline std::vector<double> RandomExtremeSpeeds(const Scenario& s, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::bernoulli_distribution coin(0.5);
  std::vector<double> v(s.evaders.size());
  for (double& x : v) x = coin(rng) ? s.u_max : s.u_min;
  return v;
}

}  // namespace evasion::bench

#endif  // EVASION_BENCHMARKS_SCENARIOS_H_
