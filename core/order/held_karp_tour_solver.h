// HeldKarpTourSolver: the Held–Karp dynamic programme over subsets (Held &
// Karp 1962; paper Sect. 5.2.1 uses brute force up to 12 clusters, this
// replaces it).
//
// Guarantee: exact. dp[S][j] = the cheapest path from vertex 0 through the
// vertex set S ending at j; closed tours add the return edge. Ties between
// equal-cost optima go to the predecessor with the smallest index during
// reconstruction, so the answer is deterministic.
// Complexity: O(2^(n-1) · (n-1)^2) time, O(2^(n-1) · (n-1)) doubles of memory
// (16 vertices: about 7.4 M relaxations and 3.9 MB, a few milliseconds).
// Effort unit: one (subset, last vertex) state expanded.
// If the budget or the effort limit runs out before the table is complete,
// it returns the nearest-neighbour order, not proven optimal.
// Limit: n <= kMaxVertices; larger n is InvalidArgument.
//
// Thread safety: stateless; Solve is safe to call concurrently.
#ifndef RELAYPLAN_CORE_ORDER_HELD_KARP_TOUR_SOLVER_H_
#define RELAYPLAN_CORE_ORDER_HELD_KARP_TOUR_SOLVER_H_

#include <string_view>

#include "core/order/tour_solver.h"

namespace relayplan {

class HeldKarpTourSolver final : public TourSolver {
 public:
  static constexpr int kMaxVertices = 16;

  [[nodiscard]] std::string_view name() const override { return "held_karp"; }
  [[nodiscard]] int max_vertices() const override { return kMaxVertices; }

 protected:
  [[nodiscard]] absl::StatusOr<TourResult> DoSolve(const TourProblem& problem, const TourOptions& options,
                                                   const StopCondition& stop) const override;
};

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_ORDER_HELD_KARP_TOUR_SOLVER_H_
