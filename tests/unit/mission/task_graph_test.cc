// Task graphs (DESIGN.md "Plans are task graphs", "Execution modes"): exact
// graphs on hand-made corridors, the validator's graph checks, the
// earliest-start schedule, the delay simulator, and properties on the shared
// maps in both modes.
#include "core/mission/task_graph.h"

#include <algorithm>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/comm/line_of_sight_model.h"
#include "core/fmm/field_cache.h"
#include "core/grid/map_loader.h"
#include "core/grid/occupancy_grid.h"
#include "core/grid/scenarios.h"
#include "core/mission/delay_simulator.h"
#include "core/mission/plan_validator.h"
#include "core/planner/planner.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/paths.h"
#include "tests/testing/sanitizers.h"
#include "tests/testing/small_maps.h"
#include "tests/testing/status_matchers.h"

namespace relayplan {
namespace {

using ::relayplan::testing::At;
using ::relayplan::testing::Corridor;
using ::relayplan::testing::StatusIs;
using ::relayplan::testing::Team;
using ::relayplan::testing::Tee;
using ::testing::_;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

// Tour budgets the solvers never reach: they stop on their effort limits, so
// runs compare deterministically.
PipelineOptions LongTours() {
  PipelineOptions options;
  options.tour_budget = std::chrono::seconds(30);
  return options;
}

PlanResult PlanIn(const OccupancyGrid& grid, PlanRequest request, ExecutionMode mode, FieldCache& cache) {
  request.mission.execution = mode;
  auto result = PlanDeployment(grid, request, cache, StopCondition(), LongTours());
  EXPECT_OK(result.status());
  if (!result.ok()) return PlanResult{};
  const LineOfSightModel model = LineOfSightModel::Create(request.range_m).value();
  EXPECT_OK(ValidatePlan(grid, model, result->tree, request.robots, request.mission, result->plan));
  EXPECT_EQ(result->plan.execution, mode);
  return *std::move(result);
}

std::vector<const Task*> TasksOf(const Plan& plan, int robot) {
  std::vector<const Task*> tasks;
  for (const Task& task : plan.tasks)
    if (task.robot == robot) tasks.push_back(&task);
  return tasks;
}

TEST(TaskGraphTest, CorridorWithTwoRelaysHasTheExactGraph) {
  const OccupancyGrid grid = Corridor(30);
  FieldCache cache;
  PlanRequest request;
  request.base_station = At(grid, 0, 1);
  request.goals = {{"g", At(grid, 25, 1)}};
  request.robots = Team(3, request.base_station);
  request.strategy = Strategy::kS1ClusterDistance;
  for (ExecutionMode mode : {ExecutionMode::kPaper, ExecutionMode::kPipelined}) {
    SCOPED_TRACE(ExecutionModeName(mode));
    const PlanResult result = PlanIn(grid, request, mode, cache);
    const std::vector<Task>& tasks = result.plan.tasks;
    ASSERT_EQ(tasks.size(), 6u);
    // Dispatch at 0: GOs to the chain (x = 10, placed outward from the BS),
    // x_mc (x = 15), the goal.
    const int to5 = tasks[0].position == At(grid, 10, 1) ? 0 : 1;
    const int to15 = 1 - to5;
    EXPECT_EQ(tasks[to5].kind, TaskKind::kGo);
    EXPECT_EQ(tasks[to5].position, At(grid, 10, 1));
    EXPECT_DOUBLE_EQ(tasks[to5].end_s, 50.0);
    EXPECT_EQ(tasks[to15].kind, TaskKind::kGo);
    EXPECT_EQ(tasks[to15].position, At(grid, 15, 1));
    EXPECT_DOUBLE_EQ(tasks[to15].end_s, 75.0);
    EXPECT_EQ(tasks[2].kind, TaskKind::kGo);
    EXPECT_EQ(tasks[2].role, RobotRole::kPrimary);
    EXPECT_DOUBLE_EQ(tasks[2].end_s, 125.0);
    // Arrivals: HOLD at 10 (50 s), HOLD at 15 (75 s), SERVE (125 s).
    EXPECT_EQ(tasks[3].kind, TaskKind::kHold);
    EXPECT_EQ(tasks[3].robot, tasks[to5].robot);
    EXPECT_DOUBLE_EQ(tasks[3].start_s, 50.0);
    EXPECT_DOUBLE_EQ(tasks[3].end_s, 125.0);
    EXPECT_THAT(tasks[3].depends_on, ElementsAre(5));
    EXPECT_EQ(tasks[4].kind, TaskKind::kHold);
    EXPECT_DOUBLE_EQ(tasks[4].start_s, 75.0);
    EXPECT_THAT(tasks[4].depends_on, ElementsAre(5));
    EXPECT_EQ(tasks[5].kind, TaskKind::kServe);
    EXPECT_EQ(tasks[5].goal, 0);
    EXPECT_EQ(tasks[5].robot, tasks[2].robot);
    EXPECT_DOUBLE_EQ(tasks[5].start_s, 125.0);
    EXPECT_DOUBLE_EQ(tasks[5].end_s, 125.0);
    EXPECT_THAT(tasks[5].depends_on, ElementsAre(0, 1, 2));
    ASSERT_EQ(result.plan.services.size(), 1u);
    EXPECT_EQ(result.plan.services[0].task, 5);
    EXPECT_DOUBLE_EQ(result.plan.mission_time_s, 125.0);
  }
}

// Two clusters down the two arms of the T share the trunk posts (x = 10, 20,
// 30 on row 20). South (two goals, x_mc (30, 10)) goes first; north (one goal,
// x_mc (30, 32), posts also at (30, 22)) second.
PlanRequest TeeRequest(const OccupancyGrid& grid) {
  PlanRequest request;
  request.base_station = At(grid, 0, 20);
  request.goals = {{"south_far", At(grid, 30, 0)}, {"south_near", At(grid, 30, 19)}, {"north", At(grid, 30, 42)}};
  request.robots = Team(6, request.base_station);
  request.strategy = Strategy::kS1ClusterDistance;
  return request;
}

TEST(TaskGraphTest, TrunkRelaysStayForTheNextCluster) {
  const OccupancyGrid grid = Tee();
  FieldCache cache;
  const PlanRequest request = TeeRequest(grid);
  const PlanResult paper = PlanIn(grid, request, ExecutionMode::kPaper, cache);
  const PlanResult pipelined = PlanIn(grid, request, ExecutionMode::kPipelined, cache);
  ASSERT_EQ(pipelined.tree.clusters.size(), 2u);
  ASSERT_EQ(pipelined.plan.services.size(), 3u);
  // The relay assignment at 250 s (south done) sends the robot on post
  // (20, 20) to the north goal (32 m, 410 s); the other robots fill the posts
  // at the least total distance.
  EXPECT_DOUBLE_EQ(paper.plan.mission_time_s, 410.0);
  EXPECT_DOUBLE_EQ(pipelined.plan.mission_time_s, 410.0);
  // The first trunk post is held by one robot, with one GO and one HOLD
  // (PAPER's two HOLDs merged), for every service of both clusters.
  for (int x : {10}) {
    SCOPED_TRACE(absl::StrCat("post x=", x));
    const Point2 post = At(grid, x, 20);
    int robot = -1;
    for (const Service& service : pipelined.plan.services) {
      const auto link = std::find_if(service.chain.begin(), service.chain.end(),
                                     [&](const ChainLink& l) { return l.position == post; });
      ASSERT_NE(link, service.chain.end());
      if (robot < 0) robot = link->robot;
      EXPECT_EQ(link->robot, robot);
    }
    const std::vector<const Task*> tasks = TasksOf(pipelined.plan, robot);
    ASSERT_EQ(tasks.size(), 2u);
    EXPECT_EQ(tasks[0]->kind, TaskKind::kGo);
    EXPECT_EQ(tasks[1]->kind, TaskKind::kHold);
    EXPECT_EQ(tasks[1]->position, post);
    std::vector<int> serves;
    for (const Service& service : pipelined.plan.services) serves.push_back(service.task);
    std::sort(serves.begin(), serves.end());
    EXPECT_EQ(tasks[1]->depends_on, serves);
    EXPECT_DOUBLE_EQ(tasks[1]->start_s, x / 0.2);
  }
}

TEST(TaskGraphTest, VisitorReleasedEarlyReachesTheNextClusterBeforeTheFirstIsDone) {
  const OccupancyGrid grid = Tee();
  FieldCache cache;
  const PlanRequest request = TeeRequest(grid);
  const PlanResult paper = PlanIn(grid, request, ExecutionMode::kPaper, cache);
  const PlanResult pipelined = PlanIn(grid, request, ExecutionMode::kPipelined, cache);
  // The near south goal is served at 200 s (x_mc ready), the far one at 250 s.
  const auto service_of = [](const Plan& plan, int goal) {
    return *std::find_if(plan.services.begin(), plan.services.end(), [&](const Service& s) { return s.goal == goal; });
  };
  for (const Plan* plan : {&paper.plan, &pipelined.plan}) {
    EXPECT_DOUBLE_EQ(service_of(*plan, 1).start_s, 200.0);
    EXPECT_DOUBLE_EQ(service_of(*plan, 0).start_s, 250.0);
  }
  // The near goal's visitor: its next task is a GO towards the north
  // cluster. PAPER sends it when the south cluster is done (250 s);
  // PIPELINED at once.
  const auto next_go = [](const Plan& plan, const Service& service) -> const Task* {
    for (const Task& task : plan.tasks)
      if (task.robot == service.robot && task.id > service.task && task.kind == TaskKind::kGo) return &task;
    return nullptr;
  };
  const Task* paper_go = next_go(paper.plan, service_of(paper.plan, 1));
  const Task* pipelined_go = next_go(pipelined.plan, service_of(pipelined.plan, 1));
  ASSERT_NE(paper_go, nullptr);
  ASSERT_NE(pipelined_go, nullptr);
  EXPECT_DOUBLE_EQ(paper_go->start_s, 250.0);
  EXPECT_DOUBLE_EQ(pipelined_go->start_s, 200.0);
  // With chains outward from the BS its post is farther than its 50 s head
  // start: it arrives 50 s earlier than in PAPER (not before 250 s).
  EXPECT_DOUBLE_EQ(pipelined_go->end_s, paper_go->end_s - 50.0);
  EXPECT_EQ(pipelined_go->cluster, service_of(pipelined.plan, 2).cluster);
}

TEST(TaskGraphTest, DelaysBreakTheTimeStampsOfTheTeeButNotItsGraph) {
  const OccupancyGrid grid = Tee();
  FieldCache cache;
  const PlanRequest request = TeeRequest(grid);
  const LineOfSightModel model = LineOfSightModel::Create(request.range_m).value();
  for (ExecutionMode mode : {ExecutionMode::kPaper, ExecutionMode::kPipelined}) {
    SCOPED_TRACE(ExecutionModeName(mode));
    const PlanResult result = PlanIn(grid, request, mode, cache);
    int broken_by_timestamps = 0;
    for (uint64_t seed = 1; seed <= 20; ++seed) {
      DelayOptions delay;
      delay.seed = seed;
      ASSERT_OK_AND_ASSIGN(const DelayOutcome outcome, SimulateDelays(grid, model, result.tree, request.robots,
                                                                      request.mission, result.plan, delay));
      EXPECT_EQ(outcome.broken_by_graph, 0);
      EXPECT_OK(outcome.graph_validation);
      EXPECT_GE(outcome.graph_mission_s, result.plan.mission_time_s);
      broken_by_timestamps += outcome.broken_by_timestamps;
    }
    // A relay leaving the south x_mc at its nominal time strands a late visitor.
    EXPECT_GT(broken_by_timestamps, 0);
  }
}

TEST(TaskGraphTest, EarliestStartScheduleAndCycles) {
  // Robot 0: GO (10 s) then HOLD until robot 1's SERVE ends; robot 1: GO
  // (4 s), SERVE (2 s) after robot 0's GO.
  std::vector<Task> tasks(4);
  const int robot[4] = {0, 1, 1, 0};
  const TaskKind kind[4] = {TaskKind::kGo, TaskKind::kGo, TaskKind::kServe, TaskKind::kHold};
  for (int i = 0; i < 4; ++i) {
    tasks[i].id = i;
    tasks[i].robot = robot[i];
    tasks[i].kind = kind[i];
  }
  tasks[2].depends_on = {0, 1};
  tasks[3].depends_on = {2};
  ASSERT_OK_AND_ASSIGN(const std::vector<TaskTimes> times, EarliestStartSchedule(tasks, 2, {10.0, 4.0, 2.0, 0.0}));
  EXPECT_DOUBLE_EQ(times[0].end_s, 10.0);
  EXPECT_DOUBLE_EQ(times[1].end_s, 4.0);
  EXPECT_DOUBLE_EQ(times[2].start_s, 10.0);
  EXPECT_DOUBLE_EQ(times[2].end_s, 12.0);
  EXPECT_DOUBLE_EQ(times[3].start_s, 10.0);
  EXPECT_DOUBLE_EQ(times[3].end_s, 12.0);
  tasks[0].depends_on = {3};
  EXPECT_THAT(EarliestStartSchedule(tasks, 2, {10.0, 4.0, 2.0, 0.0}),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("cycle")));
  tasks[0].depends_on = {7};
  EXPECT_THAT(EarliestStartSchedule(tasks, 2, {10.0, 4.0, 2.0, 0.0}),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("no other task")));
}

class TaskGraphValidatorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    request_.base_station = At(grid_, 0, 1);
    request_.goals = {{"g", At(grid_, 25, 1)}};
    request_.robots = Team(3, request_.base_station);
    request_.strategy = Strategy::kS1ClusterDistance;
    result_ = PlanIn(grid_, request_, ExecutionMode::kPipelined, cache_);
  }
  absl::Status Validate(const Plan& plan) {
    return ValidatePlan(grid_, model_, result_.tree, request_.robots, request_.mission, plan);
  }
  const OccupancyGrid grid_ = Corridor(30);
  const LineOfSightModel model_ = LineOfSightModel::Create(10.0).value();
  FieldCache cache_;
  PlanRequest request_;
  PlanResult result_;
};

TEST_F(TaskGraphValidatorTest, RejectsBrokenGraphs) {
  ASSERT_OK(Validate(result_.plan));
  Plan no_chain_dependency = result_.plan;
  no_chain_dependency.tasks[5].depends_on = {2};
  EXPECT_THAT(Validate(no_chain_dependency),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("arrival at its post")));
  Plan hold_leaves = result_.plan;
  hold_leaves.tasks[4].depends_on.clear();
  EXPECT_THAT(Validate(hold_leaves), StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("nominal end")));
  hold_leaves.tasks[4].end_s = hold_leaves.tasks[4].start_s;
  EXPECT_THAT(Validate(hold_leaves), StatusIs(absl::StatusCode::kFailedPrecondition, _));
  Plan late = result_.plan;
  late.tasks[5].start_s += 1.0;
  late.tasks[5].end_s += 1.0;
  EXPECT_THAT(Validate(late), StatusIs(absl::StatusCode::kFailedPrecondition, _));
  Plan cycle = result_.plan;
  cycle.tasks[0].depends_on = {5};
  EXPECT_THAT(Validate(cycle), StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("cycle")));
  Plan orphan = result_.plan;
  orphan.services[0].task = 3;
  EXPECT_THAT(Validate(orphan), StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("SERVE")));
  Plan moved = result_.plan;
  moved.tasks[3].position = At(grid_, 6, 1);
  EXPECT_THAT(Validate(moved), StatusIs(absl::StatusCode::kFailedPrecondition, _));
}

