// IteratedLocalSearchTourSolver: the heuristic for tours too large for the
// exact solvers (paper Sect. 5.2.1 uses nearest neighbour + 2-opt above 20
// clusters; this is that, made stronger).
//
// Algorithm.
//  1. Nearest-neighbour tour from vertex 0.
//  2. Local search to a local optimum of 2-opt and Or-opt (segments of 1–3
//     vertices moved elsewhere, forward or reversed), with neighbour lists
//     (the k cheapest partners of each vertex) and don't-look bits (a queue of
//     vertices whose surroundings changed), first improvement.
//  3. Iterated local search: a localised double-bridge kick (two adjacent
//     random segments of up to `max_kick_segment` vertices swap places, which
//     keeps every segment's direction), re-optimisation from the 8 touched
//     vertices only, kept if the tour is no longer, undone otherwise. It
//     stops after `kicks_per_vertex · n` kicks, at max_effort kicks, or when
//     the time budget runs out, whichever comes first.
// Symmetric costs (checked exactly) reverse the shorter side of the tour in
// 2-opt; asymmetric costs reverse the segment itself and re-cost it from
// prefix sums of the forward and backward edge costs along the tour (O(1)
// per evaluated move, O(n) per applied move). Open paths on symmetric costs
// become closed tours with a dummy vertex joined to vertex 0 at cost 0 and to
// everything else at one large constant; open paths on asymmetric costs set
// the cost of every edge into vertex 0 to 0.
//
// Guarantee: heuristic; never proven optimal except for n <= 5 (then all
// orders are enumerated). Measured on the shared LKH-3 references (closed
// Euclidean tours, Release, one thread): see tests/benchmark/order.
// Complexity: O(n^2) set-up (neighbour lists, initial tour), then about
// O(k + segment) per kick for symmetric costs and O(n) per applied move for
// asymmetric ones.
// Effort unit: one kick. Deterministic for a fixed `TourOptions::seed` when
// only the effort limit (or the own kick limit) stops it.
//
// Thread safety: stateless apart from immutable parameters; Solve is safe to
// call concurrently.
#ifndef RELAYPLAN_CORE_ORDER_LOCAL_SEARCH_TOUR_SOLVER_H_
#define RELAYPLAN_CORE_ORDER_LOCAL_SEARCH_TOUR_SOLVER_H_

#include <cstdint>
#include <string_view>

#include "core/order/tour_solver.h"

namespace relayplan {

class IteratedLocalSearchTourSolver final : public TourSolver {
 public:
  struct Parameters {
    int neighbours = 10;          // neighbour-list length k, >= 1
    int max_kick_segment = 30;    // longest segment a kick moves, >= 1
    int64_t kicks_per_vertex = 5;  // own stopping rule: kicks <= this · n; 0: local search only
  };

  IteratedLocalSearchTourSolver() = default;
  explicit IteratedLocalSearchTourSolver(Parameters parameters) : parameters_(parameters) {}

  [[nodiscard]] std::string_view name() const override { return "iterated_local_search"; }
  [[nodiscard]] const Parameters& parameters() const { return parameters_; }

 protected:
  [[nodiscard]] absl::StatusOr<TourResult> DoSolve(const TourProblem& problem, const TourOptions& options,
                                                   const StopCondition& stop) const override;

 private:
  Parameters parameters_;
};

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_ORDER_LOCAL_SEARCH_TOUR_SOLVER_H_
