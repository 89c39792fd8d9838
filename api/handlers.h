// SPDX-License-Identifier: Apache-2.0
// The single binding between the evasion.v1 schema and the core: each handler applies
// the service limits, converts the request, runs the core (which validates its input
// once, at its entry point) and builds the response. Both the CLI (in-process) and the
// server call these, so both give the same answers and the same errors. Thread-safe; no
// state. Errors are absl::Status with the most specific code, a message that names the
// field and the limit, and the field as structure (evasion/field_error.h).
//
// Admission (api/admission.h) runs once a call: in the handler for a caller that calls
// it directly (the CLI, the fuzzers, tests), or in the server's Dispatcher when the call
// arrives, before it waits for a compute slot, which then passes Admission::kDone.
#ifndef EVASION_API_HANDLERS_H_
#define EVASION_API_HANDLERS_H_

#include <cstdint>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "api/admission.h"
#include "api/limits.h"
#include "evasion/model.h"
#include "evasion/strategy.h"
#include "evasion/v1/evasion.pb.h"

namespace evasion::api {

absl::StatusOr<v1::ComputeStrategyResponse> ComputeStrategy(
    const v1::ComputeStrategyRequest& request, const Limits& limits,
    const Interrupt& interrupt = nullptr, Admission admission = Admission::kCheck);

absl::StatusOr<v1::InterceptTimeResponse> InterceptTime(const v1::InterceptTimeRequest& request,
                                                        const Limits& limits,
                                                        const Interrupt& interrupt = nullptr,
                                                        Admission admission = Admission::kCheck);
// The same, written into `*response` (which may live on a protobuf Arena). On error
// `*response` is left cleared. REQUIRES: response != nullptr.
absl::Status InterceptTime(const v1::InterceptTimeRequest& request, const Limits& limits,
                           const Interrupt& interrupt, v1::InterceptTimeResponse* response,
                           Admission admission = Admission::kCheck);

// InterceptTime's answer before it becomes a message: the core's schedule (its
// intercepts left empty when the request sets include_intercepts: false) and the
// response's other fields. ToProto makes the InterceptTimeResponse of it; api/wire.h
// encodes the same bytes without building the 2n messages (the gRPC server's path).
struct InterceptTimeResult {
  Schedule schedule;
  v1::Pursuit pursuit = v1::PURSUIT_UNSPECIFIED;
  double compute_seconds = 0.0;
};
// The same handler, its answer left in `*result` (meaningful only when OK).
// REQUIRES: result != nullptr.
absl::Status InterceptTime(const v1::InterceptTimeRequest& request, const Limits& limits,
                           const Interrupt& interrupt, InterceptTimeResult* result,
                           Admission admission = Admission::kCheck);
void ToProto(const InterceptTimeResult& result, v1::InterceptTimeResponse* response);

absl::StatusOr<v1::UpperBoundResponse> UpperBound(const v1::UpperBoundRequest& request,
                                                  const Limits& limits,
                                                  const Interrupt& interrupt = nullptr,
                                                  Admission admission = Admission::kCheck);

absl::StatusOr<v1::CaptureTourResponse> CaptureTour(const v1::CaptureTourRequest& request,
                                                    const Limits& limits,
                                                    const Interrupt& interrupt = nullptr,
                                                    Admission admission = Admission::kCheck);

absl::StatusOr<v1::PlanCaptureResponse> PlanCapture(const v1::PlanCaptureRequest& request,
                                                    const Limits& limits,
                                                    const Interrupt& interrupt = nullptr,
                                                    Admission admission = Admission::kCheck);

}  // namespace evasion::api

#endif  // EVASION_API_HANDLERS_H_
