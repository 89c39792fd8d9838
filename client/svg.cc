// SPDX-License-Identifier: Apache-2.0
// client/svg.h: the render module's drawing primitives.
#include "client/svg.h"

#include <cstdio>
#include <cstdlib>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_replace.h"

namespace evasion::cli::svg {

std::string F(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f", v);
  return buffer;
}

std::string G(double v, int digits) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, v);
  return buffer;
}

std::string Roundtrip(double v) {
  for (int digits = 15; digits < 17; ++digits) {
    const std::string text = G(v, digits);
    if (std::strtod(text.c_str(), nullptr) == v) return text;
  }
  return G(v, 17);
}

std::string Escape(const std::string& text) {
  return absl::StrReplaceAll(text,
                             {{"&", "&amp;"}, {"<", "&lt;"}, {">", "&gt;"}, {"\"", "&quot;"}});
}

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

absl::Status Frame::Add(const v1::Point& p, const std::string& what) {
  if (!std::isfinite(p.x()) || !std::isfinite(p.y())) {
    return absl::OutOfRangeError(absl::StrCat("render: ", what, " is not finite"));
  }
  xr_.Add(p.x());
  yr_.Add(T(p.y()));
  return absl::OkStatus();
}

void Frame::Fit() {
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

std::string SvgStart(double w, double h, int font_size, const std::string& title) {
  return absl::StrCat("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n",
                      "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 ", F(w), " ", F(h),
                      "\" width=\"", F(w), "\" height=\"", F(h),
                      "\" font-family=\"Helvetica, Arial, sans-serif\" font-size=\"", font_size,
                      "\">\n", "<title>", title, "</title>\n", "<rect x=\"0\" y=\"0\" width=\"",
                      F(w), "\" height=\"", F(h), "\" fill=\"white\"/>\n");
}
std::string SvgStart(const std::string& title) { return SvgStart(kWidth, kHeight, 13, title); }

}  // namespace evasion::cli::svg
