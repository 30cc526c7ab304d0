#include "core/comm/line_of_sight_model.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "core/comm/communication_model.h"
#include "core/grid/occupancy_grid.h"
#include "core/grid/scenarios.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"

namespace relayplan {
namespace {

using ::relayplan::testing::StatusIs;
using ::testing::HasSubstr;
using ::testing::UnorderedElementsAre;

// A grid from rows of text, top row first as drawn: '#' blocked, '.' free.
OccupancyGrid GridFromRows(const std::vector<std::string>& rows, double resolution = 0.2) {
  OccupancyMessage message;
  message.height = static_cast<int>(rows.size());
  message.width = static_cast<int>(rows.front().size());
  message.resolution = resolution;
  message.data.resize(static_cast<size_t>(message.width) * message.height);
  for (int y = 0; y < message.height; ++y) {
    const std::string& row = rows[message.height - 1 - y];
    for (int x = 0; x < message.width; ++x) message.data[y * message.width + x] = row[x] == '#' ? 100 : 0;
  }
  return OccupancyGrid::Create(std::move(message)).value();
}

OccupancyGrid EmptyGrid(int width, int height, double resolution = 0.2) {
  return GridFromRows(std::vector<std::string>(height, std::string(width, '.')), resolution);
}

// A grid with explicit blocked cells (x, y), grid coordinates.
OccupancyGrid GridWithBlocked(int width, int height, const std::vector<Cell>& blocked,
                              double resolution = 0.2) {
  OccupancyMessage message;
  message.width = width;
  message.height = height;
  message.resolution = resolution;
  message.data.assign(static_cast<size_t>(width) * height, 0);
  for (const Cell& c : blocked) message.data[c.y * width + c.x] = 100;
  return OccupancyGrid::Create(std::move(message)).value();
}

OccupancyGrid RandomGrid(std::mt19937_64& rng, int width, int height, double density) {
  OccupancyMessage message;
  message.width = width;
  message.height = height;
  message.resolution = 0.2;
  message.data.resize(static_cast<size_t>(width) * height);
  std::bernoulli_distribution blocked(density);
  for (int8_t& value : message.data) value = blocked(rng) ? 100 : 0;
  return OccupancyGrid::Create(std::move(message)).value();
}

LineOfSightModel Model(double range_m) { return LineOfSightModel::Create(range_m).value(); }

// --- The independent reference -------------------------------------------
// Doubled coordinates: the centre of cell (i, j) is (2i + 1, 2j + 1) and its
// closed square is [2i, 2i + 2] x [2j, 2j + 2]. A closed segment meets a
// closed axis-aligned square iff no separating axis exists among the x axis,
// the y axis and the segment's normal (SAT for convex sets in the plane).
bool SegmentTouchesSquare(int64_t ax, int64_t ay, int64_t bx, int64_t by, int64_t i, int64_t j) {
  const int64_t sx0 = 2 * i, sx1 = 2 * i + 2, sy0 = 2 * j, sy1 = 2 * j + 2;
  if (std::max(ax, bx) < sx0 || std::min(ax, bx) > sx1) return false;
  if (std::max(ay, by) < sy0 || std::min(ay, by) > sy1) return false;
  const int64_t dx = bx - ax, dy = by - ay;
  int64_t lo = std::numeric_limits<int64_t>::max(), hi = std::numeric_limits<int64_t>::min();
  for (const int64_t cx : {sx0, sx1}) {
    for (const int64_t cy : {sy0, sy1}) {
      const int64_t cross = dx * (cy - ay) - dy * (cx - ax);
      lo = std::min(lo, cross);
      hi = std::max(hi, cross);
    }
  }
  return lo <= 0 && hi >= 0;
}

bool BruteForceLinked(const OccupancyGrid& grid, int64_t max_d2, Cell a, Cell b) {
  if (!grid.InBounds(a.x, a.y) || !grid.InBounds(b.x, b.y)) return false;
  if (grid.IsBlocked(a.x, a.y) || grid.IsBlocked(b.x, b.y)) return false;
  const int64_t dx = b.x - a.x, dy = b.y - a.y;
  if (dx * dx + dy * dy > max_d2) return false;
  for (int j = std::max(0, std::min(a.y, b.y) - 1); j <= std::min(grid.height() - 1, std::max(a.y, b.y) + 1);
       ++j) {
    for (int i = std::max(0, std::min(a.x, b.x) - 1); i <= std::min(grid.width() - 1, std::max(a.x, b.x) + 1);
         ++i) {
      if (grid.IsBlocked(i, j) &&
          SegmentTouchesSquare(2 * a.x + 1, 2 * a.y + 1, 2 * b.x + 1, 2 * b.y + 1, i, j)) {
        return false;
      }
    }
  }
  return true;
}

std::vector<CellIndex> BruteForceLinkedCells(const OccupancyGrid& grid, int64_t max_d2, CellIndex centre) {
  std::vector<CellIndex> cells;
  for (CellIndex b = 0; b < grid.cell_count(); ++b) {
    if (BruteForceLinked(grid, max_d2, grid.CellOf(centre), grid.CellOf(b))) cells.push_back(b);
  }
  return cells;
}

// Brute force, restricted to the cells within `reach` of the centre.
std::vector<CellIndex> BruteForceLinkedCellsNear(const OccupancyGrid& grid, int64_t max_d2, CellIndex centre,
                                                 int reach) {
  std::vector<CellIndex> cells;
  const Cell c = grid.CellOf(centre);
  for (int y = std::max(0, c.y - reach); y <= std::min(grid.height() - 1, c.y + reach); ++y) {
    for (int x = std::max(0, c.x - reach); x <= std::min(grid.width() - 1, c.x + reach); ++x) {
      if (BruteForceLinked(grid, max_d2, c, Cell{x, y})) cells.push_back(grid.Index(x, y));
    }
  }
  return cells;
}

std::vector<CellIndex> SortedLinkedCells(const CommunicationModel& model, const OccupancyGrid& grid,
                                         CellIndex centre) {
  std::vector<CellIndex> cells;
  model.LinkedCells(grid, centre, &cells);
  std::sort(cells.begin(), cells.end());
  return cells;
}

bool HasDuplicates(std::vector<CellIndex> cells) {
  std::sort(cells.begin(), cells.end());
  return std::adjacent_find(cells.begin(), cells.end()) != cells.end();
}

// --- Construction ---------------------------------------------------------

TEST(LineOfSightTest, CreateRejectsBadRanges) {
  for (const double range :
       {-0.1, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    EXPECT_THAT(LineOfSightModel::Create(range),
                StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("range_m")))
        << range;
  }
  ASSERT_OK_AND_ASSIGN(const LineOfSightModel model, LineOfSightModel::Create(10.0));
  EXPECT_EQ(model.range_m(), 10.0);
  EXPECT_EQ(model.name(), "line_of_sight");
}

// --- The corner and edge rules -------------------------------------------

TEST(LineOfSightTest, DiagonalThroughBlockedCornerIsBlocked) {
  const OccupancyGrid free = EmptyGrid(3, 3);
  const LineOfSightModel model = Model(10.0);
  EXPECT_TRUE(model.Linked(free, free.Index(0, 0), free.Index(1, 1)));
  EXPECT_TRUE(model.Linked(free, free.Index(0, 0), free.Index(2, 2)));
  for (const Cell corner : {Cell{1, 0}, Cell{0, 1}}) {
    const OccupancyGrid grid = GridWithBlocked(3, 3, {corner});
    EXPECT_FALSE(model.Linked(grid, grid.Index(0, 0), grid.Index(1, 1))) << corner.x << "," << corner.y;
    EXPECT_FALSE(model.Linked(grid, grid.Index(1, 1), grid.Index(0, 0)));
    EXPECT_FALSE(model.Linked(grid, grid.Index(0, 0), grid.Index(2, 2)));
  }
  // The anti-diagonal from (1, 0) to (0, 1) passes through (0, 0)'s corner;
  // the column x = 2 is clear of it.
  const OccupancyGrid grid = GridWithBlocked(3, 3, {Cell{0, 0}});
  EXPECT_FALSE(model.Linked(grid, grid.Index(1, 0), grid.Index(0, 1)));
  EXPECT_TRUE(model.Linked(grid, grid.Index(2, 0), grid.Index(2, 2)));
}

TEST(LineOfSightTest, SegmentThroughCornerOfBlockedCellIsBlocked) {
  // (0,0) -> (3,1) passes through (3/2, 1/2): the corner shared by (1,1) and (2,0).
  const LineOfSightModel model = Model(10.0);
  for (const Cell blocker : {Cell{1, 1}, Cell{2, 0}}) {
    const OccupancyGrid grid = GridWithBlocked(5, 3, {blocker});
    EXPECT_FALSE(model.Linked(grid, grid.Index(0, 0), grid.Index(3, 1)));
    EXPECT_FALSE(model.Linked(grid, grid.Index(3, 1), grid.Index(0, 0)));
  }
}

TEST(LineOfSightTest, SegmentTouchingBlockedEdgeIsBlocked) {
  // (0,0) -> (2,1) passes through (1, 1/2), a point of the edge between (1,0) and (1,1).
  const LineOfSightModel model = Model(10.0);
  for (const Cell blocker : {Cell{1, 1}, Cell{1, 0}}) {
    const OccupancyGrid grid = GridWithBlocked(3, 2, {blocker});
    EXPECT_FALSE(model.Linked(grid, grid.Index(0, 0), grid.Index(2, 1)));
  }
  // A straight corridor along a wall: the segment runs half a cell from the
  // wall's edge, so it does not touch it.
  const OccupancyGrid corridor = GridFromRows({
      "##########",
      "..........",
      "##########",
  });
  EXPECT_TRUE(model.Linked(corridor, corridor.Index(0, 1), corridor.Index(9, 1)));
}

TEST(LineOfSightTest, SegmentPassingNextToBlockedCellIsLinked) {
  // (0,0) -> (4,1): column 1 spans y in [1/8, 3/8], clear of (1,1)'s square.
  const OccupancyGrid grid = GridWithBlocked(5, 3, {Cell{1, 1}});
  const LineOfSightModel model = Model(10.0);
  EXPECT_TRUE(model.Linked(grid, grid.Index(0, 0), grid.Index(4, 1)));
  // ... but (2,0) and (2,1), which it crosses, block it.
  for (const Cell blocker : {Cell{2, 0}, Cell{2, 1}, Cell{3, 1}, Cell{1, 0}}) {
    const OccupancyGrid other = GridWithBlocked(5, 3, {blocker});
    EXPECT_FALSE(model.Linked(other, other.Index(0, 0), other.Index(4, 1)));
  }
}

TEST(LineOfSightTest, WallWithDoor) {
  const OccupancyGrid grid = GridFromRows({
      ".......",
      ".......",
      "###.###",
      ".......",
      ".......",
  });
  const LineOfSightModel model = Model(10.0);
  EXPECT_TRUE(model.Linked(grid, grid.Index(3, 0), grid.Index(3, 4)));
  EXPECT_FALSE(model.Linked(grid, grid.Index(2, 0), grid.Index(3, 4)));  // clips the wall cell (2,2)
  EXPECT_FALSE(model.Linked(grid, grid.Index(0, 0), grid.Index(6, 4)));
}

// --- Range ----------------------------------------------------------------

TEST(LineOfSightTest, ExactlyAtRangeIsLinkedJustBeyondIsNot) {
  const OccupancyGrid grid = EmptyGrid(60, 60, 0.2);
  const LineOfSightModel model = Model(10.0);  // 50 cells
  EXPECT_EQ(model.MaxSquaredCellDistance(0.2), 2500);
  EXPECT_TRUE(model.Linked(grid, grid.Index(0, 0), grid.Index(50, 0)));
  EXPECT_TRUE(model.Linked(grid, grid.Index(0, 0), grid.Index(0, 50)));
  EXPECT_TRUE(model.Linked(grid, grid.Index(0, 0), grid.Index(30, 40)));
  EXPECT_FALSE(model.Linked(grid, grid.Index(0, 0), grid.Index(51, 0)));
  EXPECT_FALSE(model.Linked(grid, grid.Index(0, 0), grid.Index(50, 1)));
  EXPECT_FALSE(model.Linked(grid, grid.Index(0, 0), grid.Index(31, 40)));
  const std::vector<CellIndex> cells = SortedLinkedCells(model, grid, grid.Index(0, 0));
  EXPECT_TRUE(std::binary_search(cells.begin(), cells.end(), grid.Index(50, 0)));
  EXPECT_TRUE(std::binary_search(cells.begin(), cells.end(), grid.Index(30, 40)));
  EXPECT_FALSE(std::binary_search(cells.begin(), cells.end(), grid.Index(50, 1)));
  EXPECT_FALSE(std::binary_search(cells.begin(), cells.end(), grid.Index(51, 0)));
}

TEST(LineOfSightTest, RangeAbsorbsDivisionRounding) {
  // 0.3 / 0.1 is 2.9999999999999996 in binary floating point: still 3 cells.
  const OccupancyGrid grid = EmptyGrid(8, 8, 0.1);
  const LineOfSightModel model = Model(0.3);
  EXPECT_EQ(model.MaxSquaredCellDistance(0.1), 9);
  EXPECT_TRUE(model.Linked(grid, grid.Index(0, 0), grid.Index(3, 0)));
  EXPECT_FALSE(model.Linked(grid, grid.Index(0, 0), grid.Index(3, 1)));
}

TEST(LineOfSightTest, FractionalRange) {
  const LineOfSightModel model = Model(0.2 * std::sqrt(5.0));  // sqrt(5) cells
  const OccupancyGrid grid = EmptyGrid(5, 5, 0.2);
  EXPECT_EQ(model.MaxSquaredCellDistance(0.2), 5);
  EXPECT_THAT(SortedLinkedCells(model, grid, grid.Index(0, 0)),
              UnorderedElementsAre(grid.Index(0, 0), grid.Index(1, 0), grid.Index(2, 0), grid.Index(0, 1),
                                   grid.Index(1, 1), grid.Index(2, 1), grid.Index(0, 2), grid.Index(1, 2)));
}

TEST(LineOfSightTest, ZeroRangeLinksOnlyTheCellItself) {
  const OccupancyGrid grid = EmptyGrid(4, 4);
  const LineOfSightModel model = Model(0.0);
  EXPECT_TRUE(model.Linked(grid, grid.Index(1, 1), grid.Index(1, 1)));
  EXPECT_FALSE(model.Linked(grid, grid.Index(1, 1), grid.Index(1, 2)));
  EXPECT_THAT(SortedLinkedCells(model, grid, grid.Index(1, 1)), UnorderedElementsAre(grid.Index(1, 1)));
}

TEST(LineOfSightTest, HugeRangeCoversAnEmptyGrid) {
  const OccupancyGrid grid = EmptyGrid(37, 23);
  const LineOfSightModel model = Model(1e300);
  EXPECT_EQ(SortedLinkedCells(model, grid, grid.Index(5, 17)).size(), static_cast<size_t>(grid.cell_count()));
  EXPECT_TRUE(model.Linked(grid, grid.Index(0, 0), grid.Index(36, 22)));
}

// --- Endpoints and bounds -------------------------------------------------

TEST(LineOfSightTest, BlockedEndpointsAreNeverLinked) {
  const OccupancyGrid grid = GridWithBlocked(4, 4, {Cell{2, 2}});
  const LineOfSightModel model = Model(10.0);
  const CellIndex blocked = grid.Index(2, 2);
  EXPECT_FALSE(model.Linked(grid, grid.Index(0, 0), blocked));
  EXPECT_FALSE(model.Linked(grid, blocked, grid.Index(0, 0)));
  EXPECT_FALSE(model.Linked(grid, blocked, blocked));
  std::vector<CellIndex> cells = {7, 8, 9};
  model.LinkedCells(grid, blocked, &cells);
  EXPECT_TRUE(cells.empty());
  const std::vector<CellIndex> around = SortedLinkedCells(model, grid, grid.Index(0, 0));
  EXPECT_FALSE(std::binary_search(around.begin(), around.end(), blocked));
  EXPECT_TRUE(std::binary_search(around.begin(), around.end(), grid.Index(0, 0)));
}

TEST(LineOfSightTest, OutOfGridCellsAreNotLinked) {
  const OccupancyGrid grid = EmptyGrid(4, 4);
  const LineOfSightModel model = Model(10.0);
  EXPECT_FALSE(model.Linked(grid, -1, 0));
  EXPECT_FALSE(model.Linked(grid, 0, grid.cell_count()));
  std::vector<CellIndex> cells = {1};
  model.LinkedCells(grid, grid.cell_count(), &cells);
  EXPECT_TRUE(cells.empty());
  model.LinkedCells(grid, -5, &cells);
  EXPECT_TRUE(cells.empty());
}

TEST(LineOfSightTest, LinkedAtSnapsPositions) {
  const OccupancyGrid grid = GridFromRows({
      "....",
      ".#..",
      "....",
  });  // 0.2 m cells, origin (0, 0); (1, 1) blocked
  const LineOfSightModel model = Model(10.0);
  EXPECT_TRUE(model.LinkedAt(grid, Point2{0.05, 0.05}, Point2{0.75, 0.1}));
  EXPECT_FALSE(model.LinkedAt(grid, Point2{0.1, 0.1}, Point2{0.5, 0.5}));  // diagonal through (1, 1)
  EXPECT_FALSE(model.LinkedAt(grid, Point2{0.1, 0.1}, Point2{5.0, 0.1}));  // outside the map
  EXPECT_FALSE(model.LinkedAt(grid, Point2{-0.1, 0.1}, Point2{0.1, 0.1}));
}

// --- Coverage -------------------------------------------------------------

TEST(CoverageAreaTest, KeepsOnlyReachableLinkedCells) {
  const OccupancyGrid grid = GridFromRows({
      ".....",
      "#####",
      ".....",
  });
  const LineOfSightModel model = Model(10.0);
  std::vector<uint8_t> reachable(grid.cell_count(), 0);
  for (int x = 0; x < 5; ++x) reachable[grid.Index(x, 0)] = 1;
  reachable[grid.Index(4, 0)] = 0;
  std::vector<CellIndex> area;
  ASSERT_OK(CoverageArea(model, grid, grid.Index(0, 0), reachable, &area));
  EXPECT_THAT(area,
              UnorderedElementsAre(grid.Index(0, 0), grid.Index(1, 0), grid.Index(2, 0), grid.Index(3, 0)));
  // The other room is linked to nothing here.
  ASSERT_OK(CoverageArea(model, grid, grid.Index(0, 2), reachable, &area));
  EXPECT_TRUE(area.empty());
  ASSERT_OK(CoverageArea(model, grid, grid.Index(0, 1), reachable, &area));  // a blocked goal
  EXPECT_TRUE(area.empty());
}

TEST(CoverageAreaTest, RejectsMaskOfWrongSize) {
  const OccupancyGrid grid = EmptyGrid(3, 3);
  const LineOfSightModel model = Model(1.0);
  std::vector<uint8_t> reachable(4, 1);
  std::vector<CellIndex> area = {1, 2};
  EXPECT_THAT(CoverageArea(model, grid, 0, reachable, &area),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("reachable mask has 4 entries")));
  EXPECT_TRUE(area.empty());
}

// --- Properties against the brute force -----------------------------------

TEST(LineOfSightPropertyTest, LinkedIsSymmetric) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 40; ++trial) {
    const OccupancyGrid grid = RandomGrid(rng, 12 + trial % 5, 9 + trial % 7, 0.05 + 0.02 * (trial % 10));
    const LineOfSightModel model = Model(0.2 * (3 + trial % 9));
    for (CellIndex a = 0; a < grid.cell_count(); ++a) {
      for (CellIndex b = a; b < grid.cell_count(); ++b) {
        ASSERT_EQ(model.Linked(grid, a, b), model.Linked(grid, b, a)) << trial << " " << a << " " << b;
      }
    }
  }
}

