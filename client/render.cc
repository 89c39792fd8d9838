#include "client/render.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <tuple>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace evasion::cli {
namespace {

constexpr double kWidth = 1000.0;
constexpr double kHeight = 720.0;
constexpr double kLeft = 80.0;    // room for y tick labels
constexpr double kRight = 260.0;  // legend column
constexpr double kTop = 30.0;
constexpr double kBottom = 50.0;  // room for x tick labels
constexpr int kMaxLabels = 60;    // number the intercepts only when readable
constexpr int kTicks = 5;

std::string F(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f", v);
  return buffer;
}

std::string G(double v, int digits = 6) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, v);
  return buffer;
}

// The shortest %g form (15 to 17 digits) that reads back as v: parameters in a CSV.
std::string Roundtrip(double v) {
  for (int digits = 15; digits < 17; ++digits) {
    const std::string text = G(v, digits);
    if (std::strtod(text.c_str(), nullptr) == v) return text;
  }
  return G(v, 17);
}

std::string Escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  double Span() const { return hi - lo; }
};

// Pads a range by 5% each side (or by 1 when it is a single value) without overflowing.
Range Padded(Range r) {
  double span = r.Span();
  if (!(span > 0.0) || !std::isfinite(span)) span = std::max(1.0, std::abs(r.lo) * 0.1);
  const double pad = 0.05 * span;
  r.lo -= pad;
  r.hi += pad;
  if (!std::isfinite(r.hi - r.lo)) {  // extreme ranges: keep the data, drop the padding
    r.lo += pad;
    r.hi -= pad;
  }
  return r;
}

// Round tick positions (1, 2 or 5 times a power of ten), at most about kTicks + 1 of them.
std::vector<double> NiceTicks(const Range& r) {
  const double span = r.Span();
  std::vector<double> ticks;
  if (!(span > 0.0) || !std::isfinite(span)) return {r.lo};
  const double raw = span / kTicks;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  double step = power * 10.0;
  for (double m : {1.0, 2.0, 5.0}) {
    if (power * m >= raw) {
      step = power * m;
      break;
    }
  }
  for (double t = std::ceil(r.lo / step) * step; t <= r.hi && ticks.size() < 20; t += step) {
    ticks.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
  }
  return ticks;
}

std::string Name(v1::Algorithm a) {
  std::string n = v1::Algorithm_Name(a);
  return n.rfind("ALGORITHM_", 0) == 0 ? n.substr(10) : n;
}
std::string Name(v1::Pursuit p) {
  std::string n = v1::Pursuit_Name(p);
  return n.rfind("PURSUIT_", 0) == 0 ? n.substr(8) : n;
}

// World -> SVG coordinates of one plot: y through the symmetric log of RenderOptions
// (threshold c = max(1, |y| of the start points)), the points' ranges padded, and equal
// scales on both axes unless that would squash one below a quarter of its room (the
// totals grow exponentially with n, so tall plots are common).
class Frame {
 public:
  explicit Frame(bool symlog) : symlog_(symlog) {}

  // A start point's y widens the symlog threshold; call before Add.
  void Threshold(const v1::Point& p) {
    if (symlog_) c_ = std::max(c_, std::abs(p.y()));
  }
  // A point the plot must show; OutOfRange naming `what` when it is not finite.
  absl::Status Add(const v1::Point& p, const std::string& what) {
    if (!std::isfinite(p.x()) || !std::isfinite(p.y())) {
      return absl::OutOfRangeError(absl::StrCat("render: ", what, " is not finite"));
    }
    xr_.Add(p.x());
    yr_.Add(T(p.y()));
    return absl::OkStatus();
  }
  // After the last Add: pads the ranges and fixes the scales.
  void Fit() {
    xr_ = Padded(xr_);
    yr_ = Padded(yr_);
    const double pw = kWidth - kLeft - kRight;
    const double ph = kHeight - kTop - kBottom;
    sx_ = pw / xr_.Span();
    sy_ = ph / yr_.Span();
    const double s = std::min(sx_, sy_);
    equal_ = !symlog_ && xr_.Span() * s >= 0.25 * pw && yr_.Span() * s >= 0.25 * ph;
    if (equal_) sx_ = sy_ = s;
    ox_ = kLeft + (pw - xr_.Span() * sx_) / 2.0;
    oy_ = kTop + (ph - yr_.Span() * sy_) / 2.0;
  }

  double T(double y) const {
    return symlog_ ? std::copysign(std::log10(1.0 + std::abs(y) / c_), y) : y;
  }
  double X(double x) const { return ox_ + (x - xr_.lo) * sx_; }
  double Y(double y) const { return oy_ + (yr_.hi - T(y)) * sy_; }
  const Range& xr() const { return xr_; }
  const Range& yr() const { return yr_; }
  double c() const { return c_; }
  bool equal() const { return equal_; }  // both axes at one scale
  double top() const { return oy_; }
  double bottom() const { return oy_ + yr_.Span() * sy_; }

