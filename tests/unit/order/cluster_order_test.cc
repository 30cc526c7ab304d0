#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

#include "core/order/cluster_costs.h"
#include "core/order/cluster_order.h"
#include "core/order/strategy.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"

namespace relayplan {
namespace {

using ::relayplan::testing::StatusIs;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

constexpr int BS = kBaseStationParent;

// A tree whose cluster k needs relays[k] relay robots (0: the BS cluster)
// and serves goals[k] primary goals.
RelayTree MakeTree(const std::vector<int>& relays, const std::vector<int>& goals) {
  RelayTree tree;
  tree.map_digest = "abc123";
  int next_goal = 0;
  for (size_t k = 0; k < relays.size(); ++k) {
    Cluster cluster;
    cluster.id = static_cast<int>(k);
    cluster.at_base_station = relays[k] == 0;
    if (relays[k] > 0) cluster.chain.resize(relays[k] - 1);
    for (int g = 0; g < goals[k]; ++g) cluster.goals.push_back(next_goal++);
    tree.clusters.push_back(cluster);
  }
  tree.goals.resize(next_goal);
  return tree;
}

// CD on a line: the BS at 0, cluster k at positions[k].
Eigen::MatrixXd LineDistances(const std::vector<double>& positions) {
  const int n = static_cast<int>(positions.size()) + 1;
  Eigen::MatrixXd d(n, n);
  auto at = [&](int v) { return v == 0 ? 0.0 : positions[v - 1]; };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) d(i, j) = std::abs(at(i) - at(j));
  return d;
}

ClusterCosts Costs(Eigen::MatrixXd distance, std::vector<double> mean = {}, std::vector<double> worst = {}) {
  const Eigen::Index clusters = distance.rows() - 1;
  ClusterCosts costs;
  costs.distance = std::move(distance);
  costs.mean_goal_distance = Eigen::VectorXd::Zero(clusters);
  costs.worst_goal_distance = Eigen::VectorXd::Zero(clusters);
  for (size_t k = 0; k < mean.size(); ++k) costs.mean_goal_distance(k) = mean[k];
  for (size_t k = 0; k < worst.size(); ++k) costs.worst_goal_distance(k) = worst[k];
  return costs;
}

OrderOptions Options(Strategy strategy, int robots = 10) {
  OrderOptions options;
  options.strategy = strategy;
  options.robots = robots;
  options.tour.time_budget = kNoTimeLimit;  // deterministic
  return options;
}

// DESIGN.md's example: relays {3, 5, 1, 0, 1, 5}; x_mc on a line.
struct PaperExample {
  RelayTree tree = MakeTree({3, 5, 1, 0, 1, 5}, {2, 3, 1, 4, 2, 5});
  ClusterCosts costs = Costs(LineDistances({30, 50, 10, 0, 12, 48}));
};

TEST(StrategyTest, ParsesShortLongAndApiNamesCaseInsensitively) {
  ASSERT_OK_AND_ASSIGN(Strategy s1, ParseStrategy("s1"));
  EXPECT_EQ(s1, Strategy::kS1ClusterDistance);
  ASSERT_OK_AND_ASSIGN(Strategy s3, ParseStrategy("S3_distance_x_relays"));
  EXPECT_EQ(s3, Strategy::kS3DistanceXRelays);
  ASSERT_OK_AND_ASSIGN(Strategy c9, ParseStrategy("strategy_c9_relay_distance_level_most_primaries"));
  EXPECT_EQ(c9, Strategy::kC9RelayDistanceLevelMostPrimaries);
  for (Strategy strategy : AllStrategies()) {
    ASSERT_OK_AND_ASSIGN(Strategy by_short, ParseStrategy(StrategyShortName(strategy)));
    ASSERT_OK_AND_ASSIGN(Strategy by_long, ParseStrategy(StrategyName(strategy)));
    EXPECT_EQ(by_short, strategy);
    EXPECT_EQ(by_long, strategy);
  }
  EXPECT_EQ(AllStrategies().size(), 17u);
  EXPECT_EQ(StrategyName(Strategy::kC2RelayLevelMostChains), "C2_RELAY_LEVEL_MOST_CHAINS");
  EXPECT_EQ(StrategyShortName(Strategy::kS8DistanceXPrimariesXWorstCost), "S8");
}

TEST(StrategyTest, RefusesAutoAndUnknownNames) {
  EXPECT_THAT(ParseStrategy("auto"), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("AUTO")));
  EXPECT_THAT(ParseStrategy("S9"), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("strategy")));
  EXPECT_THAT(ParseStrategy(""), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("strategy")));
  EXPECT_THAT(ParseStrategy("C10"), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("strategy")));
}

