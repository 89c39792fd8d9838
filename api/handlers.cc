// ComputeStrategy and InterceptTime handlers and Limits::Validate. UpperBound and
// CaptureTour live in handlers_bound.cc.
#include "api/handlers.h"

#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "api/budget.h"
#include "api/convert.h"
#include "api/json.h"

namespace evasion::api {
namespace {

constexpr double kDefaultDelta = 0.1;
constexpr uint32_t kDefaultSeqGreCPasses = 2;
constexpr char kNoInterceptsRemedy[] =
    "set include_intercepts: false, send fewer evaders or raise the limit";
constexpr char kFewerRemedy[] = "send fewer evaders or raise the limit";

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

absl::Status CheckEvaderCount(int n, const Limits& limits) {
  if (n == 0) return absl::InvalidArgumentError("evaders must contain at least 1 evader (got 0)");
  if (static_cast<uint64_t>(n) > limits.max_evaders) {
    return absl::ResourceExhaustedError(absl::StrCat(
        "evaders: ", n, " exceeds the limit of ", limits.max_evaders, " per request"));
  }
  return absl::OkStatus();
}

// The core reports a non-finite time with OverflowError naming the evader; this is the
// last line of defence so that inf or nan never reaches a client as an answer.
absl::Status CheckScheduleFinite(const Schedule& schedule) {
  for (std::size_t k = 0; k < schedule.intercepts.size(); ++k) {
    const Intercept& i = schedule.intercepts[k];
    if (!std::isfinite(i.time) || !std::isfinite(i.stage_time) || !std::isfinite(i.point.x) ||
        !std::isfinite(i.point.y)) {
      return OverflowError(i.evader);
    }
  }
  if (!std::isfinite(schedule.total_time)) {
    return OverflowError(schedule.intercepts.empty() ? 0 : schedule.intercepts.back().evader);
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status Limits::Validate() const {
  if (max_evaders < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("max_evaders must be >= 1 (got ", max_evaders, ")"));
  }
  if (max_exhaustive_n < 1 || max_exhaustive_n > 40) {
    return absl::InvalidArgumentError(
        absl::StrCat("max_exhaustive_n must be in [1, 40] (got ", max_exhaustive_n, ")"));
  }
  if (max_sampling_work < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("max_sampling_work must be >= 1 (got ", max_sampling_work, ")"));
  }
  if (max_bound_n < 2) {
    return absl::InvalidArgumentError(
        absl::StrCat("max_bound_n must be >= 2 (got ", max_bound_n, ")"));
  }
  if (max_tour_points < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("max_tour_points must be >= 1 (got ", max_tour_points, ")"));
  }
  if (max_seq_grec_passes < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("max_seq_grec_passes must be >= 1 (got ", max_seq_grec_passes, ")"));
  }
  if (max_response_bytes < 1024) {
    return absl::InvalidArgumentError(
        absl::StrCat("max_response_bytes must be >= 1024 (got ", max_response_bytes, ")"));
  }
  if (max_call_memory_bytes < (uint64_t{1} << 20)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "max_call_memory_bytes must be >= 1 MiB (got ", max_call_memory_bytes, ")"));
  }
  if (max_plan_exact_evaders < 1 || max_plan_exact_evaders > 24) {
    return absl::InvalidArgumentError(absl::StrCat(
        "max_plan_exact_evaders must be in [1, 24] (got ", max_plan_exact_evaders, ")"));
  }
  if (max_plan_exact_evaders_multi < 1 || max_plan_exact_evaders_multi > 20) {
    return absl::InvalidArgumentError(
        absl::StrCat("max_plan_exact_evaders_multi must be in [1, 20] (got ",
                     max_plan_exact_evaders_multi, ")"));
  }
  if (max_plan_evaders < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("max_plan_evaders must be >= 1 (got ", max_plan_evaders, ")"));
  }
  if (max_plan_pursuers < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("max_plan_pursuers must be >= 1 (got ", max_plan_pursuers, ")"));
  }
  return absl::OkStatus();
}

