#include "proto/api/plan_conversion.h"

#include <string>

#include "core/common/bad_input.h"
#include "gmock/gmock.h"
#include "google/rpc/error_details.pb.h"
#include "gtest/gtest.h"
#include "proto/api/field_violations.h"
#include "proto/api/json.h"
#include "proto/status_details.h"
#include "tests/testing/status_matchers.h"

namespace relayplan::api {
namespace {

using ::relayplan::testing::StatusIs;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

RelayTree TwoGoalTree() {
  RelayTree tree;
  tree.goals = {{"g-a", {2.5, 0.5}}, {"g-b", {9.5, 9.5}}, {"g-c", {-1.0, 0.0}}};
  return tree;
}

Plan SamplePlan() {
  Plan plan;
  plan.map_digest = std::string(64, 'c');
  RobotPlan relay{"r0", {0.5, 0.5}, true, {}, 2.0};
  relay.segments.push_back(Segment{true, {{0.5, 0.5}, {1.5, 0.5}, {2.5, 0.5}}, 0.0, 10.0, RobotRole::kRelay, 1});
  relay.segments.push_back(Segment{false, {{2.5, 0.5}}, 10.0, 20.0, RobotRole::kRelay, 1});
  RobotPlan visitor{"r1", {0.5, 0.5}, true, {}, 0.0};
  visitor.segments.push_back(Segment{false, {{0.5, 0.5}}, 0.0, 20.0, RobotRole::kPrimary, 0});
  RobotPlan idle{"r2", {0.5, 1.5}, true, {}, 0.0};
  RobotPlan stuck{"r3", {7.5, 7.5}, false, {}, 0.0};
  plan.robots = {relay, visitor, idle, stuck};
  plan.services.push_back(Service{0, 0, 1, 12.0, 12.0, {ChainLink{0, {2.5, 0.5}}}});
  plan.unserved = {UnservedGoal{1, UnservedReason::kTeamTooSmall}, UnservedGoal{2, UnservedReason::kOutsideMap}};
  plan.mission_time_s = 12.0;
  plan.lower_bound_s = 10.0;
  plan.relays_used = 1;
  plan.relay_posts_filled = 3;
  plan.total_distance_m = 2.0;
  return plan;
}

TEST(PlanConversionTest, TasksAndExecutionRoundTrip) {
  const RelayTree tree = TwoGoalTree();
  Plan plan = SamplePlan();
  plan.execution = ExecutionMode::kPaper;
  Task go;
  go.id = 0;
  go.robot = 0;
  go.kind = TaskKind::kGo;
  go.start_s = 0.0;
  go.end_s = 10.0;
  go.path = {{0.5, 0.5}, {1.5, 0.5}, {2.5, 0.5}};
  go.position = go.path.back();
  go.role = RobotRole::kRelay;
  go.cluster = 1;
  Task serve;
  serve.id = 1;
  serve.robot = 1;
  serve.kind = TaskKind::kServe;
  serve.start_s = 12.0;
  serve.end_s = 12.0;
  serve.depends_on = {0};
  serve.position = {2.5, 0.5};
  serve.goal = 0;
  serve.role = RobotRole::kPrimary;
  serve.cluster = 0;
  plan.tasks = {go, serve};
  plan.services[0].task = 1;
  const relayplan::v1::Plan wire = ToProto(plan, tree, Strategy::kS1ClusterDistance);
  EXPECT_EQ(wire.execution(), relayplan::v1::EXECUTION_MODE_PAPER);
  ASSERT_EQ(wire.tasks_size(), 2);
  EXPECT_EQ(wire.tasks(0).kind(), relayplan::v1::TASK_KIND_GO);
  EXPECT_EQ(wire.tasks(0).path_size(), 3);
  EXPECT_EQ(wire.tasks(1).kind(), relayplan::v1::TASK_KIND_SERVE);
  EXPECT_EQ(wire.tasks(1).goal_id(), "g-a");
  EXPECT_EQ(wire.tasks(1).robot_id(), "r1");
  EXPECT_THAT(wire.tasks(1).depends_on(), ElementsAre(0));
  EXPECT_EQ(wire.services(0).task_index(), 1);
  ASSERT_OK_AND_ASSIGN(const std::string json, ToJson(wire, /*pretty=*/false));
  EXPECT_THAT(json, HasSubstr("\"kind\":\"TASK_KIND_SERVE\""));
  relayplan::v1::Plan parsed;
  ASSERT_OK(FromJson(json, parsed));
  ASSERT_OK_AND_ASSIGN(const Plan back, FromProto(parsed));
  EXPECT_EQ(back.execution, ExecutionMode::kPaper);
  ASSERT_EQ(back.tasks.size(), 2u);
  EXPECT_EQ(back.tasks[0].path, go.path);
  EXPECT_EQ(back.tasks[0].position, go.path.back());
  EXPECT_EQ(back.tasks[1].depends_on, serve.depends_on);
  EXPECT_EQ(back.tasks[1].goal, 0);
  EXPECT_EQ(back.tasks[1].position, serve.position);
  EXPECT_EQ(back.services[0].task, 1);
  // A dependency on no task and a task id that is not its index are refused.
  relayplan::v1::Plan bad = wire;
  bad.mutable_tasks(1)->add_depends_on(9);
  EXPECT_THAT(FromProto(bad), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("plan.tasks[1].depends_on[1]")));
  relayplan::v1::Plan renumbered = wire;
  renumbered.mutable_tasks(0)->set_id(4);
  EXPECT_THAT(FromProto(renumbered), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("plan.tasks[0].id")));
}