TEST(StrategyTest, ConcurrentStrategiesAreTableOneCombinations) {
  const std::vector<std::pair<ClusterGraphKind, ChainPolicy>> expected = {
      {ClusterGraphKind::kRelayLevel, ChainPolicy::kLowestLevelChains},
      {ClusterGraphKind::kRelayLevel, ChainPolicy::kMostChains},
      {ClusterGraphKind::kRelayLevel, ChainPolicy::kMostPrimaries},
      {ClusterGraphKind::kDistanceLevel, ChainPolicy::kLowestLevelChains},
      {ClusterGraphKind::kDistanceLevel, ChainPolicy::kMostChains},
      {ClusterGraphKind::kDistanceLevel, ChainPolicy::kMostPrimaries},
      {ClusterGraphKind::kRelayDistanceLevel, ChainPolicy::kLowestLevelChains},
      {ClusterGraphKind::kRelayDistanceLevel, ChainPolicy::kMostChains},
      {ClusterGraphKind::kRelayDistanceLevel, ChainPolicy::kMostPrimaries},
  };
  int c = 0;
  for (Strategy strategy : AllStrategies()) {
    if (IsSequential(strategy)) continue;
    EXPECT_EQ(GraphKindOf(strategy), expected[c].first) << StrategyName(strategy);
    EXPECT_EQ(PolicyOf(strategy), expected[c].second) << StrategyName(strategy);
    ++c;
  }
  EXPECT_EQ(c, 9);
  EXPECT_EQ(ClusterGraphKindName(ClusterGraphKind::kRelayDistanceLevel), "RDL");
  EXPECT_EQ(ChainPolicyName(ChainPolicy::kMostPrimaries), "MP");
}

TEST(ClusterGraphTest, RelayLevelMatchesDesignExample) {
  const PaperExample example;
  const ClusterGraph graph = BuildClusterGraph(ClusterGraphKind::kRelayLevel, example.tree, example.costs.distance);
  // Levels of relay counts 0, 1, 3, 5 are 1, 2, 3, 4.
  EXPECT_THAT(graph.level, ElementsAre(3, 4, 2, 1, 2, 4));
  // Level 1 hangs from the BS; each other cluster from the nearest cluster of
  // the previous level (cluster 0 at 30: cluster 4 at 12 beats cluster 2 at 10).
  EXPECT_THAT(graph.parent, ElementsAre(4, 0, 3, BS, 3, 0));
  EXPECT_THAT(graph.connection_order, ElementsAre(3, 2, 4, 0, 5, 1));
}

TEST(ClusterGraphTest, DistanceLevelIsPrimsTree) {
  const PaperExample example;
  const ClusterGraph graph =
      BuildClusterGraph(ClusterGraphKind::kDistanceLevel, example.tree, example.costs.distance);
  // The BS cluster ties with the BS everywhere, so the BS keeps its children.
  EXPECT_THAT(graph.connection_order, ElementsAre(3, 2, 4, 0, 5, 1));
  EXPECT_THAT(graph.parent, ElementsAre(4, 5, BS, BS, 2, 0));
  EXPECT_THAT(graph.level, ElementsAre(3, 5, 1, 1, 2, 4));
}

TEST(ClusterGraphTest, RelayDistanceLevelConnectsInRelayOrderToNearest) {
  const PaperExample example;
  const ClusterGraph graph =
      BuildClusterGraph(ClusterGraphKind::kRelayDistanceLevel, example.tree, example.costs.distance);
  EXPECT_THAT(graph.connection_order, ElementsAre(3, 2, 4, 0, 5, 1));
  EXPECT_THAT(graph.parent, ElementsAre(4, 5, BS, BS, 2, 0));
  EXPECT_THAT(graph.level, ElementsAre(3, 5, 1, 1, 2, 4));
}

