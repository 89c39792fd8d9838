// SPDX-License-Identifier: Apache-2.0
// Held-Karp dynamic programme for the EMHP (evasion/tour.h): O(2^(m-1) (m-1)^2) time,
// proven optimal, with the fixed end allowed only as the last point. Thread-safe.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "evasion/checks.h"
#include "tour/emhp_internal.h"

namespace evasion {

using tour_internal::Dist;
using tour_internal::FinishEmhp;
using tour_internal::kInf;
using tour_internal::TinyEmhp;
using tour_internal::ValidateEmhp;

absl::StatusOr<EmhpPath> HeldKarpEmhp(absl::Span<const Point> points, const EmhpOptions& options) {
  EVASION_RETURN_IF_ERROR(ValidateEmhp(points, options));
  const std::size_t m = points.size();
  if (m > kHeldKarpMaxPoints) {
    return absl::ResourceExhaustedError(
        absl::StrCat("Held-Karp needs m <= ", kHeldKarpMaxPoints, " points (got ", m, ")"));
  }
  if (m <= 3) return TinyEmhp(points, options);
  std::vector<std::size_t> others;
  for (std::size_t i = 0; i < m; ++i) {
    if (i != options.start) others.push_back(i);
  }
  const std::size_t r = others.size();
  const std::size_t full = (std::size_t{1} << r) - 1;
  std::vector<double> dp((full + 1) * r, kInf);
  std::vector<uint8_t> parent((full + 1) * r, 0xff);
  for (std::size_t j = 0; j < r; ++j) {
    dp[(std::size_t{1} << j) * r + j] = Dist(points[options.start], points[others[j]]);
  }
  const std::size_t fixed_end =
      options.end ? static_cast<std::size_t>(std::find(others.begin(), others.end(), *options.end) -
                                             others.begin())
                  : r;
  internal::InterruptPoller poller(options.interrupt, 1 << 14);
  for (std::size_t mask = 1; mask <= full; ++mask) {
    EVASION_RETURN_IF_ERROR(poller.Tick(r * r));
    for (std::size_t j = 0; j < r; ++j) {
      if (!(mask >> j & 1)) continue;
      const double base = dp[mask * r + j];
      if (base == kInf) continue;
      // The fixed end may only be the last point.
      if (j == fixed_end && mask != full) continue;
      for (std::size_t t = 0; t < r; ++t) {
        if (mask >> t & 1) continue;
        const std::size_t next = mask | (std::size_t{1} << t);
        const double value = base + Dist(points[others[j]], points[others[t]]);
        if (value < dp[next * r + t]) {
          dp[next * r + t] = value;
          parent[next * r + t] = static_cast<uint8_t>(j);
        }
      }
    }
  }
  std::size_t last = 0;
  double best = kInf;
  for (std::size_t j = 0; j < r; ++j) {
    if (fixed_end < r && j != fixed_end) continue;
    double value = dp[full * r + j];
    if (fixed_end == r) value += options.end_weight_y * points[others[j]].y;
    if (value < best) {
      best = value;
      last = j;
    }
  }
  if (best == kInf) {
    // No path of finite length (coordinates near the range of double; found by
    // fuzz_proto_request through PlanCapture): the parents are unset, so keep a valid
    // order instead, as TinyEmhp does; the caller reports the non-finite length.
    std::vector<std::size_t> order{options.start};
    for (std::size_t k = 0; k < r; ++k) {
      if (k != fixed_end) order.push_back(others[k]);
    }
    if (fixed_end < r) order.push_back(others[fixed_end]);
    return FinishEmhp(points, std::move(order), options, false);
  }
  std::vector<std::size_t> order(m);
  std::size_t mask = full, j = last;
  for (std::size_t i = m - 1; i >= 1; --i) {
    order[i] = others[j];
    const std::size_t pj = parent[mask * r + j];
    mask &= ~(std::size_t{1} << j);
    j = pj;
  }
  order[0] = options.start;
  return FinishEmhp(points, std::move(order), options, true);
}

}  // namespace evasion
