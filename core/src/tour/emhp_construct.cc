// SPDX-License-Identifier: Apache-2.0
// EMHP construction (emhp_internal.h): k-d tree neighbour lists and the greedy-edge path.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "evasion/checks.h"
#include "nanoflann.hpp"
#include "tour/emhp_internal.h"

namespace evasion::tour_internal {
namespace {

// ---- k-d tree neighbour lists ------------------------------------------------------

struct Cloud {
  const Point* pts;
  std::size_t n;
  std::size_t kdtree_get_point_count() const { return n; }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const {
    return dim == 0 ? pts[i].x : pts[i].y;
  }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};
using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Cloud>,
                                                   Cloud, 2, uint32_t>;

// ---- greedy-edge construction ------------------------------------------------------

struct UnionFind {
  std::vector<std::size_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  std::size_t Find(std::size_t a) {
    while (parent[a] != a) {
      parent[a] = parent[parent[a]];
      a = parent[a];
    }
    return a;
  }
};

// Index of cell (x, y) along the Hilbert curve of order 16 (the classic iterative
// xy-to-d conversion with quadrant rotation).
uint64_t HilbertIndex(uint32_t x, uint32_t y) {
  uint64_t d = 0;
  for (uint32_t s = 1u << 15; s > 0; s >>= 1) {
    const uint32_t rx = (x & s) ? 1 : 0, ry = (y & s) ? 1 : 0;
    d += static_cast<uint64_t>(s) * s * ((3 * rx) ^ ry);
    if (ry == 0) {
      if (rx == 1) {
        x = s - 1 - (x & (s - 1));
        y = s - 1 - (y & (s - 1));
      }
      std::swap(x, y);
    }
    x &= s - 1;
    y &= s - 1;
  }
  return d;
}

}  // namespace

std::vector<std::size_t> HilbertOrder(const std::vector<Point>& pts) {
  const Box box = BoundingBox(pts);
  // Cells of 2^16 per side; a degenerate or non-finite extent puts every point in cell 0.
  auto cell = [](double v, double lo, double hi) -> uint32_t {
    const double t = (v - lo) / (hi - lo) * 65535.0;
    return std::isfinite(t) && t > 0.0 ? static_cast<uint32_t>(std::min(t, 65535.0)) : 0;
  };
  std::vector<std::pair<uint64_t, std::size_t>> keyed(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    keyed[i] = {
        HilbertIndex(cell(pts[i].x, box.xmin, box.xmax), cell(pts[i].y, box.ymin, box.ymax)), i};
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<std::size_t> order(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) order[i] = keyed[i].second;
  return order;
}

std::vector<uint32_t> NeighbourLists(const std::vector<Point>& pts, std::size_t k) {
  const std::size_t m = pts.size();
  std::vector<uint32_t> out(m * k);
  Cloud cloud{pts.data(), m};
  KdTree tree(2, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  std::vector<uint32_t> idx(k + 1);
  std::vector<double> d2(k + 1);
  std::vector<std::pair<double, uint32_t>> cand;
  cand.reserve(k + 1);
  for (std::size_t i = 0; i < m; ++i) {
    const double q[2] = {pts[i].x, pts[i].y};
    const std::size_t got = tree.knnSearch(q, k + 1, idx.data(), d2.data());
    cand.clear();
    for (std::size_t j = 0; j < got; ++j) {
      if (idx[j] != i) cand.emplace_back(d2[j], idx[j]);
    }
    std::sort(cand.begin(), cand.end());
    // With coordinates near the range of double the squared distances overflow and the
    // tree can return no other point at all (fuzz_proto_request: cand.back() of an empty
    // list); then other indices stand in, so that every list names k points other than i.
    for (std::size_t j = 0; j < k; ++j) {
      out[i * k + j] = j < cand.size() ? cand[j].second
                       : !cand.empty() ? cand.back().second
                                       : static_cast<uint32_t>((i + 1 + j) % m);
    }
  }
  return out;
}

absl::StatusOr<std::vector<std::size_t>> GreedyPath(const std::vector<Point>& pts,
                                                    const std::vector<uint32_t>& nbr, std::size_t k,
                                                    std::size_t start, std::size_t end,
                                                    internal::InterruptPoller& poller) {
  const std::size_t m = pts.size();
  // Every candidate edge once: (i, b) from i's list, unless i > b and b's list names i
  // too. Sorted by a 64-bit key, the length as a float (its bits order like the value for
  // lengths >= 0) over the edge's index, so ties are broken by index and the sort is a
  // plain integer sort (three times faster than sorting records by (length, a, b)).
  std::vector<std::array<uint32_t, 2>> ends;
  ends.reserve(m * k / 2 + m);
  std::vector<uint64_t> keys;
  keys.reserve(m * k / 2 + m);
  for (std::size_t i = 0; i < m; ++i) {
    for (std::size_t j = 0; j < k; ++j) {
      const uint32_t b = nbr[i * k + j];
      if (b == i) continue;
      if (b < i) {
        const uint32_t* list = &nbr[b * k];
        if (std::find(list, list + k, static_cast<uint32_t>(i)) != list + k) continue;
      }
      const float len = static_cast<float>(Dist(pts[i], pts[b]));
      uint32_t bits = 0;
      std::memcpy(&bits, &len, sizeof bits);
      if (!(len >= 0.0f)) bits = 0x7f800000u;  // NaN (coordinates near overflow): last
      keys.push_back(static_cast<uint64_t>(bits) << 32 | ends.size());
      ends.push_back({static_cast<uint32_t>(i), b});
    }
  }
  std::sort(keys.begin(), keys.end());
  EVASION_RETURN_IF_ERROR(poller.Tick(keys.size()));

  std::vector<std::array<std::size_t, 2>> adj(m, {kNone, kNone});
  std::vector<uint8_t> deg(m, 0);
  auto max_deg = [&](std::size_t i) { return (i == start || i == end) ? 1 : 2; };
  UnionFind uf(m);
  for (const uint64_t key : keys) {
    const std::size_t ea = ends[key & 0xffffffffu][0], eb = ends[key & 0xffffffffu][1];
    if (deg[ea] >= max_deg(ea) || deg[eb] >= max_deg(eb)) continue;
    const std::size_t ra = uf.Find(ea), rb = uf.Find(eb);
    if (ra == rb) continue;
    if (end != kNone) {
      const std::size_t fs = uf.Find(start), fe = uf.Find(end);
      if ((ra == fs && rb == fe) || (ra == fe && rb == fs)) continue;
    }
    adj[ea][deg[ea]++] = eb;
    adj[eb][deg[eb]++] = ea;
    uf.parent[ra] = rb;
  }

  std::vector<std::size_t> path;
  path.reserve(m);
  std::vector<uint8_t> used_fragment(m, 0);  // by union-find root
  auto append_from = [&](std::size_t q) {
    std::size_t prev = kNone, cur = q;
    while (cur != kNone) {
      path.push_back(cur);
      const std::size_t next = adj[cur][0] != prev ? adj[cur][0] : adj[cur][1];
      prev = cur;
      cur = next;
    }
    used_fragment[uf.Find(q)] = 1;
  };
  append_from(start);

  // Entry endpoints of the other fragments (the end's fragment only through its non-end
  // endpoint, or the end itself when it is alone).
  const std::size_t end_root = end != kNone ? uf.Find(end) : kNone;
  std::vector<Point> ep_pts;
  std::vector<std::size_t> ep;
  std::vector<uint8_t> seen(m, 0);
  std::size_t fragments_left = 0;
  for (std::size_t i = 0; i < m; ++i) {
    if (deg[i] >= 2 || used_fragment[uf.Find(i)]) continue;
    if (i == end && deg[i] == 1) continue;
    ep.push_back(i);
    ep_pts.push_back(pts[i]);
    const std::size_t r = uf.Find(i);
    if (!seen[r]) {
      seen[r] = 1;
      ++fragments_left;
    }
  }
  if (fragments_left == 0) return path;

  Cloud cloud{ep_pts.data(), ep_pts.size()};
  KdTree tree(2, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  std::vector<uint32_t> idx;
  std::vector<double> d2;
  std::vector<std::size_t> remaining;  // compacted lazily for the brute-force fallback
  auto usable = [&](std::size_t node) {
    const std::size_t r = uf.Find(node);
    if (used_fragment[r]) return false;
    return r != end_root || fragments_left == 1;
  };
  while (fragments_left > 0) {
    EVASION_RETURN_IF_ERROR(poller.Tick(64));
    const Point tail = pts[path.back()];
    const double q[2] = {tail.x, tail.y};
    std::size_t best = kNone;
    for (std::size_t want = 8; want <= 256 && best == kNone; want *= 4) {
      const std::size_t kk = std::min(want, ep.size());
      idx.resize(kk);
      d2.resize(kk);
      const std::size_t got = tree.knnSearch(q, kk, idx.data(), d2.data());
      for (std::size_t j = 0; j < got; ++j) {
        if (usable(ep[idx[j]])) {
          best = ep[idx[j]];
          break;
        }
      }
      if (kk == ep.size()) break;
    }
    if (best == kNone) {
      remaining.clear();
      double best_d = kInf;
      for (std::size_t node : ep) {
        // Keep every endpoint of an unused fragment, including the end's fragment that is
        // held back until last: dropping it here left nothing to pick at the final step.
        if (used_fragment[uf.Find(node)]) continue;
        remaining.push_back(node);
        if (!usable(node)) continue;
        const double d = Dist(tail, pts[node]);
        // The first usable endpoint stands when no distance is finite (coordinates near
        // the range of double): there is always one while fragments are left, and
        // without it `best` stayed kNone and was followed (UBSan, fuzz_proto_request).
        if (best == kNone || d < best_d) {
          best_d = d;
          best = node;
        }
      }
      ep = remaining;  // later scans only see unused endpoints
      ep_pts.clear();
      for (std::size_t node : ep) ep_pts.push_back(pts[node]);
      cloud = Cloud{ep_pts.data(), ep_pts.size()};
      tree.buildIndex();
    }
    append_from(best);
    --fragments_left;
  }
  return path;
}

}  // namespace evasion::tour_internal
