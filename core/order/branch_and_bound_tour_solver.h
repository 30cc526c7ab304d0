// BranchAndBoundTourSolver: depth-first branch and bound over the orders
// from vertex 0 (paper Sect. 5.2.1 uses branch and bound for 13–20
// clusters).
//
// Algorithm. The incumbent starts as the answer of
// IteratedLocalSearchTourSolver (a deterministic number of kicks). A node is
// a path 0 -> ... -> last with cost g and the set U of unvisited vertices;
// children are the vertices of U, cheapest edge first. A node is cut when
// g + LB >= incumbent, where LB = max(in-bound, out-bound): every vertex
// still to be entered (U, and 0 again for closed tours) needs its cheapest
// admissible incoming edge, and every vertex still to be left (last and U,
// except the final vertex of an open path) its cheapest admissible outgoing
// edge; this is valid for asymmetric costs. A node is also cut when the same
// (visited set, last vertex) was reached before at no greater cost
// (dominance, the Held–Karp argument; the memo holds at most 2^20 states).
// Guarantee: exact when it completes (proven_optimal), else the incumbent.
// Complexity: exponential in the worst case; O(|U|^2) per node. Random
// Euclidean instances of 16–20 vertices take milliseconds to seconds.
// Effort unit: one node. Limit: n <= kMaxVertices, else InvalidArgument.
//
// Thread safety: stateless; Solve is safe to call concurrently.
#ifndef RELAYPLAN_CORE_ORDER_BRANCH_AND_BOUND_TOUR_SOLVER_H_
#define RELAYPLAN_CORE_ORDER_BRANCH_AND_BOUND_TOUR_SOLVER_H_

#include <string_view>

#include "core/order/tour_solver.h"

namespace relayplan {

class BranchAndBoundTourSolver final : public TourSolver {
 public:
  static constexpr int kMaxVertices = 24;

  [[nodiscard]] std::string_view name() const override { return "branch_and_bound"; }
  [[nodiscard]] int max_vertices() const override { return kMaxVertices; }

 protected:
  [[nodiscard]] absl::StatusOr<TourResult> DoSolve(const TourProblem& problem, const TourOptions& options,
                                                   const StopCondition& stop) const override;
};

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_ORDER_BRANCH_AND_BOUND_TOUR_SOLVER_H_
