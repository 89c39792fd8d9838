// SPDX-License-Identifier: Apache-2.0
// The paper's closed-form results for Manhattan pursuit, transcribed literally (Sec. III):
// the intercept-time lemmas for E_1, E_2 and E_k, the greedy thresholds (Theorem "Single
// evader optimal strategy", Lemmas "E_2's greedy strategy" and "Evader k's greedy
// strategy") and the cooperation conditions (Lemma "Conditions on cooperation", Theorem
// "Optimal cooperative strategy for E_1", Lemma "Cooperation conditions for E_k-1").
// Where a printed formula disagrees with exact evaluation there is a `...Printed` and a
// `...Corrected` variant; docs/paper-notes.md has the errata and the measurements.
// Pure functions, no state; thread-safe. These are reference formulas for tests and
// documentation: the strategies in strategy.h decide by exact evaluation instead.
#ifndef EVASION_CLOSED_FORM_H_
#define EVASION_CLOSED_FORM_H_

#include <utility>

#include "evasion/model.h"

namespace evasion::paper {

// V := (u_min + u_max) / (2 + u_min - u_max). u_min < V < u_max; an evader "moving at V"
// is the one for which both extreme speeds give the same stage time.
double V(double u_min, double u_max);
// U := 2 / (2 + u_min - u_max) (before Lemma "Cooperation conditions for E_k-1").
double U(double u_min, double u_max);

// --- Intercept times ------------------------------------------------------------------

// Lemma "Time to intercept a single evader": T_1^0(v), pursuer starting at (X, Y) at t=0.
double InterceptTimeE1(Point pursuer, Point e1, double v);

// Condition (eq:2evader-condition): Δx_2^1 > (y_1 - y_2 + (v_1 - v_2) T_1^0(v_1)) / v_2.
bool TwoEvaderCondition(Point e1, Point e2, double v1, double v2, double t1);
// Lemma "Time to intercept E_2": T_2^1(v_1, v_2); t1 is T_1^0(v_1).
double InterceptTimeE2(Point e1, Point e2, double v1, double v2, double t1);

// Condition (eq:greed_n): Δx_k^{k-1} > (Δy_k^{k-1} + (v_{k-1} - v_k) S) / v_k, with
// Δy_j^i := y_i - y_j and S = Σ_{i=1}^{k-1} T_i^{i-1} (the capture time of E_{k-1}).
bool KEvaderCondition(Point e_prev, Point e_k, double v_prev, double v_k, double elapsed);
// Lemma "Time to intercept E_k": T_k^{k-1}. `e_prev`, `v_prev` are E_{k-1}'s start and
// speed and `elapsed` = Σ_{i=1}^{k-1} T_i^{i-1}. With e_prev = (X, Y), v_prev = 0 and
// elapsed = 0 it is the single-evader lemma.
double InterceptTimeEk(Point e_prev, Point e_k, double v_prev, double v_k, double elapsed);

// --- Greedy speeds (ties go to u_max, as printed: "otherwise" / ">=") ---------------------

// Theorem "Single evader optimal strategy": y' = Y - Δx_1^0 V.
double SingleEvaderThreshold(Point pursuer, Point e1, double u_min, double u_max);
// u_min if y_1 < y', else u_max.
double SingleEvaderOptimalSpeed(Point pursuer, Point e1, double u_min, double u_max);

// Lemma "E_2's greedy strategy": y_2' = y_1 - Δx_2^1 V + (v_1g - V) T_1^0(v_1g).
double E2GreedyThreshold(Point e1, Point e2, double v1g, double t1, double u_min, double u_max);
// u_max if y_2 >= y_2', else u_min.
double E2GreedySpeed(Point e1, Point e2, double v1g, double t1, double u_min, double u_max);

// Lemma "Evader k's greedy strategy": y_k' = y_{k-1} - Δx_k^{k-1} V + (v_{k-1} - V) S,
// S = Σ_{i=1}^{k-1} T_i^{i-1}. The lemma states it for a greedy prefix; the formula (and
// this function) holds for any prefix speeds, since only E_{k-1}'s capture point matters.
double KEvaderGreedyThreshold(Point e_prev, Point e_k, double v_prev, double elapsed, double u_min,
                              double u_max);
double KEvaderGreedySpeed(Point e_prev, Point e_k, double v_prev, double elapsed, double u_min,
                          double u_max);

// --- Cooperation conditions -------------------------------------------------------------

enum class Cooperation {
  kNone,   // both evaders move greedily
  kCase1,  // (v_{k-1}, v_k) = (u_min, u_max): E_{k-1} is caught below, E_k above
  kCase2,  // (v_{k-1}, v_k) = (u_max, u_min): E_k is caught below E_{k-1}
};
const char* CooperationName(Cooperation c);

struct CooperationCheck {
  Cooperation decision = Cooperation::kNone;
  // Smallest |lhs - rhs| over the inequalities that decided (region bounds and the
  // cooperation inequality). Near 0 the case is on a boundary where rounding decides.
  double slack = 0.0;
};

// Theorem "Optimal cooperative strategy for E_1" / "Cooperative strategy for E_k-1":
// the first member moves at u_min in case 1 and u_max in case 2; the second member's
// speed (u_max in case 1, u_min in case 2) is the one the lemmas' proofs assume.
// REQUIRES: c != kNone.
std::pair<double, double> CooperativeSpeeds(Cooperation c, double u_min, double u_max);

// Lemma "Conditions on cooperation" (two evaders), as printed: case 1 if
//   Y - Δx_1^0 V <= y_1 <= Y - Δx_1^0 u_min and (eq:2_coop_MD)
//   y_2 > y_1 - Δx_2^1 V + (v_1g - V) T_1^0(v_1g) + 2(u_min Δx_1^0 + y_1 - Y)/(2+u_min-u_max),
// case 2 if Y - Δx_1^0 u_max <= y_1 <= Y - Δx_1^0 V and (eq:2_coop_MD_2)
//   y_2 <= y_1 - Δx_2^1 V + (v_1g - V) T_1^0(v_1g) + 2(u_max Δx_1^0 + y_1 - Y)/(2+u_min-u_max).
// Case 1 is checked first (the regions share the point y_1 = Y - Δx_1^0 V).
// Exact evaluation agrees with it (docs/paper-notes.md), so there is no corrected variant.
CooperationCheck TwoEvaderCooperation(Point pursuer, Point e1, Point e2, double u_min,
                                      double u_max);

// The situation before the pair (E_{k-1}, E_k): E_{k-2} has just been captured.
struct PairPrefix {
  Point prev;            // (x_{k-2}, y_{k-2}); the pursuer start (X, Y) when k = 2
  double v_prev = 0.0;   // v_{(k-2)a}^*, E_{k-2}'s speed as assigned; 0 when k = 2
  double elapsed = 0.0;  // Σ_{i=1}^{k-2} T_i^{i-1}, E_{k-2}'s capture time; 0 when k = 2
};

// Lemma "Cooperation conditions for E_k-1", as printed, reading Σ_{i=1}^{k} T_i^{i-1}
// with E_{k-1} and E_k at their greedy speeds and Δy_j^i = y_i - y_j:
// case 1 if y_{k-2} + (v_(k-2)a - V) S' - Δx_{k-1}^{k-2} V <= y_{k-1}
//             <= y_{k-2} + (v_(k-2)a - u_min) S' - Δx_{k-1}^{k-2} u_min   and (eq:n_coop_MD)
//   Δy_k^{k-1} > -Δx_{k-1}^k V + (v_(k-1)g - V) Σ_{i=1}^{k} T
//                + U(u_min Δx_{k-1}^{k-2} + Δy_{k-2}^{k-1} - (v_(k-2)a - u_min) S'),
// case 2 with u_max in the region's lower bound and (eq:n_coop_MD_2)
//   Δy_{k-1}^k < -Δx_k^{k-1} V + (v_(k-1)g - V) Σ_{i=1}^{k} T
//                + U(u_max Δx_{k-1}^{k-2} + Δy_{k-2}^{k-1} - (v_(k-2)a - u_max) S'),
// where S' = Σ_{i=1}^{k-2} T_i^{i-1}.
CooperationCheck KEvaderCooperationPrinted(const PairPrefix& prefix, Point e_km1, Point e_k,
                                           double u_min, double u_max);
// The same with the two errata fixed: eq. (n_coop_MD) has Δy_{k-1}^k = y_k - y_{k-1} on
// the left (printed: Δy_k^{k-1}, the opposite sign), and both equations sum to k-1
// (Σ_{i=1}^{k-1} T, E_{k-1}'s greedy capture time; printed: to k). For k = 2 it reduces
// to TwoEvaderCooperation.
CooperationCheck KEvaderCooperationCorrected(const PairPrefix& prefix, Point e_km1, Point e_k,
                                             double u_min, double u_max);

// For the errata analysis: the lemma with each fix applied separately. (false, false) is
// KEvaderCooperationPrinted, (true, true) KEvaderCooperationCorrected.
CooperationCheck KEvaderCooperationVariant(const PairPrefix& prefix, Point e_km1, Point e_k,
                                           double u_min, double u_max, bool fix_sign, bool fix_sum);

}  // namespace evasion::paper

#endif  // EVASION_CLOSED_FORM_H_
