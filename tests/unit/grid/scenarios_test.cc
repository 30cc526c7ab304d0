#include "core/grid/scenarios.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "core/grid/office_map.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"

namespace relayplan {
namespace {

using ::relayplan::testing::StatusIs;
using ::testing::HasSubstr;

// The fixture: the digest of the embedded default map. It changes only when
// the generator changes on purpose (and then every stored result does too).
constexpr char kDefaultMapDigest[] = "824261608a592d986bd4c4bfc2e9b950f28ededa9709968819c7a1f7b6ee6435";

OccupancyGrid SmallGrid(int width, int height, const std::vector<int8_t>& data) {
  OccupancyMessage message;
  message.width = width;
  message.height = height;
  message.resolution = 1.0;
  message.data = data;
  return *OccupancyGrid::Create(message);
}

TEST(DefaultMapTest, HasThePapersSizeAndNoUnknownCells) {
  const OccupancyGrid& grid = DefaultMap();
  EXPECT_EQ(grid.width(), kDefaultMapWidth);
  EXPECT_EQ(grid.height(), kDefaultMapHeight);
  EXPECT_EQ(grid.width(), 229);
  EXPECT_EQ(grid.height(), 328);
  EXPECT_DOUBLE_EQ(grid.resolution(), 0.2);
  EXPECT_EQ(grid.origin(), MapOrigin{});
  EXPECT_EQ(grid.unknown_cells(), 0);
  for (const int8_t v : grid.message().data) ASSERT_TRUE(v == 0 || v == 100);
}

TEST(DefaultMapTest, IsTenToFifteenPercentBlocked) {
  const OccupancyGrid& grid = DefaultMap();
  const double share = static_cast<double>(grid.blocked_cells()) / grid.cell_count();
  EXPECT_GE(share, 0.10);
  EXPECT_LE(share, 0.15);
}

TEST(DefaultMapTest, EveryFreeCellIsReachableFromBothBaseStations) {
  const OccupancyGrid& grid = DefaultMap();
  for (const std::string name : {"centre", "extreme"}) {
    ASSERT_OK_AND_ASSIGN(const Point2 bs, DefaultBaseStation(name));
    const std::optional<Cell> cell = grid.WorldToCell(bs);
    ASSERT_TRUE(cell.has_value()) << name;
    EXPECT_TRUE(grid.IsFree(cell->x, cell->y)) << name;
    EXPECT_EQ(grid.CellCentre(*cell), bs) << name;
    EXPECT_EQ(static_cast<int>(ReachableFreeCells(grid, bs).size()), grid.free_cells()) << name;
  }
}

TEST(DefaultMapTest, BaseStationsSitInTheCentralCorridorAndAtAnEnd) {
  const OccupancyGrid& grid = DefaultMap();
  ASSERT_OK_AND_ASSIGN(const Point2 centre, DefaultBaseStation("centre"));
  ASSERT_OK_AND_ASSIGN(const Point2 extreme, DefaultBaseStation("extreme"));
  const Point2 middle{grid.width() * grid.resolution() / 2, grid.height() * grid.resolution() / 2};
  EXPECT_LT(Distance(centre, middle), 0.5);
  // The central corridor: free for 2 m (10 cells) all round the centre BS.
  const Cell c = *grid.WorldToCell(centre);
  for (int dy = -5; dy <= 5; ++dy) {
    for (int dx = -10; dx <= 10; ++dx) EXPECT_TRUE(grid.IsFree(c.x + dx, c.y + dy)) << dx << "," << dy;
  }
  // The extreme BS is within 1 m of the map's bottom edge, in a corridor
  // that runs at least 20 m up from it.
  const Cell e = *grid.WorldToCell(extreme);
  EXPECT_LE(e.y * grid.resolution(), 1.0);
  for (int y = e.y; y < e.y + 100; ++y) EXPECT_TRUE(grid.IsFree(e.x, y)) << y;
  EXPECT_GT(Distance(centre, extreme), 30.0);
}

TEST(DefaultMapTest, IsDeterministicAndHasTheFixtureDigest) {
  const OfficeMap a = GenerateOfficeMap();
  const OfficeMap b = GenerateOfficeMap();
  EXPECT_EQ(a.message.data, b.message.data);
  EXPECT_EQ(GridDigest(a.message), DefaultMap().digest());
  EXPECT_EQ(DefaultMap().digest(), kDefaultMapDigest);
  EXPECT_EQ(&DefaultMap(), &DefaultMap());
}

TEST(DefaultMapTest, RoomsAndDoorsHaveTheStatedSizes) {
  // Along the bottom outer wall row 2 the free runs are rooms or corridors;
  // every run is 4–10 m (rooms) or 2–3 m (corridors) wide.
  const OccupancyGrid& grid = DefaultMap();
  const OfficeMap map = GenerateOfficeMap();
  const int row = map.extreme_base_station.y;
  std::vector<int> runs;
  int run = 0;
  for (int x = 0; x < grid.width(); ++x) {
    if (grid.IsFree(x, row)) {
      ++run;
    } else if (run > 0) {
      runs.push_back(run);
      run = 0;
    }
  }
  ASSERT_EQ(runs.size(), 6u);  // four room bands and two corridors
  for (const int r : runs) {
    const double metres = r * grid.resolution();
    EXPECT_TRUE((metres >= 2.0 && metres <= 3.0) || (metres >= 4.0 && metres <= 10.0)) << metres;
  }
}

TEST(DefaultBaseStationTest, RefusesOtherNames) {
  EXPECT_THAT(DefaultBaseStation("corner"),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("unknown default-map base station 'corner'")));
}

TEST(LargeScenarioTest, HasTheSizeAndAboutTwentyPercentBlocked) {
  const OccupancyGrid grid = MakeLargeScenarioGrid(1);
  EXPECT_EQ(grid.width(), 2000);
  EXPECT_EQ(grid.height(), 2000);
  EXPECT_DOUBLE_EQ(grid.resolution(), 0.05);
  const double share = static_cast<double>(grid.blocked_cells()) / grid.cell_count();
  EXPECT_GE(share, 0.20);
  EXPECT_LT(share, 0.201);
  const Point2 bs = NearestFreeToCentre(grid);
  const Cell cell = *grid.WorldToCell(bs);
  EXPECT_TRUE(grid.IsFree(cell.x, cell.y));
  EXPECT_LT(Distance(bs, Point2{50.0, 50.0}), 5.0);
  EXPECT_EQ(MakeLargeScenarioGrid(1).digest(), grid.digest());
  EXPECT_NE(MakeLargeScenarioGrid(2).digest(), grid.digest());
}

TEST(NearestFreeToCentreTest, BreaksTiesBySmallerIndex) {
  // 4 x 4, the four central cells blocked: the eight cells around them are
  // equally near; (1, 0) has the smallest index.
  std::vector<int8_t> data(16, 0);
  for (const int i : {5, 6, 9, 10}) data[i] = 100;
  data[0] = 100;
  const OccupancyGrid grid = SmallGrid(4, 4, data);
  EXPECT_EQ(NearestFreeToCentre(grid), (Point2{1.5, 0.5}));
  const OccupancyGrid odd = SmallGrid(3, 3, {0, 0, 0, 0, 0, 0, 0, 0, 0});
  EXPECT_EQ(NearestFreeToCentre(odd), (Point2{1.5, 1.5}));
  const OccupancyGrid full = SmallGrid(2, 1, {100, 100});
  EXPECT_EQ(NearestFreeToCentre(full), (Point2{1.5, 0.5}));
}

TEST(NearestFreeToCentreOfLargestComponentTest, SkipsAPocketAtTheCentre) {
  // 7 x 3 (row 0 first): a one-cell pocket at the centre (3, 1), five free
  // cells on the left (x 0-1, (1, 2) blocked), six on the right (x 5-6).
  const std::vector<int8_t> data = {
      0, 0, 100, 100, 100, 0, 0,  // y = 0
      0, 0, 100, 0, 100, 0, 0,    // y = 1
      0, 100, 100, 100, 100, 0, 0,  // y = 2
  };
  const OccupancyGrid grid = SmallGrid(7, 3, data);
  EXPECT_EQ(NearestFreeToCentre(grid), (Point2{3.5, 1.5}));
  EXPECT_EQ(NearestFreeToCentreOfLargestComponent(grid), (Point2{5.5, 1.5}));
}

TEST(NearestFreeToCentreOfLargestComponentTest, EqualComponentsPreferTheSmallerIndexAndAFullGridItsCentre) {
  // Six free cells on each side: the left one holds cell 0.
  const std::vector<int8_t> data = {
      0, 0, 100, 100, 100, 0, 0,  //
      0, 0, 100, 0, 100, 0, 0,    //
      0, 0, 100, 100, 100, 0, 0,  //
  };
  EXPECT_EQ(NearestFreeToCentreOfLargestComponent(SmallGrid(7, 3, data)), (Point2{1.5, 1.5}));
  EXPECT_EQ(NearestFreeToCentreOfLargestComponent(SmallGrid(2, 1, {100, 100})), (Point2{1.5, 0.5}));
  // Every free cell connected: the same cell as NearestFreeToCentre.
  const OccupancyGrid& office = DefaultMap();
  EXPECT_EQ(NearestFreeToCentreOfLargestComponent(office), NearestFreeToCentre(office));
}

TEST(ReachableFreeCellsTest, FollowsFourConnectivity) {
  // 0 . #      row 2
  // # # .      row 1 (diagonal only: not connected)
  // . . #      row 0
  const OccupancyGrid grid = SmallGrid(3, 3, {0, 0, 100, 100, 100, 0, 0, 0, 100});
  EXPECT_EQ(ReachableFreeCells(grid, {0.5, 0.5}), (std::vector<CellIndex>{0, 1}));
  EXPECT_EQ(ReachableFreeCells(grid, {2.5, 1.5}), (std::vector<CellIndex>{5}));
  EXPECT_EQ(ReachableFreeCells(grid, {0.5, 2.5}), (std::vector<CellIndex>{6, 7}));
  EXPECT_TRUE(ReachableFreeCells(grid, {2.5, 0.5}).empty());   // blocked
  EXPECT_TRUE(ReachableFreeCells(grid, {-1.0, 0.5}).empty());  // outside
}

TEST(RandomReachableGoalsTest, IsDeterministicUniformAndReachable) {
  const OccupancyGrid& grid = DefaultMap();
  ASSERT_OK_AND_ASSIGN(const Point2 bs, DefaultBaseStation("centre"));
  const std::vector<Point2> goals = RandomReachableGoals(grid, bs, 200, 1);
  ASSERT_EQ(goals.size(), 200u);
  EXPECT_EQ(RandomReachableGoals(grid, bs, 200, 1), goals);
  EXPECT_NE(RandomReachableGoals(grid, bs, 200, 2), goals);
  const std::vector<CellIndex> reachable = ReachableFreeCells(grid, bs);
  const std::set<CellIndex> reachable_set(reachable.begin(), reachable.end());
  for (const Point2& goal : goals) {
    const std::optional<Cell> cell = grid.WorldToCell(goal);
    ASSERT_TRUE(cell.has_value());
    EXPECT_TRUE(reachable_set.count(grid.Index(*cell)));
    EXPECT_EQ(grid.CellCentre(*cell), goal);
  }
  // Fixture: the mapping from mt19937_64's raw output is exact.
  EXPECT_EQ(grid.WorldToCell(goals.front()), (Cell{150, 44}));
  // A 2-cell region: both cells drawn about equally often.
  const OccupancyGrid pair = SmallGrid(2, 1, {0, 0});
  int left = 0;
  for (const Point2& goal : RandomReachableGoals(pair, {0.5, 0.5}, 10000, 7)) left += goal.x < 1.0;
  EXPECT_NEAR(left, 5000, 300);
  EXPECT_TRUE(RandomReachableGoals(grid, bs, 0, 1).empty());
  EXPECT_TRUE(RandomReachableGoals(grid, {-5.0, -5.0}, 10, 1).empty());
}

}  // namespace
}  // namespace relayplan