TEST(ClusterGraphTest, TheThreeGraphsDifferOnAHandDrawnCase) {
  // The BS at 0; cluster 0 (2 relays) at 5, cluster 1 (1 relay) at 20.
  const RelayTree tree = MakeTree({2, 1}, {1, 1});
  const Eigen::MatrixXd distance = LineDistances({5, 20});
  const ClusterGraph rl = BuildClusterGraph(ClusterGraphKind::kRelayLevel, tree, distance);
  EXPECT_THAT(rl.parent, ElementsAre(1, BS));
  EXPECT_THAT(rl.level, ElementsAre(2, 1));
  const ClusterGraph dl = BuildClusterGraph(ClusterGraphKind::kDistanceLevel, tree, distance);
  EXPECT_THAT(dl.parent, ElementsAre(BS, 0));
  EXPECT_THAT(dl.level, ElementsAre(1, 2));
  const ClusterGraph rdl = BuildClusterGraph(ClusterGraphKind::kRelayDistanceLevel, tree, distance);
  EXPECT_THAT(rdl.parent, ElementsAre(BS, BS));
  EXPECT_THAT(rdl.level, ElementsAre(1, 1));
  EXPECT_THAT(rdl.connection_order, ElementsAre(1, 0));
}

TEST(ClusterGraphTest, TwoDimensionalHandDrawnCase) {
  // BS at (0,0); clusters: 0 (1 relay) at (10,0), 1 (1 relay) at (0,10),
  // 2 (2 relays) at (10,10), 3 (2 relays) at (20,0), 4 (3 relays) at (11,1).
  const std::vector<std::pair<double, double>> p = {{0, 0}, {10, 0}, {0, 10}, {10, 10}, {20, 0}, {11, 1}};
  Eigen::MatrixXd distance(6, 6);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) distance(i, j) = std::hypot(p[i].first - p[j].first, p[i].second - p[j].second);
  const RelayTree tree = MakeTree({1, 1, 2, 2, 3}, {1, 1, 1, 1, 1});
  // RL: level 1 = {0, 1} (tie at 10 from the BS: id), level 2 = {2, 3}, level 3 = {4}.
  const ClusterGraph rl = BuildClusterGraph(ClusterGraphKind::kRelayLevel, tree, distance);
  EXPECT_THAT(rl.level, ElementsAre(1, 1, 2, 2, 3));
  // Cluster 2 is 10 from both 0 and 1: the earlier (0) wins. Cluster 4 nearer to 2? |(11,1)-(10,10)| = 9.06,
  // |(11,1)-(20,0)| = 9.06 too: the earlier in RL order (2, nearer the BS) wins.
  EXPECT_THAT(rl.parent, ElementsAre(BS, BS, 0, 0, 2));
  // DL: Prim from the BS.
  const ClusterGraph dl = BuildClusterGraph(ClusterGraphKind::kDistanceLevel, tree, distance);
  // c0 (tie with c1 at 10: id), c4 (1.4 from c0), c2 and c3 (both sqrt(82) from c4: id), c1 last.
  EXPECT_THAT(dl.connection_order, ElementsAre(0, 4, 2, 3, 1));
  EXPECT_THAT(dl.parent, ElementsAre(BS, BS, 4, 4, 0));
  EXPECT_THAT(dl.level, ElementsAre(1, 1, 3, 3, 2));
  // RDL: RL order 0, 1, 2, 3, 4, each to the nearest connected vertex.
  const ClusterGraph rdl = BuildClusterGraph(ClusterGraphKind::kRelayDistanceLevel, tree, distance);
  EXPECT_THAT(rdl.connection_order, ElementsAre(0, 1, 2, 3, 4));
  EXPECT_THAT(rdl.parent, ElementsAre(BS, BS, 0, 0, 0));
  EXPECT_THAT(rdl.level, ElementsAre(1, 1, 2, 2, 2));
  // Graph order: level, then CD from the BS, then id.
  EXPECT_THAT(GraphOrder(rdl, distance), ElementsAre(0, 1, 4, 2, 3));
}

TEST(SequentialOrderTest, S2SortsByRequiredRelaysThenDistanceThenId) {
  const PaperExample example;
  ASSERT_OK_AND_ASSIGN(ClusterOrder order,
                       OrderClusters(example.tree, example.costs, Options(Strategy::kS2RequiredRelays)));
  EXPECT_THAT(order.sequence, ElementsAre(3, 2, 4, 0, 5, 1));
  EXPECT_TRUE(order.proven_optimal);
  EXPECT_FALSE(order.graph.has_value());
  EXPECT_EQ(order.map_digest, "abc123");

  const RelayTree ties = MakeTree({1, 1, 1}, {1, 1, 1});
  ASSERT_OK_AND_ASSIGN(ClusterOrder tied,
                       OrderClusters(ties, Costs(LineDistances({10, 5, 5})), Options(Strategy::kS2RequiredRelays)));
  EXPECT_THAT(tied.sequence, ElementsAre(1, 2, 0));
}

