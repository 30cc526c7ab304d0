#include "core/planner/planner.h"

#include <utility>

namespace relayplan {

absl::StatusOr<PlanResult> PlanDeployment(const OccupancyGrid& grid, const PlanRequest& request, FieldCache& cache,
                                          const StopCondition& stop, const PipelineOptions& options) {
  return Pipeline(cache, options).PlanDeployment(grid, request, stop);
}

absl::StatusOr<PlanResult> PlanFromTree(const OccupancyGrid& grid, RelayTree tree, ClusterCosts costs,
                                        const PlanRequest& request, FieldCache& cache, const StopCondition& stop,
                                        const TravelTable* table, const PipelineOptions& options) {
  return Pipeline(cache, options).PlanFromTree(grid, std::move(tree), std::move(costs), request, stop, table);
}

}  // namespace relayplan
