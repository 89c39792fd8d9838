// SPDX-License-Identifier: Apache-2.0
// HEURISTIC planning: construction (given order, nearest neighbour, and the TMHP order of
// the upper bound's proof at u_min and u_max, each per pursuer after a nearest-pursuer
// assignment), then first-improvement local search scored by EXACT: Or-opt segment moves
// (relocate is length 1; both orientations), swaps and reversals inside a route, and
// relocations and swaps between routes; then seeded perturbation rounds. Scoring is
// incremental: each route caches its prefix frontiers, a candidate is stepped from the
// first changed position, and it is rejected as soon as its frontier, after the changed
// window, is covered by the current one (Lemma 1 of docs/plan.md) or its T reaches the
// current value (T only grows).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <random>
#include <vector>

#include "evasion/checks.h"
#include "evasion/tour.h"
#include "plan/plan_internal.h"

namespace evasion::plan_internal {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

bool Better(double candidate, double current) {
  return candidate < current - 1e-12 * std::abs(current);
}

class Route {
 public:
  Route(const Instance* inst, Point start) : inst_(inst), start_(start) {}

  const std::vector<std::size_t>& order() const { return order_; }
  double value() const { return value_; }
  std::size_t size() const { return order_.size(); }

  void Set(std::vector<std::size_t> order) {
    order_ = std::move(order);
    pre_.resize(order_.size() + 1);
    pre_[0].assign(1, TP{0.0, start_.y});
    valid_ = 1;
    Rebuild(0);
  }

  // Candidate equal to order() outside positions [lo, lo + window.size()). Returns its
  // value, or INFINITY when it cannot beat `bound`.
  double TryWindow(absl::Span<const std::size_t> window, std::size_t lo, double bound,
                   uint64_t* work) {
    const std::size_t hi = lo + window.size();  // first unchanged position
    if (lo >= valid_) return INFINITY;
    buf_ = pre_[lo];
    double x = X(lo);
    for (std::size_t k = lo; k < order_.size(); ++k) {
      const std::size_t e = k < hi ? window[k - lo] : order_[k];
      *work += buf_.size() * inst_->speeds[e].count;
      if (!StepFrontier(inst_->pursuit, x, buf_, inst_->evaders[e], inst_->speeds[e], tmp_)) {
        return INFINITY;
      }
      std::swap(buf_, tmp_);
      if (MaxT(buf_) >= bound) return INFINITY;
      if (k + 1 >= hi && k + 1 < valid_ && Covers(buf_, pre_[k + 1])) return INFINITY;
      x = inst_->evaders[e].x;
    }
    return MaxT(buf_);
  }

  // Any candidate sharing order()[0, lo): its value, or INFINITY if it reaches `bound`.
  double TryFrom(absl::Span<const std::size_t> cand, std::size_t lo, double bound, uint64_t* work) {
    lo = std::min({lo, valid_ - 1, cand.size()});
    buf_ = pre_[lo];
    double x = X(lo);
    for (std::size_t k = lo; k < cand.size(); ++k) {
      const std::size_t e = cand[k];
      *work += buf_.size() * inst_->speeds[e].count;
      if (!StepFrontier(inst_->pursuit, x, buf_, inst_->evaders[e], inst_->speeds[e], tmp_)) {
        return INFINITY;
      }
      std::swap(buf_, tmp_);
      if (MaxT(buf_) >= bound) return INFINITY;
      x = inst_->evaders[e].x;
    }
    return cand.empty() ? 0.0 : MaxT(buf_);
  }

  void ApplyWindow(absl::Span<const std::size_t> window, std::size_t lo) {
    std::copy(window.begin(), window.end(), order_.begin() + static_cast<std::ptrdiff_t>(lo));
    valid_ = std::min(valid_, lo + 1);
    Rebuild(lo);
  }
  void Apply(std::vector<std::size_t> cand, std::size_t lo) {
    lo = std::min({lo, valid_ - 1, cand.size()});
    order_ = std::move(cand);
    pre_.resize(order_.size() + 1);
    valid_ = lo + 1;
    Rebuild(lo);
  }

