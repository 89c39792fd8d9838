// SPDX-License-Identifier: Apache-2.0
// ComputeStrategy and InterceptTime handlers. UpperBound and CaptureTour live in
// handlers_bound.cc, PlanCapture in handlers_plan.cc, Limits in limits.cc.
#include "api/handlers.h"

#include <chrono>
#include <optional>
#include <string>

#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "api/admission.h"
#include "api/budget.h"
#include "api/convert.h"
#include "evasion/checks.h"
#include "evasion/field_error.h"

namespace evasion::api {

absl::StatusOr<v1::ComputeStrategyResponse> ComputeStrategy(
    const v1::ComputeStrategyRequest& request, const Limits& limits, const Interrupt& interrupt,
    Admission admission) {
  const auto start = std::chrono::steady_clock::now();
  StrategyOptions options;  // its defaults stand for the request's zeros
  absl::StatusOr<Algorithm> algorithm = AlgorithmFromProto(request.algorithm());
  if (!algorithm.ok()) return algorithm.status();
  absl::StatusOr<Pursuit> pursuit = PursuitFromProto(request.pursuit());
  if (!pursuit.ok()) return pursuit.status();
  EVASION_RETURN_IF_ERROR(AdmitUnlessDone(request, limits, admission));
  const bool with_intercepts = WantsIntercepts(request);
  if (request.seq_grec_max_passes() != 0) {
    options.seq_grec_max_passes = static_cast<int>(request.seq_grec_max_passes());
  }
  options.algorithm = *algorithm;
  options.pursuit = *pursuit;
  if (request.delta() != 0.0) options.delta = request.delta();
  options.seed = request.seed();
  options.max_exhaustive_n = limits.max_exhaustive_n;
  options.max_sampling_work = limits.max_sampling_work;
  options.interrupt = interrupt;

  // The core validates the scenario and the options (the one place that does).
  absl::StatusOr<StrategyResult> result =
      evasion::ComputeStrategy(ScenarioFromProto(request), options);
  if (!result.ok()) return result.status();

  v1::ComputeStrategyResponse response;
  response.mutable_speeds()->Assign(result->speeds.begin(), result->speeds.end());
  response.set_total_time(result->schedule.total_time);
  if (with_intercepts) ToProto(result->schedule.intercepts, response.mutable_intercepts());
  response.set_proven_optimal(result->proven_optimal);
  response.set_algorithm_used(AlgorithmToProto(result->algorithm_used));
  response.set_pursuit(PursuitToProto(*pursuit));
  response.set_optimality_note(result->optimality_note);
  response.set_samples(result->samples);
  response.set_frontier_max(static_cast<uint32_t>(result->frontier_max));
  response.set_passes(static_cast<uint32_t>(result->passes));
  response.set_compute_seconds(SecondsSince(start));
  return response;
}

absl::Status InterceptTime(const v1::InterceptTimeRequest& request, const Limits& limits,
                           const Interrupt& interrupt, InterceptTimeResult* result,
                           Admission admission) {
  const auto start = std::chrono::steady_clock::now();
  absl::StatusOr<Pursuit> pursuit = PursuitFromProto(request.pursuit());
  if (!pursuit.ok()) return pursuit.status();
  EVASION_RETURN_IF_ERROR(AdmitUnlessDone(request, limits, admission));
  const bool with_intercepts = WantsIntercepts(request);
  absl::StatusOr<std::optional<SpeedRange>> range = SpeedRangeFromProto(request);
  if (!range.ok()) return range.status();

  // Evaluate validates positions, speeds and the range.
  absl::StatusOr<Schedule> schedule = Evaluate(
      FromProto(request.pursuer()), FromProto(request.evaders()),
      absl::MakeConstSpan(request.speeds().data(), request.speeds_size()), *pursuit, *range);
  if (!schedule.ok()) return schedule.status();
  // Evaluation is O(n) and does not poll; honour a deadline that has already passed.
  if (interrupt) {
    EVASION_RETURN_IF_ERROR(interrupt());
  }

  result->schedule = *std::move(schedule);
  if (!with_intercepts) result->schedule.intercepts.clear();
  result->pursuit = PursuitToProto(*pursuit);
  result->compute_seconds = SecondsSince(start);
  return absl::OkStatus();
}

void ToProto(const InterceptTimeResult& result, v1::InterceptTimeResponse* response) {
  response->set_total_time(result.schedule.total_time);
  ToProto(result.schedule.intercepts, response->mutable_intercepts());
  response->set_pursuit(result.pursuit);
  response->set_compute_seconds(result.compute_seconds);
}

// The two message forms of the handler above.
absl::StatusOr<v1::InterceptTimeResponse> InterceptTime(const v1::InterceptTimeRequest& request,
                                                        const Limits& limits,
                                                        const Interrupt& interrupt,
                                                        Admission admission) {
  v1::InterceptTimeResponse response;
  EVASION_RETURN_IF_ERROR(InterceptTime(request, limits, interrupt, &response, admission));
  return response;
}

absl::Status InterceptTime(const v1::InterceptTimeRequest& request, const Limits& limits,
                           const Interrupt& interrupt, v1::InterceptTimeResponse* response,
                           Admission admission) {
  response->Clear();
  InterceptTimeResult result;
  EVASION_RETURN_IF_ERROR(InterceptTime(request, limits, interrupt, &result, admission));
  ToProto(result, response);
  return absl::OkStatus();
}

}  // namespace evasion::api
