#include "proto/api/json.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "relayplan/v1/planner_service.pb.h"
#include "tests/testing/status_matchers.h"

namespace relayplan::api {
namespace {

using ::relayplan::testing::StatusIs;
using ::testing::HasSubstr;

TEST(JsonTest, ProtoNamesDefaultsAndNumbers) {
  relayplan::v1::RelayTree tree;
  tree.set_map_digest(std::string(64, 'a'));
  auto* cluster = tree.add_clusters();
  cluster->set_relays_required(3);
  cluster->add_goal_indices(0);
  ASSERT_OK_AND_ASSIGN(std::string json, ToJson(tree, /*pretty=*/false));
  EXPECT_THAT(json, HasSubstr("\"map_digest\":\"aaaa"));
  EXPECT_THAT(json, HasSubstr("\"relays_required\":3"));    // int32: a number, not a string
  EXPECT_THAT(json, HasSubstr("\"unknown_is_free\":false"));  // defaults printed
  EXPECT_THAT(json, HasSubstr("\"comm_range_m\":0"));

  relayplan::v1::RelayTree back;
  ASSERT_OK(FromJson(json, back));
  EXPECT_EQ(back.SerializeAsString(), tree.SerializeAsString());
}

TEST(JsonTest, EnumsPrintByName) {
  relayplan::v1::PlanDeploymentRequest request;
  request.set_strategy(relayplan::v1::STRATEGY_C1_RELAY_LEVEL_LOWEST_CHAINS);
  ASSERT_OK_AND_ASSIGN(std::string json, ToJson(request));
  EXPECT_THAT(json, HasSubstr("\"STRATEGY_C1_RELAY_LEVEL_LOWEST_CHAINS\""));
}

TEST(JsonTest, UnknownFieldsAreRefused) {
  relayplan::v1::RelayTree tree;
  EXPECT_THAT(FromJson(R"({"map_digest":"x","no_such_field":1})", tree),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("RelayTree")));
}

}  // namespace
}  // namespace relayplan::api