 private:
  double X(std::size_t pos) const {
    return pos == 0 ? start_.x : inst_->evaders[order_[pos - 1]].x;
  }
  void Rebuild(std::size_t from) {
    valid_ = from + 1;
    value_ = order_.empty() ? 0.0 : INFINITY;
    for (std::size_t k = from; k < order_.size(); ++k) {
      const std::size_t e = order_[k];
      if (!StepFrontier(inst_->pursuit, X(k), pre_[k], inst_->evaders[e], inst_->speeds[e],
                        pre_[k + 1])) {
        return;
      }
      valid_ = k + 2;
    }
    if (!order_.empty()) value_ = MaxT(pre_[order_.size()]);
  }

  const Instance* inst_;
  Point start_;
  std::vector<std::size_t> order_;
  std::vector<std::vector<TP>> pre_;  // pre_[k]: frontier after order_[0, k)
  std::size_t valid_ = 1;             // pre_[0, valid_) are computed and finite
  double value_ = 0.0;
  std::vector<TP> buf_, tmp_;
};

class Search {
 public:
  Search(const Instance& inst, const PlanOptions& opt, evasion::internal::InterruptPoller& poller)
      : inst_(inst), opt_(opt), poller_(poller), rng_(opt.seed ^ 0x9e3779b97f4a7c15ull) {
    const std::size_t n = inst.evaders.size();
    // Neighbour lists by Euclidean distance between initial positions (all others when
    // the instance is small enough to scan every move).
    const std::size_t kn = std::min<std::size_t>(static_cast<std::size_t>(opt.neighbours), n - 1);
    neighbours_.resize(n);
    if (n > kSmall) {
      std::vector<std::size_t> idx(n);
      for (std::size_t e = 0; e < n; ++e) {
        std::iota(idx.begin(), idx.end(), 0);
        auto d = [&](std::size_t q) {
          const double dx = inst.evaders[q].x - inst.evaders[e].x;
          const double dy = inst.evaders[q].y - inst.evaders[e].y;
          return dx * dx + dy * dy;
        };
        std::partial_sort(idx.begin(), idx.begin() + static_cast<std::ptrdiff_t>(kn + 1), idx.end(),
                          [&](std::size_t p, std::size_t q) {
                            const double dp = d(p), dq = d(q);
                            return dp != dq ? dp < dq : p < q;
                          });
        for (std::size_t q = 0; q <= kn; ++q) {
          if (idx[q] != e && neighbours_[e].size() < kn) neighbours_[e].push_back(idx[q]);
        }
      }
    }
  }

  static constexpr std::size_t kSmall = 40;  // scan every move at or below this n

  absl::StatusOr<HeuristicResult> Run(std::size_t kicks) {
    HeuristicResult res;
    const auto t0 = Clock::now();
    EVASION_RETURN_IF_ERROR(Construct());
    res.construction_makespan = Makespan();
    res.construction_seconds = Seconds(t0);
    const auto t1 = Clock::now();
    active_.assign(inst_.evaders.size(), 1);
    EVASION_RETURN_IF_ERROR(LocalSearch());
    std::vector<std::vector<std::size_t>> best = Orders();
    double best_m = Makespan(), best_sum = Sum();
    for (std::size_t round = 0; round < kicks && work_ < opt_.heuristic_work; ++round) {
      Kick();
      EVASION_RETURN_IF_ERROR(LocalSearch());
      const double m = Makespan(), sum = Sum();
      if (Better(m, best_m) || (!Better(best_m, m) && Better(sum, best_sum))) {
        best = Orders();
        best_m = m;
        best_sum = sum;
      } else {
        for (std::size_t j = 0; j < routes_.size(); ++j) routes_[j].Set(best[j]);
        std::fill(active_.begin(), active_.end(), 0);
      }
    }
    res.search_seconds = Seconds(t1);
    res.routes = Orders();
    for (const Route& r : routes_) res.values.push_back(r.value());
    res.makespan = Makespan();
    res.moves = moves_;
    return res;
  }

