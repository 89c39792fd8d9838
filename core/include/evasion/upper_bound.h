// SPDX-License-Identifier: Apache-2.0
// The paper's Theorem "Upper bound on intercept time" (Sec. IV): T(n_max) = T_nmax +
// T_transition + T_nmin, the closed-form n_max* (rounded to the nearest integer) and the
// true integer argmax of the same T over 0..n, which can differ a lot (docs/upper-bound.md);
// and Lemma "Length of EMHP tour" (Lemma 4.1) as a number. Pure functions on value types;
// thread-safe.
#ifndef EVASION_UPPER_BOUND_H_
#define EVASION_UPPER_BOUND_H_

#include <cstdint>
#include <optional>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "evasion/interrupt.h"

namespace evasion {

struct UpperBoundParams {
  // Number of evaders. REQUIRES: n >= 2.
  uint32_t n = 0;
  // REQUIRES: 0 < u_min < u_max < 1 (evasion::ValidateSpeedRange).
  double u_min = 0.0;
  double u_max = 0.0;
  // Areas of the smallest rectangles holding the u_max and the u_min evaders (the paper's
  // worst case A_max = A_min = A). REQUIRES: finite and > 0.
  double area_max = 0.0;
  double area_min = 0.0;
  // Initial offsets between the last u_max and the first u_min evader. REQUIRES: finite.
  double delta_x = 0.0;
  double delta_y = 0.0;

  absl::Status Validate() const;
};

// One evaluation of the theorem.
struct BoundTerms {
  uint32_t n_max = 0;
  double t_nmax = 0.0;        // sqrt(2 A_max n_max / (1 - u_max^2)^{3/2})
  double t_transition = 0.0;  // T_{n_min}^{n_max}
  double t_nmin = 0.0;        // sqrt(2 A_min (n_min - 1) / (1 - u_min^2)^{3/2})
  double total = 0.0;
};

// Conventions where the printed formulas are undefined: n_min - 1 < 0 (n_max = n) gives
// T_nmin = 0; n_min = 0 gives T_transition = 0 (there is no u_min evader to cross to);
// n_max = 0 keeps the transition formula with T_nmax = 0 (the crossing from the start at
// offset (delta_x, delta_y)). REQUIRES: params.Validate() is OK and n_max <= n.
BoundTerms EvaluateUpperBound(const UpperBoundParams& params, uint32_t n_max);

// The paper's closed form before rounding:
//   du^2 n / ((1 - u_min^2)^{1/2} (1 - u_max^2)^{3/2} + du^2),  du = u_min - u_max.
double PaperNMaxStar(const UpperBoundParams& params);

struct UpperBoundResult {
  double n_max_star_real = 0.0;
  BoundTerms at_star;                  // at the closed form rounded to nearest (clamped to 0..n)
  BoundTerms at_argmax;                // at the smallest maximiser of T over 0..n
  std::optional<BoundTerms> at_n_max;  // when requested
  std::vector<BoundTerms> curve;       // n_max = 0..n when requested
};

// Errors: InvalidArgument for params (names the field), InvalidArgument when n_max > n,
// OutOfRange when T(k) leaves the range of double for some k in 0..n (so every result
// is finite),
// the interrupt's status (polled every 65536 evaluations).
absl::StatusOr<UpperBoundResult> ComputeUpperBound(const UpperBoundParams& params,
                                                   std::optional<uint32_t> n_max,
                                                   bool include_curve,
                                                   const Interrupt& interrupt = nullptr);

// Lemma "Length of EMHP tour" (4.1): m points in an l x h rectangle have a path through
// all of them, from one side of length l to the opposite one, of length at most
// sqrt(2 l h m) + h + 2.5 l (the paper prints "+ 2.5", a unit-width leftover:
// docs/upper-bound.md, erratum 1). Every Hamiltonian path through the points is then at
// least as short when it is the shortest one, so it bounds the EMHP length.
// InvalidArgument naming l, h or m unless l, h are finite and > 0 and m >= 1.
absl::StatusOr<double> EmhpLengthBound(double l, double h, uint64_t m);

}  // namespace evasion

#endif  // EVASION_UPPER_BOUND_H_