absl::StatusOr<v1::ComputeStrategyResponse> ComputeStrategy(
    const v1::ComputeStrategyRequest& request, const Limits& limits,
    const Interrupt& interrupt) {
  const auto start = std::chrono::steady_clock::now();
  absl::StatusOr<Algorithm> algorithm = AlgorithmFromProto(request.algorithm());
  if (!algorithm.ok()) return algorithm.status();
  absl::StatusOr<Pursuit> pursuit = PursuitFromProto(request.pursuit());
  if (!pursuit.ok()) return pursuit.status();
  if (absl::Status s = CheckEvaderCount(request.evaders_size(), limits); !s.ok()) return s;
  const bool with_intercepts = WantsIntercepts(request);
  if (absl::Status s = CheckBudget(BudgetOf(request), limits,
                                   absl::StrCat("evaders (", request.evaders_size(), ")"),
                                   with_intercepts ? kNoInterceptsRemedy : kFewerRemedy);
      !s.ok()) {
    return s;
  }

  const Scenario scenario = ScenarioFromProto(request);
  if (absl::Status s = scenario.Validate(); !s.ok()) return s;

  const double delta = request.delta() == 0.0 ? kDefaultDelta : request.delta();
  if (!std::isfinite(delta)) {
    return absl::InvalidArgumentError(absl::StrCat("delta must be finite (got ", delta, ")"));
  }
  if (!(delta > 0.0 && delta < 1.0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("delta must be in (0, 1) (got ", delta, ")"));
  }
  const uint32_t passes = request.seq_grec_max_passes() == 0 ? kDefaultSeqGreCPasses
                                                             : request.seq_grec_max_passes();
  if (passes > limits.max_seq_grec_passes) {
    return absl::ResourceExhaustedError(
        absl::StrCat("seq_grec_max_passes: ", passes, " exceeds the limit of ",
                     limits.max_seq_grec_passes));
  }

  StrategyOptions options;
  options.algorithm = *algorithm;
  options.pursuit = *pursuit;
  options.delta = delta;
  options.seed = request.seed();
  options.max_exhaustive_n = limits.max_exhaustive_n;
  options.max_sampling_work = limits.max_sampling_work;
  options.seq_grec_max_passes = static_cast<int>(passes);
  options.interrupt = interrupt;
  if (absl::Status s = options.Validate(); !s.ok()) return s;

  absl::StatusOr<StrategyResult> result = evasion::ComputeStrategy(scenario, options);
  if (!result.ok()) return result.status();
  if (absl::Status s = CheckScheduleFinite(result->schedule); !s.ok()) return s;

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
  if (absl::Status s = CheckAllFinite(response); !s.ok()) return s;
  response.set_compute_seconds(SecondsSince(start));
  return response;
}

absl::StatusOr<v1::InterceptTimeResponse> InterceptTime(const v1::InterceptTimeRequest& request,
                                                        const Limits& limits,
                                                        const Interrupt& interrupt) {
  const auto start = std::chrono::steady_clock::now();
  absl::StatusOr<Pursuit> pursuit = PursuitFromProto(request.pursuit());
  if (!pursuit.ok()) return pursuit.status();
  const int n = request.evaders_size();
  if (absl::Status s = CheckEvaderCount(n, limits); !s.ok()) return s;
  if (request.speeds_size() != n) {
    return absl::InvalidArgumentError(absl::StrCat("speeds must have one entry per evader (got ",
                                                   request.speeds_size(), " speeds for ", n,
                                                   " evaders)"));
  }
  const bool with_intercepts = WantsIntercepts(request);
  if (absl::Status s = CheckBudget(BudgetOf(request), limits, absl::StrCat("evaders (", n, ")"),
                                   with_intercepts ? kNoInterceptsRemedy : kFewerRemedy);
      !s.ok()) {
    return s;
  }
  if (absl::Status s = ValidateFinitePoint(request.pursuer(), "pursuer"); !s.ok()) return s;
  for (int i = 0; i < n; ++i) {
    if (absl::Status s = ValidateFinitePoint(request.evaders(i), absl::StrCat("evaders[", i, "]"));
        !s.ok()) {
      return s;
    }
  }
  if (request.has_u_min() != request.has_u_max()) {
    return absl::InvalidArgumentError(absl::StrCat(
        request.has_u_min() ? "u_max" : "u_min", " must be set when ",
        request.has_u_min() ? "u_min" : "u_max", " is set (set both or neither)"));
  }
  const bool ranged = request.has_u_min();
  if (ranged) {
    if (absl::Status s = ValidateSpeedRange(request.u_min(), request.u_max()); !s.ok()) return s;
  }
  for (int i = 0; i < n; ++i) {
    const double v = request.speeds(i);
    if (!std::isfinite(v)) {
      return absl::InvalidArgumentError(
          absl::StrCat("speeds[", i, "] must be finite (got ", v, ")"));
    }
    if (ranged && !(v >= request.u_min() && v <= request.u_max())) {
      return absl::InvalidArgumentError(absl::StrCat("speeds[", i, "] must be in [u_min, u_max] = [",
                                                     request.u_min(), ", ", request.u_max(),
                                                     "] (got ", v, ")"));
    }
    if (!(v > 0.0 && v < 1.0)) {
      return absl::InvalidArgumentError(
          absl::StrCat("speeds[", i, "] must be in (0, 1) (got ", v, ")"));
    }
  }
  // Evaluation is O(n) and does not poll; honour a deadline that has already passed.
  if (interrupt) {
    if (absl::Status s = interrupt(); !s.ok()) return s;
  }

  const std::vector<Point> evaders = FromProto(request.evaders());
  absl::StatusOr<Schedule> schedule =
      Evaluate(FromProto(request.pursuer()), evaders,
               absl::MakeConstSpan(request.speeds().data(), request.speeds_size()), *pursuit);
  if (!schedule.ok()) return schedule.status();
  if (absl::Status s = CheckScheduleFinite(*schedule); !s.ok()) return s;

  v1::InterceptTimeResponse response;
  response.set_total_time(schedule->total_time);
  if (with_intercepts) ToProto(schedule->intercepts, response.mutable_intercepts());
  response.set_pursuit(PursuitToProto(*pursuit));
  if (absl::Status s = CheckAllFinite(response); !s.ok()) return s;
  response.set_compute_seconds(SecondsSince(start));
  return response;
}

}  // namespace evasion::api
