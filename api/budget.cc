// SPDX-License-Identifier: Apache-2.0
#include "api/budget.h"

#include <algorithm>

#include "absl/strings/str_cat.h"
#include "api/limits.h"
#include "evasion/field_error.h"

namespace evasion::api {
namespace {

// Working memory of the core per evader or point, generous (measured peaks are well
// below; docs/service.md). Scenario, speeds, schedule, EXACT's frontier history,
// SEQ-GreC's copies:
constexpr uint64_t kStrategyCoreBytesPerEvader = 512;
constexpr uint64_t kInterceptCoreBytesPerEvader = 256;
// Neighbour lists, k-d tree, orders and the simulated schedule of a capture tour:
constexpr uint64_t kTourCoreBytesPerPoint = 1024;
// Assignment, per-pursuer tours (neighbour lists, k-d tree, orders) and schedules of a
// heuristic plan; twice a capture tour's per point:
constexpr uint64_t kPlanCoreBytesPerEvader = 2048;
// One curve row (BoundTerms) before it becomes a message:
constexpr uint64_t kCurveCoreBytesPerRow = 40;

}  // namespace

uint64_t VarintBytes(uint64_t v) {
  uint64_t bytes = 1;
  while (v >= 0x80) {
    v >>= 7;
    ++bytes;
  }
  return bytes;
}

CallBudget MakeBudget(uint64_t core_bytes, uint64_t response_bytes) {
  CallBudget b;
  b.response_bytes = response_bytes;
  b.memory_bytes = core_bytes + 3 * response_bytes + 4 * response_bytes;
  return b;
}

CallBudget BudgetOf(const v1::ComputeStrategyRequest& request) {
  const uint64_t n = static_cast<uint64_t>(request.evaders_size());
  const uint64_t bytes = kResponseOverheadBytes + 1 + VarintBytes(8 * n) + 8 * n +
                         (WantsIntercepts(request) ? kMaxInterceptBytes * n : 0);
  return MakeBudget(kStrategyCoreBytesPerEvader * n, bytes);
}

CallBudget BudgetOf(const v1::InterceptTimeRequest& request) {
  const uint64_t n = static_cast<uint64_t>(request.evaders_size());
  const uint64_t bytes =
      kResponseOverheadBytes + (WantsIntercepts(request) ? kMaxInterceptBytes * n : 0);
  return MakeBudget(kInterceptCoreBytesPerEvader * n, bytes);
}

uint64_t CurveRows(const v1::UpperBoundRequest& request) {
  if (!request.include_curve()) return 0;
  const uint64_t all = uint64_t{request.n()} + 1;
  const uint64_t points = request.curve_points();
  return (points < 2 || points >= all) ? all : points;
}

CallBudget BudgetOf(const v1::UpperBoundRequest& request) {
  const uint64_t rows = CurveRows(request);
  const uint64_t bytes =
      kResponseOverheadBytes + 3 * kMaxBoundPartsBytes + rows * kMaxBoundPartsBytes;
  return MakeBudget(rows * kCurveCoreBytesPerRow, bytes);
}

CallBudget BudgetOf(const v1::CaptureTourRequest& request) {
  const uint64_t n = static_cast<uint64_t>(request.evaders_size());
  const uint64_t order = n == 0 ? 0 : 1 + VarintBytes(5 * n) + VarintBytes(n - 1) * n;
  const uint64_t bytes =
      kResponseOverheadBytes + order + (WantsIntercepts(request) ? kMaxInterceptBytes * n : 0);
  return MakeBudget(kTourCoreBytesPerPoint * n, bytes);
}

CallBudget BudgetOf(const v1::PlanCaptureRequest& request) {
  const uint64_t n = static_cast<uint64_t>(request.evaders_size());
  const uint64_t m = static_cast<uint64_t>(request.pursuers_size());
  // Every evader appears in exactly one plan: its order entry, speed and intercept.
  const uint64_t per_evader = (n == 0 ? 1 : VarintBytes(n - 1)) + 8 + kMaxInterceptBytes;
  const uint64_t bytes = kResponseOverheadBytes + m * kMaxPursuerPlanBytes + n * per_evader;
  return MakeBudget(kPlanCoreBytesPerEvader * n, bytes);
}

uint64_t PlanExactFrontierCap(const v1::PlanCaptureRequest& request, const Limits& limits) {
  const uint64_t used = BudgetOf(request).memory_bytes;
  if (used >= limits.max_call_memory_bytes) return 1;
  return std::max<uint64_t>(1, (limits.max_call_memory_bytes - used) / kPlanExactBytesPerFrontier);
}

absl::Status CheckBudget(const CallBudget& budget, const Limits& limits, absl::string_view field,
                         absl::string_view what, absl::string_view remedy) {
  if (budget.response_bytes > limits.max_response_bytes) {
    return FieldError(absl::StatusCode::kResourceExhausted, field,
                      absl::StrCat(what, ": the response would be up to ", budget.response_bytes,
                                   " bytes, over the limit of ", limits.max_response_bytes,
                                   " bytes (--max-message-bytes); ", remedy));
  }
  if (budget.memory_bytes > limits.max_call_memory_bytes) {
    return FieldError(
        absl::StatusCode::kResourceExhausted, field,
        absl::StrCat(what, ": the call would need about ", budget.memory_bytes,
                     " bytes of memory, over the limit of ", limits.max_call_memory_bytes,
                     " bytes (--max-call-memory-bytes); ", remedy));
  }
  return absl::OkStatus();
}

}  // namespace evasion::api
