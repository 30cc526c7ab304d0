// The task graph of a plan (DESIGN.md "Plans are task graphs"): its
// earliest-start schedule and the per-robot legs, stays and service times
// derived from it. Used by the executor (the nominal schedule), the delay
// simulator (a realised one) and the plan validator (to check time stamps
// against the graph).
//
// Graph rules (plan.h, struct Task): a task starts no earlier than its
// robot's previous task ends; a GO or SERVE starts no earlier than each of
// its depends_on ends; a HOLD ends no earlier than its start and each of its
// depends_on ends. The earliest-start schedule takes every bound with
// equality, in O(tasks + dependencies) time (Kahn's topological order).
//
// Thread safety: pure functions.
#ifndef RELAYPLAN_CORE_MISSION_TASK_GRAPH_H_
#define RELAYPLAN_CORE_MISSION_TASK_GRAPH_H_

#include <vector>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "core/mission/plan.h"

namespace relayplan {

struct TaskTimes {
  double start_s = 0.0;
  double end_s = 0.0;
};

// Seconds per task: GO its path length / speed_mps, SERVE service_time_s,
// HOLD 0 (a HOLD lasts until its dependencies end). Precondition: speed > 0.
// `go_lengths` (optional): per task, a GO's PathLength of its path when the
// caller has it (the executor measured each leg when it made it), so the
// paths are not measured again; empty: measured here.
[[nodiscard]] std::vector<double> NominalDurations(absl::Span<const Task> tasks, const MissionOptions& options,
                                                   absl::Span<const double> go_lengths = {});

// The earliest-start schedule of `tasks` when GO and SERVE task i lasts
// `durations[i]` seconds (durations.size() == tasks.size()).
// FailedPrecondition naming the task when an id, robot or dependency is out
// of range (robot_count robots), a task's id is not its index, or the graph
// has a cycle.
[[nodiscard]] absl::StatusOr<std::vector<TaskTimes>> EarliestStartSchedule(absl::Span<const Task> tasks,
                                                                           int robot_count,
                                                                           absl::Span<const double> durations);

// Rebuilds, from plan.tasks and their time stamps: each robot's segments
// (a leg per GO; a stay per HOLD or SERVE and per wait between tasks, role
// primary before a SERVE and idle otherwise; stays at one position with the
// same role and cluster merged; an idle stay to the mission end), its
// distance_m and total_distance_m, each service's start and end (from its
// SERVE task, Service::task), the services' order (start, then goal) and
// mission_time_s (the last service end) and relays_used (robots with a HOLD
// task). Robots that do not reach the BS keep no segments. FailedPrecondition when a service names no SERVE task.
// `go_lengths`: as for NominalDurations (per task of plan.tasks).
[[nodiscard]] absl::Status DeriveScheduleFromTasks(Plan& plan, absl::Span<const double> go_lengths = {});

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_MISSION_TASK_GRAPH_H_
