// SPDX-License-Identifier: Apache-2.0
// The paper's experiments (evasion/experiments.h); their CSV/SVG output is the CLI's
// (client/render.h).
#include "evasion/experiments.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "Eigen/Core"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "evasion/checks.h"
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

}  // namespace

absl::Status ExperimentOptions::Validate() const {
  EVASION_RETURN_IF_ERROR(RequireAtLeast("n_min", n_min, 1));
  if (n_max < n_min) {
    return absl::InvalidArgumentError(
        absl::StrCat("n_max must be >= n_min (got n_min=", n_min, ", n_max=", n_max, ")"));
  }
  EVASION_RETURN_IF_ERROR(RequireAtLeast("n_step", n_step, 1));
  EVASION_RETURN_IF_ERROR(RequireAtLeast("trials", trials, 1));
  EVASION_RETURN_IF_ERROR(ValidateSpeedRange(u_min, u_max));
  EVASION_RETURN_IF_ERROR(RequireFiniteAndGreater("side", side, 0));
  EVASION_RETURN_IF_ERROR(RequireInOpenRange("delta", delta, 0, 1));
  EVASION_RETURN_IF_ERROR(RequireFinite("delta_x", delta_x));
  EVASION_RETURN_IF_ERROR(RequireFinite("delta_y", delta_y));
  for (auto [name, value] :
       {std::pair<const char*, double>{"area_max", area_max}, {"area_min", area_min}}) {
    if (!std::isfinite(value) || value < 0.0) {
      return absl::InvalidArgumentError(
          absl::StrCat(name, " must be finite and >= 0 (0: side^2) (got ", value, ")"));
    }
  }
  EVASION_RETURN_IF_ERROR(RequireAtLeast("seq_grec_max_passes", seq_grec_max_passes, 1));
  return RequireInRange("kicks_per_point", kicks_per_point, 0.0, 100.0);
}

absl::Status Shard::Validate() const {
  if (count < 1 || count > 1'000'000) {
    return absl::InvalidArgumentError(
        absl::StrCat("shard count must be in [1, 1000000] (got ", count, ")"));
  }
  if (index >= count) {
    return absl::InvalidArgumentError(
        absl::StrCat("shard index must be < the shard count ", count, " (got ", index, ")"));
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
      EVASION_RETURN_IF_ERROR(fn(i, ns[i], t));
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
                                                   trials[next].trial, ") is outside the sweep"));
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<std::vector<SimsTrial>> RunSimsTrials(const ExperimentOptions& o,
                                                     const Shard& shard) {
  EVASION_RETURN_IF_ERROR(o.Validate());
  EVASION_RETURN_IF_ERROR(shard.Validate());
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
        so.pursuit = o.pursuit;
        so.seq_grec_max_passes = o.seq_grec_max_passes;
        so.seed = rng();
        so.interrupt = o.interrupt;
        so.max_sampling_work = ~uint64_t{0} >> 1;
        SimsTrial trial;
        trial.n = n;
        trial.trial = t;
        double* totals[4] = {&trial.seq_grec, &trial.random_sampling, &trial.greedy, &trial.exact};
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
  EVASION_RETURN_IF_ERROR(o.Validate());
  const std::vector<uint32_t> ns = Ns(o);
  EVASION_RETURN_IF_ERROR(SortAndCheck(o, ns, trials));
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
  EVASION_RETURN_IF_ERROR(o.Validate());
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
  p.area_max = o.AreaMax();
  p.area_min = o.AreaMin();
  p.delta_x = o.delta_x;
  p.delta_y = o.delta_y;
  return ComputeUpperBound(p, std::nullopt, false, o.interrupt);
}

double BoxArea(const std::vector<Point>& pts) {
  if (pts.empty()) return 0.0;
  double x0 = pts[0].x, x1 = x0, y0 = pts[0].y, y1 = y0;
  for (const Point& q : pts) {
    x0 = std::min(x0, q.x);
    x1 = std::max(x1, q.x);
    y0 = std::min(y0, q.y);
    y1 = std::max(y1, q.y);
  }
  return (x1 - x0) * (y1 - y0);
}

// The theorem with the trial's own areas and offsets (UpperBoundTrial::instance_bound).
double InstanceBound(const ExperimentOptions& o, const Instance& in, const std::vector<bool>& fast,
                     const CaptureTourResult& tour) {
  const uint32_t n = static_cast<uint32_t>(in.evaders.size());
  std::vector<Point> fast_pts, slow_pts;
  for (uint32_t i = 0; i < n; ++i) (fast[i] ? fast_pts : slow_pts).push_back(in.evaders[i]);
  UpperBoundParams p;
  p.n = n;
  p.u_min = o.u_min;
  p.u_max = o.u_max;
  p.area_max = std::max(BoxArea(fast_pts), std::numeric_limits<double>::min());
  p.area_min = std::max(BoxArea(slow_pts), std::numeric_limits<double>::min());
  const std::size_t k = tour.n_fast;
  if (k < n) {
    const Point from = k == 0 ? in.pursuer : in.evaders[tour.order[k - 1]];
    const Point to = in.evaders[tour.order[k]];
    p.delta_x = to.x - from.x;
    p.delta_y = to.y - from.y;
  }
  return EvaluateUpperBound(p, static_cast<uint32_t>(k)).total;
}

}  // namespace

absl::StatusOr<std::vector<UpperBoundTrial>> RunUpperBoundTrials(const ExperimentOptions& o,
                                                                 const Shard& shard) {
  EVASION_RETURN_IF_ERROR(ValidateUpperBound(o));
  EVASION_RETURN_IF_ERROR(shard.Validate());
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
          if (c == 0) trial.instance_bound = InstanceBound(o, in, fast, *r);
          trial.max_rel_sim_gap =
              std::max(trial.max_rel_sim_gap,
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
  EVASION_RETURN_IF_ERROR(ValidateUpperBound(o));
  const std::vector<uint32_t> ns = Ns(o);
  EVASION_RETURN_IF_ERROR(SortAndCheck(o, ns, trials));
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
    std::vector<double> rnd, star, argmax, inst;
    double sum_nmax = 0.0;
    for (uint32_t t = 0; t < o.trials; ++t, ++it) {
      sum_nmax += it->n_max_random;
      rnd.push_back(it->random_nmax);
      star.push_back(it->at_star);
      argmax.push_back(it->at_argmax);
      inst.push_back(it->instance_bound);
      row.over_instance_bound += it->random_nmax > it->instance_bound;
      row.max_rel_sim_gap = std::max(row.max_rel_sim_gap, it->max_rel_sim_gap);
    }
    row.random_nmax = Summarise(rnd);
    row.mean_nmax = sum_nmax / o.trials;
    row.at_star = Summarise(star);
    row.at_argmax = Summarise(argmax);
    row.instance_bound = Summarise(inst);
    rows.push_back(row);
  }
  return rows;
}

absl::StatusOr<std::vector<UpperBoundRow>> RunUpperBoundExperiment(const ExperimentOptions& o) {
  absl::StatusOr<std::vector<UpperBoundTrial>> trials = RunUpperBoundTrials(o, Shard{});
  if (!trials.ok()) return trials.status();
  return SummariseUpperBound(o, *std::move(trials));
}

}  // namespace evasion