 private:
  std::vector<std::vector<std::size_t>> Orders() const {
    std::vector<std::vector<std::size_t>> o;
    for (const Route& r : routes_) o.push_back(r.order());
    return o;
  }
  double Makespan() const {
    double m = 0.0;
    for (const Route& r : routes_) m = std::max(m, r.value());
    return m;
  }
  double Sum() const {
    double s = 0.0;
    for (const Route& r : routes_) s += r.value();
    return s;
  }

  // Best of the given, nearest-neighbour and TMHP orders of `set` from pursuer j.
  absl::Status ConstructRoute(std::size_t j, const std::vector<std::size_t>& set) {
    const Point start = inst_.pursuers[j];
    std::vector<std::vector<std::size_t>> options{set};
    std::vector<Point> pts;
    for (std::size_t e : set) pts.push_back(inst_.evaders[e]);
    if (!set.empty()) {
      std::vector<std::size_t> nn = NearestNeighbourOrder(start, pts);
      for (std::size_t& q : nn) q = set[q];
      options.push_back(std::move(nn));
      std::vector<double> vs{inst_.speeds[set[0]].v[0]};
      if (inst_.speeds[set[0]].count == 2) {
        vs.push_back(inst_.speeds[set[0]].v[1]);
      } else {
        double mean = 0.0;
        for (std::size_t e : set) mean += inst_.speeds[e].v[0];
        vs.assign(1, mean / static_cast<double>(set.size()));
      }
      TourOptions to;
      to.seed = opt_.seed + 1;
      to.kicks_per_point = set.size() > 2000 ? 0.0 : 1.0;
      to.interrupt = opt_.interrupt;
      for (double v : vs) {
        absl::StatusOr<TmhpPath> path = SolveTmhp(start, pts, v, to);
        if (!path.ok()) {
          if (absl::IsCancelled(path.status()) || absl::IsDeadlineExceeded(path.status())) {
            return path.status();
          }
          continue;
        }
        std::vector<std::size_t> o = path->order;
        for (std::size_t& q : o) q = set[q];
        options.push_back(std::move(o));
      }
    }
    double best = INFINITY;
    std::size_t pick = 0;
    for (std::size_t q = 0; q < options.size(); ++q) {
      const double v = RouteValue(inst_, start, options[q]);
      if (v < best) {
        best = v;
        pick = q;
      }
    }
    routes_[j].Set(options[pick]);
    return absl::OkStatus();
  }

  absl::Status Construct() {
    const std::size_t k = inst_.pursuers.size();
    for (std::size_t j = 0; j < k; ++j) routes_.emplace_back(&inst_, inst_.pursuers[j]);
    std::vector<std::vector<std::size_t>> sets(k);
    for (std::size_t e = 0; e < inst_.evaders.size(); ++e) {
      std::size_t best = 0;
      double bd = INFINITY;
      for (std::size_t j = 0; j < k; ++j) {
        const double dx = inst_.pursuers[j].x - inst_.evaders[e].x;
        const double dy = inst_.pursuers[j].y - inst_.evaders[e].y;
        if (dx * dx + dy * dy < bd) {
          bd = dx * dx + dy * dy;
          best = j;
        }
      }
      sets[best].push_back(e);
    }
    for (std::size_t j = 0; j < k; ++j) {
      EVASION_RETURN_IF_ERROR(ConstructRoute(j, sets[j]));
    }
    return absl::OkStatus();
  }

  absl::Status LocalSearch() {
    for (bool improved = true; improved && work_ < opt_.heuristic_work;) {
      improved = false;
      for (std::size_t j = 0; j < routes_.size(); ++j) {
        absl::StatusOr<bool> r = ImproveRoute(routes_[j]);
        if (!r.ok()) return r.status();
        improved |= *r;
      }
      if (routes_.size() > 1) {
        absl::StatusOr<bool> r = ImproveBetween();
        if (!r.ok()) return r.status();
        improved |= *r;
      }
    }
    return absl::OkStatus();
  }