 private:
  bool symlog_;
  double c_ = 1.0;
  Range xr_, yr_;
  double sx_ = 1.0, sy_ = 1.0, ox_ = 0.0, oy_ = 0.0;
  bool equal_ = false;
};

// The document's start: XML declaration, the <svg> element of `w` x `h` with its font
// size, its title (already escaped), a white page.
std::string SvgStart(double w, double h, int font_size, const std::string& title) {
  return absl::StrCat("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n",
                      "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 ", F(w), " ", F(h),
                      "\" width=\"", F(w), "\" height=\"", F(h),
                      "\" font-family=\"Helvetica, Arial, sans-serif\" font-size=\"", font_size,
                      "\">\n", "<title>", title, "</title>\n", "<rect x=\"0\" y=\"0\" width=\"",
                      F(w), "\" height=\"", F(h), "\" fill=\"white\"/>\n");
}
std::string SvgStart(const std::string& title) { return SvgStart(kWidth, kHeight, 13, title); }

}  // namespace

absl::StatusOr<std::string> RenderSvg(const v1::ComputeStrategyRequest& request,
                                      const v1::ComputeStrategyResponse& response,
                                      const RenderOptions& options) {
  const int n = request.evaders_size();
  if (response.intercepts_size() != n) {
    return absl::InvalidArgumentError(absl::StrCat(
        "render: response has ", response.intercepts_size(), " intercepts for ", n, " evaders"));
  }
  Frame frame(options.symlog_y);
  frame.Threshold(request.pursuer());
  for (const v1::Point& e : request.evaders()) frame.Threshold(e);
  if (absl::Status s = frame.Add(request.pursuer(), "pursuer"); !s.ok()) return s;
  for (int i = 0; i < n; ++i) {
    if (absl::Status s = frame.Add(request.evaders(i), absl::StrCat("evaders[", i, "]")); !s.ok()) {
      return s;
    }
    const v1::Intercept& c = response.intercepts(i);
    if (c.evader_index() >= static_cast<uint32_t>(n)) {
      return absl::InvalidArgumentError(absl::StrCat("render: intercepts[", i, "].evader_index ",
                                                     c.evader_index(), " is not below ", n));
    }
    if (absl::Status s = frame.Add(c.point(), absl::StrCat("intercepts[", i, "].point")); !s.ok()) {
      return s;
    }
  }
  frame.Fit();
  const Range& xr = frame.xr();
  const Range& yr = frame.yr();
  const double c = frame.c();
  auto T = [&](double y) { return frame.T(y); };
  auto X = [&](double x) { return frame.X(x); };
  auto Y = [&](double y) { return frame.Y(y); };

  std::string svg = SvgStart(absl::StrCat("Cooperative evasion: ", n, " evaders, total time ",
                                          G(response.total_time(), 10)));

  // Frame and ticks.
  const double fx0 = X(xr.lo), fx1 = X(xr.hi);
  const double fy0 = frame.top(), fy1 = frame.bottom();  // top and bottom of the frame
  svg += absl::StrCat("<g class=\"axes\" stroke=\"#999\" fill=\"none\">\n<rect x=\"", F(fx0),
                      "\" y=\"", F(fy0), "\" width=\"", F(fx1 - fx0), "\" height=\"", F(fy1 - fy0),
                      "\"/>\n</g>\n<g class=\"ticks\" fill=\"#555\" font-size=\"11\">\n");
  for (double x : NiceTicks(xr)) {
    svg += absl::StrCat("<line x1=\"", F(X(x)), "\" y1=\"", F(fy1), "\" x2=\"", F(X(x)), "\" y2=\"",
                        F(fy1 + 5), "\" stroke=\"#999\"/>\n");
    svg += absl::StrCat("<text x=\"", F(X(x)), "\" y=\"", F(fy1 + 18), "\" text-anchor=\"middle\">",
                        Escape(G(x, 4)), "</text>\n");
  }
  std::vector<double> yticks;
  if (options.symlog_y) {
    // 0 and ±10^k from the linear threshold up: one tick per decade.
    for (double sign : {-1.0, 1.0}) {
      for (double v = std::pow(10.0, std::floor(std::log10(c)));
           std::isfinite(v) && yticks.size() < 40; v *= 10.0) {
        const double t = T(sign * v);
        if (t >= yr.lo && t <= yr.hi) yticks.push_back(sign * v);
      }
    }
    if (0.0 >= yr.lo && 0.0 <= yr.hi) yticks.push_back(0.0);
  } else {
    yticks = NiceTicks(yr);
  }
  for (double y : yticks) {
    svg += absl::StrCat("<line x1=\"", F(fx0 - 5), "\" y1=\"", F(Y(y)), "\" x2=\"", F(fx0),
                        "\" y2=\"", F(Y(y)), "\" stroke=\"#999\"/>\n");
    svg += absl::StrCat("<text x=\"", F(fx0 - 8), "\" y=\"", F(Y(y) + 4), "\" text-anchor=\"end\">",
                        Escape(G(y, 4)), "</text>\n");
  }
  svg += absl::StrCat("<text x=\"", F((fx0 + fx1) / 2), "\" y=\"", F(kHeight - 12),
                      "\" text-anchor=\"middle\">x</text>\n");
  svg += absl::StrCat("<text x=\"16\" y=\"", F((fy0 + fy1) / 2),
                      "\" text-anchor=\"middle\">y</text>\n</g>\n");

  // Evader tracks: from the start point straight up (+Y) to the capture point.
  svg += "<g class=\"tracks\" stroke=\"#4a7ab5\" stroke-width=\"1.2\" stroke-dasharray=\"4 3\">\n";
  for (const v1::Intercept& c : response.intercepts()) {
    const v1::Point& e = request.evaders(static_cast<int>(c.evader_index()));
    svg += absl::StrCat("<line class=\"track\" x1=\"", F(X(e.x())), "\" y1=\"", F(Y(e.y())),
                        "\" x2=\"", F(X(c.point().x())), "\" y2=\"", F(Y(c.point().y())), "\"/>\n");
  }
  svg += "</g>\n<g class=\"evader-starts\" fill=\"#4a7ab5\">\n";
  for (int i = 0; i < n; ++i) {
    const v1::Point& e = request.evaders(i);
    svg += absl::StrCat("<circle class=\"evader-start\" cx=\"", F(X(e.x())), "\" cy=\"",
                        F(Y(e.y())), "\" r=\"3\"><title>E", i + 1, " starts at (", G(e.x()), ", ",
                        G(e.y()), ")</title></circle>\n");
  }
  svg += "</g>\n";

  // Pursuer path.
  const bool euclidean = response.pursuit() == v1::PURSUIT_EUCLIDEAN;
  double px = request.pursuer().x(), py = request.pursuer().y();
  std::string points = absl::StrCat(F(X(px)), ",", F(Y(py)));
  for (const v1::Intercept& c : response.intercepts()) {
    if (!euclidean) points += absl::StrCat(" ", F(X(c.point().x())), ",", F(Y(py)));
    px = c.point().x();
    py = c.point().y();
    points += absl::StrCat(" ", F(X(px)), ",", F(Y(py)));
  }
  svg += absl::StrCat("<polyline class=\"pursuer-path\" points=\"", points,
                      "\" fill=\"none\" stroke=\"#c0392b\" stroke-width=\"2\" "
                      "stroke-linejoin=\"round\"/>\n");
  svg +=
      absl::StrCat("<rect class=\"pursuer-start\" x=\"", F(X(request.pursuer().x()) - 5), "\" y=\"",
                   F(Y(request.pursuer().y()) - 5),
                   "\" width=\"10\" height=\"10\" fill=\"#c0392b\"><title>pursuer starts at (",
                   G(request.pursuer().x()), ", ", G(request.pursuer().y()), ")</title></rect>\n");

  // Intercepts, numbered in capture order.
  svg += "<g class=\"intercepts\">\n";
  int k = 0;
  for (const v1::Intercept& c : response.intercepts()) {
    ++k;
    const double cx = X(c.point().x()), cy = Y(c.point().y());
    svg += absl::StrCat("<circle class=\"intercept\" cx=\"", F(cx), "\" cy=\"", F(cy),
                        "\" r=\"5\" fill=\"#f39c12\" stroke=\"#7f4b00\"><title>capture ", k, ": E",
                        c.evader_index() + 1, " at t=", G(c.time(), 10), ", speed ", G(c.speed()),
                        ", (", G(c.point().x()), ", ", G(c.point().y()), "), ",
                        c.above() ? "from below" : "from above", "</title></circle>\n");
    if (n <= kMaxLabels) {
      svg += absl::StrCat("<text class=\"intercept-label\" x=\"", F(cx + 7), "\" y=\"", F(cy - 7),
                          "\" font-size=\"12\" fill=\"#7f4b00\">", k, "</text>\n");
    }
  }
  svg += "</g>\n";

  // Legend.
  const double lx = kWidth - kRight + 20;
  double ly = kTop + 10;
  auto line = [&](const std::string& text, const std::string& extra = "") {
    svg += absl::StrCat("<text x=\"", F(lx), "\" y=\"", F(ly), "\"", extra, ">", Escape(text),
                        "</text>\n");
    ly += 20;
  };
  svg += "<g class=\"legend\" fill=\"#222\">\n";
  line("Cooperative evasion", " font-weight=\"bold\" font-size=\"15\"");
  line(absl::StrCat("total time: ", G(response.total_time(), 10)));
  line(absl::StrCat("algorithm: ", Name(response.algorithm_used()),
                    response.proven_optimal() ? " (optimal)" : ""));
  line(absl::StrCat("pursuit: ", Name(response.pursuit())));
  line(absl::StrCat("evaders: ", n, ", speeds in [", G(request.u_min()), ", ", G(request.u_max()),
                    "]"));
  if (options.symlog_y) {
    line(absl::StrCat("y: symlog, linear to ±", G(c, 3)), " font-style=\"italic\" fill=\"#666\"");
  } else if (!frame.equal()) {
    line("x and y scaled separately", " font-style=\"italic\" fill=\"#666\"");
  }
  ly += 10;
  auto key = [&](const std::string& shape, const std::string& text) {
    svg += shape;
    svg += absl::StrCat("<text x=\"", F(lx + 26), "\" y=\"", F(ly + 4), "\">", Escape(text),
                        "</text>\n");
    ly += 22;
  };
  key(absl::StrCat("<rect x=\"", F(lx + 3), "\" y=\"", F(ly - 5),
                   "\" width=\"10\" height=\"10\" fill=\"#c0392b\"/>\n"),
      "pursuer start");
  key(absl::StrCat("<line x1=\"", F(lx), "\" y1=\"", F(ly), "\" x2=\"", F(lx + 18), "\" y2=\"",
                   F(ly), "\" stroke=\"#c0392b\" stroke-width=\"2\"/>\n"),
      euclidean ? "pursuer path (straight)" : "pursuer path (X then Y)");
  key(absl::StrCat("<circle cx=\"", F(lx + 8), "\" cy=\"", F(ly),
                   "\" r=\"3\" fill=\"#4a7ab5\"/>\n"),
      "evader start");
  key(absl::StrCat("<line x1=\"", F(lx), "\" y1=\"", F(ly), "\" x2=\"", F(lx + 18), "\" y2=\"",
                   F(ly), "\" stroke=\"#4a7ab5\" stroke-dasharray=\"4 3\"/>\n"),
      "evader track (+y)");
  key(absl::StrCat("<circle cx=\"", F(lx + 8), "\" cy=\"", F(ly),
                   "\" r=\"5\" fill=\"#f39c12\" stroke=\"#7f4b00\"/>\n"),
      "capture (numbered in order)");
  svg += "</g>\n</svg>\n";
  return svg;
}

