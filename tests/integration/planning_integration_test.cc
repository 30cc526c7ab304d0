// The planning RPCs of the real relayplan-server on 127.0.0.1, on DESIGN.md's
// default scenario: every RPC through the C++ stubs, the chained path equal to
// the one-shot PlanDeployment, AUTO, bad input with exact codes and field
// paths, concurrent load with a memory bound, SIGTERM under load, and
// re-planning from mid-mission positions.
#include <signal.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/comm/line_of_sight_model.h"
#include "core/mission/plan_validator.h"
#include "gmock/gmock.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "gtest/gtest.h"
#include "tests/integration/planning_scenarios.h"
#include "proto/api/plan_conversion.h"
#include "proto/api/relay_tree_conversion.h"
#include "tests/integration/server_process.h"
#include "tests/testing/status_matchers.h"

namespace relayplan {
namespace {

using ::relayplan::testing::ContextWithDeadline;
using ::relayplan::testing::DefaultMapMessage;
using ::relayplan::testing::DefaultScenario;
using ::relayplan::testing::ErrorReason;
using ::relayplan::testing::kSanitized;
using ::relayplan::testing::ServerProcess;
using ::relayplan::testing::ViolationFields;
using ::testing::Contains;
using ::testing::HasSubstr;
using ::testing::StartsWith;
namespace pb = ::relayplan::v1;

constexpr std::chrono::milliseconds kCall{kSanitized ? 120000 : 30000};
constexpr int kCacheMib = 128;

bool Serving(grpc::Channel& channel) {
  auto stub = grpc::health::v1::Health::NewStub(std::shared_ptr<grpc::Channel>(&channel, [](grpc::Channel*) {}));
  grpc::health::v1::HealthCheckRequest request;
  grpc::health::v1::HealthCheckResponse response;
  auto context = ContextWithDeadline(std::chrono::seconds(5));
  return stub->Check(context.get(), request, &response).ok() &&
         response.status() == grpc::health::v1::HealthCheckResponse::SERVING;
}

class PlanningTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // Eight solve slots, so that the eight load clients are never turned
    // away with RESOURCE_EXHAUSTED (the default is one per core).
    server_ = new ServerProcess({absl::StrCat("--cache_bytes=", int64_t{kCacheMib} << 20), "--max_concurrent_solves=8"});
    ASSERT_TRUE(server_->ok()) << server_->log();
    channel_ = new std::shared_ptr<grpc::Channel>(
        grpc::CreateChannel(server_->address(), grpc::InsecureChannelCredentials()));
    // Send the grid once; later requests use the digest.
    pb::PlanDeploymentRequest request = DefaultScenario(5, 2, 1, pb::STRATEGY_S1_CLUSTER_DISTANCE, true);
    request.set_validate_only(true);
    pb::PlanDeploymentResponse response;
    auto context = ContextWithDeadline(kCall);
    const grpc::Status status = Stub()->PlanDeployment(context.get(), request, &response);
    ASSERT_TRUE(status.ok()) << status.error_message();
  }
  static void TearDownTestSuite() {
    delete channel_;
    delete server_;
  }
  void SetUp() override { ASSERT_TRUE(server_->ok()); }
  void TearDown() override { EXPECT_TRUE(Serving(**channel_)) << "the server stopped serving"; }

  static std::unique_ptr<pb::DeploymentPlanner::Stub> Stub() { return pb::DeploymentPlanner::NewStub(*channel_); }

  static grpc::Status Plan(const pb::PlanDeploymentRequest& request, pb::PlanDeploymentResponse* response) {
    auto context = ContextWithDeadline(kCall);
    return Stub()->PlanDeployment(context.get(), request, response);
  }

  static ServerProcess* server_;
  static std::shared_ptr<grpc::Channel>* channel_;
};

ServerProcess* PlanningTest::server_ = nullptr;
std::shared_ptr<grpc::Channel>* PlanningTest::channel_ = nullptr;

int Goals(int normal) { return kSanitized ? std::max(10, normal / 4) : normal; }

// The chained path: ComputeRelayTree -> OrderClusters -> Allocate.
struct Chained {
  pb::RelayTree tree;
  pb::OrderClustersResponse order;
  pb::AllocateResponse allocate;
};

Chained RunChained(pb::DeploymentPlanner::Stub& stub, const pb::PlanDeploymentRequest& plan_request,
                   pb::Strategy strategy) {
  Chained out;
  pb::ComputeRelayTreeRequest tree_request;
  *tree_request.mutable_map() = plan_request.map();
  *tree_request.mutable_base_station() = plan_request.base_station();
  *tree_request.mutable_goals() = plan_request.goals();
  tree_request.set_comm_range_m(plan_request.comm_range_m());
  pb::ComputeRelayTreeResponse tree_response;
  auto c1 = ContextWithDeadline(kCall);
  grpc::Status status = stub.ComputeRelayTree(c1.get(), tree_request, &tree_response);
  EXPECT_TRUE(status.ok()) << status.error_message();
  out.tree = tree_response.tree();

  pb::OrderClustersRequest order_request;
  *order_request.mutable_map() = plan_request.map();
  *order_request.mutable_tree() = out.tree;
  *order_request.mutable_robots() = plan_request.robots();
  order_request.set_strategy(strategy);
  auto c2 = ContextWithDeadline(kCall);
  status = stub.OrderClusters(c2.get(), order_request, &out.order);
  EXPECT_TRUE(status.ok()) << status.error_message();

  pb::AllocateRequest allocate_request;
  *allocate_request.mutable_map() = plan_request.map();
  *allocate_request.mutable_tree() = out.tree;  // as ComputeRelayTree returned it
  *allocate_request.mutable_order() = out.order.order();
  *allocate_request.mutable_robots() = plan_request.robots();
  allocate_request.set_speed_mps(plan_request.speed_mps());
  auto c3 = ContextWithDeadline(kCall);
  status = stub.Allocate(c3.get(), allocate_request, &out.allocate);
  EXPECT_TRUE(status.ok()) << status.error_message();
  return out;
}

