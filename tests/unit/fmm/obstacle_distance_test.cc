#include "core/fmm/obstacle_distance.h"

#include <cmath>
#include <limits>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"
#include "tests/unit/fmm/fmm_test_maps.h"

namespace relayplan {
namespace {

using ::relayplan::testing::StatusIs;
using ::testing::HasSubstr;

// Brute force: nearest blocked cell centre, the ring outside the map blocked.
std::vector<double> BruteForce(const OccupancyGrid& grid) {
  std::vector<double> out(static_cast<size_t>(grid.cell_count()));
  for (int y = 0; y < grid.height(); ++y) {
    for (int x = 0; x < grid.width(); ++x) {
      double best = std::numeric_limits<double>::infinity();
      for (int by = -1; by <= grid.height(); ++by) {
        for (int bx = -1; bx <= grid.width(); ++bx) {
          const bool outside = !grid.InBounds(bx, by);
          if (!outside && !grid.IsBlocked(bx, by)) continue;
          best = std::min(best, std::hypot(bx - x, by - y));
        }
      }
      out[grid.Index(x, y)] = best * grid.resolution();
    }
  }
  return out;
}

TEST(ObstacleDistanceTest, EqualsBruteForceOnRandomGrids) {
  for (uint32_t seed = 1; seed <= 30; ++seed) {
    const int w = 3 + static_cast<int>(seed * 7 % 29);
    const int h = 2 + static_cast<int>(seed * 11 % 23);
    const OccupancyGrid grid = testing::RandomObstacleGrid(w, h, 0.05 * (1 + seed % 4), seed, 0.02 * (seed % 9), 3);
    const std::vector<float> d = ObstacleDistance(grid);
    const std::vector<double> brute = BruteForce(grid);
    for (CellIndex i = 0; i < grid.cell_count(); ++i) {
      ASSERT_NEAR(d[i], brute[i], 1e-6 * (1.0 + brute[i])) << "seed " << seed << " cell " << i;
      if (grid.IsBlocked(i)) {
        ASSERT_EQ(d[i], 0.0f);
      } else {
        ASSERT_GE(d[i], grid.resolution() * (1 - 1e-6));
      }
    }
  }
}

TEST(ObstacleDistanceTest, OutsideOfTheMapCountsAsBlocked) {
  const OccupancyGrid grid = testing::EmptyGrid(7, 5, 0.5);
  const std::vector<float> d = ObstacleDistance(grid);
  EXPECT_FLOAT_EQ(d[grid.Index(0, 0)], 0.5f);
  EXPECT_FLOAT_EQ(d[grid.Index(3, 2)], 1.5f);  // three cells to the bottom and top rings
  EXPECT_FLOAT_EQ(d[grid.Index(1, 2)], 1.0f);
}

TEST(ObstacleDistanceTest, DiagonalObstacle) {
  const OccupancyGrid grid = testing::MakeGrid(40, 40, 0.1, [](int x, int y) { return x == 10 && y == 10; });
  const std::vector<float> d = ObstacleDistance(grid);
  EXPECT_NEAR(d[grid.Index(13, 14)], 0.5, 1e-6);
}

TEST(ClearanceSpeedTest, SaturatesAndKeepsBlockedAtZero) {
  const OccupancyGrid grid = testing::MakeGrid(30, 30, 0.2, [](int x, int) { return x == 0; });
  ASSERT_OK_AND_ASSIGN(const std::vector<float> raw, ClearanceSpeed(grid));
  ASSERT_OK_AND_ASSIGN(const std::vector<float> capped, ClearanceSpeed(grid, 1.0));
  const std::vector<float> d = ObstacleDistance(grid);
  for (CellIndex i = 0; i < grid.cell_count(); ++i) {
    EXPECT_EQ(raw[i], d[i]);
    EXPECT_EQ(capped[i], std::min(d[i], 1.0f));
  }
  EXPECT_EQ(raw[grid.Index(0, 5)], 0.0f);
  EXPECT_GT(raw[grid.Index(15, 15)], 1.0f);
  EXPECT_EQ(capped[grid.Index(15, 15)], 1.0f);
}

TEST(ClearanceSpeedTest, RejectsBadSaturationAndDistances) {
  const std::vector<float> d = {0.0f, 1.0f};
  EXPECT_THAT(ClearanceSpeed(d, 0.0), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("saturation")));
  EXPECT_THAT(ClearanceSpeed(d, std::nan("")), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("saturation")));
  const std::vector<float> bad = {0.0f, -1.0f};
  EXPECT_THAT(ClearanceSpeed(bad), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("distance[1]")));
}

}  // namespace
}  // namespace relayplan
