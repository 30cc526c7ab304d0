#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/comm/line_of_sight_model.h"
#include "core/common/thread_pool.h"
#include "core/fmm/field_cache.h"
#include "core/grid/scenarios.h"
#include "core/grid/occupancy_grid.h"
#include "core/mission/executor.h"
#include "core/mission/lower_bound.h"
#include "core/mission/plan_validator.h"
#include "core/planner/planner.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/small_maps.h"
#include "tests/testing/status_matchers.h"

namespace relayplan {
namespace {

using ::relayplan::testing::At;
using ::relayplan::testing::Corridor;
using ::relayplan::testing::OpenField;
using ::relayplan::testing::StatusIs;
using ::relayplan::testing::Team;
using ::testing::_;
using ::testing::HasSubstr;

absl::StatusOr<PlanResult> PlanAndValidate(const OccupancyGrid& grid, PlanRequest request, FieldCache& cache) {
  auto result = PlanDeployment(grid, request, cache);
  if (result.ok()) {
    const LineOfSightModel model = LineOfSightModel::Create(request.range_m).value();
    EXPECT_OK(ValidatePlan(grid, model, result->tree, request.robots, request.mission, result->plan));
    EXPECT_LE(result->plan.lower_bound_s, result->plan.mission_time_s + 1e-9);
  }
  return result;
}

TEST(MissionTest, OneRobotOneGoalInBaseStationRange) {
  const OccupancyGrid grid = OpenField(10, 3);
  FieldCache cache;
  PlanRequest request;
  request.base_station = At(grid, 0, 1);
  request.goals = {{"g", At(grid, 4, 1)}};
  request.robots = Team(1, request.base_station);
  request.strategy = Strategy::kS1ClusterDistance;
  ASSERT_OK_AND_ASSIGN(PlanResult result, PlanAndValidate(grid, request, cache));
  ASSERT_EQ(result.plan.services.size(), 1u);
  EXPECT_DOUBLE_EQ(result.plan.mission_time_s, 4.0 / 0.2);
  EXPECT_TRUE(result.plan.services[0].chain.empty());
  EXPECT_DOUBLE_EQ(result.plan.total_distance_m, 4.0);
  // The nearest point of the goal's cell is 3.5 m from the start.
  EXPECT_DOUBLE_EQ(result.plan.lower_bound_s, 3.5 / 0.2);
}

TEST(MissionTest, CorridorNeedingTwoRelaysAndThreeRobots) {
  const OccupancyGrid grid = Corridor(30);
  FieldCache cache;
  PlanRequest request;
  request.base_station = At(grid, 0, 1);
  request.goals = {{"g", At(grid, 25, 1)}};
  request.robots = Team(3, request.base_station);
  request.strategy = Strategy::kS1ClusterDistance;
  ASSERT_OK_AND_ASSIGN(PlanResult result, PlanAndValidate(grid, request, cache));
  ASSERT_EQ(result.tree.clusters.size(), 1u);
  EXPECT_EQ(result.tree.clusters[0].relays_required(), 2);
  ASSERT_EQ(result.plan.services.size(), 1u);
  const Service& service = result.plan.services[0];
  // x_mc at 15 (10 m short of the goal), its one relay 10 m out from the BS:
  // relays reach x = 10 and x = 15 at 50 s and 75 s; the visitor reaches the
  // goal 25 m away at 125 s and serves at once.
  EXPECT_DOUBLE_EQ(service.start_s, 125.0);
  EXPECT_DOUBLE_EQ(result.plan.mission_time_s, 125.0);
  ASSERT_EQ(service.chain.size(), 2u);
  EXPECT_EQ(service.chain[0].position, At(grid, 10, 1));
  EXPECT_EQ(service.chain[1].position, At(grid, 15, 1));
  EXPECT_EQ(result.plan.relays_used, 2);  // robots that stood as relays
  EXPECT_EQ(result.plan.relay_posts_filled, 2);
  EXPECT_DOUBLE_EQ(result.plan.total_distance_m, 10.0 + 15.0 + 25.0);
}

TEST(MissionTest, RelaysComeFirstAndServicesLastTheServiceTime) {
  const OccupancyGrid grid = Corridor(30);
  FieldCache cache;
  PlanRequest request;
  request.base_station = At(grid, 0, 1);
  request.goals = {{"g", At(grid, 25, 1)}};
  // The robot near the goal is also the nearest to x_mc (15), so relay
  // priority sends it there (9 m, 45 s), one BS robot to x = 10 (50 s), and the
  // other BS robot visits the goal (25 m, 125 s).
  request.robots = Team(2, request.base_station);
  request.robots.push_back({"near", At(grid, 24, 1)});
  request.mission.service_time_s = 7.0;
  request.strategy = Strategy::kS1ClusterDistance;
  ASSERT_OK_AND_ASSIGN(PlanResult result, PlanAndValidate(grid, request, cache));
  ASSERT_EQ(result.plan.services.size(), 1u);
  const Service& service = result.plan.services[0];
  EXPECT_DOUBLE_EQ(service.start_s, 125.0);
  EXPECT_DOUBLE_EQ(service.end_s, 132.0);
  EXPECT_DOUBLE_EQ(result.plan.mission_time_s, 132.0);
  ASSERT_EQ(service.chain.size(), 2u);
  EXPECT_EQ(service.chain[1].robot, 2);
  EXPECT_NE(service.robot, 2);
  // Lower bound: the near robot is 0.5 m from the goal's cell; one service.
  EXPECT_DOUBLE_EQ(result.plan.lower_bound_s, 0.5 / 0.2 + 7.0);
}

TEST(MissionTest, TeamTooSmallForACluster) {
  const OccupancyGrid grid = Corridor(30);
  FieldCache cache;
  PlanRequest request;
  request.base_station = At(grid, 0, 1);
  request.goals = {{"far", At(grid, 25, 1)}, {"near", At(grid, 3, 1)}};
  request.robots = Team(2, request.base_station);
  request.strategy = Strategy::kC1RelayLevelLowestChains;
  ASSERT_OK_AND_ASSIGN(PlanResult result, PlanAndValidate(grid, request, cache));
  ASSERT_EQ(result.plan.unserved.size(), 1u);
  EXPECT_EQ(result.plan.unserved[0].goal, 0);
  EXPECT_EQ(result.plan.unserved[0].reason, UnservedReason::kTeamTooSmall);
  ASSERT_EQ(result.plan.services.size(), 1u);
  EXPECT_DOUBLE_EQ(result.plan.mission_time_s, 3.0 / 0.2);
}

TEST(MissionTest, MostChainsOpensTwoClustersAtOnce) {
  // BS in the middle of a 61 m corridor; goals 25 m to either side.
  const OccupancyGrid grid = Corridor(61);
  FieldCache cache;
  PlanRequest request;
  request.base_station = At(grid, 30, 1);
  request.goals = {{"west", At(grid, 5, 1)}, {"east", At(grid, 55, 1)}};
  request.robots = Team(6, request.base_station);
  request.strategy = Strategy::kC2RelayLevelMostChains;
  ASSERT_OK_AND_ASSIGN(PlanResult result, PlanAndValidate(grid, request, cache));
  ASSERT_EQ(result.tree.clusters.size(), 2u);
  ASSERT_EQ(result.plan.services.size(), 2u);
  EXPECT_DOUBLE_EQ(result.plan.services[0].start_s, 125.0);
  EXPECT_DOUBLE_EQ(result.plan.services[1].start_s, 125.0);
  EXPECT_DOUBLE_EQ(result.plan.mission_time_s, 125.0);
  EXPECT_EQ(result.plan.relays_used, 4);
  EXPECT_EQ(result.plan.relay_posts_filled, 4);

  // Sequentially in PAPER mode the second cluster waits for the first: the
  // three robots left idle at the BS leave only when the first is done.
  request.strategy = Strategy::kS1ClusterDistance;
  request.mission.execution = ExecutionMode::kPaper;
  ASSERT_OK_AND_ASSIGN(PlanResult sequential, PlanAndValidate(grid, request, cache));
  EXPECT_DOUBLE_EQ(sequential.plan.mission_time_s, 250.0);
  // PIPELINED: the same assignments without the barrier; they leave at once.
  request.mission.execution = ExecutionMode::kPipelined;
  ASSERT_OK_AND_ASSIGN(PlanResult pipelined, PlanAndValidate(grid, request, cache));
  EXPECT_DOUBLE_EQ(pipelined.plan.mission_time_s, 125.0);

  // relays_used counts robots, relay_posts_filled posts: three robots serve
  // the two clusters in turn (PAPER), each needing two relays. The two robots
  // that stood for the first cluster stand for the second too; the third
  // visits both goals: four posts filled by two robots.
  request.robots = Team(3, request.base_station);
  request.mission.execution = ExecutionMode::kPaper;
  ASSERT_OK_AND_ASSIGN(PlanResult three, PlanAndValidate(grid, request, cache));
  ASSERT_EQ(three.plan.services.size(), 2u);
  EXPECT_EQ(three.plan.services[0].robot, three.plan.services[1].robot);
  int holding = 0;
  for (int r = 0; r < 3; ++r) {
    holding += std::any_of(three.plan.tasks.begin(), three.plan.tasks.end(),
                           [&](const Task& t) { return t.robot == r && t.kind == TaskKind::kHold; });
  }
  EXPECT_EQ(holding, 2);
  EXPECT_EQ(three.plan.relays_used, 2);
  EXPECT_EQ(three.plan.relay_posts_filled, 4);
}

// The same plan whether PIPELINED's two simulations run one after the other
// on one Travel or side by side on a pool (each on its own Travel), to the
// bit: graph, time stamps, paths, services, bound.
void ExpectSamePlan(const Plan& a, const Plan& b) {
  EXPECT_EQ(a.mission_time_s, b.mission_time_s);
  EXPECT_EQ(a.lower_bound_s, b.lower_bound_s);
  EXPECT_EQ(a.relays_used, b.relays_used);
  EXPECT_EQ(a.total_distance_m, b.total_distance_m);
  EXPECT_EQ(a.execution, b.execution);
  ASSERT_EQ(a.tasks.size(), b.tasks.size());
  for (size_t i = 0; i < a.tasks.size(); ++i) {
    const Task& x = a.tasks[i];
    const Task& y = b.tasks[i];
    EXPECT_TRUE(x.robot == y.robot && x.kind == y.kind && x.start_s == y.start_s && x.end_s == y.end_s &&
                x.depends_on == y.depends_on && x.path == y.path && x.position == y.position && x.goal == y.goal)
        << "task " << i;
  }
  ASSERT_EQ(a.services.size(), b.services.size());
  for (size_t i = 0; i < a.services.size(); ++i) {
    EXPECT_TRUE(a.services[i].goal == b.services[i].goal && a.services[i].task == b.services[i].task &&
                a.services[i].start_s == b.services[i].start_s && a.services[i].end_s == b.services[i].end_s)
        << "service " << i;
  }
}

TEST(MissionTest, SimulationsSideBySideGiveTheSamePlan) {
  const OccupancyGrid& grid = DefaultMap();
  FieldCache cache;
  PlanRequest request;
  request.base_station = DefaultBaseStation("centre").value();
  const std::vector<Point2> goals = RandomReachableGoals(grid, request.base_station, 80, 3);
  for (size_t i = 0; i < goals.size(); ++i) request.goals.push_back({absl::StrCat("g", i), goals[i]});
  request.robots = Team(12, request.base_station);
  ThreadPool pool(1);
  for (const Strategy strategy : {Strategy::kS1ClusterDistance, Strategy::kC1RelayLevelLowestChains}) {
    request.strategy = strategy;
    ASSERT_OK_AND_ASSIGN(PlanResult result, PlanAndValidate(grid, request, cache));
    const auto execute = [&](ThreadPool* helpers) {
      return ExecuteMission(grid, result.tree, request.robots, result.order, result.costs.distance, request.mission,
                            cache, StopCondition(), nullptr, helpers);
    };
    ASSERT_OK_AND_ASSIGN(const Plan alone, execute(nullptr));
    ASSERT_OK_AND_ASSIGN(const Plan side_by_side, execute(&pool));
    ExpectSamePlan(alone, side_by_side);
    ExpectSamePlan(alone, result.plan);
    ASSERT_OK_AND_ASSIGN(const MissionPlans both_alone,
                         ExecuteMissionBothModes(grid, result.tree, request.robots, result.order,
                                                 result.costs.distance, request.mission, cache));
    ASSERT_OK_AND_ASSIGN(const MissionPlans both_pool,
                         ExecuteMissionBothModes(grid, result.tree, request.robots, result.order,
                                                 result.costs.distance, request.mission, cache, StopCondition(),
                                                 nullptr, &pool));
    ExpectSamePlan(*both_alone.pipelined, *both_pool.pipelined);
    ExpectSamePlan(*both_alone.paper, *both_pool.paper);
    ExpectSamePlan(*both_alone.pipelined, alone);
    EXPECT_EQ(both_alone.paper->lower_bound_s, alone.lower_bound_s);
  }
}

// When the goals' complete fields would take more than 16 x the caller's
// cache bound, the simulations march in a cache of their own (a quarter of
// that bound, at most 128 MiB; here 1 MiB, so fields are evicted and marched
// again): the caller's gets none of their fields, and the plan is the same
// to the bit as with a cache that keeps every field.
TEST(MissionTest, OwnFieldCacheOnLargeMapsGivesTheSamePlan) {
  const OccupancyGrid& grid = DefaultMap();
  PlanRequest request;
  request.base_station = DefaultBaseStation("centre").value();
  const std::vector<Point2> goals = RandomReachableGoals(grid, request.base_station, 300, 5);
  for (size_t i = 0; i < goals.size(); ++i) request.goals.push_back({absl::StrCat("g", i), goals[i]});
  request.robots = Team(20, request.base_station);
  request.strategy = Strategy::kC1RelayLevelLowestChains;
  FieldCache roomy(FieldCacheOptions{int64_t{8} << 30});
  ASSERT_OK_AND_ASSIGN(PlanResult result, PlanAndValidate(grid, request, roomy));
  // 300 fields of (229 + 2) x (328 + 2) floats are ~87 MiB: more than 16 x
  // 4 MiB.
  FieldCache tight(FieldCacheOptions{int64_t{4} << 20});
  ThreadPool pool(1);
  for (ThreadPool* helpers : {static_cast<ThreadPool*>(nullptr), &pool}) {
    const int64_t roomy_misses = roomy.stats().misses;
    ASSERT_OK_AND_ASSIGN(const Plan kept, ExecuteMission(grid, result.tree, request.robots, result.order,
                                                         result.costs.distance, request.mission, roomy,
                                                         StopCondition(), nullptr, helpers));
    ASSERT_OK_AND_ASSIGN(const Plan own, ExecuteMission(grid, result.tree, request.robots, result.order,
                                                        result.costs.distance, request.mission, tight,
                                                        StopCondition(), nullptr, helpers));
    // No field at all: the travel table ExecuteMission builds (it gets none)
    // marches privately too, its anchors' fields being above half the bound.
    EXPECT_EQ(tight.stats().misses, 0);
    EXPECT_EQ(roomy.stats().misses, roomy_misses);  // warm: every field it needs is kept
    ExpectSamePlan(kept, own);
    ExpectSamePlan(result.plan, own);
  }
}

TEST(MissionTest, RobotsThatCannotReachTheBaseStationStayIdle) {
  OccupancyMessage message;
  message.width = 10;
  message.height = 3;
  message.resolution = 1.0;
  message.data.assign(30, 0);
  for (int y = 0; y < 3; ++y) message.data[y * 10 + 6] = 100;  // a wall at x = 6
  const OccupancyGrid grid = OccupancyGrid::Create(message).value();
  FieldCache cache;
  PlanRequest request;
  request.base_station = At(grid, 0, 1);
  request.goals = {{"g", At(grid, 3, 1)}};
  request.robots = {{"cut_off", At(grid, 8, 1)}, {"ok", At(grid, 1, 1)}};
  request.strategy = Strategy::kS2RequiredRelays;
  ASSERT_OK_AND_ASSIGN(PlanResult result, PlanAndValidate(grid, request, cache));
  EXPECT_FALSE(result.plan.robots[0].reaches_base_station);
  EXPECT_TRUE(result.plan.robots[0].segments.empty());
  ASSERT_EQ(result.plan.services.size(), 1u);
  EXPECT_EQ(result.plan.services[0].robot, 1);
  EXPECT_DOUBLE_EQ(result.plan.mission_time_s, 10.0);
}

TEST(MissionTest, RefusesBadInputNamingTheField) {
  const OccupancyGrid grid = Corridor(10);
  FieldCache cache;
  PlanRequest request;
  request.base_station = At(grid, 0, 1);
  request.goals = {{"g", At(grid, 4, 1)}};
  request.robots = Team(1, request.base_station);
  request.strategy = Strategy::kS1ClusterDistance;
  PlanRequest bad = request;
  bad.robots.clear();
  EXPECT_THAT(PlanDeployment(grid, bad, cache), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("robots")));
  bad = request;
  bad.mission.speed_mps = 0.0;
  EXPECT_THAT(PlanDeployment(grid, bad, cache), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("speed_mps")));
  bad = request;
  bad.mission.speed_mps = -1.0;
  EXPECT_THAT(PlanDeployment(grid, bad, cache), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("speed_mps")));
  // A robot outside the map or on a blocked cell is excluded, not bad input
  // (tests/unit/planner/pipeline_test.cc); not finite is bad input.
  bad = request;
  bad.robots[0].start = Point2{std::nan(""), 1.0};
  EXPECT_THAT(PlanDeployment(grid, bad, cache),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("robots[0].start: coordinates must be finite")));
  bad = request;
  bad.robots.push_back(bad.robots[0]);
  EXPECT_THAT(PlanDeployment(grid, bad, cache), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("robots[1].id")));

  // An order made for another map.
  ASSERT_OK_AND_ASSIGN(PlanResult result, PlanDeployment(grid, request, cache));
  ClusterOrder other = result.order;
  other.map_digest = "ff";
  EXPECT_THAT(ExecuteMission(grid, result.tree, request.robots, other, result.costs.distance, request.mission, cache),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("another map")));
  RelayTree other_tree = result.tree;
  other_tree.map_digest = "ff";
  EXPECT_THAT(ExecuteMission(grid, other_tree, request.robots, result.order, result.costs.distance, request.mission,
                             cache),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("tree")));
}