void ExpectSamePlan(const pb::Plan& a, const pb::Plan& b) {
  EXPECT_DOUBLE_EQ(a.mission_time_s(), b.mission_time_s());
  ASSERT_EQ(a.services_size(), b.services_size());
  for (int i = 0; i < a.services_size(); ++i) {
    EXPECT_EQ(a.services(i).goal_index(), b.services(i).goal_index()) << i;
    EXPECT_EQ(a.services(i).robot_index(), b.services(i).robot_index()) << i;
    EXPECT_DOUBLE_EQ(a.services(i).start_s(), b.services(i).start_s()) << i;
    EXPECT_DOUBLE_EQ(a.services(i).end_s(), b.services(i).end_s()) << i;
    EXPECT_EQ(a.services(i).chain_size(), b.services(i).chain_size()) << i;
  }
  EXPECT_EQ(a.unserved_size(), b.unserved_size());
  EXPECT_EQ(a.relays_used(), b.relays_used());
  EXPECT_EQ(a.relay_posts_filled(), b.relay_posts_filled());
}

TEST_F(PlanningTest, ChainedPathEqualsOneShotPlan) {
  const std::vector<pb::Strategy> strategies = {pb::STRATEGY_C1_RELAY_LEVEL_LOWEST_CHAINS,
                                                pb::STRATEGY_S2_REQUIRED_RELAYS, pb::STRATEGY_S1_CLUSTER_DISTANCE};
  for (const pb::Strategy strategy : strategies) {
    SCOPED_TRACE(pb::Strategy_Name(strategy));
    const pb::PlanDeploymentRequest request = DefaultScenario(Goals(60), 10, 7, strategy, false);
    pb::PlanDeploymentResponse one_shot;
    const grpc::Status status = Plan(request, &one_shot);
    ASSERT_TRUE(status.ok()) << status.error_message();
    EXPECT_EQ(one_shot.chosen_strategy(), strategy);
    EXPECT_FALSE(one_shot.automatic());
    EXPECT_GT(one_shot.plan().services_size(), 0);
    EXPECT_GT(one_shot.plan().mission_time_s(), 0.0);
    EXPECT_LE(one_shot.plan().lower_bound_s(), one_shot.plan().mission_time_s());
    EXPECT_EQ(one_shot.plan().services_size() + one_shot.plan().unserved_size(), request.goals_size());
    EXPECT_EQ(one_shot.plan().robots_size(), request.robots_size());
    EXPECT_EQ(one_shot.order().strategy(), strategy);
    EXPECT_EQ(one_shot.order().map_digest(), DefaultMap().digest());
    std::vector<std::string> stages;
    for (const auto& stage : one_shot.metrics().stages()) stages.push_back(stage.stage());
    EXPECT_THAT(stages, Contains("relay_tree"));
    EXPECT_THAT(stages, Contains("cluster_costs"));

    std::unique_ptr<pb::DeploymentPlanner::Stub> stub = Stub();
    const Chained chained = RunChained(*stub, request, strategy);
    EXPECT_EQ(chained.order.order().strategy(), strategy);
    EXPECT_EQ(chained.order.tree().clusters_size(), one_shot.tree().clusters_size());
    if (strategy == pb::STRATEGY_S1_CLUSTER_DISTANCE && !chained.order.order().proven_optimal()) {
      std::printf("[chained] S1 tour not proven optimal within its budget: plans not compared\n");
      continue;
    }
    EXPECT_EQ(chained.order.order().sequence_size(), one_shot.order().sequence_size());
    ExpectSamePlan(chained.allocate.plan(), one_shot.plan());
    EXPECT_GT(chained.allocate.metrics().stages_size(), 1);
  }
}

