// The paper's experiments and their rendering (evasion/experiments.h).
#include "evasion/experiments.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "Eigen/Core"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "evasion/model.h"
#include "evasion/strategy.h"
#include "evasion/tour.h"
#include "evasion/upper_bound.h"

namespace evasion {
namespace {

uint64_t SplitMix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// The generator of one (n, trial): independent of the range and of other trials.
std::mt19937_64 TrialRng(uint64_t seed, uint32_t n, uint32_t trial, uint64_t salt) {
  return std::mt19937_64(SplitMix64(SplitMix64(SplitMix64(seed ^ salt) + n) + trial));
}

// Portable uniform [0, 1) (std distributions are implementation-defined).
double Uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

uint64_t Below(std::mt19937_64& rng, uint64_t bound) { return rng() % bound; }

struct Instance {
  Point pursuer;
  std::vector<Point> evaders;
};

Instance RandomInstance(std::mt19937_64& rng, uint32_t n, double side) {
  Instance in;
  in.pursuer = {side * Uniform(rng), side * Uniform(rng)};
  in.evaders.resize(n);
  for (Point& p : in.evaders) p = {side * Uniform(rng), side * Uniform(rng)};
  return in;
}

// Exactly k of n evaders fast, chosen uniformly (partial Fisher-Yates).
std::vector<bool> RandomSubset(std::mt19937_64& rng, uint32_t n, uint32_t k) {
  std::vector<uint32_t> idx(n);
  for (uint32_t i = 0; i < n; ++i) idx[i] = i;
  std::vector<bool> fast(n, false);
  for (uint32_t i = 0; i < k; ++i) {
    const uint32_t j = i + static_cast<uint32_t>(Below(rng, n - i));
    std::swap(idx[i], idx[j]);
    fast[idx[i]] = true;
  }
  return fast;
}

Stat Summarise(const std::vector<double>& v) {
  Stat s;
  if (v.empty()) return s;
  const Eigen::Map<const Eigen::ArrayXd> a(v.data(), static_cast<Eigen::Index>(v.size()));
  s.mean = a.mean();
  // Sample standard deviation (n - 1), as the paper's "mean and standard deviation".
  s.sd = a.size() > 1 ? std::sqrt((a - s.mean).square().sum() / (a.size() - 1)) : 0.0;
  s.min = a.minCoeff();
  s.max = a.maxCoeff();
  return s;
}

std::vector<uint32_t> Ns(const ExperimentOptions& o) {
  std::vector<uint32_t> ns;
  for (uint64_t n = o.n_min; n <= o.n_max; n += o.n_step) ns.push_back(static_cast<uint32_t>(n));
  return ns;
}

bool SameTotal(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(b)); }

std::string Num(double v) { return absl::StrFormat("%.10g", v); }

}  // namespace

absl::Status ExperimentOptions::Validate() const {
  if (n_min < 1) return absl::InvalidArgumentError(absl::StrCat("n_min must be >= 1 (got ", n_min, ")"));
  if (n_max < n_min) {
    return absl::InvalidArgumentError(
        absl::StrCat("n_max must be >= n_min (got n_min=", n_min, ", n_max=", n_max, ")"));
  }
  if (n_step < 1) return absl::InvalidArgumentError(absl::StrCat("n_step must be >= 1 (got ", n_step, ")"));
  if (trials < 1) return absl::InvalidArgumentError(absl::StrCat("trials must be >= 1 (got ", trials, ")"));
  if (absl::Status s = ValidateSpeedRange(u_min, u_max); !s.ok()) return s;
  if (!std::isfinite(side) || !(side > 0.0)) {
    return absl::InvalidArgumentError(absl::StrCat("side must be finite and > 0 (got ", side, ")"));
  }
  if (!(delta > 0.0 && delta < 1.0)) {
    return absl::InvalidArgumentError(absl::StrCat("delta must be in (0, 1) (got ", delta, ")"));
  }
  if (!std::isfinite(delta_x)) {
    return absl::InvalidArgumentError(absl::StrCat("delta_x must be finite (got ", delta_x, ")"));
  }
  if (!std::isfinite(delta_y)) {
    return absl::InvalidArgumentError(absl::StrCat("delta_y must be finite (got ", delta_y, ")"));
  }
  if (!(kicks_per_point >= 0.0 && kicks_per_point <= 100.0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("kicks_per_point must be in [0, 100] (got ", kicks_per_point, ")"));
  }
  return absl::OkStatus();
}

