#include "core/order/cluster_order.h"

#include <algorithm>
#include <limits>
#include <numeric>
#include <string>

#include "absl/strings/str_cat.h"
#include "core/common/bad_input.h"
#include "core/common/status_macros.h"
#include "core/order/auto_tour_solver.h"

namespace relayplan {
namespace {

// CD between vertices, with clusters given by id (kBaseStationParent = BS).
double Cd(const Eigen::MatrixXd& distance, int from, int to) { return distance(from + 1, to + 1); }

ClusterGraph RelayLevelGraph(const RelayTree& tree, const Eigen::MatrixXd& distance) {
  const int clusters = static_cast<int>(tree.clusters.size());
  ClusterGraph graph;
  graph.kind = ClusterGraphKind::kRelayLevel;
  graph.parent.assign(clusters, kBaseStationParent);
  graph.level.assign(clusters, 0);
  graph.connection_order = RequiredRelaysOrder(tree, distance);
  std::vector<int> previous_level, current_level;
  int level = 0;
  int current_relays = -1;
  for (int k : graph.connection_order) {
    const int relays = tree.clusters[k].relays_required();
    if (relays != current_relays) {
      previous_level = std::move(current_level);
      current_level.clear();
      current_relays = relays;
      ++level;
    }
    graph.level[k] = level;
    if (level > 1) {
      int best = previous_level.front();
      for (int candidate : previous_level) {
        if (Cd(distance, candidate, k) < Cd(distance, best, k)) best = candidate;
      }
      graph.parent[k] = best;
    }
    current_level.push_back(k);
  }
  return graph;
}

ClusterGraph DistanceLevelGraph(const RelayTree& tree, const Eigen::MatrixXd& distance) {
  const int clusters = static_cast<int>(tree.clusters.size());
  ClusterGraph graph;
  graph.kind = ClusterGraphKind::kDistanceLevel;
  graph.parent.assign(clusters, kBaseStationParent);
  graph.level.assign(clusters, 0);
  std::vector<double> key(clusters);
  std::vector<char> connected(clusters, 0);
  for (int k = 0; k < clusters; ++k) key[k] = Cd(distance, kBaseStationParent, k);
  for (int step = 0; step < clusters; ++step) {
    int next = -1;
    for (int k = 0; k < clusters; ++k) {
      if (!connected[k] && (next < 0 || key[k] < key[next])) next = k;
    }
    connected[next] = 1;
    const int parent = graph.parent[next];
    graph.level[next] = parent == kBaseStationParent ? 1 : graph.level[parent] + 1;
    graph.connection_order.push_back(next);
    for (int k = 0; k < clusters; ++k) {
      if (connected[k]) continue;
      const double d = Cd(distance, next, k);
      if (d < key[k]) {
        key[k] = d;
        graph.parent[k] = next;
      }
    }
  }
  return graph;
}

ClusterGraph RelayDistanceLevelGraph(const RelayTree& tree, const Eigen::MatrixXd& distance) {
  const int clusters = static_cast<int>(tree.clusters.size());
  ClusterGraph graph;
  graph.kind = ClusterGraphKind::kRelayDistanceLevel;
  graph.parent.assign(clusters, kBaseStationParent);
  graph.level.assign(clusters, 0);
  for (int k : RequiredRelaysOrder(tree, distance)) {
    int best = kBaseStationParent;
    double best_distance = Cd(distance, kBaseStationParent, k);
    for (int connected : graph.connection_order) {
      const double d = Cd(distance, connected, k);
      if (d < best_distance) {
        best_distance = d;
        best = connected;
      }
    }
    graph.parent[k] = best;
    graph.level[k] = best == kBaseStationParent ? 1 : graph.level[best] + 1;
    graph.connection_order.push_back(k);
  }
  return graph;
}

absl::Status ValidateOrderInput(const RelayTree& tree, const ClusterCosts& costs, const OrderOptions& options) {
  if (tree.clusters.empty()) {
    return absl::InvalidArgumentError("tree.clusters is empty: there is nothing to order");
  }
  if (!options.expected_map_digest.empty() && options.expected_map_digest != tree.map_digest) {
    return absl::InvalidArgumentError(absl::StrCat("tree.map_digest ", tree.map_digest,
                                                   " does not match the map's digest ",
                                                   options.expected_map_digest,
                                                   ": the tree was made for another map"));
  }
  if (!IsValidStrategy(options.strategy)) {
    return absl::InvalidArgumentError(
        absl::StrCat("strategy: unknown value ", static_cast<int>(options.strategy)));
  }
  if (NeedsExecutor(options.strategy)) {
    return absl::InvalidArgumentError(
        "strategy: LS (local search) simulates the mission with the executor; use PlanDeployment for it");
  }
  if (options.robots <= 0) {
    return absl::InvalidArgumentError(absl::StrCat("robots must be > 0, got ", options.robots));
  }
  for (size_t k = 0; k < tree.clusters.size(); ++k) {
    const Cluster& cluster = tree.clusters[k];
    if (cluster.id != static_cast<int>(k)) {
      return absl::InvalidArgumentError(
          absl::StrCat("tree.clusters[", k, "].id is ", cluster.id, ", expected its index ", k));
    }
    if (cluster.relays_required() + 1 > options.robots) {
      return absl::InvalidArgumentError(absl::StrCat(
          "robots: cluster ", k, " needs ", cluster.relays_required(), " relays and one visitor, more than the ",
          options.robots, " robots (the relay stage should report it as team too small)"));
    }
  }
  if (options.tour.time_budget <= std::chrono::nanoseconds::zero()) {
    return absl::InvalidArgumentError(
        absl::StrCat("tour.time_budget must be > 0, got ", options.tour.time_budget.count(), " ns"));
  }
  if (options.tour.max_effort <= 0) {
    return absl::InvalidArgumentError(absl::StrCat("tour.max_effort must be > 0, got ", options.tour.max_effort));
  }
  return ValidateClusterCosts(costs, static_cast<int>(tree.clusters.size()));
}

}  // namespace

std::vector<int> RequiredRelaysOrder(const RelayTree& tree, const Eigen::MatrixXd& distance) {
  std::vector<int> order(tree.clusters.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    const int ra = tree.clusters[a].relays_required(), rb = tree.clusters[b].relays_required();
    if (ra != rb) return ra < rb;
    const double da = Cd(distance, kBaseStationParent, a), db = Cd(distance, kBaseStationParent, b);
    if (da != db) return da < db;
    return a < b;
  });
  return order;
}

