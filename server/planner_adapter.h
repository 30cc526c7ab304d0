// Planner: the server's single way into the planning core. Each method takes
// validated core values and a StopCondition and returns core results; the
// handlers convert on either side (validate -> FromProto -> Planner -> ToProto
// -> ToGrpcStatus). No algorithm code lives here, only the calls, in the
// order core/planner/planner.h documents for Algorithm 1:
//
//   ComputeRelayTree  BuildRelayTree (line of sight at the request's range).
//   OrderClusters     RobotsReachingBaseStation -> PruneClustersForTeam ->
//                     ComputeClusterCosts -> OrderClusters.
//   Allocate          the same pruning and costs (recomputed from the cached
//                     fields, so the wire order carries no cost matrix) ->
//                     ExecuteMission -> ValidatePlan (a plan failing it is
//                     Internal: a bug).
//   PlanDeployment    core's PlanDeployment facade (AUTO included).
// One FieldCache (--cache_bytes) serves every stage and every request. Stage
// budgets come out of the call's budget: the tour solver gets
// min(tour_budget, what is left of the call).
//
// Status codes: those of the core stages, with InvalidArgument messages that
// start with a field ("robots[0].start: ...") turned into BadRequest field
// violations by the handlers (api::WithFieldViolation).
//
// Thread safety: all member functions are thread-safe (the core's caches
// are).
#ifndef RELAYPLAN_SERVER_PLANNER_ADAPTER_H_
#define RELAYPLAN_SERVER_PLANNER_ADAPTER_H_

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/common/geometry.h"
#include "core/common/stop_condition.h"
#include "core/grid/occupancy_grid.h"
#include "core/mission/plan.h"
#include "core/mission/travel_table.h"
#include "core/order/cluster_costs.h"
#include "core/order/cluster_order.h"
#include "core/order/strategy.h"
#include "core/planner/planner.h"
#include "core/relay/relay_tree.h"
#include "server/server_metrics.h"

namespace relayplan {
class FieldCache;
}  // namespace relayplan

namespace relayplan::server {

struct PlannerOptions {
  // Bound on the core's field cache (--cache_bytes).
  int64_t field_cache_bytes = int64_t{512} << 20;
  // The tour solver's budget per ordering (--tour_budget_ms).
  std::chrono::nanoseconds tour_budget = kDefaultTourBudget;
  // Threads one request uses for cluster costs and AUTO's strategies.
  int threads_per_request = 2;
  // Bound on one request's buffers outside the field cache (the travel
  // table: PlanRequest::memory_budget_bytes), bytes; 0: none. Beyond it the
  // stages return InvalidArgument "request_memory_bytes: …"
  // (core/common/memory_budget.h), LIMIT_EXCEEDED on the wire.
  int64_t request_memory_bytes = 0;
};

struct RelayTreeInputs {
  Point2 base_station;       // metres
  std::vector<Goal> goals;   // ids unique and non-empty
  double comm_range_m = 10;  // metres, > 0
};

// A tree pruned for a team, and its costs.
struct PrunedTree {
  RelayTree tree;                     // clusters renumbered
  std::vector<int> removed_clusters;  // indices into the tree given
  int usable_robots = 0;              // robots that reach the BS
  ClusterCosts costs;
  TravelTable table;  // of `tree`; the costs are read from it
  std::vector<StageTiming> timings;
};

struct OrderOutcome {
  PrunedTree pruned;
  ClusterOrder order;
};

struct AllocateOutcome {
  PrunedTree pruned;
  Plan plan;
};

class Planner {
 public:
  explicit Planner(PlannerOptions options);
  ~Planner();
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;

  // The relay tree of paper Sect. 4 on `grid` (with the request's blocking
  // rule). Codes: those of core's BuildRelayTree (InvalidArgument,
  // DeadlineExceeded, Cancelled, Internal).
  [[nodiscard]] absl::StatusOr<RelayTree> ComputeRelayTree(const OccupancyGrid& grid, const RelayTreeInputs& inputs,
                                                           const StopCondition& stop) const;

  // Orders `tree` (as ComputeRelayTree made it, for `grid`) for `robots`
  // with `strategy` (never AUTO). InvalidArgument "robots: ..." when no robot
  // reaches the BS.
  [[nodiscard]] absl::StatusOr<OrderOutcome> OrderClusters(const OccupancyGrid& grid, const RelayTree& tree,
                                                           const std::vector<Robot>& robots, Strategy strategy,
                                                           const StopCondition& stop) const;

  // Executes `order` (made by OrderClusters for this tree and team) into a
  // validated plan.
  [[nodiscard]] absl::StatusOr<AllocateOutcome> Allocate(const OccupancyGrid& grid, const RelayTree& tree,
                                                         const ClusterOrder& order, const std::vector<Robot>& robots,
                                                         const MissionOptions& mission,
                                                         const StopCondition& stop) const;

  // The whole pipeline; `strategy` nullopt is AUTO.
  [[nodiscard]] absl::StatusOr<PlanResult> PlanDeployment(const OccupancyGrid& grid, const RelayTreeInputs& inputs,
                                                          const std::vector<Robot>& robots,
                                                          std::optional<Strategy> strategy,
                                                          const MissionOptions& mission,
                                                          const StopCondition& stop) const;

  // The field cache's figures, for the metrics.
  [[nodiscard]] FieldCacheStats field_cache_stats() const;

 private:
  // The travel table's threads and memory bound.
  TravelTableOptions TableOptions() const {
    return TravelTableOptions{options_.threads_per_request, options_.request_memory_bytes};
  }
  // ValidateMissionInput, team pruning and the costs of the pruned tree.
  [[nodiscard]] absl::StatusOr<PrunedTree> PruneAndCost(const OccupancyGrid& grid, const RelayTree& tree,
                                                        const std::vector<Robot>& robots,
                                                        const MissionOptions& mission,
                                                        const StopCondition& stop) const;

  PlannerOptions options_;
  std::unique_ptr<FieldCache> field_cache_;  // thread-safe
};

}  // namespace relayplan::server

#endif  // RELAYPLAN_SERVER_PLANNER_ADAPTER_H_
