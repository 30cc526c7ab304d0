#include "core/order/auto_tour_solver.h"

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
  RELAYPLAN_ASSIGN_OR_RETURN(TourResult result, SolverFor(static_cast<int>(problem.costs.rows())).Solve(problem, inner));
  return result;
}

}  // namespace relayplan
