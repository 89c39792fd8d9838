// SPDX-License-Identifier: Apache-2.0
// Admission: every count and size limit of a request (evaders, pursuers, n, the response
// and memory budgets of api/budget.h, seq_grec_max_passes), checked from the request's
// sizes alone, so that the server refuses an over-limit call when it arrives, before it
// waits for a compute slot. It runs once a call: there on the server (which then tells
// the handler Admission::kDone), in the handler for a direct caller such as the CLI.
// Pure; thread-safe.
#ifndef EVASION_API_ADMISSION_H_
#define EVASION_API_ADMISSION_H_

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "api/limits.h"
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

// Whether a handler (api/handlers.h) runs Admit on its request (kCheck) or its caller
// already has, with the same limits (kDone: the server's Dispatcher, when the call arrived).
enum class Admission { kCheck, kDone };

// Admit, unless `admission` is kDone.
template <class Request>
absl::Status AdmitUnlessDone(const Request& request, const Limits& limits, Admission admission) {
  return admission == Admission::kDone ? absl::OkStatus() : Admit(request, limits);
}

// The count limits of Admit (evaders, pursuers) from a request's encoded bytes, before
// they are parsed: a message of empty sub-messages parses to ~17 times its wire size and
// ~0.5 s of CPU for 4 MB (issue 17, D10), so a transport that parses its own bytes calls
// this first. Walks the top-level tags once (no allocation); OK when the bytes are not
// valid protobuf (the parse then refuses them). Defined for the five request types.
template <class Request>
absl::Status AdmitWire(absl::string_view wire, const Limits& limits);
template <>
absl::Status AdmitWire<v1::ComputeStrategyRequest>(absl::string_view wire, const Limits& limits);
template <>
absl::Status AdmitWire<v1::InterceptTimeRequest>(absl::string_view wire, const Limits& limits);
template <>
absl::Status AdmitWire<v1::UpperBoundRequest>(absl::string_view wire, const Limits& limits);
template <>
absl::Status AdmitWire<v1::CaptureTourRequest>(absl::string_view wire, const Limits& limits);
template <>
absl::Status AdmitWire<v1::PlanCaptureRequest>(absl::string_view wire, const Limits& limits);

}  // namespace evasion::api

#endif  // EVASION_API_ADMISSION_H_
