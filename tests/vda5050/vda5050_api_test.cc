// PlanDeployment with vda5050.include_orders through the real server binary
// on 127.0.0.1: one VDA 5050 order per robot with tasks, built from the plan
// the server returns, with the map digest or the requested mapId, and bad
// options refused with INVALID_ARGUMENT naming the field.
#include <memory>
#include <string>

#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "grpcpp/grpcpp.h"
#include "gtest/gtest.h"
#include "google/rpc/error_details.pb.h"
#include "proto/status_details.h"
#include "relayplan/v1/planner_service.grpc.pb.h"
#include "tests/integration/server_process.h"

namespace relayplan {
namespace {

namespace pb = relayplan::v1;
using ::testing::HasSubstr;

// A corridor of 1 m cells, 40 long: the BS at its west end, a goal 35 m away
// (range 10 m needs relays), a second goal beside the BS.
pb::PlanDeploymentRequest CorridorRequest() {
  pb::PlanDeploymentRequest request;
  pb::OccupancyGrid* grid = request.mutable_map()->mutable_grid();
  grid->set_width(40);
  grid->set_height(3);
  grid->set_resolution_m(1.0);
  std::string data(120, static_cast<char>(100));
  for (int x = 0; x < 40; ++x) data[40 + x] = 0;
  grid->set_data(data);
  request.mutable_base_station()->set_x(0.5);
  request.mutable_base_station()->set_y(1.5);
  pb::Goal* far = request.add_goals();
  far->set_id("far");
  far->mutable_position()->set_x(35.5);
  far->mutable_position()->set_y(1.5);
  pb::Goal* near = request.add_goals();
  near->set_id("near");
  near->mutable_position()->set_x(3.5);
  near->mutable_position()->set_y(1.5);
  for (int i = 0; i < 5; ++i) {
    pb::Robot* robot = request.add_robots();
    robot->set_id(absl::StrCat("agv", i));
    robot->mutable_start_position()->set_x(0.5);
    robot->mutable_start_position()->set_y(1.5);
  }
  request.set_comm_range_m(10.0);
  request.set_speed_mps(1.0);
  request.set_service_time_s(4.0);
  request.set_strategy(pb::STRATEGY_S1_CLUSTER_DISTANCE);
  request.mutable_vda5050()->set_include_orders(true);
  return request;
}

const google::protobuf::Value& Field(const google::protobuf::Struct& object, const std::string& key) {
  static const google::protobuf::Value missing;
  auto it = object.fields().find(key);
  return it == object.fields().end() ? missing : it->second;
}

class Vda5050ApiTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(server_.ok()) << server_.log();
    stub_ = pb::DeploymentPlanner::NewStub(
        grpc::CreateChannel(server_.address(), grpc::InsecureChannelCredentials()));
  }

  grpc::Status Plan(const pb::PlanDeploymentRequest& request, pb::PlanDeploymentResponse& response) {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
    return stub_->PlanDeployment(&context, request, &response);
  }

  testing::ServerProcess server_{{}};
  std::unique_ptr<pb::DeploymentPlanner::Stub> stub_;
};

