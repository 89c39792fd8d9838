// SPDX-License-Identifier: Apache-2.0
// A cyclic tour of n nodes as an array with its inverse (node -> position): Next, Prev and
// Between in O(1), Reverse in O(min(len, n - len)) by flipping the shorter side (which
// reads the cycle the other way round). The tour of PathSearch (emhp_search.h) for small
// point sets, where its flips are shorter than a two-level list's fixed costs
// (two_level_tour.h has the same interface; the crossover is measured in
// docs/benchmarks.md). Value type; not thread-safe.
#ifndef EVASION_TOUR_ARRAY_TOUR_H_
#define EVASION_TOUR_ARRAY_TOUR_H_

#include <cstddef>
#include <utility>
#include <vector>

namespace evasion::tour_internal {

class ArrayTour {
 public:
  // The tour visits order[0], order[1], ..., order[n-1] and back to order[0].
  // REQUIRES: order is a permutation of 0..n-1, n >= 3.
  void Load(const std::vector<std::size_t>& order) {
    n_ = order.size();
    tour_ = order;
    pos_.assign(n_, 0);
    for (std::size_t i = 0; i < n_; ++i) pos_[tour_[i]] = i;
  }
  std::size_t size() const { return n_; }
  std::size_t Next(std::size_t v) const { return tour_[pos_[v] + 1 == n_ ? 0 : pos_[v] + 1]; }
  std::size_t Prev(std::size_t v) const { return tour_[pos_[v] == 0 ? n_ - 1 : pos_[v] - 1]; }
  // True when b is on the forward path a -> ... -> c (a and c included).
  bool Between(std::size_t a, std::size_t b, std::size_t c) const {
    const std::size_t pa = pos_[a], pb = pos_[b], pc = pos_[c];
    return pa <= pc ? pa <= pb && pb <= pc : pb >= pa || pb <= pc;
  }
  // Nodes on the forward path from -> ... -> to (both included).
  std::size_t Length(std::size_t from, std::size_t to) const {
    return (pos_[to] + n_ - pos_[from]) % n_ + 1;
  }
  // Reverses the forward path from -> ... -> to, or its complement when that is shorter
  // (the same cycle, read the other way round). REQUIRES: Next(to) != from.
  void Reverse(std::size_t from, std::size_t to) {
    std::size_t i = pos_[from], j = pos_[to];
    std::size_t len = (j + n_ - i) % n_ + 1;
    if (2 * len > n_) {
      const std::size_t ni = (j + 1) % n_, nj = (i + n_ - 1) % n_;
      i = ni;
      j = nj;
      len = n_ - len;
    }
    for (std::size_t s = 0; s < len / 2; ++s) {
      std::swap(tour_[i], tour_[j]);
      pos_[tour_[i]] = i;
      pos_[tour_[j]] = j;
      i = i + 1 == n_ ? 0 : i + 1;
      j = j == 0 ? n_ - 1 : j - 1;
    }
  }
  // The order from `v` forwards (n nodes).
  std::vector<std::size_t> Order(std::size_t v) const {
    std::vector<std::size_t> out;
    out.reserve(n_);
    for (std::size_t i = 0, p = pos_[v]; i < n_; ++i, p = p + 1 == n_ ? 0 : p + 1) {
      out.push_back(tour_[p]);
    }
    return out;
  }

 private:
  std::size_t n_ = 0;
  std::vector<std::size_t> tour_, pos_;
};

}  // namespace evasion::tour_internal

#endif  // EVASION_TOUR_ARRAY_TOUR_H_
