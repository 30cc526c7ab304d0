// The cluster costs of Sect. 5.2.1, given the geodesic distances (the
// fields that produce them are the FMM stage's; a builder from fields comes
// later):
//   CD  (eq. 2)  distance between the clusters' x_mc; vertex 0 is the BS,
//                vertex k + 1 is tree cluster k. The BS cluster (cluster 0
//                when present) stands at the BS: CD 0 from the BS.
//   RA  (eq. 3)  (relays_required + 1) / N, N the robots; the + 1 is the
//                robot that visits the primary goals.
//   CMD (eq. 4)  mean x_mc -> primary-goal distance of the cluster.
//   CWD (eq. 5)  the largest such distance.
//   PA           the number of primary goals of the cluster.
// Normalised values (the paper's overbar) divide by the maximum over the
// clusters (CD: over the whole matrix). A cost whose maximum is 0 carries no
// information and normalises to 1 everywhere, so a product never collapses
// to 0 for every edge.
// Units: metres (CD, CMD, CWD), dimensionless (RA, PA, normalised values).
//
// Thread safety: plain values and pure functions.
#ifndef RELAYPLAN_CORE_ORDER_CLUSTER_COSTS_H_
#define RELAYPLAN_CORE_ORDER_CLUSTER_COSTS_H_

#include <vector>

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "core/relay/relay_tree.h"

namespace relayplan {

struct ClusterCosts {
  // (K+1)×(K+1) geodesic distances, metres; vertex 0 = BS, k+1 = cluster k.
  Eigen::MatrixXd distance;
  // K values, metres: CMD (eq. 4) and CWD (eq. 5) per cluster.
  Eigen::VectorXd mean_goal_distance;
  Eigen::VectorXd worst_goal_distance;
};

// Builds the costs from CD and, per cluster k, the geodesic distances from
// its x_mc to each of its primary goals (empty: CMD = CWD = 0).
// InvalidArgument naming "distance" or "goal_distances" on a wrong size or a
// negative / non-finite value.
[[nodiscard]] absl::StatusOr<ClusterCosts> MakeClusterCosts(
    Eigen::MatrixXd distance, absl::Span<const std::vector<double>> goal_distances);

// Checks `costs` against a tree of K clusters (InvalidArgument naming the
// field: costs.distance, costs.mean_goal_distance, costs.worst_goal_distance).
[[nodiscard]] absl::Status ValidateClusterCosts(const ClusterCosts& costs, int clusters);

// The normalised costs of Table 1, per cluster k (index k, not k + 1),
// except `distance`, which keeps the (K+1)×(K+1) vertex layout.
struct NormalisedClusterCosts {
  Eigen::MatrixXd distance;        // CD̄
  Eigen::VectorXd required_relays; // RA̅ (eq. 3 / max)
  Eigen::VectorXd primaries;       // PA̅
  Eigen::VectorXd mean_cost;       // CMD̄
  Eigen::VectorXd worst_cost;      // CWD̄
};

// RA (eq. 3) per cluster: (relays_required + 1) / robots. robots > 0.
[[nodiscard]] Eigen::VectorXd RequiredRelaysCost(const RelayTree& tree, int robots);

// Preconditions: ValidateClusterCosts(costs, tree.clusters.size()) is OK and
// robots > 0.
[[nodiscard]] NormalisedClusterCosts NormaliseClusterCosts(const RelayTree& tree, const ClusterCosts& costs,
                                                           int robots);

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_ORDER_CLUSTER_COSTS_H_
