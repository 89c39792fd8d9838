// SPDX-License-Identifier: Apache-2.0
// A cyclic tour as a two-level doubly-linked list (Fredman, Johnson, McGeoch and Ostheimer,
// "Data structures for traveling salesmen", J. Algorithms 18, 1995; the form used by
// Concorde's linkern and LKH): Next/Prev/Between in O(1), a path reversal in O(sqrt(n)), for
// the Lin-Kernighan search (emhp_search.h). Not thread-safe; a const object may be read from
// several threads.
//
// Representation (flat arrays, structure of arrays). The n nodes are cut into S segments of
// about G = max(8, 0.25 * sqrt(n)) consecutive tour nodes (S = 1 for n < 16). A node v has its
// segment seg_[v], a sequence number seq_[v] and two pointers link_[2v] ("internal next")
// and link_[2v + 1] ("internal prev"). A segment s has a reversed bit rev_[s], a rank
// rank_[s] (its place 0..S-1 in the cyclic order of segments), the nodes first_[s] and
// last_[s] with the smallest and the largest sequence number, its size and its neighbour
// segments snext_[s], sprev_[s] in the tour's direction. The tour's successor of v is
// link_[2v + rev_[seg_[v]]]: a segment is read backwards when its bit is set, and the
// pointers of a segment's end nodes lead into the neighbour segments, read with the bit of
// their own segment.
//
// Invariants (CheckInvariants tests all of them):
//  - snext_/sprev_ are inverse and rank_[snext_[s]] = rank_[s] + 1 mod S;
//  - inside a segment the sequence numbers are consecutive integers, increasing along the
//    internal next pointers from first_ to last_, and |seq| < seq_limit_ (a segment is
//    renumbered from 0 before a number would leave that range);
//  - every segment holds 1 to max_size_ = 4c nodes, c = ceil(n / S) (the size after Load). A
//    reversal never empties a segment (it moves the smaller part of a segment, or the part
//    away from a node that must stay a segment's head). When a move would grow a segment
//    past max_size_, the run of segments around it is widened until its mean size is at most
//    3c/2 and its nodes are spread evenly over it (O(its nodes), the tour unchanged); after
//    two such rebalances in one Reverse, or when the run would be every segment, the whole
//    list is rebuilt with equal segments, O(n).
//
// Cost: Next, Prev, Between O(1). Reverse: a path (or its complement) that lies inside one
// segment is reversed in place with its sequence numbers relabelled, O(its length) <= 4c
// (with S = 1, n < 16, always); otherwise the path's ends are made segment boundaries by
// moving the partial segments' nodes into the neighbour segments (O(c), the segment count
// stays S), and the shorter of the path's and the complement's runs of whole segments is
// reversed by flipping bits, swapping links and renumbering ranks, O(S / 2). So O(sqrt(n))
// per call, plus the rebalances and rebuilds when they happen; these are rare in practice
// (BM_TourReverseTwoLevel counts them) but no amortised bound is proved here. Load O(n).
// The group factor 0.25 is the fastest of those measured on LK-like reversals (mostly short
// paths, which favour short segments; long ones favour few segments).
#ifndef EVASION_TOUR_TWO_LEVEL_TOUR_H_
#define EVASION_TOUR_TWO_LEVEL_TOUR_H_

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace evasion::tour_internal {

class TwoLevelTour {
 public:
  static constexpr double kGroupFactor = 0.25;  // chosen with BM_TourReverseTwoLevelGroup

  TwoLevelTour() = default;
  // Segments of about group_factor * sqrt(n) nodes (at least 8). Default: kGroupFactor.
  explicit TwoLevelTour(double group_factor);

  // The tour visits order[0], order[1], ..., order[n-1] and back to order[0].
  // REQUIRES: order is a permutation of 0..n-1, 3 <= n < 2^32 (n = order.size()).
  void Load(const std::vector<std::size_t>& order);
  std::size_t size() const { return n_; }
  std::size_t Next(std::size_t v) const { return link_[2 * v + rev_[seg_[v]]]; }
  std::size_t Prev(std::size_t v) const { return link_[2 * v + 1 - rev_[seg_[v]]]; }
  // True when b is on the forward path a -> ... -> c (a and c included).
  bool Between(std::size_t a, std::size_t b, std::size_t c) const {
    const int64_t ka = Key(a), kb = Key(b), kc = Key(c);
    return ka <= kc ? ka <= kb && kb <= kc : kb >= ka || kb <= kc;
  }
  // Reverses the forward path from -> ... -> to: with p = Prev(from), q = Next(to) before,
  // the cycle afterwards has the edges (p, to) and (from, q) and the path's inner edges
  // unchanged. It may instead reverse the complement q ... p (the same cycle read the other
  // way round), so callers must not assume which direction is "forward" afterwards.
  // REQUIRES: the path is not the whole tour (Next(to) != from).
  void Reverse(std::size_t from, std::size_t to);
  // Nodes on the forward path from -> ... -> to, O(1): exact when both ends are in one
  // segment or in neighbour segments; across more segments the whole ones in between
  // count n / S each (their true sizes vary), which is what PathSearch's limit on
  // tentative flips needs.
  std::size_t Length(std::size_t from, std::size_t to) const {
    const uint32_t sa = seg_[from], sb = seg_[to];
    const int64_t ka = Key(from), kb = Key(to);
    if (sa == sb && ka <= kb) return static_cast<std::size_t>(kb - ka) + 1;
    if (sa == sb) return n_ + 1 - static_cast<std::size_t>(ka - kb);
    // Nodes from `from` to its segment's tail, and from the head of `to`'s segment to it.
    const auto tail = static_cast<std::size_t>(Key(Tail(sa)) - ka) + 1;
    const auto head = static_cast<std::size_t>(kb - Key(Head(sb))) + 1;
    const std::size_t whole = (rank_[sb] + segments_ - rank_[sa]) % segments_ - 1;
    return std::min(tail + head + whole * (n_ / segments_), n_);
  }
  // The order from `v` forwards (n nodes).
  std::vector<std::size_t> Order(std::size_t v) const;

  // Checks every invariant of the header comment, O(n); for tests.
  bool CheckInvariants() const;
  // Local rebalances and full rebuilds done since Load; for tests and benchmarks.
  std::size_t rebalances() const { return rebalances_; }
  std::size_t rebuilds() const { return rebuilds_; }

 private:
  friend class TwoLevelTourTestPeer;

  // Position of v in the tour's direction: the segment's rank, then the sequence number
  // read in the segment's direction; cyclically increasing along Next.
  int64_t Key(std::size_t v) const {
    const uint32_t s = seg_[v];
    const int64_t q = rev_[s] ? -static_cast<int64_t>(seq_[v]) : seq_[v];
    return (static_cast<int64_t>(rank_[s]) << 32) + q;
  }
  // The first and last node of segment s in the tour's direction.
  uint32_t Head(uint32_t s) const { return rev_[s] ? last_[s] : first_[s]; }
  uint32_t Tail(uint32_t s) const { return rev_[s] ? first_[s] : last_[s]; }
  // Sets the tour's successor (predecessor) pointer of v to w.
  void SetNext(uint32_t v, uint32_t w) { link_[2 * v + rev_[seg_[v]]] = w; }
  void SetPrev(uint32_t v, uint32_t w) { link_[2 * v + 1 - rev_[seg_[v]]] = w; }

  // Cuts the order into equal segments, ranks 0..S-1 from order[0].
  void Build(const std::vector<uint32_t>& order);
  // Rebuilds from the current order (a segment outgrew max_size_).
  void Rebuild();
  // Spreads the nodes of a run of segments around s evenly over it (header comment), or
  // rebuilds when the run would be every segment.
  void Rebalance(uint32_t s);
  // Renumbers segment s's sequence numbers from 0, O(size).
  void Renumber(uint32_t s);
  // Reverses in place the path from..to that lies inside one segment in its direction.
  void ReverseInSegment(uint32_t from, uint32_t to);
  // Reverses from..to, or its complement, in place when it lies inside one segment.
  bool ReverseIfInSegment(uint32_t from, uint32_t to);
  // Makes x the first node of its segment (in the tour's direction) by moving the nodes
  // before it into the previous segment or the nodes from it on into the next one. `keep`
  // is a node that must stay the first node of its segment. Returns false when a move did
  // not fit and it rebalanced (`local`) or rebuilt the list instead (boundaries are lost).
  bool MakeHead(uint32_t x, uint32_t keep, bool local);
  // Reverses the run of whole segments s1 ... sk (ranks increasing), not all S of them.
  void ReverseSegments(uint32_t s1, uint32_t sk);

  double group_factor_ = kGroupFactor;
  std::size_t n_ = 0;
  uint32_t segments_ = 0;
  uint32_t max_size_ = 0;
  int32_t seq_limit_ = 1 << 30;
  std::size_t rebalances_ = 0, rebuilds_ = 0;
  // Nodes.
  std::vector<uint32_t> link_;  // 2n: internal next, internal prev
  std::vector<uint32_t> seg_;
  std::vector<int32_t> seq_;
  // Segments.
  std::vector<uint8_t> rev_;
  std::vector<uint32_t> rank_, first_, last_, size_, snext_, sprev_;
  std::vector<uint32_t> scratch_;
};

}  // namespace evasion::tour_internal

#endif  // EVASION_TOUR_TWO_LEVEL_TOUR_H_