TEST_F(PlanningTest, AutoPicksTheBestAndListsRunnersUp) {
  const pb::PlanDeploymentRequest request = DefaultScenario(Goals(80), 10, 3, pb::STRATEGY_UNSPECIFIED, false);
  pb::PlanDeploymentResponse response;
  const grpc::Status status = Plan(request, &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_TRUE(response.automatic());
  EXPECT_NE(response.chosen_strategy(), pb::STRATEGY_AUTO);
  EXPECT_EQ(response.plan().strategy(), response.chosen_strategy());
  EXPECT_EQ(response.runners_up_size(), 35);  // 17 strategies and LS in both modes, less the chosen pair
  for (const pb::StrategyOutcome& outcome : response.runners_up()) {
    if (outcome.ok()) {
      EXPECT_GE(outcome.mission_time_s(), response.plan().mission_time_s());
    }
  }
}

TEST_F(PlanningTest, ValidateOnlyReturnsAnEmptyResponse) {
  pb::PlanDeploymentRequest request = DefaultScenario(20, 3, 1, pb::STRATEGY_C2_RELAY_LEVEL_MOST_CHAINS, false);
  request.set_validate_only(true);
  pb::PlanDeploymentResponse response;
  ASSERT_TRUE(Plan(request, &response).ok());
  EXPECT_FALSE(response.has_plan());
  EXPECT_FALSE(response.has_tree());
}

struct BadCase {
  std::string name;
  pb::PlanDeploymentRequest request;
  grpc::StatusCode code;
  std::string field;   // expected among the violations ("" = none expected)
  std::string reason;  // ErrorInfo reason
};

TEST_F(PlanningTest, BadInputHasExactCodesAndFieldPaths) {
  const pb::PlanDeploymentRequest base = DefaultScenario(10, 3, 1, pb::STRATEGY_C1_RELAY_LEVEL_LOWEST_CHAINS, false);
  std::vector<BadCase> cases;
  {
    BadCase c{"grid bytes != w*h", base, grpc::StatusCode::INVALID_ARGUMENT, "map.grid.data", "INVALID_ARGUMENT"};
    pb::OccupancyGrid grid = DefaultMapMessage();
    grid.mutable_data()->pop_back();
    *c.request.mutable_map()->mutable_grid() = grid;
    cases.push_back(c);
  }
  {
    BadCase c{"negative resolution", base, grpc::StatusCode::INVALID_ARGUMENT, "map.grid.resolution_m",
              "INVALID_ARGUMENT"};
    pb::OccupancyGrid grid = DefaultMapMessage();
    grid.set_resolution_m(-0.2);
    *c.request.mutable_map()->mutable_grid() = grid;
    cases.push_back(c);
  }
  {
    BadCase c{"huge dimensions", base, grpc::StatusCode::INVALID_ARGUMENT, "map.grid", "LIMIT_EXCEEDED"};
    pb::OccupancyGrid* grid = c.request.mutable_map()->mutable_grid();
    grid->set_width(4000000000u);
    grid->set_height(4000000000u);
    grid->set_resolution_m(0.2);
    cases.push_back(c);
    grid->set_width(100000);
    grid->set_height(100000);
    c.name = "1e10 cells";
    cases.push_back(c);
  }
  {
    BadCase c{"NaN goal", base, grpc::StatusCode::INVALID_ARGUMENT, "goals[3].position.x", "INVALID_ARGUMENT"};
    c.request.mutable_goals(3)->mutable_position()->set_x(std::numeric_limits<double>::quiet_NaN());
    cases.push_back(c);
  }
  {
    BadCase c{"infinite robot", base, grpc::StatusCode::INVALID_ARGUMENT, "robots[1].start_position.y",
              "INVALID_ARGUMENT"};
    c.request.mutable_robots(1)->mutable_start_position()->set_y(std::numeric_limits<double>::infinity());
    cases.push_back(c);
  }
  {
    BadCase c{"negative range", base, grpc::StatusCode::INVALID_ARGUMENT, "comm_range_m", "INVALID_ARGUMENT"};
    c.request.set_comm_range_m(-1.0);
    cases.push_back(c);
  }
  {
    BadCase c{"negative speed", base, grpc::StatusCode::INVALID_ARGUMENT, "speed_mps", "INVALID_ARGUMENT"};
    c.request.set_speed_mps(-0.2);
    cases.push_back(c);
  }
  {
    BadCase c{"unknown strategy", base, grpc::StatusCode::INVALID_ARGUMENT, "strategy", "INVALID_ARGUMENT"};
    c.request.set_strategy(static_cast<pb::Strategy>(77));
    cases.push_back(c);
  }
  {
    BadCase c{"empty goals", base, grpc::StatusCode::INVALID_ARGUMENT, "goals", "INVALID_ARGUMENT"};
    c.request.clear_goals();
    cases.push_back(c);
  }
  {
    BadCase c{"digest never sent", base, grpc::StatusCode::FAILED_PRECONDITION, "", "MAP_NOT_CACHED"};
    c.request.mutable_map()->set_digest(std::string(64, 'e'));
    cases.push_back(c);
  }
  {
    BadCase c{"base station off the map", base, grpc::StatusCode::INVALID_ARGUMENT, "base_station",
              "INVALID_ARGUMENT"};
    c.request.mutable_base_station()->set_x(-5.0);
    cases.push_back(c);
  }
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.name);
    pb::PlanDeploymentResponse response;
    const grpc::Status status = Plan(c.request, &response);
    EXPECT_EQ(status.error_code(), c.code) << status.error_message();
    if (!c.field.empty()) {
      EXPECT_THAT(ViolationFields(status), Contains(c.field)) << status.error_message();
    }
    EXPECT_EQ(ErrorReason(status), c.reason);
    EXPECT_TRUE(Serving(**channel_));
  }
}

