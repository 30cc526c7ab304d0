// The request-level conversion (proto/api/request_conversion.h): limits,
// field violations, map resolution and defaults of every RPC's request.
#include "proto/api/request_conversion.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "core/grid/grid_digest.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "proto/api/grid_conversion.h"
#include "proto/api/relay_tree_conversion.h"
#include "proto/status_details.h"
#include "tests/testing/status_matchers.h"
#include "tests/testing/wire_fixtures.h"

namespace relayplan::api {
namespace {

using ::relayplan::testing::ErrorReason;
using ::relayplan::testing::OneGoalTreeRequest;
using ::relayplan::testing::StatusIs;
using ::relayplan::testing::UniformGrid;
using ::relayplan::testing::ViolatedFields;
using ::testing::Contains;
using ::testing::HasSubstr;

TEST(RequestConversionTest, TimeoutValidation) {
  google::protobuf::Duration duration;
  api::ViolationCollector violations;
  EXPECT_EQ(TimeoutFromProto(duration, false, "timeout", violations), std::nullopt);
  EXPECT_EQ(TimeoutFromProto(duration, true, "timeout", violations), std::nullopt);  // zero: no budget
  duration.set_seconds(1);
  duration.set_nanos(500000000);
  EXPECT_EQ(TimeoutFromProto(duration, true, "timeout", violations), std::chrono::milliseconds(1500));
  EXPECT_TRUE(violations.empty());
  duration.set_seconds(-1);
  duration.set_nanos(0);
  EXPECT_EQ(TimeoutFromProto(duration, true, "timeout", violations), std::nullopt);
  duration.set_seconds(1);
  duration.set_nanos(-5);
  EXPECT_EQ(TimeoutFromProto(duration, true, "timeout", violations), std::nullopt);
  ASSERT_EQ(violations.total(), 2u);
  EXPECT_THAT(violations.violations()[0].description, HasSubstr("negative"));
  EXPECT_THAT(violations.violations()[1].description, HasSubstr("not a valid duration"));
}

TEST(RequestConversionTest, ValidRequestResolvesAndCachesTheMap) {
  HeldGrids cache;
  const OccupancyGrid grid = UniformGrid(6, 6);
  ASSERT_OK_AND_ASSIGN(ComputeRelayTreeCall call, FromProto(OneGoalTreeRequest(grid), cache));
  EXPECT_EQ(call.map.grid->digest(), grid.digest());
  EXPECT_FALSE(call.map.cache_hit);
  EXPECT_EQ(call.request.range_m, kDefaultCommRangeM);
  ASSERT_EQ(call.request.goals.size(), 1u);
  EXPECT_EQ(call.request.goals[0].id, "0");

  relayplan::v1::ComputeRelayTreeRequest by_digest = OneGoalTreeRequest(grid);
  by_digest.mutable_map()->set_digest(grid.digest());
  by_digest.mutable_map()->set_unknown_is_free(true);
  ASSERT_OK_AND_ASSIGN(ComputeRelayTreeCall cached, FromProto(by_digest, cache));
  EXPECT_TRUE(cached.map.cache_hit);
  EXPECT_EQ(cached.map.grid->blocking_rule(), BlockingRule::kUnknownIsFree);
}

// A grid sent in full is hashed once per request (for the cache lookup; a new
// grid takes that digest), a grid named by its digest not at all.
TEST(RequestConversionTest, AGridSentInFullIsHashedOnce) {
  HeldGrids cache;
  const OccupancyGrid grid = UniformGrid(6, 6);
  const relayplan::v1::ComputeRelayTreeRequest request = OneGoalTreeRequest(grid);
  uint64_t before = GridDigestsComputed();
  ASSERT_OK_AND_ASSIGN(const ComputeRelayTreeCall first, FromProto(request, cache));
  EXPECT_FALSE(first.map.cache_hit);
  EXPECT_EQ(first.map.grid->digest(), grid.digest());
  EXPECT_EQ(GridDigestsComputed() - before, 1u);

  before = GridDigestsComputed();
  ASSERT_OK_AND_ASSIGN(const ComputeRelayTreeCall again, FromProto(request, cache));
  EXPECT_TRUE(again.map.cache_hit);
  EXPECT_EQ(GridDigestsComputed() - before, 1u);

  relayplan::v1::ComputeRelayTreeRequest by_digest = OneGoalTreeRequest(grid);
  by_digest.mutable_map()->set_digest(grid.digest());
  before = GridDigestsComputed();
  ASSERT_OK_AND_ASSIGN(const ComputeRelayTreeCall named, FromProto(by_digest, cache));
  EXPECT_TRUE(named.map.cache_hit);
  EXPECT_EQ(GridDigestsComputed() - before, 0u);

  // A new grid with the other blocking rule: still one.
  relayplan::v1::ComputeRelayTreeRequest free_unknown = OneGoalTreeRequest(UniformGrid(7, 5, -1));
  free_unknown.mutable_map()->set_unknown_is_free(true);
  before = GridDigestsComputed();
  ASSERT_OK_AND_ASSIGN(const ComputeRelayTreeCall unknown_free, FromProto(free_unknown, cache));
  EXPECT_FALSE(unknown_free.map.cache_hit);
  EXPECT_EQ(unknown_free.map.grid->blocking_rule(), BlockingRule::kUnknownIsFree);
  EXPECT_EQ(GridDigestsComputed() - before, 1u);
}

TEST(RequestConversionTest, OrderOfErrors) {
  HeldGrids cache;
  const OccupancyGrid grid = UniformGrid(6, 6);
  RequestLimits limits;
  limits.max_goals = 1;
  relayplan::v1::ComputeRelayTreeRequest request = OneGoalTreeRequest(grid);
  *request.add_goals() = request.goals(0);
  EXPECT_EQ(ErrorReason(FromProto(request, cache, limits).status()), "LIMIT_EXCEEDED");

  // Field problems come before the missing digest.
  relayplan::v1::ComputeRelayTreeRequest unknown = OneGoalTreeRequest(grid);
  unknown.mutable_map()->set_digest(std::string(64, '0'));
  unknown.mutable_base_station()->set_y(std::numeric_limits<double>::infinity());
  auto status = FromProto(unknown, cache).status();
  EXPECT_THAT(status, StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("base_station.y")));
  unknown.mutable_base_station()->set_y(0.5);
  status = FromProto(unknown, cache).status();
  EXPECT_THAT(status, StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("send the grid")));
  EXPECT_EQ(ErrorReason(status), "MAP_NOT_CACHED");