TEST(SequentialOrderTest, S1IsTheShortestOpenTourOnClusterDistance) {
  const PaperExample example;
  ASSERT_OK_AND_ASSIGN(ClusterOrder order,
                       OrderClusters(example.tree, example.costs, Options(Strategy::kS1ClusterDistance)));
  EXPECT_THAT(order.sequence, ElementsAre(3, 2, 4, 0, 5, 1));
  EXPECT_TRUE(order.proven_optimal);
  EXPECT_EQ(order.tour_solver, "held_karp");
  EXPECT_DOUBLE_EQ(order.tour_cost, 50.0);
}

// BS at 0; cluster A (id 0: 1 relay, 1 goal) at +9, cluster B (id 1: 3
// relays, 4 goals) at -10. S1 goes to A first (9 + 19 < 10 + 19).
struct TwoSides {
  RelayTree tree = MakeTree({1, 3}, {1, 4});
  ClusterCosts costs = Costs(LineDistances({9, -10}), /*mean=*/{2, 8}, /*worst=*/{10, 4});
};

TEST(SequentialOrderTest, ProductCostsChangeTheOrderAsComputedByHand) {
  const TwoSides example;
  const std::vector<std::pair<Strategy, std::vector<int>>> expected = {
      {Strategy::kS1ClusterDistance, {0, 1}},
      {Strategy::kS3DistanceXRelays, {1, 0}},              // RA̅ A 0.5, B 1
      {Strategy::kS4DistanceXPrimaries, {1, 0}},           // PA̅ A 0.25, B 1
      {Strategy::kS5DistanceXMeanCost, {1, 0}},            // CMD̄ A 0.25, B 1
      {Strategy::kS6DistanceXWorstCost, {0, 1}},           // CWD̄ A 1, B 0.4
      {Strategy::kS7DistanceXPrimariesXMeanCost, {1, 0}},  // A 0.0625, B 1
      {Strategy::kS8DistanceXPrimariesXWorstCost, {1, 0}}, // A 0.25, B 0.4
  };
  for (const auto& [strategy, sequence] : expected) {
    SCOPED_TRACE(StrategyName(strategy));
    ASSERT_OK_AND_ASSIGN(ClusterOrder order, OrderClusters(example.tree, example.costs, Options(strategy, 5)));
    EXPECT_EQ(order.sequence, sequence);
    EXPECT_TRUE(order.proven_optimal);
  }
}

TEST(SequentialOrderTest, ProductEdgeCostsAreDistanceTimesTargetWeight) {
  const TwoSides example;
  const Eigen::MatrixXd s8 =
      SequentialTourCosts(Strategy::kS8DistanceXPrimariesXWorstCost, example.tree, example.costs, 5);
  // CD̄ = CD / 19; X̄ = PA̅·CWD̄, the product of the normalised values (not
  // normalised again): A 0.25 · 1, B 1 · 0.4.
  EXPECT_DOUBLE_EQ(s8(0, 1), 9.0 / 19.0 * 0.25);
  EXPECT_DOUBLE_EQ(s8(0, 2), 10.0 / 19.0 * 0.4);
  EXPECT_DOUBLE_EQ(s8(1, 2), 0.4);
  EXPECT_DOUBLE_EQ(s8(2, 1), 0.25);  // asymmetric
  EXPECT_DOUBLE_EQ(s8(1, 0), 9.0 / 19.0);
  const Eigen::MatrixXd s3 = SequentialTourCosts(Strategy::kS3DistanceXRelays, example.tree, example.costs, 5);
  EXPECT_DOUBLE_EQ(s3(0, 1), 9.0 / 19.0 * 0.5);  // RA = 2/5 and 4/5
  EXPECT_DOUBLE_EQ(s3(1, 2), 1.0);
}