  // Candidate target positions for element at position i of a route of length L: every
  // position on small instances, else those next to the element's neighbours.
  void Targets(const Route& r, std::size_t i, std::vector<std::ptrdiff_t>& out) {
    out.clear();
    const std::size_t L = r.size();
    if (inst_.evaders.size() <= kSmall) {
      for (std::ptrdiff_t p = -1; p < static_cast<std::ptrdiff_t>(L); ++p) out.push_back(p);
      return;
    }
    const std::size_t e = r.order()[i];
    out.push_back(-1);
    for (std::size_t c : neighbours_[e]) {
      if (pos_[c] == kAbsent || route_of_[c] != &r) continue;
      const auto pc = static_cast<std::ptrdiff_t>(pos_[c]);
      out.push_back(pc - 1);
      out.push_back(pc);
    }
  }

  void Index() {
    pos_.assign(inst_.evaders.size(), kAbsent);
    route_of_.assign(inst_.evaders.size(), nullptr);
    for (Route& r : routes_) {
      for (std::size_t q = 0; q < r.size(); ++q) {
        pos_[r.order()[q]] = q;
        route_of_[r.order()[q]] = &r;
      }
    }
  }

  // One first-improvement pass of intra-route moves; true if anything improved.
  absl::StatusOr<bool> ImproveRoute(Route& r) {
    bool any = false;
    std::vector<std::size_t> win;
    std::vector<std::ptrdiff_t> targets;
    const std::size_t L = r.size();
    if (L < 2) return false;
    Index();
    bool improved_i = false;
    auto accept = [&](std::size_t lo, double v) {
      if (!Better(v, r.value())) return false;
      r.ApplyWindow(win, lo);
      ++moves_;
      any = improved_i = true;
      Index();
      Activate(r, lo == 0 ? 0 : lo - 1, lo + win.size() + 1);
      return true;
    };
    for (std::size_t i = 0; i < L && work_ < opt_.heuristic_work; ++i) {
      if (!Active(r.order()[i])) continue;
      EVASION_RETURN_IF_ERROR(poller_.Tick(L));
      improved_i = false;
      const std::size_t elem = r.order()[i];
      const std::vector<std::size_t>& o = r.order();
      // Or-opt: segment [i, i + len) after position p, either orientation.
      for (std::size_t len = 1; len <= 3 && i + len <= L; ++len) {
        Targets(r, i, targets);
        bool moved = false;
        for (std::ptrdiff_t p : targets) {
          if (p >= static_cast<std::ptrdiff_t>(i) - 1 && p < static_cast<std::ptrdiff_t>(i + len)) {
            continue;
          }
          for (int rev = 0; rev < (len > 1 ? 2 : 1); ++rev) {
            win.clear();
            std::size_t lo;
            auto seg = [&] {
              for (std::size_t q = 0; q < len; ++q) win.push_back(o[rev ? i + len - 1 - q : i + q]);
            };
            if (p < static_cast<std::ptrdiff_t>(i)) {
              lo = static_cast<std::size_t>(p + 1);
              seg();
              for (std::size_t q = lo; q < i; ++q) win.push_back(o[q]);
            } else {
              lo = i;
              for (std::size_t q = i + len; q <= static_cast<std::size_t>(p); ++q)
                win.push_back(o[q]);
              seg();
            }
            if (accept(lo, r.TryWindow(win, lo, r.value(), &work_))) {
              moved = true;
              break;
            }
          }
          if (moved) break;
        }
        if (moved) break;
      }
      // Swap and reversal of [i, q] for q in the targets (or every q > i when small).
      Targets(r, i, targets);
      for (std::ptrdiff_t pq : targets) {
        const std::size_t q = static_cast<std::size_t>(pq + 1);
        if (pq < 0 || q <= i || q >= L) continue;
        const std::vector<std::size_t>& oo = r.order();
        win.assign(oo.begin() + static_cast<std::ptrdiff_t>(i),
                   oo.begin() + static_cast<std::ptrdiff_t>(q + 1));
        std::swap(win.front(), win.back());
        if (accept(i, r.TryWindow(win, i, r.value(), &work_))) break;
        win.assign(oo.begin() + static_cast<std::ptrdiff_t>(i),
                   oo.begin() + static_cast<std::ptrdiff_t>(q + 1));
        std::reverse(win.begin(), win.end());
        if (q > i + 1 && accept(i, r.TryWindow(win, i, r.value(), &work_))) break;
      }
      if (!improved_i) active_[elem] = 0;
    }
    return any;
  }

