// A delay simulator for task-graph plans (issue 11; DESIGN.md "Plans are
// task graphs"). Real robots are late: each GO lasts its nominal duration
// (path length / speed) times a factor drawn uniformly from [1, 1 + delay],
// and optionally one robot stops for a while. The plan is executed twice on
// the same draws:
// - by the graph, by events: a task starts when its robot's previous task and
//   its dependencies have ended, a HOLD ends when its dependencies have ended
//   (the graph's earliest-start schedule with the realised durations);
// - by the time stamps: each task of a robot starts at its nominal start, or
//   when the robot's previous task ends if that is later, and a HOLD ends at
//   its nominal end (or at once when the robot arrived later than that).
// A service is broken when some robot of its chain does not stand on its
// post throughout the realised service (it left, or has not arrived yet).
// The graph's realised timeline is also checked with ValidatePlan
// (PlanValidationOptions::nominal_schedule = false).
//
// Units: seconds, metres. Deterministic for a seed (std::mt19937_64, one
// draw per GO in task order).
//
// Status codes: InvalidArgument naming the field for delay < 0 or not
// finite, a stop_robot out of range, stop_at_s or stop_for_s negative or not
// finite; FailedPrecondition when the plan's graph is malformed.
// Thread safety: pure function.
#ifndef RELAYPLAN_CORE_MISSION_DELAY_SIMULATOR_H_
#define RELAYPLAN_CORE_MISSION_DELAY_SIMULATOR_H_

#include <cstdint>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "core/comm/communication_model.h"
#include "core/grid/occupancy_grid.h"
#include "core/mission/plan.h"
#include "core/relay/relay_tree.h"

namespace relayplan {

struct DelayOptions {
  double delay = 0.5;  // >= 0: each GO's duration is stretched by a factor in [1, 1 + delay]
  uint64_t seed = 1;
  // Optional stop: robot `stop_robot` (index into the plan's robots, -1 for
  // none) halts for stop_for_s seconds in the GO it is on at stop_at_s (or
  // its next GO after that time).
  int stop_robot = -1;
  double stop_at_s = 0.0;
  double stop_for_s = 0.0;
};

struct DelayOutcome {
  Plan by_graph;       // the realised timeline executing the graph
  Plan by_timestamps;  // the realised timeline executing the time stamps
  int services = 0;
  int broken_by_graph = 0;
  int broken_by_timestamps = 0;
  double nominal_mission_s = 0.0;
  double graph_mission_s = 0.0;
  double timestamp_mission_s = 0.0;
  // ValidatePlan on by_graph (realised timeline): OK or its verdict.
  absl::Status graph_validation;
};

[[nodiscard]] absl::StatusOr<DelayOutcome> SimulateDelays(const OccupancyGrid& grid, const CommunicationModel& model,
                                                          const RelayTree& tree, absl::Span<const Robot> robots,
                                                          const MissionOptions& options, const Plan& plan,
                                                          const DelayOptions& delay);

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_MISSION_DELAY_SIMULATOR_H_
