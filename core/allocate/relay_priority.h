// Relay-priority allocation of one cluster's goals to robots (paper Sect. 5.1).
//
// The paper gives relay goals priority over primary goals ("without deploying
// the relays, the robots that visit the primary goals cannot transmit data")
// by scaling the relay columns of the distance matrix D before one Hungarian
// assignment, eq. (1):
//
//     D*_relay = D_relay · min(D) / max(D_relay),
//
// so that every relay cost is at most min(D), hence at most every primary cost.
// Eq. (1) is undefined or wrong when min(D) = 0 (every relay cost becomes 0,
// so relays are no longer told apart) or when some cost is +inf (unreachable:
// min/max and the product lose their meaning). DESIGN.md ("Allocation") fixes
// the allocation as the two-phase assignment, which keeps the priority in all
// cases:
//
//   1. relay positions with all robots: a maximum-cardinality assignment of
//      minimum relay cost (SolveLinearAssignment on D_relay);
//   2. primary goals with the robots that phase 1 left, likewise.
//
// How the two relate (tested in relay_priority_test.cc). Wherever eq. (1) is
// defined (all costs finite, min(D) > 0) and costs are generic (no ties):
//   - both give every relay a robot when robots >= relays, and otherwise give
//     every robot a relay: the priority itself, which is what "equivalent"
//     means in DESIGN.md;
//   - both assign the same number of primary goals, min(robots − relays,
//     primaries) (or 0);
//   - both return the same pairs when there are no primary goals or no robot
//     is left for them (robots <= relays).
// They can pick different robots for the relays when robots are left for
// primary goals: eq. (1) minimises s·relay_cost + primary_cost jointly with
// s = min(D)/max(D_relay) <= 1, whereas the two-phase form minimises the relay
// cost first (the fastest chain deployment), then the primary cost. The
// two-phase relay cost is never higher and eq. (1)'s scaled objective is
// never higher; the test RelayPriorityTest.Eq1AndTwoPhaseCanPickDifferentRelayRobots
// shows a 2-robot case where they differ.
//
// Units: costs in metres (FMM distances) or seconds, the same for both
// matrices. Rows are robots, columns tasks. +inf marks an unreachable pair.
//
// Complexity: two (or one) runs of SolveLinearAssignment, O(n² m) each.
// Thread safety: reentrant, no state.
#ifndef RELAYPLAN_CORE_ALLOCATE_RELAY_PRIORITY_H_
#define RELAYPLAN_CORE_ALLOCATE_RELAY_PRIORITY_H_

#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "core/allocate/linear_assignment.h"
#include "core/common/stop_condition.h"

namespace relayplan {

// Who takes which relay position and which primary goal. A robot holds at
// most one task of either kind.
struct RelayPriorityAssignment {
  std::vector<int> relay_to_robot;    // per relay task: a robot or kUnassigned
  std::vector<int> primary_to_robot;  // per primary task: a robot or kUnassigned
  std::vector<int> robot_to_relay;    // per robot: a relay task or kUnassigned
  std::vector<int> robot_to_primary;  // per robot: a primary task or kUnassigned
  double relay_cost = 0.0;            // Σ relay_costs over the relay pairs (unscaled)
  double primary_cost = 0.0;          // Σ primary_costs over the primary pairs
  int relay_pairs = 0;
  int primary_pairs = 0;

  friend bool operator==(const RelayPriorityAssignment&, const RelayPriorityAssignment&) = default;
};

// The allocation of DESIGN.md: the two-phase assignment described above.
// `relay_costs` is robots × relay tasks, `primary_costs` robots × primary
// tasks (either may have 0 columns; both must have one row per robot).
//
// Returns:
//   InvalidArgument    the row counts differ, or an entry is NaN or -inf;
//   DeadlineExceeded / Cancelled   `stop` fired.
[[nodiscard]] absl::StatusOr<RelayPriorityAssignment> AssignWithRelayPriority(
    const Eigen::Ref<const Eigen::MatrixXd>& relay_costs,
    const Eigen::Ref<const Eigen::MatrixXd>& primary_costs, const StopCondition& stop = StopCondition());

// The paper's eq. (1) as written: one assignment on [D*_relay | D_primary].
// With no relay tasks it is the plain assignment on D_primary.
//
// Returns:
//   InvalidArgument    the row counts differ; an entry is NaN, -inf or +inf
//                      (eq. (1) is undefined with infinite costs); min(D) <= 0
//                      while there are relay tasks (eq. (1) needs min(D) > 0);
//   DeadlineExceeded / Cancelled   `stop` fired.
[[nodiscard]] absl::StatusOr<RelayPriorityAssignment> AssignWithRelayPriorityEq1(
    const Eigen::Ref<const Eigen::MatrixXd>& relay_costs,
    const Eigen::Ref<const Eigen::MatrixXd>& primary_costs, const StopCondition& stop = StopCondition());

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_ALLOCATE_RELAY_PRIORITY_H_
