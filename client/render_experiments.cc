// SPDX-License-Identifier: Apache-2.0
// client/render.h: the experiments' output (evasion/experiments.h rows): CSV tables, the
// crossover grid and line plots.
#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "client/render.h"
#include "client/svg.h"

namespace evasion::cli {
namespace {
using svg::Escape;
using svg::F;
using svg::G;
using svg::NiceTicks;
using svg::Range;
using svg::Roundtrip;
using svg::SvgStart;
}  // namespace

std::string SimsCsv(const std::vector<SimsRow>& rows, const ExperimentOptions& o) {
  CsvTable out(
      "n,trials_seq_grec_optimal,trials_random_sampling_optimal,trials_greedy_optimal,"
      "samples,seq_grec_mean,seq_grec_sd,random_sampling_mean,random_sampling_sd,greedy_mean,"
      "greedy_sd,exact_mean,exact_sd,pursuit,u_min,u_max,side,delta,seq_grec_passes,trials,"
      "seed");
  const std::string params =
      absl::StrCat(o.pursuit == Pursuit::kManhattan ? "manhattan" : "euclidean", ",",
                   Roundtrip(o.u_min), ",", Roundtrip(o.u_max), ",", Roundtrip(o.side), ",",
                   Roundtrip(o.delta), ",", o.seq_grec_max_passes, ",", o.trials, ",", o.seed);
  for (const SimsRow& r : rows) {
    out.Row(r.n, r.seq_grec_optimal, r.random_sampling_optimal, r.greedy_optimal, r.samples,
            G(r.seq_grec.mean, 10), G(r.seq_grec.sd, 10), G(r.random_sampling.mean, 10),
            G(r.random_sampling.sd, 10), G(r.greedy.mean, 10), G(r.greedy.sd, 10),
            G(r.exact.mean, 10), G(r.exact.sd, 10), params);
  }
  return out.text();
}

std::string UpperBoundCsv(const std::vector<UpperBoundRow>& rows, const ExperimentOptions& o) {
  CsvTable out(
      "n,mean_random_nmax,random_mean,random_sd,star_tour_mean,star_tour_sd,argmax_tour_mean,"
      "argmax_tour_sd,n_max_star,bound_star,n_max_argmax,bound_argmax,max_rel_sim_gap,"
      "instance_bound_mean,instance_bound_sd,trials_over_instance_bound,u_min,u_max,side,"
      "area_max,area_min,delta_x,delta_y,kicks,trials,seed");
  const std::string params = absl::StrCat(
      Roundtrip(o.u_min), ",", Roundtrip(o.u_max), ",", Roundtrip(o.side), ",",
      Roundtrip(o.AreaMax()), ",", Roundtrip(o.AreaMin()), ",", Roundtrip(o.delta_x), ",",
      Roundtrip(o.delta_y), ",", Roundtrip(o.kicks_per_point), ",", o.trials, ",", o.seed);
  for (const UpperBoundRow& r : rows) {
    out.Row(r.n, G(r.mean_nmax, 10), G(r.random_nmax.mean, 10), G(r.random_nmax.sd, 10),
            G(r.at_star.mean, 10), G(r.at_star.sd, 10), G(r.at_argmax.mean, 10),
            G(r.at_argmax.sd, 10), r.n_max_star, G(r.bound_star, 10), r.n_max_argmax,
            G(r.bound_argmax, 10), absl::StrFormat("%.3g", r.max_rel_sim_gap),
            G(r.instance_bound.mean, 10), G(r.instance_bound.sd, 10), r.over_instance_bound,
            params);
  }
  return out.text();
}

std::string CrossoverWinner(double a, double b) {
  const double tol = 1e-9 * std::max(std::abs(a), std::abs(b));
  if (a > b + tol) return "a";
  if (b > a + tol) return "b";
  return "tie";
}

namespace {

std::string SeqVsRandom(const SimsRow& r) {
  const std::string w = CrossoverWinner(r.seq_grec.mean, r.random_sampling.mean);
  return w == "a" ? "seq_grec" : w == "b" ? "random_sampling" : "tie";
}

std::string GreedyVsSeq(const SimsRow& r) {
  const std::string w = CrossoverWinner(r.greedy.mean, r.seq_grec.mean);
  return w == "a" ? "greedy" : w == "b" ? "seq_grec" : "tie";
}

}  // namespace

std::string CrossoverCsv(const std::vector<CrossoverCell>& cells, const ExperimentOptions& o) {
  CsvTable out(
      "side,u_min,u_max,n,seq_grec_ratio,random_sampling_ratio,greedy_ratio,"
      "trials_seq_grec_optimal,trials_random_sampling_optimal,trials_greedy_optimal,"
      "seq_vs_random,greedy_vs_seq,pursuit,delta,seq_grec_passes,trials,seed");
  const std::string params =
      absl::StrCat(o.pursuit == Pursuit::kManhattan ? "manhattan" : "euclidean", ",",
                   Roundtrip(o.delta), ",", o.seq_grec_max_passes, ",", o.trials, ",", o.seed);
  for (const CrossoverCell& c : cells) {
    const SimsRow& r = c.row;
    const double e = r.exact.mean;
    out.Row(Roundtrip(c.side), Roundtrip(c.u_min), Roundtrip(c.u_max), r.n,
            absl::StrFormat("%.6f", r.seq_grec.mean / e),
            absl::StrFormat("%.6f", r.random_sampling.mean / e),
            absl::StrFormat("%.6f", r.greedy.mean / e), r.seq_grec_optimal,
            r.random_sampling_optimal, r.greedy_optimal, SeqVsRandom(r), GreedyVsSeq(r), params);
  }
  return out.text();
}

std::string CrossoverSvg(const std::vector<CrossoverCell>& cells, const ExperimentOptions& o) {
  // Rows in first-appearance order of (side, u_min, u_max); columns: the sorted n.
  std::vector<std::tuple<double, double, double>> rows;
  std::vector<uint32_t> ns;
  for (const CrossoverCell& c : cells) {
    const auto key = std::make_tuple(c.side, c.u_min, c.u_max);
    if (std::find(rows.begin(), rows.end(), key) == rows.end()) rows.push_back(key);
    if (std::find(ns.begin(), ns.end(), c.row.n) == ns.end()) ns.push_back(c.row.n);
  }
  std::sort(ns.begin(), ns.end());
  const double L = 190, T = 60, cw = 26, ch = 24;
  const double W = L + cw * static_cast<double>(ns.size()) + 30;
  const double H = T + ch * static_cast<double>(rows.size()) + 120;
  const std::string title =
      absl::StrFormat("Where SEQ_GREC beats RANDOM_SAMPLING (mean total, %u trials, %s pursuit)",
                      o.trials, o.pursuit == Pursuit::kManhattan ? "Manhattan" : "Euclidean");
  std::string svg = SvgStart(W, H, 12, Escape(title));
  absl::StrAppend(&svg, "<text x=\"", F(W / 2),
                  "\" y=\"22\" text-anchor=\"middle\" font-size=\"14\">", Escape(title),
                  "</text>\n");
  for (std::size_t j = 0; j < ns.size(); ++j) {
    absl::StrAppend(&svg, "<text x=\"", F(L + cw * (j + 0.5)), "\" y=\"", F(T - 6),
                    "\" text-anchor=\"middle\">", ns[j], "</text>\n");
  }
  absl::StrAppend(&svg, "<text x=\"", F(L + cw * ns.size() / 2.0), "\" y=\"", F(T - 24),
                  "\" text-anchor=\"middle\">n (evaders)</text>\n");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto [side, u_min, u_max] = rows[i];
    absl::StrAppend(&svg, "<text x=\"", F(L - 8), "\" y=\"", F(T + ch * (i + 0.5) + 4),
                    "\" text-anchor=\"end\">u in [", G(u_min), ", ", G(u_max), "], side ", G(side),
                    "</text>\n");
  }
  for (const CrossoverCell& c : cells) {
    const std::size_t i =
        std::find(rows.begin(), rows.end(), std::make_tuple(c.side, c.u_min, c.u_max)) -
        rows.begin();
    const std::size_t j = std::find(ns.begin(), ns.end(), c.row.n) - ns.begin();
    const std::string who = SeqVsRandom(c.row);
    const char* fill = who == "seq_grec"          ? "#1f77b4"
                       : who == "random_sampling" ? "#ff7f0e"
                                                  : "#bbbbbb";
    const double x = L + cw * j, y = T + ch * i, e = c.row.exact.mean;
    absl::StrAppend(
        &svg, "<rect class=\"cell ", who, "\" x=\"", F(x), "\" y=\"", F(y), "\" width=\"",
        F(cw - 2), "\" height=\"", F(ch - 2), "\" fill=\"", fill, "\"><title>u in [", G(c.u_min),
        ", ", G(c.u_max), "], side ", G(c.side), ", n = ", c.row.n,
        absl::StrFormat(": SEQ_GREC %.1f%%, RANDOM_SAMPLING %.1f%%, GREEDY %.1f%% of EXACT",
                        100 * c.row.seq_grec.mean / e, 100 * c.row.random_sampling.mean / e,
                        100 * c.row.greedy.mean / e),
        "</title></rect>\n");
    if (GreedyVsSeq(c.row) == "greedy") {
      absl::StrAppend(&svg, "<circle class=\"greedy-ahead\" cx=\"", F(x + (cw - 2) / 2), "\" cy=\"",
                      F(y + (ch - 2) / 2), "\" r=\"4\" fill=\"black\"/>\n");
    }
  }
  const double ly = T + ch * rows.size() + 30;
  const std::pair<const char*, const char*> keys[] = {
      {"#1f77b4", "SEQ_GREC's mean total is larger"},
      {"#ff7f0e", "RANDOM_SAMPLING's mean total is larger"},
      {"#bbbbbb", "equal (relative 1e-9)"}};
  for (int k = 0; k < 3; ++k) {
    absl::StrAppend(&svg, "<rect x=\"", F(L), "\" y=\"", F(ly + 20 * k - 11),
                    "\" width=\"14\" "
                    "height=\"14\" fill=\"",
                    keys[k].first, "\"/><text x=\"", F(L + 22), "\" y=\"", F(ly + 20 * k), "\">",
                    keys[k].second, "</text>\n");
  }
  absl::StrAppend(&svg, "<circle cx=\"", F(L + 7), "\" cy=\"", F(ly + 56),
                  "\" r=\"4\" "
                  "fill=\"black\"/><text x=\"",
                  F(L + 22), "\" y=\"", F(ly + 60),
                  "\">GREEDY's mean total is larger than SEQ_GREC's</text>\n</svg>\n");
  return svg;
}

