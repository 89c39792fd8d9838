// Euclidean minimum Hamiltonian path: Held-Karp and the Or-opt heuristic (evasion/tour.h).
//
// The heuristic works on a cyclic tour of m + 1 nodes: the m points and a dummy node D
// whose edge to the start (and to the fixed end, if any) is "fixed" (never removed) and
// costs 0; for a free end, the edge D-i costs end_weight_y * y_i (shifted to be >= 0), so
// the tour cost is the path objective plus a constant. Every move is a sequence of 2-opt
// reversals on an array with position index (the shorter side is reversed), so moves are
// orientation-free and can be logged and undone for the kicks.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <optional>
#include <random>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "evasion/tour.h"
#include "internal/solvers.h"
#include "nanoflann.hpp"

namespace evasion {
namespace {

constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
constexpr double kInf = std::numeric_limits<double>::infinity();

inline double Dist(Point a, Point b) {
  const double dx = a.x - b.x;
  const double dy = a.y - b.y;
  return std::sqrt(dx * dx + dy * dy);
}

absl::Status ValidatePoints(absl::Span<const Point> points) {
  if (points.empty()) return absl::InvalidArgumentError("points must not be empty");
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!std::isfinite(points[i].x)) {
      return absl::InvalidArgumentError(
          absl::StrCat("points[", i, "].x must be finite (got ", points[i].x, ")"));
    }
    if (!std::isfinite(points[i].y)) {
      return absl::InvalidArgumentError(
          absl::StrCat("points[", i, "].y must be finite (got ", points[i].y, ")"));
    }
  }
  return absl::OkStatus();
}

absl::Status ValidateFor(absl::Span<const Point> points, const EmhpOptions& options) {
  if (absl::Status s = options.Validate(); !s.ok()) return s;
  if (absl::Status s = ValidatePoints(points); !s.ok()) return s;
  if (options.start >= points.size()) {
    return absl::InvalidArgumentError(absl::StrCat("start must be < the number of points (",
                                                   points.size(), ", got ", options.start,
                                                   ")"));
  }
  if (options.end.has_value()) {
    if (*options.end >= points.size()) {
      return absl::InvalidArgumentError(absl::StrCat(
          "end must be < the number of points (", points.size(), ", got ", *options.end, ")"));
    }
    if (*options.end == options.start && points.size() > 1) {
      return absl::InvalidArgumentError(
          absl::StrCat("end must differ from start (both ", options.start, ")"));
    }
  }
  return absl::OkStatus();
}

double Objective(absl::Span<const Point> points, absl::Span<const std::size_t> order,
                 const EmhpOptions& options) {
  double value = PathLength(points, order);
  if (!options.end.has_value()) value += options.end_weight_y * points[order.back()].y;
  return value;
}

EmhpPath Finish(absl::Span<const Point> points, std::vector<std::size_t> order,
                const EmhpOptions& options, bool optimal) {
  EmhpPath path;
  path.length = PathLength(points, order);
  path.objective = Objective(points, order, options);
  path.order = std::move(order);
  path.optimal = optimal;
  return path;
}

// Paths with at most 3 points, by enumeration (also used by the heuristic).
EmhpPath Tiny(absl::Span<const Point> points, const EmhpOptions& options) {
  const std::size_t m = points.size();
  std::vector<std::size_t> rest;
  for (std::size_t i = 0; i < m; ++i) {
    if (i != options.start && (!options.end || i != *options.end)) rest.push_back(i);
  }
  std::vector<std::size_t> best;
  double best_value = kInf;
  do {
    std::vector<std::size_t> order{options.start};
    order.insert(order.end(), rest.begin(), rest.end());
    if (options.end && m > 1) order.push_back(*options.end);
    const double value = Objective(points, order, options);
    if (value < best_value) {
      best_value = value;
      best = order;
    }
  } while (std::next_permutation(rest.begin(), rest.end()));
  return Finish(points, std::move(best), options, true);
}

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

