#include "proto/api/order_conversion.h"

#include <chrono>
#include <cmath>
#include <string>

#include "absl/strings/str_cat.h"
#include "proto/api/grid_conversion.h"
#include "proto/api/strategy.h"
#include "proto/grid_digest.h"

namespace relayplan::api {

relayplan::v1::ClusterOrder ToProto(const ClusterOrder& order, const RelayTree& tree,
                                    const Eigen::MatrixXd& cluster_distance, absl::Span<const int> removed_clusters) {
  relayplan::v1::ClusterOrder out;
  out.set_map_digest(order.map_digest);
  out.set_strategy(ToProto(order.strategy));
  *out.mutable_base_station() = ToProto(tree.base_station);
  out.set_comm_range_m(tree.range_m);
  out.set_unknown_is_free(tree.blocking_rule == BlockingRule::kUnknownIsFree);
  if (order.graph.has_value()) {
    const ClusterGraph& graph = *order.graph;
    const int clusters = static_cast<int>(graph.parent.size());
    if (cluster_distance.rows() == clusters + 1 && cluster_distance.cols() == clusters + 1) {
      for (const int cluster : GraphOrder(graph, cluster_distance)) out.add_sequence(cluster);
    }
    for (int k = 0; k < clusters; ++k) {
      relayplan::v1::ClusterGraphNode* node = out.add_graph();
      node->set_cluster(k);
      node->set_parent(graph.parent[k]);
      node->set_level(k < static_cast<int>(graph.level.size()) ? graph.level[k] : 0);
    }
    for (const int cluster : graph.connection_order) out.add_connection_order(cluster);
    out.set_graph_kind(ToProto(graph.kind));
  } else {
    for (const int cluster : order.sequence) out.add_sequence(cluster);
  }
  if (order.policy.has_value()) out.set_policy(ToProto(*order.policy));
  for (const int cluster : removed_clusters) out.add_removed_clusters(cluster);
  out.set_proven_optimal(order.proven_optimal);
  out.set_solve_ms(std::chrono::duration<double, std::milli>(order.elapsed).count());
  out.set_tour_solver(order.tour_solver);
  out.set_tour_cost(order.tour_cost);
  return out;
}

std::optional<ClusterOrder> FromProto(const relayplan::v1::ClusterOrder& order, std::string_view path,
                                      ViolationCollector& violations) {
  const size_t before = violations.total();
  ClusterOrder out;
  if (!IsWellFormedDigest(order.map_digest())) {
    violations.Add(FieldPath(path, "map_digest"), "must be 64 lowercase hex digits");
  }
  out.map_digest = order.map_digest();
  const std::optional<Strategy> strategy = FromProto(order.strategy());
  if (!strategy.has_value()) {
    violations.Add(FieldPath(path, "strategy"), "must be the S1..S8 or C1..C9 strategy that made the order");
    return std::nullopt;
  }
  out.strategy = *strategy;
  out.proven_optimal = order.proven_optimal();
  out.tour_solver = order.tour_solver();
  out.tour_cost = order.tour_cost();
  // A reported duration only; values past ~292 years (int64 ns) are dropped.
  if (std::isfinite(order.solve_ms()) && order.solve_ms() >= 0.0 && order.solve_ms() < 9.2e15) {
    out.elapsed = std::chrono::nanoseconds(static_cast<int64_t>(order.solve_ms() * 1e6));
  }
  if (IsSequential(*strategy)) {
    if (order.graph_size() != 0) {
      violations.Add(FieldPath(path, "graph"), "must be empty for a sequential strategy (S1..S8)");
    }
    std::vector<bool> seen;
    for (int i = 0; i < order.sequence_size(); ++i) {
      const int cluster = order.sequence(i);
      const std::string item = FieldPath(FieldPath(path, "sequence"), static_cast<size_t>(i));
      if (cluster < 0) {
        violations.Add(item, absl::StrCat("is ", cluster, "; must be a cluster index"));
        continue;
      }
      if (static_cast<size_t>(cluster) >= seen.size()) seen.resize(static_cast<size_t>(cluster) + 1, false);
      if (seen[static_cast<size_t>(cluster)]) {
        violations.Add(item, absl::StrCat("cluster ", cluster, " appears twice"));
      }
      seen[static_cast<size_t>(cluster)] = true;
      out.sequence.push_back(cluster);
    }
  } else {
    ClusterGraph graph;
    graph.kind = GraphKindOf(*strategy);
    const int clusters = order.graph_size();
    for (int k = 0; k < clusters; ++k) {
      const relayplan::v1::ClusterGraphNode& node = order.graph(k);
      const std::string item = FieldPath(FieldPath(path, "graph"), static_cast<size_t>(k));
      if (node.cluster() != k) {
        violations.Add(FieldPath(item, "cluster"), absl::StrCat("is ", node.cluster(), "; must equal its index ", k));
      }
      if (node.parent() < -1 || node.parent() >= clusters || node.parent() == k) {
        violations.Add(FieldPath(item, "parent"), "must be -1 (the base station) or another cluster of the graph");
      }
      if (node.level() < 1) violations.Add(FieldPath(item, "level"), "must be at least 1");
      graph.parent.push_back(node.parent());
      graph.level.push_back(node.level());
    }
    for (int i = 0; i < order.connection_order_size(); ++i) {
      const int cluster = order.connection_order(i);
      if (cluster < 0 || cluster >= clusters) {
        violations.Add(FieldPath(FieldPath(path, "connection_order"), static_cast<size_t>(i)),
                       absl::StrCat("is ", cluster, "; the graph has ", clusters, " clusters"));
      }
      graph.connection_order.push_back(cluster);
    }
    out.graph = std::move(graph);
    out.policy = PolicyOf(*strategy);
  }
  if (violations.total() != before) return std::nullopt;
  return out;
}

absl::StatusOr<ClusterOrder> FromProto(const relayplan::v1::ClusterOrder& order) {
  ViolationCollector violations;
  std::optional<ClusterOrder> out = FromProto(order, "order", violations);
  if (!out.has_value()) return violations.ToStatus();
  return *std::move(out);
}

void CheckOrderFitsTree(const relayplan::v1::ClusterOrder& order, const RelayTree& tree, std::string_view path,
                        ViolationCollector& violations) {
  if (order.map_digest() != tree.map_digest) {
    violations.Add(FieldPath(path, "map_digest"), "differs from tree.map_digest: the order was made for another map");
  }
  if (order.unknown_is_free() != (tree.blocking_rule == BlockingRule::kUnknownIsFree)) {
    violations.Add(FieldPath(path, "unknown_is_free"), "differs from tree.unknown_is_free");
  }
  if (FromProto(order.base_station()) != tree.base_station) {
    violations.Add(FieldPath(path, "base_station"), "differs from tree.base_station: the order was made for another tree");
  }
  if (order.comm_range_m() != tree.range_m) {
    violations.Add(FieldPath(path, "comm_range_m"), "differs from tree.comm_range_m: the order was made for another tree");
  }
}

}  // namespace relayplan::api
