// SPDX-License-Identifier: Apache-2.0
// The two-level doubly-linked list tour (two_level_tour.h).
#include "tour/two_level_tour.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace evasion::tour_internal {

TwoLevelTour::TwoLevelTour(double group_factor) : group_factor_(group_factor) {}

void TwoLevelTour::Load(const std::vector<std::size_t>& order) {
  scratch_.assign(order.begin(), order.end());
  rebalances_ = rebuilds_ = 0;
  Build(scratch_);
}

void TwoLevelTour::Build(const std::vector<uint32_t>& order) {
  n_ = order.size();
  const auto group = std::max<std::size_t>(
      8, static_cast<std::size_t>(std::lround(group_factor_ * std::sqrt(static_cast<double>(n_)))));
  segments_ = n_ < 16 ? 1 : static_cast<uint32_t>(std::max<std::size_t>(1, n_ / group));
  // Sizes are n / S rounded down or up; a segment may grow to 4 times the largest.
  max_size_ = segments_ == 1 ? static_cast<uint32_t>(n_)
                             : 4 * static_cast<uint32_t>((n_ + segments_ - 1) / segments_);
  link_.resize(2 * n_);
  seg_.resize(n_);
  seq_.resize(n_);
  rev_.assign(segments_, 0);
  rank_.resize(segments_);
  first_.resize(segments_);
  last_.resize(segments_);
  size_.resize(segments_);
  snext_.resize(segments_);
  sprev_.resize(segments_);
  for (std::size_t i = 0; i < n_; ++i) {
    const uint32_t v = order[i];
    link_[2 * v] = order[i + 1 == n_ ? 0 : i + 1];
    link_[2 * v + 1] = order[i == 0 ? n_ - 1 : i - 1];
  }
  for (uint32_t s = 0; s < segments_; ++s) {
    const std::size_t begin = n_ * s / segments_, end = n_ * (s + 1) / segments_;
    for (std::size_t i = begin; i < end; ++i) {
      seg_[order[i]] = s;
      seq_[order[i]] = static_cast<int32_t>(i - begin);
    }
    rank_[s] = s;
    first_[s] = order[begin];
    last_[s] = order[end - 1];
    size_[s] = static_cast<uint32_t>(end - begin);
    snext_[s] = s + 1 == segments_ ? 0 : s + 1;
    sprev_[s] = s == 0 ? segments_ - 1 : s - 1;
  }
}

void TwoLevelTour::Rebuild() {
  ++rebuilds_;
  scratch_.resize(n_);
  uint32_t v = first_[0];
  for (std::size_t i = 0; i < n_; ++i, v = static_cast<uint32_t>(Next(v))) scratch_[i] = v;
  Build(scratch_);
}

void TwoLevelTour::Rebalance(uint32_t s) {
  const uint32_t c = static_cast<uint32_t>((n_ + segments_ - 1) / segments_);
  const uint64_t target = c + c / 2;
  if (segments_ <= 4) {
    Rebuild();
    return;
  }
  uint32_t left = sprev_[s], right = snext_[s], count = 3;
  uint64_t total = uint64_t{size_[left]} + size_[s] + size_[right];
  while (total > target * count) {
    if (count + 2 >= segments_) {  // the run and its two outer neighbours would meet
      Rebuild();
      return;
    }
    left = sprev_[left];
    right = snext_[right];
    total += uint64_t{size_[left]} + size_[right];
    count += 2;
  }
  ++rebalances_;
  const uint32_t before = static_cast<uint32_t>(Prev(Head(left)));
  const uint32_t after = static_cast<uint32_t>(Next(Tail(right)));
  scratch_.resize(total);
  uint32_t v = Head(left);
  for (uint64_t i = 0; i < total; ++i, v = static_cast<uint32_t>(Next(v))) scratch_[i] = v;
  // The nodes outside keep their pointers: they lead to the same nodes as before.
  uint32_t t = left;
  for (uint32_t j = 0; j < count; ++j, t = snext_[t]) {
    const std::size_t begin = total * j / count, end = total * (j + 1) / count;
    rev_[t] = 0;
    first_[t] = scratch_[begin];
    last_[t] = scratch_[end - 1];
    size_[t] = static_cast<uint32_t>(end - begin);
    for (std::size_t i = begin; i < end; ++i) {
      const uint32_t w = scratch_[i];
      seg_[w] = t;
      seq_[w] = static_cast<int32_t>(i - begin);
      link_[2 * w] = i + 1 < total ? scratch_[i + 1] : after;
      link_[2 * w + 1] = i > 0 ? scratch_[i - 1] : before;
    }
  }
}

