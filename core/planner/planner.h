// The planner facade: the whole of the paper's Algorithm 1 in one call, in
// the manner of OMPL's SimpleSetup, on a field cache the caller keeps across
// calls. Each function runs the Pipeline (pipeline.h) over `cache`; see
// there for the stages, AUTO, the outcomes and the status codes.
//
// Thread safety: re-entrant; the cache is thread-safe and may be shared by
// concurrent calls.
#ifndef RELAYPLAN_CORE_PLANNER_PLANNER_H_
#define RELAYPLAN_CORE_PLANNER_PLANNER_H_

#include "absl/status/statusor.h"
#include "core/common/stop_condition.h"
#include "core/fmm/field_cache.h"
#include "core/grid/occupancy_grid.h"
#include "core/travel/travel_costs.h"
#include "core/travel/travel_table.h"
#include "core/order/cluster_costs.h"
#include "core/planner/pipeline.h"
#include "core/relay/relay_tree.h"

namespace relayplan {

// Pipeline::PlanDeployment on `cache`.
[[nodiscard]] absl::StatusOr<PlanResult> PlanDeployment(const OccupancyGrid& grid, const PlanRequest& request,
                                                        FieldCache& cache,
                                                        const StopCondition& stop = StopCondition(),
                                                        const PipelineOptions& options = {});

// Pipeline::PlanFromTree on `cache`: one strategy (or AUTO) for a tree
// already built and pruned for the team, and its costs.
[[nodiscard]] absl::StatusOr<PlanResult> PlanFromTree(const OccupancyGrid& grid, RelayTree tree,
                                                      ClusterCosts costs, const PlanRequest& request,
                                                      FieldCache& cache, const StopCondition& stop = StopCondition(),
                                                      const TravelTable* table = nullptr,
                                                      const PipelineOptions& options = {});

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_PLANNER_PLANNER_H_
