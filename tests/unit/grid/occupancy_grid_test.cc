#include "core/grid/occupancy_grid.h"

#include <cmath>
#include <numbers>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"

namespace relayplan {
namespace {

using ::relayplan::testing::StatusIs;
using ::testing::HasSubstr;

OccupancyMessage Message(int width, int height, double resolution = 0.2) {
  OccupancyMessage message;
  message.width = width;
  message.height = height;
  message.resolution = resolution;
  message.data.assign(static_cast<size_t>(width) * height, 0);
  return message;
}

TEST(OccupancyGridTest, DerivesBlockedCellsByTheSingleRule) {
  OccupancyMessage message = Message(4, 1);
  message.data = {-1, 64, 65, 100};
  ASSERT_OK_AND_ASSIGN(OccupancyGrid grid, OccupancyGrid::Create(message));
  EXPECT_TRUE(grid.IsBlocked(0));
  EXPECT_TRUE(grid.IsFree(1));
  EXPECT_TRUE(grid.IsBlocked(2));
  EXPECT_TRUE(grid.IsBlocked(3));
  EXPECT_EQ(grid.free_cells(), 1);
  EXPECT_EQ(grid.blocked_cells(), 2);
  EXPECT_EQ(grid.unknown_cells(), 1);

  OccupancyGrid unknown_free = grid.WithBlockingRule(BlockingRule::kUnknownIsFree);
  EXPECT_TRUE(unknown_free.IsFree(0));
  EXPECT_EQ(unknown_free.free_cells(), 2);
  EXPECT_EQ(unknown_free.digest(), grid.digest());
}

TEST(OccupancyGridTest, WorldToCellFollowsTheHalfOpenCellSquares) {
  OccupancyMessage message = Message(10, 5, 0.5);
  message.origin = {-1.0, 2.0, 0.0};
  ASSERT_OK_AND_ASSIGN(OccupancyGrid grid, OccupancyGrid::Create(message));
  EXPECT_EQ(grid.WorldToCell({-1.0, 2.0}), (Cell{0, 0}));
  EXPECT_EQ(grid.WorldToCell({-0.5, 2.49}), (Cell{1, 0}));
  EXPECT_EQ(grid.WorldToCell({3.99, 4.49}), (Cell{9, 4}));
  EXPECT_EQ(grid.WorldToCell({4.0, 3.0}), std::nullopt);
  EXPECT_EQ(grid.WorldToCell({-1.01, 3.0}), std::nullopt);
  EXPECT_EQ(grid.WorldToCell({NAN, 3.0}), std::nullopt);
  const Point2 centre = grid.CellCentre(Cell{2, 3});
  EXPECT_DOUBLE_EQ(centre.x, 0.25);
  EXPECT_DOUBLE_EQ(centre.y, 3.75);
}

TEST(OccupancyGridTest, AppliesTheOriginYaw) {
  OccupancyMessage message = Message(4, 4, 1.0);
  message.origin = {0.0, 0.0, std::numbers::pi / 2};
  ASSERT_OK_AND_ASSIGN(OccupancyGrid grid, OccupancyGrid::Create(message));
  // Grid +x points along world +y; grid +y along world -x.
  const Point2 centre = grid.CellCentre(Cell{0, 0});
  EXPECT_NEAR(centre.x, -0.5, 1e-12);
  EXPECT_NEAR(centre.y, 0.5, 1e-12);
  EXPECT_EQ(grid.WorldToCell({-1.5, 2.5}), (Cell{2, 1}));
}

TEST(OccupancyGridTest, DigestMatchesAKnownValue) {
  // sha256 of "relayplan-grid-v1" + u32le(2) + u32le(1) + f64le(0.5) +
  // f64le(0)*3 + {0, 100}; computed independently with Python's hashlib.
  OccupancyMessage message = Message(2, 1, 0.5);
  message.data = {0, 100};
  ASSERT_OK_AND_ASSIGN(OccupancyGrid grid, OccupancyGrid::Create(message));
  EXPECT_EQ(grid.digest().size(), 64u);
  EXPECT_EQ(grid.digest(), "afbff02e5738f2f7ff58af5a8554b98cd961cedc2a23075aed4ee103b4751119");
  OccupancyMessage other = message;
  other.data[1] = 99;
  EXPECT_NE(GridDigest(other), grid.digest());
}

TEST(OccupancyGridTest, RefusesBadMessagesNamingTheField) {
  OccupancyMessage message = Message(3, 3);
  message.data.pop_back();
  EXPECT_THAT(OccupancyGrid::Create(message), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("data has 8")));
  EXPECT_THAT(OccupancyGrid::Create(Message(0, 3)), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("width")));
  EXPECT_THAT(OccupancyGrid::Create(Message(3, 3, -1.0)),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("resolution")));
  EXPECT_THAT(OccupancyGrid::Create(Message(3, 3, NAN)),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("resolution")));
  OccupancyMessage bad_value = Message(2, 1);
  bad_value.data = {0, -5};
  EXPECT_THAT(OccupancyGrid::Create(bad_value), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("data[1]")));
  OccupancyMessage huge;
  huge.width = 1 << 20;
  huge.height = 1 << 20;
  huge.resolution = 1;
  EXPECT_THAT(OccupancyGrid::Create(huge), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("exceeds")));
}

}  // namespace
}  // namespace relayplan
