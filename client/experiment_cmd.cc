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
#include "evasion/tour.h"

namespace evasion::cli {
namespace {

struct Flags {
  ExperimentOptions options;
  double area = 0.0;  // overrides side when > 0
  std::string out_dir = ".";
  std::vector<std::size_t> tsp_m{1000, 10000, 100000};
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

}  // namespace

void RegisterExperimentCommands(CLI::App& app) {
  static Flags sims, bound, tsp;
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
}

}  // namespace evasion::cli