// Every pair on small random grids of every density, and every centre's
// LinkedCells, against the brute force.
TEST(LineOfSightPropertyTest, MatchesBruteForceOnSmallRandomGrids) {
  std::mt19937_64 rng(1);
  std::uniform_int_distribution<int> side(1, 14);
  std::uniform_real_distribution<double> range_cells(0.0, 16.0);
  const double densities[] = {0.0, 0.02, 0.08, 0.15, 0.25, 0.4, 0.6, 0.85};
  int cases = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const OccupancyGrid grid = RandomGrid(rng, side(rng), side(rng), densities[trial % 8]);
    // Half the trials use a whole number of cells, so the range boundary is hit exactly.
    const double cells = trial % 2 == 0 ? std::floor(range_cells(rng)) : range_cells(rng);
    const LineOfSightModel model = Model(cells * 0.2);
    const int64_t max_d2 = model.MaxSquaredCellDistance(0.2);
    for (CellIndex a = 0; a < grid.cell_count(); ++a) {
      const std::vector<CellIndex> expected = BruteForceLinkedCells(grid, max_d2, a);
      std::vector<CellIndex> swept;
      model.LinkedCells(grid, a, &swept);
      ASSERT_FALSE(HasDuplicates(swept)) << "trial " << trial << " centre " << a;
      std::sort(swept.begin(), swept.end());
      ASSERT_EQ(swept, expected) << "trial " << trial << " centre " << a << " range cells " << cells;
      for (CellIndex b = 0; b < grid.cell_count(); ++b) {
        const bool linked = std::binary_search(expected.begin(), expected.end(), b);
        ASSERT_EQ(model.Linked(grid, a, b), linked) << "trial " << trial << " " << a << " -> " << b;
      }
      ++cases;
    }
  }
  EXPECT_GT(cases, 10000);
}