ClusterGraph BuildClusterGraph(ClusterGraphKind kind, const RelayTree& tree, const Eigen::MatrixXd& distance) {
  switch (kind) {
    case ClusterGraphKind::kRelayLevel: return RelayLevelGraph(tree, distance);
    case ClusterGraphKind::kDistanceLevel: return DistanceLevelGraph(tree, distance);
    case ClusterGraphKind::kRelayDistanceLevel: return RelayDistanceLevelGraph(tree, distance);
  }
  return RelayLevelGraph(tree, distance);
}

std::vector<int> GraphOrder(const ClusterGraph& graph, const Eigen::MatrixXd& distance) {
  std::vector<int> order(graph.level.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    if (graph.level[a] != graph.level[b]) return graph.level[a] < graph.level[b];
    const double da = Cd(distance, kBaseStationParent, a), db = Cd(distance, kBaseStationParent, b);
    if (da != db) return da < db;
    return a < b;
  });
  return order;
}

Eigen::MatrixXd SequentialTourCosts(Strategy strategy, const RelayTree& tree, const ClusterCosts& costs,
                                    int robots) {
  if (strategy == Strategy::kS1ClusterDistance) return costs.distance;
  const NormalisedClusterCosts normalised = NormaliseClusterCosts(tree, costs, robots);
  const int clusters = static_cast<int>(tree.clusters.size());
  Eigen::VectorXd weight = Eigen::VectorXd::Ones(clusters);
  switch (strategy) {
    case Strategy::kS3DistanceXRelays: weight = normalised.required_relays; break;
    case Strategy::kS4DistanceXPrimaries: weight = normalised.primaries; break;
    case Strategy::kS5DistanceXMeanCost: weight = normalised.mean_cost; break;
    case Strategy::kS6DistanceXWorstCost: weight = normalised.worst_cost; break;
    case Strategy::kS7DistanceXPrimariesXMeanCost:
      weight = normalised.primaries.cwiseProduct(normalised.mean_cost);
      break;
    case Strategy::kS8DistanceXPrimariesXWorstCost:
      weight = normalised.primaries.cwiseProduct(normalised.worst_cost);
      break;
    default: break;
  }
  Eigen::MatrixXd tour = normalised.distance;
  for (int k = 0; k < clusters; ++k) tour.col(k + 1) *= weight(k);
  return tour;
}

