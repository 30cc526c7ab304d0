// FromProto/ToProto between relayplan.v1.ClusterOrder and core's ClusterOrder
// (core/order/cluster_order.h).
//
// The wire order carries what a later Allocate call needs to check that it
// fits: the map digest, blocking rule, base station and range of the tree it
// was made for. It does not carry the cluster costs: Allocate recomputes them
// from the tree (core/travel's ComputeClusterCosts, from cached fields), so
// a client never hands the executor costs of another tree.
//
// Thread safety: free functions on values.
#ifndef RELAYPLAN_PROTO_API_ORDER_CONVERSION_H_
#define RELAYPLAN_PROTO_API_ORDER_CONVERSION_H_

#include <optional>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "core/order/cluster_order.h"
#include "core/relay/relay_tree.h"
#include "proto/api/field_violations.h"
#include "relayplan/v1/order.pb.h"

namespace relayplan::api {

// The wire order of `order`, made for `tree` (its BS, range and blocking
// rule are copied). For a concurrent order, `sequence` is the graph order
// (GraphOrder on `cluster_distance`, the (K+1)x(K+1) CD matrix; an empty
// matrix leaves it empty). `removed_clusters` are indices into the tree the
// caller sent, before pruning.
[[nodiscard]] relayplan::v1::ClusterOrder ToProto(const ClusterOrder& order, const RelayTree& tree,
                                                  const Eigen::MatrixXd& cluster_distance = Eigen::MatrixXd(),
                                                  absl::Span<const int> removed_clusters = {});

// The structure of an order taken back: map_digest well formed, strategy S1..S8
// or C1..C9; a sequential order's sequence non-negative and without repeats;
// a concurrent order's graph one node per cluster in cluster order
// (graph[k].cluster == k), parents -1 or another cluster, levels >= 1.
// Whether it covers a tree's clusters is the executor's check; whether it was
// made for the tree is CheckOrderFitsTree's. Output-only fields are ignored.
[[nodiscard]] std::optional<ClusterOrder> FromProto(const relayplan::v1::ClusterOrder& order, std::string_view path,
                                                    ViolationCollector& violations);
[[nodiscard]] absl::StatusOr<ClusterOrder> FromProto(const relayplan::v1::ClusterOrder& order);

// Violations when the wire order was not made for `tree`: digest, blocking
// rule, base station or range differ (paths "<path>.map_digest", ...).
void CheckOrderFitsTree(const relayplan::v1::ClusterOrder& order, const RelayTree& tree, std::string_view path,
                        ViolationCollector& violations);

}  // namespace relayplan::api

#endif  // RELAYPLAN_PROTO_API_ORDER_CONVERSION_H_