// Patterns made of corners: isolated blocks on a lattice, checkerboards and
// diagonal lines, where segments through corner points are everywhere.
TEST(LineOfSightPropertyTest, MatchesBruteForceOnCornerPatterns) {
  std::vector<OccupancyGrid> grids;
  for (int step = 2; step <= 5; ++step) {
    for (int phase = 0; phase < step; ++phase) {
      std::vector<Cell> lattice, checker, diagonal;
      for (int y = 0; y < 17; ++y) {
        for (int x = 0; x < 19; ++x) {
          if (x % step == phase && y % step == phase) lattice.push_back(Cell{x, y});
          if ((x + y) % step == phase && (x / step + y / step) % 2 == 0) checker.push_back(Cell{x, y});
          if ((x - y + 40) % (2 * step) == phase) diagonal.push_back(Cell{x, y});
        }
      }
      grids.push_back(GridWithBlocked(19, 17, lattice));
      grids.push_back(GridWithBlocked(19, 17, checker));
      grids.push_back(GridWithBlocked(19, 17, diagonal));
    }
  }
  for (size_t g = 0; g < grids.size(); ++g) {
    const OccupancyGrid& grid = grids[g];
    for (const double cells : {4.0, 7.5, 13.0, 30.0}) {
      const LineOfSightModel model = Model(cells * 0.2);
      const int64_t max_d2 = model.MaxSquaredCellDistance(0.2);
      for (CellIndex a = 0; a < grid.cell_count(); ++a) {
        ASSERT_EQ(SortedLinkedCells(model, grid, a), BruteForceLinkedCells(grid, max_d2, a))
            << "grid " << g << " centre " << a << " range " << cells;
      }
    }
  }
}