TEST_F(PlanningTest, TreeOrOrderForAnotherMapIsRefused) {
  const pb::PlanDeploymentRequest request = DefaultScenario(30, 6, 2, pb::STRATEGY_C1_RELAY_LEVEL_LOWEST_CHAINS, false);
  pb::PlanDeploymentResponse planned;
  ASSERT_TRUE(Plan(request, &planned).ok());

  // A small other map, sent in full.
  pb::OccupancyGrid other;
  other.set_width(20);
  other.set_height(20);
  other.set_resolution_m(0.2);
  other.set_data(std::string(400, '\0'));
  pb::OrderClustersRequest order_request;
  *order_request.mutable_map()->mutable_grid() = other;
  *order_request.mutable_tree() = planned.tree();
  *order_request.mutable_robots() = request.robots();
  order_request.set_strategy(pb::STRATEGY_S1_CLUSTER_DISTANCE);
  pb::OrderClustersResponse order_response;
  auto context = ContextWithDeadline(kCall);
  grpc::Status status = Stub()->OrderClusters(context.get(), order_request, &order_response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << status.error_message();
  EXPECT_THAT(ViolationFields(status), Contains(StartsWith("tree"))) << status.error_message();

  // OrderClusters refuses AUTO.
  *order_request.mutable_map() = request.map();
  order_request.set_strategy(pb::STRATEGY_AUTO);
  auto context2 = ContextWithDeadline(kCall);
  status = Stub()->OrderClusters(context2.get(), order_request, &order_response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(ViolationFields(status), Contains("strategy"));

  // An order whose range is not the tree's.
  pb::AllocateRequest allocate;
  *allocate.mutable_map() = request.map();
  *allocate.mutable_tree() = planned.tree();
  *allocate.mutable_order() = planned.order();
  allocate.mutable_order()->set_comm_range_m(7.5);
  *allocate.mutable_robots() = request.robots();
  pb::AllocateResponse allocate_response;
  auto context3 = ContextWithDeadline(kCall);
  status = Stub()->Allocate(context3.get(), allocate, &allocate_response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(ViolationFields(status), Contains("order.comm_range_m"));

  // An order that does not cover the tree's clusters: the executor names it.
  *allocate.mutable_order() = planned.order();
  if (allocate.order().sequence_size() > 1) {
    allocate.mutable_order()->mutable_sequence()->RemoveLast();
    allocate.mutable_order()->clear_graph();
    allocate.mutable_order()->set_strategy(pb::STRATEGY_S1_CLUSTER_DISTANCE);
    auto context4 = ContextWithDeadline(kCall);
    status = Stub()->Allocate(context4.get(), allocate, &allocate_response);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << status.error_message();
    EXPECT_THAT(ViolationFields(status), Contains("order.sequence")) << status.error_message();
  }
}

// Fault 2 of issue 10: a robot outside the map or on a blocked cell is
// excluded with its reason and the rest of the team is planned.
TEST_F(PlanningTest, RobotsOutsideTheMapOrOnAWallAreExcludedWithTheirReason) {
  const pb::PlanDeploymentRequest base = DefaultScenario(30, 6, 4, pb::STRATEGY_C1_RELAY_LEVEL_LOWEST_CHAINS, false);
  pb::PlanDeploymentResponse reference;
  ASSERT_TRUE(Plan(base, &reference).ok());

  pb::PlanDeploymentRequest request = base;
  pb::Robot* outside = request.add_robots();
  outside->set_id("outside");
  outside->mutable_start_position()->set_x(-5.0);
  outside->mutable_start_position()->set_y(3.0);
  pb::Robot* on_wall = request.add_robots();
  on_wall->set_id("on_wall");
  on_wall->mutable_start_position()->set_x(0.1);  // the outer wall
  on_wall->mutable_start_position()->set_y(0.1);
  pb::PlanDeploymentResponse response;
  const grpc::Status status = Plan(request, &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  const pb::Plan& plan = response.plan();
  ASSERT_EQ(plan.robots_size(), 8);
  ASSERT_EQ(plan.excluded_robots_size(), 2);
  EXPECT_EQ(plan.excluded_robots(0).robot_id(), "outside");
  EXPECT_EQ(plan.excluded_robots(0).reason(), pb::ROBOT_EXCLUSION_REASON_OUTSIDE_MAP);
  EXPECT_EQ(plan.excluded_robots(1).robot_id(), "on_wall");
  EXPECT_EQ(plan.excluded_robots(1).reason(), pb::ROBOT_EXCLUSION_REASON_BLOCKED_CELL);
  EXPECT_FALSE(plan.robots(6).reaches_base_station());
  EXPECT_EQ(plan.robots(6).segments_size(), 0);
  EXPECT_EQ(plan.robots(7).segments_size(), 0);
  // The rest is planned as without them.
  EXPECT_DOUBLE_EQ(plan.mission_time_s(), reference.plan().mission_time_s());
  EXPECT_EQ(plan.services_size(), reference.plan().services_size());
  for (const pb::GoalService& service : plan.services()) {
    EXPECT_NE(service.robot_id(), "outside");
    EXPECT_NE(service.robot_id(), "on_wall");
  }
}

// Fault 3 of issue 10: a goal with a NaN coordinate is bad input (not an
// unserved goal), on every RPC that takes goals.
TEST_F(PlanningTest, NanGoalIsInvalidArgumentNamingItsPosition) {
  pb::PlanDeploymentRequest request = DefaultScenario(10, 4, 5, pb::STRATEGY_S1_CLUSTER_DISTANCE, false);
  request.mutable_goals(3)->mutable_position()->set_y(std::numeric_limits<double>::quiet_NaN());
  pb::PlanDeploymentResponse response;
  grpc::Status status = Plan(request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << status.error_message();
  EXPECT_THAT(ViolationFields(status), ::testing::ElementsAre("goals[3].position.y"));

  pb::ComputeRelayTreeRequest tree_request;
  *tree_request.mutable_map() = request.map();
  *tree_request.mutable_base_station() = request.base_station();
  *tree_request.mutable_goals() = request.goals();
  pb::ComputeRelayTreeResponse tree_response;
  auto context = ContextWithDeadline(kCall);
  status = Stub()->ComputeRelayTree(context.get(), tree_request, &tree_response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << status.error_message();
  EXPECT_THAT(ViolationFields(status), ::testing::ElementsAre("goals[3].position.y"));
}

// Fault 1 of issue 10: a tree handed back that no longer holds is
// INVALID_ARGUMENT naming the first bad field, on OrderClusters and Allocate;
// never INTERNAL.
TEST_F(PlanningTest, ATreeThatNoLongerHoldsIsInvalidArgumentNamingTheField) {
  const pb::PlanDeploymentRequest request = DefaultScenario(40, 30, 3, pb::STRATEGY_S1_CLUSTER_DISTANCE, false);
  const Chained chained = RunChained(*Stub(), request, pb::STRATEGY_S1_CLUSTER_DISTANCE);
  const pb::RelayTree& tree = chained.tree;
  ASSERT_GE(tree.clusters_size(), 3);
  int with_chain = -1;
  for (const pb::Cluster& cluster : tree.clusters()) {
    if (cluster.chain_size() > 0) with_chain = cluster.id();
  }
  ASSERT_GE(with_chain, 0);

  struct Tampered {
    std::string name;
    pb::RelayTree tree;
    std::string field;
  };
  std::vector<Tampered> cases;
  {
    Tampered c{"chain relays removed", tree, absl::StrCat("tree.clusters[", with_chain, "].x_mc")};
    c.tree.mutable_clusters(with_chain)->clear_chain();
    c.tree.mutable_clusters(with_chain)->set_relays_required(1);
    cases.push_back(c);
  }
  {
    Tampered c{"BS moved 3 m", tree, "tree.base_station"};
    c.tree.mutable_base_station()->set_x(tree.base_station().x() + 3.0);
    cases.push_back(c);
  }
  {
    const pb::Cluster& last = tree.clusters(tree.clusters_size() - 1);
    const int goal = last.goal_indices(0);
    const int other = tree.clusters(1).goal_indices(0);
    Tampered c{"goal moved into another cluster", tree, absl::StrCat("tree.goals[", goal, "].position")};
    *c.tree.mutable_goals(goal)->mutable_position() = tree.goals(other).position();
    cases.push_back(c);
  }
  for (const Tampered& c : cases) {
    SCOPED_TRACE(c.name);
    pb::OrderClustersRequest order_request;
    *order_request.mutable_map() = request.map();
    *order_request.mutable_tree() = c.tree;
    *order_request.mutable_robots() = request.robots();
    order_request.set_strategy(pb::STRATEGY_S1_CLUSTER_DISTANCE);
    pb::OrderClustersResponse order_response;
    auto context = ContextWithDeadline(kCall);
    grpc::Status status = Stub()->OrderClusters(context.get(), order_request, &order_response);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << status.error_message();
    EXPECT_THAT(ViolationFields(status), ::testing::ElementsAre(c.field)) << status.error_message();
    EXPECT_EQ(ErrorReason(status), "INVALID_ARGUMENT");

    pb::AllocateRequest allocate;
    *allocate.mutable_map() = request.map();
    *allocate.mutable_tree() = c.tree;
    *allocate.mutable_order() = chained.order.order();
    // The order stays consistent with the tree it is sent with, so that the
    // tree itself is what fails.
    *allocate.mutable_order()->mutable_base_station() = c.tree.base_station();
    *allocate.mutable_robots() = request.robots();
    pb::AllocateResponse allocate_response;
    auto context2 = ContextWithDeadline(kCall);
    status = Stub()->Allocate(context2.get(), allocate, &allocate_response);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << status.error_message();
    EXPECT_THAT(ViolationFields(status), ::testing::ElementsAre(c.field)) << status.error_message();
  }
}

TEST_F(PlanningTest, TinyDeadlinesAreDeadlineExceeded) {
  const pb::PlanDeploymentRequest request = DefaultScenario(Goals(200), 20, 11, pb::STRATEGY_UNSPECIFIED, false);
  pb::PlanDeploymentResponse response;
  auto context = ContextWithDeadline(std::chrono::milliseconds(1));
  grpc::Status status = Stub()->PlanDeployment(context.get(), request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED) << status.error_message();

  pb::PlanDeploymentRequest with_timeout = request;
  with_timeout.mutable_timeout()->set_nanos(1000000);  // 1 ms
  // The call's own deadline is long: DEADLINE_EXCEEDED here is the server
  // stopping at the request's timeout (no timed assertion: the machine's
  // load must not decide a test).
  auto context2 = ContextWithDeadline(kCall);
  status = Stub()->PlanDeployment(context2.get(), with_timeout, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED) << status.error_message();
}

// Where a robot is at time t (constant speed along each leg), snapped to its
// cell centre.
Point2 PositionAt(const pb::RobotSchedule& schedule, double t) {
  Point2 where = api::FromProto(schedule.start_position());
  for (const pb::Segment& segment : schedule.segments()) {
    if (segment.has_stay()) {
      where = api::FromProto(segment.stay().position());
      if (segment.stay().to_s() >= t) break;
      continue;
    }
    const pb::Leg& leg = segment.leg();
    if (leg.path_size() == 0) continue;
    if (leg.end_s() <= t) {
      where = api::FromProto(leg.path(leg.path_size() - 1));
      continue;
    }
    double length = 0.0;
    for (int i = 1; i < leg.path_size(); ++i) {
      length += std::hypot(leg.path(i).x() - leg.path(i - 1).x(), leg.path(i).y() - leg.path(i - 1).y());
    }
    const double duration = leg.end_s() - leg.start_s();
    double remaining = duration > 0.0 ? length * std::clamp((t - leg.start_s()) / duration, 0.0, 1.0) : 0.0;
    where = api::FromProto(leg.path(0));
    for (int i = 1; i < leg.path_size(); ++i) {
      const double step = std::hypot(leg.path(i).x() - leg.path(i - 1).x(), leg.path(i).y() - leg.path(i - 1).y());
      if (step >= remaining) {
        const double f = step > 0.0 ? remaining / step : 0.0;
        where = Point2{leg.path(i - 1).x() + f * (leg.path(i).x() - leg.path(i - 1).x()),
                       leg.path(i - 1).y() + f * (leg.path(i).y() - leg.path(i - 1).y())};
        break;
      }
      remaining -= step;
      where = api::FromProto(leg.path(i));
    }
    break;
  }
  const std::optional<Cell> cell = DefaultMap().WorldToCell(where);
  return cell.has_value() ? DefaultMap().CellCentre(*cell) : where;
}

TEST_F(PlanningTest, ReplanningFromMidMissionPositions) {
  const pb::PlanDeploymentRequest first = DefaultScenario(Goals(100), 10, 5, pb::STRATEGY_C1_RELAY_LEVEL_LOWEST_CHAINS,
                                                          false);
  pb::PlanDeploymentResponse planned;
  ASSERT_TRUE(Plan(first, &planned).ok());
  const double half = planned.plan().mission_time_s() / 2.0;
  std::vector<bool> served(first.goals_size(), false);
  for (const pb::GoalService& service : planned.plan().services()) {
    if (service.start_s() <= half) served[service.goal_index()] = true;
  }
  pb::PlanDeploymentRequest second = first;
  second.clear_goals();
  for (int g = 0; g < first.goals_size(); ++g) {
    if (!served[g]) *second.add_goals() = first.goals(g);
  }
  ASSERT_GT(second.goals_size(), 0);
  ASSERT_LT(second.goals_size(), first.goals_size());
  for (int r = 0; r < second.robots_size(); ++r) {
    *second.mutable_robots(r)->mutable_start_position() = api::ToProto(PositionAt(planned.plan().robots(r), half));
  }
  pb::PlanDeploymentResponse replanned;
  const grpc::Status status = Plan(second, &replanned);
  ASSERT_TRUE(status.ok()) << status.error_message();
  // The server validated the plan (core's ValidatePlan); check its coverage.
  EXPECT_EQ(replanned.plan().services_size() + replanned.plan().unserved_size(), second.goals_size());
  EXPECT_GT(replanned.plan().services_size(), 0);
  for (const pb::RobotSchedule& robot : replanned.plan().robots()) EXPECT_TRUE(robot.reaches_base_station());
}

int PathPoints(const pb::Plan& plan) {
  int points = 0;
  for (const pb::Task& task : plan.tasks()) points += task.path_size();
  for (const pb::RobotSchedule& robot : plan.robots()) {
    for (const pb::Segment& segment : robot.segments()) points += segment.leg().path_size();
  }
  return points;
}

double PathLength(const google::protobuf::RepeatedPtrField<pb::Point2>& path) {
  double length = 0.0;
  for (int i = 1; i < path.size(); ++i) {
    length += std::hypot(path[i].x() - path[i - 1].x(), path[i].y() - path[i - 1].y());
  }
  return length;
}

// Fewer path points (issue 15, fault 5): a plan too large for the server's
// --max_message_bytes with full paths is RESPONSE_TOO_LARGE naming
// path_detail=PATH_DETAIL_CORNERS, and fits with that option; the corner
// plan is the full plan with the same times and passes the plan validator.
TEST_F(PlanningTest, PathDetailCornersFitsWhereFullPathsAreTooLarge) {
  pb::PlanDeploymentRequest request = DefaultScenario(100, 20, 7, pb::STRATEGY_S1_CLUSTER_DISTANCE, false);
  pb::PlanDeploymentResponse full;
  grpc::Status status = Plan(request, &full);
  ASSERT_TRUE(status.ok()) << status.error_message();
  request.set_path_detail(pb::PATH_DETAIL_CORNERS);
  pb::PlanDeploymentResponse corners;
  status = Plan(request, &corners);
  ASSERT_TRUE(status.ok()) << status.error_message();

  ExpectSamePlan(full.plan(), corners.plan());
  ASSERT_EQ(full.plan().tasks_size(), corners.plan().tasks_size());
  for (int i = 0; i < full.plan().tasks_size(); ++i) {
    const pb::Task& a = full.plan().tasks(i);
    const pb::Task& b = corners.plan().tasks(i);
    EXPECT_EQ(a.start_s(), b.start_s()) << i;
    EXPECT_EQ(a.end_s(), b.end_s()) << i;
    EXPECT_NEAR(PathLength(a.path()), PathLength(b.path()), 1e-6) << i;
  }
  const int full_points = PathPoints(full.plan());
  const int corner_points = PathPoints(corners.plan());
  const size_t full_bytes = full.ByteSizeLong();
  const size_t corner_bytes = corners.ByteSizeLong();
  std::printf("[path_detail] path points %d full, %d corners; response %zu vs %zu bytes\n", full_points,
              corner_points, full_bytes, corner_bytes);
  EXPECT_LT(corner_points, full_points);
  ASSERT_LT(corner_bytes, full_bytes);

  // The plan validator accepts the corner plan.
  ASSERT_OK_AND_ASSIGN(const relayplan::Plan plan, api::FromProto(corners.plan()));
  ASSERT_OK_AND_ASSIGN(const RelayTree tree, api::FromProto(corners.tree()));
  std::vector<Robot> robots;
  for (const pb::Robot& robot : request.robots()) robots.push_back({robot.id(), api::FromProto(robot.start_position())});
  MissionOptions mission;
  mission.speed_mps = request.speed_mps();
  mission.execution = plan.execution;
  const LineOfSightModel model = LineOfSightModel::Create(request.comm_range_m()).value();
  EXPECT_OK(ValidatePlan(DefaultMap(), model, tree, robots, mission, plan));

  // A server whose limit lies between the two responses (and above the
  // request with its grid).
  request.set_path_detail(pb::PATH_DETAIL_FULL);
  *request.mutable_map()->mutable_grid() = DefaultMapMessage();
  const int64_t limit = static_cast<int64_t>((full_bytes + corner_bytes) / 2);
  ASSERT_GT(limit, static_cast<int64_t>(request.ByteSizeLong()) + 1024);
  ServerProcess small({absl::StrCat("--max_message_bytes=", limit)}, /*metrics=*/false);
  ASSERT_TRUE(small.ok()) << small.log();
  auto stub = pb::DeploymentPlanner::NewStub(grpc::CreateChannel(small.address(), grpc::InsecureChannelCredentials()));
  pb::PlanDeploymentResponse refused;
  auto context = ContextWithDeadline(kCall);
  status = stub->PlanDeployment(context.get(), request, &refused);
  ASSERT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << status.error_message();
  EXPECT_THAT(status.error_message(), HasSubstr("path_detail=PATH_DETAIL_CORNERS"));
  const auto wire = ParseRpcStatus(status.error_details());
  ASSERT_TRUE(wire.has_value());
  const auto info = FindDetail<google::rpc::ErrorInfo>(*wire);
  ASSERT_TRUE(info.has_value());
  EXPECT_EQ(info->reason(), error_reason::kResponseTooLarge);
  EXPECT_EQ(info->metadata().at("smaller_with"), "path_detail=PATH_DETAIL_CORNERS");
  EXPECT_EQ(info->metadata().at("maximum"), absl::StrCat(limit));

  request.set_path_detail(pb::PATH_DETAIL_CORNERS);
  pb::PlanDeploymentResponse fits;
  context = ContextWithDeadline(kCall);
  status = stub->PlanDeployment(context.get(), request, &fits);
  ASSERT_TRUE(status.ok()) << status.error_message();
  ExpectSamePlan(corners.plan(), fits.plan());
  EXPECT_EQ(PathPoints(fits.plan()), corner_points);
}

TEST_F(PlanningTest, ConcurrentMixedLoadWithinTheMemoryBound) {
  const int clients = 8;
  const int per_client = kSanitized ? 8 : 50;
  std::atomic<int> failures{0};
  std::atomic<int> done{0};
  std::mutex mutex;
  std::string first_failure;
  std::vector<std::thread> threads;
  const auto start = std::chrono::steady_clock::now();
  for (int c = 0; c < clients; ++c) {
    threads.emplace_back([&, c] {
      auto stub = pb::DeploymentPlanner::NewStub(
          grpc::CreateChannel(server_->address(), grpc::InsecureChannelCredentials()));
      for (int i = 0; i < per_client; ++i) {
        const int kind = (c + i) % 4;
        const int goals = kSanitized ? 20 + 10 * ((c + i) % 3) : 50 + 50 * ((c * 7 + i) % 4);  // 50..200
        const uint64_t seed = 100 + c * 1000 + i;
        grpc::Status status;
        if (kind == 3) {
          pb::PlanDeploymentRequest request =
              DefaultScenario(goals, 20, seed, pb::STRATEGY_S2_REQUIRED_RELAYS, false);
          const Chained chained = RunChained(*stub, request, pb::STRATEGY_C4_DISTANCE_LEVEL_LOWEST_CHAINS);
          if (!chained.allocate.has_plan()) status = grpc::Status(grpc::StatusCode::INTERNAL, "chained failed");
        } else if (kind == 1) {
          const pb::PlanDeploymentRequest plan = DefaultScenario(goals, 20, seed, pb::STRATEGY_S2_REQUIRED_RELAYS, false);
          pb::ComputeRelayTreeRequest request;
          *request.mutable_map() = plan.map();
          *request.mutable_base_station() = plan.base_station();
          *request.mutable_goals() = plan.goals();
          pb::ComputeRelayTreeResponse response;
          auto context = ContextWithDeadline(kCall);
          status = stub->ComputeRelayTree(context.get(), request, &response);
        } else {
          const pb::Strategy strategy =
              kind == 0 ? pb::STRATEGY_C1_RELAY_LEVEL_LOWEST_CHAINS : pb::STRATEGY_S2_REQUIRED_RELAYS;
          pb::PlanDeploymentResponse response;
          auto context = ContextWithDeadline(kCall);
          status = stub->PlanDeployment(context.get(), DefaultScenario(goals, 20, seed, strategy, false), &response);
        }
        if (!status.ok()) {
          ++failures;
          std::lock_guard<std::mutex> lock(mutex);
          if (first_failure.empty()) first_failure = status.error_message();
        }
        ++done;
      }
    });
  }
  int64_t peak_kib = 0;
  while (done.load() < clients * per_client) {
    peak_kib = std::max(peak_kib, testing::ResidentKib(server_->pid()));
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  for (auto& thread : threads) thread.join();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  peak_kib = std::max(peak_kib, testing::ResidentKib(server_->pid()));
  EXPECT_EQ(failures.load(), 0) << first_failure;
  // The bound: the field cache (--cache_bytes) plus a margin of 512 MiB for
  // what is not in it: fields held by the eight requests in flight beyond
  // the bound (a field in use is never freed under its holder), the map
  // cache (one 75 KB map here), gRPC buffers, per-request state and the
  // allocator's per-thread arenas. Measured: about 330-600 MiB.
  const int64_t bound_kib = (int64_t{kCacheMib} + 512) * 1024;
  std::printf("[load] %d calls in %.2f s; peak server RSS %.1f MiB (bound %.0f MiB)\n", clients * per_client, seconds,
              peak_kib / 1024.0, bound_kib / 1024.0);
  if (!kSanitized) {
    EXPECT_LE(peak_kib, bound_kib);
  }
}

// --auto_local_search=false: AUTO compares the 17 strategies in both modes
// only, so LS is neither chosen nor among the runners-up.
TEST(PlanningAutoOptionsTest, AutoWithoutLocalSearchComparesTheSeventeenStrategiesOnly) {
  ServerProcess server({"--auto_local_search=false"}, /*metrics=*/false);
  ASSERT_TRUE(server.ok()) << server.log();
  auto channel = grpc::CreateChannel(server.address(), grpc::InsecureChannelCredentials());
  const pb::PlanDeploymentRequest request = DefaultScenario(Goals(80), 10, 3, pb::STRATEGY_UNSPECIFIED, true);
  pb::PlanDeploymentResponse response;
  auto context = ContextWithDeadline(kCall);
  const grpc::Status status = pb::DeploymentPlanner::NewStub(channel)->PlanDeployment(context.get(), request, &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_TRUE(response.automatic());
  EXPECT_NE(response.chosen_strategy(), pb::STRATEGY_LS_LOCAL_SEARCH);
  EXPECT_EQ(response.runners_up_size(), 33);  // 17 strategies in both modes, less the chosen pair
  for (const pb::StrategyOutcome& outcome : response.runners_up()) {
    EXPECT_NE(outcome.strategy(), pb::STRATEGY_LS_LOCAL_SEARCH);
  }
}

TEST(PlanningDrainTest, SigtermDuringLoadFinishesInFlightCallsAndExitsZero) {
  // The drain delay is the window in which a call sent before the signal
  // still reaches the server (it accepts calls until the delay ends): 2 s,
  // so that a loaded machine does not decide the outcome.
  ServerProcess server({"--drain_delay_s=2", "--drain_grace_s=20", "--max_concurrent_solves=8"},
                       /*metrics=*/false);
  ASSERT_TRUE(server.ok()) << server.log();
  auto channel = grpc::CreateChannel(server.address(), grpc::InsecureChannelCredentials());
  {
    pb::PlanDeploymentRequest warm = DefaultScenario(5, 2, 1, pb::STRATEGY_S1_CLUSTER_DISTANCE, true);
    warm.set_validate_only(true);
    pb::PlanDeploymentResponse response;
    auto context = ContextWithDeadline(kCall);
    ASSERT_TRUE(pb::DeploymentPlanner::NewStub(channel)->PlanDeployment(context.get(), warm, &response).ok());
  }
  struct Outcome {
    std::chrono::steady_clock::time_point start;
    grpc::Status status;
  };
  std::mutex mutex;
  std::vector<Outcome> outcomes;
  std::atomic<bool> stop{false};
  std::vector<std::thread> threads;
  for (int c = 0; c < 4; ++c) {
    threads.emplace_back([&, c] {
      auto stub = pb::DeploymentPlanner::NewStub(channel);
      for (int i = 0; !stop.load() && i < 200; ++i) {
        const pb::PlanDeploymentRequest request =
            DefaultScenario(Goals(100), 10, 50 + c * 100 + i, pb::STRATEGY_C1_RELAY_LEVEL_LOWEST_CHAINS, false);
        pb::PlanDeploymentResponse response;
        auto context = ContextWithDeadline(kCall);
        Outcome outcome{std::chrono::steady_clock::now(), {}};
        outcome.status = stub->PlanDeployment(context.get(), request, &response);
        std::lock_guard<std::mutex> lock(mutex);
        outcomes.push_back(outcome);
        if (!outcome.status.ok()) break;
      }
    });
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(kSanitized ? 4000 : 1500));
  const auto signalled = std::chrono::steady_clock::now();
  server.Signal(SIGTERM);
  const std::optional<int> exit_code = server.WaitForExit(std::chrono::seconds(30));
  stop = true;
  for (auto& thread : threads) thread.join();
  ASSERT_TRUE(exit_code.has_value()) << "the server did not exit";
  EXPECT_EQ(*exit_code, 0) << server.log();

  int in_flight_ok = 0;
  for (const Outcome& outcome : outcomes) {
    // A call sent before the signal was in flight or done: it must have
    // completed.
    if (outcome.start < signalled) {
      EXPECT_TRUE(outcome.status.ok()) << outcome.status.error_message();
      ++in_flight_ok;
    }
  }
  EXPECT_GT(in_flight_ok, 0);
  // After the exit, new calls are refused.
  pb::PlanDeploymentResponse response;
  auto context = ContextWithDeadline(std::chrono::seconds(2));
  const grpc::Status after = pb::DeploymentPlanner::NewStub(channel)->PlanDeployment(
      context.get(), DefaultScenario(10, 2, 1, pb::STRATEGY_C1_RELAY_LEVEL_LOWEST_CHAINS, false), &response);
  EXPECT_EQ(after.error_code(), grpc::StatusCode::UNAVAILABLE) << after.error_message();
}

}  // namespace
}  // namespace relayplan
