// SPDX-License-Identifier: Apache-2.0
// Bounded work per request: the size of a response and the memory of a call, known from
// the request alone before any work starts. Each handler checks its request against
// Limits::max_response_bytes (the server sets it to --max-message-bytes) and
// Limits::max_call_memory_bytes (--max-call-memory-bytes). Pure functions; thread-safe.
#ifndef EVASION_API_BUDGET_H_
#define EVASION_API_BUDGET_H_

#include <cstdint>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "evasion/v1/evasion.pb.h"

namespace evasion::api {

struct Limits;

// Upper bounds of the encoded (binary protobuf) size of the parts of a response. Proto3
// leaves out fields at their default, so the real size is at most these.
// One Intercept inside a repeated field: tag + length + 4 doubles + Point + index + bool.
inline constexpr uint64_t kMaxInterceptBytes = 57;
// One BoundParts inside a repeated field (or a singular field): tag + length + uint32 +
// 4 doubles.
inline constexpr uint64_t kMaxBoundPartsBytes = 44;
// Scalar fields and strings of any response (optimality_note included).
inline constexpr uint64_t kResponseOverheadBytes = 1024;
// One PursuerPlan inside a repeated field, without its per-evader parts: tag + length +
// pursuer_index + the packed order and speeds headers + total_time + worst_case_time.
inline constexpr uint64_t kMaxPursuerPlanBytes = 48;
// EXACT planning (evasion/plan.h) keeps a back-pointer per frontier plus two layers of
// Pareto states: measured about 35 bytes of RSS per frontier kept (n = 16, 4.2 M
// frontiers, 148 MB; docs/plan.md); counted as 48.
inline constexpr uint64_t kPlanExactBytesPerFrontier = 48;

// The estimate of one call.
struct CallBudget {
  uint64_t response_bytes = 0;  // upper bound of the encoded response
  uint64_t memory_bytes = 0;    // working memory of the core plus the response and its JSON
};

// `core_bytes` is the core's working memory for the request; the response is counted
// three times more in memory (message objects) and four times more as JSON text.
CallBudget MakeBudget(uint64_t core_bytes, uint64_t response_bytes);

// ResourceExhausted when `budget` passes a limit, carrying `field` (the request field
// that makes the response large: "evaders", "curve_points") as its FieldError field. The
// message starts with `what` (that field and its size), then names the limit and its
// flag, and `remedy` (how to ask for less).
absl::Status CheckBudget(const CallBudget& budget, const Limits& limits, absl::string_view field,
                         absl::string_view what, absl::string_view remedy);

// Encoded size of a varint holding `v`.
uint64_t VarintBytes(uint64_t v);

// The budget of each request, from its sizes only (evader count, include_intercepts,
// include_curve and curve_points); no other field is read and nothing is validated.
CallBudget BudgetOf(const v1::ComputeStrategyRequest& request);
CallBudget BudgetOf(const v1::InterceptTimeRequest& request);
CallBudget BudgetOf(const v1::UpperBoundRequest& request);
CallBudget BudgetOf(const v1::CaptureTourRequest& request);
CallBudget BudgetOf(const v1::PlanCaptureRequest& request);

// The most frontiers EXACT planning may keep so that its memory stays within
// limits.max_call_memory_bytes, less what BudgetOf(request) already counts; at least 1.
// The handler passes min(this, PlanOptions' default) as PlanOptions::max_exact_frontiers,
// so EXACT's memory is bounded before it starts (it refuses with RESOURCE_EXHAUSTED when
// it would keep more).
uint64_t PlanExactFrontierCap(const v1::PlanCaptureRequest& request, const Limits& limits);

// Rows of UpperBoundResponse.curve the request asks for: 0 without include_curve, else
// n + 1, or curve_points when it is in [2, n].
uint64_t CurveRows(const v1::UpperBoundRequest& request);

// include_intercepts, which is true when unset.
template <class Request>
bool WantsIntercepts(const Request& request) {
  return !request.has_include_intercepts() || request.include_intercepts();
}

}  // namespace evasion::api

#endif  // EVASION_API_BUDGET_H_
