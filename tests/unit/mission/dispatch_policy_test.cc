#include "core/mission/dispatch_policy.h"

#include <vector>

#include "Eigen/Core"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace relayplan {
namespace {

using ::testing::ElementsAre;
using ::testing::IsEmpty;

// CD from the BS grows with the cluster id, so graph order is by level, then id.
Eigen::MatrixXd Distances(int clusters) {
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(clusters + 1, clusters + 1);
  for (int v = 0; v <= clusters; ++v)
    for (int w = 0; w <= clusters; ++w) d(v, w) = std::abs(v - w) * 10.0;
  return d;
}

ClusterOrder Graph(std::vector<int> parent, std::vector<int> level, ChainPolicy policy) {
  ClusterOrder order;
  order.graph = ClusterGraph{};
  order.graph->parent = std::move(parent);
  order.graph->level = std::move(level);
  order.policy = policy;
  return order;
}

TEST(ProportionalSharesTest, LargestRemainderWithAtLeastOneEach) {
  EXPECT_THAT(ProportionalShares(6, std::vector<int>{6, 3, 1}), ElementsAre(3, 2, 1));
  EXPECT_THAT(ProportionalShares(2, std::vector<int>{3, 4, 5}), ElementsAre(1, 1, 0));
  EXPECT_THAT(ProportionalShares(20, std::vector<int>{2, 6, 2}), ElementsAre(2, 6, 2));
  EXPECT_THAT(ProportionalShares(0, std::vector<int>{2}), ElementsAre(0));
  // 10 robots over 1 + 99 goals: the small cluster still gets one.
  EXPECT_THAT(ProportionalShares(10, std::vector<int>{1, 99}), ElementsAre(1, 9));
}

TEST(DispatchPolicyTest, SequentialOpensTheNextOnlyWhenNoneIsOpen) {
  ClusterOrder order;
  order.sequence = {2, 0, 1};
  DispatchPolicy policy(order, Distances(3));
  std::vector<ClusterStatus> clusters{{false, false, 2, 5}, {false, false, 1, 5}, {false, false, 3, 5}};
  // Cluster 2 needs 3 relays + 1 visitor: 3 free robots are not enough.
  EXPECT_THAT(policy.ClustersToOpen(clusters, 3), IsEmpty());
  EXPECT_THAT(policy.ClustersToOpen(clusters, 4), ElementsAre(2));
  clusters[2].open = true;
  EXPECT_THAT(policy.ClustersToOpen(clusters, 10), IsEmpty());
  EXPECT_THAT(policy.OpenUnfinished(clusters), ElementsAre(2));
  clusters[2].done = true;
  EXPECT_THAT(policy.ClustersToOpen(clusters, 10), ElementsAre(0));
}

TEST(DispatchPolicyTest, MostChainsOpensChildrenOfClustersOpenedInTheSameCall) {
  // 0 and 1 at level 1 (BS parent), 2 under 0 at level 2.
  const ClusterOrder order = Graph({kBaseStationParent, kBaseStationParent, 0}, {1, 1, 2}, ChainPolicy::kMostChains);
  DispatchPolicy policy(order, Distances(3));
  const std::vector<ClusterStatus> clusters{{false, false, 1, 3}, {false, false, 2, 3}, {false, false, 1, 3}};
  EXPECT_THAT(policy.ClustersToOpen(clusters, 9), ElementsAre(0, 1, 2));
  // With 5 robots: 0 takes 2, 1 takes 3, nothing is left for 2.
  DispatchPolicy again(order, Distances(3));
  EXPECT_THAT(again.ClustersToOpen(clusters, 5), ElementsAre(0, 1));
  // With 4: 0 takes 2, 1 does not fit (3), 2 does (2).
  DispatchPolicy skip(order, Distances(3));
  EXPECT_THAT(skip.ClustersToOpen(clusters, 4), ElementsAre(0, 2));
}

TEST(DispatchPolicyTest, LowestChainsStaysOnTheLowestUnfinishedLevel) {
  const ClusterOrder order =
      Graph({kBaseStationParent, kBaseStationParent, 0}, {1, 1, 2}, ChainPolicy::kLowestLevelChains);
  DispatchPolicy policy(order, Distances(3));
  std::vector<ClusterStatus> clusters{{false, false, 1, 3}, {false, false, 2, 3}, {false, false, 1, 3}};
  EXPECT_THAT(policy.ClustersToOpen(clusters, 20), ElementsAre(0, 1));
  clusters[0] = {true, true, 1, 0};
  clusters[1] = {true, false, 2, 1};
  EXPECT_THAT(policy.ClustersToOpen(clusters, 20), IsEmpty());
  clusters[1].done = true;
  EXPECT_THAT(policy.ClustersToOpen(clusters, 20), ElementsAre(2));
}

TEST(DispatchPolicyTest, MostPrimariesOpensOneClusterWithTheMostUnservedGoals) {
  const ClusterOrder order =
      Graph({kBaseStationParent, kBaseStationParent, 0}, {1, 1, 2}, ChainPolicy::kMostPrimaries);
  DispatchPolicy policy(order, Distances(3));
  std::vector<ClusterStatus> clusters{{false, false, 1, 3}, {false, false, 2, 7}, {false, false, 1, 9}};
  // Cluster 2 is not eligible before its parent 0 opens.
  EXPECT_THAT(policy.ClustersToOpen(clusters, 20), ElementsAre(1));
  clusters[1] = {true, false, 2, 7};
  EXPECT_THAT(policy.ClustersToOpen(clusters, 20), IsEmpty());
  clusters[1].done = true;
  EXPECT_THAT(policy.ClustersToOpen(clusters, 20), ElementsAre(0));
}

}  // namespace
}  // namespace relayplan