TEST(PlanConversionTest, PlanRoundTripsWithIdsAndDerivedFields) {
  const RelayTree tree = TwoGoalTree();
  const Plan plan = SamplePlan();
  const relayplan::v1::Plan wire = ToProto(plan, tree, Strategy::kC1RelayLevelLowestChains);
  EXPECT_EQ(wire.strategy(), relayplan::v1::STRATEGY_C1_RELAY_LEVEL_LOWEST_CHAINS);
  ASSERT_EQ(wire.robots_size(), 4);
  EXPECT_EQ(wire.robots(0).segments(0).leg().path_size(), 3);
  EXPECT_EQ(wire.robots(0).segments(0).role(), relayplan::v1::ROLE_RELAY);
  EXPECT_EQ(wire.robots(0).segments(1).stay().to_s(), 20.0);
  EXPECT_EQ(wire.robots(1).segments(0).role(), relayplan::v1::ROLE_PRIMARY);
  EXPECT_FALSE(wire.robots(3).reaches_base_station());
  ASSERT_EQ(wire.services_size(), 1);
  EXPECT_EQ(wire.services(0).goal_id(), "g-a");
  EXPECT_EQ(wire.services(0).robot_id(), "r1");
  EXPECT_EQ(wire.services(0).robot_index(), 1);
  EXPECT_EQ(wire.services(0).chain(0).robot_id(), "r0");
  EXPECT_EQ(wire.unserved(0).goal_id(), "g-b");
  EXPECT_EQ(wire.unserved(0).reason(), relayplan::v1::UNSERVED_REASON_TEAM_TOO_SMALL);
  EXPECT_THAT(wire.idle_robot_ids(), ElementsAre("r2"));
  ASSERT_EQ(wire.excluded_robots_size(), 1);
  EXPECT_EQ(wire.excluded_robots(0).robot_id(), "r3");
  EXPECT_EQ(wire.excluded_robots(0).reason(), relayplan::v1::ROBOT_EXCLUSION_REASON_UNREACHABLE);
  EXPECT_EQ(wire.relays_used(), 1);
  EXPECT_EQ(wire.relay_posts_filled(), 3);

  // Through JSON and back to core.
  ASSERT_OK_AND_ASSIGN(const std::string json, ToJson(wire, /*pretty=*/false));
  EXPECT_THAT(json, HasSubstr("\"relays_used\":1"));
  EXPECT_THAT(json, HasSubstr("\"relay_posts_filled\":3"));
  relayplan::v1::Plan parsed;
  ASSERT_OK(FromJson(json, parsed));
  ASSERT_OK_AND_ASSIGN(const Plan back, FromProto(parsed));
  EXPECT_EQ(back.map_digest, plan.map_digest);
  ASSERT_EQ(back.robots.size(), plan.robots.size());
  for (size_t r = 0; r < plan.robots.size(); ++r) {
    EXPECT_EQ(back.robots[r].id, plan.robots[r].id);
    EXPECT_EQ(back.robots[r].start, plan.robots[r].start);
    EXPECT_EQ(back.robots[r].reaches_base_station, plan.robots[r].reaches_base_station);
    EXPECT_EQ(back.robots[r].distance_m, plan.robots[r].distance_m);
    ASSERT_EQ(back.robots[r].segments.size(), plan.robots[r].segments.size());
    for (size_t s = 0; s < plan.robots[r].segments.size(); ++s) {
      const Segment& a = back.robots[r].segments[s];
      const Segment& b = plan.robots[r].segments[s];
      EXPECT_EQ(a.is_leg, b.is_leg);
      EXPECT_EQ(a.path, b.path);
      EXPECT_EQ(a.start_s, b.start_s);
      EXPECT_EQ(a.end_s, b.end_s);
      EXPECT_EQ(a.role, b.role);
      EXPECT_EQ(a.cluster, b.cluster);
    }
  }
  ASSERT_EQ(back.services.size(), 1u);
  EXPECT_EQ(back.services[0].goal, 0);
  EXPECT_EQ(back.services[0].cluster, 0);
  EXPECT_EQ(back.services[0].robot, 1);
  EXPECT_EQ(back.services[0].start_s, 12.0);
  ASSERT_EQ(back.services[0].chain.size(), 1u);
  EXPECT_EQ(back.services[0].chain[0].robot, 0);
  EXPECT_EQ(back.services[0].chain[0].position, (Point2{2.5, 0.5}));
  ASSERT_EQ(back.unserved.size(), 2u);
  EXPECT_EQ(back.unserved[1].reason, UnservedReason::kOutsideMap);
  EXPECT_EQ(back.mission_time_s, 12.0);
  EXPECT_EQ(back.lower_bound_s, 10.0);
  EXPECT_EQ(back.relays_used, 1);
  EXPECT_EQ(back.relay_posts_filled, 3);
  EXPECT_EQ(back.total_distance_m, 2.0);
}