absl::StatusOr<ClusterOrder> OrderClusters(const RelayTree& tree, const ClusterCosts& costs,
                                           const OrderOptions& options) {
  const auto start = StopCondition::Clock::now();
  RELAYPLAN_RETURN_IF_ERROR(ValidateOrderInput(tree, costs, options));
  ClusterOrder order;
  order.map_digest = tree.map_digest;
  order.strategy = options.strategy;
  if (!IsSequential(options.strategy)) {
    order.graph = BuildClusterGraph(GraphKindOf(options.strategy), tree, costs.distance);
    order.policy = PolicyOf(options.strategy);
    order.proven_optimal = true;
  } else if (options.strategy == Strategy::kS2RequiredRelays) {
    order.sequence = RequiredRelaysOrder(tree, costs.distance);
    order.proven_optimal = true;
  } else {
    const TourProblem problem{SequentialTourCosts(options.strategy, tree, costs, options.robots),
                              TourKind::kOpenPath};
    RELAYPLAN_ASSIGN_OR_RETURN(TourResult tour, AutoTourSolver().Solve(problem, options.tour));
    for (size_t k = 1; k < tour.order.size(); ++k) order.sequence.push_back(tour.order[k] - 1);
    order.proven_optimal = tour.proven_optimal;
    order.tour_solver = std::string(tour.solver);
    order.tour_cost = tour.cost;
  }
  order.elapsed = std::chrono::duration_cast<std::chrono::nanoseconds>(StopCondition::Clock::now() - start);
  return order;
}

absl::Status CheckOrderCoversTree(const ClusterOrder& order, const RelayTree& tree) {
  const int k = static_cast<int>(tree.clusters.size());
  if (order.map_digest != tree.map_digest) {
    return BadInput({"order", -1, "map_digest"}, "the order was made for another map than the tree");
  }
  if (order.graph.has_value()) {
    if (!order.policy.has_value()) return BadInput({"order", -1, "policy"}, "a concurrent order needs a policy");
    if (static_cast<int>(order.graph->parent.size()) != k || static_cast<int>(order.graph->level.size()) != k) {
      return BadInput({"order", -1, "graph"},
                      absl::StrCat("must have a parent and a level for each of the ", k, " clusters of the tree"));
    }
    for (int c = 0; c < k; ++c) {
      const int parent = order.graph->parent[c];
      if (parent != kBaseStationParent && (parent < 0 || parent >= k || parent == c)) {
        return BadInput({"order.graph", c, "parent"}, absl::StrCat(parent, " is not another cluster or the BS"));
      }
    }
    return absl::OkStatus();
  }
  if (static_cast<int>(order.sequence.size()) != k) {
    return BadInput({"order", -1, "sequence"},
                    absl::StrCat("has ", order.sequence.size(), " clusters, the tree ", k));
  }
  std::vector<int> seen(k, 0);
  for (const int c : order.sequence) {
    if (c < 0 || c >= k || seen[c]++ != 0) {
      return BadInput({"order", -1, "sequence"}, absl::StrCat("cluster ", c, " is unknown or repeated"));
    }
  }
  return absl::OkStatus();
}

}  // namespace relayplan
