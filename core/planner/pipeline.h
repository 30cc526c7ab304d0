// Pipeline: the one place that sequences the stages of the paper's
// Algorithm 1 (DESIGN.md "The pipeline"). The service's four RPCs, the
// facade (planner.h), AUTO and `relayctl --local` (through the service) all
// run these four operations:
//
//   ComputeRelayTree  BuildRelayTree (core/relay) with line of sight at
//                     range_m.
//   OrderClusters     the client's tree checked (ValidateRelayTree) -> team
//                     admission (core/team) -> clusters too big for the team
//                     removed -> travel table and cluster costs -> the
//                     strategy's order (core/order).
//   Allocate          the same checks, admission, pruning and costs -> the
//                     client's order checked against the pruned tree
//                     (CheckOrderCoversTree) and executed (core/mission) ->
//                     ValidatePlan.
//   PlanDeployment    ComputeRelayTree, then admission, pruning and costs,
//                     then one strategy (order, execute, validate) or AUTO:
//                     all 17 strategies on the pool's threads within the
//                     budget, the shortest valid mission kept (ties: the
//                     earlier strategy in S1…C9 order), the others listed as
//                     runners-up; never worse than any strategy it completed.
//                     AUTO also plans with the first M usable robots for each
//                     M of 1, 2, 5, 10, 20, 50, … below the team that still
//                     fits every cluster (the others stay at their start), so
//                     a team is never worse than any such smaller team under
//                     AUTO (for other M it is not checked: that would take a
//                     run per size).
//
// Outcomes, not errors: robots outside the map, on a blocked cell or not
// connected to the BS are excluded with their reason and the rest planned
// (DESIGN.md "Motion"); clusters the usable robots cannot serve are removed
// (`removed_clusters`, their goals unserved "team too small"); with no usable
// robot, or nothing left to serve, the result is OK with every goal unserved
// (an empty order, a plan without services).
//
// Status codes:
// - InvalidArgument for bad input, carrying a BadInput value
//   (core/common/bad_input.h) that names the field in core's names; a
//   client-supplied tree that fails ValidateRelayTree is bad input naming
//   {"tree.<entity>", index, field} of the first violation. A request never
//   ends in Internal because of what the client sent.
// - DeadlineExceeded / Cancelled from `stop` (AUTO returns the best plan
//   finished so far when at least one is).
// - Internal only for a broken invariant (a plan the executor made that
//   fails ValidatePlan).
//
// Thread safety: every member function is const and thread-safe; the field
// cache is shared by concurrent calls.
#ifndef RELAYPLAN_CORE_PLANNER_PIPELINE_H_
#define RELAYPLAN_CORE_PLANNER_PIPELINE_H_

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/common/stage_timing.h"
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

struct PipelineOptions {
  // Bytes the pipeline's own field cache may hold (ignored when the cache is
  // the caller's).
  int64_t field_cache_bytes = int64_t{512} << 20;
  // The tour solver's budget per ordering (it also stops at the call's
  // budget); > 0.
  std::chrono::nanoseconds tour_budget = kDefaultTourBudget;
  // Threads one call uses for the travel table and AUTO's strategies (>= 1).
  int threads = 2;
  // Bound, in bytes, on one call's buffers outside the field cache (the
  // travel table, travel_table.h); 0: none. A call that cannot fit is
  // InvalidArgument "request_memory_bytes: …" (core/common/memory_budget.h).
  int64_t request_memory_bytes = 0;
};

struct TreeRequest {
  Point2 base_station;      // metres, finite, on a free cell
  std::vector<Goal> goals;  // ids unique and non-empty
  double range_m = 10.0;    // metres; at least one cell diagonal
};

struct TreeResult {
  RelayTree tree;
  std::vector<StageTiming> timings;
};

struct OrderRequest {
  RelayTree tree;  // as ComputeRelayTree (or an earlier OrderClusters) made it
  std::vector<Robot> robots;
  Strategy strategy = Strategy::kS1ClusterDistance;
};

struct AllocateRequest {
  RelayTree tree;      // as OrderClusters returned it
  ClusterOrder order;  // as OrderClusters returned it for that tree and team
  std::vector<Robot> robots;
  MissionOptions mission;
};

struct PlanRequest {
  Point2 base_station;
  std::vector<Goal> goals;
  std::vector<Robot> robots;
  // nullopt: AUTO.
  std::optional<Strategy> strategy;
  double range_m = 10.0;
  MissionOptions mission;
};

