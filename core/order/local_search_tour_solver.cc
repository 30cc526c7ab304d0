#include "core/order/local_search_tour_solver.h"

#include <algorithm>
#include <cstdint>
#include <deque>
#include <numeric>
#include <vector>

namespace relayplan {
namespace {

// SplitMix64: small, fast and identical on every platform.
class Rng {
 public:
  explicit Rng(uint64_t seed) : state_(seed) {}
  uint64_t Next() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // Uniform in [0, bound), bound > 0 (the modulo bias is negligible here).
  int Below(int bound) { return static_cast<int>(Next() % static_cast<uint64_t>(bound)); }

 private:
  uint64_t state_;
};

// An array tour (position -> vertex, vertex -> position) with 2-opt and
// Or-opt local search on a row-major cost matrix.
class TourEngine {
 public:
  TourEngine(std::vector<double> cost, int n, bool symmetric, int neighbours)
      : n_(n), symmetric_(symmetric), cost_(std::move(cost)) {
    double max_cost = 0.0;
    for (double c : cost_) max_cost = std::max(max_cost, c);
    eps_ = 1e-9 * std::max(max_cost, 1e-300);
    k_ = std::min(neighbours, n_ - 1);
    neighbours_.resize(static_cast<size_t>(n_) * k_);
    std::vector<int> others(n_ - 1);
    std::vector<double> key(n_);
    for (int a = 0; a < n_; ++a) {
      others.clear();
      for (int b = 0; b < n_; ++b) {
        if (b == a) continue;
        others.push_back(b);
        key[b] = symmetric_ ? C(a, b) : std::min(C(a, b), C(b, a));
      }
      auto less = [&](int x, int y) { return key[x] < key[y] || (key[x] == key[y] && x < y); };
      std::partial_sort(others.begin(), others.begin() + k_, others.end(), less);
      std::copy(others.begin(), others.begin() + k_, neighbours_.begin() + static_cast<size_t>(a) * k_);
    }
    queued_.assign(n_, 0);
  }

  void SetTour(const std::vector<int>& tour) {
    tour_ = tour;
    pos_.assign(n_, 0);
    for (int p = 0; p < n_; ++p) pos_[tour_[p]] = p;
    if (!symmetric_) RecomputePrefix();
    length_ = 0.0;
    for (int p = 0; p < n_; ++p) length_ += C(tour_[p], tour_[Next(p)]);
  }

  void ActivateAll() {
    for (int v : tour_) Activate(v);
  }

  // First-improvement descent until no queued vertex yields a move.
  void Optimize() {
    while (!queue_.empty()) {
      const int a = queue_.front();
      queue_.pop_front();
      queued_[a] = 0;
      if (TwoOpt(a) || OrOpt(a)) Activate(a);
    }
  }

  // A localised double bridge: a X Y b -> a Y X b.
  void Kick(Rng& rng, int max_segment) {
    const int longest = std::max(1, std::min(max_segment, (n_ - 2) / 2));
    const int p = rng.Below(n_);
    const int l1 = 1 + rng.Below(longest);
    const int l2 = 1 + rng.Below(longest);
    const int a = tour_[p];
    const int x1 = tour_[Wrap(p + 1)];
    const int xl = tour_[Wrap(p + l1)];
    const int y1 = tour_[Wrap(p + l1 + 1)];
    const int yl = tour_[Wrap(p + l1 + l2)];
    const int b = tour_[Wrap(p + l1 + l2 + 1)];
    length_ += C(a, y1) + C(yl, x1) + C(xl, b) - C(a, x1) - C(xl, y1) - C(yl, b);
    buffer_.clear();
    for (int k = 0; k < l2; ++k) buffer_.push_back(tour_[Wrap(p + l1 + 1 + k)]);
    for (int k = 0; k < l1; ++k) buffer_.push_back(tour_[Wrap(p + 1 + k)]);
    for (int k = 0; k < l1 + l2; ++k) Place(Wrap(p + 1 + k), buffer_[k]);
    if (!symmetric_) RecomputePrefix();
    for (int v : {a, x1, xl, y1, yl, b}) Activate(v);
  }

