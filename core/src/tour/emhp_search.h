// SPDX-License-Identifier: Apache-2.0
// Local search for the EMHP heuristic (evasion/tour.h): Lin-Kernighan-style variable-depth
// moves (chains of sequential 2-opt steps, with breadth at the first two levels on small
// tours, and Lin and Kernighan's alternate first step, a 3-opt move evaluated before it
// is applied), Or-opt segment insertion, k-nearest neighbour lists and don't-look bits (a
// work queue), and chained-LK kicks: local double bridges (three short adjacent segments
// in reverse order), each kept only if the local search after it shortens the path
// (Applegate, Cook and Rohe;
// Johnson and McGeoch). One object per solve; not thread-safe.
//
// The path is a cyclic tour of m + 1 nodes: the m points and a dummy node D whose edges to
// the start and to a fixed end are "fixed" (never removed) and cost 0; for a free end the
// edge D-i costs end_weight_y * y_i (shifted to be >= 0), so the tour cost is the path
// objective plus a constant, and every 2-opt move keeps a Hamiltonian path with its ends.
// The tour is a template parameter: ArrayTour (array_tour.h; a reversal flips the shorter
// side, O(min(len, n - len))) or TwoLevelTour (two_level_tour.h; O(sqrt n) flips), chosen
// by the point count (kTwoLevelMinPoints, emhp_internal.h). Every move is logged as 2-opt steps and
// can be undone exactly.
#ifndef EVASION_TOUR_EMHP_SEARCH_H_
#define EVASION_TOUR_EMHP_SEARCH_H_

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

#include "absl/status/status.h"
#include "evasion/model.h"
#include "internal/solvers.h"
#include "tour/array_tour.h"

namespace evasion::tour_internal {

// Stops the search at a wall-clock deadline (checked every few calls: steady_clock).
class Deadline {
 public:
  Deadline() = default;  // never expires
  explicit Deadline(std::chrono::steady_clock::time_point at) : at_(at), set_(true) {}
  bool Expired() {
    if (!set_ || expired_) return expired_;
    if (++calls_ % 4 != 0) return false;
    expired_ = std::chrono::steady_clock::now() >= at_;
    return expired_;
  }

 private:
  std::chrono::steady_clock::time_point at_{};
  bool set_ = false;
  bool expired_ = false;
  uint32_t calls_ = 0;
};

struct SearchCounters {
  std::size_t improving_moves = 0;  // committed LK chains and Or-opt moves
  std::size_t alternate_moves = 0;  // of those, LK chains that began with LkAlternate
  std::size_t kicks = 0;            // kicks tried
  std::size_t kicks_accepted = 0;   // kicks that ended with a shorter path
};

// `Tour` is ArrayTour (array_tour.h) or TwoLevelTour (two_level_tour.h): Next, Prev,
// Between, Length, Reverse and Order. Both are explicitly instantiated in emhp_search.cc.
template <class Tour>
class PathSearch {
 public:
  // `nbr` is the flat m*k neighbour list of NeighbourLists. `end` is kNone for a free end.
  PathSearch(const std::vector<Point>& pts, const std::vector<uint32_t>& nbr, std::size_t k,
             std::size_t start, std::size_t end, double end_weight_y);
  PathSearch(const PathSearch&) = delete;
  PathSearch& operator=(const PathSearch&) = delete;

  // REQUIRES: `path` is a Hamiltonian path from start (to end, when fixed).
  void Load(const std::vector<std::size_t>& path);
  // The current path, start first.
  std::vector<std::size_t> Path() const;

  // Marks every node for the next Optimize (clears all don't-look bits).
  void QueueAll();
  // Improves from the queued nodes until none is left (a local optimum), the deadline
  // expires (returns OK; the path is valid), or the interrupt fires (its status).
  // `lk` = false uses 2-opt + Or-opt only (the fast first descent).
  absl::Status Optimize(bool lk, internal::InterruptPoller& poller, Deadline& deadline);
  // One chained-LK step: a local double bridge, local search from its 8 endpoints, undone
  // unless the objective got shorter (also when the deadline expires inside it).
  absl::Status Kick(std::mt19937_64& rng, internal::InterruptPoller& poller, Deadline& deadline);

  const SearchCounters& counters() const { return counters_; }
  // Current tour cost minus the cost at Load (exact up to rounding).
  double objective_delta() const { return objective_delta_; }
  // Tour cost recomputed from the array (tests and debugging).
  double TourCost() const;