// Three robots' S1 plan for goals at the cells (x, 1) of `grid` (a
// corridor), the BS at (0, 1).
PlanRequest CorridorRequest(const OccupancyGrid& grid, const std::vector<int>& goal_x) {
  PlanRequest request;
  request.base_station = At(grid, 0, 1);
  for (const int x : goal_x) request.goals.push_back({absl::StrCat("g", x), At(grid, x, 1)});
  request.robots = Team(3, request.base_station);
  request.strategy = Strategy::kS1ClusterDistance;
  return request;
}

TEST(PlanValidatorTest, RejectsBrokenPlans) {
  const OccupancyGrid grid = Corridor(30);
  FieldCache cache;
  const PlanRequest request = CorridorRequest(grid, {25});
  ASSERT_OK_AND_ASSIGN(PlanResult result, PlanDeployment(grid, request, cache));
  const LineOfSightModel model = LineOfSightModel::Create(10.0).value();
  ASSERT_OK(ValidatePlan(grid, model, result.tree, request.robots, request.mission, result.plan));

  Plan early = result.plan;
  early.services[0].start_s -= 10.0;
  EXPECT_THAT(ValidatePlan(grid, model, result.tree, request.robots, request.mission, early),
              StatusIs(absl::StatusCode::kFailedPrecondition, _));
  Plan fast = result.plan;
  for (RobotPlan& robot : fast.robots)
    for (Segment& s : robot.segments)
      if (s.is_leg) s.end_s = s.start_s + 1.0;
  EXPECT_THAT(ValidatePlan(grid, model, result.tree, request.robots, request.mission, fast),
              StatusIs(absl::StatusCode::kFailedPrecondition, _));
  Plan short_chain = result.plan;
  short_chain.services[0].chain.erase(short_chain.services[0].chain.begin());
  EXPECT_THAT(ValidatePlan(grid, model, result.tree, request.robots, request.mission, short_chain),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("linked")));
  Plan lost = result.plan;
  lost.services.clear();
  EXPECT_THAT(ValidatePlan(grid, model, result.tree, request.robots, request.mission, lost),
              StatusIs(absl::StatusCode::kFailedPrecondition, _));
}