  // Relocations and swaps between two routes, accepted when the larger of the two route
  // values drops (the sorted vector of route values then drops lexicographically, so the
  // search terminates).
  absl::StatusOr<bool> ImproveBetween() {
    bool any = false;
    const std::size_t n = inst_.evaders.size();
    std::vector<std::size_t> ca, cb;
    for (std::size_t e = 0; e < n && work_ < opt_.heuristic_work; ++e) {
      if (!Active(e)) continue;
      EVASION_RETURN_IF_ERROR(poller_.Tick(n));
      Index();
      Route& a = *route_of_[e];
      bool moved_e = false;
      const std::size_t i = pos_[e];
      for (Route& b : routes_) {
        if (&b == &a) continue;
        const double pair = std::max(a.value(), b.value());
        ca = a.order();
        ca.erase(ca.begin() + static_cast<std::ptrdiff_t>(i));
        const double va = a.TryFrom(ca, i, pair, &work_);
        bool done = false;
        if (va < pair) {
          // Relocate e into b after position p.
          std::vector<std::ptrdiff_t> ps;
          if (n <= kSmall) {
            for (std::ptrdiff_t p = -1; p < static_cast<std::ptrdiff_t>(b.size()); ++p)
              ps.push_back(p);
          } else {
            ps.push_back(-1);
            ps.push_back(static_cast<std::ptrdiff_t>(b.size()) - 1);
            for (std::size_t c : neighbours_[e]) {
              if (route_of_[c] != &b) continue;
              ps.push_back(static_cast<std::ptrdiff_t>(pos_[c]) - 1);
              ps.push_back(static_cast<std::ptrdiff_t>(pos_[c]));
            }
          }
          for (std::ptrdiff_t p : ps) {
            cb = b.order();
            cb.insert(cb.begin() + (p + 1), e);
            const double vb = b.TryFrom(cb, static_cast<std::size_t>(p + 1), pair, &work_);
            if (Better(std::max(va, vb), pair)) {
              a.Apply(ca, i);
              b.Apply(cb, static_cast<std::size_t>(p + 1));
              ++moves_;
              any = done = moved_e = true;
              Activate(a, i == 0 ? 0 : i - 1, i + 1);
              Activate(b, static_cast<std::size_t>(p + 1 == 0 ? 0 : p),
                       static_cast<std::size_t>(p + 3));
              break;
            }
          }
        }
        if (done) break;
        // Swap e with an evader f of b.
        std::vector<std::size_t> fs;
        if (n <= kSmall) {
          fs = b.order();
        } else {
          for (std::size_t c : neighbours_[e]) {
            if (route_of_[c] == &b) fs.push_back(c);
          }
        }
        for (std::size_t f : fs) {
          const std::size_t q = pos_[f];
          ca = a.order();
          ca[i] = f;
          const double va2 = a.TryFrom(ca, i, pair, &work_);
          if (!(va2 < pair)) continue;
          cb = b.order();
          cb[q] = e;
          const double vb2 = b.TryFrom(cb, q, pair, &work_);
          if (Better(std::max(va2, vb2), pair)) {
            a.Apply(ca, i);
            b.Apply(cb, q);
            ++moves_;
            any = done = moved_e = true;
            Activate(a, i == 0 ? 0 : i - 1, i + 2);
            Activate(b, q == 0 ? 0 : q - 1, q + 2);
            break;
          }
        }
        if (done) break;
      }
      if (!moved_e) active_[e] = 0;
    }
    return any;
  }

