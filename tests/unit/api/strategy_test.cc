#include "proto/api/strategy.h"

#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"

namespace relayplan::api {
namespace {

using ::relayplan::testing::StatusIs;
using ::testing::HasSubstr;

TEST(StrategyTest, ShortNamesRoundTripForEveryValue) {
  const google::protobuf::EnumDescriptor* descriptor = relayplan::v1::Strategy_descriptor();
  int named = 0;
  for (int i = 0; i < descriptor->value_count(); ++i) {
    const auto strategy = static_cast<relayplan::v1::Strategy>(descriptor->value(i)->number());
    if (strategy == relayplan::v1::STRATEGY_UNSPECIFIED) continue;
    const std::string_view short_name = StrategyShortName(strategy);
    ASSERT_FALSE(short_name.empty()) << descriptor->value(i)->name();
    ASSERT_OK_AND_ASSIGN(relayplan::v1::Strategy parsed, ParseStrategy(short_name));
    EXPECT_EQ(parsed, strategy);
    ASSERT_OK_AND_ASSIGN(relayplan::v1::Strategy by_enum_name, ParseStrategy(descriptor->value(i)->name()));
    EXPECT_EQ(by_enum_name, strategy);
    ++named;
  }
  EXPECT_EQ(named, 19);  // AUTO + S1..S8 + C1..C9 + LS
}

TEST(StrategyTest, ParsesCaseInsensitivelyAndWithoutPrefix) {
  EXPECT_EQ(ParseStrategy("s3").value(), relayplan::v1::STRATEGY_S3_DISTANCE_X_RELAYS);
  EXPECT_EQ(ParseStrategy("AUTO").value(), relayplan::v1::STRATEGY_AUTO);
  EXPECT_EQ(ParseStrategy("c1_relay_level_lowest_chains").value(), relayplan::v1::STRATEGY_C1_RELAY_LEVEL_LOWEST_CHAINS);
  EXPECT_EQ(StrategyShortName(relayplan::v1::STRATEGY_C9_RELAY_DISTANCE_LEVEL_MOST_PRIMARIES), "C9");
}

TEST(StrategyTest, RefusesUnknownNames) {
  EXPECT_THAT(ParseStrategy("S9"), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("S1..S8")));
  EXPECT_THAT(ParseStrategy(""), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("unknown strategy")));
  EXPECT_THAT(ParseStrategy("STRATEGY_UNSPECIFIED"), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("unknown")));
}

TEST(StrategyTest, Families) {
  EXPECT_TRUE(IsSequentialStrategy(relayplan::v1::STRATEGY_S1_CLUSTER_DISTANCE));
  EXPECT_TRUE(IsSequentialStrategy(relayplan::v1::STRATEGY_S8_DISTANCE_X_PRIMARIES_X_WORST_COST));
  EXPECT_FALSE(IsSequentialStrategy(relayplan::v1::STRATEGY_AUTO));
  EXPECT_TRUE(IsConcurrentStrategy(relayplan::v1::STRATEGY_C1_RELAY_LEVEL_LOWEST_CHAINS));
  EXPECT_TRUE(IsConcurrentStrategy(relayplan::v1::STRATEGY_C9_RELAY_DISTANCE_LEVEL_MOST_PRIMARIES));
  EXPECT_FALSE(IsConcurrentStrategy(relayplan::v1::STRATEGY_S8_DISTANCE_X_PRIMARIES_X_WORST_COST));
}

}  // namespace
}  // namespace relayplan::api

namespace relayplan::api {
namespace {

TEST(StrategyConversionTest, EveryCoreStrategyRoundTrips) {
  for (const Strategy strategy : AllStrategies()) {
    const relayplan::v1::Strategy wire = ToProto(strategy);
    EXPECT_EQ(StrategyShortName(wire), ::relayplan::StrategyShortName(strategy));
    EXPECT_EQ(IsSequentialStrategy(wire), IsSequential(strategy));
    EXPECT_EQ(FromProto(wire), strategy);
  }
  EXPECT_EQ(FromProto(relayplan::v1::STRATEGY_AUTO), std::nullopt);
  EXPECT_EQ(FromProto(relayplan::v1::STRATEGY_UNSPECIFIED), std::nullopt);
  EXPECT_EQ(FromProto(static_cast<relayplan::v1::Strategy>(99)), std::nullopt);
}

TEST(StrategyConversionTest, GraphKindAndPolicyFollowTheStrategy) {
  EXPECT_EQ(ToProto(GraphKindOf(Strategy::kC1RelayLevelLowestChains)), relayplan::v1::CLUSTER_GRAPH_KIND_RELAY_LEVEL);
  EXPECT_EQ(ToProto(PolicyOf(Strategy::kC1RelayLevelLowestChains)), relayplan::v1::CHAIN_POLICY_LOWEST_LEVEL_CHAINS);
  EXPECT_EQ(ToProto(GraphKindOf(Strategy::kC5DistanceLevelMostChains)),
            relayplan::v1::CLUSTER_GRAPH_KIND_DISTANCE_LEVEL);
  EXPECT_EQ(ToProto(PolicyOf(Strategy::kC5DistanceLevelMostChains)), relayplan::v1::CHAIN_POLICY_MOST_CHAINS);
  EXPECT_EQ(ToProto(GraphKindOf(Strategy::kC9RelayDistanceLevelMostPrimaries)),
            relayplan::v1::CLUSTER_GRAPH_KIND_RELAY_DISTANCE_LEVEL);
  EXPECT_EQ(ToProto(PolicyOf(Strategy::kC9RelayDistanceLevelMostPrimaries)),
            relayplan::v1::CHAIN_POLICY_MOST_PRIMARIES);
}

}  // namespace
}  // namespace relayplan::api
