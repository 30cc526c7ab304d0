#include "core/order/auto_tour_solver.h"

#include <algorithm>

#include "core/common/status_macros.h"

namespace relayplan {

const TourSolver& AutoTourSolver::SolverFor(int n) const {
  if (n <= kMaxHeldKarp) return held_karp_;
  if (n <= kMaxBranchAndBound) return branch_and_bound_;
  return heuristic_;
}

absl::StatusOr<TourResult> AutoTourSolver::DoSolve(const TourProblem& problem, const TourOptions& options,
                                                   const StopCondition& stop) const {
  // The inner solver re-validates (O(n^2), negligible) and keeps our stop.
  TourOptions inner = options;
  inner.time_budget = kNoTimeLimit;
  inner.stop = &stop;
  const TourSolver& solver = SolverFor(static_cast<int>(problem.costs.rows()));
  if (&solver == &branch_and_bound_) inner.max_effort = std::min(inner.max_effort, kBranchAndBoundNodes);
  RELAYPLAN_ASSIGN_OR_RETURN(TourResult result, solver.Solve(problem, inner));
  return result;
}

}  // namespace relayplan
