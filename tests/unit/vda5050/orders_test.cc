// VDA 5050 orders from a task graph and their release by events
// (core/vda5050): exact orders, updates and realised times on a hand-built
// plan of two robots (a relay and a visitor).
#include "core/vda5050/orders.h"

#include <cmath>
#include <string>
#include <vector>

#include "core/mission/task_graph.h"
#include "core/vda5050/fleet_release.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"

namespace relayplan::vda5050 {
namespace {

using ::relayplan::testing::IsOk;
using ::relayplan::testing::StatusIs;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

constexpr double kPi = 3.14159265358979323846;

Task Go(int id, int robot, std::vector<Point2> path, std::vector<int> depends_on, double start, double end) {
  Task task;
  task.id = id;
  task.robot = robot;
  task.kind = TaskKind::kGo;
  task.path = std::move(path);
  task.position = task.path.back();
  task.depends_on = std::move(depends_on);
  task.start_s = start;
  task.end_s = end;
  return task;
}

Task Stand(int id, int robot, TaskKind kind, Point2 position, std::vector<int> depends_on, double start, double end) {
  Task task;
  task.id = id;
  task.robot = robot;
  task.kind = kind;
  task.position = position;
  task.depends_on = std::move(depends_on);
  task.start_s = start;
  task.end_s = end;
  return task;
}

// Robot 0 ("relay") goes to the post (2.5, 1.5), holds it while robot 1
// ("visitor") serves goal 0 at (4.5, 1.5) for 2 s, then goes back.
// Speed 1 m/s: the relay's path is 3 m, the visitor's 3 + sqrt(2) m.
Plan TwoRobotPlan() {
  Plan plan;
  plan.map_digest = "abc";
  plan.robots.resize(2);
  plan.robots[0].id = "relay";
  plan.robots[0].start = {0.5, 0.5};
  plan.robots[1].id = "visitor";
  plan.robots[1].start = {0.5, 0.5};
  const double visitor_go = 3.0 + std::sqrt(2.0);
  plan.tasks = {
      Go(0, 0, {{0.5, 0.5}, {1.5, 0.5}, {2.5, 0.5}, {2.5, 1.5}}, {}, 0.0, 3.0),
      Stand(1, 0, TaskKind::kHold, {2.5, 1.5}, {3}, 3.0, visitor_go + 2.0),
      Go(2, 1, {{0.5, 0.5}, {1.5, 0.5}, {2.5, 0.5}, {3.5, 0.5}, {4.5, 1.5}}, {}, 0.0, visitor_go),
      Stand(3, 1, TaskKind::kServe, {4.5, 1.5}, {0, 2}, visitor_go, visitor_go + 2.0),
      Go(4, 0, {{2.5, 1.5}, {2.5, 0.5}, {1.5, 0.5}, {0.5, 0.5}}, {}, visitor_go + 2.0, visitor_go + 5.0),
  };
  plan.tasks[3].goal = 0;
  Service service;
  service.goal = 0;
  service.robot = 1;
  service.chain = {ChainLink{0, {2.5, 1.5}}};
  service.task = 3;
  plan.services = {service};
  return plan;
}

OrderOptions Options() {
  OrderOptions options;
  options.map_id = "abc";
  options.service_action_type = "noop";
  options.goal_ids = {"g7"};
  return options;
}

MessageHeader Header(int id, const std::string& serial) {
  MessageHeader header;
  header.header_id = id;
  header.timestamp = "2026-12-17T10:00:00.000Z";
  header.manufacturer = "acme";
  header.serial_number = serial;
  return header;
}

TEST(ThinToCorners, KeepsOnlyDirectionChanges) {
  EXPECT_THAT(ThinToCorners({{0, 0}, {1, 0}, {2, 0}, {2, 1}, {2, 2}, {3, 3}, {4, 4}}),
              ElementsAre(Point2{0, 0}, Point2{2, 0}, Point2{2, 2}, Point2{4, 4}));
  // A reversal is a corner; a repeated point is dropped.
  EXPECT_THAT(ThinToCorners({{0, 0}, {1, 0}, {1, 0}, {0, 0}}), ElementsAre(Point2{0, 0}, Point2{1, 0}, Point2{0, 0}));
  EXPECT_THAT(ThinToCorners({{0, 0}, {1, 1}}), ElementsAre(Point2{0, 0}, Point2{1, 1}));
}

TEST(BuildOrders, NodesEdgesAndActionsOfEachRobot) {
  auto orders = BuildOrders(TwoRobotPlan(), Options());
  ASSERT_THAT(orders.status(), IsOk());
  ASSERT_EQ(orders->size(), 2u);
  const Order& relay = (*orders)[0];
  EXPECT_EQ(relay.order_id, "relayplan-relay");
  ASSERT_EQ(relay.nodes.size(), 5u);
  ASSERT_EQ(relay.edges.size(), 4u);
  std::vector<std::string> ids;
  for (const Node& node : relay.nodes) ids.push_back(node.node_id + "@" + std::to_string(node.sequence_id));
  EXPECT_THAT(ids, ElementsAre("relay.start@0", "t0.1@2", "t0@4", "t4.1@6", "t4@8"));
  EXPECT_EQ(relay.nodes[1].position, (Point2{2.5, 0.5}));
  EXPECT_EQ(relay.nodes[2].position, (Point2{2.5, 1.5}));
  EXPECT_EQ(relay.nodes[2].description, "relay post: the vehicle holds here");
  EXPECT_EQ(relay.nodes[3].position, (Point2{2.5, 0.5}));
  EXPECT_EQ(relay.nodes[4].position, (Point2{0.5, 0.5}));
  EXPECT_DOUBLE_EQ(relay.nodes[0].theta, 0.0);
  EXPECT_DOUBLE_EQ(relay.nodes[2].theta, kPi / 2);
  EXPECT_DOUBLE_EQ(relay.nodes[3].theta, -kPi / 2);
  EXPECT_DOUBLE_EQ(relay.nodes[4].theta, kPi);
  EXPECT_EQ(relay.edges[2].edge_id, "t4.e1");
  EXPECT_EQ(relay.edges[2].sequence_id, 5);
  EXPECT_EQ(relay.edges[2].start_node_id, "t0");
  EXPECT_EQ(relay.edges[2].end_node_id, "t4.1");
  for (const Node& node : relay.nodes) EXPECT_TRUE(node.actions.empty());

  const Order& visitor = (*orders)[1];
  ASSERT_EQ(visitor.nodes.size(), 4u);
  EXPECT_EQ(visitor.nodes[1].position, (Point2{3.5, 0.5}));
  EXPECT_EQ(visitor.nodes[3].node_id, "t3");
  EXPECT_EQ(visitor.nodes[3].position, (Point2{4.5, 1.5}));
  ASSERT_EQ(visitor.nodes[3].actions.size(), 1u);
  const Action& serve = visitor.nodes[3].actions[0];
  EXPECT_EQ(serve.action_type, "noop");
  EXPECT_EQ(serve.action_id, "t3.serve");
  EXPECT_EQ(serve.task, 3);
  ASSERT_EQ(serve.parameters.size(), 2u);
  EXPECT_EQ(serve.parameters[0].key, "duration");
  EXPECT_DOUBLE_EQ(serve.parameters[0].number, 2.0);
  EXPECT_EQ(serve.parameters[1].text, "g7");
}

// A GO whose path stays on one point (the robot already stands where it
// must go) ends on a node of its own with the heading it arrived with, not
// atan2(0, 0) = 0.
TEST(BuildOrders, GoThatStaysKeepsTheHeading) {
  Plan plan;
  plan.robots.resize(1);
  plan.robots[0].id = "r";
  plan.robots[0].start = {0.5, 0.5};
  plan.tasks = {Go(0, 0, {{0.5, 0.5}, {0.5, 1.5}}, {}, 0.0, 1.0), Go(1, 0, {{0.5, 1.5}, {0.5, 1.5}}, {}, 1.0, 1.0)};
  auto orders = BuildOrders(plan, Options());
  ASSERT_THAT(orders.status(), IsOk());
  ASSERT_EQ(orders->size(), 1u);
  const Order& order = (*orders)[0];
  ASSERT_EQ(order.nodes.size(), 3u);
  EXPECT_EQ(order.nodes[1].node_id, "t0");
  EXPECT_EQ(order.nodes[2].node_id, "t1");
  EXPECT_EQ(order.nodes[2].position, (Point2{0.5, 1.5}));
  EXPECT_DOUBLE_EQ(order.nodes[0].theta, kPi / 2);
  EXPECT_DOUBLE_EQ(order.nodes[1].theta, kPi / 2);
  EXPECT_DOUBLE_EQ(order.nodes[2].theta, kPi / 2);
}

TEST(BuildOrders, FirstOrderJsonIsExact) {
  auto release = FleetRelease::Create(TwoRobotPlan(), Options());
  ASSERT_THAT(release.status(), IsOk());
  // The visitor may drive to its goal; the service waits for the relay.
  EXPECT_EQ(OrderJson(release->orders()[1], Header(1, "v-1")),
            "{\"headerId\":1,\"timestamp\":\"2026-12-17T10:00:00.000Z\",\"version\":\"2.0.0\","
            "\"manufacturer\":\"acme\",\"serialNumber\":\"v-1\",\"orderId\":\"relayplan-visitor\","
            "\"orderUpdateId\":0,\"nodes\":["
            "{\"nodeId\":\"visitor.start\",\"sequenceId\":0,\"released\":true,"
            "\"nodePosition\":{\"x\":0.5,\"y\":0.5,\"theta\":0,\"mapId\":\"abc\"},\"actions\":[]},"
            "{\"nodeId\":\"t2.1\",\"sequenceId\":2,\"released\":true,"
            "\"nodePosition\":{\"x\":3.5,\"y\":0.5,\"theta\":0,\"mapId\":\"abc\"},\"actions\":[]},"
            "{\"nodeId\":\"t2\",\"sequenceId\":4,\"released\":true,"
            "\"nodePosition\":{\"x\":4.5,\"y\":1.5,\"theta\":0.7853981633974483,\"mapId\":\"abc\"},\"actions\":[]},"
            "{\"nodeId\":\"t3\",\"sequenceId\":6,\"released\":false,\"nodeDescription\":\"goal g7: the vehicle serves it\","
            "\"nodePosition\":{\"x\":4.5,\"y\":1.5,\"theta\":0.7853981633974483,\"mapId\":\"abc\"},\"actions\":["
            "{\"actionType\":\"noop\",\"actionId\":\"t3.serve\",\"blockingType\":\"HARD\",\"actionParameters\":["
            "{\"key\":\"duration\",\"value\":2},{\"key\":\"goalId\",\"value\":\"g7\"}]}]}],"
            "\"edges\":["
            "{\"edgeId\":\"t2.e1\",\"sequenceId\":1,\"released\":true,\"startNodeId\":\"visitor.start\","
            "\"endNodeId\":\"t2.1\",\"actions\":[]},"
            "{\"edgeId\":\"t2.e2\",\"sequenceId\":3,\"released\":true,\"startNodeId\":\"t2.1\","
            "\"endNodeId\":\"t2\",\"actions\":[]},"
            "{\"edgeId\":\"t3.e1\",\"sequenceId\":5,\"released\":false,\"startNodeId\":\"t2\","
            "\"endNodeId\":\"t3\",\"actions\":[]}]}");
  EXPECT_EQ(release->released_nodes(0), 3);
  EXPECT_EQ(release->released_nodes(1), 3);
}

TEST(FleetRelease, ReleasesByEventsAndRecordsTheRealisedTimeline) {
  auto release = FleetRelease::Create(TwoRobotPlan(), Options());
  ASSERT_THAT(release.status(), IsOk());
  // The visitor arrives first: its service still waits for the relay.
  ASSERT_THAT(release->NodeReached(1, "t2", 4, 5.0), IsOk());
  EXPECT_TRUE(release->Advance(5.0).empty());
  ASSERT_THAT(release->NodeReached(0, "t0.1", 2, 4.0), IsOk());
  EXPECT_TRUE(release->Advance(5.5).empty());
  ASSERT_THAT(release->NodeReached(0, "t0", 4, 6.0), IsOk());
  std::vector<FleetRelease::Update> updates = release->Advance(6.0);
  ASSERT_EQ(updates.size(), 1u);
  EXPECT_EQ(updates[0].order, 1);
  EXPECT_EQ(updates[0].first_node, 2u);
  EXPECT_THAT(release->last_released(), ElementsAre(3));
  const Order& visitor = release->orders()[1];
  EXPECT_EQ(visitor.order_update_id, 1);
  // The update stitches on the last base node, without its (earlier) actions.
  EXPECT_EQ(OrderJson(visitor, Header(2, "v-1"), updates[0].first_node),
            "{\"headerId\":2,\"timestamp\":\"2026-12-17T10:00:00.000Z\",\"version\":\"2.0.0\","
            "\"manufacturer\":\"acme\",\"serialNumber\":\"v-1\",\"orderId\":\"relayplan-visitor\","
            "\"orderUpdateId\":1,\"nodes\":["
            "{\"nodeId\":\"t2\",\"sequenceId\":4,\"released\":true,"
            "\"nodePosition\":{\"x\":4.5,\"y\":1.5,\"theta\":0.7853981633974483,\"mapId\":\"abc\"},\"actions\":[]},"
            "{\"nodeId\":\"t3\",\"sequenceId\":6,\"released\":true,\"nodeDescription\":\"goal g7: the vehicle serves it\","
            "\"nodePosition\":{\"x\":4.5,\"y\":1.5,\"theta\":0.7853981633974483,\"mapId\":\"abc\"},\"actions\":["
            "{\"actionType\":\"noop\",\"actionId\":\"t3.serve\",\"blockingType\":\"HARD\",\"actionParameters\":["
            "{\"key\":\"duration\",\"value\":2},{\"key\":\"goalId\",\"value\":\"g7\"}]}]}],"
            "\"edges\":["
            "{\"edgeId\":\"t3.e1\",\"sequenceId\":5,\"released\":true,\"startNodeId\":\"t2\","
            "\"endNodeId\":\"t3\",\"actions\":[]}]}");
  // The relay may leave only when the service it carries is done.
  ASSERT_THAT(release->NodeReached(1, "t3", 6, 6.5), IsOk());
  EXPECT_TRUE(release->Advance(6.5).empty());
  ASSERT_THAT(release->ActionFinished(1, "t3.serve", 9.0), IsOk());
  updates = release->Advance(9.25);
  ASSERT_EQ(updates.size(), 1u);
  EXPECT_EQ(updates[0].order, 0);
  EXPECT_EQ(updates[0].first_node, 2u);
  EXPECT_THAT(release->last_released(), ElementsAre(4));
  EXPECT_EQ(release->updates(0), 1);
  EXPECT_FALSE(release->Done());
  EXPECT_THAT(release->Realised().status(), StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("4 of 5")));
  ASSERT_THAT(release->NodeReached(0, "t4", 8, 13.0), IsOk());
  EXPECT_TRUE(release->Advance(13.0).empty());
  EXPECT_TRUE(release->Done());

