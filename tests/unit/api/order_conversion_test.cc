#include "proto/api/order_conversion.h"

#include <string>

#include "core/grid/occupancy_grid.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "proto/api/json.h"
#include "tests/testing/status_matchers.h"

namespace relayplan::api {
namespace {

using ::relayplan::testing::StatusIs;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

RelayTree ThreeClusterTree() {
  RelayTree tree;
  tree.map_digest = std::string(64, 'a');
  tree.base_station = Point2{0.5, 0.5};
  tree.range_m = 3.0;
  tree.clusters.resize(3);
  for (int k = 0; k < 3; ++k) tree.clusters[k].id = k;
  return tree;
}

TEST(OrderConversionTest, SequentialOrderRoundTrips) {
  const RelayTree tree = ThreeClusterTree();
  ClusterOrder order;
  order.map_digest = tree.map_digest;
  order.strategy = Strategy::kS3DistanceXRelays;
  order.sequence = {2, 0, 1};
  order.proven_optimal = true;
  order.tour_solver = "held_karp";
  order.tour_cost = 1.25;
  order.elapsed = std::chrono::microseconds(1500);
  const relayplan::v1::ClusterOrder wire = ToProto(order, tree, Eigen::MatrixXd(), {4});
  EXPECT_EQ(wire.strategy(), relayplan::v1::STRATEGY_S3_DISTANCE_X_RELAYS);
  EXPECT_THAT(wire.sequence(), ElementsAre(2, 0, 1));
  EXPECT_THAT(wire.removed_clusters(), ElementsAre(4));
  EXPECT_EQ(wire.comm_range_m(), 3.0);
  EXPECT_EQ(wire.base_station().x(), 0.5);
  EXPECT_DOUBLE_EQ(wire.solve_ms(), 1.5);
  EXPECT_EQ(wire.graph_size(), 0);
  EXPECT_EQ(wire.policy(), relayplan::v1::CHAIN_POLICY_UNSPECIFIED);

  ASSERT_OK_AND_ASSIGN(const ClusterOrder back, FromProto(wire));
  EXPECT_EQ(back.map_digest, order.map_digest);
  EXPECT_EQ(back.strategy, order.strategy);
  EXPECT_EQ(back.sequence, order.sequence);
  EXPECT_FALSE(back.graph.has_value());
  EXPECT_FALSE(back.policy.has_value());
  EXPECT_EQ(back.proven_optimal, true);
  EXPECT_EQ(back.tour_solver, "held_karp");
  EXPECT_EQ(back.tour_cost, 1.25);
  EXPECT_EQ(back.elapsed, order.elapsed);

  ViolationCollector violations;
  CheckOrderFitsTree(wire, tree, "order", violations);
  EXPECT_TRUE(violations.empty());
}

TEST(OrderConversionTest, ConcurrentOrderRoundTripsWithGraphOrder) {
  const RelayTree tree = ThreeClusterTree();
  ClusterOrder order;
  order.map_digest = tree.map_digest;
  order.strategy = Strategy::kC4DistanceLevelLowestChains;
  order.graph = ClusterGraph{ClusterGraphKind::kDistanceLevel, {-1, 0, -1}, {1, 2, 1}, {0, 2, 1}};
  order.policy = ChainPolicy::kLowestLevelChains;
  order.proven_optimal = true;
  Eigen::MatrixXd distance(4, 4);
  distance << 0, 5, 9, 2,  //
      5, 0, 4, 6,          //
      9, 4, 0, 8,          //
      2, 6, 8, 0;
  const relayplan::v1::ClusterOrder wire = ToProto(order, tree, distance);
  // Level 1 first (cluster 2 is nearer the BS than cluster 0), then level 2.
  EXPECT_THAT(wire.sequence(), ElementsAre(2, 0, 1));
  ASSERT_EQ(wire.graph_size(), 3);
  EXPECT_EQ(wire.graph(1).parent(), 0);
  EXPECT_EQ(wire.graph(1).level(), 2);
  EXPECT_EQ(wire.graph_kind(), relayplan::v1::CLUSTER_GRAPH_KIND_DISTANCE_LEVEL);
  EXPECT_EQ(wire.policy(), relayplan::v1::CHAIN_POLICY_LOWEST_LEVEL_CHAINS);
  EXPECT_THAT(wire.connection_order(), ElementsAre(0, 2, 1));

  ASSERT_OK_AND_ASSIGN(const ClusterOrder back, FromProto(wire));
  ASSERT_TRUE(back.graph.has_value());
  EXPECT_EQ(back.graph->kind, ClusterGraphKind::kDistanceLevel);
  EXPECT_EQ(back.graph->parent, order.graph->parent);
  EXPECT_EQ(back.graph->level, order.graph->level);
  EXPECT_EQ(back.graph->connection_order, order.graph->connection_order);
  EXPECT_EQ(back.policy, ChainPolicy::kLowestLevelChains);
  EXPECT_TRUE(back.sequence.empty());

  // The JSON shows counts as numbers and enums by name.
  ASSERT_OK_AND_ASSIGN(const std::string json, ToJson(wire, /*pretty=*/false));
  EXPECT_THAT(json, HasSubstr("\"level\":2"));
  EXPECT_THAT(json, HasSubstr("\"policy\":\"CHAIN_POLICY_LOWEST_LEVEL_CHAINS\""));
  relayplan::v1::ClusterOrder parsed;
  ASSERT_OK(FromJson(json, parsed));
  EXPECT_EQ(parsed.SerializeAsString(), wire.SerializeAsString());
}

TEST(OrderConversionTest, RefusesMalformedOrdersWithFieldPaths) {
  relayplan::v1::ClusterOrder wire;
  wire.set_map_digest("nope");
  wire.set_strategy(relayplan::v1::STRATEGY_S1_CLUSTER_DISTANCE);
  wire.add_sequence(1);
  wire.add_sequence(-2);
  wire.add_sequence(1);
  ViolationCollector violations;
  EXPECT_FALSE(FromProto(wire, "order", violations).has_value());
  std::vector<std::string> fields;
  for (const FieldViolation& violation : violations.violations()) fields.push_back(violation.field);
  EXPECT_THAT(fields, ElementsAre("order.map_digest", "order.sequence[1]", "order.sequence[2]"));

  wire.Clear();
  wire.set_map_digest(std::string(64, 'a'));
  wire.set_strategy(relayplan::v1::STRATEGY_AUTO);
  EXPECT_THAT(FromProto(wire), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("order.strategy")));

