#include "core/mission/dispatch_policy.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace relayplan {

DispatchPolicy::DispatchPolicy(const ClusterOrder& order, const Eigen::MatrixXd& cluster_distance) : order_(order) {
  if (order.graph) graph_order_ = GraphOrder(*order.graph, cluster_distance);
}

std::vector<int> DispatchPolicy::ClustersToOpen(absl::Span<const ClusterStatus> statuses, int free_robots) {
  std::vector<ClusterStatus> clusters(statuses.begin(), statuses.end());
  std::vector<int> chosen;
  int remaining = free_robots;
  const auto take = [&](int c) {
    chosen.push_back(c);
    clusters[c].open = true;
    remaining -= clusters[c].relays + 1;
  };
  const auto fits = [&](int c) { return clusters[c].relays + 1 <= remaining; };
  const auto any_open_unfinished = [&] {
    return std::any_of(clusters.begin(), clusters.end(), [](const ClusterStatus& c) { return c.open && !c.done; });
  };
  const auto eligible = [&](int c) {
    const int parent = order_.graph->parent[c];
    return parent == kBaseStationParent || clusters[parent].open || clusters[parent].done;
  };
  if (!order_.graph) {
    if (!any_open_unfinished() && next_in_sequence_ < order_.sequence.size()) {
      const int c = order_.sequence[next_in_sequence_];
      if (fits(c)) {
        ++next_in_sequence_;
        take(c);
      }
    }
    return chosen;
  }
  switch (*order_.policy) {
    case ChainPolicy::kMostPrimaries: {
      if (any_open_unfinished()) break;
      int best = -1;
      for (int c : graph_order_) {
        if (clusters[c].open || !eligible(c) || !fits(c)) continue;
        if (best < 0 || clusters[c].unserved > clusters[best].unserved) best = c;
      }
      if (best >= 0) take(best);
      break;
    }
    case ChainPolicy::kLowestLevelChains: {
      int lowest = std::numeric_limits<int>::max();
      for (size_t c = 0; c < clusters.size(); ++c)
        if (!clusters[c].done) lowest = std::min(lowest, order_.graph->level[c]);
      for (int c : graph_order_) {
        if (order_.graph->level[c] != lowest || clusters[c].open || !eligible(c) || !fits(c)) continue;
        take(c);
      }
      break;
    }
    case ChainPolicy::kMostChains:
      for (int c : graph_order_) {
        if (clusters[c].open || !eligible(c) || !fits(c)) continue;
        take(c);
      }
      break;
  }
  return chosen;
}

std::vector<int> DispatchPolicy::OpenUnfinished(absl::Span<const ClusterStatus> clusters) const {
  std::vector<int> result;
  for (int c : order_.graph ? graph_order_ : order_.sequence)
    if (clusters[c].open && !clusters[c].done) result.push_back(c);
  return result;
}

std::vector<int> ProportionalShares(int robots, absl::Span<const int> unassigned) {
  const int n = static_cast<int>(unassigned.size());
  std::vector<int> share(n, 0);
  if (robots <= n) {
    for (int i = 0; i < robots; ++i) share[i] = 1;
    return share;
  }
  int64_t total = 0;
  for (int u : unassigned) total += u;
  if (robots >= total) return std::vector<int>(unassigned.begin(), unassigned.end());
  std::vector<double> quota(n);
  int sum = 0;
  for (int i = 0; i < n; ++i) {
    quota[i] = static_cast<double>(robots) * unassigned[i] / static_cast<double>(total);
    share[i] = std::clamp(static_cast<int>(std::floor(quota[i])), 1, unassigned[i]);
    sum += share[i];
  }
  while (sum < robots) {
    int best = -1;
    for (int i = 0; i < n; ++i) {
      if (share[i] >= unassigned[i]) continue;
      if (best < 0 || quota[i] - share[i] > quota[best] - share[best]) best = i;
    }
    ++share[best];
    ++sum;
  }
  while (sum > robots) {
    int best = -1;
    for (int i = 0; i < n; ++i) {
      if (share[i] <= 1) continue;
      if (best < 0 || quota[i] - share[i] < quota[best] - share[best]) best = i;
    }
    --share[best];
    --sum;
  }
  return share;
}

}  // namespace relayplan