TEST(PlanConversionTest, MalformedWirePlanNamesTheField) {
  relayplan::v1::Plan wire = ToProto(SamplePlan(), TwoGoalTree(), Strategy::kS1ClusterDistance);
  wire.mutable_robots(0)->mutable_segments(1)->clear_kind();
  wire.mutable_services(0)->set_robot_index(7);
  EXPECT_THAT(FromProto(wire), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("plan.robots[0].segments[1]")));
}

TEST(PlanConversionTest, OutcomesAndTimings) {
  const relayplan::v1::StrategyOutcome outcome =
      ToProto(StrategyOutcome{Strategy::kS2RequiredRelays, false, 0.0, "deadline"});
  EXPECT_EQ(outcome.strategy(), relayplan::v1::STRATEGY_S2_REQUIRED_RELAYS);
  EXPECT_FALSE(outcome.ok());
  EXPECT_EQ(outcome.error(), "deadline");

  relayplan::v1::Metrics metrics;
  AppendTimings({StageTiming{"relay_tree", 3.5, 2, 1}, StageTiming{"auto", 10.0, 40, 0}}, metrics);
  ASSERT_EQ(metrics.stages_size(), 2);
  EXPECT_EQ(metrics.stages(0).stage(), "relay_tree");
  EXPECT_EQ(metrics.stages(0).duration_ms(), 3.5);
  EXPECT_EQ(metrics.stages(1).cache_hits(), 40);
  EXPECT_EQ(metrics.cache_hits(), 42);
  EXPECT_EQ(metrics.cache_misses(), 1);
}