// What one strategy produced inside AUTO.
struct StrategyOutcome {
  Strategy strategy = Strategy::kS1ClusterDistance;
  bool ok = false;
  double mission_time_s = 0.0;
  std::string error;  // when !ok
  ExecutionMode execution = ExecutionMode::kPipelined;
};

// The tree a team can serve and its costs (the common part of the results).
struct TeamTree {
  RelayTree tree;                     // clusters too big for the team removed, renumbered
  std::vector<int> removed_clusters;  // ids of the clusters removed, in the tree given
  int usable_robots = 0;              // robots that reach the BS
  ClusterCosts costs;                 // of `tree`
};

struct OrderResult {
  TeamTree team;
  ClusterOrder order;
  std::vector<StageTiming> timings;
};

struct AllocateResult {
  TeamTree team;
  Plan plan;
  std::vector<StageTiming> timings;
};

struct PlanResult {
  RelayTree tree;                     // as planned: team-too-small clusters removed
  std::vector<int> removed_clusters;  // ids in the tree as built
  ClusterCosts costs;                 // of `tree`
  ClusterOrder order;                 // the chosen strategy's
  Plan plan;
  Strategy strategy = Strategy::kS1ClusterDistance;  // chosen (AUTO) or requested
  ExecutionMode execution = ExecutionMode::kPipelined;  // the plan's mode (AUTO: chosen)
  bool automatic = false;
  // AUTO: 0 when the whole team's plan won; otherwise the smaller team
  // (1, 2, 5, 10, 20, 50, … robots, the first usable ones) whose plan won,
  // the other robots staying at their start.
  int robots_used = 0;
  // AUTO: the other (strategy, mode) pairs, best first (failed ones last).
  // With mission.execution PIPELINED, AUTO tries every strategy in both modes
  // (ties: the earlier strategy, then PIPELINED); with PAPER only in PAPER.
  std::vector<StrategyOutcome> runners_up;
  std::vector<StageTiming> timings;
};

class Pipeline {
 public:
  // With a field cache of its own (options.field_cache_bytes).
  explicit Pipeline(PipelineOptions options = {});
  // With the caller's cache, which must outlive the pipeline.
  Pipeline(FieldCache& cache, PipelineOptions options);
  ~Pipeline();
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  [[nodiscard]] absl::StatusOr<TreeResult> ComputeRelayTree(const OccupancyGrid& grid, const TreeRequest& request,
                                                            const StopCondition& stop = StopCondition()) const;
  [[nodiscard]] absl::StatusOr<OrderResult> OrderClusters(const OccupancyGrid& grid, const OrderRequest& request,
                                                          const StopCondition& stop = StopCondition()) const;
  [[nodiscard]] absl::StatusOr<AllocateResult> Allocate(const OccupancyGrid& grid, const AllocateRequest& request,
                                                        const StopCondition& stop = StopCondition()) const;
  [[nodiscard]] absl::StatusOr<PlanResult> PlanDeployment(const OccupancyGrid& grid, const PlanRequest& request,
                                                          const StopCondition& stop = StopCondition()) const;

  // Steps after the tree for a tree already pruned for `request.robots` and
  // its costs: one strategy or AUTO (request.strategy), executed and
  // validated. `table`: the tree's travel table when the caller has it.
  // request.base_station, goals and range_m are not read (the tree's are).
  [[nodiscard]] absl::StatusOr<PlanResult> PlanFromTree(const OccupancyGrid& grid, RelayTree tree,
                                                        ClusterCosts costs, const PlanRequest& request,
                                                        const StopCondition& stop = StopCondition(),
                                                        const TravelTable* table = nullptr) const;

  [[nodiscard]] FieldCache& cache() const { return *cache_; }
  [[nodiscard]] const PipelineOptions& options() const { return options_; }

 private:
  struct Admitted;
  [[nodiscard]] absl::StatusOr<Admitted> AdmitAndCost(const OccupancyGrid& grid, const RelayTree& tree,
                                                      const std::vector<Robot>& robots,
                                                      std::vector<StageTiming>& timings,
                                                      const StopCondition& stop) const;
  [[nodiscard]] CacheCounts Counts() const;
  [[nodiscard]] TravelTableOptions TableOptions() const {
    return TravelTableOptions{options_.threads, options_.request_memory_bytes};
  }

  PipelineOptions options_;
  std::unique_ptr<FieldCache> own_cache_;
  FieldCache* cache_;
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

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_PLANNER_PIPELINE_H_
