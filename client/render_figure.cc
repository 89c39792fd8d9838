// SPDX-License-Identifier: Apache-2.0
// client/render.h: the paper's Fig. 2 as a map (`evasion render --figure fig2`).
#include <cmath>
#include <string>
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
using svg::SvgStart;
}  // namespace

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

}  // namespace evasion::cli