// Larger grids at the planner's range (50 cells), sampled centres.
TEST(LineOfSightPropertyTest, MatchesBruteForceOnLargeGridsAtPlannerRange) {
  std::mt19937_64 rng(3);
  const LineOfSightModel model = Model(10.0);
  const int64_t max_d2 = model.MaxSquaredCellDistance(0.2);
  for (const double density : {0.0, 0.01, 0.03, 0.08, 0.2}) {
    const OccupancyGrid grid = RandomGrid(rng, 120, 110, density);
    std::uniform_int_distribution<CellIndex> pick(0, grid.cell_count() - 1);
    for (int sample = 0; sample < 12; ++sample) {
      const CellIndex a = pick(rng);
      ASSERT_EQ(SortedLinkedCells(model, grid, a), BruteForceLinkedCellsNear(grid, max_d2, a, 51))
          << "density " << density << " centre " << a;
    }
  }
}

TEST(LineOfSightPropertyTest, GenericPairwiseSweepAgrees) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const OccupancyGrid grid = RandomGrid(rng, 25, 21, 0.1);
    const LineOfSightModel model = Model(0.2 * (2 + trial));
    for (CellIndex a = 0; a < grid.cell_count(); a += 7) {
      std::vector<CellIndex> pairs;
      LinkedCellsByPairs(model, grid, a, &pairs);
      ASSERT_EQ(SortedLinkedCells(model, grid, a), pairs) << trial << " " << a;
    }
  }
}

