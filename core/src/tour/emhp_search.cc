// SPDX-License-Identifier: Apache-2.0
#include "tour/emhp_search.h"

#include <algorithm>
#include <cmath>

#include "evasion/checks.h"
#include "tour/emhp_internal.h"
#include "tour/two_level_tour.h"

namespace evasion::tour_internal {
namespace {

// Lin-Kernighan chain: depth limit and the alternatives tried at each of the first levels
// (deeper levels take only the best candidate). Johnson and McGeoch's LK uses (5, 3);
// here, where every alternative costs a flip and its undo, breadth 1 at every level (a
// plain variable-depth chain, plus LkAlternate's first step) gave the shortest paths at
// equal time: at 10^5 points and 10 s, 0.7173 against 0.7179 for (3, 2) and 0.7176 for
// (2, 1), from about twice the kicks; at 10^4 and 7 s all three alike (docs/benchmarks.md).
constexpr int kMaxDepth = 50;
constexpr int kBreadth[] = {1, 1};
// Tours (m + 1 nodes) below this size mix segment swaps into the kicks (Kick) and search
// with more breadth.
constexpr std::size_t kSmallTour = 100;
// Small tours, where time does not matter, keep (3, 2): with their few kicks (10 for
// m <= 100 by default) breadth 1 left one of HeuristicEmhp.StaysCloseToHeldKarpOnSmallSets'
// 210 sets 15.7 % above the optimum (8.5 % with (3, 2)).
constexpr int kSmallBreadth[] = {3, 2};
int Breadth(int level, std::size_t n) {
  return level < 2 ? (n < kSmallTour ? kSmallBreadth : kBreadth)[level] : 1;
}
// A tentative (not yet improving) step that would move more nodes than this is skipped:
// on the array representation such steps dominate the time at large m, and the kicks
// find most of the improvements they lead to.
constexpr std::size_t kMaxTentativeReversal = 250;
// Kick segments: three adjacent tour segments of 1..kKickSegment nodes each (5 to 60 were
// measured at equal CPU: docs/benchmarks.md).
constexpr std::size_t kKickSegment = 40;
// Alternate first steps (LkAlternate): how many are applied per chain (best first), and
// how many of t4's neighbours are tried as t5. (1, 5) cost less CPU per kick than (2, 10)
// for about the same paths (docs/benchmarks.md).
constexpr std::size_t kAlternateBreadth = 1;
constexpr std::size_t kAlternateNeighbours = 5;

}  // namespace

template <class Tour>
PathSearch<Tour>::PathSearch(const std::vector<Point>& pts, const std::vector<uint32_t>& nbr,
                             std::size_t k, std::size_t start, std::size_t end, double end_weight_y)
    : pts_(pts),
      nbr_(nbr),
      k_(k),
      m_(pts.size()),
      n_(pts.size() + 1),
      d_(pts.size()),
      start_(start),
      end_(end) {
  const Box box = BoundingBox(pts);
  if (end_ == kNone) {
    end_cost_.resize(m_);
    const double shift = std::min(end_weight_y * box.ymin, end_weight_y * box.ymax);
    for (std::size_t i = 0; i < m_; ++i) end_cost_[i] = end_weight_y * pts[i].y - shift;
  }
  const double extent = std::max({box.xmax - box.xmin, box.ymax - box.ymin, 1e-300});
  eps_ = 1e-12 * extent;
  queued_.assign(n_, 0);
  stamp_.assign(n_, 0);
  nbr_cost_.resize(m_ * k_);
  for (std::size_t i = 0; i < m_; ++i) {
    for (std::size_t j = 0; j < k_; ++j)
      nbr_cost_[i * k_ + j] = Dist(pts_[i], pts_[nbr_[i * k_ + j]]);
  }
}

template <class Tour>
void PathSearch<Tour>::Load(const std::vector<std::size_t>& path) {
  std::vector<std::size_t> order(path.begin(), path.end());
  order.push_back(d_);
  tour_.Load(order);
  log_.clear();
  objective_delta_ = 0.0;
}

template <class Tour>
std::vector<std::size_t> PathSearch<Tour>::Path() const {
  // The dummy's neighbours are the start and the end; walk away from the dummy.
  std::vector<std::size_t> out;
  out.reserve(m_);
  const bool forward = Succ(d_) == start_;
  for (std::size_t v = forward ? Succ(d_) : Pred(d_); v != d_; v = forward ? Succ(v) : Pred(v)) {
    out.push_back(v);
  }
  return out;
}

template <class Tour>
double PathSearch<Tour>::DummyCost(std::size_t o) const {
  if (o == start_ || o == end_) return 0.0;
  return end_ == kNone ? end_cost_[o] : kInf;
}

template <class Tour>
bool PathSearch<Tour>::Fixed(std::size_t a, std::size_t b) const {
  if (a != d_ && b != d_) return false;
  const std::size_t o = a == d_ ? b : a;
  return o == start_ || o == end_;
}

template <class Tour>
double PathSearch<Tour>::TourCost() const {
  double total = 0.0;
  std::size_t v = d_;
  do {
    total += Cost(v, Succ(v));
    v = Succ(v);
  } while (v != d_);
  return total;
}

template <class Tour>
void PathSearch<Tour>::Push(std::size_t a) {
  if (!queued_[a]) {
    queued_[a] = 1;
    queue_.push_back(a);
  }
}

template <class Tour>
void PathSearch<Tour>::QueueAll() {
  for (const std::size_t v : tour_.Order(tour_.Next(d_))) Push(v);
}

template <class Tour>
std::size_t PathSearch<Tour>::ReversalLength(std::size_t a, std::size_t b, std::size_t c,
                                             std::size_t d) const {
  const bool forward = Succ(a) == b;
  return FlipCost(forward ? b : a, forward ? c : d);
}

template <class Tour>
void PathSearch<Tour>::Make2Opt(std::size_t a, std::size_t b, std::size_t c, std::size_t d) {
  if (Succ(a) == b) {
    tour_.Reverse(b, c);
  } else {
    tour_.Reverse(a, d);
  }
  log_.push_back({a, b, c, d});
}

template <class Tour>
void PathSearch<Tour>::UndoTo(std::size_t mark) {
  while (log_.size() > mark) {
    const std::array<std::size_t, 4> e = log_.back();
    log_.pop_back();
    // (a,c),(b,d) -> (a,b),(c,d): c = succ(a) and d = succ(b), or both pred.
    if (Succ(e[0]) == e[2]) {
      tour_.Reverse(e[2], e[1]);
    } else {
      tour_.Reverse(e[0], e[3]);
    }
  }
}

template <class Tour>
void PathSearch<Tour>::MoveSegment(std::size_t pa, std::size_t a, std::size_t b, std::size_t nb,
                                   std::size_t c, std::size_t d, std::size_t e) {
  const bool same = (Succ(pa) == a) == (Succ(c) == d);
  std::size_t x, y;  // segment ends next to c and d afterwards
  if (same) {
    Make2Opt(pa, a, c, d);
    Make2Opt(pa, c, nb, b);
    x = b;
    y = a;
  } else {
    Make2Opt(nb, b, c, d);
    Make2Opt(nb, c, pa, a);
    x = a;
    y = b;
  }
  if (x != e) Make2Opt(c, x, y, d);
}

template <class Tour>
bool PathSearch<Tour>::TwoOpt(std::size_t t1) {
  for (int dir = 0; dir < 2; ++dir) {
    const std::size_t t2 = dir == 0 ? Succ(t1) : Pred(t1);
    if (t2 == d_ || Fixed(t1, t2)) continue;
    const double d12 = Cost(t1, t2);
    for (std::size_t j = 0; j < k_; ++j) {
      const std::size_t t3 = nbr_[t2 * k_ + j];
      const double g1 = d12 - Cost(t2, t3);
      if (g1 <= eps_) break;
      const std::size_t t4 = dir == 0 ? Pred(t3) : Succ(t3);
      if (t3 == t1 || t4 == t2 || Fixed(t3, t4)) continue;
      const double gain = g1 + Cost(t3, t4) - Cost(t4, t1);
      if (gain > eps_) {
        Make2Opt(t2, t1, t3, t4);
        objective_delta_ -= gain;
        ++counters_.improving_moves;
        for (std::size_t node : {t1, t2, t3, t4}) Push(node);
        return true;
      }
    }
  }
  return false;
}

template <class Tour>
bool PathSearch<Tour>::OrOpt(std::size_t t1) {
  if (t1 == d_ || n_ < 8) return false;
  for (std::size_t len = 1; len <= 3; ++len) {
    for (int dir = 0; dir < 2; ++dir) {
      std::array<std::size_t, 3> seg{};
      seg[0] = t1;
      bool ok = true;
      for (std::size_t s = 1; s < len; ++s) {
        seg[s] = dir == 0 ? Succ(seg[s - 1]) : Pred(seg[s - 1]);
        if (seg[s] == d_) ok = false;
      }
      if (!ok) continue;
      const std::size_t a = seg[0], b = seg[len - 1];
      const std::size_t pa = dir == 0 ? Pred(a) : Succ(a);
      const std::size_t nb = dir == 0 ? Succ(b) : Pred(b);
      if (Fixed(pa, a) || Fixed(b, nb)) continue;
      const double removed = Cost(pa, a) + Cost(b, nb) - Cost(pa, nb);
      if (!(removed > eps_)) continue;
      auto in_seg = [&](std::size_t v) {
        for (std::size_t s = 0; s < len; ++s) {
          if (seg[s] == v) return true;
        }
        return false;
      };
      for (int which = 0; which < 2; ++which) {
        const std::size_t e = which == 0 ? a : b;
        const std::size_t other = which == 0 ? b : a;
        for (std::size_t j = 0; j < k_; ++j) {
          const std::size_t c = nbr_[e * k_ + j];
          const double g = removed - Cost(e, c);
          if (g <= eps_) break;
          if (in_seg(c)) continue;
          for (const std::size_t d : {Succ(c), Pred(c)}) {
            if (in_seg(d) || Fixed(c, d)) continue;
            if ((c == pa && d == nb) || (c == nb && d == pa)) continue;
            const double gain = g + Cost(c, d) - Cost(other, d);
            if (gain > eps_) {
              MoveSegment(pa, a, b, nb, c, d, e);
              objective_delta_ -= gain;
              ++counters_.improving_moves;
              for (std::size_t node : {pa, a, b, nb, c, d}) Push(node);
              return true;
            }
          }
        }
      }
    }
  }
  return false;
}

template <class Tour>
void PathSearch<Tour>::LkStep(int level, std::size_t t1, std::size_t t2, double gain) {
  if (t2 == d_) return;  // the dummy has no neighbour list
  struct Candidate {
    double value;
    std::size_t t3, t4;
  };
  std::array<Candidate, 64> cand;
  std::size_t count = 0;
  const bool forward = Succ(t1) == t2;
  const std::size_t s2 = Succ(t2), p2 = Pred(t2);
  for (std::size_t j = 0; j < k_; ++j) {
    const std::size_t t3 = nbr_[t2 * k_ + j];
    const double g1 = gain - nbr_cost_[t2 * k_ + j];
    // Gain criterion: the partial sum must stay above the best closed gain (every later
    // closing edge costs >= 0); the list is sorted by distance, so stop at the first miss.
    if (g1 <= best_gain_) break;
    if (t3 == t1 || t3 == s2 || t3 == p2) continue;
    // The 2-opt step that removes (t3, t4) and adds (t2, t3), closing with (t4, t1).
    const std::size_t t4 = forward ? Pred(t3) : Succ(t3);
    if (Fixed(t3, t4)) continue;
    if (Added(t3, t4)) continue;
    const double value = Cost(t3, t4) - nbr_cost_[t2 * k_ + j];
    // Lookahead: keep the step only if it closes with a better gain, or if the next level
    // can pass the gain criterion at all (its best candidate is t4's nearest neighbour).
    // Skipping the others saves a reversal and its undo each, and loses no chain.
    const double g2 = gain + value;
    const bool closes = g2 - Cost(t4, t1) > best_gain_;
    const bool extends = t4 != d_ && g2 - nbr_cost_[t4 * k_] > best_gain_;
    if (!closes && !extends) continue;
    cand[count++] = {value, t3, t4};
  }
  const std::size_t breadth = std::min<std::size_t>(count, Breadth(level, n_));
  std::partial_sort(cand.begin(), cand.begin() + breadth, cand.begin() + count,
                    [](const Candidate& x, const Candidate& y) { return x.value > y.value; });
  for (std::size_t c = 0; c < breadth; ++c) {
    const std::size_t t3 = cand[c].t3, t4 = cand[c].t4;
    const double g2 = gain + cand[c].value;
    const double closed = g2 - Cost(t4, t1);
    if (closed <= best_gain_ && ReversalLength(t2, t1, t3, t4) > kMaxTentativeReversal) {
      continue;
    }
    const std::size_t mark = log_.size();
    Make2Opt(t2, t1, t3, t4);
    if (closed > best_gain_) {
      best_gain_ = closed;
      best_mark_ = log_.size();
    }
    if (level + 1 < kMaxDepth) {
      AddEdge(t2, t3);
      LkStep(level + 1, t1, t4, g2);
      added_.pop_back();
    }
    if (best_mark_ > mark) return;  // this branch improved: keep it (the caller trims)
    UndoTo(mark);
  }
  if (level == 0) LkAlternate(t1, t2, gain);
}

template <class Tour>
void PathSearch<Tour>::LkAlternate(std::size_t t1, std::size_t t2, double gain) {
  if (t2 == d_) return;
  const bool forward = Succ(t1) == t2;
  auto next = [&](std::size_t v) { return forward ? Succ(v) : Pred(v); };
  auto prev = [&](std::size_t v) { return forward ? Pred(v) : Succ(v); };
  // True when v is on the segment t2 ... t3 in the direction t1 -> t2 (a sequence query).
  auto inside = [&](std::size_t v, std::size_t t3) {
    return forward ? tour_.Between(t2, v, t3) : tour_.Between(t3, v, t2);
  };
  struct Move {
    double value;  // gain so far, without the closing edge t6-t1
    std::size_t t3, t4, t5, t6;
    bool swap;  // t6 = next(t5): the segments swap; else both are reversed in place
  };
  std::array<Move, kAlternateBreadth> best{};
  std::size_t count = 0;
  const std::size_t s2 = next(t2);
  for (std::size_t j = 0; j < k_; ++j) {
    const std::size_t t3 = nbr_[t2 * k_ + j];
    const double g1 = gain - nbr_cost_[t2 * k_ + j];
    if (g1 <= best_gain_) break;
    if (t3 == t1 || t3 == s2) continue;
    const std::size_t t4 = next(t3);  // the side that would not close into a tour
    if (t4 == t1 || t4 == d_ || Fixed(t3, t4)) continue;
    const double g2 = g1 + Cost(t3, t4);
    for (std::size_t i = 0; i < std::min(k_, kAlternateNeighbours); ++i) {
      const std::size_t t5 = nbr_[t4 * k_ + i];
      const double g3 = g2 - nbr_cost_[t4 * k_ + i];
      if (g3 <= best_gain_) break;
      if (t5 == t3 || !inside(t5, t3)) continue;  // t5 must rejoin the segment t2..t3
      for (const bool swap : {true, false}) {
        if (!swap && t5 == t2) continue;
        const std::size_t t6 = swap ? next(t5) : prev(t5);
        if (Fixed(t5, t6)) continue;
        const double value = g3 + Cost(t5, t6);
        const bool closes = value - Cost(t6, t1) > best_gain_;
        const bool extends = t6 != d_ && value - nbr_cost_[t6 * k_] > best_gain_;
        if (!closes && !extends) continue;
        // Keep the kAlternateBreadth best by value (insertion into a sorted array).
        std::size_t at = std::min(count, kAlternateBreadth);
        while (at > 0 && best[at - 1].value < value) {
          if (at < kAlternateBreadth) best[at] = best[at - 1];
          --at;
        }
        if (at < kAlternateBreadth) best[at] = {value, t3, t4, t5, t6, swap};
        count = std::min(count + 1, kAlternateBreadth);
      }
    }
  }
  for (std::size_t c = 0; c < count; ++c) {
    const Move& mv = best[c];
    const double closed = mv.value - Cost(mv.t6, t1);
    // The reversals stay inside the segment t2..t3 (or its complement).
    if (closed <= best_gain_ &&
        (forward ? FlipCost(t2, mv.t3) : FlipCost(mv.t3, t2)) > kMaxTentativeReversal) {
      continue;
    }
    const std::size_t mark = log_.size();
    if (mv.swap) {
      // t1 [t2..t5][t6..t3] t4 -> t1 [t6..t3][t2..t5] t4
      MoveSegment(t1, t2, mv.t5, mv.t6, mv.t3, mv.t4, t2);
    } else {
      // t1 [t2..t6][t5..t3] t4 -> t1 [t6..t2][t3..t5] t4
      Make2Opt(t1, t2, mv.t6, mv.t5);
      Make2Opt(t2, mv.t5, mv.t3, mv.t4);
    }
    if (closed > best_gain_) {
      best_gain_ = closed;
      best_mark_ = log_.size();
    }
    AddEdge(t2, mv.t3);
    AddEdge(mv.t4, mv.t5);
    LkStep(2, t1, mv.t6, mv.value);
    added_.pop_back();
    added_.pop_back();
    if (best_mark_ > mark) {
      best_alternate_ = true;
      return;
    }
    UndoTo(mark);
  }
}

template <class Tour>
bool PathSearch<Tour>::LinKernighan(std::size_t t1) {
  for (int dir = 0; dir < 2; ++dir) {
    const std::size_t t2 = dir == 0 ? Succ(t1) : Pred(t1);
    if (Fixed(t1, t2)) continue;
    const std::size_t mark = log_.size();
    best_gain_ = eps_;
    best_mark_ = mark;
    best_alternate_ = false;
    added_.clear();
    if (++chain_ == 0) {  // the stamps wrapped around: clear them
      std::fill(stamp_.begin(), stamp_.end(), 0);
      chain_ = 1;
    }
    LkStep(0, t1, t2, Cost(t1, t2));
    if (best_mark_ > mark) {
      UndoTo(best_mark_);  // drop the tentative steps past the best closing
      objective_delta_ -= best_gain_;
      ++counters_.improving_moves;
      if (best_alternate_) ++counters_.alternate_moves;
      for (std::size_t i = mark; i < log_.size(); ++i) {
        for (std::size_t node : log_[i]) Push(node);
      }
      return true;
    }
    UndoTo(mark);
  }
  return false;
}

template <class Tour>
absl::Status PathSearch<Tour>::Optimize(bool lk, internal::InterruptPoller& poller,
                                        Deadline& deadline) {
  while (head_ < queue_.size()) {
    EVASION_RETURN_IF_ERROR(poller.Tick());
    if (deadline.Expired()) return absl::OkStatus();
    const std::size_t t1 = queue_[head_++];
    queued_[t1] = 0;
    if (head_ > 4096 && head_ * 2 > queue_.size()) {
      queue_.erase(queue_.begin(), queue_.begin() + static_cast<std::ptrdiff_t>(head_));
      head_ = 0;
    }
    if (lk) {
      while (LinKernighan(t1) || OrOpt(t1)) {
      }
    } else {
      while (TwoOpt(t1) || OrOpt(t1)) Push(t1);
    }
    if (!in_kick_) log_.clear();  // outside a kick nothing is undone
  }
  queue_.clear();
  head_ = 0;
  return absl::OkStatus();
}

template <class Tour>
absl::Status PathSearch<Tour>::Kick(std::mt19937_64& rng, internal::InterruptPoller& poller,
                                    Deadline& deadline) {
  if (n_ < 5) return absl::OkStatus();  // x, A, B, C, y need distinct nodes
  ++counters_.kicks;
  // A local double bridge (Martin, Otto and Felten; Johnson and McGeoch's "A1 A2 A3 A4 ->
  // A2 A1 A4 A3"): three adjacent tour segments A, B, C of 1..kKickSegment nodes each after
  // a random x, x A B C y -> x C B A y. Four edges change and the exchange is
  // non-sequential, so no LK chain (nor LkAlternate's 3-opt step) undoes it in one move;
  // segments near in the tour are near in the plane, so the new edges are short. The
  // don't-look queue restarts at its 8 endpoints only. The earlier kick, a swap of two
  // adjacent segments (x A B y -> x B A y), is a sequential 3-opt move and gave longer
  // paths at equal CPU (docs/benchmarks.md).
  const std::size_t seg = std::min<std::size_t>(kKickSegment, (n_ - 2) / 3);
  const std::size_t x = rng() % n_;
  const std::size_t la = 1 + rng() % seg, lb = 1 + rng() % seg, lc = 1 + rng() % seg;
  auto walk = [&](std::size_t v, std::size_t steps) {
    for (std::size_t s = 0; s < steps; ++s) v = Succ(v);
    return v;
  };
  const std::size_t a1 = Succ(x), a2 = walk(x, la), b1 = Succ(a2), b2 = walk(a2, lb), c1 = Succ(b2),
                    c2 = walk(b2, lc), y = Succ(c2);
  if (y == x) return absl::OkStatus();
  // On small tours the segments are short and few; every other kick there is the swap of
  // two adjacent segments instead (x A B c1 -> x B A c1, a sequential 3-opt move), which
  // kept the Held-Karp test's sets (m <= 12) optimal where double bridges alone did not.
  const bool swap = n_ < kSmallTour && (rng() & 1) != 0;
  // No fixed edge may be cut; the dummy may sit inside a segment (its edges move with it).
  if (Fixed(x, a1) || Fixed(a2, b1) || Fixed(b2, c1) || (!swap && Fixed(c2, y))) {
    return absl::OkStatus();
  }
  const double delta =
      swap ? Cost(x, b1) + Cost(b2, a1) + Cost(a2, c1) - Cost(x, a1) - Cost(a2, b1) - Cost(b2, c1)
           : Cost(x, c1) + Cost(c2, b1) + Cost(b2, a1) + Cost(a2, y) - Cost(x, a1) - Cost(a2, b1) -
                 Cost(b2, c1) - Cost(c2, y);
  if (!std::isfinite(delta)) return absl::OkStatus();
  log_.clear();
  in_kick_ = true;
  const double before = objective_delta_;
  objective_delta_ += delta;
  if (swap) {
    MoveSegment(x, a1, a2, b1, b2, c1, a1);
    for (std::size_t node : {x, a1, a2, b1, b2, c1}) Push(node);
  } else {
    // x A B C y -> x C' B' A' y (the whole span reversed), then each segment turned back.
    Make2Opt(x, a1, c2, y);
    if (c1 != c2) Make2Opt(x, c2, c1, b2);
    if (b1 != b2) Make2Opt(c2, b2, b1, a2);
    if (a1 != a2) Make2Opt(b2, a2, a1, y);
    for (std::size_t node : {x, a1, a2, b1, b2, c1, c2, y}) Push(node);
  }
  absl::Status status = Optimize(true, poller, deadline);
  in_kick_ = false;
  if (!status.ok()) return status;
  if (objective_delta_ < before - eps_) {
    ++counters_.kicks_accepted;
  } else {
    UndoTo(0);
    objective_delta_ = before;
    // Nodes still queued after an expired deadline are not part of a local optimum any
    // more; they stay queued (harmless: the next Optimize revisits them).
  }
  log_.clear();
  return absl::OkStatus();
}

template class PathSearch<ArrayTour>;
template class PathSearch<TwoLevelTour>;

}  // namespace evasion::tour_internal
