#include "api/admission.h"

#include <cstdint>
#include <string>

#include "absl/strings/str_cat.h"
#include "api/budget.h"

namespace evasion::api {
namespace {

constexpr char kNoInterceptsRemedy[] =
    "set include_intercepts: false, send fewer evaders or raise the limit";
constexpr char kFewerRemedy[] = "send fewer evaders or raise the limit";

template <class Request>
const char* InterceptsRemedy(const Request& request) {
  return WantsIntercepts(request) ? kNoInterceptsRemedy : kFewerRemedy;
}

uint64_t Count(int n) { return static_cast<uint64_t>(n); }

// CheckBudget, with the field's text made only when a limit is passed: admission runs on
// every call, the cheap inline ones included.
template <class Field>
absl::Status Budget(const CallBudget& budget, const Limits& limits, Field field,
                    absl::string_view remedy) {
  if (budget.response_bytes <= limits.max_response_bytes &&
      budget.memory_bytes <= limits.max_call_memory_bytes) {
    return absl::OkStatus();
  }
  return CheckBudget(budget, limits, field(), remedy);
}

std::string EvadersField(int n) { return absl::StrCat("evaders (", n, ")"); }

}  // namespace

absl::Status Admit(const v1::ComputeStrategyRequest& request, const Limits& limits) {
  const int n = request.evaders_size();
  if (absl::Status s = CheckLimit("evaders", Count(n), limits.max_evaders, " per request");
      !s.ok()) {
    return s;
  }
  if (absl::Status s = Budget(BudgetOf(request), limits, [n] { return EvadersField(n); },
                                   InterceptsRemedy(request));
      !s.ok()) {
    return s;
  }
  return CheckLimit("seq_grec_max_passes", request.seq_grec_max_passes(),
                    limits.max_seq_grec_passes);
}

absl::Status Admit(const v1::InterceptTimeRequest& request, const Limits& limits) {
  const int n = request.evaders_size();
  if (absl::Status s = CheckLimit("evaders", Count(n), limits.max_evaders, " per request");
      !s.ok()) {
    return s;
  }
  return Budget(BudgetOf(request), limits, [n] { return EvadersField(n); },
                     InterceptsRemedy(request));
}

absl::Status Admit(const v1::UpperBoundRequest& request, const Limits& limits) {
  if (absl::Status s = CheckLimit("n", request.n(), limits.max_bound_n, " for UpperBound");
      !s.ok()) {
    return s;
  }
  if (request.curve_points() == 1 || (request.curve_points() != 0 && !request.include_curve())) {
    return absl::OkStatus();  // InvalidArgument in the handler
  }
  const uint64_t rows = CurveRows(request);
  auto field = [&] {
    return request.curve_points() == 0 ? absl::StrCat("include_curve (n + 1 = ", rows, " rows)")
                                       : absl::StrCat("curve_points (", rows, " rows)");
  };
  return Budget(BudgetOf(request), limits, field, "set curve_points to sample fewer rows");
}

absl::Status Admit(const v1::CaptureTourRequest& request, const Limits& limits) {
  const int n = request.evaders_size();
  if (absl::Status s =
          CheckLimit("evaders", Count(n), limits.max_tour_points, " for CaptureTour");
      !s.ok()) {
    return s;
  }
  return Budget(BudgetOf(request), limits, [n] { return EvadersField(n); },
                     InterceptsRemedy(request));
}

absl::Status Admit(const v1::PlanCaptureRequest& request, const Limits& limits) {
  const int n = request.evaders_size();
  if (absl::Status s =
          CheckLimit("evaders", Count(n), limits.max_plan_evaders, " for PlanCapture");
      !s.ok()) {
    return s;
  }
  if (absl::Status s = CheckLimit("pursuers", Count(request.pursuers_size()),
                                  limits.max_plan_pursuers, " for PlanCapture");
      !s.ok()) {
    return s;
  }
  return Budget(BudgetOf(request), limits, [n] { return EvadersField(n); },
                     "split the evaders across several calls");
}

}  // namespace evasion::api
