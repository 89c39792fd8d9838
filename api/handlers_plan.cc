// SPDX-License-Identifier: Apache-2.0
// PlanCapture handler (api/handlers.h): the pursuers' side, evasion/plan.h.
#include <chrono>
#include <cmath>
#include <vector>

#include "absl/strings/str_cat.h"
#include "api/admission.h"
#include "api/budget.h"
#include "api/convert.h"
#include "api/handlers.h"
#include "evasion/checks.h"
#include "evasion/field_error.h"
#include "evasion/plan.h"

namespace evasion::api {

absl::StatusOr<v1::PlanCaptureResponse> PlanCapture(const v1::PlanCaptureRequest& request,
                                                    const Limits& limits,
                                                    const Interrupt& interrupt,
                                                    Admission admission) {
  const auto start = std::chrono::steady_clock::now();
  // Empty pursuers or evaders are refused by PlanProblem::Validate, the one check.
  EVASION_RETURN_IF_ERROR(AdmitUnlessDone(request, limits, admission));
  absl::StatusOr<Pursuit> pursuit = PursuitFromProto(request.pursuit());
  if (!pursuit.ok()) return pursuit.status();
  absl::StatusOr<PlanMethod> method = PlanMethodFromProto(request.method());
  if (!method.ok()) return method.status();

  PlanProblem problem;
  problem.pursuers = FromProto(request.pursuers());
  problem.evaders = FromProto(request.evaders());
  problem.u_min = request.u_min();
  problem.u_max = request.u_max();
  problem.pursuit = *pursuit;
  problem.speeds.assign(request.speeds().begin(), request.speeds().end());
  PlanOptions options;
  options.method = *method;
  options.seed = request.seed();
  options.max_exact_evaders = limits.max_plan_exact_evaders;
  options.max_exact_evaders_multi = limits.max_plan_exact_evaders_multi;
  options.max_heuristic_evaders = limits.max_plan_evaders;
  options.max_pursuers = limits.max_plan_pursuers;
  // EXACT's frontiers are its memory: bounded by --max-call-memory-bytes before it starts.
  const uint64_t frontier_cap = PlanExactFrontierCap(request, limits);
  if (frontier_cap < options.max_exact_frontiers) {
    options.max_exact_frontiers = static_cast<std::size_t>(frontier_cap);
  }
  options.interrupt = interrupt;
  absl::StatusOr<PlanResult> result = evasion::PlanCapture(problem, options);
  if (!result.ok()) {
    if (frontier_cap == options.max_exact_frontiers &&
        result.status().code() == absl::StatusCode::kResourceExhausted) {
      // The core names its own option; the service's caller knows the flag.
      return FieldError(absl::StatusCode::kResourceExhausted, ErrorField(result.status()),
                        absl::StrCat(result.status().message(),
                                     " (the frontier limit follows --max-call-memory-bytes, ",
                                     limits.max_call_memory_bytes, " bytes)"));
    }
    return result.status();
  }

  v1::PlanCaptureResponse response;
  for (const PursuerRoute& route : result->routes) {
    v1::PursuerPlan* plan = response.add_plans();
    plan->set_pursuer_index(static_cast<uint32_t>(route.pursuer));
    for (std::size_t e : route.order) plan->add_order(static_cast<uint32_t>(e));
    for (double v : route.speeds) plan->add_speeds(v);
    plan->set_total_time(route.total_time);
    ToProto(route.schedule.intercepts, plan->mutable_intercepts());
    plan->set_worst_case_time(route.worst_case_time);
  }
  response.set_makespan(result->makespan);
  response.set_proven_optimal(result->proven_optimal);
  response.set_lower_bound(result->lower_bound);
  response.set_method_used(PlanMethodToProto(result->method_used));
  response.set_worst_case_makespan(result->worst_case_makespan);
  response.set_worst_case_ratio(result->worst_case_ratio);
  response.set_optimality_note(result->optimality_note);
  response.set_nodes_explored(result->nodes_explored);
  response.set_frontiers_kept(result->frontiers_kept);
  response.set_construction_makespan(result->construction_makespan);
  response.set_heuristic_makespan(result->heuristic_makespan);
  response.set_construction_seconds(result->construction_seconds);
  response.set_search_seconds(result->search_seconds);
  response.set_exact_seconds(result->exact_seconds);
  response.set_compute_seconds(SecondsSince(start));
  return response;
}

}  // namespace evasion::api