TEST_F(TaskGraphValidatorTest, DelaysBreakTheTimeStampsButNotTheGraph) {
  DelayOptions delay;
  delay.delay = 0.5;
  delay.seed = 3;
  ASSERT_OK_AND_ASSIGN(const DelayOutcome outcome, SimulateDelays(grid_, model_, result_.tree, request_.robots,
                                                                  request_.mission, result_.plan, delay));
  EXPECT_EQ(outcome.services, 1);
  EXPECT_EQ(outcome.broken_by_graph, 0);
  EXPECT_OK(outcome.graph_validation);
  // The relays have nothing to do after their HOLD, so they stay even when
  // the time stamps say they may leave: nothing breaks either way here.
  EXPECT_EQ(outcome.broken_by_timestamps, 0);
  EXPECT_GT(outcome.graph_mission_s, 125.0);
  EXPECT_LE(outcome.graph_mission_s, 125.0 * 1.5 + 1e-9);
  // No delay: both executions are the nominal plan.
  delay.delay = 0.0;
  ASSERT_OK_AND_ASSIGN(const DelayOutcome nominal, SimulateDelays(grid_, model_, result_.tree, request_.robots,
                                                                  request_.mission, result_.plan, delay));
  EXPECT_EQ(nominal.broken_by_timestamps, 0);
  EXPECT_DOUBLE_EQ(nominal.graph_mission_s, 125.0);
  // The x = 15 relay stops for 100 s on its way: the service waits for it.
  delay.stop_robot = result_.plan.tasks[1].robot;
  delay.stop_at_s = 10.0;
  delay.stop_for_s = 100.0;
  ASSERT_OK_AND_ASSIGN(const DelayOutcome stopped, SimulateDelays(grid_, model_, result_.tree, request_.robots,
                                                                  request_.mission, result_.plan, delay));
  EXPECT_EQ(stopped.broken_by_graph, 0);
  EXPECT_OK(stopped.graph_validation);
  EXPECT_DOUBLE_EQ(stopped.graph_mission_s, 175.0);
  EXPECT_EQ(stopped.broken_by_timestamps, 1);
  // Bad options name the field.
  delay.delay = -1.0;
  EXPECT_THAT(SimulateDelays(grid_, model_, result_.tree, request_.robots, request_.mission, result_.plan, delay),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("delay")));
  delay.delay = 0.5;
  delay.stop_robot = 7;
  EXPECT_THAT(SimulateDelays(grid_, model_, result_.tree, request_.robots, request_.mission, result_.plan, delay),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("stop_robot")));
}