// Checked on a worker too, a plan gets the same verdict, and a plan broken
// in several places reports the first violation of the one-thread order
// (robot by robot, then the task graph, then the services), word for word.
TEST(PlanValidatorTest, AWorkerGivesTheSameFirstViolation) {
  const OccupancyGrid grid = Corridor(30);
  FieldCache cache;
  const PlanRequest request = CorridorRequest(grid, {25, 14});
  ASSERT_OK_AND_ASSIGN(PlanResult result, PlanDeployment(grid, request, cache));
  const LineOfSightModel model = LineOfSightModel::Create(10.0).value();
  ASSERT_GE(result.plan.services.size(), 2u);
  ASSERT_FALSE(result.plan.robots[2].segments.empty());

  std::vector<std::pair<std::string, Plan>> plans = {{"valid", result.plan}};
  Plan late_service = result.plan;  // the services' check alone fails
  late_service.mission_time_s += 5.0;
  plans.emplace_back("mission time", late_service);
  Plan renamed = late_service;  // and robot 1 before it
  renamed.robots[1].id = "someone else";
  plans.emplace_back("renamed robot", renamed);
  Plan pointless = late_service;  // robot 2's schedule: a segment without a point
  pointless.robots[2].segments.front().path.clear();
  plans.emplace_back("segment without a point", pointless);
  Plan renamed_pointless = pointless;  // robot 1 before robot 2
  renamed_pointless.robots[1].id = "someone else";
  plans.emplace_back("renamed robot and a segment without a point", renamed_pointless);
  Plan unordered = result.plan;  // the task graph before the services
  unordered.tasks.front().id = 7;
  unordered.mission_time_s += 5.0;
  plans.emplace_back("task id", unordered);
  Plan renamed_unordered = unordered;  // robot 1 before the task graph
  renamed_unordered.robots[1].id = "someone else";
  plans.emplace_back("renamed robot and a task id", renamed_unordered);

  ThreadPool pool(1);
  const std::vector<std::string> expected = {"",
                                             "mission_time_s is",
                                             "has another id or start than requested",
                                             "segment 0 has no points",
                                             "has another id or start than requested",
                                             "task 0 has id 7",
                                             "has another id or start than requested"};
  for (size_t p = 0; p < plans.size(); ++p) {
    SCOPED_TRACE(plans[p].first);
    const absl::Status alone =
        ValidatePlan(grid, model, result.tree, request.robots, request.mission, plans[p].second);
    const absl::Status helped = ValidatePlan(grid, model, result.tree, request.robots, request.mission,
                                             plans[p].second, PlanValidationOptions(), &pool);
    EXPECT_EQ(helped, alone);
    if (expected[p].empty()) {
      EXPECT_OK(helped);
    } else {
      EXPECT_THAT(helped, StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr(expected[p])));
    }
  }
}