  wire.set_strategy(relayplan::v1::STRATEGY_C2_RELAY_LEVEL_MOST_CHAINS);
  auto* node = wire.add_graph();
  node->set_cluster(0);
  node->set_parent(0);
  node->set_level(0);
  EXPECT_THAT(FromProto(wire), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("order.graph[0].parent")));
}

TEST(OrderConversionTest, OrderForAnotherTreeIsReported) {
  RelayTree tree = ThreeClusterTree();
  ClusterOrder order;
  order.map_digest = tree.map_digest;
  order.sequence = {0, 1, 2};
  const relayplan::v1::ClusterOrder wire = ToProto(order, tree);
  tree.map_digest = std::string(64, 'b');
  tree.range_m = 4.0;
  tree.base_station = Point2{1.5, 0.5};
  tree.blocking_rule = BlockingRule::kUnknownIsFree;
  ViolationCollector violations;
  CheckOrderFitsTree(wire, tree, "order", violations);
  std::vector<std::string> fields;
  for (const FieldViolation& violation : violations.violations()) fields.push_back(violation.field);
  EXPECT_THAT(fields, ElementsAre("order.map_digest", "order.unknown_is_free", "order.base_station",
                                  "order.comm_range_m"));
}

}  // namespace
}  // namespace relayplan::api
