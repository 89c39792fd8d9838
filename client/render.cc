// SPDX-License-Identifier: Apache-2.0
// client/render.h: the strategy and plan maps (`evasion render`).
#include "client/render.h"

#include <cmath>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "client/generate.h"
#include "client/svg.h"

namespace evasion::cli {
namespace {

using svg::Escape;
using svg::F;
using svg::Frame;
using svg::G;
using svg::kHeight;
using svg::kMaxLabels;
using svg::kRight;
using svg::kTop;
using svg::kWidth;
using svg::NiceTicks;
using svg::Range;
using svg::SvgStart;

// A pursuer's path as SVG points: from `start` through every intercept in order, straight
// (Euclidean) or X leg then Y leg (Manhattan).
std::string PathPoints(const v1::Point& start,
                       const google::protobuf::RepeatedPtrField<v1::Intercept>& intercepts,
                       bool euclidean, const Frame& frame) {
  double px = start.x(), py = start.y();
  std::string points = absl::StrCat(F(frame.X(px)), ",", F(frame.Y(py)));
  for (const v1::Intercept& c : intercepts) {
    if (!euclidean) points += absl::StrCat(" ", F(frame.X(c.point().x())), ",", F(frame.Y(py)));
    px = c.point().x();
    py = c.point().y();
    points += absl::StrCat(" ", F(frame.X(px)), ",", F(frame.Y(py)));
  }
  return points;
}

// ---- The strategy map (RenderSvg), one function per layer of the drawing. ----

// Checks that the response answers the request; the frame fitted to every point drawn.
absl::StatusOr<Frame> FitStrategy(const v1::ComputeStrategyRequest& request,
                                  const v1::ComputeStrategyResponse& response, bool symlog) {
  const int n = request.evaders_size();
  if (response.intercepts_size() != n) {
    return absl::InvalidArgumentError(absl::StrCat(
        "render: response has ", response.intercepts_size(), " intercepts for ", n, " evaders"));
  }
  Frame frame(symlog);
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
  return frame;
}

// The frame, x and y ticks (symlog: one per decade from the threshold up) and axis names.
void AppendAxes(const Frame& frame, std::string* svg) {
  const Range& xr = frame.xr();
  const Range& yr = frame.yr();
  const double c = frame.c();
  auto T = [&](double y) { return frame.T(y); };
  auto X = [&](double x) { return frame.X(x); };
  auto Y = [&](double y) { return frame.Y(y); };
  const double fx0 = X(xr.lo), fx1 = X(xr.hi);
  const double fy0 = frame.top(), fy1 = frame.bottom();  // top and bottom of the frame
  *svg += absl::StrCat("<g class=\"axes\" stroke=\"#999\" fill=\"none\">\n<rect x=\"", F(fx0),
                       "\" y=\"", F(fy0), "\" width=\"", F(fx1 - fx0), "\" height=\"", F(fy1 - fy0),
                       "\"/>\n</g>\n<g class=\"ticks\" fill=\"#555\" font-size=\"11\">\n");
  for (double x : NiceTicks(xr)) {
    *svg += absl::StrCat("<line x1=\"", F(X(x)), "\" y1=\"", F(fy1), "\" x2=\"", F(X(x)),
                         "\" y2=\"", F(fy1 + 5), "\" stroke=\"#999\"/>\n");
    *svg += absl::StrCat("<text x=\"", F(X(x)), "\" y=\"", F(fy1 + 18),
                         "\" text-anchor=\"middle\">", Escape(G(x, 4)), "</text>\n");
  }
  std::vector<double> yticks;
  if (frame.symlog()) {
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
    *svg += absl::StrCat("<line x1=\"", F(fx0 - 5), "\" y1=\"", F(Y(y)), "\" x2=\"", F(fx0),
                         "\" y2=\"", F(Y(y)), "\" stroke=\"#999\"/>\n");
    *svg += absl::StrCat("<text x=\"", F(fx0 - 8), "\" y=\"", F(Y(y) + 4),
                         "\" text-anchor=\"end\">", Escape(G(y, 4)), "</text>\n");
  }
  *svg += absl::StrCat("<text x=\"", F((fx0 + fx1) / 2), "\" y=\"", F(kHeight - 12),
                       "\" text-anchor=\"middle\">x</text>\n");
  *svg += absl::StrCat("<text x=\"16\" y=\"", F((fy0 + fy1) / 2),
                       "\" text-anchor=\"middle\">y</text>\n</g>\n");
}

// Evader tracks: from the start point straight up (+Y) to the capture point.
void AppendTracks(const v1::ComputeStrategyRequest& request,
                  const v1::ComputeStrategyResponse& response, const Frame& frame,
                  std::string* svg) {
  const int n = request.evaders_size();
  auto X = [&](double x) { return frame.X(x); };
  auto Y = [&](double y) { return frame.Y(y); };
  *svg += "<g class=\"tracks\" stroke=\"#4a7ab5\" stroke-width=\"1.2\" stroke-dasharray=\"4 3\">\n";
  for (const v1::Intercept& c : response.intercepts()) {
    const v1::Point& e = request.evaders(static_cast<int>(c.evader_index()));
    *svg +=
        absl::StrCat("<line class=\"track\" x1=\"", F(X(e.x())), "\" y1=\"", F(Y(e.y())),
                     "\" x2=\"", F(X(c.point().x())), "\" y2=\"", F(Y(c.point().y())), "\"/>\n");
  }
  *svg += "</g>\n<g class=\"evader-starts\" fill=\"#4a7ab5\">\n";
  for (int i = 0; i < n; ++i) {
    const v1::Point& e = request.evaders(i);
    *svg += absl::StrCat("<circle class=\"evader-start\" cx=\"", F(X(e.x())), "\" cy=\"",
                         F(Y(e.y())), "\" r=\"3\"><title>E", i + 1, " starts at (", G(e.x()), ", ",
                         G(e.y()), ")</title></circle>\n");
  }
  *svg += "</g>\n";
}

// The pursuer's path (Manhattan: X leg then Y leg) and its start.
void AppendPursuerPath(const v1::ComputeStrategyRequest& request,
                       const v1::ComputeStrategyResponse& response, const Frame& frame,
                       std::string* svg) {
  auto X = [&](double x) { return frame.X(x); };
  auto Y = [&](double y) { return frame.Y(y); };
  const std::string points = PathPoints(request.pursuer(), response.intercepts(),
                                        response.pursuit() == v1::PURSUIT_EUCLIDEAN, frame);
  *svg += absl::StrCat("<polyline class=\"pursuer-path\" points=\"", points,
                       "\" fill=\"none\" stroke=\"#c0392b\" stroke-width=\"2\" "
                       "stroke-linejoin=\"round\"/>\n");
  *svg +=
      absl::StrCat("<rect class=\"pursuer-start\" x=\"", F(X(request.pursuer().x()) - 5), "\" y=\"",
                   F(Y(request.pursuer().y()) - 5),
                   "\" width=\"10\" height=\"10\" fill=\"#c0392b\"><title>pursuer starts at (",
                   G(request.pursuer().x()), ", ", G(request.pursuer().y()), ")</title></rect>\n");
}

// Intercepts, numbered in capture order (numbers only up to kMaxLabels evaders).
void AppendIntercepts(const v1::ComputeStrategyResponse& response, int n, const Frame& frame,
                      std::string* svg) {
  auto X = [&](double x) { return frame.X(x); };
  auto Y = [&](double y) { return frame.Y(y); };
  *svg += "<g class=\"intercepts\">\n";
  int k = 0;
  for (const v1::Intercept& c : response.intercepts()) {
    ++k;
    const double cx = X(c.point().x()), cy = Y(c.point().y());
    *svg += absl::StrCat("<circle class=\"intercept\" cx=\"", F(cx), "\" cy=\"", F(cy),
                         "\" r=\"5\" fill=\"#f39c12\" stroke=\"#7f4b00\"><title>capture ", k, ": E",
                         c.evader_index() + 1, " at t=", G(c.time(), 10), ", speed ", G(c.speed()),
                         ", (", G(c.point().x()), ", ", G(c.point().y()), "), ",
                         c.above() ? "from below" : "from above", "</title></circle>\n");
    if (n <= kMaxLabels) {
      *svg += absl::StrCat("<text class=\"intercept-label\" x=\"", F(cx + 7), "\" y=\"", F(cy - 7),
                           "\" font-size=\"12\" fill=\"#7f4b00\">", k, "</text>\n");
    }
  }
  *svg += "</g>\n";
}

// The legend: totals, algorithm, pursuit, speeds, the y scale, and a key per mark.
void AppendLegend(const v1::ComputeStrategyRequest& request,
                  const v1::ComputeStrategyResponse& response, const Frame& frame,
                  std::string* svg) {
  const int n = request.evaders_size();
  const double c = frame.c();
  const bool euclidean = response.pursuit() == v1::PURSUIT_EUCLIDEAN;
  const double lx = kWidth - kRight + 20;
  double ly = kTop + 10;
  auto line = [&](const std::string& text, const std::string& extra = "") {
    *svg += absl::StrCat("<text x=\"", F(lx), "\" y=\"", F(ly), "\"", extra, ">", Escape(text),
                         "</text>\n");
    ly += 20;
  };
  *svg += "<g class=\"legend\" fill=\"#222\">\n";
  line("Cooperative evasion", " font-weight=\"bold\" font-size=\"15\"");
  line(absl::StrCat("total time: ", G(response.total_time(), 10)));
  line(absl::StrCat("algorithm: ", Name(response.algorithm_used()),
                    response.proven_optimal() ? " (optimal)" : ""));
  line(absl::StrCat("pursuit: ", Name(response.pursuit())));
  line(absl::StrCat("evaders: ", n, ", speeds in [", G(request.u_min()), ", ", G(request.u_max()),
                    "]"));
  if (frame.symlog()) {
    line(absl::StrCat("y: symlog, linear to ±", G(c, 3)), " font-style=\"italic\" fill=\"#666\"");
  } else if (!frame.equal()) {
    line("x and y scaled separately", " font-style=\"italic\" fill=\"#666\"");
  }
  ly += 10;
  auto key = [&](const std::string& shape, const std::string& text) {
    *svg += shape;
    *svg += absl::StrCat("<text x=\"", F(lx + 26), "\" y=\"", F(ly + 4), "\">", Escape(text),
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
  *svg += "</g>\n";
}

}  // namespace

absl::StatusOr<std::string> RenderSvg(const v1::ComputeStrategyRequest& request,
                                      const v1::ComputeStrategyResponse& response,
                                      const RenderOptions& options) {
  const absl::StatusOr<Frame> fitted = FitStrategy(request, response, options.symlog_y);
  if (!fitted.ok()) return fitted.status();
  const Frame& frame = *fitted;
  std::string svg = SvgStart(absl::StrCat("Cooperative evasion: ", request.evaders_size(),
                                          " evaders, total time ", G(response.total_time(), 10)));
  AppendAxes(frame, &svg);
  AppendTracks(request, response, frame, &svg);
  AppendPursuerPath(request, response, frame, &svg);
  AppendIntercepts(response, request.evaders_size(), frame, &svg);
  AppendLegend(request, response, frame, &svg);
  svg += "</svg>\n";
  return svg;
}

// ---- The plan map (RenderPlanSvg). ----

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
    const std::string points = PathPoints(start, plan.intercepts(), euclidean, frame);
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
