// SPDX-License-Identifier: Apache-2.0
#include "evasion/closed_form.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "internal/enum_names.h"

namespace evasion::paper {
namespace {

double Dx(Point a, Point b) { return std::abs(a.x - b.x); }

// Tracks the smallest distance of any deciding inequality from equality.
class Slack {
 public:
  void Add(double lhs, double rhs) { value_ = std::min(value_, std::abs(lhs - rhs)); }
  double value() const { return value_; }

 private:
  double value_ = std::numeric_limits<double>::infinity();
};

// Shared body of the n-evader lemma with the errata fixes selectable.
CooperationCheck KEvaderCooperation(const PairPrefix& prefix, Point e_km1, Point e_k, double u_min,
                                    double u_max, bool fix_sign, bool fix_sum) {
  const double v = V(u_min, u_max);
  const double u = U(u_min, u_max);
  const double s_prev = prefix.elapsed;  // Σ_{i=1}^{k-2} T_i^{i-1}
  const double y_km2 = prefix.prev.y;
  const double y_km1 = e_km1.y;
  const double y_k = e_k.y;
  const double dx1 = Dx(prefix.prev, e_km1);  // Δx_{k-1}^{k-2}
  const double dx2 = Dx(e_km1, e_k);          // Δx_k^{k-1} (= Δx_{k-1}^k)

  // Greedy E_{k-1} (Lemma "Evader k's greedy strategy") and the sums of stage times.
  const double g_km1 = KEvaderGreedySpeed(prefix.prev, e_km1, prefix.v_prev, s_prev, u_min, u_max);
  const double s_km1 = s_prev + InterceptTimeEk(prefix.prev, e_km1, prefix.v_prev, g_km1, s_prev);
  const double g_k = KEvaderGreedySpeed(e_km1, e_k, g_km1, s_km1, u_min, u_max);
  const double s_k = s_km1 + InterceptTimeEk(e_km1, e_k, g_km1, g_k, s_km1);
  const double sum = fix_sum ? s_km1 : s_k;

  const double lo1 = y_km2 + (prefix.v_prev - v) * s_prev - dx1 * v;
  const double hi1 = y_km2 + (prefix.v_prev - u_min) * s_prev - dx1 * u_min;
  const double lo2 = y_km2 + (prefix.v_prev - u_max) * s_prev - dx1 * u_max;
  const double hi2 = lo1;
  Slack slack;
  slack.Add(y_km1, lo1);
  slack.Add(y_km1, hi1);
  slack.Add(y_km1, lo2);

  CooperationCheck out;
  if (lo1 <= y_km1 && y_km1 <= hi1) {
    const double lhs = fix_sign ? y_k - y_km1 : y_km1 - y_k;
    const double rhs = -dx2 * v + (g_km1 - v) * sum +
                       u * (u_min * dx1 + (y_km1 - y_km2) - (prefix.v_prev - u_min) * s_prev);
    slack.Add(lhs, rhs);
    if (lhs > rhs) {
      out.decision = Cooperation::kCase1;
      out.slack = slack.value();
      return out;
    }
  }
  if (lo2 <= y_km1 && y_km1 <= hi2) {
    const double lhs = y_k - y_km1;
    const double rhs = -dx2 * v + (g_km1 - v) * sum +
                       u * (u_max * dx1 + (y_km1 - y_km2) - (prefix.v_prev - u_max) * s_prev);
    slack.Add(lhs, rhs);
    // Printed: "<"; the two-evader lemma (k = 2) has "<="; they differ only at equality.
    if (fix_sign && fix_sum ? lhs <= rhs : lhs < rhs) out.decision = Cooperation::kCase2;
  }
  out.slack = slack.value();
  return out;
}

}  // namespace

double V(double u_min, double u_max) { return (u_min + u_max) / (2.0 + u_min - u_max); }
double U(double u_min, double u_max) { return 2.0 / (2.0 + u_min - u_max); }

double InterceptTimeE1(Point pursuer, Point e1, double v) {
  const double dx = Dx(pursuer, e1);
  if (dx > (pursuer.y - e1.y) / v) return (dx + e1.y - pursuer.y) / (1.0 - v);
  return (dx + pursuer.y - e1.y) / (1.0 + v);
}

bool TwoEvaderCondition(Point e1, Point e2, double v1, double v2, double t1) {
  return Dx(e1, e2) > (e1.y - e2.y + (v1 - v2) * t1) / v2;
}

double InterceptTimeE2(Point e1, Point e2, double v1, double v2, double t1) {
  const double dx = Dx(e1, e2);
  if (TwoEvaderCondition(e1, e2, v1, v2, t1)) {
    return (dx + e2.y - e1.y + (v2 - v1) * t1) / (1.0 - v2);
  }
  return (dx + e1.y - e2.y + (v1 - v2) * t1) / (1.0 + v2);
}

bool KEvaderCondition(Point e_prev, Point e_k, double v_prev, double v_k, double elapsed) {
  // Δy_k^{k-1} = y_{k-1} - y_k.
  return Dx(e_prev, e_k) > (e_prev.y - e_k.y + (v_prev - v_k) * elapsed) / v_k;
}

double InterceptTimeEk(Point e_prev, Point e_k, double v_prev, double v_k, double elapsed) {
  const double dx = Dx(e_prev, e_k);
  if (KEvaderCondition(e_prev, e_k, v_prev, v_k, elapsed)) {
    return (dx + (e_k.y - e_prev.y) + (v_k - v_prev) * elapsed) / (1.0 - v_k);
  }
  return (dx + (e_prev.y - e_k.y) + (v_prev - v_k) * elapsed) / (1.0 + v_k);
}

double SingleEvaderThreshold(Point pursuer, Point e1, double u_min, double u_max) {
  return pursuer.y - Dx(pursuer, e1) * V(u_min, u_max);
}

double SingleEvaderOptimalSpeed(Point pursuer, Point e1, double u_min, double u_max) {
  return e1.y < SingleEvaderThreshold(pursuer, e1, u_min, u_max) ? u_min : u_max;
}

double E2GreedyThreshold(Point e1, Point e2, double v1g, double t1, double u_min, double u_max) {
  const double v = V(u_min, u_max);
  return e1.y - Dx(e1, e2) * v + (v1g - v) * t1;
}

double E2GreedySpeed(Point e1, Point e2, double v1g, double t1, double u_min, double u_max) {
  return e2.y >= E2GreedyThreshold(e1, e2, v1g, t1, u_min, u_max) ? u_max : u_min;
}

double KEvaderGreedyThreshold(Point e_prev, Point e_k, double v_prev, double elapsed, double u_min,
                              double u_max) {
  const double v = V(u_min, u_max);
  return e_prev.y - Dx(e_prev, e_k) * v + (v_prev - v) * elapsed;
}

double KEvaderGreedySpeed(Point e_prev, Point e_k, double v_prev, double elapsed, double u_min,
                          double u_max) {
  return e_k.y >= KEvaderGreedyThreshold(e_prev, e_k, v_prev, elapsed, u_min, u_max) ? u_max
                                                                                     : u_min;
}

const char* CooperationName(Cooperation c) {
  static constexpr internal::EnumName<Cooperation> kNames[] = {
      {Cooperation::kNone, "none"},
      {Cooperation::kCase1, "case1(u_min,u_max)"},
      {Cooperation::kCase2, "case2(u_max,u_min)"},
  };
  return internal::NameOf(kNames, c, "unknown");
}

std::pair<double, double> CooperativeSpeeds(Cooperation c, double u_min, double u_max) {
  return c == Cooperation::kCase1 ? std::pair{u_min, u_max} : std::pair{u_max, u_min};
}

CooperationCheck TwoEvaderCooperation(Point pursuer, Point e1, Point e2, double u_min,
                                      double u_max) {
  const double v = V(u_min, u_max);
  const double d = 2.0 + u_min - u_max;
  const double dx1 = Dx(pursuer, e1);
  const double big_y = pursuer.y;
  const double v1g = SingleEvaderOptimalSpeed(pursuer, e1, u_min, u_max);
  const double t1 = InterceptTimeE1(pursuer, e1, v1g);
  const double y2_greedy = E2GreedyThreshold(e1, e2, v1g, t1, u_min, u_max);

  Slack slack;
  slack.Add(e1.y, big_y - dx1 * v);
  slack.Add(e1.y, big_y - dx1 * u_min);
  slack.Add(e1.y, big_y - dx1 * u_max);
  CooperationCheck out;
  if (big_y - dx1 * v <= e1.y && e1.y <= big_y - dx1 * u_min) {
    const double rhs = y2_greedy + 2.0 * (u_min * dx1 + e1.y - big_y) / d;  // eq. 2_coop_MD
    slack.Add(e2.y, rhs);
    if (e2.y > rhs) {
      out.decision = Cooperation::kCase1;
      out.slack = slack.value();
      return out;
    }
  }
  if (big_y - dx1 * u_max <= e1.y && e1.y <= big_y - dx1 * v) {
    const double rhs = y2_greedy + 2.0 * (u_max * dx1 + e1.y - big_y) / d;  // eq. 2_coop_MD_2
    slack.Add(e2.y, rhs);
    if (e2.y <= rhs) out.decision = Cooperation::kCase2;
  }
  out.slack = slack.value();
  return out;
}

CooperationCheck KEvaderCooperationPrinted(const PairPrefix& prefix, Point e_km1, Point e_k,
                                           double u_min, double u_max) {
  return KEvaderCooperation(prefix, e_km1, e_k, u_min, u_max, false, false);
}

CooperationCheck KEvaderCooperationCorrected(const PairPrefix& prefix, Point e_km1, Point e_k,
                                             double u_min, double u_max) {
  return KEvaderCooperation(prefix, e_km1, e_k, u_min, u_max, true, true);
}

CooperationCheck KEvaderCooperationVariant(const PairPrefix& prefix, Point e_km1, Point e_k,
                                           double u_min, double u_max, bool fix_sign,
                                           bool fix_sum) {
  return KEvaderCooperation(prefix, e_km1, e_k, u_min, u_max, fix_sign, fix_sum);
}

}  // namespace evasion::paper