// The embedded office map at the planner's range, random reachable goals.
TEST(LineOfSightPropertyTest, MatchesBruteForceOnDefaultMap) {
  const OccupancyGrid& grid = DefaultMap();
  const LineOfSightModel model = Model(10.0);
  const int64_t max_d2 = model.MaxSquaredCellDistance(grid.resolution());
  ASSERT_EQ(max_d2, 2500);
  ASSERT_OK_AND_ASSIGN(const Point2 base_station, DefaultBaseStation("centre"));
  for (const Point2& goal : RandomReachableGoals(grid, base_station, 25, 5)) {
    const CellIndex a = grid.Index(*grid.WorldToCell(goal));
    ASSERT_EQ(SortedLinkedCells(model, grid, a), BruteForceLinkedCellsNear(grid, max_d2, a, 51))
        << "goal " << a;
  }
}

// The cells of LinkedRuns, run by run, checking that every run stays on one
// grid row or column.
std::vector<CellIndex> ExpandRuns(const OccupancyGrid& grid, const std::vector<CellRun>& runs) {
  std::vector<CellIndex> cells;
  for (const CellRun& run : runs) {
    EXPECT_GE(run.length, 1);
    const Cell first = grid.CellOf(run.first);
    const Cell last = grid.CellOf(run.first + (run.length - 1) * RunStep(grid, run));
    if (run.vertical) {
      EXPECT_EQ(first.x, last.x);
    } else {
      EXPECT_EQ(first.y, last.y);
    }
    for (int32_t i = 0; i < run.length; ++i) cells.push_back(run.first + i * RunStep(grid, run));
  }
  return cells;
}

