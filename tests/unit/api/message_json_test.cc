// MessageToJsonFast (proto/message_json.h): exact output on small messages,
// and the same message back through protobuf's own JSON parser.
#include "proto/message_json.h"

#include <cmath>
#include <limits>
#include <memory>

#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "google/protobuf/dynamic_message.h"
#include "google/protobuf/util/json_util.h"
#include "google/protobuf/util/message_differencer.h"
#include "google/rpc/error_details.pb.h"
#include "gtest/gtest.h"
#include "relayplan/v1/planner_service.pb.h"

namespace relayplan {
namespace {

namespace v1 = relayplan::v1;

template <typename T>
T RoundTrip(const T& message) {
  T back;
  const auto status = google::protobuf::util::JsonStringToMessage(MessageToJsonFast(message), &back);
  EXPECT_TRUE(status.ok()) << status.ToString() << "\n" << MessageToJsonFast(message);
  return back;
}

TEST(MessageJsonTest, ScalarsDefaultsEnumsAndNames) {
  v1::Point2 point;
  EXPECT_EQ(MessageToJsonFast(point), R"({"x":0,"y":0})");
  point.set_x(22.9);
  point.set_y(-0.1);
  EXPECT_EQ(MessageToJsonFast(point), R"({"x":22.9,"y":-0.1})");
  v1::StrategyOutcome outcome;
  outcome.set_strategy(v1::STRATEGY_C1_RELAY_LEVEL_LOWEST_CHAINS);
  outcome.set_mission_time_s(1.5);
  outcome.set_error("a \"quoted\"\nline <b>");
  EXPECT_EQ(MessageToJsonFast(outcome),
            R"({"strategy":"STRATEGY_C1_RELAY_LEVEL_LOWEST_CHAINS","ok":false,"mission_time_s":1.5,)"
            R"("error":"a \"quoted\"\nline \u003cb\u003e","execution":"EXECUTION_MODE_UNSPECIFIED"})");
}

TEST(MessageJsonTest, PointsPrintAlikeThroughTheFastPathAndReflection) {
  v1::Point2 point;
  point.set_x(1e-300);
  point.set_y(-0.0);
  google::protobuf::DynamicMessageFactory factory;
  std::unique_ptr<google::protobuf::Message> dynamic(factory.GetPrototype(v1::Point2::descriptor())->New());
  const google::protobuf::Reflection& reflection = *dynamic->GetReflection();
  reflection.SetDouble(dynamic.get(), v1::Point2::descriptor()->FindFieldByName("x"), 1e-300);
  reflection.SetDouble(dynamic.get(), v1::Point2::descriptor()->FindFieldByName("y"), -0.0);
  EXPECT_EQ(MessageToJsonFast(point), R"({"x":1e-300,"y":-0})");
  EXPECT_EQ(MessageToJsonFast(*dynamic), MessageToJsonFast(point));  // not a v1::Point2: the reflection walk
}

TEST(MessageJsonTest, UnsetMessagesAndOneofsAreLeftOutRepeatedArePrinted) {
  v1::Segment segment;
  segment.set_role(v1::ROLE_RELAY);
  EXPECT_EQ(MessageToJsonFast(segment), R"({"role":"ROLE_RELAY","cluster":0})");
  segment.mutable_stay()->set_from_s(2.0);
  EXPECT_EQ(MessageToJsonFast(segment),
            R"({"stay":{"from_s":2,"to_s":0},"role":"ROLE_RELAY","cluster":0})");
  v1::Leg leg;
  EXPECT_EQ(MessageToJsonFast(leg), R"({"path":[],"start_s":0,"end_s":0})");
}

TEST(MessageJsonTest, BytesDurationMapsAndSpecialDoubles) {
  v1::ComputeRelayTreeRequest request;
  v1::OccupancyGrid* grid = request.mutable_map()->mutable_grid();
  grid->set_width(2);
  grid->set_height(1);
  grid->set_data(std::string("\x00\xff", 2));
  request.mutable_timeout()->set_seconds(2);
  request.mutable_timeout()->set_nanos(500000000);
  request.set_comm_range_m(std::numeric_limits<double>::infinity());
  const std::string json = MessageToJsonFast(request);
  EXPECT_THAT(json, ::testing::HasSubstr(R"("data":"AP8=")"));
  EXPECT_THAT(json, ::testing::HasSubstr(R"("timeout":"2.500s")"));
  EXPECT_THAT(json, ::testing::HasSubstr(R"("comm_range_m":"Infinity")"));
  const v1::ComputeRelayTreeRequest back = RoundTrip(request);
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(back, request));

  google::rpc::ErrorInfo info;
  info.set_reason("LIMIT_EXCEEDED");
  (*info.mutable_metadata())["limit"] = "max_goals";
  EXPECT_EQ(MessageToJsonFast(info), R"({"reason":"LIMIT_EXCEEDED","domain":"","metadata":{"limit":"max_goals"}})");
  v1::Point2 nan;
  nan.set_x(std::nan(""));
  EXPECT_EQ(MessageToJsonFast(nan), R"({"x":"NaN","y":0})");
}

TEST(MessageJsonTest, ResponseRoundTripsThroughProtobufsParser) {
  v1::PlanDeploymentResponse response;
  v1::Plan* plan = response.mutable_plan();
  plan->set_map_digest(std::string(64, 'a'));
  plan->set_mission_time_s(4873.162345678901);
  for (int r = 0; r < 3; ++r) {
    v1::RobotSchedule* robot = plan->add_robots();
    robot->set_robot_id(absl::StrCat("r", r));
    v1::Leg* leg = robot->add_segments()->mutable_leg();
    for (int k = 0; k < 5; ++k) {
      v1::Point2* p = leg->add_path();
      p->set_x(0.1 * k + r / 3.0);
      p->set_y(1e-7 * k);
    }
    leg->set_end_s(1.0 / 3.0);
  }
  response.set_chosen_strategy(v1::STRATEGY_S3_DISTANCE_X_RELAYS);
  response.add_runners_up()->set_error("budget");
  response.mutable_metrics()->add_stages()->set_stage("relay_tree");
  const v1::PlanDeploymentResponse back = RoundTrip(response);
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(back, response));
}

}  // namespace
}  // namespace relayplan