// ---- Experiment output (evasion/experiments.h rows): CSV tables and line plots. ----

std::string SimsCsv(const std::vector<SimsRow>& rows, const ExperimentOptions& o) {
  std::string out =
      "n,trials_seq_grec_optimal,trials_random_sampling_optimal,trials_greedy_optimal,"
      "samples,seq_grec_mean,seq_grec_sd,random_sampling_mean,random_sampling_sd,greedy_mean,"
      "greedy_sd,exact_mean,exact_sd,pursuit,u_min,u_max,side,delta,seq_grec_passes,trials,"
      "seed\n";
  const std::string params =
      absl::StrCat(o.pursuit == Pursuit::kManhattan ? "manhattan" : "euclidean", ",",
                   Roundtrip(o.u_min), ",", Roundtrip(o.u_max), ",", Roundtrip(o.side), ",",
                   Roundtrip(o.delta), ",", o.seq_grec_max_passes, ",", o.trials, ",", o.seed);
  for (const SimsRow& r : rows) {
    absl::StrAppend(&out, r.n, ",", r.seq_grec_optimal, ",", r.random_sampling_optimal, ",",
                    r.greedy_optimal, ",", r.samples, ",", G(r.seq_grec.mean, 10), ",",
                    G(r.seq_grec.sd, 10), ",", G(r.random_sampling.mean, 10), ",",
                    G(r.random_sampling.sd, 10), ",", G(r.greedy.mean, 10), ",", G(r.greedy.sd, 10),
                    ",", G(r.exact.mean, 10), ",", G(r.exact.sd, 10), ",", params, "\n");
  }
  return out;
}