// Runs cover exactly LinkedCells' cells, each once: random grids of every
// density and range, grids one cell wide or high, and the default map.
TEST(LinkedRunsTest, CoverExactlyTheLinkedCells) {
  std::mt19937_64 rng(21);
  std::uniform_int_distribution<int> side(1, 40);
  std::uniform_real_distribution<double> range_cells(0.0, 30.0);
  const double densities[] = {0.0, 0.03, 0.1, 0.25, 0.5, 0.8};
  std::vector<CellRun> runs;
  for (int trial = 0; trial < 200; ++trial) {
    const OccupancyGrid grid = RandomGrid(rng, trial % 17 == 0 ? 1 : side(rng), side(rng), densities[trial % 6]);
    const LineOfSightModel model = Model(range_cells(rng) * 0.2);
    for (CellIndex a = 0; a < grid.cell_count(); a += 1 + trial % 3) {
      model.LinkedRuns(grid, a, &runs);
      std::vector<CellIndex> cells = ExpandRuns(grid, runs);
      ASSERT_FALSE(HasDuplicates(cells)) << "trial " << trial << " centre " << a;
      std::sort(cells.begin(), cells.end());
      ASSERT_EQ(cells, SortedLinkedCells(model, grid, a)) << "trial " << trial << " centre " << a;
    }
  }
  const OccupancyGrid& grid = DefaultMap();
  const LineOfSightModel model = Model(10.0);
  ASSERT_OK_AND_ASSIGN(const Point2 base_station, DefaultBaseStation("centre"));
  for (const Point2& goal : RandomReachableGoals(grid, base_station, 40, 9)) {
    const CellIndex a = grid.Index(*grid.WorldToCell(goal));
    model.LinkedRuns(grid, a, &runs);
    EXPECT_LT(runs.size() * 3, SortedLinkedCells(model, grid, a).size()) << "runs should be long";
    std::vector<CellIndex> cells = ExpandRuns(grid, runs);
    std::sort(cells.begin(), cells.end());
    ASSERT_EQ(cells, SortedLinkedCells(model, grid, a)) << "goal " << a;
  }
}

