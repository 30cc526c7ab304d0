// The executor's dispatch policy (DESIGN.md "Concurrent strategies"): which
// clusters open when robots become free, and how free visitors are shared
// among open clusters. Kept apart from the event loop (executor.cc) so that
// each rule is tested on its own.
//
// Opening, in graph order (level, then CD from the BS, then id), skipping a
// cluster whose relays plus one visitor the remaining free robots cannot
// cover; a cluster is eligible when its parent is the BS or is open or done:
// - LC: eligible clusters of the lowest level that still has unfinished ones;
// - MC: eligible clusters of any level, as many as fit;
// - MP: only when no cluster is open and unfinished, the eligible one with
//   the most unserved primary goals (ties: graph order);
// - sequential: only when no cluster is open and unfinished, the next of the
//   sequence.
// Shares: largest-remainder shares of the free robots over the open clusters
// with unassigned goals, at least one each while robots last, never more
// than a cluster's unassigned goals.
//
// Thread safety: a DispatchPolicy is used by one execution at a time.
#ifndef RELAYPLAN_CORE_MISSION_DISPATCH_POLICY_H_
#define RELAYPLAN_CORE_MISSION_DISPATCH_POLICY_H_

#include <cstddef>
#include <vector>

#include "Eigen/Core"
#include "absl/types/span.h"
#include "core/order/cluster_order.h"

namespace relayplan {

// What the opening rule reads of each cluster.
struct ClusterStatus {
  bool open = false;   // robots have been sent to its relay positions
  bool done = false;   // all its primary goals are served
  int relays = 0;      // relay robots it needs (chain + x_mc; 0 at the BS)
  int unserved = 0;    // primary goals not yet served
};

class DispatchPolicy {
 public:
  // Preconditions: `order` fits the clusters (a sequence or a graph with a
  // policy over K clusters) and cluster_distance is (K+1)×(K+1).
  DispatchPolicy(const ClusterOrder& order, const Eigen::MatrixXd& cluster_distance);

  // The clusters to open now with `free_robots` free robots, in the order
  // they are opened; a sequential order advances past the clusters returned.
  [[nodiscard]] std::vector<int> ClustersToOpen(absl::Span<const ClusterStatus> clusters, int free_robots);

  // Open, unfinished clusters in the order the policy considers them.
  [[nodiscard]] std::vector<int> OpenUnfinished(absl::Span<const ClusterStatus> clusters) const;

 private:
  const ClusterOrder& order_;
  std::vector<int> graph_order_;
  size_t next_in_sequence_ = 0;
};

// Largest-remainder shares of `robots` (>= 0) over clusters with
// `unassigned[i]` (>= 1) goals each: at least one each while robots last (the
// first clusters first), at most a cluster's goals; the shares sum to
// min(robots, sum of unassigned).
[[nodiscard]] std::vector<int> ProportionalShares(int robots, absl::Span<const int> unassigned);

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_MISSION_DISPATCH_POLICY_H_
