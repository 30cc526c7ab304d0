#include "core/planner/pipeline.h"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/comm/line_of_sight_model.h"
#include "core/common/bad_input.h"
#include "core/grid/scenarios.h"
#include "core/mission/plan_validator.h"
#include "core/relay/relay_tree_validator.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/small_maps.h"
#include "tests/testing/status_matchers.h"

namespace relayplan {
namespace {

using ::relayplan::testing::At;
using ::relayplan::testing::Corridor;
using ::relayplan::testing::StatusIs;
using ::relayplan::testing::Team;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

void ExpectValid(const OccupancyGrid& grid, const RelayTree& tree, const std::vector<Robot>& robots,
                 const MissionOptions& mission, const Plan& plan) {
  const LineOfSightModel model = LineOfSightModel::Create(tree.range_m).value();
  EXPECT_OK(ValidateRelayTree(grid, tree, model));
  EXPECT_OK(ValidatePlan(grid, model, tree, robots, mission, plan));
}

std::vector<std::string> Stages(const std::vector<StageTiming>& timings) {
  std::vector<std::string> names;
  for (const StageTiming& timing : timings) names.push_back(timing.stage);
  return names;
}

// 30 m corridor, BS at x = 0, range 10 m: a goal at 5 m (the BS cluster,
// one robot) and one at 25 m (a cluster with relays: more than two robots).
PlanRequest CorridorRequest(const OccupancyGrid& grid, int robots) {
  PlanRequest request;
  request.base_station = At(grid, 0, 1);
  request.goals = {{"near", At(grid, 5, 1)}, {"far", At(grid, 25, 1)}};
  request.robots = Team(robots, request.base_station);
  request.strategy = Strategy::kS1ClusterDistance;
  return request;
}

TEST(PipelineTest, RobotsOutsideTheMapOrOnBlockedCellsAreExcludedAndTheRestPlanned) {
  const OccupancyGrid grid = Corridor(30);
  const Pipeline pipeline;
  const PlanRequest team_only = CorridorRequest(grid, 4);
  ASSERT_OK_AND_ASSIGN(const PlanResult reference, pipeline.PlanDeployment(grid, team_only));

  PlanRequest request = team_only;
  request.robots.insert(request.robots.begin() + 1, Robot{"outside", {-5.0, 1.5}});
  request.robots.insert(request.robots.begin() + 3, Robot{"on_wall", At(grid, 10, 0)});
  ASSERT_OK_AND_ASSIGN(const PlanResult result, pipeline.PlanDeployment(grid, request));
  ExpectValid(grid, result.tree, request.robots, request.mission, result.plan);
  ASSERT_EQ(result.plan.robots.size(), 6u);
  EXPECT_EQ(result.plan.robots[1].id, "outside");
  EXPECT_EQ(result.plan.robots[1].exclusion, RobotExclusion::kOutsideMap);
  EXPECT_TRUE(result.plan.robots[1].segments.empty());
  EXPECT_EQ(result.plan.robots[3].id, "on_wall");
  EXPECT_EQ(result.plan.robots[3].exclusion, RobotExclusion::kBlockedCell);
  EXPECT_EQ(result.plan.robots[0].exclusion, RobotExclusion::kNone);
  // The same plan as without them, robot indices renumbered.
  EXPECT_DOUBLE_EQ(result.plan.mission_time_s, reference.plan.mission_time_s);
  ASSERT_EQ(result.plan.services.size(), reference.plan.services.size());
  for (size_t s = 0; s < result.plan.services.size(); ++s) {
    EXPECT_EQ(result.plan.robots[result.plan.services[s].robot].id,
              reference.plan.robots[reference.plan.services[s].robot].id);
  }
}

TEST(PipelineTest, ChainedOperationsAgreeWithPlanDeployment) {
  const OccupancyGrid grid = Corridor(30);
  const Pipeline pipeline;
  // Two robots: the far cluster does not fit and is removed; five: it fits.
  for (const int robots : {2, 5}) {
    SCOPED_TRACE(robots);
    const PlanRequest request = CorridorRequest(grid, robots);
    ASSERT_OK_AND_ASSIGN(const PlanResult planned, pipeline.PlanDeployment(grid, request));
    ASSERT_OK_AND_ASSIGN(const TreeResult tree,
                         pipeline.ComputeRelayTree(grid, TreeRequest{request.base_station, request.goals, 10.0}));
    EXPECT_THAT(Stages(tree.timings), ElementsAre("relay_tree"));
    ASSERT_OK_AND_ASSIGN(const OrderResult order,
                         pipeline.OrderClusters(grid, OrderRequest{tree.tree, request.robots, *request.strategy}));
    EXPECT_EQ(order.team.removed_clusters, planned.removed_clusters);
    EXPECT_EQ(order.team.tree.clusters.size(), planned.tree.clusters.size());
    EXPECT_EQ(order.order.sequence, planned.order.sequence);
    ASSERT_OK_AND_ASSIGN(const AllocateResult allocated,
                         pipeline.Allocate(grid, AllocateRequest{tree.tree, order.order, request.robots,
                                                                 request.mission}));
    // With a cluster removed, the stage that looks for fewest-hop chains
    // runs (the far goal needs 3 robots whatever the chain).
    std::vector<std::string> allocate_stages = {"cluster_costs", "execute", "validate_plan"};
    if (robots == 2) allocate_stages.insert(allocate_stages.begin(), "fewest_hop_clusters");
    EXPECT_EQ(Stages(allocated.timings), allocate_stages);
    EXPECT_DOUBLE_EQ(allocated.plan.mission_time_s, planned.plan.mission_time_s);
    EXPECT_EQ(allocated.plan.services.size(), planned.plan.services.size());
    ExpectValid(grid, allocated.team.tree, request.robots, request.mission, allocated.plan);
    allocate_stages.insert(allocate_stages.begin() + (robots == 2 ? 2 : 1), "order");
    allocate_stages.insert(allocate_stages.begin(), "relay_tree");
    EXPECT_EQ(Stages(planned.timings), allocate_stages);
  }
  // Two robots: only the BS cluster fits.
  ASSERT_OK_AND_ASSIGN(const PlanResult small, pipeline.PlanDeployment(grid, CorridorRequest(grid, 2)));
  EXPECT_EQ(small.removed_clusters.size(), 1u);
  EXPECT_EQ(small.plan.services.size(), 1u);
}

// 13 m corridor, range 3 m: a goal at 4 m (2 hops) and one at 10 m (4 hops)
// form one cluster (x_mc 7 m, relays at 3 and 6 m: 4 robots). Three robots
// cannot serve it, but a fewest-hop cluster (a relay at 1 m) serves the near
// goal; the far one needs 4 robots whatever the chain.
TEST(PipelineTest, GoalsOfAClusterTooBigForTheTeamAreServedByFewestHopChains) {
  const OccupancyGrid grid = Corridor(13);
  const Pipeline pipeline;
  PlanRequest request;
  request.base_station = At(grid, 0, 1);
  request.goals = {{"near", At(grid, 4, 1)}, {"far", At(grid, 10, 1)}};
  request.range_m = 3.0;
  request.strategy = Strategy::kS1ClusterDistance;
  for (const int robots : {2, 3}) {
    SCOPED_TRACE(robots);
    request.robots = Team(robots, request.base_station);
    ASSERT_OK_AND_ASSIGN(const PlanResult result, pipeline.PlanDeployment(grid, request));
    ExpectValid(grid, result.tree, request.robots, request.mission, result.plan);
    EXPECT_THAT(result.removed_clusters, ElementsAre(0));
    ASSERT_EQ(result.tree.clusters.size(), 1u);
    EXPECT_EQ(result.tree.clusters[0].x_mc.cell, (Cell{1, 1}));
    EXPECT_TRUE(result.tree.clusters[0].chain.empty());
    ASSERT_EQ(result.plan.services.size(), 1u);
    EXPECT_EQ(result.plan.services[0].goal, 0);
    // The visitor walks 4 m at 0.2 m/s; the relay is at its post after 5 s.
    EXPECT_NEAR(result.plan.mission_time_s, 20.0, 1e-9);
    ASSERT_EQ(result.plan.unserved.size(), 1u);
    EXPECT_EQ(result.plan.unserved[0].goal, 1);
    EXPECT_EQ(result.plan.unserved[0].reason, UnservedReason::kTeamTooSmall);
  }
  // Four robots: the paper's cluster serves both.
  request.robots = Team(4, request.base_station);
  ASSERT_OK_AND_ASSIGN(const PlanResult all, pipeline.PlanDeployment(grid, request));
  EXPECT_TRUE(all.removed_clusters.empty());
  EXPECT_EQ(all.plan.services.size(), 2u);
}

// LS starts from the shortest executed of S1..S8 and only takes strictly
// shorter orders, so it is never worse than any of them; it is a function of
// the request (effort-limited); AUTO runs it too, so AUTO is never worse.
TEST(PipelineTest, LocalSearchIsNeverWorseThanItsStartAndAutoUsesIt) {
  const OccupancyGrid& grid = DefaultMap();
  PipelineOptions options;
  options.tour_budget = std::chrono::seconds(30);
  options.local_search_evaluations = 16;
  const Pipeline pipeline(options);
  PlanRequest request;
  request.base_station = DefaultBaseStation("centre").value();
  for (const Point2& p : RandomReachableGoals(grid, request.base_station, 40, 3)) {
    request.goals.push_back({absl::StrCat("g", request.goals.size()), p});
  }
  request.robots = Team(10, request.base_station);
  request.mission.execution = ExecutionMode::kPaper;
  double best_sequential = std::numeric_limits<double>::infinity();
  for (const Strategy strategy : AllStrategies()) {
    if (!IsSequential(strategy)) continue;
    request.strategy = strategy;
    ASSERT_OK_AND_ASSIGN(const PlanResult result, pipeline.PlanDeployment(grid, request));
    best_sequential = std::min(best_sequential, result.plan.mission_time_s);
  }
  request.strategy = Strategy::kLSLocalSearch;
  ASSERT_OK_AND_ASSIGN(const PlanResult ls, pipeline.PlanDeployment(grid, request));
  ExpectValid(grid, ls.tree, request.robots, request.mission, ls.plan);
  EXPECT_EQ(ls.strategy, Strategy::kLSLocalSearch);
  EXPECT_EQ(ls.order.strategy, Strategy::kLSLocalSearch);
  EXPECT_FALSE(ls.order.graph.has_value());
  EXPECT_THAT(ls.order.tour_solver, HasSubstr("local search from S"));
  EXPECT_LE(ls.plan.mission_time_s, best_sequential + 1e-9);
  EXPECT_THAT(Stages(ls.timings), ElementsAre("relay_tree", "cluster_costs", "local_search"));
  ASSERT_OK_AND_ASSIGN(const PlanResult again, pipeline.PlanDeployment(grid, request));
  EXPECT_EQ(again.order.sequence, ls.order.sequence);
  EXPECT_EQ(again.plan.mission_time_s, ls.plan.mission_time_s);

  request.strategy.reset();
  ASSERT_OK_AND_ASSIGN(const PlanResult automatic, pipeline.PlanDeployment(grid, request));
  EXPECT_LE(automatic.plan.mission_time_s, ls.plan.mission_time_s + 1e-9);

  // The ordering RPC cannot run it.
  ASSERT_OK_AND_ASSIGN(const TreeResult tree, pipeline.ComputeRelayTree(
                                                  grid, TreeRequest{request.base_station, request.goals, 10.0}));
  EXPECT_THAT(pipeline.OrderClusters(grid, OrderRequest{tree.tree, request.robots, Strategy::kLSLocalSearch}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("PlanDeployment")));
}

TEST(PipelineTest, NoRobotReachingTheBaseStationIsAnOutcomeForEveryOperation) {
  const OccupancyGrid grid = Corridor(30);
  const Pipeline pipeline;
  PlanRequest request = CorridorRequest(grid, 0);
  request.robots = {{"outside", {-5.0, 1.5}}, {"on_wall", At(grid, 3, 0)}};
  ASSERT_OK_AND_ASSIGN(const PlanResult planned, pipeline.PlanDeployment(grid, request));
  EXPECT_TRUE(planned.tree.clusters.empty());
  EXPECT_EQ(planned.removed_clusters.size(), 2u);
  EXPECT_TRUE(planned.plan.services.empty());
  EXPECT_EQ(planned.plan.unserved.size(), 2u);
  ExpectValid(grid, planned.tree, request.robots, request.mission, planned.plan);

  ASSERT_OK_AND_ASSIGN(const TreeResult tree,
                       pipeline.ComputeRelayTree(grid, TreeRequest{request.base_station, request.goals, 10.0}));
  ASSERT_OK_AND_ASSIGN(const OrderResult order,
                       pipeline.OrderClusters(grid, OrderRequest{tree.tree, request.robots, *request.strategy}));
  EXPECT_TRUE(order.team.tree.clusters.empty());
  EXPECT_EQ(order.team.removed_clusters, planned.removed_clusters);
  EXPECT_TRUE(order.order.sequence.empty());
  ASSERT_OK_AND_ASSIGN(const AllocateResult allocated,
                       pipeline.Allocate(grid, AllocateRequest{tree.tree, order.order, request.robots, {}}));
  EXPECT_TRUE(allocated.plan.services.empty());
  EXPECT_EQ(allocated.plan.robots.size(), 2u);
  EXPECT_EQ(allocated.plan.robots[1].exclusion, RobotExclusion::kBlockedCell);
  request.strategy.reset();  // AUTO too
  ASSERT_OK_AND_ASSIGN(const PlanResult automatic, pipeline.PlanDeployment(grid, request));
  EXPECT_TRUE(automatic.plan.services.empty());
}

TEST(PipelineTest, ATreeThatNoLongerHoldsIsBadInputNamingTheFirstBadField) {
  const OccupancyGrid& grid = DefaultMap();
  const Pipeline pipeline;
  const Point2 bs = DefaultBaseStation("centre").value();
  std::vector<Goal> goals;
  const std::vector<Point2> positions = RandomReachableGoals(grid, bs, 40, 3);
  for (size_t i = 0; i < positions.size(); ++i) goals.push_back({absl::StrCat("g", i), positions[i]});
  ASSERT_OK_AND_ASSIGN(const TreeResult built, pipeline.ComputeRelayTree(grid, TreeRequest{bs, goals, 10.0}));
  const RelayTree& tree = built.tree;
  const std::vector<Robot> robots = Team(30, bs);
  int with_chain = -1;
  for (const Cluster& cluster : tree.clusters) {
    if (!cluster.chain.empty()) with_chain = cluster.id;
  }
  ASSERT_GE(with_chain, 0);
  ASSERT_GE(tree.clusters.size(), 3u);

  struct Tampered {
    std::string name;
    RelayTree tree;
    InputField field;
  };
  std::vector<Tampered> cases;
  {
    Tampered c{"chain removed", tree, {"tree.clusters", with_chain, "x_mc"}};
    c.tree.clusters[with_chain].chain.clear();
    cases.push_back(c);
  }
  {
    Tampered c{"BS moved 3 m", tree, {"tree", -1, "base_station"}};
    c.tree.base_station.x += 3.0;
    cases.push_back(c);
  }
  {
    // The first goal of the last cluster moved onto a goal of cluster 1.
    const int goal = tree.clusters.back().goals.front();
    const int other = tree.clusters[1].goals.front();
    Tampered c{"goal moved into another cluster", tree, {"tree.goals", goal, "position"}};
    c.tree.goals[goal].position = tree.goals[other].position;
    cases.push_back(c);
  }
  ASSERT_OK_AND_ASSIGN(const OrderResult order,
                       pipeline.OrderClusters(grid, OrderRequest{tree, robots, Strategy::kC1RelayLevelLowestChains}));
  for (const Tampered& c : cases) {
    SCOPED_TRACE(c.name);
    const absl::StatusOr<OrderResult> ordered =
        pipeline.OrderClusters(grid, OrderRequest{c.tree, robots, Strategy::kS1ClusterDistance});
    EXPECT_THAT(ordered, StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("does not hold on this map")));
    EXPECT_EQ(GetBadInput(ordered.status()), c.field);
    const absl::StatusOr<AllocateResult> allocated =
        pipeline.Allocate(grid, AllocateRequest{c.tree, order.order, robots, {}});
    EXPECT_THAT(allocated, StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("does not hold on this map")));
    EXPECT_EQ(GetBadInput(allocated.status()), c.field);
  }
}