std::string RenderSvg(const Plot& plot) {
  const double W = 720, H = 440, L = 80, R = 190, T = 40, B = 55;
  double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
  auto ty = [&](double v) { return plot.log_y ? std::log10(v) : v; };
  for (const PlotSeries& s : plot.series) {
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      const double e = s.err.empty() ? 0.0 : s.err[i];
      xlo = std::min(xlo, s.x[i]);
      xhi = std::max(xhi, s.x[i]);
      const double lo = s.y[i] - e;
      ylo = std::min(ylo, ty(plot.log_y && lo <= 0 ? s.y[i] : lo));
      yhi = std::max(yhi, ty(s.y[i] + e));
    }
  }
  if (!(xhi > xlo)) xhi = xlo + 1;
  if (!(yhi > ylo)) yhi = ylo + 1;
  if (!plot.log_y) ylo = std::min(ylo, 0.0);
  const double pad = 0.04 * (yhi - ylo);
  yhi += pad;
  if (plot.log_y) ylo -= pad;
  auto X = [&](double v) { return L + (v - xlo) / (xhi - xlo) * (W - L - R); };
  auto Y = [&](double v) { return H - B - (ty(v) - ylo) / (yhi - ylo) * (H - T - B); };
  auto Yt = [&](double t) { return H - B - (t - ylo) / (yhi - ylo) * (H - T - B); };
  std::string svg = absl::StrFormat(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
      "viewBox=\"0 0 %.0f %.0f\" font-family=\"sans-serif\" font-size=\"12\">\n"
      "<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n",
      W, H, W, H);
  absl::StrAppendFormat(
      &svg, "<text x=\"%.0f\" y=\"22\" font-size=\"15\" text-anchor=\"middle\">%s</text>\n",
      (L + W - R) / 2, Escape(plot.title));
  for (double t : NiceTicks(Range{xlo, xhi})) {
    absl::StrAppendFormat(&svg,
                          "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#ddd\"/>"
                          "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">%g</text>\n",
                          X(t), T, X(t), H - B, X(t), H - B + 16, t);
  }
  for (double t : NiceTicks(Range{ylo, yhi})) {
    const std::string label = plot.log_y ? absl::StrFormat("1e%g", t) : absl::StrFormat("%g", t);
    absl::StrAppendFormat(&svg,
                          "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#ddd\"/>"
                          "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\">%s</text>\n",
                          L, Yt(t), W - R, Yt(t), L - 6, Yt(t) + 4, label);
  }
  absl::StrAppendFormat(&svg,
                        "<rect x=\"%.0f\" y=\"%.0f\" width=\"%.0f\" height=\"%.0f\" fill=\"none\" "
                        "stroke=\"black\"/>\n",
                        L, T, W - L - R, H - T - B);
  absl::StrAppendFormat(&svg, "<text x=\"%.0f\" y=\"%.0f\" text-anchor=\"middle\">%s</text>\n",
                        (L + W - R) / 2, H - 14, Escape(plot.x_label));
  absl::StrAppendFormat(&svg,
                        "<text transform=\"translate(18,%.0f) rotate(-90)\" "
                        "text-anchor=\"middle\">%s</text>\n",
                        (T + H - B) / 2, Escape(plot.y_label));
  for (std::size_t k = 0; k < plot.series.size(); ++k) {
    const PlotSeries& s = plot.series[k];
    std::string pts;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      absl::StrAppendFormat(&pts, "%.1f,%.1f ", X(s.x[i]), Y(s.y[i]));
    }
    absl::StrAppendFormat(&svg,
                          "<polyline fill=\"none\" stroke=\"%s\" stroke-width=\"1.8\"%s "
                          "points=\"%s\"/>\n",
                          s.color, s.dashed ? " stroke-dasharray=\"6,4\"" : "", pts);
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!s.err.empty() && s.err[i] > 0) {
        const double lo =
            plot.log_y ? std::max(s.y[i] - s.err[i], s.y[i] * 1e-3) : s.y[i] - s.err[i];
        absl::StrAppendFormat(
            &svg, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\"/>\n",
            X(s.x[i]), Y(lo), X(s.x[i]), Y(s.y[i] + s.err[i]), s.color);
      }
      absl::StrAppendFormat(&svg, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"2.6\" fill=\"%s\"/>\n",
                            X(s.x[i]), Y(s.y[i]), s.color);
    }
    const double ly = T + 14 + 20 * k;
    absl::StrAppendFormat(&svg,
                          "<line x1=\"%.0f\" y1=\"%.0f\" x2=\"%.0f\" y2=\"%.0f\" stroke=\"%s\" "
                          "stroke-width=\"2\"%s/><text x=\"%.0f\" y=\"%.0f\">%s</text>\n",
                          W - R + 10, ly, W - R + 34, ly, s.color,
                          s.dashed ? " stroke-dasharray=\"6,4\"" : "", W - R + 40, ly + 4,
                          Escape(s.name));
  }
  svg += "</svg>\n";
  return svg;
}

