// `evasion experiment ...` (client/experiment_cmd.h).
#include "client/experiment_cmd.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "client/render.h"
#include "client/util.h"
#include "evasion/experiments.h"
#include "evasion/plan.h"
#include "evasion/tour.h"

namespace evasion::cli {
namespace {

struct Flags {
  ExperimentOptions options;
  double area = 0.0;  // overrides side when > 0
  std::string out_dir = ".";
  std::vector<std::size_t> tsp_m{1000, 10000, 100000};
  // experiment plan
  std::vector<std::size_t> plan_n{5, 10, 20, 50, 100};
  std::vector<double> plan_spreads{0.05, 0.1, 0.2, 0.4};
  std::vector<std::size_t> quality_n{9, 10, 11, 12};
  std::size_t plan_trials = 10;
};

// "\r[#####.....]  45% (450/1000)" on a terminal; nothing otherwise.
Progress MakeProgress(const char* label) {
  if (!isatty(fileno(stderr))) return nullptr;
  return [label](std::size_t done, std::size_t total) {
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(kWidth * done / std::max<std::size_t>(total, 1));
    std::fprintf(stderr, "\r%s [%s%s] %3d%% (%zu/%zu)", label, std::string(filled, '#').c_str(),
                 std::string(kWidth - filled, '.').c_str(),
                 static_cast<int>(100 * done / std::max<std::size_t>(total, 1)), done, total);
    if (done == total) std::fputc('\n', stderr);
    std::fflush(stderr);
  };
}

absl::Status Prepare(Flags& f) {
  if (f.area != 0.0) {
    if (!std::isfinite(f.area) || !(f.area > 0.0)) {
      return absl::InvalidArgumentError(
          absl::StrCat("--area must be finite and > 0 (got ", f.area, ")"));
    }
    f.options.side = std::sqrt(f.area);
  }
  std::error_code ec;
  std::filesystem::create_directories(f.out_dir, ec);
  if (ec) {
    return absl::InvalidArgumentError(
        absl::StrCat("--out-dir: cannot create ", f.out_dir, ": ", ec.message()));
  }
  return absl::OkStatus();
}

absl::Status Write(const Flags& f, const std::string& name, const std::string& contents) {
  const std::string path = (std::filesystem::path(f.out_dir) / name).string();
  if (absl::Status s = WriteOutput(path, contents); !s.ok()) return s;
  std::printf("wrote %s\n", path.c_str());
  return absl::OkStatus();
}

void AddCommon(CLI::App* cmd, Flags& f) {
  ExperimentOptions& o = f.options;
  cmd->add_option("--trials", o.trials, "Monte Carlo trials per n")->capture_default_str();
  cmd->add_option("--n-min", o.n_min, "smallest n")->capture_default_str();
  cmd->add_option("--n-max", o.n_max, "largest n")->capture_default_str();
  cmd->add_option("--n-step", o.n_step, "step between values of n")->capture_default_str();
  cmd->add_option("--u-min", o.u_min, "minimum evader speed")->capture_default_str();
  cmd->add_option("--u-max", o.u_max, "maximum evader speed")->capture_default_str();
  cmd->add_option("--side", o.side, "instances are uniform in [0, side]^2")
      ->capture_default_str();
  cmd->add_option("--area", f.area, "area A of the square (sets --side to sqrt(A))");
  cmd->add_option("--seed", o.seed, "random seed; the same seed gives the same files")
      ->capture_default_str();
  cmd->add_option("--out-dir", f.out_dir, "directory for the CSV and SVG files")
      ->capture_default_str();
}

void RunSims(Flags& f) {
  ThrowIfError(Prepare(f));
  f.options.progress = MakeProgress("sims");
  absl::StatusOr<std::vector<SimsRow>> rows = RunSimsExperiment(f.options);
  ThrowIfError(rows.status());
  ThrowIfError(Write(f, "sims.csv", SimsCsv(*rows)));
  ThrowIfError(Write(f, "sims.svg", RenderSvg(SimsPlot(*rows, f.options))));
  ThrowIfError(Write(f, "sims_ratio.svg", RenderSvg(SimsRatioPlot(*rows, f.options))));
}

void RunUpperBound(Flags& f) {
  ThrowIfError(Prepare(f));
  f.options.progress = MakeProgress("upperbound");
  absl::StatusOr<std::vector<UpperBoundRow>> rows = RunUpperBoundExperiment(f.options);
  ThrowIfError(rows.status());
  ThrowIfError(Write(f, "upperbound.csv", UpperBoundCsv(*rows)));
  ThrowIfError(Write(f, "upperbound.svg", RenderSvg(UpperBoundPlot(*rows, f.options))));
}

// EMHP quality and time on uniform points in the unit square (A = 1), free end.
void RunTsp(Flags& f) {
  ThrowIfError(Prepare(f));
  std::string csv = "m,kicks_per_point,greedy_per_sqrt_mA,final_per_sqrt_mA,seconds,improving_moves,kicks\n";
  const Progress progress = MakeProgress("tsp");
  std::size_t done = 0;
  for (std::size_t m : f.tsp_m) {
    if (m < 2 || m > 1'000'000) {
      ThrowIfError(absl::InvalidArgumentError(
          absl::StrCat("--m values must be in [2, 1000000] (got ", m, ")")));
    }
    std::mt19937_64 rng(f.options.seed + m);
    std::vector<Point> pts(m);
    for (Point& p : pts) {
      p.x = static_cast<double>(rng() >> 11) * 0x1.0p-53;
      p.y = static_cast<double>(rng() >> 11) * 0x1.0p-53;
    }
    EmhpOptions eo;
    eo.kicks_per_point = f.options.kicks_per_point;
    eo.max_kicks = std::max<std::size_t>(eo.max_kicks, static_cast<std::size_t>(
                                                           f.options.kicks_per_point * m));
    eo.seed = f.options.seed;
    const auto start = std::chrono::steady_clock::now();
    absl::StatusOr<EmhpPath> path = SolveEmhp(pts, eo);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ThrowIfError(path.status());
    const double norm = std::sqrt(static_cast<double>(m));
    absl::StrAppend(&csv, m, ",", f.options.kicks_per_point, ",",
                    absl::StrFormat("%.5f", path->construction_length / norm), ",",
                    absl::StrFormat("%.5f", path->length / norm), ",",
                    absl::StrFormat("%.3f", seconds), ",", path->improving_moves, ",",
                    path->kicks, "\n");
    if (progress) progress(++done, f.tsp_m.size());
  }
  ThrowIfError(Write(f, "tsp.csv", csv));
}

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
  std::string csv =
      "n,u_min,u_max,trials,geomean_given_over_plan,geomean_nn_over_plan,mean_saving_vs_given,"
      "mean_saving_vs_nn,strictly_better_than_both,method,mean_seconds\n";
  Plot plot;
  plot.title = "PlanCapture: given and nearest-neighbour orders over the planned order";
  plot.x_label = "n (evaders, one pursuer)";
  plot.y_label = "geometric mean of T(order) / T(plan), EXACT worst case";
  plot.log_y = true;
  const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};
  const Progress progress = MakeProgress("plan");
  const std::size_t total = f.plan_spreads.size() * f.plan_n.size() +
                            2 * f.quality_n.size();
  std::size_t done = 0;
  for (std::size_t si = 0; si < f.plan_spreads.size(); ++si) {
    const double u_max = o.u_min + f.plan_spreads[si];
    PlotSeries given{absl::StrFormat("given, u_max - u_min = %g", f.plan_spreads[si]),
                     colours[si % 6], {}, {}, {}, false};
    PlotSeries nn{absl::StrFormat("nearest neighbour, u_max - u_min = %g", f.plan_spreads[si]),
                  colours[si % 6], {}, {}, {}, true};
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
      absl::StrAppend(&csv, n, ",", o.u_min, ",", u_max, ",", f.plan_trials, ",",
                      absl::StrFormat("%.6g,%.6g,%.6g,%.6g", std::exp(lg / tr), std::exp(ln / tr),
                                      sg / tr, sn / tr),
                      ",", better, ",", method, ",", absl::StrFormat("%.4g", secs / tr), "\n");
      given.x.push_back(static_cast<double>(n));
      given.y.push_back(std::exp(lg / tr));
      nn.x.push_back(static_cast<double>(n));
      nn.y.push_back(std::exp(ln / tr));
      if (progress) progress(++done, total);
    }
    plot.series.push_back(std::move(given));
    plot.series.push_back(std::move(nn));
  }
  std::string quality = "n,pursuers,u_min,u_max,trials,mean_heuristic_over_exact,"
                        "max_heuristic_over_exact,heuristic_optimal_trials\n";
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
      absl::StrAppend(&quality, n, ",", k, ",", o.u_min, ",", u_max, ",", f.plan_trials, ",",
                      absl::StrFormat("%.6f,%.6f", sum / static_cast<double>(f.plan_trials), worst),
                      ",", optimal, "\n");
      if (progress) progress(++done, total);
    }
  }
  ThrowIfError(Write(f, "plan.csv", csv));
  ThrowIfError(Write(f, "plan_quality.csv", quality));
  ThrowIfError(Write(f, "plan.svg", RenderSvg(plot)));
}

}  // namespace