TEST(PipelineTest, AutoOnTheOwnCacheMatchesEveryStrategyAndReportsTimings) {
  const OccupancyGrid grid = Corridor(30);
  PipelineOptions options;
  options.tour_budget = std::chrono::seconds(30);
  const Pipeline pipeline(options);
  PlanRequest request = CorridorRequest(grid, 5);
  request.strategy.reset();
  ASSERT_OK_AND_ASSIGN(const PlanResult automatic, pipeline.PlanDeployment(grid, request));
  EXPECT_TRUE(automatic.automatic);
  EXPECT_EQ(automatic.runners_up.size(), 2 * AllStrategies().size() + 1);  // both modes, + LS in both, - the chosen
  EXPECT_THAT(Stages(automatic.timings), ElementsAre("relay_tree", "cluster_costs", "auto"));
  for (const StrategyOutcome& outcome : automatic.runners_up) {
    EXPECT_TRUE(outcome.ok) << outcome.error;
    EXPECT_GE(outcome.mission_time_s + 1e-9, automatic.plan.mission_time_s);
  }
  ExpectValid(grid, automatic.tree, request.robots, request.mission, automatic.plan);
  EXPECT_GT(pipeline.cache().stats().misses, 0);
}

TEST(PipelineTest, OneThreadAndManyGiveTheSameResults) {
  const OccupancyGrid grid = Corridor(30);
  PlanRequest request = CorridorRequest(grid, 5);
  request.strategy.reset();  // AUTO: 17 strategies x 2 modes on the pool
  std::vector<PlanResult> results;
  for (const int threads : {1, 4}) {
    PipelineOptions options;
    options.threads = threads;
    options.tour_budget = std::chrono::seconds(30);  // the solvers stop on their effort limits
    const Pipeline pipeline(options);
    ASSERT_OK_AND_ASSIGN(PlanResult result, pipeline.PlanDeployment(grid, request));
    results.push_back(std::move(result));
  }
  const PlanResult& one = results[0];
  const PlanResult& many = results[1];
  EXPECT_EQ(one.strategy, many.strategy);
  EXPECT_EQ(one.execution, many.execution);
  EXPECT_EQ(one.plan.mission_time_s, many.plan.mission_time_s);
  EXPECT_EQ(one.order.sequence, many.order.sequence);
  EXPECT_EQ(one.costs.distance, many.costs.distance);
  ASSERT_EQ(one.plan.services.size(), many.plan.services.size());
  for (size_t i = 0; i < one.plan.services.size(); ++i) {
    EXPECT_EQ(one.plan.services[i].goal, many.plan.services[i].goal);
    EXPECT_EQ(one.plan.services[i].robot, many.plan.services[i].robot);
    EXPECT_EQ(one.plan.services[i].start_s, many.plan.services[i].start_s);
  }
  ASSERT_EQ(one.runners_up.size(), many.runners_up.size());
  for (size_t i = 0; i < one.runners_up.size(); ++i) {
    EXPECT_EQ(one.runners_up[i].strategy, many.runners_up[i].strategy);
    EXPECT_EQ(one.runners_up[i].execution, many.runners_up[i].execution);
    EXPECT_EQ(one.runners_up[i].mission_time_s, many.runners_up[i].mission_time_s);
  }
}

}  // namespace
}  // namespace relayplan
