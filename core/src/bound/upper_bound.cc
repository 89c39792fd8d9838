// SPDX-License-Identifier: Apache-2.0
// The upper-bound theorem (evasion/upper_bound.h).
#include "evasion/upper_bound.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "evasion/checks.h"
#include "evasion/field_error.h"
#include "evasion/model.h"
#include "internal/solvers.h"

namespace evasion {
absl::Status UpperBoundParams::Validate() const {
  EVASION_RETURN_IF_ERROR(RequireAtLeast("n", n, 2));
  EVASION_RETURN_IF_ERROR(ValidateSpeedRange(u_min, u_max));
  EVASION_RETURN_IF_ERROR(RequireFiniteAndGreater("area_max", area_max, 0));
  EVASION_RETURN_IF_ERROR(RequireFiniteAndGreater("area_min", area_min, 0));
  EVASION_RETURN_IF_ERROR(RequireFinite("delta_x", delta_x));
  return RequireFinite("delta_y", delta_y);
}

BoundTerms EvaluateUpperBound(const UpperBoundParams& p, uint32_t n_max) {
  BoundTerms t;
  t.n_max = n_max;
  const double w_max = 1.0 - p.u_max * p.u_max;
  const double w_min = 1.0 - p.u_min * p.u_min;
  t.t_nmax = std::sqrt(2.0 * p.area_max * n_max / std::pow(w_max, 1.5));
  const uint32_t n_min = p.n - n_max;
  if (n_min >= 1) {
    // Euclidean stage of a u_min evader at offset (delta_x, g) from the pursuer; the
    // second form avoids cancellation when g is large and negative (the usual case).
    const double g = p.delta_y + (p.u_min - p.u_max) * t.t_nmax;
    const double a = p.u_min * g / w_min;
    const double b = std::sqrt(p.delta_x * p.delta_x / w_min + (g / w_min) * (g / w_min));
    t.t_transition = a >= 0.0 ? a + b : (p.delta_x * p.delta_x + g * g) / w_min / (b - a);
  }
  if (n_min >= 2) {
    t.t_nmin = std::sqrt(2.0 * p.area_min * (n_min - 1) / std::pow(w_min, 1.5));
  }
  t.total = t.t_nmax + t.t_transition + t.t_nmin;
  return t;
}

double PaperNMaxStar(const UpperBoundParams& p) {
  const double du2 = (p.u_min - p.u_max) * (p.u_min - p.u_max);
  const double denom =
      std::sqrt(1.0 - p.u_min * p.u_min) * std::pow(1.0 - p.u_max * p.u_max, 1.5) + du2;
  return du2 * p.n / denom;
}

absl::StatusOr<UpperBoundResult> ComputeUpperBound(const UpperBoundParams& params,
                                                   std::optional<uint32_t> n_max,
                                                   bool include_curve, const Interrupt& interrupt) {
  EVASION_RETURN_IF_ERROR(params.Validate());
  if (n_max.has_value() && *n_max > params.n) {
    return InvalidFieldError("n_max",
                             absl::StrCat("n_max must be <= n (", params.n, ", got ", *n_max, ")"));
  }
  UpperBoundResult out;
  out.n_max_star_real = PaperNMaxStar(params);
  const double rounded = std::round(out.n_max_star_real);  // halves away from zero
  const uint32_t star =
      rounded <= 0.0 ? 0 : (rounded >= params.n ? params.n : static_cast<uint32_t>(rounded));
  out.at_star = EvaluateUpperBound(params, star);
  if (n_max.has_value()) out.at_n_max = EvaluateUpperBound(params, *n_max);
  if (include_curve) out.curve.reserve(std::size_t{params.n} + 1);
  internal::InterruptPoller poller(interrupt, 1 << 16);
  bool first = true;
  for (uint32_t k = 0;; ++k) {
    EVASION_RETURN_IF_ERROR(poller.Tick());
    const BoundTerms t = EvaluateUpperBound(params, k);
    if (!std::isfinite(t.total)) {
      return absl::OutOfRangeError(
          absl::StrCat("bound exceeds the range of double at n_max = ", k, " (got ", t.total, ")"));
    }
    if (first || t.total > out.at_argmax.total) out.at_argmax = t;  // ties: smallest n_max
    first = false;
    if (include_curve) out.curve.push_back(t);
    if (k == params.n) break;
  }
  return out;
}

absl::StatusOr<double> EmhpLengthBound(double l, double h, uint64_t m) {
  EVASION_RETURN_IF_ERROR(RequireFiniteAndGreater("l", l, 0));
  EVASION_RETURN_IF_ERROR(RequireFiniteAndGreater("h", h, 0));
  EVASION_RETURN_IF_ERROR(RequireAtLeast("m", m, 1));
  return std::sqrt(2.0 * l * h * static_cast<double>(m)) + h + 2.5 * l;
}

}  // namespace evasion
