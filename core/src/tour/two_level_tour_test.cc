// SPDX-License-Identifier: Apache-2.0
// The two-level list tour (two_level_tour.h) against a naive reference, a std::vector cycle
// whose reversal is std::reverse of the path: seeded random loops of reversals (short,
// long, through the segment of rank 0, repeated pairs, 2-opt moves) for n from 3 to 10007,
// after which both hold the same undirected cycle, Next and Prev are inverse, Between
// agrees with the reference read in the list's direction and the internal invariants hold.
// Also with tiny sequence-number ranges (renumbering) and tight segment sizes (rebuilds).
#include "tour/two_level_tour.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <random>
#include <vector>

#include "gtest/gtest.h"

namespace evasion::tour_internal {

// Reaches the private state that the tests squeeze: the sequence-number range, the largest
// segment size and the head of the segment of rank 0.
class TwoLevelTourTestPeer {
 public:
  static void SetSeqLimit(TwoLevelTour& t, int32_t limit) { t.seq_limit_ = limit; }
  static uint32_t MaxSize(const TwoLevelTour& t) { return t.max_size_; }
  static void SetMaxSize(TwoLevelTour& t, uint32_t size) { t.max_size_ = size; }
  static uint32_t LargestSegment(const TwoLevelTour& t) {
    return *std::max_element(t.size_.begin(), t.size_.end());
  }
  // Segments from a's to c's in the tour's direction (0: the same segment).
  static uint32_t SegmentsApart(const TwoLevelTour& t, std::size_t a, std::size_t c) {
    return (t.rank_[t.seg_[c]] + t.segments_ - t.rank_[t.seg_[a]]) % t.segments_;
  }
  static std::size_t RankZeroHead(const TwoLevelTour& t) {
    for (uint32_t s = 0; s < t.segments_; ++s) {
      if (t.rank_[s] == 0) return t.Head(s);
    }
    return 0;
  }
};

namespace {

using Peer = TwoLevelTourTestPeer;

// The reference: the cycle as an array with its inverse.
class NaiveCycle {
 public:
  explicit NaiveCycle(const std::vector<std::size_t>& order) : order_(order), pos_(order.size()) {
    for (std::size_t i = 0; i < order_.size(); ++i) pos_[order_[i]] = i;
  }
  std::size_t size() const { return order_.size(); }
  std::size_t Next(std::size_t v) const { return order_[(pos_[v] + 1) % size()]; }
  std::size_t Prev(std::size_t v) const { return order_[(pos_[v] + size() - 1) % size()]; }
  // b on the path a -> ... -> c in the reference's direction (forward) or the other one.
  bool Between(std::size_t a, std::size_t b, std::size_t c, bool forward) const {
    const std::size_t n = size();
    if (!forward) std::swap(a, c);
    return (pos_[b] + n - pos_[a]) % n <= (pos_[c] + n - pos_[a]) % n;
  }
  void Reverse(std::size_t from, std::size_t to) {
    const std::size_t n = size(), i = pos_[from];
    const std::size_t len = (pos_[to] + n - i) % n + 1;
    if (i + len <= n) {
      std::reverse(order_.begin() + static_cast<std::ptrdiff_t>(i),
                   order_.begin() + static_cast<std::ptrdiff_t>(i + len));
    } else {  // rotate the path to the front, reverse it there
      std::rotate(order_.begin(), order_.begin() + static_cast<std::ptrdiff_t>(i), order_.end());
      std::reverse(order_.begin(), order_.begin() + static_cast<std::ptrdiff_t>(len));
    }
    for (std::size_t k = 0; k < n; ++k) pos_[order_[k]] = k;
  }
  std::size_t At(std::size_t i) const { return order_[i]; }
  // Nodes on the path a -> ... -> c in the reference's direction or the other one.
  std::size_t Length(std::size_t a, std::size_t c, bool forward) const {
    const std::size_t n = size();
    return (forward ? pos_[c] + n - pos_[a] : pos_[a] + n - pos_[c]) % n + 1;
  }

