// SPDX-License-Identifier: Apache-2.0
// Conversions between evasion.v1 messages and the core value types (evasion/model.h,
// evasion/strategy.h, evasion/plan.h). Enum conversions reject values outside the schema (proto3
// enums are open, so a client can send any integer); UNSPECIFIED maps to the documented default.
// Pure functions; thread-safe.
#ifndef EVASION_API_CONVERT_H_
#define EVASION_API_CONVERT_H_

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/types/span.h"
#include "evasion/model.h"
#include "evasion/plan.h"
#include "evasion/strategy.h"
#include "evasion/v1/evasion.pb.h"
#include "google/protobuf/repeated_ptr_field.h"

namespace evasion::api {

// Seconds from `start` to now: a response's compute_seconds.
inline double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// ALGORITHM_UNSPECIFIED means EXACT. `field` names the request field in errors.
absl::StatusOr<Algorithm> AlgorithmFromProto(int value, absl::string_view field = "algorithm");
v1::Algorithm AlgorithmToProto(Algorithm algorithm);

// PURSUIT_UNSPECIFIED means MANHATTAN.
absl::StatusOr<Pursuit> PursuitFromProto(int value, absl::string_view field = "pursuit");
v1::Pursuit PursuitToProto(Pursuit pursuit);

// PLAN_METHOD_UNSPECIFIED means AUTO (PlanOptions::method).
absl::StatusOr<PlanMethod> PlanMethodFromProto(int value, absl::string_view field = "method");
v1::PlanMethod PlanMethodToProto(PlanMethod method);

Point FromProto(const v1::Point& point);
void ToProto(Point point, v1::Point* out);
std::vector<Point> FromProto(const google::protobuf::RepeatedPtrField<v1::Point>& points);

void ToProto(const Intercept& intercept, v1::Intercept* out);
void ToProto(absl::Span<const Intercept> intercepts,
             google::protobuf::RepeatedPtrField<v1::Intercept>* out);

// Scenario from the request's pursuer, evaders and speed range (not validated: the core
// does that).
Scenario ScenarioFromProto(const v1::ComputeStrategyRequest& request);

// The optional [u_min, u_max] of an InterceptTime request: none when neither is set,
// InvalidArgument naming the missing one when only one is (its values are checked by
// Evaluate).
absl::StatusOr<std::optional<SpeedRange>> SpeedRangeFromProto(
    const v1::InterceptTimeRequest& request);

}  // namespace evasion::api

#endif  // EVASION_API_CONVERT_H_