std::string UpperBoundCsv(const std::vector<UpperBoundRow>& rows, const ExperimentOptions& o) {
  std::string out =
      "n,mean_random_nmax,random_mean,random_sd,star_tour_mean,star_tour_sd,argmax_tour_mean,"
      "argmax_tour_sd,n_max_star,bound_star,n_max_argmax,bound_argmax,max_rel_sim_gap,"
      "instance_bound_mean,instance_bound_sd,trials_over_instance_bound,u_min,u_max,side,"
      "area_max,area_min,delta_x,delta_y,kicks,trials,seed\n";
  const std::string params = absl::StrCat(
      Roundtrip(o.u_min), ",", Roundtrip(o.u_max), ",", Roundtrip(o.side), ",",
      Roundtrip(o.AreaMax()), ",", Roundtrip(o.AreaMin()), ",", Roundtrip(o.delta_x), ",",
      Roundtrip(o.delta_y), ",", Roundtrip(o.kicks_per_point), ",", o.trials, ",", o.seed);
  for (const UpperBoundRow& r : rows) {
    absl::StrAppend(&out, r.n, ",", G(r.mean_nmax, 10), ",", G(r.random_nmax.mean, 10), ",",
                    G(r.random_nmax.sd, 10), ",", G(r.at_star.mean, 10), ",", G(r.at_star.sd, 10),
                    ",", G(r.at_argmax.mean, 10), ",", G(r.at_argmax.sd, 10), ",", r.n_max_star,
                    ",", G(r.bound_star, 10), ",", r.n_max_argmax, ",", G(r.bound_argmax, 10), ",",
                    absl::StrFormat("%.3g", r.max_rel_sim_gap), ",", G(r.instance_bound.mean, 10),
                    ",", G(r.instance_bound.sd, 10), ",", r.over_instance_bound, ",", params, "\n");
  }
  return out;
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
  std::string out =
      "side,u_min,u_max,n,seq_grec_ratio,random_sampling_ratio,greedy_ratio,"
      "trials_seq_grec_optimal,trials_random_sampling_optimal,trials_greedy_optimal,"
      "seq_vs_random,greedy_vs_seq,pursuit,delta,seq_grec_passes,trials,seed\n";
  const std::string params =
      absl::StrCat(o.pursuit == Pursuit::kManhattan ? "manhattan" : "euclidean", ",",
                   Roundtrip(o.delta), ",", o.seq_grec_max_passes, ",", o.trials, ",", o.seed);
  for (const CrossoverCell& c : cells) {
    const SimsRow& r = c.row;
    const double e = r.exact.mean;
    absl::StrAppend(&out, Roundtrip(c.side), ",", Roundtrip(c.u_min), ",", Roundtrip(c.u_max), ",",
                    r.n, ",", absl::StrFormat("%.6f", r.seq_grec.mean / e), ",",
                    absl::StrFormat("%.6f", r.random_sampling.mean / e), ",",
                    absl::StrFormat("%.6f", r.greedy.mean / e), ",", r.seq_grec_optimal, ",",
                    r.random_sampling_optimal, ",", r.greedy_optimal, ",", SeqVsRandom(r), ",",
                    GreedyVsSeq(r), ",", params, "\n");
  }
  return out;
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

absl::StatusOr<std::vector<CooperationCell>> CooperationGrid(const CooperationFigureOptions& o) {
  if (absl::Status st = ValidateSpeedRange(o.u_min, o.u_max); !st.ok()) return st;
  if (!(o.dx1 > 0.0 && std::isfinite(o.dx1)) || !(o.dx2 > 0.0 && std::isfinite(o.dx2))) {
    return absl::InvalidArgumentError(
        absl::StrCat("dx1 and dx2 must be finite and > 0 (got ", o.dx1, ", ", o.dx2, ")"));
  }
  if (!(o.y1_min < o.y1_max) || !(o.y2_min < o.y2_max) || !std::isfinite(o.y1_max - o.y1_min) ||
      !std::isfinite(o.y2_max - o.y2_min)) {
    return absl::InvalidArgumentError("the y1 and y2 ranges must be finite with min < max");
  }
  if (o.grid < 2 || o.grid > 400) {
    return absl::InvalidArgumentError(absl::StrCat("grid must be in [2, 400] (got ", o.grid, ")"));
  }
  std::vector<CooperationCell> cells;
  cells.reserve(static_cast<std::size_t>(o.grid) * o.grid);
  for (int j = 0; j < o.grid; ++j) {
    const double y2 = o.y2_min + (o.y2_max - o.y2_min) * (j + 0.5) / o.grid;
    for (int i = 0; i < o.grid; ++i) {
      const double y1 = o.y1_min + (o.y1_max - o.y1_min) * (i + 0.5) / o.grid;
      CooperationCell c;
      c.y1 = y1;
      c.y2 = y2;
      c.decision = paper::TwoEvaderCooperation({0.0, 0.0}, {o.dx1, y1}, {o.dx1 + o.dx2, y2},
                                               o.u_min, o.u_max)
                       .decision;
      cells.push_back(c);
    }
  }
  return cells;
}

absl::StatusOr<std::string> RenderCooperationFigure(const CooperationFigureOptions& o) {
  absl::StatusOr<std::vector<CooperationCell>> cells = CooperationGrid(o);
  if (!cells.ok()) return cells.status();
  const double L = 70, T = 50, S = 480, W = L + S + 430, H = T + S + 60;
  auto X = [&](double y1) { return L + S * (y1 - o.y1_min) / (o.y1_max - o.y1_min); };
  auto Y = [&](double y2) { return T + S - S * (y2 - o.y2_min) / (o.y2_max - o.y2_min); };
  const char* fills[3] = {"#eeeeee", "#1f77b4", "#ff7f0e"};
  const char* names[3] = {"none", "case1", "case2"};
  const std::string title = absl::StrFormat(
      "The paper's Fig. 2: where two evaders cooperate (u in [%g, %g], dx1 = %g, dx2 = %g)",
      o.u_min, o.u_max, o.dx1, o.dx2);
  std::string svg = SvgStart(W, H, 12, Escape(title));
  absl::StrAppend(&svg, "<text x=\"", F(W / 2),
                  "\" y=\"24\" text-anchor=\"middle\" font-size=\"14\">", Escape(title),
                  "</text>\n");
  // Runs of equal cells along y1 as one rect each (keeps the file small).
  const double cw = S / o.grid;
  for (int j = 0; j < o.grid; ++j) {
    int i = 0;
    while (i < o.grid) {
      const int d = static_cast<int>((*cells)[j * o.grid + i].decision);
      int k = i;
      while (k < o.grid && static_cast<int>((*cells)[j * o.grid + k].decision) == d) ++k;
      absl::StrAppend(&svg, "<rect class=\"", names[d], "\" x=\"", F(L + cw * i), "\" y=\"",
                      F(T + S - cw * (j + 1)), "\" width=\"", F(cw * (k - i) + 0.3), "\" height=\"",
                      F(cw + 0.3), "\" fill=\"", fills[d], "\"/>\n");
      i = k;
    }
  }
  // The lemma's bands in y1: Y - dx1 u_max, Y - dx1 V, Y - dx1 u_min.
  const double v = paper::V(o.u_min, o.u_max);
  const std::pair<double, const char*> bands[3] = {{-o.dx1 * o.u_max, "y1 = Y - dx1 u_max"},
                                                   {-o.dx1 * v, "y1 = Y - dx1 V"},
                                                   {-o.dx1 * o.u_min, "y1 = Y - dx1 u_min"}};
  for (int b = 0; b < 3; ++b) {
    const double y1 = bands[b].first;
    if (y1 <= o.y1_min || y1 >= o.y1_max) continue;
    absl::StrAppend(&svg, "<line x1=\"", F(X(y1)), "\" y1=\"", F(T), "\" x2=\"", F(X(y1)),
                    "\" y2=\"", F(T + S), "\" stroke=\"#333\" stroke-dasharray=\"4 3\"/>\n",
                    "<text x=\"", F(X(y1) - 4), "\" y=\"", F(T + S - 8),
                    "\" text-anchor=\"start\" font-size=\"11\" transform=\"rotate(-90 ",
                    F(X(y1) - 4), " ", F(T + S - 8), ")\">", bands[b].second, "</text>\n");
  }
  absl::StrAppend(&svg, "<rect x=\"", F(L), "\" y=\"", F(T), "\" width=\"", F(S), "\" height=\"",
                  F(S), "\" fill=\"none\" stroke=\"#333\"/>\n");
  for (int t = 0; t <= 4; ++t) {
    const double y1 = o.y1_min + (o.y1_max - o.y1_min) * t / 4;
    const double y2 = o.y2_min + (o.y2_max - o.y2_min) * t / 4;
    absl::StrAppend(&svg, "<text x=\"", F(X(y1)), "\" y=\"", F(T + S + 16),
                    "\" text-anchor=\"middle\">", G(y1), "</text>\n<text x=\"", F(L - 6), "\" y=\"",
                    F(Y(y2) + 4), "\" text-anchor=\"end\">", G(y2), "</text>\n");
  }
  absl::StrAppend(&svg, "<text x=\"", F(L + S / 2), "\" y=\"", F(T + S + 36),
                  "\" text-anchor=\"middle\">y1 (E1 starts at (dx1, y1); pursuer at (0, 0))"
                  "</text>\n<text x=\"",
                  F(18), "\" y=\"", F(T + S / 2),
                  "\" text-anchor=\"middle\" transform=\"rotate(-90 18 ", F(T + S / 2),
                  ")\">y2 (E2 starts at (dx1 + dx2, y2))</text>\n");
  const double lx = L + S + 20;
  const char* keys[3] = {
      "no cooperation: both greedy (Fig. 2 (a): the y legs add up to E2's alone)",
      "case 1, Fig. 2 (b): E1 at u_min (caught below P), E2 at u_max",
      "case 2, Fig. 2 (c): E1 at u_max, E2 at u_min (caught below E1)"};
  for (int k = 0; k < 3; ++k) {
    const double ly = T + 20 + 60 * k;
    absl::StrAppend(&svg, "<rect x=\"", F(lx), "\" y=\"", F(ly - 11),
                    "\" width=\"14\" "
                    "height=\"14\" fill=\"",
                    fills[k], "\" stroke=\"#999\"/>\n");
    // Two lines of text per key.
    const std::string text = keys[k];
    const std::size_t cut =
        text.find(':') != std::string::npos && k == 0 ? text.find(':') + 1 : text.find(',') + 1;
    absl::StrAppend(&svg, "<text x=\"", F(lx + 22), "\" y=\"", F(ly), "\">",
                    Escape(text.substr(0, cut)), "</text>\n<text x=\"", F(lx + 22), "\" y=\"",
                    F(ly + 16), "\">", Escape(text.substr(cut + 1)), "</text>\n");
  }
  absl::StrAppend(&svg, "<text x=\"", F(lx), "\" y=\"", F(T + 200),
                  "\">Closed forms of Lemma \"Conditions on cooperation\";</text>\n<text x=\"",
                  F(lx), "\" y=\"", F(T + 216),
                  "\">exact evaluation agrees (docs/paper-notes.md).</text>\n</svg>\n");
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
}  // namespace

Plot SimsPlot(const std::vector<SimsRow>& rows, const ExperimentOptions& o) {
  Plot plot;
  plot.title = absl::StrFormat("Mean total intercept time, %u trials, u in [%g, %g]", o.trials,
                               o.u_min, o.u_max);
  plot.x_label = "number of evaders n";
  plot.y_label = "mean total time (log scale)";
  plot.log_y = true;
  PlotSeries seq = MakeSeries("SEQ_GREC", "#1f77b4"), rs = MakeSeries("RANDOM_SAMPLING", "#ff7f0e"),
             gr = MakeSeries("GREEDY", "#2ca02c"),
             ex = MakeSeries("EXACT (optimum)", "#000000", true);
  for (const SimsRow& r : rows) {
    for (PlotSeries* s : {&seq, &rs, &gr, &ex}) s->x.push_back(r.n);
    seq.y.push_back(r.seq_grec.mean);
    rs.y.push_back(r.random_sampling.mean);
    gr.y.push_back(r.greedy.mean);
    ex.y.push_back(r.exact.mean);
  }
  plot.series = {ex, seq, rs, gr};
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
  Plot plot;
  plot.title = absl::StrFormat("Mean total time / EXACT's mean, %u trials, u in [%g, %g]", o.trials,
                               o.u_min, o.u_max);
  plot.x_label = "number of evaders n";
  plot.y_label = "fraction of the optimum";
  PlotSeries seq = MakeSeries("SEQ_GREC", "#1f77b4"), rs = MakeSeries("RANDOM_SAMPLING", "#ff7f0e"),
             gr = MakeSeries("GREEDY", "#2ca02c");
  for (const SimsRow& r : rows) {
    for (PlotSeries* s : {&seq, &rs, &gr}) s->x.push_back(r.n);
    seq.y.push_back(r.seq_grec.mean / r.exact.mean);
    rs.y.push_back(r.random_sampling.mean / r.exact.mean);
    gr.y.push_back(r.greedy.mean / r.exact.mean);
  }
  plot.series = {seq, rs, gr};
  return plot;
}

absl::StatusOr<std::string> RenderPlanSvg(const v1::PlanCaptureRequest& request,
                                          const v1::PlanCaptureResponse& response,
                                          const RenderOptions& options) {
  static constexpr const char* kColours[] = {"#c0392b", "#1f77b4", "#2ca02c", "#9467bd",
                                             "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};
  const int n = request.evaders_size();
  if (response.plans_size() != request.pursuers_size()) {
    return absl::InvalidArgumentError(absl::StrCat("render: response has ", response.plans_size(),
                                                   " plans for ", request.pursuers_size(),
                                                   " pursuers"));
  }
  Frame frame(options.symlog_y);
  for (const v1::Point& p : request.pursuers()) frame.Threshold(p);
  for (const v1::Point& e : request.evaders()) frame.Threshold(e);
  for (int j = 0; j < request.pursuers_size(); ++j) {
    if (absl::Status s = frame.Add(request.pursuers(j), absl::StrCat("pursuers[", j, "]")); !s.ok())
      return s;
  }
  for (int i = 0; i < n; ++i) {
    if (absl::Status s = frame.Add(request.evaders(i), absl::StrCat("evaders[", i, "]")); !s.ok())
      return s;
  }
  int captured = 0;
  for (const v1::PursuerPlan& plan : response.plans()) {
    if (plan.pursuer_index() >= static_cast<uint32_t>(request.pursuers_size())) {
      return absl::InvalidArgumentError("render: a plan's pursuer_index is out of range");
    }
    for (const v1::Intercept& ic : plan.intercepts()) {
      if (ic.evader_index() >= static_cast<uint32_t>(n)) {
        return absl::InvalidArgumentError(
            absl::StrCat("render: evader_index ", ic.evader_index(), " is not below ", n));
      }
      if (absl::Status s = frame.Add(ic.point(), "an intercept point"); !s.ok()) return s;
      ++captured;
    }
  }
  if (captured != n) {
    return absl::InvalidArgumentError(
        absl::StrCat("render: response has ", captured, " intercepts for ", n, " evaders"));
  }
  frame.Fit();
  const Range& xr = frame.xr();
  const Range& yr = frame.yr();
  const double oy = frame.top();
  auto X = [&](double x) { return frame.X(x); };
  auto Y = [&](double y) { return frame.Y(y); };

  std::string svg = SvgStart(absl::StrCat("Capture plan: ", request.pursuers_size(), " pursuers, ",
                                          n, " evaders, makespan ", G(response.makespan(), 10)));
  const double fx0 = X(xr.lo), fx1 = X(xr.hi), fy1 = frame.bottom();
  svg += absl::StrCat(
      "<rect class=\"axes\" x=\"", F(fx0), "\" y=\"", F(oy), "\" width=\"", F(fx1 - fx0),
      "\" height=\"", F(fy1 - oy),
      "\" stroke=\"#999\" fill=\"none\"/>\n<g class=\"ticks\" fill=\"#555\" font-size=\"11\">\n");
  for (double x : NiceTicks(xr)) {
    svg += absl::StrCat("<text x=\"", F(X(x)), "\" y=\"", F(fy1 + 18), "\" text-anchor=\"middle\">",
                        Escape(G(x, 4)), "</text>\n");
  }
  if (!options.symlog_y) {
    for (double y : NiceTicks(yr)) {
      svg += absl::StrCat("<text x=\"", F(fx0 - 8), "\" y=\"", F(Y(y) + 4),
                          "\" text-anchor=\"end\">", Escape(G(y, 4)), "</text>\n");
    }
  }
  svg +=
      "</g>\n<g class=\"tracks\" stroke=\"#4a7ab5\" stroke-width=\"1.2\" stroke-dasharray=\"4 "
      "3\">\n";
  for (const v1::PursuerPlan& plan : response.plans()) {
    for (const v1::Intercept& ic : plan.intercepts()) {
      const v1::Point& e = request.evaders(static_cast<int>(ic.evader_index()));
      svg += absl::StrCat("<line class=\"track\" x1=\"", F(X(e.x())), "\" y1=\"", F(Y(e.y())),
                          "\" x2=\"", F(X(ic.point().x())), "\" y2=\"", F(Y(ic.point().y())),
                          "\"/>\n");
    }
  }
  svg += "</g>\n<g class=\"evader-starts\" fill=\"#4a7ab5\">\n";
  for (int i = 0; i < n; ++i) {
    svg += absl::StrCat("<circle class=\"evader-start\" cx=\"", F(X(request.evaders(i).x())),
                        "\" cy=\"", F(Y(request.evaders(i).y())), "\" r=\"3\"><title>E", i + 1,
                        "</title></circle>\n");
  }
  svg += "</g>\n";
  const bool euclidean = request.pursuit() == v1::PURSUIT_EUCLIDEAN;
  for (const v1::PursuerPlan& plan : response.plans()) {
    const char* colour = kColours[plan.pursuer_index() % 8];
    const v1::Point& start = request.pursuers(static_cast<int>(plan.pursuer_index()));
    double px = start.x(), py = start.y();
    std::string points = absl::StrCat(F(X(px)), ",", F(Y(py)));
    for (const v1::Intercept& ic : plan.intercepts()) {
      if (!euclidean) points += absl::StrCat(" ", F(X(ic.point().x())), ",", F(Y(py)));
      px = ic.point().x();
      py = ic.point().y();
      points += absl::StrCat(" ", F(X(px)), ",", F(Y(py)));
    }
    if (plan.intercepts_size() > 0) {
      svg += absl::StrCat("<polyline class=\"pursuer-path\" data-pursuer=\"", plan.pursuer_index(),
                          "\" points=\"", points, "\" fill=\"none\" stroke=\"", colour,
                          "\" stroke-width=\"2\" stroke-linejoin=\"round\"/>\n");
    }
    svg += absl::StrCat("<rect class=\"pursuer-start\" x=\"", F(X(start.x()) - 5), "\" y=\"",
                        F(Y(start.y()) - 5), "\" width=\"10\" height=\"10\" fill=\"", colour,
                        "\"><title>pursuer ", plan.pursuer_index(), "</title></rect>\n");
    int k = 0;
    for (const v1::Intercept& ic : plan.intercepts()) {
      ++k;
      svg += absl::StrCat("<circle class=\"intercept\" cx=\"", F(X(ic.point().x())), "\" cy=\"",
                          F(Y(ic.point().y())), "\" r=\"5\" fill=\"", colour,
                          "\" stroke=\"#333\"><title>pursuer ", plan.pursuer_index(), " capture ",
                          k, ": E", ic.evader_index() + 1, " at t=", G(ic.time(), 10),
                          "</title></circle>\n");
      if (n <= kMaxLabels) {
        svg += absl::StrCat("<text class=\"intercept-label\" x=\"", F(X(ic.point().x()) + 7),
                            "\" y=\"", F(Y(ic.point().y()) - 7), "\" font-size=\"12\" fill=\"",
                            colour, "\">", k, "</text>\n");
      }
    }
  }
  const double lx = kWidth - kRight + 20;
  double ly = kTop + 10;
  auto line = [&](const std::string& text, const std::string& extra) {
    svg += absl::StrCat("<text x=\"", F(lx), "\" y=\"", F(ly), "\"", extra, ">", Escape(text),
                        "</text>\n");
    ly += 20;
  };
  svg += "<g class=\"legend\" fill=\"#222\">\n";
  line("Capture plan", " font-weight=\"bold\" font-size=\"15\"");
  line(absl::StrCat("makespan: ", G(response.makespan(), 10)), "");
  line(absl::StrCat("method: ", v1::PlanMethod_Name(response.method_used()).substr(12),
                    response.proven_optimal() ? " (optimal)" : ""),
       "");
  line(absl::StrCat(request.speeds_size() > 0 ? "known speeds" : "worst case", ", u in [",
                    G(request.u_min()), ", ", G(request.u_max()), "]"),
       "");
  for (const v1::PursuerPlan& plan : response.plans()) {
    line(absl::StrCat("pursuer ", plan.pursuer_index(), ": ", plan.order_size(),
                      " evaders, T = ", G(plan.total_time(), 8)),
         absl::StrCat(" fill=\"", kColours[plan.pursuer_index() % 8], "\""));
  }
  svg += "</g>\n</svg>\n";
  return svg;
}

}  // namespace evasion::cli