std::vector<std::string> Fields(const absl::Status& status) {
  std::vector<std::string> fields;
  if (auto bad = GetDetail<google::rpc::BadRequest>(status)) {
    for (const auto& violation : bad->field_violations()) fields.push_back(violation.field());
  }
  return fields;
}

TEST(WithFieldViolationTest, CoreBadInputBecomesAFieldViolationAtTheProtoPath) {
  absl::Status status = WithFieldViolation(BadInput({"robots", 3, "start"}, "coordinates must be finite numbers"));
  EXPECT_THAT(status,
              StatusIs(absl::StatusCode::kInvalidArgument, "robots[3].start_position: coordinates must be finite numbers"));
  EXPECT_THAT(Fields(status), ElementsAre("robots[3].start_position"));

  EXPECT_THAT(Fields(WithFieldViolation(BadInput({"goals", 12, "position"}, "must be finite"))),
              ElementsAre("goals[12].position"));
  EXPECT_THAT(Fields(WithFieldViolation(BadInput({"", -1, "speed_mps"}, "must be positive"))), ElementsAre("speed_mps"));
  EXPECT_THAT(Fields(WithFieldViolation(BadInput({"", -1, "range_m"}, "too short"))), ElementsAre("comm_range_m"));
  EXPECT_THAT(Fields(WithFieldViolation(BadInput({"order.graph", 2, "parent"}, "5 is not a cluster"))),
              ElementsAre("order.graph[2].parent"));
  EXPECT_THAT(Fields(WithFieldViolation(BadInput({"", -1, "sequence"}, "bad"), "order")),
              ElementsAre("order.sequence"));
  EXPECT_THAT(Fields(WithFieldViolation(BadInput({"goals", -1, ""}, "at least one goal is required"))),
              ElementsAre("goals"));

  // Not bad input, or already detailed: unchanged. Message text is never
  // parsed.
  const absl::Status plain = absl::InvalidArgumentError("robots[3].start: is on a blocked cell");
  EXPECT_EQ(WithFieldViolation(plain), plain);
  const absl::Status deadline = absl::DeadlineExceededError("speed_mps: late");
  EXPECT_EQ(WithFieldViolation(deadline), deadline);
  ViolationCollector violations;
  violations.Add("goals", "none");
  const absl::Status detailed = violations.ToStatus();
  EXPECT_EQ(WithFieldViolation(detailed), detailed);
}

TEST(ProtoFieldPathTest, TreeFieldsTakeTheirWireNames) {
  EXPECT_EQ(ProtoFieldPath({"tree.clusters", 4, "chain[1]"}), "tree.clusters[4].chain[1]");
  EXPECT_EQ(ProtoFieldPath({"tree.clusters", 4, "goals[2]"}), "tree.clusters[4].goal_indices[2]");
  EXPECT_EQ(ProtoFieldPath({"tree.clusters", 0, "x_mc"}), "tree.clusters[0].x_mc");
  EXPECT_EQ(ProtoFieldPath({"tree", -1, "range_m"}), "tree.comm_range_m");
  EXPECT_EQ(ProtoFieldPath({"tree", -1, "blocking_rule"}), "tree.unknown_is_free");
  EXPECT_EQ(ProtoFieldPath({"tree", -1, "goal_cells"}), "tree.goal_cell_indices");
  EXPECT_EQ(ProtoFieldPath({"tree", -1, "base_station"}), "tree.base_station");
  EXPECT_EQ(ProtoFieldPath({"tree.goals", 7, "position"}), "tree.goals[7].position");
  EXPECT_EQ(ProtoFieldPath({"tree.unserved", 1, "goal"}), "tree.unserved[1].goal_index");
  EXPECT_EQ(ProtoFieldPath({"tree", -1, ""}), "tree");
  EXPECT_EQ(ProtoFieldPath({"", -1, "timeout"}, "x"), "x.timeout");
}

}  // namespace
}  // namespace relayplan::api