TEST_F(Vda5050ApiTest, OneOrderPerWorkingRobotWithTheDigestAsMapId) {
  pb::PlanDeploymentResponse response;
  const grpc::Status status = Plan(CorridorRequest(), response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  const pb::Plan& plan = response.plan();
  ASSERT_EQ(plan.services_size(), 2);
  int working = 0;
  for (const pb::RobotSchedule& robot : plan.robots()) {
    bool has_task = false;
    for (const pb::Task& task : plan.tasks()) has_task = has_task || task.robot_id() == robot.robot_id();
    working += has_task ? 1 : 0;
  }
  ASSERT_EQ(response.vda5050_orders_size(), working);
  int serve_actions = 0;
  int horizon_orders = 0;
  for (const pb::Vda5050Order& order : response.vda5050_orders()) {
    const google::protobuf::Struct& o = order.order();
    EXPECT_EQ(Field(o, "orderId").string_value(), "relayplan-" + order.robot_id());
    EXPECT_EQ(Field(o, "serialNumber").string_value(), order.robot_id());
    EXPECT_EQ(Field(o, "manufacturer").string_value(), "relayplan");
    EXPECT_EQ(Field(o, "version").string_value(), "2.0.0");
    EXPECT_EQ(Field(o, "orderUpdateId").number_value(), 0.0);
    const auto& nodes = Field(o, "nodes").list_value().values();
    const auto& edges = Field(o, "edges").list_value().values();
    ASSERT_GE(nodes.size(), 2);
    EXPECT_EQ(edges.size(), nodes.size() - 1);
    const google::protobuf::Struct& first = nodes[0].struct_value();
    EXPECT_EQ(Field(first, "nodeId").string_value(), order.robot_id() + ".start");
    EXPECT_TRUE(Field(first, "released").bool_value());
    const google::protobuf::Struct& position = Field(first, "nodePosition").struct_value();
    EXPECT_EQ(Field(position, "x").number_value(), 0.5);
    EXPECT_EQ(Field(position, "y").number_value(), 1.5);
    bool horizon = false;
    for (int i = 0; i < nodes.size(); ++i) {
      const google::protobuf::Struct& node = nodes[i].struct_value();
      EXPECT_EQ(Field(node, "sequenceId").number_value(), 2.0 * i);
      EXPECT_EQ(Field(Field(node, "nodePosition").struct_value(), "mapId").string_value(), plan.map_digest());
      horizon = horizon || !Field(node, "released").bool_value();
      for (const auto& action : Field(node, "actions").list_value().values()) {
        const google::protobuf::Struct& a = action.struct_value();
        EXPECT_EQ(Field(a, "actionType").string_value(), "serve");
        EXPECT_EQ(Field(a, "blockingType").string_value(), "HARD");
        const auto& parameters = Field(a, "actionParameters").list_value().values();
        ASSERT_EQ(parameters.size(), 2);
        EXPECT_EQ(Field(parameters[0].struct_value(), "value").number_value(), 4.0);
        const std::string goal = Field(parameters[1].struct_value(), "value").string_value();
        EXPECT_TRUE(goal == "far" || goal == "near") << goal;
        ++serve_actions;
      }
    }
    horizon_orders += horizon ? 1 : 0;
  }
  EXPECT_EQ(serve_actions, 2);
  // The far goal's visitor, and its relays that wait to go home, start with
  // a horizon.
  EXPECT_GE(horizon_orders, 1);
}

TEST_F(Vda5050ApiTest, RequestedMapIdAndManufacturer) {
  pb::PlanDeploymentRequest request = CorridorRequest();
  request.mutable_vda5050()->set_map_id("floor2");
  request.mutable_vda5050()->set_manufacturer("acme");
  request.mutable_vda5050()->set_service_action_type("noop");
  pb::PlanDeploymentResponse response;
  ASSERT_TRUE(Plan(request, response).ok());
  ASSERT_GT(response.vda5050_orders_size(), 0);
  const google::protobuf::Struct& o = response.vda5050_orders(0).order();
  EXPECT_EQ(Field(o, "manufacturer").string_value(), "acme");
  const google::protobuf::Struct& node = Field(o, "nodes").list_value().values(0).struct_value();
  EXPECT_EQ(Field(Field(node, "nodePosition").struct_value(), "mapId").string_value(), "floor2");
}

TEST_F(Vda5050ApiTest, NoOrdersUnlessAsked) {
  pb::PlanDeploymentRequest request = CorridorRequest();
  request.clear_vda5050();
  pb::PlanDeploymentResponse response;
  ASSERT_TRUE(Plan(request, response).ok());
  EXPECT_EQ(response.vda5050_orders_size(), 0);
}

TEST_F(Vda5050ApiTest, BadOptionsAreInvalidArgumentNamingTheField) {
  pb::PlanDeploymentRequest request = CorridorRequest();
  request.mutable_vda5050()->set_map_id(std::string(300, 'm'));
  pb::PlanDeploymentResponse response;
  grpc::Status status = Plan(request, response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("vda5050.map_id: at most 256 bytes, got 300"));
  request = CorridorRequest();
  request.mutable_vda5050()->set_service_action_type("a\nb");
  status = Plan(request, response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("vda5050.service_action_type: must not contain control characters"));
}

TEST_F(Vda5050ApiTest, ValidateOnlyChecksTheOptionsBeforeAnyPlanning) {
  pb::PlanDeploymentRequest request = CorridorRequest();
  request.set_validate_only(true);
  request.mutable_vda5050()->set_include_orders(true);
  request.mutable_vda5050()->set_manufacturer(std::string(257, 'x'));
  pb::PlanDeploymentResponse response;
  grpc::Status status = Plan(request, response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("vda5050.manufacturer: at most 256 bytes, got 257"));
  const auto bad_request = ParseRpcStatus(status.error_details());
  ASSERT_TRUE(bad_request.has_value());
  const auto violations = FindDetail<google::rpc::BadRequest>(*bad_request);
  ASSERT_TRUE(violations.has_value());
  ASSERT_EQ(violations->field_violations_size(), 1);
  EXPECT_EQ(violations->field_violations(0).field(), "vda5050.manufacturer");
  request.mutable_vda5050()->set_manufacturer("acme");
  EXPECT_TRUE(Plan(request, response).ok());
  EXPECT_EQ(response.vda5050_orders_size(), 0);  // validate_only plans nothing
}

}  // namespace
}  // namespace relayplan
