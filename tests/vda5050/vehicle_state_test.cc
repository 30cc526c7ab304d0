// ParseVehicleState (dispatch/vehicle_state.h): the fields of a VDA 5050 2.0
// state message the dispatcher acts on, and bad input named by field.
#include "dispatch/vehicle_state.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"

namespace relayplan::dispatch {
namespace {

using ::relayplan::testing::IsOk;
using ::relayplan::testing::StatusIs;
using ::testing::HasSubstr;

TEST(ParseVehicleState, ReadsOrderProgressPositionActionsAndErrors) {
  auto state = ParseVehicleState(R"({"headerId":7,"timestamp":"2026-12-17T10:00:00.000Z","version":"2.0.0",
    "manufacturer":"acme","serialNumber":"AGV-1","orderId":"relayplan-r0","orderUpdateId":2,
    "lastNodeId":"t4","lastNodeSequenceId":8,"driving":true,"nodeStates":[],"edgeStates":[],
    "agvPosition":{"x":2.5,"y":-1.25,"theta":1.5,"mapId":"hall","positionInitialized":true},
    "actionStates":[{"actionId":"t3.serve","actionStatus":"FINISHED"},{"actionId":"t9.serve","actionStatus":"WAITING"}],
    "errors":[{"errorType":"orderUpdateError","errorLevel":"WARNING","errorDescription":"stitching"}],
    "batteryState":{"batteryCharge":90,"charging":false},"operatingMode":"AUTOMATIC"})");
  ASSERT_THAT(state.status(), IsOk());
  EXPECT_EQ(state->serial_number, "AGV-1");
  EXPECT_EQ(state->order_id, "relayplan-r0");
  EXPECT_EQ(state->order_update_id, 2);
  EXPECT_EQ(state->last_node_id, "t4");
  EXPECT_EQ(state->last_node_sequence_id, 8);
  EXPECT_TRUE(state->driving);
  EXPECT_TRUE(state->has_position);
  EXPECT_EQ(state->x, 2.5);
  EXPECT_EQ(state->y, -1.25);
  EXPECT_EQ(state->theta, 1.5);
  EXPECT_EQ(state->map_id, "hall");
  ASSERT_EQ(state->action_states.size(), 2u);
  EXPECT_EQ(state->action_states[0].action_id, "t3.serve");
  EXPECT_EQ(state->action_states[0].action_status, "FINISHED");
  EXPECT_EQ(state->action_states[1].action_status, "WAITING");
  ASSERT_EQ(state->errors.size(), 1u);
  EXPECT_EQ(state->errors[0].error_type, "orderUpdateError");
  EXPECT_EQ(state->errors[0].error_level, "WARNING");
  EXPECT_EQ(state->errors[0].error_description, "stitching");
}

TEST(ParseVehicleState, MissingFieldsKeepDefaults) {
  auto state = ParseVehicleState(R"({"serialNumber":"AGV-2","orderId":""})");
  ASSERT_THAT(state.status(), IsOk());
  EXPECT_EQ(state->order_update_id, 0);
  EXPECT_FALSE(state->has_position);
  EXPECT_TRUE(state->action_states.empty());
}

TEST(ParseVehicleState, BadInputNamesTheField) {
  EXPECT_THAT(ParseVehicleState("not json").status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("state: not a JSON object")));
  EXPECT_THAT(ParseVehicleState(R"({"lastNodeSequenceId":2.5})").status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("lastNodeSequenceId: not a 32-bit integer")));
  EXPECT_THAT(ParseVehicleState(R"({"orderId":3})").status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("orderId: not a string")));
  EXPECT_THAT(ParseVehicleState(R"({"agvPosition":{"x":"a"}})").status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("agvPosition.x: not a finite number")));
  EXPECT_THAT(ParseVehicleState(R"({"actionStates":{}})").status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("actionStates: not an array")));
  EXPECT_THAT(ParseVehicleState(R"({"errors":[1]})").status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("errors[0]: not an object")));
  EXPECT_THAT(ParseVehicleState(R"({"driving":"yes"})").status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("driving: not a boolean")));
}

}  // namespace
}  // namespace relayplan::dispatch