namespace {
PlotSeries MakeSeries(const char* name, const char* color, bool dashed = false) {
  PlotSeries s;
  s.name = name;
  s.color = color;
  s.dashed = dashed;
  return s;
}

// The heuristics' mean totals per n, each divided by EXACT's mean when `ratio`; otherwise
// with EXACT's own (dashed, drawn first).
Plot HeuristicsPlot(const std::vector<SimsRow>& rows, bool ratio) {
  Plot plot;
  plot.x_label = "number of evaders n";
  PlotSeries seq = MakeSeries("SEQ_GREC", "#1f77b4"), rs = MakeSeries("RANDOM_SAMPLING", "#ff7f0e"),
             gr = MakeSeries("GREEDY", "#2ca02c"),
             ex = MakeSeries("EXACT (optimum)", "#000000", true);
  for (const SimsRow& r : rows) {
    const double scale = ratio ? r.exact.mean : 1.0;
    for (PlotSeries* s : {&seq, &rs, &gr, &ex}) s->x.push_back(r.n);
    seq.y.push_back(r.seq_grec.mean / scale);
    rs.y.push_back(r.random_sampling.mean / scale);
    gr.y.push_back(r.greedy.mean / scale);
    ex.y.push_back(r.exact.mean);
  }
  if (ratio) {
    plot.series = {seq, rs, gr};
  } else {
    plot.series = {ex, seq, rs, gr};
  }
  return plot;
}

}  // namespace