  void Save() {
    saved_tour_ = tour_;
    saved_length_ = length_;
  }
  void Restore() {
    tour_ = saved_tour_;
    for (int p = 0; p < n_; ++p) pos_[tour_[p]] = p;
    length_ = saved_length_;
    if (!symmetric_) RecomputePrefix();
  }

  [[nodiscard]] double length() const { return length_; }
  [[nodiscard]] double saved_length() const { return saved_length_; }
  [[nodiscard]] const std::vector<int>& tour() const { return tour_; }
  [[nodiscard]] double eps() const { return eps_; }

 private:
  double C(int a, int b) const { return cost_[static_cast<size_t>(a) * n_ + b]; }
  int Wrap(int p) const { return p >= n_ ? p - n_ : (p < 0 ? p + n_ : p); }
  int Next(int p) const { return p + 1 == n_ ? 0 : p + 1; }
  int Succ(int v) const { return tour_[Next(pos_[v])]; }
  int Pred(int v) const { return tour_[pos_[v] == 0 ? n_ - 1 : pos_[v] - 1]; }
  void Place(int p, int v) {
    tour_[p] = v;
    pos_[v] = p;
  }
  void Activate(int v) {
    if (queued_[v]) return;
    queued_[v] = 1;
    queue_.push_back(v);
  }
  const int* NeighboursOf(int a) const { return &neighbours_[static_cast<size_t>(a) * k_]; }

  void RecomputePrefix() {
    forward_.resize(n_);
    backward_.resize(n_);
    forward_[0] = backward_[0] = 0.0;
    for (int p = 1; p < n_; ++p) {
      forward_[p] = forward_[p - 1] + C(tour_[p - 1], tour_[p]);
      backward_[p] = backward_[p - 1] + C(tour_[p], tour_[p - 1]);
    }
  }
  // Cost of walking the tour forward from x to y, and of walking it back.
  double PathForward(int x, int y) const {
    const int i = pos_[x], j = pos_[y];
    if (i <= j) return forward_[j] - forward_[i];
    return forward_[n_ - 1] - forward_[i] + C(tour_[n_ - 1], tour_[0]) + forward_[j];
  }
  double PathBackward(int x, int y) const {
    const int i = pos_[x], j = pos_[y];
    if (i <= j) return backward_[j] - backward_[i];
    return backward_[n_ - 1] - backward_[i] + C(tour_[0], tour_[n_ - 1]) + backward_[j];
  }
  // Extra cost of reversing the path x..y (0 for symmetric costs).
  double ReversalDelta(int x, int y) const {
    return symmetric_ ? 0.0 : PathBackward(x, y) - PathForward(x, y);
  }

  // Reverses the path from x forward to y (for symmetric costs possibly its
  // complement instead, which gives the same cycle).
  void Reverse(int x, int y) {
    int i = pos_[x], j = pos_[y];
    int len = Wrap(j - i) + 1;
    if (symmetric_ && 2 * len > n_) {
      const int ni = Next(j);
      const int nj = i == 0 ? n_ - 1 : i - 1;
      i = ni;
      j = nj;
      len = n_ - len;
    }
    for (int k = 0; k < len / 2; ++k) {
      const int pi = Wrap(i + k), pj = Wrap(j - k);
      const int vi = tour_[pi], vj = tour_[pj];
      Place(pi, vj);
      Place(pj, vi);
    }
  }

  bool TwoOpt(int a) {
    const int* nb = NeighboursOf(a);
    {  // a -> b ... c -> d  becomes  a -> c ... b -> d
      const int b = Succ(a);
      const double ab = C(a, b);
      for (int q = 0; q < k_; ++q) {
        const int c = nb[q];
        if (symmetric_ && C(a, c) >= ab) break;
        const int d = Succ(c);
        if (c == b || d == a) continue;
        const double delta = C(a, c) + C(b, d) - ab - C(c, d) + ReversalDelta(b, c);
        if (delta < -eps_) {
          Reverse(b, c);
          Finish(delta, {a, b, c, d});
          return true;
        }
      }
    }
    {  // b -> a ... d -> c  becomes  b -> d ... a -> c
      const int b = Pred(a);
      const double ba = C(b, a);
      for (int q = 0; q < k_; ++q) {
        const int c = nb[q];
        if (symmetric_ && C(a, c) >= ba) break;
        const int d = Pred(c);
        if (c == b || d == a) continue;
        const double delta = C(b, d) + C(a, c) - ba - C(d, c) + ReversalDelta(a, d);
        if (delta < -eps_) {
          Reverse(a, d);
          Finish(delta, {a, b, c, d});
          return true;
        }
      }
    }
    return false;
  }