// k nearest other points of every point, nearest first (ties by index), flat m*k.
std::vector<uint32_t> NeighbourLists(const std::vector<Point>& pts, std::size_t k) {
  const std::size_t m = pts.size();
  std::vector<uint32_t> out(m * k);
  Cloud cloud{pts.data(), m};
  KdTree tree(2, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  std::vector<uint32_t> idx(k + 1);
  std::vector<double> d2(k + 1);
  for (std::size_t i = 0; i < m; ++i) {
    const double q[2] = {pts[i].x, pts[i].y};
    const std::size_t got = tree.knnSearch(q, k + 1, idx.data(), d2.data());
    std::vector<std::pair<double, uint32_t>> cand;
    for (std::size_t j = 0; j < got; ++j) {
      if (idx[j] != i) cand.emplace_back(d2[j], idx[j]);
    }
    std::sort(cand.begin(), cand.end());
    for (std::size_t j = 0; j < k; ++j) {
      out[i * k + j] = j < cand.size() ? cand[j].second : cand.back().second;
    }
  }
  return out;
}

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

// Greedy matching on the candidate edges (start and a fixed end have degree <= 1, no
// cycles, the start and end fragments are never joined early), then the fragments are
// chained by nearest free endpoint from the start. Returns the path, start first.
absl::StatusOr<std::vector<std::size_t>> GreedyPath(const std::vector<Point>& pts,
                                                    const std::vector<uint32_t>& nbr,
                                                    std::size_t k, std::size_t start,
                                                    std::size_t end,
                                                    internal::InterruptPoller& poller) {
  const std::size_t m = pts.size();
  struct Edge {
    double len;
    uint32_t a, b;
  };
  std::vector<Edge> edges;
  edges.reserve(m * k);
  for (std::size_t i = 0; i < m; ++i) {
    for (std::size_t j = 0; j < k; ++j) {
      const uint32_t b = nbr[i * k + j];
      if (b == i) continue;
      const uint32_t lo = std::min<uint32_t>(i, b), hi = std::max<uint32_t>(i, b);
      edges.push_back({Dist(pts[lo], pts[hi]), lo, hi});
    }
  }
  std::sort(edges.begin(), edges.end(), [](const Edge& x, const Edge& y) {
    if (x.len != y.len) return x.len < y.len;
    if (x.a != y.a) return x.a < y.a;
    return x.b < y.b;
  });
  edges.erase(std::unique(edges.begin(), edges.end(),
                          [](const Edge& x, const Edge& y) { return x.a == y.a && x.b == y.b; }),
              edges.end());
  if (absl::Status s = poller.Tick(edges.size()); !s.ok()) return s;

  std::vector<std::array<std::size_t, 2>> adj(m, {kNone, kNone});
  std::vector<uint8_t> deg(m, 0);
  auto max_deg = [&](std::size_t i) { return (i == start || i == end) ? 1 : 2; };
  UnionFind uf(m);
  for (const Edge& e : edges) {
    if (deg[e.a] >= max_deg(e.a) || deg[e.b] >= max_deg(e.b)) continue;
    const std::size_t ra = uf.Find(e.a), rb = uf.Find(e.b);
    if (ra == rb) continue;
    if (end != kNone) {
      const std::size_t fs = uf.Find(start), fe = uf.Find(end);
      if ((ra == fs && rb == fe) || (ra == fe && rb == fs)) continue;
    }
    adj[e.a][deg[e.a]++] = e.b;
    adj[e.b][deg[e.b]++] = e.a;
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
    if (absl::Status s = poller.Tick(64); !s.ok()) return s;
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
        if (!usable(node)) continue;
        remaining.push_back(node);
        const double d = Dist(tail, pts[node]);
        if (d < best_d) {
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

// ---- local search on the cyclic tour with a dummy node ------------------------------

class LocalSearch {
 public:
  LocalSearch(const std::vector<Point>& pts, const std::vector<uint32_t>& nbr, std::size_t k,
              std::size_t start, std::size_t end, double end_weight_y)
      : pts_(pts), nbr_(nbr), k_(k), m_(pts.size()), n_(pts.size() + 1), d_(pts.size()),
        start_(start), end_(end) {
    double ymin = kInf, ymax = -kInf, xmin = kInf, xmax = -kInf;
    for (const Point& p : pts) {
      ymin = std::min(ymin, p.y);
      ymax = std::max(ymax, p.y);
      xmin = std::min(xmin, p.x);
      xmax = std::max(xmax, p.x);
    }
    if (end_ == kNone) {
      end_cost_.resize(m_);
      const double shift = std::min(end_weight_y * ymin, end_weight_y * ymax);
      for (std::size_t i = 0; i < m_; ++i) end_cost_[i] = end_weight_y * pts[i].y - shift;
    }
    const double extent = std::max({xmax - xmin, ymax - ymin, 1e-300});
    eps_ = 1e-12 * extent;
  }

  void Load(const std::vector<std::size_t>& path) {
    tour_.assign(path.begin(), path.end());
    tour_.push_back(d_);
    pos_.assign(n_, 0);
    for (std::size_t i = 0; i < n_; ++i) pos_[tour_[i]] = i;
  }

  std::vector<std::size_t> Path() const {
    // The dummy's neighbours are the start and the end; walk away from the dummy.
    std::vector<std::size_t> out;
    out.reserve(m_);
    const std::size_t p = pos_[d_];
    const bool forward = tour_[(p + 1) % n_] == start_;
    for (std::size_t i = 1; i <= m_; ++i) {
      out.push_back(tour_[forward ? (p + i) % n_ : (p + n_ - i) % n_]);
    }
    return out;
  }

  double Cost(std::size_t a, std::size_t b) const {
    if (a == d_ || b == d_) {
      const std::size_t o = a == d_ ? b : a;
      if (o == start_ || o == end_) return 0.0;
      return end_ == kNone ? end_cost_[o] : kInf;
    }
    return Dist(pts_[a], pts_[b]);
  }

  // Runs 2-opt + Or-opt from the queued nodes to a local optimum.
  absl::Status Optimize(internal::InterruptPoller& poller) {
    while (head_ < queue_.size()) {
      if (absl::Status s = poller.Tick(); !s.ok()) return s;
      const std::size_t t1 = queue_[head_++];
      queued_[t1] = 0;
      if (head_ > 4096 && head_ * 2 > queue_.size()) {
        queue_.erase(queue_.begin(), queue_.begin() + head_);
        head_ = 0;
      }
      while (TwoOpt(t1) || OrOpt(t1)) {
        Push(t1);
      }
    }
    return absl::OkStatus();
  }

  void PushAll() {
    queued_.assign(n_, 0);
    for (std::size_t i = 0; i < n_; ++i) Push(tour_[i]);
  }

  // One local segment-swap kick followed by local search; undone unless it improves.
  absl::Status Kick(std::mt19937_64& rng, internal::InterruptPoller& poller, bool* accepted) {
    *accepted = false;
    // Segments of up to 15 nodes each; fewer on small sets (x, A, B, y must be distinct).
    const std::size_t span = std::min<std::size_t>(30, n_ - 2);
    if (n_ < 6) return absl::OkStatus();
    const std::size_t p0 = rng() % n_;
    // x A B y -> x B A y with A at offsets [1, c1] and B at [c1 + 1, c2] from p0.
    const std::size_t c1 = 1 + rng() % (span / 2);
    const std::size_t c2 = c1 + 1 + rng() % (span / 2);
    auto at = [&](std::size_t off) { return tour_[(p0 + off) % n_]; };
    const std::size_t x = at(0), a1 = at(1), a2 = at(c1), b1 = at(c1 + 1), b2 = at(c2),
                      y = at(c2 + 1);
    // The dummy may sit inside A or B (its edges move with it), but no fixed edge may be
    // cut and no forbidden dummy edge created.
    if (Fixed(x, a1) || Fixed(a2, b1) || Fixed(b2, y)) return absl::OkStatus();
    const double delta = Cost(x, b1) + Cost(b2, a1) + Cost(a2, y) - Cost(x, a1) -
                         Cost(a2, b1) - Cost(b2, y);
    if (!std::isfinite(delta)) return absl::OkStatus();
    log_.clear();
    logging_ = true;
    const double before = objective_delta_;
    objective_delta_ += delta;
    // Segment A (ends a1, a2; outside x, b1) inserted between b2 and y with a1 next to b2.
    MoveSegment(x, a1, a2, b1, b2, y, a1);
    for (std::size_t node : {x, a1, a2, b1, b2, y}) Push(node);
    if (absl::Status s = Optimize(poller); !s.ok()) return s;
    logging_ = false;
    if (objective_delta_ < before - eps_) {
      *accepted = true;
      return absl::OkStatus();
    }
    for (auto it = log_.rbegin(); it != log_.rend(); ++it) {
      Make2Opt((*it)[0], (*it)[2], (*it)[1], (*it)[3]);
    }
    objective_delta_ = before;
    return absl::OkStatus();
  }

  std::size_t improving_moves() const { return moves_; }

 private:
  std::size_t Succ(std::size_t a) const { return tour_[pos_[a] + 1 == n_ ? 0 : pos_[a] + 1]; }
  std::size_t Pred(std::size_t a) const { return tour_[pos_[a] == 0 ? n_ - 1 : pos_[a] - 1]; }
  bool Fixed(std::size_t a, std::size_t b) const {
    if (a != d_ && b != d_) return false;
    const std::size_t o = a == d_ ? b : a;
    return o == start_ || o == end_;
  }
  void Push(std::size_t a) {
    if (!queued_[a]) {
      queued_[a] = 1;
      queue_.push_back(a);
    }
  }

  // Reverses the forward path from..to, or equivalently its complement if shorter.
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

  // Removes (a,b),(c,d) and adds (a,c),(b,d). REQUIRES: b = succ(a) and d = succ(c), or
  // b = pred(a) and d = pred(c).
  void Make2Opt(std::size_t a, std::size_t b, std::size_t c, std::size_t d) {
    if (Succ(a) == b) {
      Reverse(b, c);
    } else {
      Reverse(a, d);
    }
    if (logging_) log_.push_back({a, b, c, d});
  }

  // Moves the segment with ends a (outside neighbour pa) and b (outside neighbour nb)
  // between the adjacent nodes c and d, with end e next to c.
  void MoveSegment(std::size_t pa, std::size_t a, std::size_t b, std::size_t nb, std::size_t c,
                   std::size_t d, std::size_t e) {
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

  bool TwoOpt(std::size_t t1) {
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
          ++moves_;
          for (std::size_t node : {t1, t2, t3, t4}) Push(node);
          return true;
        }
      }
    }
    return false;
  }

  bool OrOpt(std::size_t t1) {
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
                ++moves_;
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

  const std::vector<Point>& pts_;
  const std::vector<uint32_t>& nbr_;
  const std::size_t k_, m_, n_, d_, start_, end_;
  std::vector<double> end_cost_;
  double eps_ = 0.0;
  std::vector<std::size_t> tour_, pos_;
  std::vector<std::size_t> queue_;
  std::size_t head_ = 0;
  std::vector<uint8_t> queued_;
  std::vector<std::array<std::size_t, 4>> log_;
  bool logging_ = false;
  double objective_delta_ = 0.0;
  std::size_t moves_ = 0;
};

}  // namespace

absl::Status EmhpOptions::Validate() const {
  if (!std::isfinite(end_weight_y) || !(std::abs(end_weight_y) < 1.0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("end_weight_y must be finite with |end_weight_y| < 1 (got ", end_weight_y,
                     ")"));
  }
  if (end.has_value() && end_weight_y != 0.0) {
    return absl::InvalidArgumentError(
        absl::StrCat("end_weight_y must be 0 when end is fixed (got ", end_weight_y, ")"));
  }
  return TourOptions::Validate();
}

absl::Status TourOptions::Validate() const {
  if (exact_max_points > kHeldKarpMaxPoints) {
    return absl::InvalidArgumentError(absl::StrCat("exact_max_points must be <= ",
                                                   kHeldKarpMaxPoints, " (got ",
                                                   exact_max_points, ")"));
  }
  if (neighbours < 2 || neighbours > 64) {
    return absl::InvalidArgumentError(
        absl::StrCat("neighbours must be in [2, 64] (got ", neighbours, ")"));
  }
  if (!std::isfinite(kicks_per_point) || kicks_per_point < 0.0 || kicks_per_point > 100.0) {
    return absl::InvalidArgumentError(
        absl::StrCat("kicks_per_point must be in [0, 100] (got ", kicks_per_point, ")"));
  }
  return absl::OkStatus();
}

double PathLength(absl::Span<const Point> points, absl::Span<const std::size_t> order) {
  double length = 0.0;
  for (std::size_t i = 1; i < order.size(); ++i) {
    length += Dist(points[order[i - 1]], points[order[i]]);
  }
  return length;
}

absl::StatusOr<EmhpPath> SolveEmhp(absl::Span<const Point> points, const EmhpOptions& options) {
  if (absl::Status s = ValidateFor(points, options); !s.ok()) return s;
  if (points.size() <= options.exact_max_points) return HeldKarpEmhp(points, options);
  return HeuristicEmhp(points, options);
}

absl::StatusOr<EmhpPath> HeldKarpEmhp(absl::Span<const Point> points,
                                      const EmhpOptions& options) {
  if (absl::Status s = ValidateFor(points, options); !s.ok()) return s;
  const std::size_t m = points.size();
  if (m > kHeldKarpMaxPoints) {
    return absl::ResourceExhaustedError(absl::StrCat(
        "Held-Karp needs m <= ", kHeldKarpMaxPoints, " points (got ", m, ")"));
  }
  if (m <= 3) return Tiny(points, options);
  std::vector<std::size_t> others;
  for (std::size_t i = 0; i < m; ++i) {
    if (i != options.start) others.push_back(i);
  }
  const std::size_t r = others.size();
  const std::size_t full = (std::size_t{1} << r) - 1;
  std::vector<double> dp((full + 1) * r, kInf);
  std::vector<uint8_t> parent((full + 1) * r, 0xff);
  for (std::size_t j = 0; j < r; ++j) {
    dp[(std::size_t{1} << j) * r + j] = Dist(points[options.start], points[others[j]]);
  }
  const std::size_t fixed_end =
      options.end ? static_cast<std::size_t>(
                        std::find(others.begin(), others.end(), *options.end) - others.begin())
                  : r;
  internal::InterruptPoller poller(options.interrupt, 1 << 14);
  for (std::size_t mask = 1; mask <= full; ++mask) {
    if (absl::Status s = poller.Tick(r * r); !s.ok()) return s;
    for (std::size_t j = 0; j < r; ++j) {
      if (!(mask >> j & 1)) continue;
      const double base = dp[mask * r + j];
      if (base == kInf) continue;
      // The fixed end may only be the last point.
      if (j == fixed_end && mask != full) continue;
      for (std::size_t t = 0; t < r; ++t) {
        if (mask >> t & 1) continue;
        const std::size_t next = mask | (std::size_t{1} << t);
        const double value = base + Dist(points[others[j]], points[others[t]]);
        if (value < dp[next * r + t]) {
          dp[next * r + t] = value;
          parent[next * r + t] = static_cast<uint8_t>(j);
        }
      }
    }
  }
  std::size_t last = 0;
  double best = kInf;
  for (std::size_t j = 0; j < r; ++j) {
    if (fixed_end < r && j != fixed_end) continue;
    double value = dp[full * r + j];
    if (fixed_end == r) value += options.end_weight_y * points[others[j]].y;
    if (value < best) {
      best = value;
      last = j;
    }
  }
  std::vector<std::size_t> order(m);
  std::size_t mask = full, j = last;
  for (std::size_t i = m - 1; i >= 1; --i) {
    order[i] = others[j];
    const std::size_t pj = parent[mask * r + j];
    mask &= ~(std::size_t{1} << j);
    j = pj;
  }
  order[0] = options.start;
  return Finish(points, std::move(order), options, true);
}

absl::StatusOr<EmhpPath> HeuristicEmhp(absl::Span<const Point> points,
                                       const EmhpOptions& options) {
  if (absl::Status s = ValidateFor(points, options); !s.ok()) return s;
  const std::size_t m = points.size();
  if (m <= 3) return Tiny(points, options);
  internal::InterruptPoller poller(options.interrupt, 1024);
  if (absl::Status s = poller.Check(); !s.ok()) return s;
  const std::vector<Point> pts(points.begin(), points.end());
  const std::size_t k = std::min<std::size_t>(options.neighbours, m - 1);
  const std::vector<uint32_t> nbr = NeighbourLists(pts, k);
  const std::size_t end = options.end ? *options.end : kNone;
  absl::StatusOr<std::vector<std::size_t>> initial =
      GreedyPath(pts, nbr, k, options.start, end, poller);
  if (!initial.ok()) return initial.status();

  LocalSearch search(pts, nbr, k, options.start, end, options.end ? 0.0 : options.end_weight_y);
  search.Load(*initial);
  search.PushAll();
  if (absl::Status s = search.Optimize(poller); !s.ok()) return s;

  const std::size_t kicks = std::min<std::size_t>(
      options.max_kicks,
      static_cast<std::size_t>(options.kicks_per_point * std::max<std::size_t>(m, 100)));
  std::mt19937_64 rng(options.seed);
  for (std::size_t i = 0; i < kicks; ++i) {
    bool ok = false;
    if (absl::Status s = search.Kick(rng, poller, &ok); !s.ok()) return s;
  }
  EmhpPath path = Finish(points, search.Path(), options, false);
  path.construction_length = PathLength(points, *initial);
  path.improving_moves = search.improving_moves();
  path.kicks = kicks;
  return path;
}

Point TranslationalMap(Point p, double v) {
  const double w = 1.0 - v * v;
  return Point{p.x / std::sqrt(w), p.y / w};
}

}  // namespace evasion