  // The base station on a blocked cell is checked against the grid.
  OccupancyMessage walls = grid.message();
  walls.data[0] = 100;
  relayplan::v1::ComputeRelayTreeRequest blocked = OneGoalTreeRequest(OccupancyGrid::Create(walls).value());
  status = FromProto(blocked, cache).status();
  EXPECT_THAT(status, StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("blocked cell (0, 0)")));
}

TEST(RequestConversionTest, TreeOfAnotherMapAndBadStrategies) {
  HeldGrids cache;
  const OccupancyGrid grid = UniformGrid(6, 6);
  const OccupancyGrid other = UniformGrid(7, 6);
  RelayTree tree;
  tree.map_digest = other.digest();
  tree.base_station = Point2{0.5, 0.5};
  tree.base_station_cell = GridPosition{0, Cell{0, 0}, Point2{0.5, 0.5}};
  tree.range_m = 10;
  tree.goals = {Goal{"g", Point2{0.5, 0.5}}};
  tree.goal_cells = {0};
  Cluster base;
  base.at_base_station = true;
  base.x_mc = tree.base_station_cell;
  base.goals = {0};
  tree.clusters = {base};

  relayplan::v1::OrderClustersRequest request;
  *request.mutable_map()->mutable_grid() = api::ToProto(grid.message());
  *request.mutable_tree() = api::ToProto(tree);
  request.add_robots()->mutable_start_position()->set_x(0.5);
  request.set_strategy(relayplan::v1::STRATEGY_C1_RELAY_LEVEL_LOWEST_CHAINS);
  absl::Status status = FromProto(request, cache).status();
  EXPECT_THAT(ViolatedFields(status), Contains("tree.map_digest"));

  request.set_strategy(relayplan::v1::STRATEGY_UNSPECIFIED);
  status = FromProto(request, cache).status();
  EXPECT_THAT(status, StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("strategy: is required")));
  request.set_strategy(static_cast<relayplan::v1::Strategy>(99));
  status = FromProto(request, cache).status();
  EXPECT_THAT(status, StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("unknown value 99")));

  tree.map_digest = grid.digest();
  *request.mutable_tree() = api::ToProto(tree);
  request.set_strategy(relayplan::v1::STRATEGY_S1_CLUSTER_DISTANCE);
  EXPECT_OK(FromProto(request, cache));
}

