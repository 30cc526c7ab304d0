#include "core/order/branch_and_bound_tour_solver.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <vector>

#include "core/common/status_macros.h"
#include "core/order/local_search_tour_solver.h"

namespace relayplan {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr size_t kMaxMemo = size_t{1} << 20;

class Search {
 public:
  Search(const TourProblem& problem, const TourOptions& options, const StopCondition& stop)
      : n_(static_cast<int>(problem.costs.rows())),
        closed_(problem.kind == TourKind::kClosed),
        options_(options),
        stop_(stop),
        cost_(static_cast<size_t>(n_) * n_) {
    for (int i = 0; i < n_; ++i)
      for (int j = 0; j < n_; ++j) cost_[static_cast<size_t>(i) * n_ + j] = problem.costs(i, j);
    path_.reserve(n_);
  }

  void SetIncumbent(std::vector<int> order, double cost) {
    best_order_ = std::move(order);
    best_cost_ = cost;
  }

  // Returns true when the search completed.
  bool Run() {
    path_.assign(1, 0);
    const uint32_t all = n_ >= 32 ? ~0u : (uint32_t{1} << n_) - 1;
    Visit(all & ~uint32_t{1}, 0, 0.0);
    return !aborted_;
  }

  [[nodiscard]] const std::vector<int>& best_order() const { return best_order_; }
  [[nodiscard]] int64_t nodes() const { return nodes_; }
  [[nodiscard]] TourStop stop_reason() const { return stop_reason_; }

 private:
  double C(int i, int j) const { return cost_[static_cast<size_t>(i) * n_ + j]; }

  double LowerBound(uint32_t unvisited, int last) const {
    double in = 0.0, out = 0.0;
    double out_last = kInf;
    double max_out = 0.0;
    double in_zero = kInf;
    for (int u = 0; u < n_; ++u) {
      if (!(unvisited >> u & 1u)) continue;
      double best_in = C(last, u);
      double best_out = closed_ ? C(u, 0) : kInf;
      out_last = std::min(out_last, C(last, u));
      if (closed_) in_zero = std::min(in_zero, C(u, 0));
      for (int v = 0; v < n_; ++v) {
        if (v == u || !(unvisited >> v & 1u)) continue;
        best_in = std::min(best_in, C(v, u));
        best_out = std::min(best_out, C(u, v));
      }
      if (best_out == kInf) best_out = 0.0;  // the only vertex left of an open path
      in += best_in;
      out += best_out;
      max_out = std::max(max_out, best_out);
    }
    out += out_last;
    if (closed_) {
      in += in_zero;
    } else {
      out -= max_out;  // the final vertex of an open path leaves nowhere
    }
    return std::max(in, out);
  }

  void Visit(uint32_t unvisited, int last, double g) {
    if (aborted_) return;
    ++nodes_;
    if ((nodes_ & 1023) == 0) {
      if (nodes_ >= options_.max_effort) {
        aborted_ = true;
        stop_reason_ = TourStop::kEffortLimit;
        return;
      }
      if (stop_.ShouldStop()) {
        aborted_ = true;
        stop_reason_ = TourStop::kTimeBudget;
        return;
      }
    }
    if (unvisited == 0) {
      const double total = g + (closed_ ? C(last, 0) : 0.0);
      if (total < best_cost_) {
        best_cost_ = total;
        best_order_ = path_;
      }
      return;
    }
    if (g + LowerBound(unvisited, last) >= best_cost_) return;
    const uint64_t key = (static_cast<uint64_t>(unvisited) << 5) | static_cast<uint64_t>(last);
    if (last != 0) {
      auto it = memo_.find(key);
      if (it != memo_.end()) {
        if (it->second <= g) return;
        it->second = g;
      } else if (memo_.size() < kMaxMemo) {
        memo_.emplace(key, g);
      }
    }
    int children[32];
    int count = 0;
    for (int u = 0; u < n_; ++u)
      if (unvisited >> u & 1u) children[count++] = u;
    std::sort(children, children + count, [&](int a, int b) {
      const double ca = C(last, a), cb = C(last, b);
      return ca < cb || (ca == cb && a < b);
    });
    for (int k = 0; k < count && !aborted_; ++k) {
      const int u = children[k];
      path_.push_back(u);
      Visit(unvisited & ~(uint32_t{1} << u), u, g + C(last, u));
      path_.pop_back();
    }
  }

  int n_;
  bool closed_;
  const TourOptions& options_;
  const StopCondition& stop_;
  std::vector<double> cost_;
  std::vector<int> path_;
  std::vector<int> best_order_;
  double best_cost_ = kInf;
  int64_t nodes_ = 0;
  bool aborted_ = false;
  TourStop stop_reason_ = TourStop::kCompleted;
  std::unordered_map<uint64_t, double> memo_;
};

}  // namespace

absl::StatusOr<TourResult> BranchAndBoundTourSolver::DoSolve(const TourProblem& problem,
                                                             const TourOptions& options,
                                                             const StopCondition& stop) const {
  const int n = static_cast<int>(problem.costs.rows());
  TourOptions heuristic_options = options;
  heuristic_options.time_budget = kNoTimeLimit;
  heuristic_options.stop = &stop;
  heuristic_options.max_effort = kUnlimitedEffort;
  const IteratedLocalSearchTourSolver heuristic(
      IteratedLocalSearchTourSolver::Parameters{.neighbours = 10, .max_kick_segment = 30, .kicks_per_vertex = 20});
  RELAYPLAN_ASSIGN_OR_RETURN(TourResult incumbent, heuristic.Solve(problem, heuristic_options));

  TourResult result;
  if (n <= 5) {  // the heuristic enumerated every order
    result.order = std::move(incumbent.order);
    result.proven_optimal = true;
    return result;
  }
  Search search(problem, options, stop);
  search.SetIncumbent(incumbent.order, incumbent.cost);
  const bool completed = search.Run();
  result.order = search.best_order();
  result.effort = search.nodes();
  result.proven_optimal = completed;
  result.stop = completed ? TourStop::kCompleted : search.stop_reason();
  return result;
}

}  // namespace relayplan
