// The one digest implementation (core/grid/grid_digest.h) against values
// computed independently (Python's hashlib over the DESIGN.md layout), and
// OccupancyGrid's digest through it.
#include "core/grid/grid_digest.h"

#include <cstdint>
#include <vector>

#include "core/grid/occupancy_grid.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"

namespace relayplan {
namespace {

// hashlib.sha256(b"relayplan-grid-v1" + struct.pack("<II", 3, 2) +
//                struct.pack("<dddd", 0.5, 1.0, -2.0, 0.0) +
//                bytes([0, 100, 0xff, 0, 0, 50])).hexdigest()
constexpr char kThreeByTwo[] = "8eeaac2d26bd6f4c6ae72be54e2eab15a65d93c08919fe2688c20e4899020b27";

TEST(GridDigestTest, KnownValues) {
  const std::vector<int8_t> data = {0, 100, -1, 0, 0, 50};
  const GridDigestInput input{3, 2, 0.5, 1.0, -2.0, 0.0,
                              std::string_view(reinterpret_cast<const char*>(data.data()), data.size())};
  EXPECT_EQ(GridDigestOf(input), kThreeByTwo);
  // The header alone (no data, all zero): what a grid without cells hashes to.
  EXPECT_EQ(GridDigestOf(GridDigestInput{}), "4b6d4dc9939e2a6e79f5f6f20aafa3d175011641969bc7ffa5d86d1d1c39084c");
}

TEST(GridDigestTest, OccupancyGridHashesItsMessageOnce) {
  OccupancyMessage message;
  message.width = 3;
  message.height = 2;
  message.resolution = 0.5;
  message.origin = MapOrigin{1.0, -2.0, 0.0};
  message.data = {0, 100, -1, 0, 0, 50};
  EXPECT_EQ(GridDigest(message), kThreeByTwo);
  const uint64_t before = GridDigestsComputed();
  ASSERT_OK_AND_ASSIGN(const OccupancyGrid grid, OccupancyGrid::Create(message));
  EXPECT_EQ(GridDigestsComputed() - before, 1u);
  EXPECT_EQ(grid.digest(), kThreeByTwo);
  // The other blocking rule shares the digest; a digest handed in is taken.
  EXPECT_EQ(grid.WithBlockingRule(BlockingRule::kUnknownIsFree).digest(), kThreeByTwo);
  ASSERT_OK_AND_ASSIGN(const OccupancyGrid given, OccupancyGrid::CreateWithDigest(message, kThreeByTwo));
  EXPECT_EQ(given.digest(), kThreeByTwo);
  EXPECT_EQ(GridDigestsComputed() - before, 1u);
}

}  // namespace
}  // namespace relayplan