// One goal, one robot, on an open 6 x 6 grid sent in full.
relayplan::v1::PlanDeploymentRequest MinimalPlanRequest() {
  relayplan::v1::PlanDeploymentRequest request;
  *request.mutable_map()->mutable_grid() = api::ToProto(UniformGrid(6, 6).message());
  request.mutable_base_station()->set_x(0.5);
  request.mutable_base_station()->set_y(0.5);
  request.add_goals()->mutable_position()->set_x(2.5);
  request.add_robots()->mutable_start_position()->set_x(0.5);
  return request;
}

TEST(RequestConversionTest, PlanDeploymentDefaults) {
  HeldGrids cache;
  relayplan::v1::PlanDeploymentRequest request = MinimalPlanRequest();
  ASSERT_OK_AND_ASSIGN(PlanDeploymentCall call, FromProto(request, cache));
  EXPECT_FALSE(call.request.strategy.has_value());  // AUTO
  EXPECT_EQ(call.request.mission.speed_mps, kDefaultSpeedMps);
  EXPECT_EQ(call.request.mission.service_time_s, 0.0);

  request.set_speed_mps(-1);
  request.set_service_time_s(std::nan(""));
  request.clear_robots();
  const absl::Status status = FromProto(request, cache).status();
  EXPECT_THAT(ViolatedFields(status), ::testing::IsSupersetOf({"speed_mps", "service_time_s", "robots"}));
}

TEST(RequestConversionTest, SpeedAndServiceTimeHaveADocumentedRange) {
  // Extremes that passed "finite and >= 0" and then failed the plan validator
  // as INTERNAL (issue 15, fault 1) are refused as INVALID_ARGUMENT.
  HeldGrids cache;
  relayplan::v1::PlanDeploymentRequest request = MinimalPlanRequest();
  for (const double speed : {1e-300, 9.99e-4, 100.5, 1e308, -1.0}) {
    SCOPED_TRACE(speed);
    request.set_speed_mps(speed);
    const absl::Status status = FromProto(request, cache).status();
    EXPECT_THAT(status, StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("within [0.001, 100]")));
    EXPECT_THAT(ViolatedFields(status), ::testing::ElementsAre("speed_mps"));
  }
  request.set_speed_mps(0.0);
  for (const double service : {1e12, 1e300, 1000000.5, -0.5}) {
    SCOPED_TRACE(service);
    request.set_service_time_s(service);
    const absl::Status status = FromProto(request, cache).status();
    EXPECT_THAT(status, StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("within [0, 1e+06]")));
    EXPECT_THAT(ViolatedFields(status), ::testing::ElementsAre("service_time_s"));
  }
  // The ends of the ranges are accepted, and 0 speed is the default.
  for (const auto& [speed, service] : {std::pair{0.001, 1e6}, std::pair{100.0, 0.0}, std::pair{0.0, 5.0}}) {
    request.set_speed_mps(speed);
    request.set_service_time_s(service);
    ASSERT_OK_AND_ASSIGN(PlanDeploymentCall call, FromProto(request, cache));
    EXPECT_EQ(call.request.mission.speed_mps, speed == 0.0 ? kDefaultSpeedMps : speed);
    EXPECT_EQ(call.request.mission.service_time_s, service);
  }
  relayplan::v1::AllocateRequest allocate;
  allocate.set_speed_mps(1e308);
  allocate.set_service_time_s(1e12);
  EXPECT_THAT(ViolatedFields(FromProto(allocate, cache).status()),
              ::testing::IsSupersetOf({"speed_mps", "service_time_s"}));
}

TEST(HeldGridsTest, FindsHeldGridsByDigestAndKeepsOneCopy) {
  HeldGrids grids(std::make_shared<const OccupancyGrid>(UniformGrid(4, 4)));
  const OccupancyGrid other = UniformGrid(5, 4);
  EXPECT_EQ(grids.size(), 1u);
  ASSERT_NE(grids.Find(UniformGrid(4, 4).digest()), nullptr);
  EXPECT_EQ(grids.Find(other.digest()), nullptr);
  const auto inserted = grids.Insert(other);
  EXPECT_EQ(grids.Insert(other), inserted);  // an equal grid: the held one
  EXPECT_EQ(grids.Find(other.digest()), inserted);
  EXPECT_EQ(grids.size(), 2u);
}

