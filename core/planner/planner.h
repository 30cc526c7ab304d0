// The planner facade: the whole of the paper's Algorithm 1 in one call
// (relay tree -> cluster order -> allocation and execution), in the manner
// of OMPL's SimpleSetup, sharing one field cache across stages and calls.
//
//   1. BuildRelayTree (core/relay), with the line-of-sight model at range_m;
//   2. PruneClustersForTeam: clusters needing more robots than reach the BS
//      become "team too small";
//   3. ComputeClusterCosts: CD between x_mc (and the BS) and x_mc -> goal
//      distances from one uniform field per cluster (both cores);
//   4. OrderClusters (core/order) for the strategy;
//   5. ExecuteMission (core/mission) and ValidatePlan on the result.
// AUTO runs steps 4–5 for all 17 strategies on both cores within the budget,
// and returns the shortest valid mission (ties: the earlier strategy in
// S1…C9 order) with the others listed as runners-up; it is never worse than
// any strategy it completed. With mission.execution PIPELINED (the default)
// AUTO tries every strategy in both modes (ties: PIPELINED) and says which
// it chose; with PAPER only in PAPER mode (the paper's reproduction).
//
// Status codes: InvalidArgument naming the field (as the stages); a tree or
// order made for another map; DeadlineExceeded / Cancelled from `stop` (AUTO
// returns the best plan finished so far when at least one is, and the
// deadline error otherwise); Internal when a plan fails validation (a bug).
//
// Thread safety: re-entrant; the cache is thread-safe and may be shared by
// concurrent calls.
#ifndef RELAYPLAN_CORE_PLANNER_PLANNER_H_
#define RELAYPLAN_CORE_PLANNER_PLANNER_H_

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/common/stop_condition.h"
#include "core/fmm/field_cache.h"
#include "core/grid/occupancy_grid.h"
#include "core/mission/plan.h"
#include "core/mission/travel_table.h"
#include "core/order/cluster_costs.h"
#include "core/order/cluster_order.h"
#include "core/order/strategy.h"
#include "core/relay/relay_tree.h"

namespace relayplan {

inline constexpr std::chrono::milliseconds kDefaultTourBudget{50};

// One stage's wall time and the cache traffic during it.
struct StageTiming {
  std::string stage;  // "relay_tree", "cluster_costs", "order", "execute", "validate", "auto"
  double milliseconds = 0.0;
  int64_t cache_hits = 0;
  int64_t cache_misses = 0;
};

struct PlanRequest {
  Point2 base_station;
  std::vector<Goal> goals;
  std::vector<Robot> robots;
  // nullopt: AUTO.
  std::optional<Strategy> strategy;
  double range_m = 10.0;
  MissionOptions mission;
  std::chrono::nanoseconds tour_budget = kDefaultTourBudget;
  // Run AUTO's strategies on this many threads (at least 1).
  int threads = 2;
  // Bound, in bytes, on the per-request buffers outside the field cache (the
  // travel table, travel_table.h); 0: none. A request that cannot fit is
  // InvalidArgument "request_memory_bytes: …" (memory_budget.h).
  int64_t memory_budget_bytes = 0;
};

// What one strategy produced inside AUTO.
struct StrategyOutcome {
  Strategy strategy = Strategy::kS1ClusterDistance;
  bool ok = false;
  double mission_time_s = 0.0;
  std::string error;  // when !ok
  ExecutionMode execution = ExecutionMode::kPipelined;
};

struct PlanResult {
  RelayTree tree;        // as planned: team-too-small clusters pruned
  ClusterCosts costs;    // of `tree`
  ClusterOrder order;    // the chosen strategy's
  Plan plan;
  Strategy strategy = Strategy::kS1ClusterDistance;  // chosen (AUTO) or requested
  ExecutionMode execution = ExecutionMode::kPipelined;  // the plan's mode (AUTO: chosen)
  bool automatic = false;
  // AUTO: the other (strategy, mode) pairs, best first (failed ones last).
  std::vector<StrategyOutcome> runners_up;
  std::vector<StageTiming> timings;
};

// The CD matrix and CMD/CWD inputs, read from the tree's travel table
// (vertex 0 the BS; CD(v, w) for v < w is vertex v's field at w, mirrored).
// InvalidArgument ("travel table") when the table is another tree's.
[[nodiscard]] absl::StatusOr<ClusterCosts> ClusterCostsFromTravelTable(const RelayTree& tree,
                                                                       const TravelTable& table);

// The same from the fields of `cache`: ComputeTravelTable on `threads`
// threads, then ClusterCostsFromTravelTable. DeadlineExceeded / Cancelled
// from `stop`.
[[nodiscard]] absl::StatusOr<ClusterCosts> ComputeClusterCosts(const OccupancyGrid& grid, const RelayTree& tree,
                                                               FieldCache& cache, int threads,
                                                               const StopCondition& stop = StopCondition());

[[nodiscard]] absl::StatusOr<PlanResult> PlanDeployment(const OccupancyGrid& grid, const PlanRequest& request,
                                                        FieldCache& cache,
                                                        const StopCondition& stop = StopCondition());

// Steps 4–5 for a tree already built and pruned, and its costs: the
// allocation and execution of one strategy (or AUTO). Used by the service's
// Allocate RPC and by PlanDeployment.
// `table`: the tree's travel table when the caller has it (it is computed
// once here otherwise and shared by AUTO's strategies).
[[nodiscard]] absl::StatusOr<PlanResult> PlanFromTree(const OccupancyGrid& grid, RelayTree tree,
                                                      ClusterCosts costs, const PlanRequest& request,
                                                      FieldCache& cache, const StopCondition& stop = StopCondition(),
                                                      const TravelTable* table = nullptr);

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_PLANNER_PLANNER_H_
