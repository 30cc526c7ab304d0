// Cluster visit order (paper Sect. 5.2, DESIGN.md "Ordering" and "Concurrent
// strategies"): turns a relay tree and its cluster costs into the order the
// execution stage follows.
//
// Sequential strategies produce a sequence of cluster ids:
//   S1      open tour from the BS on CD (eq. 2), solved by AutoTourSolver
//           (the robots need not come back, so the tour is an open path);
//   S2      clusters sorted by RA (eq. 3) ascending; ties: CD from the BS,
//           then id (exact);
//   S3–S8   open tour from the BS with edge cost i -> j = CD̄(i, j) · X̄(j),
//           X̄ the product of the named normalised costs of Table 1 (RA̅, PA̅,
//           CMD̄, CWD̄); these costs are asymmetric. Edges into the BS never
//           count (open path).
// Concurrent strategies produce a cluster graph rooted at the BS (a parent
// and a level per cluster; the BS has level 0) plus the chain policy:
//   RL   clusters in RL order (relays_required ascending, ties CD from the
//        BS, then id); equal relay counts share a level, levels 1, 2, ... in
//        ascending count; parent = the nearest (CD) cluster of the previous
//        level, the BS for level 1.
//   DL   Prim's rule from the BS: repeatedly connect the unconnected cluster
//        nearest (CD) to any connected vertex; level = parent's level + 1.
//   RDL  clusters in RL order, each connected to the nearest (CD) already
//        connected vertex (the BS included); level = parent's level + 1.
// Distances are read from the connected vertex to the cluster, CD(parent,
// child). Ties: smaller distance, then the vertex connected earlier (the BS
// first), then for DL's choice of the next cluster the smaller id.
// Complexity: graphs O(K^2); sequences that of the tour solver within
// `OrderOptions::tour` (default 50 ms).
//
// Status codes of OrderClusters (InvalidArgument names the field):
//   InvalidArgument  empty tree.clusters, cluster ids not 0..K-1, robots <= 0,
//                    a cluster needing more robots than `robots` (its relays
//                    plus one visitor; the relay stage should have reported
//                    it as team-too-small), unknown strategy, tour budget or
//                    effort <= 0, costs of the wrong size or with negative /
//                    non-finite values, a tree made for another map
//                    (expected_map_digest).
//   Cancelled        the tour options' stop condition cancelled.
//
// Thread safety: pure functions.
#ifndef RELAYPLAN_CORE_ORDER_CLUSTER_ORDER_H_
#define RELAYPLAN_CORE_ORDER_CLUSTER_ORDER_H_

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "core/order/cluster_costs.h"
#include "core/order/strategy.h"
#include "core/order/tour_solver.h"
#include "core/relay/relay_tree.h"

namespace relayplan {

// The BS as a parent.
inline constexpr int kBaseStationParent = -1;

struct ClusterGraph {
  ClusterGraphKind kind = ClusterGraphKind::kRelayLevel;
  std::vector<int> parent;            // per cluster: a cluster id or kBaseStationParent
  std::vector<int> level;             // per cluster, >= 1 (hops from the BS)
  std::vector<int> connection_order;  // clusters in the order they were connected
};

// RL order: relays_required ascending, then CD from the BS, then id.
// `distance` is the (K+1)×(K+1) CD matrix of ClusterCosts.
[[nodiscard]] std::vector<int> RequiredRelaysOrder(const RelayTree& tree, const Eigen::MatrixXd& distance);

// One of the graphs above. Preconditions: distance is (K+1)×(K+1), K >= 1.
[[nodiscard]] ClusterGraph BuildClusterGraph(ClusterGraphKind kind, const RelayTree& tree,
                                             const Eigen::MatrixXd& distance);

// The order in which the execution considers the graph's clusters: level,
// then CD from the BS, then id.
[[nodiscard]] std::vector<int> GraphOrder(const ClusterGraph& graph, const Eigen::MatrixXd& distance);

struct OrderOptions {
  Strategy strategy = Strategy::kS1ClusterDistance;
  int robots = 0;  // N, the robots that can reach the BS; > 0
  // Budget, effort limit, stop condition and seed of the tour solver (S1,
  // S3–S8).
  TourOptions tour;
  // When non-empty, the digest of the map the caller plans on: a tree made
  // for another map is InvalidArgument.
  std::string expected_map_digest;
};

struct ClusterOrder {
  std::string map_digest;  // the tree's
  Strategy strategy = Strategy::kS1ClusterDistance;
  // Sequential strategies: every cluster id once, in visit order.
  std::vector<int> sequence;
  // Concurrent strategies: the graph and the chain-extension policy.
  std::optional<ClusterGraph> graph;
  std::optional<ChainPolicy> policy;
  // True when the answer is exactly what the strategy defines: S2 and the
  // graphs always, tours when the solver proved optimality.
  bool proven_optimal = false;
  std::string tour_solver;  // which solver answered (tours only)
  double tour_cost = 0.0;   // of the sequence under the strategy's costs (tours only)
  std::chrono::nanoseconds elapsed{0};
};

[[nodiscard]] absl::StatusOr<ClusterOrder> OrderClusters(const RelayTree& tree, const ClusterCosts& costs,
                                                         const OrderOptions& options);

// The edge costs of a sequential tour strategy (S1, S3–S8) on the
// (K+1)×(K+1) vertex layout. Preconditions as NormaliseClusterCosts.
// Checks that `order` (made by OrderClusters, perhaps handed back by a
// client) covers `tree`: made for its map; a sequential order lists every
// cluster once; a concurrent one has a policy and a parent and level per
// cluster, each parent a cluster or the BS. InvalidArgument with a BadInput
// value naming {"order", -1, "map_digest" | "sequence" | "policy" | "graph"}
// or {"order.graph", c, "parent"}.
[[nodiscard]] absl::Status CheckOrderCoversTree(const ClusterOrder& order, const RelayTree& tree);

[[nodiscard]] Eigen::MatrixXd SequentialTourCosts(Strategy strategy, const RelayTree& tree,
                                                  const ClusterCosts& costs, int robots);

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_ORDER_CLUSTER_ORDER_H_
