// The paper's Theorem "Upper bound on intercept time" (Sec. IV): T(n_max) = T_nmax +
// T_transition + T_nmin, the closed-form n_max* (rounded to the nearest integer) and the
// true integer argmax of the same T over 0..n, which can differ a lot (docs/upper-bound.md).
// Pure functions on value types; thread-safe.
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
  BoundTerms at_star;    // at the closed form rounded to nearest (clamped to 0..n)
  BoundTerms at_argmax;  // at the smallest maximiser of T over 0..n
  std::optional<BoundTerms> at_n_max;  // when requested
  std::vector<BoundTerms> curve;       // n_max = 0..n when requested
};

// Errors: InvalidArgument for params (names the field), InvalidArgument when n_max > n,
// the interrupt's status (polled every 65536 evaluations).
absl::StatusOr<UpperBoundResult> ComputeUpperBound(const UpperBoundParams& params,
                                                   std::optional<uint32_t> n_max,
                                                   bool include_curve,
                                                   const Interrupt& interrupt = nullptr);

}  // namespace evasion

#endif  // EVASION_UPPER_BOUND_H_