  auto realised = release->Realised();
  ASSERT_THAT(realised.status(), IsOk());
  std::vector<std::vector<double>> times;
  for (const Task& task : realised->tasks) times.push_back({task.start_s, task.end_s});
  EXPECT_THAT(times, ElementsAre(ElementsAre(0.0, 6.0), ElementsAre(6.0, 9.0), ElementsAre(0.0, 5.0),
                                 ElementsAre(6.0, 9.0), ElementsAre(9.25, 13.0)));
  EXPECT_DOUBLE_EQ(realised->mission_time_s, 9.0);
}

// A HOLD that waits for another robot's HOLD with a higher id ends in the
// same Advance (one pass in id order used to leave it for a later task end,
// which never came: Done() stayed false).
TEST(FleetRelease, HoldWaitingForALaterHoldEndsInTheSameAdvance) {
  Plan plan;
  plan.robots.resize(2);
  plan.robots[0].id = "a";
  plan.robots[0].start = {0.5, 0.5};
  plan.robots[1].id = "b";
  plan.robots[1].start = {0.5, 1.5};
  plan.tasks = {
      Go(0, 0, {{0.5, 0.5}, {1.5, 0.5}}, {}, 0.0, 1.0),
      Stand(1, 0, TaskKind::kHold, {1.5, 0.5}, {3}, 1.0, 2.0),
      Go(2, 1, {{0.5, 1.5}, {1.5, 1.5}}, {}, 0.0, 2.0),
      Stand(3, 1, TaskKind::kHold, {1.5, 1.5}, {}, 2.0, 2.0),
  };
  auto release = FleetRelease::Create(plan, Options());
  ASSERT_THAT(release.status(), IsOk());
  ASSERT_THAT(release->NodeReached(0, "t0", 2, 1.0), IsOk());
  ASSERT_THAT(release->NodeReached(1, "t2", 2, 2.5), IsOk());
  EXPECT_TRUE(release->Advance(2.5).empty());
  EXPECT_EQ(release->ended_tasks(), 4);
  EXPECT_TRUE(release->Done());
  auto realised = release->Realised();
  ASSERT_THAT(realised.status(), IsOk());
  EXPECT_DOUBLE_EQ(realised->tasks[1].end_s, 2.5);
  EXPECT_DOUBLE_EQ(realised->tasks[3].end_s, 2.5);
}

TEST(FleetRelease, RefusesNodesAndActionsItDidNotRelease) {
  auto release = FleetRelease::Create(TwoRobotPlan(), Options());
  ASSERT_THAT(release.status(), IsOk());
  EXPECT_THAT(release->NodeReached(1, "t3", 6, 1.0),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("not one of its released nodes")));
  EXPECT_THAT(release->NodeReached(1, "t2.1", 4, 1.0),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("sequenceId 4")));
  EXPECT_THAT(release->NodeReached(2, "t2", 4, 1.0),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("out of range")));
  EXPECT_THAT(release->ActionFinished(1, "t3.serve", 1.0),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("none of its released nodes")));
}