void RegisterExperimentCommands(CLI::App& app) {
  static Flags sims, bound, tsp, plan;
  CLI::App* exp = app.add_subcommand(
      "experiment", "the paper's Monte Carlo experiments, as CSV + SVG files");
  exp->require_subcommand(1);

  CLI::App* s = exp->add_subcommand(
      "sims", "mean total time of SEQ_GREC vs RANDOM_SAMPLING (+ GREEDY, EXACT) per n");
  AddCommon(s, sims);
  s->add_option("--delta", sims.options.delta, "RANDOM_SAMPLING confidence parameter")
      ->capture_default_str();
  s->callback([] { RunSims(sims); });

  bound.options.n_min = 10;
  bound.options.n_max = 100;
  bound.options.n_step = 10;
  CLI::App* u = exp->add_subcommand(
      "upperbound", "capture-tour time with n_max uniform at random vs the upper bound");
  AddCommon(u, bound);
  u->add_option("--delta-x", bound.options.delta_x, "the theorem's Delta x")
      ->capture_default_str();
  u->add_option("--delta-y", bound.options.delta_y, "the theorem's Delta y")
      ->capture_default_str();
  u->add_option("--kicks", bound.options.kicks_per_point, "EMHP kicks per point")
      ->capture_default_str();
  u->callback([] { RunUpperBound(bound); });

  CLI::App* t = exp->add_subcommand(
      "tsp", "EMHP heuristic: length / sqrt(m A) and time on uniform points (A = 1)");
  t->add_option("--m", tsp.tsp_m, "numbers of points")->capture_default_str();
  t->add_option("--kicks", tsp.options.kicks_per_point, "kicks per point")
      ->capture_default_str();
  t->add_option("--seed", tsp.options.seed, "random seed")->capture_default_str();
  t->add_option("--out-dir", tsp.out_dir, "directory for tsp.csv")->capture_default_str();
  t->callback([] { RunTsp(tsp); });

  plan.options.u_min = 0.2;
  plan.options.u_max = 0.5;
  plan.options.side = 100.0;
  CLI::App* pl = exp->add_subcommand(
      "plan", "PlanCapture: savings over the given and nearest-neighbour orders; "
              "HEURISTIC vs EXACT");
  pl->add_option("--n", plan.plan_n, "numbers of evaders for the savings table")
      ->capture_default_str();
  pl->add_option("--spreads", plan.plan_spreads, "values of u_max - u_min (from --u-min)")
      ->capture_default_str();
  pl->add_option("--quality-n", plan.quality_n, "numbers of evaders for HEURISTIC vs EXACT")
      ->capture_default_str();
  pl->add_option("--trials", plan.plan_trials, "instances per row")->capture_default_str();
  pl->add_option("--u-min", plan.options.u_min, "minimum evader speed")->capture_default_str();
  pl->add_option("--u-max", plan.options.u_max, "maximum speed of the quality table")
      ->capture_default_str();
  pl->add_option("--side", plan.options.side, "instances are uniform in [0, side]^2")
      ->capture_default_str();
  pl->add_option("--seed", plan.options.seed, "random seed")->capture_default_str();
  pl->add_option("--out-dir", plan.out_dir, "directory for plan.csv, plan_quality.csv, plan.svg")
      ->capture_default_str();
  pl->callback([] { RunPlan(plan); });
}

}  // namespace evasion::cli
