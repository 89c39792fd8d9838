// SPDX-License-Identifier: Apache-2.0
// The CLI's one SVG/CSV module. `evasion render`: a hand-written SVG of one strategy: the
// evaders' start points and vertical tracks up to their capture, the pursuer's path
// (Manhattan: X leg then Y leg; Euclidean: straight segments), numbered intercept points
// and a legend with the total time and the algorithm; world y points up, the viewBox is
// fitted to the data. `evasion experiment`: CSV tables (CsvTable, the one CSV writer) and
// SVG line plots of the rows of evasion/experiments.h. Pure functions; thread-safe.
// Files: render.cc (the maps), render_experiments.cc (CSV tables, the crossover grid, line
// plots), render_figure.cc (Fig. 2), svg.h (the drawing primitives).
#ifndef EVASION_CLIENT_RENDER_H_
#define EVASION_CLIENT_RENDER_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "evasion/closed_form.h"
#include "evasion/experiments.h"
#include "evasion/v1/evasion.pb.h"

namespace evasion::cli {

struct RenderOptions {
  // Draw y on a symmetric log scale, sign(y) log10(1 + |y|/c) with c the largest |y| of the
  // start points (at least 1), so the start layout stays roughly linear while captures
  // thousands of times higher stay on the page. Default: linear.
  bool symlog_y = false;
};

// One <circle class="intercept"> per captured evader, one <circle class="evader-start"> and
// one <line class="track"> per evader, one <polyline class="pursuer-path">.
// InvalidArgument when the response does not match the request (intercept count or
// indices); OutOfRange when a coordinate is not finite.
absl::StatusOr<std::string> RenderSvg(const v1::ComputeStrategyRequest& request,
                                      const v1::ComputeStrategyResponse& response,
                                      const RenderOptions& options = {});

// The CLI's one CSV writer: a line of column names, then one line per Row with its fields
// joined by ',' (numbers as absl::StrCat writes them; strings as they are: none of ours
// holds a ',' or a '"', so nothing is quoted).
class CsvTable {
 public:
  explicit CsvTable(absl::string_view columns) : text_(absl::StrCat(columns, "\n")) {}
  template <typename... Fields>
  void Row(const Fields&... fields) {
    const char* separator = "";
    ((absl::StrAppend(&text_, separator, fields), separator = ","), ...);
    text_ += '\n';
  }
  const std::string& text() const { return text_; }

 private:
  std::string text_;
};

// Every row ends with the sweep's parameters (the same in every row), so a CSV says how
// it was made.
std::string SimsCsv(const std::vector<SimsRow>& rows, const ExperimentOptions& options);
std::string UpperBoundCsv(const std::vector<UpperBoundRow>& rows, const ExperimentOptions& options);

// `evasion experiment crossover`: one cell per (side, speed range, n), from that sweep's
// SimsRow (the same trials as `experiment sims` with these options).
struct CrossoverCell {
  double side = 0.0, u_min = 0.0, u_max = 0.0;
  SimsRow row;
};
// Which of two mean totals is larger: "a", "b" or "tie" (relative 1e-9).
std::string CrossoverWinner(double a, double b);
// Columns: side,u_min,u_max,n, each heuristic's mean / EXACT's mean, the optimal-trial
// counts, seq_vs_random (seq_grec | random_sampling | tie), greedy_vs_seq (greedy |
// seq_grec | tie), then pursuit,delta,seq_grec_passes,trials,seed.
std::string CrossoverCsv(const std::vector<CrossoverCell>& cells, const ExperimentOptions& o);
// A grid: one row per (side, speed range), one column per n; the cell's colour says which
// of SEQ_GREC and RANDOM_SAMPLING has the larger mean total, a black dot marks GREEDY
// ahead of SEQ_GREC; a <title> per cell gives the numbers.
std::string CrossoverSvg(const std::vector<CrossoverCell>& cells, const ExperimentOptions& o);

// `evasion render --figure fig2`: the paper's Fig. 2 ("Cases for cooperation") as a map.
// Pursuer at (0, 0), E_1 at (dx1, y1), E_2 at (dx1 + dx2, y2); every cell of the (y1, y2)
// grid is classified by the closed forms (paper::TwoEvaderCooperation, Lemma "Conditions
// on cooperation"): no cooperation (both greedy; case (a) lies in it), case 1 (b) or
// case 2 (c). REQUIRES: 0 < u_min < u_max < 1, dx1, dx2 > 0, y ranges non-empty,
// 2 <= grid <= 400 (InvalidArgument naming the field otherwise).
struct CooperationFigureOptions {
  double u_min = 0.2, u_max = 0.6;
  double dx1 = 1.0, dx2 = 1.0;
  double y1_min = -0.8, y1_max = 0.0;
  double y2_min = -3.0, y2_max = 3.0;
  int grid = 120;  // cells per axis
};
struct CooperationCell {
  double y1 = 0.0, y2 = 0.0;  // the cell's centre
  paper::Cooperation decision = paper::Cooperation::kNone;
};
// Row-major: y2 outer (bottom to top), y1 inner (left to right).
absl::StatusOr<std::vector<CooperationCell>> CooperationGrid(const CooperationFigureOptions& o);
absl::StatusOr<std::string> RenderCooperationFigure(const CooperationFigureOptions& o);

// A minimal self-contained SVG line plot (no dependencies).
struct PlotSeries {
  std::string name;
  std::string color;  // CSS colour
  std::vector<double> x, y;
  std::vector<double> err;  // optional +- bars (same size as y, or empty)
  bool dashed = false;
};
struct Plot {
  std::string title, x_label, y_label;
  bool log_y = false;
  std::vector<PlotSeries> series;
};
std::string RenderSvg(const Plot& plot);

Plot SimsPlot(const std::vector<SimsRow>& rows, const ExperimentOptions& options);
// Each heuristic's mean total divided by EXACT's mean total.
Plot SimsRatioPlot(const std::vector<SimsRow>& rows, const ExperimentOptions& options);
Plot UpperBoundPlot(const std::vector<UpperBoundRow>& rows, const ExperimentOptions& options);
// A PlanCapture plan: every pursuer's path in its own colour (class "pursuer-path", one
// per pursuer with evaders), evader tracks and starts, numbered intercepts, and a legend
// with the makespan and each pursuer's time. Same errors as above.
absl::StatusOr<std::string> RenderPlanSvg(const v1::PlanCaptureRequest& request,
                                          const v1::PlanCaptureResponse& response,
                                          const RenderOptions& options = {});

}  // namespace evasion::cli

#endif  // EVASION_CLIENT_RENDER_H_
