// SPDX-License-Identifier: Apache-2.0
// PlanCapture: validation, method choice, EXACT for one and for several pursuers, the
// lower bound, and the per-route schedules (docs/plan.md).
#include "evasion/plan.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "evasion/checks.h"
#include "evasion/field_error.h"
#include "evasion/strategy.h"
#include "internal/enum_names.h"
#include "plan/plan_internal.h"

namespace evasion {
namespace {

using plan_internal::Instance;
using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// Lemma 3 of docs/plan.md: whatever the plan, some pursuer must catch evader e, no sooner
// than the earliest (straight-line) intercept from its start; the evaders may pick e's
// speed to make that as late as possible.
double SimpleLowerBound(const Instance& inst) {
  double lb = 0.0;
  for (std::size_t e = 0; e < inst.evaders.size(); ++e) {
    const plan_internal::SpeedSet& ss = inst.speeds[e];
    for (int k = 0; k < ss.count; ++k) {
      double nearest = INFINITY;
      for (const Point& p : inst.pursuers) {
        nearest = std::min(nearest,
                           EuclideanStage(PursuerState{0.0, p}, inst.evaders[e], ss.v[k]).duration);
      }
      lb = std::max(lb, nearest);
    }
  }
  return lb;
}

struct ExactOutcome {
  std::vector<std::vector<std::size_t>> routes;  // empty: the heuristic plan is optimal
  double makespan = INFINITY;
  uint64_t nodes = 0;
  uint64_t kept = 0;
};

absl::StatusOr<ExactOutcome> RunExact(const Instance& inst, const PlanOptions& opt,
                                      double upper_bound, internal::InterruptPoller& poller) {
  const std::size_t n = inst.evaders.size();
  const std::size_t k = inst.pursuers.size();
  ExactOutcome out;
  plan_internal::SubsetDpOptions dpo;
  dpo.upper_bound = upper_bound;
  dpo.max_frontiers = opt.max_exact_frontiers;
  if (k == 1) {
    dpo.lookahead = true;
    plan_internal::SubsetDpResult r;
    EVASION_RETURN_IF_ERROR(plan_internal::SubsetDp(inst, inst.pursuers[0], dpo, poller, &r));
    out.nodes = r.nodes;
    out.kept = r.back.size();
    if (r.best_gid != plan_internal::kNone) {
      out.routes.push_back(plan_internal::OrderOf(r, r.best_gid));
      out.makespan = r.best;
    }
    return out;
  }
  // Several pursuers: opt_j(S) for every S, one DP per distinct start (identical
  // pursuers share it), then G_j(S) = min over T ⊆ S of max(G_{j-1}(S \ T), opt_j(T)).
  dpo.all_subsets = true;
  std::map<std::pair<double, double>, std::size_t> by_position;
  std::vector<plan_internal::SubsetDpResult> dps;
  std::vector<std::size_t> dp_of(k);
  for (std::size_t j = 0; j < k; ++j) {
    const auto key = std::make_pair(inst.pursuers[j].x, inst.pursuers[j].y);
    auto it = by_position.find(key);
    if (it == by_position.end()) {
      dps.emplace_back();
      if (absl::Status s =
              plan_internal::SubsetDp(inst, inst.pursuers[j], dpo, poller, &dps.back());
          !s.ok()) {
        return s;
      }
      out.nodes += dps.back().nodes;
      out.kept += dps.back().back.size();
      it = by_position.emplace(key, dps.size() - 1).first;
    }
    dp_of[j] = it->second;
  }
  const std::size_t masks = std::size_t{1} << n;
  std::vector<std::vector<double>> g(k, std::vector<double>(masks, INFINITY));
  std::vector<std::vector<uint32_t>> pick(k, std::vector<uint32_t>(masks, 0));
  g[0] = dps[dp_of[0]].opt;
  for (std::size_t s = 0; s < masks; ++s) pick[0][s] = static_cast<uint32_t>(s);
  for (std::size_t j = 1; j < k; ++j) {
    const std::vector<double>& oj = dps[dp_of[j]].opt;
    for (std::size_t s = 0; s < masks; ++s) {
      EVASION_RETURN_IF_ERROR(poller.Tick());
      double best = g[j - 1][s];  // T = {}: pursuer j takes nothing
      uint32_t arg = 0;
      for (std::size_t t = s; t != 0; t = (t - 1) & s) {
        if (oj[t] >= best) continue;
        const double v = std::max(g[j - 1][s & ~t], oj[t]);
        if (v < best) {
          best = v;
          arg = static_cast<uint32_t>(t);
        }
      }
      g[j][s] = best;
      pick[j][s] = arg;
    }
  }
  const std::size_t full = masks - 1;
  if (!std::isfinite(g[k - 1][full])) return out;
  out.makespan = g[k - 1][full];
  out.routes.assign(k, {});
  std::size_t s = full;
  for (std::size_t j = k; j-- > 0;) {
    const uint32_t t = pick[j][s];
    if (t != 0) {
      const plan_internal::SubsetDpResult& r = dps[dp_of[j]];
      out.routes[j] = plan_internal::OrderOf(r, r.opt_gid[t]);
    }
    s &= ~static_cast<std::size_t>(t);
  }
  return out;
}

}  // namespace

const char* PlanMethodName(PlanMethod m) {
  static constexpr internal::EnumName<PlanMethod> kNames[] = {
      {PlanMethod::kAuto, "AUTO"},
      {PlanMethod::kExact, "EXACT"},
      {PlanMethod::kHeuristic, "HEURISTIC"},
  };
  return internal::NameOf(kNames, m, "?");
}

absl::Status PlanProblem::Validate() const {
  EVASION_RETURN_IF_ERROR(ValidateNotEmpty(pursuers.size(), "pursuers", "pursuer"));
  EVASION_RETURN_IF_ERROR(ValidateNotEmpty(evaders.size(), "evaders", "evader"));
  EVASION_RETURN_IF_ERROR(ValidatePoints(pursuers, "pursuers"));
  EVASION_RETURN_IF_ERROR(ValidatePoints(evaders, "evaders"));
  EVASION_RETURN_IF_ERROR(ValidateSpeedRange(u_min, u_max));
  if (!speeds.empty()) {
    if (speeds.size() != evaders.size()) {
      return InvalidFieldError(
          "speeds", absl::StrCat("speeds must be empty (worst case) or have one entry per "
                                 "evader (got ",
                                 speeds.size(), " for ", evaders.size(), " evaders)"));
    }
    for (std::size_t i = 0; i < speeds.size(); ++i) {
      if (speeds[i] >= u_min && speeds[i] <= u_max) continue;  // the field only for an error
      return RequireSpeedInRange(absl::StrCat("speeds[", i, "]"), speeds[i], {u_min, u_max});
    }
  }
  return absl::OkStatus();
}

absl::Status PlanOptions::Validate() const {
  EVASION_RETURN_IF_ERROR(RequireInRange("max_exact_evaders", max_exact_evaders, 1, 24));
  EVASION_RETURN_IF_ERROR(
      RequireInRange("max_exact_evaders_multi", max_exact_evaders_multi, 1, 20));
  EVASION_RETURN_IF_ERROR(
      RequireInRange("max_exact_frontiers", max_exact_frontiers, 1, 0xfffffff0u, "[1, 2^32 - 16]"));
  EVASION_RETURN_IF_ERROR(RequireAtLeast("max_pursuers", max_pursuers, 1));
  EVASION_RETURN_IF_ERROR(RequireAtLeast("max_heuristic_evaders", max_heuristic_evaders, 1));
  return RequireInRange("neighbours", neighbours, 2, 64);
}

namespace plan_internal {
Instance MakeInstance(const PlanProblem& p) {
  Instance inst;
  inst.pursuers = p.pursuers;
  inst.evaders = p.evaders;
  inst.pursuit = p.pursuit;
  inst.speeds.resize(p.evaders.size());
  for (std::size_t e = 0; e < p.evaders.size(); ++e) {
    inst.speeds[e] = p.known_speeds() ? SpeedSet{{p.speeds[e], p.speeds[e]}, 1}
                                      : SpeedSet{{p.u_min, p.u_max}, 2};
  }
  return inst;
}
}  // namespace plan_internal

std::vector<std::size_t> NearestNeighbourOrder(Point start, absl::Span<const Point> evaders) {
  std::vector<std::size_t> order;
  std::vector<bool> used(evaders.size(), false);
  Point at = start;
  for (std::size_t step = 0; step < evaders.size(); ++step) {
    std::size_t best = 0;
    double bd = INFINITY;
    for (std::size_t e = 0; e < evaders.size(); ++e) {
      if (used[e]) continue;
      const double d = std::hypot(evaders[e].x - at.x, evaders[e].y - at.y);
      if (d < bd) {
        bd = d;
        best = e;
      }
    }
    used[best] = true;
    order.push_back(best);
    at = evaders[best];
  }
  return order;
}

absl::StatusOr<double> RouteTime(const PlanProblem& problem, std::size_t pursuer,
                                 absl::Span<const std::size_t> order) {
  EVASION_RETURN_IF_ERROR(problem.Validate());
  if (pursuer >= problem.pursuers.size()) {
    return absl::InvalidArgumentError(absl::StrCat("pursuer index ", pursuer, " out of range"));
  }
  for (std::size_t e : order) {
    if (e >= problem.evaders.size()) {
      return absl::InvalidArgumentError(absl::StrCat("order: evader index ", e, " out of range"));
    }
  }
  const Instance inst = plan_internal::MakeInstance(problem);
  const double v = plan_internal::RouteValue(inst, problem.pursuers[pursuer], order);
  if (!std::isfinite(v)) return absl::OutOfRangeError("route time overflows a double");
  return v;
}

absl::StatusOr<PlanResult> PlanCapture(const PlanProblem& problem, const PlanOptions& options) {
  EVASION_RETURN_IF_ERROR(problem.Validate());
  EVASION_RETURN_IF_ERROR(options.Validate());
  const std::size_t n = problem.evaders.size();
  const std::size_t k = problem.pursuers.size();
  if (k > options.max_pursuers) {
    return FieldError(
        absl::StatusCode::kResourceExhausted, "pursuers",
        absl::StrCat("pursuers: at most ", options.max_pursuers, " are allowed (got ", k, ")"));
  }
  const std::size_t exact_limit =
      k == 1 ? options.max_exact_evaders : options.max_exact_evaders_multi;
  PlanMethod method = options.method;
  if (method == PlanMethod::kAuto) {
    method = n <= exact_limit ? PlanMethod::kExact : PlanMethod::kHeuristic;
  }
  if (method == PlanMethod::kExact && n > exact_limit) {
    return FieldError(absl::StatusCode::kResourceExhausted, "evaders",
                      absl::StrCat("evaders: EXACT planning allows at most ", exact_limit,
                                   " evaders with ", k == 1 ? "one pursuer" : "several pursuers",
                                   " (got ", n, "); use PLAN_METHOD_HEURISTIC"));
  }
  if (n > options.max_heuristic_evaders) {
    return FieldError(absl::StatusCode::kResourceExhausted, "evaders",
                      absl::StrCat("evaders: planning allows at most ",
                                   options.max_heuristic_evaders, " evaders (got ", n, ")"));
  }
  const Instance inst = plan_internal::MakeInstance(problem);
  internal::InterruptPoller poller(options.interrupt, 1024);
  EVASION_RETURN_IF_ERROR(poller.Check());

  PlanResult result;
  result.method_used = method;
  // The heuristic is the answer of HEURISTIC and the upper bound of EXACT (fewer kicks).
  // Perturbation rounds pay on small instances; on large ones each round costs more and
  // gains less, so their number falls as 30000 / n^2 (at least 8).
  std::size_t kicks =
      std::min<std::size_t>(options.heuristic_kicks, std::max<std::size_t>(8, 30000 / (n * n)));
  if (method == PlanMethod::kExact) kicks = std::min<std::size_t>(kicks, 30);
  absl::StatusOr<plan_internal::HeuristicResult> h =
      plan_internal::Heuristic(inst, options, kicks, poller);
  if (!h.ok()) return h.status();
  if (!std::isfinite(h->makespan)) {
    return absl::OutOfRangeError(
        "evaders: every constructed plan's capture time overflows a double");
  }
  result.construction_makespan = h->construction_makespan;
  result.heuristic_makespan = h->makespan;
  result.construction_seconds = h->construction_seconds;
  result.search_seconds = h->search_seconds;
  result.nodes_explored = h->moves;
  std::vector<std::vector<std::size_t>> routes = h->routes;
  result.lower_bound = SimpleLowerBound(inst);
  const bool manhattan_or_known = problem.pursuit == Pursuit::kManhattan || problem.known_speeds();
  if (method == PlanMethod::kExact) {
    const auto t0 = Clock::now();
    absl::StatusOr<ExactOutcome> ex = RunExact(inst, options, h->makespan, poller);
    if (!ex.ok()) return ex.status();
    result.exact_seconds = Seconds(t0);
    result.nodes_explored = ex->nodes;
    result.frontiers_kept = ex->kept;
    if (!ex->routes.empty()) routes = ex->routes;
    result.proven_optimal = manhattan_or_known;
    result.optimality_note =
        manhattan_or_known
            ? "EXACT: subset DP over Pareto frontiers with branch and bound (docs/plan.md)"
            : "EXACT over extreme speeds: under Euclidean pursuit extremes are not proven "
              "to suffice (docs/exact.md), so the makespan is optimal over {u_min, u_max}^n "
              "responses and a proven lower bound on the continuous-speed optimum";
  } else {
    result.optimality_note = "HEURISTIC: construction + local search scored by EXACT";
  }

  // Per-route speeds and schedules, with the same arithmetic as ComputeStrategy.
  result.routes.resize(k);
  for (std::size_t j = 0; j < k; ++j) {
    PursuerRoute& r = result.routes[j];
    r.pursuer = j;
    r.order = routes[j];
    if (r.order.empty()) continue;
    Scenario sc;
    sc.pursuer = problem.pursuers[j];
    sc.u_min = problem.u_min;
    sc.u_max = problem.u_max;
    for (std::size_t e : r.order) sc.evaders.push_back(problem.evaders[e]);
    StrategyOptions so;
    so.pursuit = problem.pursuit;
    so.interrupt = options.interrupt;
    absl::StatusOr<StrategyResult> worst = ComputeStrategy(sc, so);
    if (!worst.ok()) return worst.status();
    r.worst_case_time = worst->schedule.total_time;
    if (problem.known_speeds()) {
      for (std::size_t e : r.order) r.speeds.push_back(problem.speeds[e]);
      absl::StatusOr<Schedule> s = Evaluate(sc.pursuer, sc.evaders, r.speeds, problem.pursuit);
      if (!s.ok()) return s.status();
      r.schedule = *std::move(s);
    } else {
      r.speeds = worst->speeds;
      r.schedule = worst->schedule;
    }
    for (Intercept& ic : r.schedule.intercepts) ic.evader = r.order[ic.evader];
    r.total_time = r.schedule.total_time;
    result.makespan = std::max(result.makespan, r.total_time);
    result.worst_case_makespan = std::max(result.worst_case_makespan, r.worst_case_time);
  }
  if (method == PlanMethod::kExact) {
    result.lower_bound = result.makespan;
  } else {
    result.lower_bound = std::min(result.lower_bound, result.makespan);
  }
  if (problem.known_speeds()) {
    result.worst_case_ratio =
        result.makespan > 0.0 ? result.worst_case_makespan / result.makespan : 1.0;
  } else {
    result.worst_case_makespan = result.makespan;
    result.worst_case_ratio = 1.0;
  }
  return result;
}

}  // namespace evasion