TEST(ClusterCostsTest, NormalisationAndEquationThree) {
  const TwoSides example;
  const Eigen::VectorXd ra = RequiredRelaysCost(example.tree, 5);
  EXPECT_DOUBLE_EQ(ra(0), 2.0 / 5.0);
  EXPECT_DOUBLE_EQ(ra(1), 4.0 / 5.0);
  const NormalisedClusterCosts normalised = NormaliseClusterCosts(example.tree, example.costs, 5);
  EXPECT_DOUBLE_EQ(normalised.required_relays(0), 0.5);
  EXPECT_DOUBLE_EQ(normalised.primaries(0), 0.25);
  EXPECT_DOUBLE_EQ(normalised.mean_cost(1), 1.0);
  EXPECT_DOUBLE_EQ(normalised.worst_cost(1), 0.4);
  EXPECT_DOUBLE_EQ(normalised.distance(1, 2), 1.0);
  // A cost that is 0 everywhere normalises to 1 (no information).
  const ClusterCosts flat = Costs(LineDistances({9, -10}));
  EXPECT_DOUBLE_EQ(NormaliseClusterCosts(example.tree, flat, 5).mean_cost(0), 1.0);
  // The BS cluster needs no relays: RA = 1 / N.
  const RelayTree with_bs = MakeTree({0, 2}, {3, 1});
  EXPECT_DOUBLE_EQ(RequiredRelaysCost(with_bs, 4)(0), 0.25);
}

TEST(ClusterCostsTest, MakeClusterCostsTakesMeanAndWorst) {
  ASSERT_OK_AND_ASSIGN(ClusterCosts costs,
                       MakeClusterCosts(LineDistances({3, 4}), std::vector<std::vector<double>>{{1, 2, 6}, {}}));
  EXPECT_DOUBLE_EQ(costs.mean_goal_distance(0), 3.0);
  EXPECT_DOUBLE_EQ(costs.worst_goal_distance(0), 6.0);
  EXPECT_DOUBLE_EQ(costs.mean_goal_distance(1), 0.0);
  EXPECT_THAT(MakeClusterCosts(LineDistances({3, 4}), std::vector<std::vector<double>>{{1, -2}, {1}}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("goal_distances[0]")));
  EXPECT_THAT(MakeClusterCosts(LineDistances({3}), std::vector<std::vector<double>>{{1}, {1}}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("costs.distance")));
}

TEST(ConcurrentOrderTest, GraphAndPolicyFromTheStrategy) {
  const PaperExample example;
  ASSERT_OK_AND_ASSIGN(ClusterOrder c1,
                       OrderClusters(example.tree, example.costs, Options(Strategy::kC1RelayLevelLowestChains)));
  ASSERT_TRUE(c1.graph.has_value());
  EXPECT_EQ(c1.graph->kind, ClusterGraphKind::kRelayLevel);
  EXPECT_EQ(c1.policy, ChainPolicy::kLowestLevelChains);
  EXPECT_THAT(c1.graph->level, ElementsAre(3, 4, 2, 1, 2, 4));
  EXPECT_TRUE(c1.sequence.empty());
  ASSERT_OK_AND_ASSIGN(ClusterOrder c5,
                       OrderClusters(example.tree, example.costs, Options(Strategy::kC5DistanceLevelMostChains)));
  EXPECT_EQ(c5.graph->kind, ClusterGraphKind::kDistanceLevel);
  EXPECT_EQ(c5.policy, ChainPolicy::kMostChains);
  ASSERT_OK_AND_ASSIGN(
      ClusterOrder c9, OrderClusters(example.tree, example.costs, Options(Strategy::kC9RelayDistanceLevelMostPrimaries)));
  EXPECT_EQ(c9.graph->kind, ClusterGraphKind::kRelayDistanceLevel);
  EXPECT_EQ(c9.policy, ChainPolicy::kMostPrimaries);
  EXPECT_THAT(c9.graph->parent, ElementsAre(4, 5, BS, BS, 2, 0));
}

