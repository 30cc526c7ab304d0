#include "proto/api/relay_tree_conversion.h"

#include <string>

#include "core/grid/occupancy_grid.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"

namespace relayplan::api {
namespace {

using ::relayplan::testing::StatusIs;
using ::testing::Contains;
using ::testing::HasSubstr;

OccupancyGrid FreeGrid(int width, int height) {
  OccupancyMessage message;
  message.width = width;
  message.height = height;
  message.resolution = 1.0;
  message.data.assign(static_cast<size_t>(width) * height, 0);
  return OccupancyGrid::Create(std::move(message)).value();
}

GridPosition At(const OccupancyGrid& grid, int x, int y) {
  return GridPosition{grid.Index(x, y), Cell{x, y}, grid.CellCentre(Cell{x, y})};
}

RelayTree SampleTree(const OccupancyGrid& grid) {
  RelayTree tree;
  tree.map_digest = grid.digest();
  tree.base_station = Point2{0.5, 0.5};
  tree.base_station_cell = At(grid, 0, 0);
  tree.range_m = 3.0;
  tree.goals = {{"near", {1.5, 0.5}}, {"far", {9.5, 9.5}}, {"farther", {9.5, 8.5}}, {"outside", {-4.0, 0.0}}};
  tree.goal_cells = {grid.Index(1, 0), grid.Index(9, 9), grid.Index(9, 8), -1};
  Cluster base;
  base.id = 0;
  base.at_base_station = true;
  base.x_mc = tree.base_station_cell;
  base.goals = {0};
  Cluster far;
  far.id = 1;
  far.x_mc = At(grid, 8, 8);
  far.chain = {At(grid, 2, 2), At(grid, 5, 5)};
  far.goals = {1, 2};
  tree.clusters = {base, far};
  tree.unserved = {UnservedGoal{3, UnservedReason::kOutsideMap}};
  return tree;
}

void ExpectSameTree(const RelayTree& a, const RelayTree& b) {
  EXPECT_EQ(a.map_digest, b.map_digest);
  EXPECT_EQ(a.blocking_rule, b.blocking_rule);
  EXPECT_EQ(a.base_station, b.base_station);
  EXPECT_EQ(a.base_station_cell, b.base_station_cell);
  EXPECT_EQ(a.range_m, b.range_m);
  ASSERT_EQ(a.goals.size(), b.goals.size());
  for (size_t i = 0; i < a.goals.size(); ++i) {
    EXPECT_EQ(a.goals[i].id, b.goals[i].id);
    EXPECT_EQ(a.goals[i].position, b.goals[i].position);
  }
  EXPECT_EQ(a.goal_cells, b.goal_cells);
  ASSERT_EQ(a.clusters.size(), b.clusters.size());
  for (size_t k = 0; k < a.clusters.size(); ++k) {
    EXPECT_EQ(a.clusters[k].id, b.clusters[k].id);
    EXPECT_EQ(a.clusters[k].at_base_station, b.clusters[k].at_base_station);
    EXPECT_EQ(a.clusters[k].x_mc, b.clusters[k].x_mc);
    EXPECT_EQ(a.clusters[k].chain, b.clusters[k].chain);
    EXPECT_EQ(a.clusters[k].goals, b.clusters[k].goals);
  }
  ASSERT_EQ(a.unserved.size(), b.unserved.size());
  for (size_t u = 0; u < a.unserved.size(); ++u) {
    EXPECT_EQ(a.unserved[u].goal, b.unserved[u].goal);
    EXPECT_EQ(a.unserved[u].reason, b.unserved[u].reason);
  }
}

TEST(RelayTreeConversionTest, RoundTripIsLossless) {
  const OccupancyGrid grid = FreeGrid(10, 10);
  const RelayTree tree = SampleTree(grid);
  const relayplan::v1::RelayTree wire = ToProto(tree);
  EXPECT_EQ(wire.clusters(0).relays_required(), 0);
  EXPECT_EQ(wire.clusters(1).relays_required(), 3);
  EXPECT_EQ(wire.unserved(0).goal_id(), "outside");
  EXPECT_EQ(wire.unserved(0).reason(), relayplan::v1::UNSERVED_REASON_OUTSIDE_MAP);
  ASSERT_OK_AND_ASSIGN(RelayTree back, FromProto(wire));
  ExpectSameTree(tree, back);
  ViolationCollector violations;
  CheckTreeFitsGrid(back, grid, "tree", violations);
  EXPECT_TRUE(violations.empty());
}

TEST(RelayTreeConversionTest, EveryReasonRoundTrips) {
  for (const UnservedReason reason : {UnservedReason::kOutsideMap, UnservedReason::kBlockedCell,
                                      UnservedReason::kUnreachable, UnservedReason::kNotCoverable,
                                      UnservedReason::kTeamTooSmall}) {
    EXPECT_EQ(FromProto(ToProto(reason)), reason);
  }
  EXPECT_FALSE(FromProto(relayplan::v1::UNSERVED_REASON_UNSPECIFIED).has_value());
  EXPECT_FALSE(FromProto(static_cast<relayplan::v1::UnservedReason>(77)).has_value());
}

TEST(RelayTreeConversionTest, StructuralViolationsHaveFieldPaths) {
  const OccupancyGrid grid = FreeGrid(10, 10);
  relayplan::v1::RelayTree wire = ToProto(SampleTree(grid));
  wire.set_map_digest("not-a-digest");
  wire.set_comm_range_m(-1);
  wire.mutable_clusters(1)->set_id(5);
  wire.mutable_clusters(1)->set_goal_indices(1, 7);
  wire.mutable_unserved(0)->set_reason(relayplan::v1::UNSERVED_REASON_UNSPECIFIED);
  ViolationCollector violations;
  EXPECT_FALSE(FromProto(wire, "tree", violations).has_value());
  std::vector<std::string> fields;
  for (const auto& v : violations.violations()) fields.push_back(v.field);
  EXPECT_THAT(fields, Contains("tree.map_digest"));
  EXPECT_THAT(fields, Contains("tree.comm_range_m"));
  EXPECT_THAT(fields, Contains("tree.clusters[1].id"));
  EXPECT_THAT(fields, Contains("tree.clusters[1].goal_indices[1]"));
  EXPECT_THAT(fields, Contains("tree.unserved[0].reason"));
  EXPECT_THAT(fields, Contains("tree.goals[2]"));  // goal 2 is now in no cluster
}

TEST(RelayTreeConversionTest, TreeOfAnotherMapDoesNotFit) {
  const OccupancyGrid grid = FreeGrid(10, 10);
  const RelayTree tree = SampleTree(grid);
  const OccupancyGrid other = FreeGrid(10, 11);
  ViolationCollector violations;
  CheckTreeFitsGrid(tree, other, "tree", violations);
  ASSERT_EQ(violations.violations().size(), 1u);
  EXPECT_EQ(violations.violations()[0].field, "tree.map_digest");
  EXPECT_THAT(violations.violations()[0].description, HasSubstr(other.digest()));

  RelayTree bad_cells = tree;
  bad_cells.clusters[1].chain[0].index = 3;
  bad_cells.clusters[1].x_mc.cell = Cell{10, 0};
  ViolationCollector cells;
  CheckTreeFitsGrid(bad_cells, grid, "tree", cells);
  std::vector<std::string> fields;
  for (const auto& v : cells.violations()) fields.push_back(v.field);
  EXPECT_THAT(fields, Contains("tree.clusters[1].chain[0].cell_index"));
  EXPECT_THAT(fields, Contains("tree.clusters[1].x_mc.cell"));
}

TEST(RelayTreeConversionTest, SingleArgumentFormReturnsBadRequest) {
  relayplan::v1::RelayTree wire;
  EXPECT_THAT(FromProto(wire), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("map_digest")));
}

}  // namespace
}  // namespace relayplan::api