void TwoLevelTour::Renumber(uint32_t s) {
  uint32_t v = first_[s];
  for (uint32_t i = 0; i < size_[s]; ++i, v = link_[2 * v]) seq_[v] = static_cast<int32_t>(i);
}

std::vector<std::size_t> TwoLevelTour::Order(std::size_t v) const {
  std::vector<std::size_t> out(n_);
  for (std::size_t i = 0; i < n_; ++i, v = Next(v)) out[i] = v;
  return out;
}

void TwoLevelTour::ReverseInSegment(uint32_t from, uint32_t to) {
  const uint32_t s = seg_[from];
  // i .. j in the internal direction (increasing sequence numbers).
  const uint32_t i = rev_[s] ? to : from, j = rev_[s] ? from : to;
  const uint32_t a = link_[2 * i + 1], b = link_[2 * j];
  const int32_t hi = seq_[j];
  int32_t q = hi;
  for (uint32_t v = i;; v = link_[2 * v + 1]) {  // the swapped internal next
    std::swap(link_[2 * v], link_[2 * v + 1]);
    seq_[v] = q--;
    if (v == j) break;
  }
  link_[2 * j + 1] = a;
  link_[2 * i] = b;
  if (a == b) {
    std::swap(link_[2 * a], link_[2 * a + 1]);
  } else {
    link_[2 * a + (link_[2 * a] == i ? 0 : 1)] = j;
    link_[2 * b + (link_[2 * b] == j ? 0 : 1)] = i;
  }
  if (first_[s] == i) first_[s] = j;
  if (last_[s] == j) last_[s] = i;
}

bool TwoLevelTour::MakeHead(uint32_t x, uint32_t keep, bool local) {
  const uint32_t s = seg_[x], h = Head(s);
  if (h == x) return true;
  const uint32_t before = static_cast<uint32_t>(rev_[s] ? seq_[h] - seq_[x] : seq_[x] - seq_[h]);
  const uint32_t after = size_[s] - before;
  const uint32_t prev_seg = sprev_[s], next_seg = snext_[s];
  // Moving the nodes before x appends them to prev_seg (its head stays); moving x onwards
  // prepends them to next_seg. `keep` must stay a head: it may be h or next_seg's head.
  const bool can_before = keep != h && size_[prev_seg] + before <= max_size_;
  const bool can_after = keep != Head(next_seg) && size_[next_seg] + after <= max_size_;
  const bool move_before = can_before && (before <= after || !can_after);
  if (!move_before && !can_after) {
    if (local) {
      Rebalance(s);
    } else {
      Rebuild();
    }
    return false;
  }
  if (move_before) {
    const uint32_t t = prev_seg;
    uint32_t v = h;
    for (uint32_t k = 0; k < before; ++k) {
      const auto next = static_cast<uint32_t>(Next(v));
      if (rev_[t] ? seq_[first_[t]] <= 1 - seq_limit_ : seq_[last_[t]] >= seq_limit_ - 1) {
        Renumber(t);
      }
      if (rev_[t] != rev_[s]) std::swap(link_[2 * v], link_[2 * v + 1]);
      seg_[v] = t;
      if (rev_[t]) {
        seq_[v] = seq_[first_[t]] - 1;
        first_[t] = v;
      } else {
        seq_[v] = seq_[last_[t]] + 1;
        last_[t] = v;
      }
      ++size_[t];  // before the next Renumber(t)
      v = next;
    }
    (rev_[s] ? last_[s] : first_[s]) = x;
    size_[s] -= before;
  } else {
    const uint32_t t = next_seg;
    const auto new_tail = static_cast<uint32_t>(Prev(x));
    uint32_t v = Tail(s);
    for (uint32_t k = 0; k < after; ++k) {
      const auto prev = static_cast<uint32_t>(Prev(v));
      if (rev_[t] ? seq_[last_[t]] >= seq_limit_ - 1 : seq_[first_[t]] <= 1 - seq_limit_) {
        Renumber(t);
      }
      if (rev_[t] != rev_[s]) std::swap(link_[2 * v], link_[2 * v + 1]);
      seg_[v] = t;
      if (rev_[t]) {
        seq_[v] = seq_[last_[t]] + 1;
        last_[t] = v;
      } else {
        seq_[v] = seq_[first_[t]] - 1;
        first_[t] = v;
      }
      ++size_[t];
      v = prev;
    }
    (rev_[s] ? first_[s] : last_[s]) = new_tail;
    size_[s] -= after;
  }
  return true;
}