// The base class's LinkedRuns (one run per cell) for models without a sweep.
class PairwiseModel final : public CommunicationModel {
 public:
  explicit PairwiseModel(LineOfSightModel inner) : inner_(inner) {}
  std::string_view name() const override { return "pairwise"; }
  double range_m() const override { return inner_.range_m(); }
  bool Linked(const OccupancyGrid& grid, CellIndex a, CellIndex b) const override {
    return inner_.Linked(grid, a, b);
  }
  void LinkedCells(const OccupancyGrid& grid, CellIndex centre, std::vector<CellIndex>* out) const override {
    LinkedCellsByPairs(*this, grid, centre, out);
  }

 private:
  LineOfSightModel inner_;
};

TEST(LinkedRunsTest, DefaultIsOneRunPerLinkedCell) {
  std::mt19937_64 rng(4);
  const OccupancyGrid grid = RandomGrid(rng, 23, 19, 0.15);
  const PairwiseModel model(Model(1.4));
  std::vector<CellRun> runs = {CellRun{3, 2, true}};  // replaced
  for (CellIndex a = 0; a < grid.cell_count(); a += 5) {
    model.LinkedRuns(grid, a, &runs);
    std::vector<CellIndex> expected;
    model.LinkedCells(grid, a, &expected);
    ASSERT_EQ(runs.size(), expected.size());
    EXPECT_EQ(ExpandRuns(grid, runs), expected);
  }
  model.LinkedRuns(grid, -1, &runs);
  EXPECT_TRUE(runs.empty());
}

TEST(LineOfSightTest, ConcurrentCallsAgree) {
  std::mt19937_64 rng(5);
  const OccupancyGrid grid = RandomGrid(rng, 90, 80, 0.05);
  const LineOfSightModel model = Model(6.0);
  std::vector<std::vector<CellIndex>> expected(grid.cell_count());
  for (CellIndex a = 0; a < grid.cell_count(); a += 13) model.LinkedCells(grid, a, &expected[a]);
  std::vector<int> mismatches(4, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      std::vector<CellIndex> cells;
      for (CellIndex a = 0; a < grid.cell_count(); a += 13) {
        model.LinkedCells(grid, a, &cells);
        if (cells != expected[a]) ++mismatches[t];
        const CellIndex b = (a * 7919) % grid.cell_count();
        if (model.Linked(grid, a, b) != model.Linked(grid, b, a)) ++mismatches[t];
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  EXPECT_THAT(mismatches, ::testing::Each(0));
}

}  // namespace
}  // namespace relayplan
