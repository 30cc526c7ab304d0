#include "proto/grid_digest.h"

#include <cstdint>
#include <random>

#include "core/grid/occupancy_grid.h"
#include "gtest/gtest.h"
#include "proto/api/grid_conversion.h"

namespace relayplan {
namespace {

TEST(GridDigestTest, EqualsCoreDigestOnRandomGrids) {
  std::mt19937_64 random(1);
  for (int trial = 0; trial < 50; ++trial) {
    OccupancyMessage message;
    message.width = 1 + static_cast<int>(random() % 40);
    message.height = 1 + static_cast<int>(random() % 40);
    message.resolution = std::uniform_real_distribution<double>(0.01, 1.0)(random);
    message.origin = MapOrigin{std::uniform_real_distribution<double>(-50, 50)(random),
                               std::uniform_real_distribution<double>(-50, 50)(random),
                               trial % 3 == 0 ? std::uniform_real_distribution<double>(-3, 3)(random) : 0.0};
    message.data.resize(static_cast<size_t>(message.width) * message.height);
    for (auto& value : message.data) value = static_cast<int8_t>(static_cast<int>(random() % 102) - 1);
    const relayplan::v1::OccupancyGrid wire = api::ToProto(message);
    EXPECT_EQ(ComputeGridDigest(wire), GridDigest(message)) << "trial " << trial;
    auto grid = OccupancyGrid::Create(message);
    ASSERT_TRUE(grid.ok()) << grid.status();
    EXPECT_EQ(ComputeGridDigest(wire), grid->digest());
  }
}

TEST(GridDigestTest, EveryFieldChangesTheDigest) {
  relayplan::v1::OccupancyGrid grid;
  grid.set_width(2);
  grid.set_height(1);
  grid.set_resolution_m(0.2);
  grid.set_data(std::string("\x00\x64", 2));
  const std::string base = ComputeGridDigest(grid);
  EXPECT_EQ(base.size(), 64u);
  EXPECT_TRUE(IsWellFormedDigest(base));

  auto changed = grid;
  changed.set_width(1);
  changed.set_height(2);
  EXPECT_NE(ComputeGridDigest(changed), base);
  changed = grid;
  changed.set_resolution_m(0.25);
  EXPECT_NE(ComputeGridDigest(changed), base);
  changed = grid;
  changed.mutable_origin()->set_yaw(0.1);
  EXPECT_NE(ComputeGridDigest(changed), base);
  changed = grid;
  changed.set_data(std::string("\xff\x64", 2));
  EXPECT_NE(ComputeGridDigest(changed), base);
  // An explicit zero origin is the same grid as a missing one.
  changed = grid;
  changed.mutable_origin()->set_x(0.0);
  EXPECT_EQ(ComputeGridDigest(changed), base);
}

TEST(GridDigestTest, WellFormedDigest) {
  EXPECT_TRUE(IsWellFormedDigest(std::string(64, 'a')));
  EXPECT_FALSE(IsWellFormedDigest(std::string(64, 'A')));
  EXPECT_FALSE(IsWellFormedDigest(std::string(63, '0')));
  EXPECT_FALSE(IsWellFormedDigest(std::string(63, '0') + "g"));
  EXPECT_FALSE(IsWellFormedDigest(""));
}

}  // namespace
}  // namespace relayplan
