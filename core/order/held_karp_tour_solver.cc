#include "core/order/held_karp_tour_solver.h"

#include <cstdint>
#include <limits>
#include <vector>

namespace relayplan {

absl::StatusOr<TourResult> HeldKarpTourSolver::DoSolve(const TourProblem& problem, const TourOptions& options,
                                                       const StopCondition& stop) const {
  const int n = static_cast<int>(problem.costs.rows());
  TourResult result;
  if (n <= 2) {
    for (int v = 0; v < n; ++v) result.order.push_back(v);
    result.proven_optimal = true;
    return result;
  }
  const int m = n - 1;  // vertices 1..n-1 are bits 0..m-1
  std::vector<double> cost(static_cast<size_t>(n) * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) cost[static_cast<size_t>(i) * n + j] = problem.costs(i, j);
  auto c = [&](int i, int j) { return cost[static_cast<size_t>(i) * n + j]; };

  constexpr double kInf = std::numeric_limits<double>::infinity();
  const uint32_t full = (uint32_t{1} << m) - 1;
  std::vector<double> dp(static_cast<size_t>(full + 1) * m, kInf);
  auto at = [&](uint32_t mask, int j) -> double& { return dp[static_cast<size_t>(mask) * m + j]; };
  for (int j = 0; j < m; ++j) at(uint32_t{1} << j, j) = c(0, j + 1);

  int64_t effort = 0;
  bool stopped = false;
  for (uint32_t mask = 1; mask < full; ++mask) {
    if ((mask & 255u) == 0) {
      if (effort >= options.max_effort) {
        result.stop = TourStop::kEffortLimit;
        stopped = true;
        break;
      }
      if (stop.ShouldStop()) {
        result.stop = TourStop::kTimeBudget;
        stopped = true;
        break;
      }
    }
    const double* row = &dp[static_cast<size_t>(mask) * m];
    for (int j = 0; j < m; ++j) {
      if (!(mask & (uint32_t{1} << j))) continue;
      const double base = row[j];
      if (base == kInf) continue;
      ++effort;
      const double* from = &cost[static_cast<size_t>(j + 1) * n + 1];
      for (int k = 0; k < m; ++k) {
        const uint32_t bit = uint32_t{1} << k;
        if (mask & bit) continue;
        const double candidate = base + from[k];
        double& slot = at(mask | bit, k);
        if (candidate < slot) slot = candidate;
      }
    }
  }
  result.effort = effort;
  if (stopped) {
    result.order = NearestNeighbourOrder(problem.costs);
    return result;
  }

  int last = 0;
  double best = kInf;
  for (int j = 0; j < m; ++j) {
    const double total = at(full, j) + (problem.kind == TourKind::kClosed ? c(j + 1, 0) : 0.0);
    if (total < best) {
      best = total;
      last = j;
    }
  }
  std::vector<int> reversed;
  reversed.reserve(n);
  uint32_t mask = full;
  int j = last;
  while (true) {
    reversed.push_back(j + 1);
    const uint32_t prev = mask ^ (uint32_t{1} << j);
    if (prev == 0) break;
    const double target = at(mask, j);
    int found = -1;
    for (int i = 0; i < m; ++i) {
      if (!(prev & (uint32_t{1} << i))) continue;
      if (at(prev, i) + c(i + 1, j + 1) == target) {
        found = i;
        break;
      }
    }
    if (found < 0) return absl::InternalError("held_karp: the table does not reconstruct");
    mask = prev;
    j = found;
  }
  result.order.push_back(0);
  result.order.insert(result.order.end(), reversed.rbegin(), reversed.rend());
  result.proven_optimal = true;
  result.stop = TourStop::kCompleted;
  return result;
}

}  // namespace relayplan
