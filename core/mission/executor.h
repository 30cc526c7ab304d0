// ExecuteMission: the event-driven execution of a cluster order (paper
// Sect. 5.1 and 6; DESIGN.md "Concurrent strategies", "Mission semantics",
// "Motion", "Allocation"). No fixed time step: time jumps from event to event
// (a robot arrives at a relay position or a goal, a service ends).
//
// Rules, as DESIGN.md fixes them:
// - Robots whose start cell is not connected to the BS take no part.
//   Every cluster must fit the rest of the team (relays + 1 visitor); use
//   PruneClustersForTeam (core/team) first.
// - A cluster is open from the moment robots are sent to all its relay
//   positions (the chain BS -> x_mc, then x_mc); it is ready once they all
//   stand there, and done when all its primary goals are served; then all its
//   robots are free. It is eligible when its parent is the BS or is open or
//   done.
// - Whenever robots become free, the policy opens clusters in graph order
//   (level, then CD from the BS, then id), skipping any whose relays plus one
//   visitor the free robots cannot cover: LC the eligible clusters of the
//   lowest level with unfinished clusters; MC eligible clusters of any level;
//   MP and sequential strategies at most one open cluster (MP: the eligible
//   one with most unserved goals; sequential: the next of the sequence).
// - Relay positions of the clusters being opened are filled first (Hungarian
//   on travel distance over the free robots); then the remaining free robots
//   are shared among the open clusters that still have unassigned goals in
//   proportion to those goals (largest remainder, at least one each while
//   robots last, never more than a cluster's unassigned goals), each share
//   chosen by Hungarian on distance to the cluster's x_mc; inside a cluster
//   robots take goals by Hungarian and, when they finish one, the cheapest
//   unassigned goal of the same cluster from where they stand. A robot left
//   without a goal is free; free robots wait where they stand.
// - A visitor serves a goal from max(its arrival, the cluster ready time) for
//   service_time_s, with the cluster's relays (BS outward) as its chain.
// - Every trip, hold and service is recorded as a task of the plan's graph
//   (plan.h, task_graph.h) with its dependencies. Modes (options.execution):
//   PAPER returns the graph of the rules above, whose earliest-start schedule
//   is the simulated one (a trip decided at a dispatch waits for the event
//   that freed the robots: PAPER's barrier). PIPELINED returns the shorter
//   of two barrier-free graphs: PAPER's assignments re-timed (a robot leaves
//   as soon as its own tasks allow; consecutive HOLDs on one post merge), and
//   a look-ahead dispatch: a cluster counts as finished for opening the next
//   once all its goals are given out; the posts of an opening cluster go to
//   whoever reaches them first (bottleneck, then total, assignment on
//   arrival time), counting each robot whose remaining work is all decided
//   from the time it becomes free (it leaves for the post then); a robot
//   standing on, on its way to or due at a post's cell holds it for the new
//   cluster too (a relay on a shared trunk stays). Never longer than PAPER.
//   options.robots_used limits the robots taking part (the others idle at
//   their start).
// Costs are FMM distances (first-order, 4-neighbour, metres) from the travel
// table and the uniform-speed fields of the cache; paths are descents of the
// same fields; a leg lasts its polyline length / speed (the rules: the Travel
// class in executor.cc).
//
// Termination: whenever no cluster is open, every usable robot is free and a
// servable cluster fits the whole team, so something opens; each event
// either serves a goal or moves a robot to a fixed target. An event queue that
// runs dry with unfinished clusters is a broken invariant (Internal).
//
// Status codes: InvalidArgument (naming the field) for speed_mps <= 0 or not
// finite, service_time_s < 0, no robots, empty or duplicate robot ids, a robot
// start that is not finite, outside the map or on a blocked cell, an order
// whose sequence or graph does not cover the tree's clusters, a tree made for
// another map, a cluster that does not fit the team; DeadlineExceeded /
// Cancelled from `stop`; Internal for a broken invariant.
//
// Thread safety: re-entrant; the cache is thread-safe.
#ifndef RELAYPLAN_CORE_MISSION_EXECUTOR_H_
#define RELAYPLAN_CORE_MISSION_EXECUTOR_H_

#include <optional>
#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "core/common/stop_condition.h"
#include "core/common/thread_pool.h"
#include "core/fmm/field_cache.h"
#include "core/grid/occupancy_grid.h"
#include "core/mission/plan.h"
#include "core/travel/travel_table.h"
#include "core/order/cluster_order.h"
#include "core/relay/relay_tree.h"

namespace relayplan {

// Runs the mission. `cluster_distance` is the (K+1)×(K+1) CD matrix the order
// was made from (vertex 0 the BS), used for graph-order ties. `table` is the
// tree's travel table (travel_table.h); when null it is computed here on one
// thread (pass it when several missions share a tree). InvalidArgument
// ("travel table") when it was made for another tree.
// The plan is in options.execution's mode, with its task graph.
// `pool` (optional): PIPELINED's two simulations (PAPER's assignments and the
// look-ahead dispatch) run side by side on the caller and one helper of it
// (ParallelFor; one after the other when no helper is free), each with its
// own paths; null: one after the other, sharing paths. The plan is the same.
[[nodiscard]] absl::StatusOr<Plan> ExecuteMission(const OccupancyGrid& grid, const RelayTree& tree,
                                                  absl::Span<const Robot> robots, const ClusterOrder& order,
                                                  const Eigen::MatrixXd& cluster_distance,
                                                  const MissionOptions& options, FieldCache& cache,
                                                  const StopCondition& stop = StopCondition(),
                                                  const TravelTable* table = nullptr, ThreadPool* pool = nullptr);

struct MissionPlans {
  std::optional<Plan> paper;
  std::optional<Plan> pipelined;
};

// Both modes from one execution (PIPELINED is PAPER's graph without its
// barriers, so the two share the simulation); options.execution is ignored.
// `pool`: as for ExecuteMission.
[[nodiscard]] absl::StatusOr<MissionPlans> ExecuteMissionBothModes(const OccupancyGrid& grid, const RelayTree& tree,
                                                                   absl::Span<const Robot> robots,
                                                                   const ClusterOrder& order,
                                                                   const Eigen::MatrixXd& cluster_distance,
                                                                   const MissionOptions& options, FieldCache& cache,
                                                                   const StopCondition& stop = StopCondition(),
                                                                   const TravelTable* table = nullptr,
                                                                   ThreadPool* pool = nullptr);

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_MISSION_EXECUTOR_H_