  // Moves a segment of 1..3 vertices that starts or ends at `a` next to one
  // of a's neighbours, forward or reversed, so that `a` touches it.
  bool OrOpt(int a) {
    const int* nb = NeighboursOf(a);
    for (int length = 1; length <= 3 && length + 3 <= n_; ++length) {
      for (int end = 0; end < (length == 1 ? 1 : 2); ++end) {
        int s1 = a, s2 = a;
        int seg[3];
        if (end == 0) {
          for (int k = 1; k < length; ++k) s2 = Succ(s2);
        } else {
          for (int k = 1; k < length; ++k) s1 = Pred(s1);
        }
        seg[0] = s1;
        for (int k = 1; k < length; ++k) seg[k] = Succ(seg[k - 1]);
        const int p0 = Pred(s1), n0 = Succ(s2);
        const double removed = C(p0, s1) + C(s2, n0) - C(p0, n0);
        if (symmetric_ && removed <= eps_) continue;
        double seg_forward = 0.0, seg_backward = 0.0;
        if (!symmetric_) {
          for (int k = 1; k < length; ++k) {
            seg_forward += C(seg[k - 1], seg[k]);
            seg_backward += C(seg[k], seg[k - 1]);
          }
        }
        const double flip = seg_backward - seg_forward;
        for (int q = 0; q < k_; ++q) {
          const int c = nb[q];
          if (symmetric_ && C(a, c) >= removed) break;
          bool inside = false;
          for (int k = 0; k < length; ++k) inside |= seg[k] == c;
          if (inside) continue;
          // Gap c -> succ(c), a right after c.
          if (c != p0) {
            const int g2 = Succ(c);
            const bool reversed = a != s1;
            const double added = reversed ? C(c, s2) + C(s1, g2) - C(c, g2) + flip
                                          : C(c, s1) + C(s2, g2) - C(c, g2);
            if (added - removed < -eps_) {
              MoveSegment(s1, length, c, reversed);
              Finish(added - removed, {p0, n0, c, g2, s1, s2});
              return true;
            }
          }
          // Gap pred(c) -> c, a right before c.
          if (c != n0) {
            const int g1 = Pred(c);
            const bool reversed = a != s2;
            const double added = reversed ? C(g1, s2) + C(s1, c) - C(g1, c) + flip
                                          : C(g1, s1) + C(s2, c) - C(g1, c);
            if (added - removed < -eps_) {
              MoveSegment(s1, length, g1, reversed);
              Finish(added - removed, {p0, n0, g1, c, s1, s2});
              return true;
            }
          }
        }
      }
    }
    return false;
  }

  // Moves the segment of `length` vertices starting at s1 between g1 and
  // succ(g1) (g1 outside the segment and not its predecessor), reversed or
  // not, shifting the shorter of the two arcs in between.
  void MoveSegment(int s1, int length, int g1, bool reversed) {
    const int i = pos_[s1];
    int seg[3];
    for (int k = 0; k < length; ++k) seg[k] = tour_[Wrap(i + k)];
    if (reversed) std::reverse(seg, seg + length);
    const int arc_after = Wrap(pos_[g1] - Wrap(i + length)) + 1;  // n0 .. g1
    const int arc_before = n_ - length - arc_after;           // g2 .. p0
    if (arc_after <= arc_before) {
      for (int k = 0; k < arc_after; ++k) Place(Wrap(i + k), tour_[Wrap(i + length + k)]);
      for (int k = 0; k < length; ++k) Place(Wrap(i + arc_after + k), seg[k]);
    } else {
      const int start = Wrap(i - arc_before);
      for (int k = arc_before - 1; k >= 0; --k) Place(Wrap(start + length + k), tour_[Wrap(start + k)]);
      for (int k = 0; k < length; ++k) Place(Wrap(start + k), seg[k]);
    }
  }

  void Finish(double delta, std::initializer_list<int> touched) {
    length_ += delta;
    if (!symmetric_) RecomputePrefix();
    for (int v : touched) Activate(v);
  }