// Every shared map × two teams × every strategy × both modes: the validator
// accepts the graph and its schedule (PlanFromTree validates; checked here
// again), the delay simulator finds no broken service, and PIPELINED is never
// longer than PAPER on the same order. Under ThreadSanitizer the smallest map
// (room64), one team (15) and every fourth strategy (S1, S5, C1, C5, C9): the
// same code paths (all of it took 418 s under TSan at load 8-12, most of it
// planning the two large maps).
TEST(TaskGraphPropertyTest, SharedMapsStrategiesAndModes) {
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
      PlanRequest base;
      base.base_station = bs;
      const std::vector<Point2> positions = RandomReachableGoals(grid, bs, 40, 5);
      for (size_t i = 0; i < positions.size(); ++i) base.goals.push_back({absl::StrCat("g", i), positions[i]});
      base.robots = Team(robots, bs);
      base.strategy = Strategy::kS1ClusterDistance;
      ASSERT_OK_AND_ASSIGN(const PlanResult built, PlanDeployment(grid, base, cache, StopCondition(), LongTours()));
      const LineOfSightModel model = LineOfSightModel::Create(base.range_m).value();
      for (size_t s = 0; s < AllStrategies().size(); s += testing::UnlessTsan(1, 4)) {
        const Strategy strategy = AllStrategies()[s];
        SCOPED_TRACE(absl::StrCat(std::string(StrategyShortName(strategy)), " robots=", robots));
        double mission[2] = {0.0, 0.0};
        std::vector<int> orders[2];
        for (ExecutionMode mode : {ExecutionMode::kPaper, ExecutionMode::kPipelined}) {
          PlanRequest request = base;
          request.strategy = strategy;
          request.mission.execution = mode;
          ASSERT_OK_AND_ASSIGN(const PlanResult result, PlanFromTree(grid, built.tree, built.costs, request, cache,
                                                                                 StopCondition(), nullptr, LongTours()));
          ASSERT_OK(ValidatePlan(grid, model, result.tree, request.robots, request.mission, result.plan));
          mission[static_cast<int>(mode)] = result.plan.mission_time_s;
          orders[static_cast<int>(mode)] = result.order.sequence;
          for (uint64_t seed : {1}) {
            DelayOptions delay;
            delay.seed = seed;
            ASSERT_OK_AND_ASSIGN(const DelayOutcome outcome, SimulateDelays(grid, model, result.tree, request.robots,
                                                                            request.mission, result.plan, delay));
            EXPECT_EQ(outcome.broken_by_graph, 0);
            EXPECT_OK(outcome.graph_validation);
          }
        }
        if (orders[0] == orders[1]) {
          EXPECT_LE(mission[static_cast<int>(ExecutionMode::kPipelined)],
                    mission[static_cast<int>(ExecutionMode::kPaper)] + 1e-6);
        }
      }
    }
  }
}

}  // namespace
}  // namespace relayplan
