#include "client/eval_command.h"

#include <set>
#include <string>
#include <vector>

#include "client/cli_flags.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"

namespace relayplan::client {
namespace {

using ::relayplan::testing::StatusIs;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

const std::set<std::string> kBoolean = {"help", "json", "quiet"};

absl::StatusOr<eval::EvalConfig> ConfigOf(const std::vector<std::string>& args) {
  auto flags = CliFlags::Parse(args, EvalCommandFlags(), kBoolean, "relayctl eval");
  if (!flags.ok()) return flags.status();
  return EvalConfigFromFlags(*flags);
}

TEST(EvalCommandTest, WithoutAConfigRunsThePapersGrid) {
  ASSERT_OK_AND_ASSIGN(const eval::EvalConfig config, ConfigOf({"--out", "x.csv"}));
  ASSERT_EQ(config.maps.size(), 1u);
  EXPECT_EQ(config.maps[0].name, "office");
  EXPECT_THAT(config.maps[0].base_stations, ElementsAre("extreme", "centre"));
  EXPECT_THAT(config.robots, ElementsAre(5, 10, 20, 50));
  EXPECT_THAT(config.goals, ElementsAre(100, 200, 500));
  EXPECT_EQ(config.seeds.size(), 10u);
  EXPECT_TRUE(config.strategies.empty());  // S1…C9 and AUTO
  EXPECT_DOUBLE_EQ(config.speed_mps, 0.2);
  EXPECT_DOUBLE_EQ(config.range_m, 10.0);
}

TEST(EvalCommandTest, FlagsReplaceFieldsOfTheConfig) {
  ASSERT_OK_AND_ASSIGN(const eval::EvalConfig config,
                       ConfigOf({"--out", "x.csv", "--maps", "office,room=maps/room.map,maps/avz.yaml", "--bs",
                                 "centre", "--robots", "5,10", "--goals", "50", "--seeds", "1-3,7", "--strategies",
                                 "C1,auto", "--threads", "1", "--range-m", "8", "--tour-budget-ms", "200"}));
  ASSERT_EQ(config.maps.size(), 3u);
  EXPECT_EQ(config.maps[0].file, "default");
  EXPECT_EQ(config.maps[1].name, "room");
  EXPECT_EQ(config.maps[1].file, "maps/room.map");
  EXPECT_EQ(config.maps[2].name, "avz");
  for (const eval::EvalMap& map : config.maps) EXPECT_THAT(map.base_stations, ElementsAre("centre"));
  EXPECT_THAT(config.robots, ElementsAre(5, 10));
  EXPECT_THAT(config.goals, ElementsAre(50));
  EXPECT_THAT(config.seeds, ElementsAre(1u, 2u, 3u, 7u));
  ASSERT_EQ(config.strategies.size(), 2u);
  EXPECT_EQ(eval::EvalStrategyName(config.strategies[0]), "C1");
  EXPECT_EQ(eval::EvalStrategyName(config.strategies[1]), "AUTO");
  EXPECT_EQ(config.threads, 1);
  EXPECT_DOUBLE_EQ(config.range_m, 8.0);
  EXPECT_EQ(config.tour_budget, std::chrono::milliseconds(200));
}

TEST(EvalCommandTest, BadFlagsNameTheFlag) {
  EXPECT_THAT(ConfigOf({"--seeds", "3-1"}), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("--seeds")));
  EXPECT_THAT(ConfigOf({"--robots", "5,0"}), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("--robots")));
  EXPECT_THAT(ConfigOf({"--strategies", "S9"}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("--strategies[0]: unknown strategy 'S9'")));
  EXPECT_THAT(ConfigOf({"--executions", "fast"}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("--executions")));
  EXPECT_THAT(ConfigOf({"--speed-mps", "-1"}), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("speed_mps")));
  EXPECT_THAT(ConfigOf({"--config", "no/such/file.yaml"}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("no/such/file.yaml")));
  auto flags = CliFlags::Parse({"--robots", "5"}, EvalCommandFlags(), kBoolean, "relayctl eval");
  ASSERT_OK(flags.status());
  EXPECT_THAT(RunEvalCommand(*flags), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("--out: required")));
}

}  // namespace
}  // namespace relayplan::client