TEST(BuildOrders, RefusesBadOptionsAndGraphs) {
  OrderOptions options = Options();
  options.map_id.clear();
  EXPECT_THAT(BuildOrders(TwoRobotPlan(), options).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("map_id")));
  options = Options();
  options.service_action_type.clear();
  EXPECT_THAT(BuildOrders(TwoRobotPlan(), options).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("service_action_type")));
  Plan plan = TwoRobotPlan();
  plan.tasks[2].robot = 5;
  EXPECT_THAT(BuildOrders(plan, Options()).status(),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("tasks[2]: robot 5")));
  plan = TwoRobotPlan();
  plan.tasks[1].depends_on = {9};
  EXPECT_THAT(BuildOrders(plan, Options()).status(),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("tasks[1]: dependency 9 is no other task")));
  plan = TwoRobotPlan();
  plan.tasks[0].path.resize(1);
  EXPECT_THAT(BuildOrders(plan, Options()).status(),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("tasks[0]: a GO needs")));
}

TEST(Json, QuotesAndNumbers) {
  EXPECT_EQ(JsonQuote("a\"b\\c\n\x01"), "\"a\\\"b\\\\c\\n\\u0001\"");
  EXPECT_EQ(JsonNumber(0.1), "0.1");
  EXPECT_EQ(JsonNumber(-0.0), "0");
  EXPECT_EQ(JsonNumber(12.3), "12.3");
}

}  // namespace
}  // namespace relayplan::vda5050