void TwoLevelTour::ReverseSegments(uint32_t s1, uint32_t sk) {
  const uint32_t before = sprev_[s1], after = snext_[sk];
  const uint32_t from = Head(s1), to = Tail(sk), p = Tail(before), q = Head(after);
  const uint32_t r1 = rank_[s1];
  const uint32_t k = (rank_[sk] + segments_ - r1) % segments_ + 1;
  uint32_t s = s1;
  for (uint32_t t = 0; t < k; ++t) {
    const uint32_t next = snext_[s];
    rev_[s] ^= 1;
    std::swap(snext_[s], sprev_[s]);
    rank_[s] = (r1 + k - 1 - t) % segments_;
    s = next;
  }
  snext_[before] = sk;
  sprev_[sk] = before;
  snext_[s1] = after;
  sprev_[after] = s1;
  SetNext(p, to);
  SetPrev(to, p);
  SetNext(from, q);
  SetPrev(q, from);
}

bool TwoLevelTour::ReverseIfInSegment(uint32_t from, uint32_t to) {
  if (seg_[from] == seg_[to] && Key(from) <= Key(to)) {
    ReverseInSegment(from, to);
    return true;
  }
  const auto q = static_cast<uint32_t>(Next(to)), p = static_cast<uint32_t>(Prev(from));
  if (seg_[q] == seg_[p] && Key(q) <= Key(p)) {  // the complement lies in one segment
    ReverseInSegment(q, p);
    return true;
  }
  return false;
}

void TwoLevelTour::Reverse(std::size_t from_node, std::size_t to_node) {
  const auto from = static_cast<uint32_t>(from_node), to = static_cast<uint32_t>(to_node);
  if (from == to) return;
  const auto none = static_cast<uint32_t>(n_);
  for (int attempt = 0;; ++attempt) {
    if (ReverseIfInSegment(from, to)) return;
    // Here S >= 2 (with one segment the path or its complement does not wrap). The loop
    // ends: the third attempt rebuilds if it must, and after a rebuild every segment has
    // c = ceil(n / S) nodes or fewer, the first move leaves at most 2c - 1 in a segment and
    // the second at most (2c - 1) + (2c - 2) < max_size_ = 4c.
    const bool local = attempt < 2;
    if (!MakeHead(from, none, local)) continue;  // start again
    // A short path across a boundary often lies in one segment now.
    if (ReverseIfInSegment(from, to)) return;
    const auto q = static_cast<uint32_t>(Next(to)), p = static_cast<uint32_t>(Prev(from));
    if (!MakeHead(q, from, local)) continue;
    const uint32_t s1 = seg_[from], sk = seg_[to];
    const uint32_t k = (rank_[sk] + segments_ - rank_[s1]) % segments_ + 1;
    if (2 * k <= segments_) {
      ReverseSegments(s1, sk);
    } else {
      ReverseSegments(seg_[q], seg_[p]);
    }
    return;
  }
}

bool TwoLevelTour::CheckInvariants() const {
  if (n_ < 3 || segments_ == 0) return false;
  std::vector<uint8_t> seen(n_, 0);
  std::size_t total = 0;
  uint32_t s = 0;
  for (uint32_t r = 0; r < segments_; ++r, s = snext_[s]) {
    if (sprev_[snext_[s]] != s || snext_[sprev_[s]] != s) return false;
    if (rank_[snext_[s]] != (rank_[s] + 1) % segments_) return false;
    if (size_[s] == 0 || size_[s] > max_size_) return false;
    uint32_t v = first_[s];
    for (uint32_t i = 0; i < size_[s]; ++i) {
      if (v >= n_ || seen[v] || seg_[v] != s) return false;
      if (seq_[v] != seq_[first_[s]] + static_cast<int32_t>(i)) return false;
      if (seq_[v] >= seq_limit_ || seq_[v] <= -seq_limit_) return false;
      seen[v] = 1;
      if (i + 1 == size_[s] && v != last_[s]) return false;
      v = link_[2 * v];
    }
    if (Next(Tail(s)) != Head(snext_[s]) || Prev(Head(snext_[s])) != Tail(s)) return false;
    total += size_[s];
  }
  if (s != 0 || total != n_) return false;
  for (std::size_t v = 0; v < n_; ++v) {
    if (Prev(Next(v)) != v || Next(Prev(v)) != v) return false;
  }
  return true;
}

}  // namespace evasion::tour_internal