Plot SimsPlot(const std::vector<SimsRow>& rows, const ExperimentOptions& o) {
  Plot plot = HeuristicsPlot(rows, /*ratio=*/false);
  plot.title = absl::StrFormat("Mean total intercept time, %u trials, u in [%g, %g]", o.trials,
                               o.u_min, o.u_max);
  plot.y_label = "mean total time (log scale)";
  plot.log_y = true;
  return plot;
}

Plot UpperBoundPlot(const std::vector<UpperBoundRow>& rows, const ExperimentOptions& o) {
  Plot plot;
  plot.title = absl::StrFormat("Capture-tour time vs the bound, A = %g, u in [%g, %g]",
                               o.side * o.side, o.u_min, o.u_max);
  plot.x_label = "number of evaders n";
  plot.y_label = "time to capture all evaders";
  PlotSeries rnd = MakeSeries("tour, random n_max, sd", "#ff7f0e"),
             st = MakeSeries("tour, n_max = n_max*", "#9467bd"),
             am = MakeSeries("tour, n_max = argmax", "#2ca02c"),
             bs = MakeSeries("bound at n_max*", "#1f77b4", true),
             ba = MakeSeries("bound at argmax", "#d62728", true);
  for (const UpperBoundRow& r : rows) {
    for (PlotSeries* s : {&rnd, &st, &am, &bs, &ba}) s->x.push_back(r.n);
    rnd.y.push_back(r.random_nmax.mean);
    rnd.err.push_back(r.random_nmax.sd);
    st.y.push_back(r.at_star.mean);
    am.y.push_back(r.at_argmax.mean);
    bs.y.push_back(r.bound_star);
    ba.y.push_back(r.bound_argmax);
  }
  plot.series = {ba, bs, am, st, rnd};
  return plot;
}

Plot SimsRatioPlot(const std::vector<SimsRow>& rows, const ExperimentOptions& o) {
  Plot plot = HeuristicsPlot(rows, /*ratio=*/true);
  plot.title = absl::StrFormat("Mean total time / EXACT's mean, %u trials, u in [%g, %g]", o.trials,
                               o.u_min, o.u_max);
  plot.y_label = "fraction of the optimum";
  return plot;
}

}  // namespace evasion::cli
