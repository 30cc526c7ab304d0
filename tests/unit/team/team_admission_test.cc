#include "core/team/team_admission.h"

#include <cmath>
#include <vector>

#include "core/common/bad_input.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"

namespace relayplan {
namespace {

using ::relayplan::testing::StatusIs;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

// 10 x 3 cells of 1 m, all free but a wall across x = 6; the BS at (0, 1).
OccupancyGrid WalledGrid() {
  OccupancyMessage message;
  message.width = 10;
  message.height = 3;
  message.resolution = 1.0;
  message.data.assign(30, 0);
  for (int y = 0; y < 3; ++y) message.data[y * 10 + 6] = 100;
  return OccupancyGrid::Create(message).value();
}

RelayTree TreeAtBaseStation(const OccupancyGrid& grid) {
  RelayTree tree;
  tree.map_digest = grid.digest();
  tree.base_station = grid.CellCentre(Cell{0, 1});
  tree.base_station_cell = GridPosition{grid.Index(Cell{0, 1}), Cell{0, 1}, tree.base_station};
  return tree;
}

TEST(TeamAdmissionTest, ExcludesRobotsOutsideOnBlockedCellsAndCutOffInThatOrder) {
  const OccupancyGrid grid = WalledGrid();
  const std::vector<Robot> robots = {{"in", {1.5, 1.5}},
                                     {"outside", {-5.0, 1.5}},
                                     {"on_wall", {6.5, 1.5}},
                                     {"cut_off", {8.5, 1.5}},
                                     {"also_in", {0.5, 0.5}}};
  const TeamAdmission admission = AdmitTeam(grid, TreeAtBaseStation(grid), robots);
  EXPECT_THAT(admission.exclusion,
              ElementsAre(RobotExclusion::kNone, RobotExclusion::kOutsideMap, RobotExclusion::kBlockedCell,
                          RobotExclusion::kUnreachable, RobotExclusion::kNone));
  EXPECT_THAT(admission.placed, ElementsAre(0, 3, 4));
  EXPECT_EQ(admission.usable, 2);
  const std::vector<Robot> placed = PlacedRobots(robots, admission);
  ASSERT_EQ(placed.size(), 3u);
  EXPECT_EQ(placed[1].id, "cut_off");
  EXPECT_THAT(RobotsReachingBaseStation(grid, TreeAtBaseStation(grid), robots),
              ElementsAre(true, false, false, false, true));
  // A team with robots off the free cells is refused where an admitted team
  // is required; the first such robot is named.
  EXPECT_EQ(GetBadInput(CheckTeamPlaced(admission)), (InputField{"robots", 1, "start"}));
  EXPECT_THAT(CheckTeamPlaced(admission),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("outside the map")));
  EXPECT_OK(CheckTeamPlaced(AdmitTeam(grid, TreeAtBaseStation(grid), placed)));
}

TEST(TeamAdmissionTest, PrunesClustersTooBigForTheTeam) {
  const OccupancyGrid grid = WalledGrid();
  RelayTree tree = TreeAtBaseStation(grid);
  Cluster at_bs;
  at_bs.id = 0;
  at_bs.at_base_station = true;
  Cluster far;
  far.id = 1;
  far.chain.resize(2);  // needs 3 relays + 1 visitor
  far.goals = {2, 0};
  tree.clusters = {at_bs, far};
  const PrunedTree three = PruneClustersForTeam(tree, 3);
  EXPECT_THAT(three.removed_clusters, ElementsAre(1));
  ASSERT_EQ(three.tree.clusters.size(), 1u);
  EXPECT_EQ(three.tree.clusters[0].id, 0);
  ASSERT_EQ(three.tree.unserved.size(), 2u);
  EXPECT_EQ(three.tree.unserved[0].goal, 0);
  EXPECT_EQ(three.tree.unserved[1].goal, 2);
  EXPECT_EQ(three.tree.unserved[1].reason, UnservedReason::kTeamTooSmall);
  EXPECT_THAT(PruneClustersForTeam(tree, 4).removed_clusters, ElementsAre());
  EXPECT_EQ(PruneClustersForTeam(tree, 4).tree.clusters.size(), 2u);
  EXPECT_THAT(PruneClustersForTeam(tree, 0).removed_clusters, ElementsAre(0, 1));
  EXPECT_TRUE(PruneClustersForTeam(tree, 0).tree.clusters.empty());
}

TEST(TeamAdmissionTest, PlanForWholeTeamRenumbersRobots) {
  const OccupancyGrid grid = WalledGrid();
  const std::vector<Robot> robots = {
      {"outside", {-5.0, 1.5}}, {"a", {1.5, 1.5}}, {"on_wall", {6.5, 1.5}}, {"b", {2.5, 1.5}}};
  const TeamAdmission admission = AdmitTeam(grid, TreeAtBaseStation(grid), robots);
  ASSERT_THAT(admission.placed, ElementsAre(1, 3));
  Plan plan;
  plan.robots = {RobotPlan{"a", {1.5, 1.5}, true, {}, 1.0}, RobotPlan{"b", {2.5, 1.5}, true, {}, 2.0}};
  Service service;
  service.robot = 1;
  service.chain = {ChainLink{0, {1.5, 1.5}}};
  plan.services = {service};
  const Plan whole = PlanForWholeTeam(plan, robots, admission);
  ASSERT_EQ(whole.robots.size(), 4u);
  EXPECT_EQ(whole.robots[0].id, "outside");
  EXPECT_EQ(whole.robots[0].exclusion, RobotExclusion::kOutsideMap);
  EXPECT_FALSE(whole.robots[0].reaches_base_station);
  EXPECT_TRUE(whole.robots[0].segments.empty());
  EXPECT_EQ(whole.robots[1].id, "a");
  EXPECT_EQ(whole.robots[1].distance_m, 1.0);
  EXPECT_EQ(whole.robots[1].exclusion, RobotExclusion::kNone);
  EXPECT_EQ(whole.robots[2].exclusion, RobotExclusion::kBlockedCell);
  EXPECT_EQ(whole.robots[3].distance_m, 2.0);
  ASSERT_EQ(whole.services.size(), 1u);
  EXPECT_EQ(whole.services[0].robot, 3);
  EXPECT_EQ(whole.services[0].chain[0].robot, 1);
}

TEST(TeamAdmissionTest, BadTeamInputNamesTheField) {
  const std::vector<Robot> good = {{"a", {1.5, 1.5}}, {"b", {2.5, 1.5}}};
  EXPECT_OK(ValidateTeamInput(good, MissionOptions{}));
  EXPECT_EQ(GetBadInput(ValidateTeamInput({}, MissionOptions{})), (InputField{"robots", -1, ""}));
  std::vector<Robot> twice = good;
  twice[1].id = "a";
  EXPECT_THAT(ValidateTeamInput(twice, MissionOptions{}),
              StatusIs(absl::StatusCode::kInvalidArgument, "robots[1].id: \"a\" repeats robots[0].id"));
  std::vector<Robot> nameless = good;
  nameless[0].id.clear();
  EXPECT_EQ(GetBadInput(ValidateTeamInput(nameless, MissionOptions{})), (InputField{"robots", 0, "id"}));
  std::vector<Robot> nan = good;
  nan[1].start.y = std::nan("");
  EXPECT_EQ(GetBadInput(ValidateTeamInput(nan, MissionOptions{})), (InputField{"robots", 1, "start"}));
  // Outside the map is not bad input here.
  std::vector<Robot> far = good;
  far[0].start = {-1e9, 3.0};
  EXPECT_OK(ValidateTeamInput(far, MissionOptions{}));
  MissionOptions slow;
  slow.speed_mps = 0.0;
  EXPECT_THAT(ValidateTeamInput(good, slow),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("speed_mps: ")));
  MissionOptions negative;
  negative.service_time_s = -1.0;
  EXPECT_EQ(GetBadInput(ValidateTeamInput(good, negative)), (InputField{"", -1, "service_time_s"}));
}

}  // namespace
}  // namespace relayplan
