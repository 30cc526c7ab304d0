// Re-assignment of one freed robot (DESIGN.md "Allocation": when one robot
// frees up alone, the assignment is a single row).
//
// With one row, the linear assignment is the cheapest remaining task: exact,
// O(k) for k remaining tasks, the same answer SolveLinearAssignment gives on
// that row restricted to those tasks (ties: the lower task index).
//
// Units: costs in metres (FMM distances from where the robot stands) or
// seconds. Thread safety: reentrant, no state.
#ifndef RELAYPLAN_CORE_ALLOCATE_REASSIGN_H_
#define RELAYPLAN_CORE_ALLOCATE_REASSIGN_H_

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "core/allocate/linear_assignment.h"

namespace relayplan {

// The cheapest task among `remaining_tasks` (indices into `task_costs`, one
// entry per task for the freed robot; a row of a robots × tasks matrix binds
// without a copy). Ties go to the lower task index. Returns kUnassigned when
// `remaining_tasks` is empty or every one of them costs +inf.
//
// Returns InvalidArgument when an index is outside [0, task_costs.size()) or
// a remaining task's cost is NaN or -inf.
[[nodiscard]] absl::StatusOr<int> CheapestRemainingTask(
    const Eigen::Ref<const Eigen::RowVectorXd, 0, Eigen::InnerStride<>>& task_costs,
    absl::Span<const int> remaining_tasks);

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_ALLOCATE_REASSIGN_H_