TEST(RequestConversionTest, AllocateAndPlanDeploymentReadTheMissionOptionsAlike) {
  HeldGrids cache;
  relayplan::v1::PlanDeploymentRequest plan = MinimalPlanRequest();
  plan.set_speed_mps(0.5);
  plan.set_service_time_s(3.0);
  plan.set_execution(relayplan::v1::EXECUTION_MODE_PAPER);
  ASSERT_OK_AND_ASSIGN(PlanDeploymentCall plan_call, FromProto(plan, cache));
  EXPECT_EQ(plan_call.request.mission.speed_mps, 0.5);
  EXPECT_EQ(plan_call.request.mission.service_time_s, 3.0);
  EXPECT_EQ(plan_call.request.mission.execution, ExecutionMode::kPaper);

  relayplan::v1::AllocateRequest allocate;
  allocate.set_speed_mps(0.5);
  allocate.set_service_time_s(3.0);
  allocate.set_execution(static_cast<relayplan::v1::ExecutionMode>(77));
  // Nothing else set: the mission options' violations come with the others.
  const absl::Status status = FromProto(allocate, cache).status();
  EXPECT_THAT(ViolatedFields(status),
              ::testing::IsSupersetOf({"map", "tree", "order", "robots", "execution"}));
  EXPECT_THAT(ViolatedFields(status), ::testing::Not(Contains("speed_mps")));
}

TEST(RequestConversionTest, PathDetailIsReadByAllocateAndPlanDeployment) {
  HeldGrids cache;
  relayplan::v1::PlanDeploymentRequest plan = MinimalPlanRequest();
  ASSERT_OK_AND_ASSIGN(PlanDeploymentCall unspecified, FromProto(plan, cache));
  EXPECT_EQ(unspecified.path_detail, PathDetail::kFull);
  plan.set_path_detail(relayplan::v1::PATH_DETAIL_FULL);
  ASSERT_OK_AND_ASSIGN(PlanDeploymentCall full, FromProto(plan, cache));
  EXPECT_EQ(full.path_detail, PathDetail::kFull);
  plan.set_path_detail(relayplan::v1::PATH_DETAIL_CORNERS);
  ASSERT_OK_AND_ASSIGN(PlanDeploymentCall corners, FromProto(plan, cache));
  EXPECT_EQ(corners.path_detail, PathDetail::kCorners);
  plan.set_path_detail(static_cast<relayplan::v1::PathDetail>(9));
  const absl::Status bad = FromProto(plan, cache).status();
  EXPECT_THAT(bad, StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("PATH_DETAIL_CORNERS")));
  EXPECT_THAT(ViolatedFields(bad), ::testing::ElementsAre("path_detail"));

  relayplan::v1::AllocateRequest allocate;
  allocate.set_path_detail(static_cast<relayplan::v1::PathDetail>(9));
  EXPECT_THAT(ViolatedFields(FromProto(allocate, cache).status()),
              ::testing::IsSupersetOf({"map", "tree", "order", "robots", "path_detail"}));
}

TEST(RequestConversionTest, AutoTeamSizesIsReadByPlanDeployment) {
  HeldGrids cache;
  relayplan::v1::PlanDeploymentRequest plan = MinimalPlanRequest();
  ASSERT_OK_AND_ASSIGN(const PlanDeploymentCall unspecified, FromProto(plan, cache));
  EXPECT_EQ(unspecified.request.auto_team_sizes, AutoTeamSizes::kLadder);
  plan.set_auto_team_sizes(relayplan::v1::AUTO_TEAM_SIZES_LADDER);
  ASSERT_OK_AND_ASSIGN(const PlanDeploymentCall ladder, FromProto(plan, cache));
  EXPECT_EQ(ladder.request.auto_team_sizes, AutoTeamSizes::kLadder);
  plan.set_auto_team_sizes(relayplan::v1::AUTO_TEAM_SIZES_EVERY);
  ASSERT_OK_AND_ASSIGN(const PlanDeploymentCall every, FromProto(plan, cache));
  EXPECT_EQ(every.request.auto_team_sizes, AutoTeamSizes::kEvery);
  plan.set_auto_team_sizes(static_cast<relayplan::v1::AutoTeamSizes>(5));
  const absl::Status bad = FromProto(plan, cache).status();
  EXPECT_THAT(bad, StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("AUTO_TEAM_SIZES_EVERY")));
  EXPECT_THAT(ViolatedFields(bad), ::testing::ElementsAre("auto_team_sizes"));
}

}  // namespace
}  // namespace relayplan::api