  // Perturbation: a double bridge in a random route and, with several pursuers, one
  // random evader moved to a random route.
  void Kick() {
    std::vector<std::vector<std::size_t>> o = Orders();
    auto pick = [&](std::size_t m) { return static_cast<std::size_t>(rng_() % m); };
    if (o.size() > 1) {
      const std::size_t from = pick(o.size());
      if (!o[from].empty()) {
        const std::size_t i = pick(o[from].size());
        const std::size_t e = o[from][i];
        o[from].erase(o[from].begin() + static_cast<std::ptrdiff_t>(i));
        const std::size_t to = pick(o.size());
        o[to].insert(o[to].begin() + static_cast<std::ptrdiff_t>(pick(o[to].size() + 1)), e);
      }
    }
    std::vector<std::size_t>& r = o[pick(o.size())];
    if (r.size() >= 4) {
      // On large routes the bridge stays local (segments of at most kSmall), so that the
      // local search after it has little to repair.
      const std::size_t span = std::min(r.size() - 1, kSmall);
      const std::size_t base = r.size() - 1 > span ? pick(r.size() - span) : 0;
      std::size_t c[3] = {1 + base + pick(span), 1 + base + pick(span), 1 + base + pick(span)};
      std::sort(c, c + 3);
      if (c[0] < c[1] && c[1] < c[2]) {
        std::vector<std::size_t> nr(r.begin(), r.begin() + static_cast<std::ptrdiff_t>(c[0]));
        nr.insert(nr.end(), r.begin() + static_cast<std::ptrdiff_t>(c[1]),
                  r.begin() + static_cast<std::ptrdiff_t>(c[2]));
        nr.insert(nr.end(), r.begin() + static_cast<std::ptrdiff_t>(c[0]),
                  r.begin() + static_cast<std::ptrdiff_t>(c[1]));
        nr.insert(nr.end(), r.begin() + static_cast<std::ptrdiff_t>(c[2]), r.end());
        r = std::move(nr);
      }
    } else if (r.size() >= 2) {
      std::swap(r[0], r[1 + pick(r.size() - 1)]);
    }
    for (std::size_t j = 0; j < routes_.size(); ++j) {
      const std::vector<std::size_t>& old = routes_[j].order();
      for (std::size_t q = 0; q < o[j].size(); ++q) {
        if (q >= old.size() || old[q] != o[j][q]) {
          for (std::size_t d = q == 0 ? 0 : q - 1; d <= q + 1 && d < o[j].size(); ++d) {
            active_[o[j][d]] = 1;
          }
        }
      }
      routes_[j].Set(o[j]);
    }
  }

  // Don't-look bits only on large instances: on small ones every move is rescanned (a
  // change in one route changes every evader's moves between routes).
  bool Active(std::size_t e) const { return inst_.evaders.size() <= kSmall || active_[e]; }

  // Marks the evaders at positions [from, to) of r (clipped) for another look.
  void Activate(const Route& r, std::size_t from, std::size_t to) {
    for (std::size_t q = from; q < std::min(to, r.size()); ++q) active_[r.order()[q]] = 1;
  }

  static constexpr std::size_t kAbsent = static_cast<std::size_t>(-1);
  const Instance& inst_;
  const PlanOptions& opt_;
  evasion::internal::InterruptPoller& poller_;
  std::mt19937_64 rng_;
  std::vector<std::vector<std::size_t>> neighbours_;
  std::vector<Route> routes_;
  std::vector<std::size_t> pos_;
  std::vector<Route*> route_of_;
  std::vector<char> active_;  // don't-look bits: 0 once an evader's moves all failed
  uint64_t work_ = 0;
  uint64_t moves_ = 0;
};

}  // namespace

double RouteValue(const Instance& inst, Point start, absl::Span<const std::size_t> order) {
  if (order.empty()) return 0.0;
  std::vector<TP> f{TP{0.0, start.y}}, g;
  double x = start.x;
  for (std::size_t e : order) {
    if (!StepFrontier(inst.pursuit, x, f, inst.evaders[e], inst.speeds[e], g)) return INFINITY;
    std::swap(f, g);
    x = inst.evaders[e].x;
  }
  return MaxT(f);
}

absl::StatusOr<HeuristicResult> Heuristic(const Instance& inst, const PlanOptions& options,
                                          std::size_t kicks,
                                          evasion::internal::InterruptPoller& poller) {
  Search search(inst, options, poller);
  return search.Run(kicks);
}

}  // namespace evasion::plan_internal
