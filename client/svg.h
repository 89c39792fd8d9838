// SPDX-License-Identifier: Apache-2.0
// The SVG and number-formatting primitives the render module (client/render.h) draws
// with: fixed and %g number forms, XML escaping, padded ranges and round ticks, the
// world -> page frame of one plot, the document's start. Internal to client/render*.cc.
// Pure functions and value types; thread-safe.
#ifndef EVASION_CLIENT_SVG_H_
#define EVASION_CLIENT_SVG_H_

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "evasion/v1/evasion.pb.h"

namespace evasion::cli::svg {

// The page of the strategy and plan maps.
constexpr double kWidth = 1000.0;
constexpr double kHeight = 720.0;
constexpr double kLeft = 80.0;    // room for y tick labels
constexpr double kRight = 260.0;  // legend column
constexpr double kTop = 30.0;
constexpr double kBottom = 50.0;  // room for x tick labels
constexpr int kMaxLabels = 60;    // number the intercepts only when readable
constexpr int kTicks = 5;

// %.2f: page coordinates.
std::string F(double v);
// %.*g with `digits` significant digits.
std::string G(double v, int digits = 6);
// The shortest %g form (15 to 17 digits) that reads back as v: parameters in a CSV.
std::string Roundtrip(double v);
// &, <, > and " as XML entities.
std::string Escape(const std::string& text);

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
Range Padded(Range r);
// Round tick positions (1, 2 or 5 times a power of ten), at most about kTicks + 1 of them.
std::vector<double> NiceTicks(const Range& r);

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
  absl::Status Add(const v1::Point& p, const std::string& what);
  // After the last Add: pads the ranges and fixes the scales.
  void Fit();

  double T(double y) const {
    return symlog_ ? std::copysign(std::log10(1.0 + std::abs(y) / c_), y) : y;
  }
  double X(double x) const { return ox_ + (x - xr_.lo) * sx_; }
  double Y(double y) const { return oy_ + (yr_.hi - T(y)) * sy_; }
  const Range& xr() const { return xr_; }
  const Range& yr() const { return yr_; }
  double c() const { return c_; }
  bool symlog() const { return symlog_; }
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
std::string SvgStart(double w, double h, int font_size, const std::string& title);
// The same on the map page (kWidth x kHeight, 13 px).
std::string SvgStart(const std::string& title);

}  // namespace evasion::cli::svg

#endif  // EVASION_CLIENT_SVG_H_
