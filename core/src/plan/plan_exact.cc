// SPDX-License-Identifier: Apache-2.0
// EXACT planning for one pursuer position: a DP over (captured set S, last evader j) whose
// value at each state is a set of Pareto frontiers, one per surviving order class.
// Lemma 1 (docs/plan.md): if every state of frontier A is dominated by a state of
// frontier B at the same (S, j), B can be dropped (it never finishes earlier than A).
// Lemma 2: the largest T on a frontier, plus (one pursuer) the earliest intercept of any
// evader still to catch, bounds every completion from below, so a state whose bound
// reaches the heuristic's makespan is pruned. Layers are built by size of S, pulling from
// the previous layer; subsets of one size are ranked in colex order (Gosper's hack).
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include "absl/strings/str_cat.h"
#include "evasion/checks.h"
#include "evasion/field_error.h"
#include "plan/plan_internal.h"

namespace evasion::plan_internal {
namespace {

struct Layer {
  // Frontiers of state (rank, last) = rank * n + last: [state_begin[s], state_begin[s+1]).
  std::vector<uint32_t> state_begin;
  // Nodes of frontier f: [front_begin[f], front_begin[f+1]).
  std::vector<uint32_t> front_begin;
  std::vector<uint32_t> front_gid;
  std::vector<TP> nodes;
};

struct Candidate {
  uint32_t begin;  // into the candidate node pool
  uint32_t size;
  uint32_t parent;  // global frontier id of the parent
  double max_t;
  bool dropped;
};

}  // namespace

absl::Status SubsetDp(const Instance& inst, Point start, const SubsetDpOptions& opt,
                      evasion::internal::InterruptPoller& poller, SubsetDpResult* out) {
  const std::size_t n = inst.evaders.size();
  if (n == 0 || n > 30) return absl::InternalError("SubsetDp: n must be in 1..30");
  std::vector<std::vector<uint64_t>> binom(n + 1, std::vector<uint64_t>(n + 2, 0));
  for (std::size_t i = 0; i <= n; ++i) {
    binom[i][0] = 1;
    for (std::size_t k = 1; k <= i; ++k) binom[i][k] = binom[i - 1][k - 1] + binom[i - 1][k];
  }
  // Colex rank of a subset among the subsets of its size.
  auto rank = [&](uint32_t s) {
    uint64_t r = 0;
    std::size_t i = 1;
    while (s != 0) {
      const int c = std::countr_zero(s);
      r += binom[c][i++];
      s &= s - 1;
    }
    return r;
  };
  const uint32_t full = n == 32 ? ~0u : ((1u << n) - 1);
  out->back.clear();
  out->best = INFINITY;
  out->best_gid = kNone;
  out->nodes = 0;
  if (opt.all_subsets) {
    out->opt.assign(std::size_t{1} << n, INFINITY);
    out->opt_gid.assign(std::size_t{1} << n, kNone);
    out->opt[0] = 0.0;
  }
  const double ub = opt.upper_bound;
  // Prune only when the bound clearly reaches the upper bound (rounding of the bound must
  // not cut a state whose true value is below it).
  auto pruned = [ub](double lb) { return lb * (1.0 - 1e-12) >= ub; };
  const TP start_state{0.0, start.y};

  Layer cur;  // layer m (m = 0: the start, one state, one frontier)
  Layer next;
  std::vector<TP> pool;
  std::vector<Candidate> cands;
  std::vector<TP> step;
  for (std::size_t m = 0; m < n; ++m) {
    const std::size_t count_next = binom[n][m + 1];
    next.state_begin.assign(count_next * n + 1, 0);
    next.front_begin.assign(1, 0);
    next.front_gid.clear();
    next.nodes.clear();
    uint32_t s = (1u << (m + 1)) - 1;  // Gosper's hack visits subsets of size m+1 in colex
    for (uint64_t r = 0; r < count_next; ++r) {
      for (std::size_t j = 0; j < n; ++j) {
        next.state_begin[r * n + j] = static_cast<uint32_t>(next.front_gid.size());
        if (!(s >> j & 1u)) continue;
        const uint32_t prev = s & ~(1u << j);
        cands.clear();
        pool.clear();
        auto consider = [&](absl::Span<const TP> in, double from_x, uint32_t parent) {
          ++out->nodes;
          if (!StepFrontier(inst.pursuit, from_x, in, inst.evaders[j], inst.speeds[j], step)) {
            return;  // overflow: this order is worse than anything finite
          }
          double lb = MaxT(step);
          if (pruned(lb)) return;
          if (opt.lookahead && s != full) {
            // Every evader still to catch is caught after the state's time, no sooner than
            // its earliest (straight-line) intercept from that state at any of its speeds.
            for (const TP& st : step) {
              for (uint32_t rest = full & ~s; rest != 0 && !pruned(lb); rest &= rest - 1) {
                const int q = std::countr_zero(rest);
                const SpeedSet& ss = inst.speeds[q];
                for (int k = 0; k < ss.count; ++k) {
                  const Stage e = EuclideanStage(PursuerState{st.t, Point{inst.evaders[j].x, st.p}},
                                                 inst.evaders[q], ss.v[k]);
                  lb = std::max(lb, st.t + e.duration);
                }
              }
              if (pruned(lb)) return;
            }
          }
          cands.push_back(Candidate{static_cast<uint32_t>(pool.size()),
                                    static_cast<uint32_t>(step.size()), parent, MaxT(step), false});
          pool.insert(pool.end(), step.begin(), step.end());
        };
        if (m == 0) {
          consider(absl::Span<const TP>(&start_state, 1), start.x, kNone);
        } else {
          const uint64_t pr = rank(prev);
          for (uint32_t rest = prev; rest != 0; rest &= rest - 1) {
            const int i = std::countr_zero(rest);
            const uint64_t st = pr * n + static_cast<uint64_t>(i);
            for (uint32_t f = cur.state_begin[st]; f < cur.state_begin[st + 1]; ++f) {
              EVASION_RETURN_IF_ERROR(poller.Tick());
              consider(absl::Span<const TP>(cur.nodes.data() + cur.front_begin[f],
                                            cur.front_begin[f + 1] - cur.front_begin[f]),
                       inst.evaders[i].x, cur.front_gid[f]);
            }
          }
        }
        // Lemma 1: drop a candidate whose down-closure contains another's (of two equal
        // ones, keep the first).
        for (std::size_t x = 0; x < cands.size(); ++x) {
          if (cands[x].dropped) continue;
          const absl::Span<const TP> fx(pool.data() + cands[x].begin, cands[x].size);
          for (std::size_t y = 0; y < cands.size(); ++y) {
            if (y == x || cands[y].dropped) continue;
            const absl::Span<const TP> fy(pool.data() + cands[y].begin, cands[y].size);
            if (Covers(fx, fy)) {
              cands[x].dropped = true;
              break;
            }
          }
        }
        for (const Candidate& c : cands) {
          if (c.dropped) continue;
          const uint32_t gid = static_cast<uint32_t>(out->back.size());
          if (out->back.size() >= opt.max_frontiers) {
            return FieldError(
                absl::StatusCode::kResourceExhausted, "evaders",
                absl::StrCat("evaders: EXACT planning kept more than ", opt.max_frontiers,
                             " frontiers (the max_exact_frontiers limit) at ", m + 1, " of ", n,
                             " evaders; use PLAN_METHOD_HEURISTIC"));
          }
          out->back.push_back(Back{c.parent, static_cast<uint32_t>(j)});
          next.front_gid.push_back(gid);
          next.nodes.insert(next.nodes.end(), pool.begin() + c.begin,
                            pool.begin() + c.begin + c.size);
          next.front_begin.push_back(static_cast<uint32_t>(next.nodes.size()));
          if (opt.all_subsets && c.max_t < out->opt[s]) {
            out->opt[s] = c.max_t;
            out->opt_gid[s] = gid;
          }
          if (s == full && c.max_t < out->best) {
            out->best = c.max_t;
            out->best_gid = gid;
          }
        }
      }
      // Next subset of the same size (Gosper's hack).
      const uint32_t c = s & (~s + 1);
      const uint32_t rr = s + c;
      s = (((rr ^ s) >> 2) / c) | rr;
    }
    next.state_begin[count_next * n] = static_cast<uint32_t>(next.front_gid.size());
    std::swap(cur, next);
  }
  return absl::OkStatus();
}

std::vector<std::size_t> OrderOf(const SubsetDpResult& r, uint32_t gid) {
  std::vector<std::size_t> order;
  while (gid != kNone) {
    order.push_back(r.back[gid].last);
    gid = r.back[gid].parent;
  }
  std::reverse(order.begin(), order.end());
  return order;
}

}  // namespace evasion::plan_internal
