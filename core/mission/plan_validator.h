// ValidatePlan: an independent check of a plan against DESIGN.md's "Mission
// semantics" and "Motion", written apart from the executor (it reads only
// the grid, the communication model, the tree's goals and the plan).
//
// Checks, with tolerances of 1 µs + 1e-9 (relative) in time (so 1 µs up to
// 1000 s of mission, then relative: times of 1e6 s or more carry rounding of
// many legs) and 1e-6 (relative) + 1 mm in distance:
// - one schedule per robot, ids and starts as requested; a robot not
//   4-connected to the BS has no segments;
// - each schedule starts at time 0 at the robot's start and is contiguous in
//   time and space; a stay has one point; a leg's consecutive points lie in
//   the same or 8-adjacent free cells, a diagonal step only with both side
//   cells free, or (a path thinned to its corners, plan.h KeepPathCorners)
//   are a straight run of such steps along a row, column or diagonal, both
//   on the line through their cells' centres; a leg lasts at least its
//   length / speed; distance_m is the sum of leg lengths;
// - each service: the visitor stands still in the goal's cell throughout
//   [start, end], which lasts at least service_time_s; every chain robot
//   stands still on its stated position throughout; the BS, the chain (BS
//   outward) and the goal's cell are linked hop by hop;
// - every goal of the tree is served exactly once or listed unserved exactly
//   once; mission_time_s is the end of the last service; lower_bound_s does
//   not exceed it; total_distance_m is the sum over robots.
// - the task graph (DESIGN.md "Plans are task graphs"): ids are indices;
//   each robot's tasks start where its previous one ended; each GO is its
//   robot's next leg (same path and times), each HOLD and SERVE a stand
//   still on its position throughout; the graph is acyclic and its time
//   stamps are its earliest-start schedule with nominal durations (or, for a
//   realised timeline, respect every dependency and last at least the
//   nominal durations); each service has its own SERVE task (same robot,
//   goal and times), which depends on its visitor's previous task and, for
//   each chain link, on the task before the HOLD of that robot at that post,
//   and that HOLD depends on the SERVE; every SERVE task is a service's.
// Positions along a leg are taken at constant speed over its duration.
//
// Returns OK or FailedPrecondition naming the first violation, in a fixed
// order whatever `pool`: robot by robot, then the task graph, then the
// services, goals and totals. With a `pool`, the BS's connected cells, the
// schedules, the task graph and the services are checked on the calling
// thread and one of its workers.
// Thread safety: pure function.
#ifndef RELAYPLAN_CORE_MISSION_PLAN_VALIDATOR_H_
#define RELAYPLAN_CORE_MISSION_PLAN_VALIDATOR_H_

#include "absl/status/status.h"
#include "absl/types/span.h"
#include "core/comm/communication_model.h"
#include "core/common/thread_pool.h"
#include "core/grid/occupancy_grid.h"
#include "core/mission/plan.h"
#include "core/relay/relay_tree.h"

namespace relayplan {

struct PlanValidationOptions {
  // True: the tasks' time stamps must be the graph's earliest-start schedule
  // with nominal durations (a planned timeline). False: they need only
  // respect every dependency and the nominal durations as minimums (a
  // realised timeline, e.g. from the delay simulator).
  bool nominal_schedule = true;
};

[[nodiscard]] absl::Status ValidatePlan(const OccupancyGrid& grid, const CommunicationModel& model,
                                        const RelayTree& tree, absl::Span<const Robot> robots,
                                        const MissionOptions& options, const Plan& plan,
                                        const PlanValidationOptions& check = PlanValidationOptions(),
                                        ThreadPool* pool = nullptr);

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_MISSION_PLAN_VALIDATOR_H_
