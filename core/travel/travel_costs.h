// The order stage's cluster costs (core/order/cluster_costs.h) from a tree's
// travel table (travel_table.h): CD between the BS and the clusters' x_mc,
// and each cluster's distances from x_mc to its goals, in metres.
//
// Thread safety: free functions; the cache is thread-safe.
#ifndef RELAYPLAN_CORE_TRAVEL_TRAVEL_COSTS_H_
#define RELAYPLAN_CORE_TRAVEL_TRAVEL_COSTS_H_

#include "absl/status/statusor.h"
#include "core/common/stop_condition.h"
#include "core/fmm/field_cache.h"
#include "core/grid/occupancy_grid.h"
#include "core/order/cluster_costs.h"
#include "core/relay/relay_tree.h"
#include "core/travel/travel_table.h"

namespace relayplan {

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

#endif  // RELAYPLAN_CORE_TRAVEL_TRAVEL_COSTS_H_
