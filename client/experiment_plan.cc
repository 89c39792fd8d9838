// SPDX-License-Identifier: Apache-2.0
// `evasion experiment plan` (client/experiment_flags.h): PlanCapture's savings and
// HEURISTIC against EXACT, as CSV + SVG.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_format.h"
#include "client/experiment_flags.h"
#include "client/render.h"
#include "client/util.h"
#include "evasion/plan.h"

namespace evasion::cli {

// PlanCapture (docs/plan.md): how much the planned order saves over the given order and
// a nearest-neighbour order (all three scored by EXACT, one pursuer), as n and
// u_max - u_min grow; and HEURISTIC against EXACT for n in quality_n, one and two
// pursuers. Instances: pursuer(s) and evaders uniform in [0, side]^2.
void RunPlan(Flags& f) {
  ThrowIfError(Prepare(f));
  const ExperimentOptions& o = f.options;
  auto instance = [&](std::size_t n, std::size_t k, double u_max, uint64_t salt) {
    std::mt19937_64 rng(o.seed * 1000003 + salt);
    std::uniform_real_distribution<double> c(0.0, o.side);
    PlanProblem p;
    for (std::size_t j = 0; j < k; ++j) p.pursuers.push_back({c(rng), c(rng)});
    for (std::size_t i = 0; i < n; ++i) p.evaders.push_back({c(rng), c(rng)});
    p.u_min = o.u_min;
    p.u_max = u_max;
    return p;
  };
  CsvTable csv(
      "n,u_min,u_max,trials,geomean_given_over_plan,geomean_nn_over_plan,mean_saving_vs_given,"
      "mean_saving_vs_nn,strictly_better_than_both,method,mean_seconds");
  Plot plot;
  plot.title = "PlanCapture: given and nearest-neighbour orders over the planned order";
  plot.x_label = "n (evaders, one pursuer)";
  plot.y_label = "geometric mean of T(order) / T(plan), EXACT worst case";
  plot.log_y = true;
  const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};
  const Progress progress = MakeProgress("plan");
  const std::size_t total = f.plan_spreads.size() * f.plan_n.size() + 2 * f.quality_n.size();
  std::size_t done = 0;
  for (std::size_t si = 0; si < f.plan_spreads.size(); ++si) {
    const double u_max = o.u_min + f.plan_spreads[si];
    PlotSeries given{absl::StrFormat("given, u_max - u_min = %g", f.plan_spreads[si]),
                     colours[si % 6],
                     {},
                     {},
                     {},
                     false};
    PlotSeries nn{absl::StrFormat("nearest neighbour, u_max - u_min = %g", f.plan_spreads[si]),
                  colours[si % 6],
                  {},
                  {},
                  {},
                  true};
    for (std::size_t n : f.plan_n) {
      double lg = 0.0, ln = 0.0, sg = 0.0, sn = 0.0, secs = 0.0;
      std::size_t better = 0;
      std::string method;
      for (std::size_t t = 0; t < f.plan_trials; ++t) {
        const PlanProblem p = instance(n, 1, u_max, n * 7919 + t * 104729 + si);
        PlanOptions po;
        po.seed = o.seed;
        po.max_exact_evaders = 12;
        const auto t0 = std::chrono::steady_clock::now();
        absl::StatusOr<PlanResult> r = PlanCapture(p, po);
        secs += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        ThrowIfError(r.status());
        method = PlanMethodName(r->method_used);
        std::vector<std::size_t> order(n);
        for (std::size_t q = 0; q < n; ++q) order[q] = q;
        absl::StatusOr<double> g = RouteTime(p, 0, order);
        absl::StatusOr<double> m = RouteTime(p, 0, NearestNeighbourOrder(p.pursuers[0], p.evaders));
        ThrowIfError(g.status());
        ThrowIfError(m.status());
        lg += std::log(*g / r->makespan);
        ln += std::log(*m / r->makespan);
        sg += 1.0 - r->makespan / *g;
        sn += 1.0 - r->makespan / *m;
        if (r->makespan < *g && r->makespan < *m) ++better;
      }
      const double tr = static_cast<double>(f.plan_trials);
      csv.Row(n, o.u_min, u_max, f.plan_trials,
              absl::StrFormat("%.6g,%.6g,%.6g,%.6g", std::exp(lg / tr), std::exp(ln / tr), sg / tr,
                              sn / tr),
              better, method, absl::StrFormat("%.4g", secs / tr));
      given.x.push_back(static_cast<double>(n));
      given.y.push_back(std::exp(lg / tr));
      nn.x.push_back(static_cast<double>(n));
      nn.y.push_back(std::exp(ln / tr));
      if (progress) progress(++done, total);
    }
    plot.series.push_back(std::move(given));
    plot.series.push_back(std::move(nn));
  }
  CsvTable quality(
      "n,pursuers,u_min,u_max,trials,mean_heuristic_over_exact,"
      "max_heuristic_over_exact,heuristic_optimal_trials");
  const double u_max = o.u_max;
  for (std::size_t k = 1; k <= 2; ++k) {
    for (std::size_t n : f.quality_n) {
      double sum = 0.0, worst = 0.0;
      std::size_t optimal = 0;
      for (std::size_t t = 0; t < f.plan_trials; ++t) {
        const PlanProblem p = instance(n, k, u_max, 31 * n + 1009 * t + 7 * k);
        PlanOptions po;
        po.seed = o.seed;
        po.method = PlanMethod::kHeuristic;
        absl::StatusOr<PlanResult> h = PlanCapture(p, po);
        po.method = PlanMethod::kExact;
        absl::StatusOr<PlanResult> e = PlanCapture(p, po);
        ThrowIfError(h.status());
        ThrowIfError(e.status());
        const double ratio = h->makespan / e->makespan;
        sum += ratio;
        worst = std::max(worst, ratio);
        if (ratio <= 1.0 + 1e-9) ++optimal;
      }
      quality.Row(n, k, o.u_min, u_max, f.plan_trials,
                  absl::StrFormat("%.6f,%.6f", sum / static_cast<double>(f.plan_trials), worst),
                  optimal);
      if (progress) progress(++done, total);
    }
  }
  ThrowIfError(Write(f, "plan.csv", csv.text()));
  ThrowIfError(Write(f, "plan_quality.csv", quality.text()));
  ThrowIfError(Write(f, "plan.svg", RenderSvg(plot)));
}

}  // namespace evasion::cli
