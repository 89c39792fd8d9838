// UpperBound and CaptureTour handlers (api/handlers.h): the upper-bound theorem and the
// capture tour of its proof (evasion/upper_bound.h, evasion/tour.h).
#include <chrono>
#include <cmath>
#include <optional>
#include <vector>

#include "absl/strings/str_cat.h"
#include "api/convert.h"
#include "api/handlers.h"
#include "api/json.h"
#include "evasion/tour.h"
#include "evasion/upper_bound.h"

namespace evasion::api {
namespace {

// CaptureTourRequest.max_passes is kicks per point of the EMHP local search.
constexpr uint32_t kMaxTourPasses = 100;

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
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
                                                  const Limits& limits,
                                                  const Interrupt& interrupt) {
  const auto start = std::chrono::steady_clock::now();
  if (request.n() > limits.max_bound_n) {
    return absl::ResourceExhaustedError(absl::StrCat(
        "n: ", request.n(), " exceeds the limit of ", limits.max_bound_n, " for UpperBound"));
  }
  // `area` is required unless both per-group areas are given.
  if (!(request.has_area_max() && request.has_area_min()) &&
      !(std::isfinite(request.area()) && request.area() > 0.0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("area must be finite and > 0 (got ", request.area(), ")"));
  }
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
      ComputeUpperBound(params, n_max, request.include_curve(), interrupt);
  if (!result.ok()) return result.status();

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
  if (absl::Status s = CheckAllFinite(response); !s.ok()) return s;
  response.set_compute_seconds(SecondsSince(start));
  return response;
}

absl::StatusOr<v1::CaptureTourResponse> CaptureTour(const v1::CaptureTourRequest& request,
                                                    const Limits& limits,
                                                    const Interrupt& interrupt) {
  const auto start = std::chrono::steady_clock::now();
  const int n = request.evaders_size();
  if (n == 0) return absl::InvalidArgumentError("evaders must contain at least 1 evader (got 0)");
  if (static_cast<uint64_t>(n) > limits.max_tour_points) {
    return absl::ResourceExhaustedError(absl::StrCat("evaders: ", n, " exceeds the limit of ",
                                                     limits.max_tour_points,
                                                     " for CaptureTour"));
  }
  if (request.fast_size() != n) {
    return absl::InvalidArgumentError(absl::StrCat("fast must have one entry per evader (got ",
                                                   request.fast_size(), " for ", n,
                                                   " evaders)"));
  }
  if (request.max_passes() > kMaxTourPasses) {
    return absl::InvalidArgumentError(absl::StrCat("max_passes must be <= ", kMaxTourPasses,
                                                   " (got ", request.max_passes(), ")"));
  }
  if (absl::Status s = ValidateFinitePoint(request.pursuer(), "pursuer"); !s.ok()) return s;
  for (int i = 0; i < n; ++i) {
    if (absl::Status s = ValidateFinitePoint(request.evaders(i), absl::StrCat("evaders[", i, "]"));
        !s.ok()) {
      return s;
    }
  }
  if (absl::Status s = ValidateSpeedRange(request.u_min(), request.u_max()); !s.ok()) return s;

  TourOptions options;
  if (request.max_passes() > 0) options.kicks_per_point = request.max_passes();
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
  ToProto(tour->simulated.intercepts, response.mutable_intercepts());
  response.set_n_fast(static_cast<uint32_t>(tour->n_fast));
  response.set_fast_optimal(tour->fast_optimal);
  response.set_slow_optimal(tour->slow_optimal);
  if (absl::Status s = CheckAllFinite(response); !s.ok()) return s;
  response.set_compute_seconds(SecondsSince(start));
  return response;
}

}  // namespace evasion::api
