// Pipeline: the one place that sequences the stages of the paper's
// Algorithm 1 (DESIGN.md "The pipeline"). The service's four RPCs, the
// facade (planner.h), AUTO and `relayctl --local` (through the service) all
// run these four operations:
//
//   ComputeRelayTree  BuildRelayTree (core/relay) with line of sight at
//                     range_m.
//   OrderClusters     the client's tree checked (ValidateRelayTree) -> team
//                     admission (core/team) -> clusters too big for the team
//                     removed, and fewest-hop clusters appended for their
//                     goals the team can reach (core/relay/
//                     fewest_hop_clusters.h) -> travel table and cluster
//                     costs -> the strategy's order (core/order).
//   Allocate          the same checks, admission, pruning and costs -> the
//                     client's order checked against the pruned tree
//                     (CheckOrderCoversTree) and executed (core/mission) ->
//                     ValidatePlan.
//   PlanDeployment    ComputeRelayTree, then admission, pruning and costs,
//                     then one strategy (order, execute, validate) or AUTO:
//                     all 17 strategies (and LS, auto_local_search) on the
//                     pool's threads within the budget, in the request's mode
//                     and, for PIPELINED, in PAPER mode too; the shortest
//                     valid mission kept (ties: the earlier strategy in S1…C9
//                     order, then PIPELINED, LS last), the others listed as
//                     runners-up; never worse than any strategy it completed,
//                     and a PIPELINED AUTO never worse than a PAPER one.
//                     AUTO also plans with the first M usable robots for each
//                     M of the ladder 1, 2, 5, 10, 20, 50, … below the team
//                     (the others stay at their start), each on the tree a
//                     request with M robots plans on (its own pruning and
//                     fewest-hop clusters; sizes with the same tree share its
//                     travel table), and keeps the plan that serves the most
//                     goals, then the shortest (ties: the larger team). So
//                     AUTO with N robots is never worse than AUTO with any
//                     ladder size M < N: it serves at least as many goals and,
//                     with as many, is not slower (AUTO(M)'s candidates are a
//                     subset of AUTO(N)'s). With request.auto_team_sizes
//                     kEvery every M < N is planned so (the guarantee for any
//                     M, at about one AUTO per size: 5-15x at 200-500 goals).
//                     A smaller team's tree that
//                     serves fewer goals than the best plan so far is skipped
//                     before its travel table is made.
//
// Outcomes, not errors: robots outside the map, on a blocked cell or not
// connected to the BS are excluded with their reason and the rest planned
// (DESIGN.md "Motion"); clusters the usable robots cannot serve are removed
// (`removed_clusters`); their goals with at most as many line-of-sight hops
// from the BS as there are usable robots are served by fewest-hop clusters,
// the others are unserved "team too small" (no plan could serve them); with no usable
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
#include "core/common/thread_pool.h"
#include "core/fmm/field_cache.h"
#include "core/grid/occupancy_grid.h"
#include "core/mission/plan.h"
#include "core/travel/travel_costs.h"
#include "core/travel/travel_table.h"
#include "core/order/cluster_costs.h"
#include "core/order/cluster_order.h"
#include "core/order/sequence_search.h"
#include "core/order/strategy.h"
#include "core/planner/requests.h"
#include "core/relay/relay_tree.h"

namespace relayplan {

// A wall-clock safety cap per ordering. The tour solvers stop on their own
// deterministic limits first (auto_tour_solver.h), so a plan is a function of
// the request, not of the machine's load.
inline constexpr std::chrono::milliseconds kDefaultTourBudget{1000};

struct PipelineOptions {
  // Bytes the pipeline's own field cache may hold (ignored when the cache is
  // the caller's).
  int64_t field_cache_bytes = int64_t{512} << 20;
  // The tour solver's budget per ordering (it also stops at the call's
  // budget); > 0.
  std::chrono::nanoseconds tour_budget = kDefaultTourBudget;
  // Threads one call uses for the travel table and AUTO's strategies (>= 1):
  // the caller's and helpers of the Pipeline's one pool of threads - 1
  // workers, shared by concurrent calls (no thread is started per call).
  int threads = 2;
  // Bound, in bytes, on one call's buffers outside the field cache (the
  // travel table, travel_table.h); 0: none. A call that cannot fit is
  // InvalidArgument "request_memory_bytes: …" (core/common/memory_budget.h).
  int64_t request_memory_bytes = 0;
  // Serve the goals of clusters too big for the team that fewer hops can
  // reach (core/relay/fewest_hop_clusters.h); false: the paper's tree alone,
  // those goals unserved "team too small" (for reproduction and comparison).
  bool fewest_hop_clusters = true;
  // LS's effort: executions of the mission by its local search
  // (core/order/sequence_search.h), the start's included; >= 1.
  int local_search_evaluations = kDefaultSequenceSearchEvaluations;
  // AUTO also runs LS (for the whole team and each smaller team, in the
  // request's mode and, for PIPELINED, in PAPER mode too, with
  // local_search_evaluations), so AUTO is never worse than LS. Costs
  // local_search_evaluations executions per team size and mode (its start,
  // the best of S1…S8, is taken from AUTO's own runs).
  bool auto_local_search = true;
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
  // Admission, then the tree pruned for the first `team_cap` usable robots
  // (0: all of them) with its fewest-hop clusters; no travel table.
  [[nodiscard]] absl::StatusOr<Admitted> AdmitTeamTree(const OccupancyGrid& grid, const RelayTree& tree,
                                                       const std::vector<Robot>& robots, int team_cap,
                                                       std::vector<StageTiming>& timings,
                                                       const StopCondition& stop) const;
  // AdmitTeamTree for an admission already made (admitted.admission and
  // placed set).
  [[nodiscard]] absl::StatusOr<Admitted> TeamTreeFor(const OccupancyGrid& grid, const RelayTree& tree,
                                                     Admitted admitted, int team_cap,
                                                     std::vector<StageTiming>& timings,
                                                     const StopCondition& stop) const;
  // The travel table and cluster costs of admitted.team.tree.
  [[nodiscard]] absl::Status CostTeamTree(const OccupancyGrid& grid, Admitted& admitted,
                                          std::vector<StageTiming>& timings, const StopCondition& stop) const;
  // PlanFromTree for the first `team_cap` usable robots (0: all); AUTO also
  // plans each size of `smaller_teams` (descending, each < the team) on the
  // same tree.
  [[nodiscard]] absl::StatusOr<PlanResult> PlanOnTree(const OccupancyGrid& grid, RelayTree tree, ClusterCosts costs,
                                                      const PlanRequest& request, const StopCondition& stop,
                                                      const TravelTable* table, int team_cap,
                                                      const std::vector<int>& smaller_teams) const;
  [[nodiscard]] absl::StatusOr<Admitted> AdmitAndCost(const OccupancyGrid& grid, const RelayTree& tree,
                                                      const std::vector<Robot>& robots,
                                                      std::vector<StageTiming>& timings,
                                                      const StopCondition& stop) const;
  [[nodiscard]] CacheCounts Counts() const;
  [[nodiscard]] TravelTableOptions TableOptions() const {
    return TravelTableOptions{options_.threads, pool_.get(), options_.request_memory_bytes};
  }

  PipelineOptions options_;
  // options_.threads - 1 workers, shared by every call (ParallelFor).
  std::unique_ptr<ThreadPool> pool_;
  std::unique_ptr<FieldCache> own_cache_;
  FieldCache* cache_;
};

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_PLANNER_PIPELINE_H_