TEST(SequentialOrderTest, ManyClustersGiveAPermutationDeterministically) {
  const int clusters = 80;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 100.0);
  std::vector<int> relays(clusters), goals(clusters);
  std::vector<std::pair<double, double>> p(clusters + 1, {0.0, 0.0});
  std::vector<double> mean(clusters), worst(clusters);
  for (int k = 0; k < clusters; ++k) {
    relays[k] = 1 + static_cast<int>(rng() % 5);
    goals[k] = 1 + static_cast<int>(rng() % 7);
    p[k + 1] = {unit(rng), unit(rng)};
    mean[k] = unit(rng) / 10;
    worst[k] = mean[k] * 2;
  }
  Eigen::MatrixXd distance(clusters + 1, clusters + 1);
  for (int i = 0; i <= clusters; ++i)
    for (int j = 0; j <= clusters; ++j) distance(i, j) = std::hypot(p[i].first - p[j].first, p[i].second - p[j].second);
  const RelayTree tree = MakeTree(relays, goals);
  const ClusterCosts costs = Costs(distance, mean, worst);
  for (Strategy strategy : AllStrategies()) {
    if (!IsSequential(strategy)) continue;
    SCOPED_TRACE(StrategyName(strategy));
    OrderOptions options = Options(strategy);
    options.tour.max_effort = 200;
    ASSERT_OK_AND_ASSIGN(ClusterOrder first, OrderClusters(tree, costs, options));
    ASSERT_OK_AND_ASSIGN(ClusterOrder second, OrderClusters(tree, costs, options));
    EXPECT_EQ(first.sequence, second.sequence);
    std::vector<int> sorted = first.sequence;
    std::sort(sorted.begin(), sorted.end());
    std::vector<int> ids(clusters);
    std::iota(ids.begin(), ids.end(), 0);
    EXPECT_EQ(sorted, ids);
  }
}

TEST(OrderClustersTest, BadInputIsInvalidArgumentNamingTheField) {
  const PaperExample example;
  EXPECT_THAT(OrderClusters(RelayTree{}, example.costs, Options(Strategy::kS1ClusterDistance)),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("tree.clusters")));
  EXPECT_THAT(OrderClusters(example.tree, example.costs, Options(Strategy::kS1ClusterDistance, 0)),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("robots")));
  EXPECT_THAT(OrderClusters(example.tree, example.costs, Options(Strategy::kS1ClusterDistance, -3)),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("robots")));
  // Cluster 1 needs 5 relays + 1 visitor.
  EXPECT_THAT(OrderClusters(example.tree, example.costs, Options(Strategy::kC1RelayLevelLowestChains, 5)),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("robots: cluster 1")));
  EXPECT_THAT(OrderClusters(example.tree, example.costs, Options(static_cast<Strategy>(99))),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("strategy")));
  OrderOptions zero_budget = Options(Strategy::kS3DistanceXRelays);
  zero_budget.tour.time_budget = std::chrono::nanoseconds(0);
  EXPECT_THAT(OrderClusters(example.tree, example.costs, zero_budget),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("tour.time_budget")));
  OrderOptions other_map = Options(Strategy::kS1ClusterDistance);
  other_map.expected_map_digest = "ffff";
  EXPECT_THAT(OrderClusters(example.tree, example.costs, other_map),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("tree.map_digest")));
  ClusterCosts small = example.costs;
  small.distance = LineDistances({1, 2});
  EXPECT_THAT(OrderClusters(example.tree, small, Options(Strategy::kS1ClusterDistance)),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("costs.distance")));
  ClusterCosts nan_mean = example.costs;
  nan_mean.mean_goal_distance(2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(OrderClusters(example.tree, nan_mean, Options(Strategy::kS5DistanceXMeanCost)),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("costs.mean_goal_distance(2)")));
  ClusterCosts negative = example.costs;
  negative.distance(1, 2) = -1;
  EXPECT_THAT(OrderClusters(example.tree, negative, Options(Strategy::kC4DistanceLevelLowestChains)),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("costs.distance(1, 2)")));
  RelayTree bad_ids = example.tree;
  bad_ids.clusters[2].id = 7;
  EXPECT_THAT(OrderClusters(bad_ids, example.costs, Options(Strategy::kS2RequiredRelays)),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("tree.clusters[2].id")));
}

TEST(OrderClustersTest, TinyBudgetStillGivesAnOrder) {
  const int clusters = 40;
  std::vector<double> positions(clusters);
  for (int k = 0; k < clusters; ++k) positions[k] = (k * 37) % 101;
  const RelayTree tree = MakeTree(std::vector<int>(clusters, 1), std::vector<int>(clusters, 1));
  OrderOptions options = Options(Strategy::kS1ClusterDistance);
  options.tour.time_budget = std::chrono::microseconds(1);
  ASSERT_OK_AND_ASSIGN(ClusterOrder order, OrderClusters(tree, Costs(LineDistances(positions)), options));
  EXPECT_EQ(order.sequence.size(), static_cast<size_t>(clusters));
  EXPECT_FALSE(order.proven_optimal);
}

}  // namespace
}  // namespace relayplan
