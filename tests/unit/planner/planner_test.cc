#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/comm/line_of_sight_model.h"
#include "core/fmm/field_cache.h"
#include "core/grid/map_loader.h"
#include "core/grid/scenarios.h"
#include "core/mission/plan_validator.h"
#include "core/planner/planner.h"
#include "core/relay/relay_tree_builder.h"
#include "core/relay/relay_tree_validator.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/paths.h"
#include "tests/testing/sanitizers.h"
#include "tests/testing/small_maps.h"
#include "tests/testing/status_matchers.h"

namespace relayplan {
namespace {

using ::relayplan::testing::StatusIs;
using ::relayplan::testing::Team;

std::vector<Goal> MakeGoals(const std::vector<Point2>& positions) {
  std::vector<Goal> goals;
  for (size_t i = 0; i < positions.size(); ++i) goals.push_back({absl::StrCat("g", i), positions[i]});
  return goals;
}

// The most goals served, then the shortest mission: `larger` is not worse
// than `smaller`.
void ExpectNotWorse(const PlanResult& larger, const PlanResult& smaller) {
  EXPECT_GE(larger.plan.services.size(), smaller.plan.services.size());
  if (larger.plan.services.size() == smaller.plan.services.size()) {
    EXPECT_LE(larger.plan.mission_time_s, smaller.plan.mission_time_s);
  }
}

// Every strategy and AUTO on one scenario: each plan valid, mission time at
// least the lower bound, every goal of a served cluster served, AUTO no worse
// than any strategy.
void CheckAllStrategies(const OccupancyGrid& grid, const PlanRequest& given, FieldCache& cache) {
  // A budget the tour solvers never reach, so their effort limit alone decides
  // and separate runs agree (slow sanitizer builds would hit 50 ms).
  PlanRequest base = given;
  PipelineOptions options;
  options.tour_budget = std::chrono::seconds(30);
  const LineOfSightModel model = LineOfSightModel::Create(base.range_m).value();
  double best = std::numeric_limits<double>::infinity();
  PlanRequest first = base;
  first.strategy = Strategy::kS1ClusterDistance;
  ASSERT_OK_AND_ASSIGN(const PlanResult built, PlanDeployment(grid, first, cache, StopCondition(), options));
  for (Strategy strategy : AllStrategies()) {
    SCOPED_TRACE(std::string(StrategyShortName(strategy)));
    PlanRequest request = base;
    request.strategy = strategy;
    ASSERT_OK_AND_ASSIGN(PlanResult result, PlanFromTree(grid, built.tree, built.costs, request, cache, StopCondition(), nullptr, options));
    ASSERT_OK(ValidateRelayTree(grid, result.tree, model));
    ASSERT_OK(ValidatePlan(grid, model, result.tree, request.robots, request.mission, result.plan));
    EXPECT_GE(result.plan.mission_time_s + 1e-9, result.plan.lower_bound_s);
    int in_clusters = 0;
    for (const Cluster& cluster : result.tree.clusters) in_clusters += static_cast<int>(cluster.goals.size());
    EXPECT_EQ(static_cast<int>(result.plan.services.size()), in_clusters);
    best = std::min(best, result.plan.mission_time_s);
  }
  PlanRequest automatic = base;
  automatic.strategy.reset();
  ASSERT_OK_AND_ASSIGN(PlanResult result, PlanFromTree(grid, built.tree, built.costs, automatic, cache, StopCondition(), nullptr, options));
  EXPECT_TRUE(result.automatic);
  EXPECT_LE(result.plan.mission_time_s, best + 1e-9);
  // PIPELINED AUTO tries every strategy in both modes.
  EXPECT_EQ(result.runners_up.size(), 2 * AllStrategies().size() + 1);  // both modes, + LS in both, - the chosen
  ASSERT_OK(ValidatePlan(grid, model, result.tree, automatic.robots, automatic.mission, result.plan));
}

// Under ThreadSanitizer (tests/testing/sanitizers.h) the property tests plan
// fewer goals and team sizes: the same strategies, AUTO on the pool's threads
// and travel-table marches, a fraction of the work.
TEST(PlannerPropertyTest, DefaultMapAllStrategiesAndTeamSizes) {
  const OccupancyGrid& grid = DefaultMap();
  FieldCache cache;
  for (const char* bs_name : {"centre", "extreme"}) {
    const Point2 bs = DefaultBaseStation(bs_name).value();
    for (int robots : {5, 10, 20, 50}) {
      // AUTO also plans every smaller team (1, 2, 5, 10, 20): 50 robots cost most.
      if (testing::kUnderTsan && (robots == 20 || robots == 50)) continue;
      SCOPED_TRACE(absl::StrCat(bs_name, " robots=", robots));
      PlanRequest request;
      request.base_station = bs;
      request.goals = MakeGoals(RandomReachableGoals(grid, bs, testing::UnlessTsan(100, 40), 3));
      request.robots = Team(robots, bs);
      request.mission.service_time_s = robots == 10 ? 2.0 : 0.0;
      CheckAllStrategies(grid, request, cache);
    }
  }
}

TEST(PlannerPropertyTest, ScatteredStartsAndReplanning) {
  const OccupancyGrid& grid = DefaultMap();
  FieldCache cache;
  const Point2 bs = DefaultBaseStation("centre").value();
  PlanRequest request;
  request.base_station = bs;
  request.goals = MakeGoals(RandomReachableGoals(grid, bs, testing::UnlessTsan(60, 30), 11));
  const std::vector<Point2> starts = RandomReachableGoals(grid, bs, 12, 12);
  for (size_t i = 0; i < starts.size(); ++i) request.robots.push_back({absl::StrCat("r", i), starts[i]});
  CheckAllStrategies(grid, request, cache);
}

// Under ThreadSanitizer the smallest map (room64) and one team: with all four
// maps and both teams this test alone took 796 s under TSan (load 10), with
// warehouse and room64 still 262 s.
TEST(PlannerPropertyTest, SharedMaps) {
  const std::string dir = testing::SharedMapsDir();
  for (const std::string relative : {"willow_garage/willow-2010-02-18-0.10.yaml", "uos_avz/avz.yaml",
                                     "nav2_warehouse/warehouse.yaml", "movingai/room-64-64-16.map"}) {
    if (testing::kUnderTsan && !relative.starts_with("movingai")) continue;
    SCOPED_TRACE(relative);
    ASSERT_OK_AND_ASSIGN(OccupancyMessage message, LoadMapFile(dir + "/" + relative));
    ASSERT_OK_AND_ASSIGN(OccupancyGrid grid, OccupancyGrid::Create(std::move(message)));
    const Point2 bs = NearestFreeToCentre(grid);
    FieldCache cache;
    for (int robots : {4, 15}) {
      if (testing::kUnderTsan && robots == 4) continue;
      PlanRequest request;
      request.base_station = bs;
      request.goals = MakeGoals(RandomReachableGoals(grid, bs, 40, 5));
      request.robots = Team(robots, bs);
      CheckAllStrategies(grid, request, cache);
    }
  }
}

TEST(PlannerTest, AnotherTreesTravelTableIsRefused) {
  const OccupancyGrid& grid = DefaultMap();
  FieldCache cache;
  const Point2 bs = DefaultBaseStation("centre").value();
  const auto tree_of = [&](int goals) {
    RelayTreeRequest request{bs, {}};
    const std::vector<Point2> positions = RandomReachableGoals(grid, bs, goals, 3);
    for (size_t i = 0; i < positions.size(); ++i) request.goals.push_back({absl::StrCat("g", i), positions[i]});
    return BuildRelayTree(grid, request, LineOfSightModel::Create(10.0).value(), cache).value();
  };
  const RelayTree tree = tree_of(100);
  ASSERT_OK_AND_ASSIGN(const TravelTable table, ComputeTravelTable(grid, tree_of(60), cache, 1));
  PlanRequest request;
  request.base_station = bs;
  for (int r = 0; r < 20; ++r) request.robots.push_back({absl::StrCat("r", r), request.base_station});
  request.strategy = Strategy::kC1RelayLevelLowestChains;
  ASSERT_OK_AND_ASSIGN(const ClusterCosts costs, ComputeClusterCosts(grid, tree, cache, 1));
  EXPECT_THAT(PlanFromTree(grid, tree, costs, request, cache, StopCondition(), &table),
              StatusIs(absl::StatusCode::kInvalidArgument, ::testing::HasSubstr("travel table")));
}

TEST(PlannerTest, ExpiredDeadlineIsReported) {
  const OccupancyGrid& grid = DefaultMap();
  FieldCache cache;
  const Point2 bs = DefaultBaseStation("centre").value();
  PlanRequest request;
  request.base_station = bs;
  request.goals = MakeGoals(RandomReachableGoals(grid, bs, 200, 1));
  request.robots = Team(20, bs);
  const StopCondition expired(StopCondition::Clock::now());
  EXPECT_THAT(PlanDeployment(grid, request, cache, expired),
              StatusIs(absl::StatusCode::kDeadlineExceeded, ::testing::_));
  bool cancel = true;
  const StopCondition cancelled(StopCondition::Clock::time_point::max(), [&] { return cancel; });
  EXPECT_THAT(PlanDeployment(grid, request, cache, cancelled), StatusIs(absl::StatusCode::kCancelled, ::testing::_));
}

// options.robots_used = M with N robots at the BS: the first M take part and
// the plan is the one of a team of M (the others stay at their start, idle).
TEST(PlannerTest, RobotsUsedPlansTheFirstRobotsOnly) {
  const OccupancyGrid& grid = DefaultMap();
  FieldCache cache;
  PipelineOptions options;
  options.tour_budget = std::chrono::seconds(30);
  const Point2 bs = DefaultBaseStation("centre").value();
  PlanRequest small;
  small.base_station = bs;
  small.goals = MakeGoals(RandomReachableGoals(grid, bs, 60, 2));
  small.robots = Team(10, bs);
  small.strategy = Strategy::kS1ClusterDistance;
  PlanRequest limited = small;
  limited.robots = Team(20, bs);
  limited.mission.robots_used = 10;
  for (const ExecutionMode mode : {ExecutionMode::kPaper, ExecutionMode::kPipelined}) {
    SCOPED_TRACE(ExecutionModeName(mode));
    small.mission.execution = mode;
    limited.mission.execution = mode;
    ASSERT_OK_AND_ASSIGN(const PlanResult a, PlanDeployment(grid, small, cache, StopCondition(), options));
    ASSERT_OK_AND_ASSIGN(const PlanResult b, PlanDeployment(grid, limited, cache, StopCondition(), options));
    EXPECT_EQ(b.plan.mission_time_s, a.plan.mission_time_s);
    ASSERT_EQ(b.plan.services.size(), a.plan.services.size());
    for (size_t i = 0; i < a.plan.services.size(); ++i) {
      EXPECT_EQ(b.plan.services[i].goal, a.plan.services[i].goal);
      EXPECT_EQ(b.plan.services[i].robot, a.plan.services[i].robot);
      EXPECT_EQ(b.plan.services[i].end_s, a.plan.services[i].end_s);
    }
    for (const Task& task : b.plan.tasks) EXPECT_LT(task.robot, 10);
    const LineOfSightModel model = LineOfSightModel::Create(limited.range_m).value();
    EXPECT_OK(ValidatePlan(grid, model, b.tree, limited.robots, limited.mission, b.plan));
  }
}

// A larger team is never worse under AUTO (pipeline.h): with N robots AUTO
// also plans the first M for M = 1, 2, 5, 10, 20, … below N, so with the
// same goals served AUTO(N) <= AUTO(M); when a smaller team's plan wins it is
// exactly AUTO(M)'s, the other robots idle at their start.
TEST(PlannerTest, LargerTeamIsNeverWorseUnderAuto) {
  const OccupancyGrid& grid = DefaultMap();
  FieldCache cache;
  PipelineOptions options;
  options.tour_budget = std::chrono::seconds(30);
  const LineOfSightModel model = LineOfSightModel::Create(10.0).value();
  int smaller_team_won = 0;
  for (const char* bs_name : {"centre", "extreme"}) {
    const Point2 bs = DefaultBaseStation(bs_name).value();
    std::map<int, PlanResult> autos;
    for (const int robots : {5, 10, 20}) {
      SCOPED_TRACE(absl::StrCat(bs_name, " robots=", robots));
      PlanRequest request;
      request.base_station = bs;
      request.goals = MakeGoals(RandomReachableGoals(grid, bs, testing::UnlessTsan(60, 30), 2));
      request.robots = Team(robots, bs);
      ASSERT_OK_AND_ASSIGN(PlanResult result, PlanDeployment(grid, request, cache, StopCondition(), options));
      ASSERT_OK(ValidatePlan(grid, model, result.tree, request.robots, request.mission, result.plan));
      EXPECT_EQ(result.runners_up.size(), 2 * AllStrategies().size() + 1);  // both modes, + LS in both, - the chosen
      if (result.robots_used > 0) {
        ++smaller_team_won;
        ASSERT_TRUE(autos.contains(result.robots_used));
        EXPECT_EQ(result.plan.mission_time_s, autos[result.robots_used].plan.mission_time_s);
        for (const Task& task : result.plan.tasks) EXPECT_LT(task.robot, result.robots_used);
      }
      autos[robots] = std::move(result);
    }
    for (const auto& [small, small_plan] : autos) {
      for (const auto& [large, large_plan] : autos) {
        if (large <= small) continue;
        SCOPED_TRACE(absl::StrCat(bs_name, " ", small, " vs ", large, " robots"));
        ExpectNotWorse(large_plan, small_plan);
      }
    }
  }
  std::printf("AUTO chose a smaller team in %d of 6 requests\n", smaller_team_won);
}

// A smaller team's own tree can be the better plan with the same goals: at
// the extreme BS with 100 goals (seed 1) 20 robots fit the paper's 11-robot
// cluster, while with 10 robots it is replaced by fewest-hop clusters, a
// cheaper tree serving the same goals. AUTO with 20 robots plans the first 10
// on that tree too and keeps it: exactly AUTO(10)'s plan, the other robots
// idle at their start. (Before, AUTO with 20 robots was 3974 s against 3785 s.)
TEST(PlannerTest, AutoKeepsASmallerTeamsOwnTreeWhenItIsBetter) {
  const OccupancyGrid& grid = DefaultMap();
  FieldCache cache;
  PipelineOptions options;
  options.tour_budget = std::chrono::seconds(30);
  PlanRequest request;
  request.base_station = DefaultBaseStation("extreme").value();
  request.goals = MakeGoals(RandomReachableGoals(grid, request.base_station, 100, 1));
  request.mission.execution = ExecutionMode::kPaper;
  request.robots = Team(10, request.base_station);
  ASSERT_OK_AND_ASSIGN(const PlanResult ten, PlanDeployment(grid, request, cache, StopCondition(), options));
  request.robots = Team(20, request.base_station);
  ASSERT_OK_AND_ASSIGN(const PlanResult twenty, PlanDeployment(grid, request, cache, StopCondition(), options));
  EXPECT_EQ(ten.robots_used, 0);
  EXPECT_FALSE(ten.removed_clusters.empty());
  EXPECT_EQ(twenty.robots_used, 10);
  EXPECT_EQ(twenty.removed_clusters, ten.removed_clusters);
  EXPECT_EQ(twenty.tree.clusters.size(), ten.tree.clusters.size());
  EXPECT_EQ(twenty.plan.services.size(), request.goals.size());
  EXPECT_EQ(twenty.plan.services.size(), ten.plan.services.size());
  EXPECT_EQ(twenty.plan.mission_time_s, ten.plan.mission_time_s);
  EXPECT_EQ(twenty.strategy, ten.strategy);
  for (const Task& task : twenty.plan.tasks) EXPECT_LT(task.robot, 10);
  // The runners-up are the whole team's: 17 strategies and LS, the winner's
  // pair (on the smaller tree) aside.
  EXPECT_EQ(twenty.runners_up.size(), AllStrategies().size());
  const LineOfSightModel model = LineOfSightModel::Create(request.range_m).value();
  EXPECT_OK(ValidatePlan(grid, model, twenty.tree, request.robots, request.mission, twenty.plan));
}

// AutoTeamSizes::kEvery: AUTO with N robots also plans every M < N on M's
// own tree, so it is never worse than AUTO with any smaller team (the most
// goals served, then the shortest), and never worse than the ladder's AUTO.
TEST(PlannerTest, EveryTeamSizeMakesALargerTeamNeverWorseThanAnySmallerOne) {
  const OccupancyGrid& grid = DefaultMap();
  FieldCache cache;
  PipelineOptions options;
  options.tour_budget = std::chrono::seconds(30);
  options.local_search_evaluations = 8;
  const LineOfSightModel model = LineOfSightModel::Create(10.0).value();
  PlanRequest request;
  request.base_station = DefaultBaseStation("extreme").value();
  request.goals = MakeGoals(RandomReachableGoals(grid, request.base_station, testing::UnlessTsan(30, 12), 3));
  request.auto_team_sizes = AutoTeamSizes::kEvery;
  const int largest = testing::UnlessTsan(7, 4);
  std::map<int, PlanResult> every;
  for (int robots = 1; robots <= largest; ++robots) {
    SCOPED_TRACE(absl::StrCat("robots=", robots));
    request.robots = Team(robots, request.base_station);
    ASSERT_OK_AND_ASSIGN(PlanResult result, PlanDeployment(grid, request, cache, StopCondition(), options));
    ASSERT_OK(ValidatePlan(grid, model, result.tree, request.robots, request.mission, result.plan));
    if (result.robots_used > 0) {
      ASSERT_TRUE(every.contains(result.robots_used));
      EXPECT_EQ(result.plan.mission_time_s, every[result.robots_used].plan.mission_time_s);
      EXPECT_EQ(result.plan.services.size(), every[result.robots_used].plan.services.size());
    }
    for (const auto& [smaller, small] : every) {
      SCOPED_TRACE(absl::StrCat("against ", smaller, " robots"));
      ExpectNotWorse(result, small);
    }
    PlanRequest ladder = request;
    ladder.auto_team_sizes = AutoTeamSizes::kLadder;
    ASSERT_OK_AND_ASSIGN(const PlanResult on_ladder, PlanDeployment(grid, ladder, cache, StopCondition(), options));
    ExpectNotWorse(result, on_ladder);
    every[robots] = std::move(result);
  }
  // More robots serve more goals here (the hop bound grows with the team).
  EXPECT_GT(every[largest].plan.services.size(), every[1].plan.services.size());
}

}  // namespace
}  // namespace relayplan