  int n_;
  bool symmetric_;
  std::vector<double> cost_;
  double eps_ = 0.0;
  int k_ = 0;
  std::vector<int> neighbours_;
  std::vector<int> tour_, pos_, saved_tour_, buffer_;
  std::vector<double> forward_, backward_;
  std::deque<int> queue_;
  std::vector<char> queued_;
  double length_ = 0.0, saved_length_ = 0.0;
};

bool IsSymmetric(const Eigen::MatrixXd& costs) {
  const Eigen::Index n = costs.rows();
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = i + 1; j < n; ++j)
      if (costs(i, j) != costs(j, i)) return false;
  return true;
}

// Every order of 1..n-1 after 0 (n <= 5: at most 24).
std::vector<int> BruteForce(const TourProblem& problem) {
  const int n = static_cast<int>(problem.costs.rows());
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::vector<int> best = order;
  double best_cost = TourCost(problem.costs, order, problem.kind);
  while (std::next_permutation(order.begin() + 1, order.end())) {
    const double c = TourCost(problem.costs, order, problem.kind);
    if (c < best_cost) {
      best_cost = c;
      best = order;
    }
  }
  return best;
}

}  // namespace

absl::StatusOr<TourResult> IteratedLocalSearchTourSolver::DoSolve(const TourProblem& problem,
                                                                  const TourOptions& options,
                                                                  const StopCondition& stop) const {
  const int n = static_cast<int>(problem.costs.rows());
  TourResult result;
  if (n <= 5) {
    result.order = BruteForce(problem);
    result.proven_optimal = true;
    return result;
  }
  const bool symmetric = IsSymmetric(problem.costs);
  const bool open = problem.kind == TourKind::kOpenPath;
  const bool dummy = open && symmetric;
  const int m = dummy ? n + 1 : n;
  std::vector<double> cost(static_cast<size_t>(m) * m, 0.0);
  double max_cost = 0.0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double c = i == j ? 0.0 : problem.costs(i, j);
      cost[static_cast<size_t>(i) * m + j] = (open && !symmetric && j == 0) ? 0.0 : c;
      max_cost = std::max(max_cost, c);
    }
  }
  if (dummy) {
    const double big = 2.0 * (max_cost + 1.0) * n;
    for (int i = 1; i < n; ++i) {
      cost[static_cast<size_t>(i) * m + n] = big;
      cost[static_cast<size_t>(n) * m + i] = big;
    }
  }

  TourEngine engine(std::move(cost), m, symmetric, std::max(1, parameters_.neighbours));
  std::vector<int> initial = NearestNeighbourOrder(problem.costs);
  if (dummy) initial.push_back(n);
  engine.SetTour(initial);
  engine.ActivateAll();
  engine.Optimize();
  engine.Save();

  const int64_t own_limit = parameters_.kicks_per_vertex * static_cast<int64_t>(n);
  const bool kicks_allowed = m >= 8;
  int64_t kicks = 0;
  result.stop = TourStop::kCompleted;
  Rng rng(options.seed);
  while (kicks_allowed) {
    if (kicks >= own_limit) break;
    if (kicks >= options.max_effort) {
      result.stop = TourStop::kEffortLimit;
      break;
    }
    if ((kicks & 3) == 0 && stop.ShouldStop()) {
      result.stop = TourStop::kTimeBudget;
      break;
    }
    ++kicks;
    engine.Kick(rng, std::max(1, parameters_.max_kick_segment));
    engine.Optimize();
    if (engine.length() < engine.saved_length() + engine.eps()) {
      engine.Save();
    } else {
      engine.Restore();
    }
  }
  engine.Restore();  // the best accepted tour
  result.effort = kicks;

  // Read the order off the cycle, starting at 0.
  const std::vector<int>& tour = engine.tour();
  std::vector<int> pos(m);
  for (int p = 0; p < m; ++p) pos[tour[p]] = p;
  int step = 1;
  if (dummy && tour[(pos[0] + 1) % m] == n) step = m - 1;  // walk away from the dummy
  for (int k = 0, p = pos[0]; k < m; ++k, p = (p + step) % m) {
    if (tour[p] != n || !dummy) result.order.push_back(tour[p]);
  }
  return result;
}

}  // namespace relayplan
