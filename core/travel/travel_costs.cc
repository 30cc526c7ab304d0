#include "core/travel/travel_costs.h"

#include <utility>
#include <vector>

#include "Eigen/Core"
#include "core/common/status_macros.h"

namespace relayplan {

absl::StatusOr<ClusterCosts> ClusterCostsFromTravelTable(const RelayTree& tree, const TravelTable& table) {
  if (!table.Fits(tree)) return absl::InvalidArgumentError("travel table: it was made for another tree");
  const int k = static_cast<int>(tree.clusters.size());
  std::vector<CellIndex> vertices{tree.base_station_cell.index};
  for (const Cluster& cluster : tree.clusters) vertices.push_back(cluster.x_mc.index);
  Eigen::MatrixXd distance = Eigen::MatrixXd::Zero(k + 1, k + 1);
  for (int v = 0; v <= k; ++v) {
    for (int w = v + 1; w <= k; ++w) {
      distance(v, w) = table.Distance(vertices[v], vertices[w]);
      distance(w, v) = distance(v, w);
    }
  }
  std::vector<std::vector<double>> goal_distances(k);
  for (int c = 0; c < k; ++c) {
    for (const int g : tree.clusters[c].goals) {
      goal_distances[c].push_back(table.Distance(vertices[c + 1], tree.goal_cells[g]));
    }
  }
  return MakeClusterCosts(std::move(distance), goal_distances);
}

absl::StatusOr<ClusterCosts> ComputeClusterCosts(const OccupancyGrid& grid, const RelayTree& tree,
                                                 FieldCache& cache, int threads, const StopCondition& stop) {
  RELAYPLAN_ASSIGN_OR_RETURN(const TravelTable table, ComputeTravelTable(grid, tree, cache, threads, stop));
  return ClusterCostsFromTravelTable(tree, table);
}

}  // namespace relayplan
