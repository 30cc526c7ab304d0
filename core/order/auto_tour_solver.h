// AutoTourSolver: picks the tour solver by problem size, as the paper's
// Sect. 5.2.1 does ("empirically adjusted ... within 50 milliseconds"):
//   n <= kMaxHeldKarp (16)          HeldKarpTourSolver (exact, ~15 ms at 16)
//   n <= kMaxBranchAndBound (20)    BranchAndBoundTourSolver (exact when it
//                                   finishes within kBranchAndBoundNodes
//                                   nodes, else its incumbent from local
//                                   search)
//   larger                          IteratedLocalSearchTourSolver (heuristic)
// The result's `solver` names the one that answered. Effort units are those
// of that solver.
// Determinism: Held-Karp is bounded by n (~0.25 M states, ~18 ms at 16),
// branch and bound by kBranchAndBoundNodes (~30-55 ms on this machine kind;
// random 20-vertex instances need up to ~6 M nodes to finish) and local search
// by its own kick rule, so the answer is a function of the problem unless the
// options' time budget or stop condition ends the solve first: give the time
// budget as a safety cap, not as the intended limit.
//
// Thread safety: stateless; Solve is safe to call concurrently.
#ifndef RELAYPLAN_CORE_ORDER_AUTO_TOUR_SOLVER_H_
#define RELAYPLAN_CORE_ORDER_AUTO_TOUR_SOLVER_H_

#include <string_view>

#include "core/order/branch_and_bound_tour_solver.h"
#include "core/order/held_karp_tour_solver.h"
#include "core/order/local_search_tour_solver.h"
#include "core/order/tour_solver.h"

namespace relayplan {

class AutoTourSolver final : public TourSolver {
 public:
  static constexpr int kMaxHeldKarp = 16;
  static constexpr int kMaxBranchAndBound = 20;
  // Node limit of branch and bound (the smaller of it and options.max_effort).
  static constexpr int64_t kBranchAndBoundNodes = 100'000;

  AutoTourSolver() = default;
  explicit AutoTourSolver(IteratedLocalSearchTourSolver::Parameters heuristic) : heuristic_(heuristic) {}

  [[nodiscard]] std::string_view name() const override { return "auto"; }

  // The solver Solve would use for n vertices.
  [[nodiscard]] const TourSolver& SolverFor(int n) const;

 protected:
  [[nodiscard]] absl::StatusOr<TourResult> DoSolve(const TourProblem& problem, const TourOptions& options,
                                                   const StopCondition& stop) const override;

 private:
  HeldKarpTourSolver held_karp_;
  BranchAndBoundTourSolver branch_and_bound_;
  IteratedLocalSearchTourSolver heuristic_;
};

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_ORDER_AUTO_TOUR_SOLVER_H_