TEST(PlanValidatorTest, LargeTimesAreComparedWithARelativeTolerance) {
  // Services of 1e12 s: the times' rounding is far above 1 µs (issue 15,
  // fault 1); the planner's plan must still validate, and a service short by
  // more than the relative tolerance must not.
  const OccupancyGrid grid = Corridor(30);
  FieldCache cache;
  PlanRequest request;
  request.base_station = At(grid, 0, 1);
  request.goals = {{"a", At(grid, 5, 1)}, {"b", At(grid, 12, 1)}, {"c", At(grid, 20, 1)}, {"d", At(grid, 8, 1)}};
  request.robots = Team(2, request.base_station);
  request.mission.service_time_s = 1e12;
  request.mission.speed_mps = 0.37;
  request.strategy = Strategy::kS1ClusterDistance;
  ASSERT_OK_AND_ASSIGN(PlanResult result, PlanAndValidate(grid, request, cache));
  ASSERT_EQ(result.plan.services.size(), 4u);
  EXPECT_GE(result.plan.mission_time_s, 1e12);
  const LineOfSightModel model = LineOfSightModel::Create(request.range_m).value();
  Plan shortened = result.plan;
  shortened.services[0].end_s -= 1e-6 * request.mission.service_time_s;
  EXPECT_THAT(ValidatePlan(grid, model, result.tree, request.robots, request.mission, shortened),
              StatusIs(absl::StatusCode::kFailedPrecondition, _));
}

}  // namespace
}  // namespace relayplan
