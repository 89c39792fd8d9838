// SPDX-License-Identifier: Apache-2.0
// UpperBound and CaptureTour handlers (api/handlers.h): the upper-bound theorem and the
// capture tour of its proof (evasion/upper_bound.h, evasion/tour.h).
#include <chrono>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "api/admission.h"
#include "api/budget.h"
#include "api/convert.h"
#include "api/handlers.h"
#include "evasion/checks.h"
#include "evasion/field_error.h"
#include "evasion/tour.h"
#include "evasion/upper_bound.h"

namespace evasion::api {
namespace {

// CaptureTourRequest.max_passes is kicks per point of the EMHP local search.

// The n_max values of the curve: every one of 0..n, or `points` of them spread evenly.
std::vector<uint32_t> CurveAt(uint32_t n, uint32_t points) {
  const uint64_t all = uint64_t{n} + 1;
  const uint64_t m = (points == 0 || points >= all) ? all : points;
  std::vector<uint32_t> at;
  at.reserve(static_cast<std::size_t>(m));
  // floor(i n / (m - 1)) is strictly increasing when m - 1 <= n, and ends at n.
  for (uint64_t i = 0; i < m; ++i) at.push_back(static_cast<uint32_t>(i * n / (m - 1)));
  return at;
}

void ToProto(const BoundTerms& t, v1::BoundParts* out) {
  out->set_n_max(t.n_max);
  out->set_t_nmax(t.t_nmax);
  out->set_t_transition(t.t_transition);
  out->set_t_nmin(t.t_nmin);
  out->set_total(t.total);
}

}  // namespace

absl::StatusOr<v1::UpperBoundResponse> UpperBound(const v1::UpperBoundRequest& request,
                                                  const Limits& limits, const Interrupt& interrupt,
                                                  Admission admission) {
  const auto start = std::chrono::steady_clock::now();
  EVASION_RETURN_IF_ERROR(CheckLimit("n", request.n(), limits.max_bound_n, " for UpperBound"));
  // `area` is required unless both per-group areas are given.
  if (!(request.has_area_max() && request.has_area_min())) {
    EVASION_RETURN_IF_ERROR(RequireFiniteAndGreater("area", request.area(), 0));
  }
  if (request.curve_points() != 0 && !request.include_curve()) {
    return InvalidFieldError(
        "curve_points", absl::StrCat("curve_points needs include_curve: true (got curve_points ",
                                     request.curve_points(), " without it)"));
  }
  if (request.curve_points() == 1) {
    return InvalidFieldError("curve_points",
                             "curve_points must be 0 (every n_max) or >= 2 (got 1)");
  }
  // The response budget (api/admission.h).
  EVASION_RETURN_IF_ERROR(AdmitUnlessDone(request, limits, admission));
  UpperBoundParams params;
  params.n = request.n();
  params.u_min = request.u_min();
  params.u_max = request.u_max();
  params.area_max = request.has_area_max() ? request.area_max() : request.area();
  params.area_min = request.has_area_min() ? request.area_min() : request.area();
  params.delta_x = request.delta_x();
  params.delta_y = request.delta_y();
  const std::optional<uint32_t> n_max =
      request.has_n_max() ? std::optional<uint32_t>(request.n_max()) : std::nullopt;
  absl::StatusOr<UpperBoundResult> result =
      ComputeUpperBound(params, n_max, /*include_curve=*/false, interrupt);
  if (!result.ok()) return result.status();
  if (request.include_curve()) {
    const std::vector<uint32_t> at = CurveAt(params.n, request.curve_points());
    result->curve.reserve(at.size());
    for (std::size_t i = 0; i < at.size(); ++i) {
      if (interrupt && (i & 0xffff) == 0) {
        EVASION_RETURN_IF_ERROR(interrupt());
      }
      result->curve.push_back(EvaluateUpperBound(params, at[i]));
    }
  }

  v1::UpperBoundResponse response;
  response.set_n_max_star(result->at_star.n_max);
  response.set_bound(result->at_star.total);
  response.set_n_max_argmax(result->at_argmax.n_max);
  response.set_bound_argmax(result->at_argmax.total);
  response.set_n_max_star_real(result->n_max_star_real);
  ToProto(result->at_star, response.mutable_at_star());
  ToProto(result->at_argmax, response.mutable_at_argmax());
  if (result->at_n_max) ToProto(*result->at_n_max, response.mutable_at_n_max());
  response.mutable_curve()->Reserve(static_cast<int>(result->curve.size()));
  for (const BoundTerms& t : result->curve) ToProto(t, response.add_curve());
  response.set_compute_seconds(SecondsSince(start));
  return response;
}

absl::StatusOr<v1::CaptureTourResponse> CaptureTour(const v1::CaptureTourRequest& request,
                                                    const Limits& limits,
                                                    const Interrupt& interrupt,
                                                    Admission admission) {
  const auto start = std::chrono::steady_clock::now();
  const int n = request.evaders_size();
  EVASION_RETURN_IF_ERROR(AdmitUnlessDone(request, limits, admission));
  const bool with_intercepts = WantsIntercepts(request);
  EVASION_RETURN_IF_ERROR(RequireAtMost("max_passes", request.max_passes(), kMaxKicksPerPoint));
  EVASION_RETURN_IF_ERROR(RequireInRange("time_limit_seconds", request.time_limit_seconds(), 0.0,
                                         kMaxTourTimeLimitSeconds));

  TourOptions options;
  if (request.max_passes() > 0) options.kicks_per_point = request.max_passes();
  options.time_limit_seconds = request.time_limit_seconds();
  options.interrupt = interrupt;
  const std::vector<Point> evaders = FromProto(request.evaders());
  const std::vector<bool> fast(request.fast().begin(), request.fast().end());
  absl::StatusOr<CaptureTourResult> tour = ComputeCaptureTour(
      FromProto(request.pursuer()), evaders, fast, request.u_min(), request.u_max(), options);
  if (!tour.ok()) return tour.status();

  v1::CaptureTourResponse response;
  response.mutable_order()->Reserve(n);
  for (std::size_t i : tour->order) response.add_order(static_cast<uint32_t>(i));
  response.set_t_fast(tour->t_fast);
  response.set_t_transition(tour->t_transition);
  response.set_t_slow(tour->t_slow);
  response.set_total_time(tour->total_time);
  response.set_simulated_total_time(tour->simulated.total_time);
  if (with_intercepts) ToProto(tour->simulated.intercepts, response.mutable_intercepts());
  response.set_n_fast(static_cast<uint32_t>(tour->n_fast));
  response.set_fast_optimal(tour->fast_optimal);
  response.set_slow_optimal(tour->slow_optimal);
  response.set_compute_seconds(SecondsSince(start));
  return response;
}

}  // namespace evasion::api
