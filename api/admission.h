// Admission: every count and size limit of a request (evaders, pursuers, n, the response
// and memory budgets of api/budget.h, seq_grec_max_passes), checked from the request's
// sizes alone, so that the server refuses an over-limit call when it arrives, before it
// waits for a compute slot. The handlers run the same checks (same messages), so a call
// admitted here may still be refused there only for an invalid field. Pure; thread-safe.
#ifndef EVASION_API_ADMISSION_H_
#define EVASION_API_ADMISSION_H_

#include "absl/status/status.h"
#include "api/handlers.h"
#include "evasion/v1/evasion.pb.h"

namespace evasion::api {

// OK, or ResourceExhausted naming the field, the limit and its flag. Reads only counts
// and the fields that size the response (include_intercepts, include_curve,
// curve_points); O(1) in the request's size.
absl::Status Admit(const v1::ComputeStrategyRequest& request, const Limits& limits);
absl::Status Admit(const v1::InterceptTimeRequest& request, const Limits& limits);
// Leaves the budget to the handler when curve_points is invalid (it is refused there with
// InvalidArgument before any work; the request is a few bytes, whatever its n).
absl::Status Admit(const v1::UpperBoundRequest& request, const Limits& limits);
absl::Status Admit(const v1::CaptureTourRequest& request, const Limits& limits);
absl::Status Admit(const v1::PlanCaptureRequest& request, const Limits& limits);

}  // namespace evasion::api

#endif  // EVASION_API_ADMISSION_H_