absl::Status Shard::Validate() const {
  if (count < 1 || count > 1'000'000) {
    return absl::InvalidArgumentError(
        absl::StrCat("shard count must be in [1, 1000000] (got ", count, ")"));
  }
  if (index >= count) {
    return absl::InvalidArgumentError(absl::StrCat("shard index must be < the shard count ",
                                                   count, " (got ", index, ")"));
  }
  return absl::OkStatus();
}

namespace {

// Calls fn(n, trial) for the shard's trials in (n, trial) order; stops at the first error.
template <typename Fn>
absl::Status ForEachOwnedTrial(const ExperimentOptions& o, const Shard& shard,
                               const std::vector<uint32_t>& ns, Fn fn) {
  const std::size_t total = ns.size() * o.trials;
  std::size_t owned = 0;
  for (std::size_t k = 0; k < total; ++k) owned += shard.Owns(k);
  std::size_t done = 0;
  for (std::size_t i = 0; i < ns.size(); ++i) {
    for (uint32_t t = 0; t < o.trials; ++t) {
      if (!shard.Owns(i * o.trials + t)) continue;
      if (absl::Status s = fn(i, ns[i], t); !s.ok()) return s;
      if (o.progress) o.progress(++done, owned);
    }
  }
  return absl::OkStatus();
}

// Puts trials in (n, trial) order and checks that they are exactly the sweep's.
template <typename Trial>
absl::Status SortAndCheck(const ExperimentOptions& o, const std::vector<uint32_t>& ns,
                          std::vector<Trial>& trials) {
  std::sort(trials.begin(), trials.end(), [](const Trial& a, const Trial& b) {
    return a.n != b.n ? a.n < b.n : a.trial < b.trial;
  });
  std::size_t next = 0;
  for (uint32_t n : ns) {
    for (uint32_t t = 0; t < o.trials; ++t, ++next) {
      if (next >= trials.size() || trials[next].n != n || trials[next].trial != t) {
        const bool extra = next < trials.size() &&
                           (trials[next].n < n || (trials[next].n == n && trials[next].trial < t));
        const Trial& at = extra ? trials[next] : Trial{};
        return absl::InvalidArgumentError(
            extra ? absl::StrCat("trial (n=", at.n, ", trial ", at.trial,
                                 ") is repeated or outside the sweep")
                  : absl::StrCat("trial (n=", n, ", trial ", t, ") is missing"));
      }
    }
  }
  if (next != trials.size()) {
    return absl::InvalidArgumentError(absl::StrCat("trial (n=", trials[next].n, ", trial ",
                                                   trials[next].trial,
                                                   ") is outside the sweep"));
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<std::vector<SimsTrial>> RunSimsTrials(const ExperimentOptions& o,
                                                     const Shard& shard) {
  if (absl::Status s = o.Validate(); !s.ok()) return s;
  if (absl::Status s = shard.Validate(); !s.ok()) return s;
  std::vector<SimsTrial> out;
  const absl::Status status =
      ForEachOwnedTrial(o, shard, Ns(o), [&](std::size_t, uint32_t n, uint32_t t) {
        std::mt19937_64 rng = TrialRng(o.seed, n, t, 0x53494D53);  // "SIMS"
        const Instance in = RandomInstance(rng, n, o.side);
        Scenario sc;
        sc.pursuer = in.pursuer;
        sc.evaders = in.evaders;
        sc.u_min = o.u_min;
        sc.u_max = o.u_max;
        StrategyOptions so;
        so.delta = o.delta;
        so.seed = rng();
        so.interrupt = o.interrupt;
        so.max_sampling_work = ~uint64_t{0} >> 1;
        SimsTrial trial;
        trial.n = n;
        trial.trial = t;
        double* totals[4] = {&trial.seq_grec, &trial.random_sampling, &trial.greedy,
                             &trial.exact};
        const Algorithm algs[4] = {Algorithm::kSeqGreC, Algorithm::kRandomSampling,
                                   Algorithm::kGreedy, Algorithm::kExact};
        for (int a = 0; a < 4; ++a) {
          so.algorithm = algs[a];
          absl::StatusOr<StrategyResult> r = ComputeStrategy(sc, so);
          if (!r.ok()) {
            return absl::Status(r.status().code(),
                                absl::StrCat("n=", n, " trial ", t, " ", AlgorithmName(algs[a]),
                                             ": ", r.status().message()));
          }
          *totals[a] = r->schedule.total_time;
          if (a == 1) trial.samples = r->samples;
        }
        out.push_back(trial);
        return absl::OkStatus();
      });
  if (!status.ok()) return status;
  return out;
}

absl::StatusOr<std::vector<SimsRow>> SummariseSims(const ExperimentOptions& o,
                                                   std::vector<SimsTrial> trials) {
  if (absl::Status s = o.Validate(); !s.ok()) return s;
  const std::vector<uint32_t> ns = Ns(o);
  if (absl::Status s = SortAndCheck(o, ns, trials); !s.ok()) return s;
  std::vector<SimsRow> rows;
  auto it = trials.begin();
  for (uint32_t n : ns) {
    SimsRow row;
    row.n = n;
    std::vector<double> seq, rs, greedy, exact;
    for (uint32_t t = 0; t < o.trials; ++t, ++it) {
      seq.push_back(it->seq_grec);
      rs.push_back(it->random_sampling);
      greedy.push_back(it->greedy);
      exact.push_back(it->exact);
      row.seq_grec_optimal += SameTotal(it->seq_grec, it->exact);
      row.random_sampling_optimal += SameTotal(it->random_sampling, it->exact);
      row.greedy_optimal += SameTotal(it->greedy, it->exact);
      row.samples = it->samples;
    }
    row.seq_grec = Summarise(seq);
    row.random_sampling = Summarise(rs);
    row.greedy = Summarise(greedy);
    row.exact = Summarise(exact);
    rows.push_back(row);
  }
  return rows;
}

absl::StatusOr<std::vector<SimsRow>> RunSimsExperiment(const ExperimentOptions& o) {
  absl::StatusOr<std::vector<SimsTrial>> trials = RunSimsTrials(o, Shard{});
  if (!trials.ok()) return trials.status();
  return SummariseSims(o, *std::move(trials));
}

namespace {

absl::Status ValidateUpperBound(const ExperimentOptions& o) {
  if (absl::Status s = o.Validate(); !s.ok()) return s;
  if (o.n_min < 2) {
    return absl::InvalidArgumentError(
        absl::StrCat("n_min must be >= 2 for the upper bound (got ", o.n_min, ")"));
  }
  return absl::OkStatus();
}

absl::StatusOr<UpperBoundResult> BoundFor(const ExperimentOptions& o, uint32_t n) {
  UpperBoundParams p;
  p.n = n;
  p.u_min = o.u_min;
  p.u_max = o.u_max;
  p.area_max = p.area_min = o.side * o.side;
  p.delta_x = o.delta_x;
  p.delta_y = o.delta_y;
  return ComputeUpperBound(p, std::nullopt, false, o.interrupt);
}

}  // namespace

absl::StatusOr<std::vector<UpperBoundTrial>> RunUpperBoundTrials(const ExperimentOptions& o,
                                                                 const Shard& shard) {
  if (absl::Status s = ValidateUpperBound(o); !s.ok()) return s;
  if (absl::Status s = shard.Validate(); !s.ok()) return s;
  TourOptions tour;
  tour.kicks_per_point = o.kicks_per_point;
  tour.interrupt = o.interrupt;
  std::vector<UpperBoundTrial> out;
  uint32_t bound_n = 0;  // the n whose bound is in `bound`
  UpperBoundResult bound;
  const absl::Status status =
      ForEachOwnedTrial(o, shard, Ns(o), [&](std::size_t, uint32_t n, uint32_t t) {
        if (bound_n != n) {
          absl::StatusOr<UpperBoundResult> b = BoundFor(o, n);
          if (!b.ok()) return b.status();
          bound = *std::move(b);
          bound_n = n;
        }
        std::mt19937_64 rng = TrialRng(o.seed, n, t, 0x55424E44);  // "UBND"
        const Instance in = RandomInstance(rng, n, o.side);
        UpperBoundTrial trial;
        trial.n = n;
        trial.trial = t;
        trial.n_max_random = static_cast<uint32_t>(Below(rng, uint64_t{n} + 1));
        const uint32_t ks[3] = {trial.n_max_random, bound.at_star.n_max, bound.at_argmax.n_max};
        double* out_time[3] = {&trial.random_nmax, &trial.at_star, &trial.at_argmax};
        for (int c = 0; c < 3; ++c) {
          const std::vector<bool> fast = RandomSubset(rng, n, ks[c]);
          tour.seed = rng();
          absl::StatusOr<CaptureTourResult> r =
              ComputeCaptureTour(in.pursuer, in.evaders, fast, o.u_min, o.u_max, tour);
          if (!r.ok()) return r.status();
          *out_time[c] = r->simulated.total_time;
          trial.max_rel_sim_gap = std::max(
              trial.max_rel_sim_gap,
              std::abs(r->total_time - r->simulated.total_time) / r->simulated.total_time);
        }
        out.push_back(trial);
        return absl::OkStatus();
      });
  if (!status.ok()) return status;
  return out;
}

absl::StatusOr<std::vector<UpperBoundRow>> SummariseUpperBound(
    const ExperimentOptions& o, std::vector<UpperBoundTrial> trials) {
  if (absl::Status s = ValidateUpperBound(o); !s.ok()) return s;
  const std::vector<uint32_t> ns = Ns(o);
  if (absl::Status s = SortAndCheck(o, ns, trials); !s.ok()) return s;
  std::vector<UpperBoundRow> rows;
  auto it = trials.begin();
  for (uint32_t n : ns) {
    absl::StatusOr<UpperBoundResult> bound = BoundFor(o, n);
    if (!bound.ok()) return bound.status();
    UpperBoundRow row;
    row.n = n;
    row.n_max_star = bound->at_star.n_max;
    row.bound_star = bound->at_star.total;
    row.n_max_argmax = bound->at_argmax.n_max;
    row.bound_argmax = bound->at_argmax.total;
    std::vector<double> rnd, star, argmax;
    double sum_nmax = 0.0;
    for (uint32_t t = 0; t < o.trials; ++t, ++it) {
      sum_nmax += it->n_max_random;
      rnd.push_back(it->random_nmax);
      star.push_back(it->at_star);
      argmax.push_back(it->at_argmax);
      row.max_rel_sim_gap = std::max(row.max_rel_sim_gap, it->max_rel_sim_gap);
    }
    row.random_nmax = Summarise(rnd);
    row.mean_nmax = sum_nmax / o.trials;
    row.at_star = Summarise(star);
    row.at_argmax = Summarise(argmax);
    rows.push_back(row);
  }
  return rows;
}

absl::StatusOr<std::vector<UpperBoundRow>> RunUpperBoundExperiment(const ExperimentOptions& o) {
  absl::StatusOr<std::vector<UpperBoundTrial>> trials = RunUpperBoundTrials(o, Shard{});
  if (!trials.ok()) return trials.status();
  return SummariseUpperBound(o, *std::move(trials));
}

std::string SimsCsv(const std::vector<SimsRow>& rows) {
  std::string out =
      "n,trials_seq_grec_optimal,trials_random_sampling_optimal,trials_greedy_optimal,"
      "samples,seq_grec_mean,seq_grec_sd,random_sampling_mean,random_sampling_sd,greedy_mean,"
      "greedy_sd,exact_mean,exact_sd\n";
  for (const SimsRow& r : rows) {
    absl::StrAppend(&out, r.n, ",", r.seq_grec_optimal, ",", r.random_sampling_optimal, ",",
                    r.greedy_optimal, ",", r.samples, ",", Num(r.seq_grec.mean), ",",
                    Num(r.seq_grec.sd), ",", Num(r.random_sampling.mean), ",",
                    Num(r.random_sampling.sd), ",", Num(r.greedy.mean), ",", Num(r.greedy.sd),
                    ",", Num(r.exact.mean), ",", Num(r.exact.sd), "\n");
  }
  return out;
}

std::string UpperBoundCsv(const std::vector<UpperBoundRow>& rows) {
  std::string out =
      "n,mean_random_nmax,random_mean,random_sd,star_tour_mean,star_tour_sd,argmax_tour_mean,"
      "argmax_tour_sd,n_max_star,bound_star,n_max_argmax,bound_argmax,max_rel_sim_gap\n";
  for (const UpperBoundRow& r : rows) {
    absl::StrAppend(&out, r.n, ",", Num(r.mean_nmax), ",", Num(r.random_nmax.mean), ",",
                    Num(r.random_nmax.sd), ",", Num(r.at_star.mean), ",", Num(r.at_star.sd),
                    ",", Num(r.at_argmax.mean), ",", Num(r.at_argmax.sd), ",", r.n_max_star,
                    ",", Num(r.bound_star), ",", r.n_max_argmax, ",", Num(r.bound_argmax), ",",
                    absl::StrFormat("%.3g", r.max_rel_sim_gap), "\n");
  }
  return out;
}

namespace {

std::string Escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else out += c;
  }
  return out;
}

// 1-2-5 ticks covering [lo, hi].
std::vector<double> Ticks(double lo, double hi) {
  const double span = hi - lo;
  double step = std::pow(10.0, std::floor(std::log10(span / 5)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (span / (step * m) <= 7) {
      step *= m;
      break;
    }
  }
  std::vector<double> t;
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * span; v += step) t.push_back(v);
  return t;
}

}  // namespace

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
  absl::StrAppendFormat(&svg, "<text x=\"%.0f\" y=\"22\" font-size=\"15\" text-anchor=\"middle\">%s</text>\n",
                        (L + W - R) / 2, Escape(plot.title));
  for (double t : Ticks(xlo, xhi)) {
    absl::StrAppendFormat(&svg,
                          "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#ddd\"/>"
                          "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">%g</text>\n",
                          X(t), T, X(t), H - B, X(t), H - B + 16, t);
  }
  for (double t : Ticks(ylo, yhi)) {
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
        const double lo = plot.log_y ? std::max(s.y[i] - s.err[i], s.y[i] * 1e-3) : s.y[i] - s.err[i];
        absl::StrAppendFormat(&svg,
                              "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\"/>\n",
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
  PlotSeries seq = MakeSeries("SEQ_GREC", "#1f77b4"),
             rs = MakeSeries("RANDOM_SAMPLING", "#ff7f0e"), gr = MakeSeries("GREEDY", "#2ca02c"),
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

}  // namespace evasion

namespace evasion {

Plot SimsRatioPlot(const std::vector<SimsRow>& rows, const ExperimentOptions& o) {
  Plot plot;
  plot.title = absl::StrFormat("Mean total time / EXACT's mean, %u trials, u in [%g, %g]",
                               o.trials, o.u_min, o.u_max);
  plot.x_label = "number of evaders n";
  plot.y_label = "fraction of the optimum";
  PlotSeries seq = MakeSeries("SEQ_GREC", "#1f77b4"),
             rs = MakeSeries("RANDOM_SAMPLING", "#ff7f0e"), gr = MakeSeries("GREEDY", "#2ca02c");
  for (const SimsRow& r : rows) {
    for (PlotSeries* s : {&seq, &rs, &gr}) s->x.push_back(r.n);
    seq.y.push_back(r.seq_grec.mean / r.exact.mean);
    rs.y.push_back(r.random_sampling.mean / r.exact.mean);
    gr.y.push_back(r.greedy.mean / r.exact.mean);
  }
  plot.series = {seq, rs, gr};
  return plot;
}

}  // namespace evasion