 private:
  std::vector<std::size_t> order_, pos_;
};

std::vector<std::size_t> RandomOrder(std::size_t n, std::mt19937_64& rng) {
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  return order;
}

// Same undirected cycle, Next/Prev inverse, Between as the reference in the list's direction
// (for `triples` random triples), and the invariants.
::testing::AssertionResult Agrees(const TwoLevelTour& t, const NaiveCycle& ref,
                                  std::mt19937_64& rng, int triples) {
  const std::size_t n = ref.size();
  if (t.size() != n) return ::testing::AssertionFailure() << "size " << t.size();
  if (!t.CheckInvariants()) return ::testing::AssertionFailure() << "invariants broken";
  for (std::size_t v = 0; v < n; ++v) {
    const std::size_t a = t.Next(v), b = t.Prev(v), x = ref.Next(v), y = ref.Prev(v);
    if (!((a == x && b == y) || (a == y && b == x))) {
      return ::testing::AssertionFailure() << "neighbours of " << v << " differ";
    }
    if (t.Prev(a) != v || t.Next(b) != v) {
      return ::testing::AssertionFailure() << "Next/Prev not inverse at " << v;
    }
  }
  const bool forward = t.Next(ref.At(0)) == ref.At(1);
  const std::vector<std::size_t> order = t.Order(ref.At(0));
  for (std::size_t i = 0; i < n; ++i) {
    if (order[i] != ref.At(forward ? i : (n - i) % n)) {
      return ::testing::AssertionFailure() << "Order differs at " << i;
    }
  }
  std::uniform_int_distribution<std::size_t> node(0, n - 1);
  for (int k = 0; k < triples; ++k) {
    const std::size_t a = node(rng), b = node(rng), c = node(rng);
    if (t.Between(a, b, c) != ref.Between(a, b, c, forward)) {
      return ::testing::AssertionFailure() << "Between(" << a << ", " << b << ", " << c << ")";
    }
    // Length: exact within a segment and between neighbour segments (also when the path
    // wraps once around the tour inside one segment), else off by at most the whole
    // segments' deviation from n / S each.
    const std::size_t want = ref.Length(a, c, forward), got = t.Length(a, c);
    const uint32_t apart = Peer::SegmentsApart(t, a, c);
    const bool exact = apart <= 1;
    if (got < 1 || got > n || (exact && got != want) ||
        (apart > 1 && got + (apart - 1) * Peer::MaxSize(t) < want) ||
        (apart > 1 && got > want + (apart - 1) * Peer::MaxSize(t))) {
      return ::testing::AssertionFailure()
             << "Length(" << a << ", " << c << ") = " << got << ", want " << want << " (" << apart
             << " segments apart)";
    }
  }
  return ::testing::AssertionSuccess();
}

// Reverses the forward path from..to of `t` in both; the reference reads it the other way
// round when the list runs against it.
void ReverseBoth(TwoLevelTour& t, NaiveCycle& ref, std::size_t from, std::size_t to) {
  const bool forward = t.Next(ref.At(0)) == ref.At(1);
  t.Reverse(from, to);
  if (forward) {
    ref.Reverse(from, to);
  } else {
    ref.Reverse(to, from);
  }
}

std::size_t Walk(const TwoLevelTour& t, std::size_t v, std::size_t steps) {
  for (std::size_t i = 0; i < steps; ++i) v = t.Next(v);
  return v;
}

// `ops` random reversals on n nodes, checked every `every` steps (and at the end).
void RandomReversals(TwoLevelTour& t, std::size_t n, int ops, int every, uint64_t seed,
                     bool tight_segments = false) {
  std::mt19937_64 rng(seed);
  const std::vector<std::size_t> order = RandomOrder(n, rng);
  t.Load(order);
  NaiveCycle ref(order);
  ASSERT_TRUE(Agrees(t, ref, rng, 50));
  std::uniform_int_distribution<std::size_t> node(0, n - 1);
  std::uniform_int_distribution<int> kind(0, 5);
  std::size_t last_from = 0, last_to = 1 % n;
  for (int op = 0; op < ops; ++op) {
    if (tight_segments) {
      // The largest segment right now plus one: most moves must rebuild.
      Peer::SetMaxSize(t, Peer::LargestSegment(t) + 1);
    }
    std::size_t from = node(rng), to = from;
    const std::size_t short_len = std::min<std::size_t>(n - 2, 1 + node(rng) % 12);
    switch (kind(rng)) {
      case 0:  // anywhere
        to = node(rng);
        break;
      case 1:  // short, as in LK with near neighbours
        to = Walk(t, from, short_len);
        break;
      case 2:  // long: all but a few nodes
        to = Walk(t, from, n - 2 - short_len % (n - 2));
        break;
      case 3:  // starting just before the segment of rank 0, so the path wraps past it
        from = Peer::RankZeroHead(t);
        for (std::size_t i = 0; i < short_len; ++i) from = t.Prev(from);
        to = Walk(t, from, short_len + node(rng) % (n - short_len - 1));
        break;
      case 4:  // the same pair again
        from = last_from;
        to = last_to;
        break;
      default: {  // a 2-opt move as the search makes it: Reverse(b, c) gives (a,c), (b,d)
        const std::size_t a = from, b = t.Next(a), c = node(rng), d = t.Next(c);
        if (c == a) break;
        ReverseBoth(t, ref, b, c);
        const bool ac = t.Next(a) == c || t.Prev(a) == c;
        const bool bd = t.Next(b) == d || t.Prev(b) == d;
        ASSERT_TRUE(ac && bd) << "2-opt at n=" << n << " op " << op;
        from = to;  // done
        break;
      }
    }
    if (from != to && t.Next(to) != from) {
      ReverseBoth(t, ref, from, to);
      last_from = from;
      last_to = to;
    }
    if (op % every == 0 || op + 1 == ops) {
      ASSERT_TRUE(Agrees(t, ref, rng, 20)) << "n=" << n << " op " << op << " seed " << seed;
    }
  }
}

class TwoLevelTourSizes : public ::testing::TestWithParam<std::size_t> {};

TEST_P(TwoLevelTourSizes, RandomReversalsMatchTheNaiveCycle) {
  const std::size_t n = GetParam();
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    TwoLevelTour t;
    RandomReversals(t, n, 3000, n > 1000 ? 25 : 1, seed * 1000 + n);
  }
}

TEST_P(TwoLevelTourSizes, OtherGroupSizesAlsoMatch) {
  const std::size_t n = GetParam();
  for (const double factor : {0.25, 2.0}) {
    TwoLevelTour t(factor);
    RandomReversals(t, n, 1500, n > 1000 ? 25 : 1, 77 + n);
  }
}

TEST_P(TwoLevelTourSizes, TinySequenceRangesAreRenumbered) {
  const std::size_t n = GetParam();
  std::mt19937_64 rng(9 + n);
  TwoLevelTour t;
  t.Load(RandomOrder(n, rng));
  // A few numbers beyond the largest segment, so the ends renumber all the time (Load keeps
  // the limit).
  Peer::SetSeqLimit(t, static_cast<int32_t>(Peer::MaxSize(t)) + 3);
  RandomReversals(t, n, 2000, n > 1000 ? 25 : 1, 11 + n);
}

TEST_P(TwoLevelTourSizes, TightSegmentsRebuildAndStayCorrect) {
  const std::size_t n = GetParam();
  TwoLevelTour t;
  RandomReversals(t, n, 1000, n > 1000 ? 25 : 1, 21 + n, /*tight_segments=*/true);
  if (n >= 16) {
    EXPECT_GT(t.rebuilds(), 0u);
  }
  if (n >= 100) {
    EXPECT_GT(t.rebalances(), 0u);
  }
}

INSTANTIATE_TEST_SUITE_P(Sizes, TwoLevelTourSizes,
                         ::testing::Values(3, 4, 5, 7, 16, 17, 100, 1000, 10007));

TEST(TwoLevelTour, LoadReadsTheOrderForwards) {
  const std::vector<std::size_t> order = {4, 2, 0, 3, 1};
  TwoLevelTour t;
  t.Load(order);
  EXPECT_EQ(t.size(), 5u);
  EXPECT_EQ(t.Order(4), order);
  EXPECT_EQ(t.Next(1), 4u);
  EXPECT_EQ(t.Prev(4), 1u);
  EXPECT_TRUE(t.Between(3, 4, 2));
  EXPECT_FALSE(t.Between(3, 2, 1));
  EXPECT_TRUE(t.Between(0, 0, 0));
  EXPECT_FALSE(t.Between(0, 3, 0));
}

TEST(TwoLevelTour, TwoOptOnALargeTourGivesTheNewEdges) {
  std::mt19937_64 rng(3);
  const std::size_t n = 5000;
  TwoLevelTour t;
  t.Load(RandomOrder(n, rng));
  std::uniform_int_distribution<std::size_t> node(0, n - 1);
  for (int k = 0; k < 2000; ++k) {
    const std::size_t a = node(rng), b = t.Next(a), c = node(rng), d = t.Next(c);
    if (c == a || c == b || d == a) continue;
    t.Reverse(b, c);
    const bool ac = t.Next(a) == c || t.Prev(a) == c;
    const bool bd = t.Next(b) == d || t.Prev(b) == d;
    ASSERT_TRUE(ac && bd) << k;
    // (a, b) and (c, d) are gone.
    ASSERT_FALSE(t.Next(a) == b || t.Prev(a) == b) << k;
  }
  EXPECT_TRUE(t.CheckInvariants());
}

}  // namespace
}  // namespace evasion::tour_internal