 private:
  std::size_t Succ(std::size_t a) const { return tour_.Next(a); }
  std::size_t Pred(std::size_t a) const { return tour_.Prev(a); }
  // Nodes of the shorter side of a reversal of the forward path from..to (on the two-level
  // list an estimate, exact for paths within one or two segments).
  std::size_t FlipCost(std::size_t from, std::size_t to) const {
    const std::size_t len = tour_.Length(from, to);
    return std::min(len, n_ - len);
  }
  // Edge cost, inline: it is called in every inner loop of the search.
  double Cost(std::size_t a, std::size_t b) const {
    if (a == d_ || b == d_) return DummyCost(a == d_ ? b : a);
    const double dx = pts_[a].x - pts_[b].x, dy = pts_[a].y - pts_[b].y;
    return std::sqrt(dx * dx + dy * dy);
  }
  // Cost of the edge between the dummy and node o.
  double DummyCost(std::size_t o) const;
  bool Fixed(std::size_t a, std::size_t b) const;
  void Push(std::size_t a);

  // Nodes Make2Opt(a, b, c, d) would move.
  std::size_t ReversalLength(std::size_t a, std::size_t b, std::size_t c, std::size_t d) const;
  // Removes (a,b),(c,d), adds (a,c),(b,d) and logs the step. REQUIRES: b = succ(a) and
  // d = succ(c), or b = pred(a) and d = pred(c).
  void Make2Opt(std::size_t a, std::size_t b, std::size_t c, std::size_t d);
  // Undoes logged steps back to log_.size() == mark.
  void UndoTo(std::size_t mark);
  // Moves the segment with ends a (outside neighbour pa) and b (outside neighbour nb)
  // between the adjacent nodes c and d, with end e next to c.
  void MoveSegment(std::size_t pa, std::size_t a, std::size_t b, std::size_t nb, std::size_t c,
                   std::size_t d, std::size_t e);

  bool TwoOpt(std::size_t t1);
  bool OrOpt(std::size_t t1);
  // Variable-depth chain from t1 (both tour directions); commits the best prefix.
  bool LinKernighan(std::size_t t1);
  void AddEdge(std::size_t a, std::size_t b) {
    added_.push_back({a, b});
    stamp_[a] = stamp_[b] = chain_;
  }
  // True when (a, b) was added earlier in the current chain (it may not be removed again).
  bool Added(std::size_t a, std::size_t b) const {
    if (stamp_[a] != chain_ || stamp_[b] != chain_) return false;
    for (const auto& e : added_) {
      if ((e[0] == a && e[1] == b) || (e[0] == b && e[1] == a)) return true;
    }
    return false;
  }
  // One level of the chain: the edge (t1, t2) is to be removed, `gain` is the sum of the
  // removed minus the added edges so far (without the closing edge t2-t1).
  void LkStep(int level, std::size_t t1, std::size_t t2, double gain);
  // Lin and Kernighan's alternate first step (the choice of t4 that does not close into a
  // tour, as in linkern and LKH): removing (t3, t4) with t4 = next(t3) cuts t2..t3 off as
  // a cycle, rejoined at once by (t4, t5) with t5 inside it and t6 either tour neighbour
  // of t5. The pair is a sequential 3-opt move (the segments t2..t5 and t6..t3 swap, or
  // both reverse in place) whose middle is no tour, so it is evaluated from the tour order
  // (Between queries) and applied only when it closes with a better gain or the
  // next level can pass the gain criterion; the chain goes on from t6 (level 2).
  void LkAlternate(std::size_t t1, std::size_t t2, double gain);

  const std::vector<Point>& pts_;
  const std::vector<uint32_t>& nbr_;
  const std::size_t k_, m_, n_, d_, start_, end_;
  std::vector<double> end_cost_;
  std::vector<double> nbr_cost_;  // Dist(i, nbr_[i * k + j])
  double eps_ = 0.0;
  Tour tour_;
  std::vector<std::size_t> queue_;
  std::size_t head_ = 0;
  std::vector<uint8_t> queued_;
  std::vector<std::array<std::size_t, 4>> log_;
  // LK chain state.
  std::vector<std::array<std::size_t, 2>> added_;
  // stamp_[v] == chain_: v is an end of an edge added in this chain (or was, before a
  // backtrack), so only then is added_ scanned.
  std::vector<uint32_t> stamp_;
  uint32_t chain_ = 0;
  double best_gain_ = 0.0;
  std::size_t best_mark_ = 0;
  bool best_alternate_ = false;  // the best closing so far began with LkAlternate
  double objective_delta_ = 0.0;
  bool in_kick_ = false;
  SearchCounters counters_;
};

}  // namespace evasion::tour_internal

#endif  // EVASION_TOUR_EMHP_SEARCH_H_
