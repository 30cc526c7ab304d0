// Small hand-built and random maps for the fmm tests, and a checker for
// DESIGN.md's path rule.
#ifndef RELAYPLAN_TESTS_UNIT_FMM_FMM_TEST_MAPS_H_
#define RELAYPLAN_TESTS_UNIT_FMM_FMM_TEST_MAPS_H_

#include <cmath>
#include <cstdint>
#include <functional>
#include <random>
#include <utility>
#include <vector>

#include "absl/types/span.h"
#include "core/fmm/path_descent.h"
#include "core/grid/occupancy_grid.h"
#include "gtest/gtest.h"

namespace relayplan::testing {

// A grid whose cell (x, y) is blocked when `blocked(x, y)`.
inline OccupancyGrid MakeGrid(int width, int height, double resolution,
                              const std::function<bool(int, int)>& blocked) {
  OccupancyMessage m;
  m.width = width;
  m.height = height;
  m.resolution = resolution;
  m.data.assign(static_cast<size_t>(width) * height, 0);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      if (blocked(x, y)) m.data[static_cast<size_t>(y) * width + x] = 100;
    }
  }
  return *OccupancyGrid::Create(std::move(m));
}

inline OccupancyGrid EmptyGrid(int width, int height, double resolution) {
  return MakeGrid(width, height, resolution, [](int, int) { return false; });
}

// Random rectangles covering roughly `density` of the map.
inline OccupancyGrid RandomObstacleGrid(int width, int height, double resolution, uint32_t seed,
                                        double density = 0.2, int max_side = 6) {
  std::mt19937 rng(seed);
  std::vector<uint8_t> blocked(static_cast<size_t>(width) * height, 0);
  int64_t count = 0;
  std::uniform_int_distribution<int> side(1, max_side);
  while (static_cast<double>(count) < density * width * height) {
    const int w = side(rng);
    const int h = side(rng);
    const int x0 = std::uniform_int_distribution<int>(0, width - 1)(rng);
    const int y0 = std::uniform_int_distribution<int>(0, height - 1)(rng);
    for (int y = y0; y < std::min(height, y0 + h); ++y) {
      for (int x = x0; x < std::min(width, x0 + w); ++x) {
        uint8_t& b = blocked[static_cast<size_t>(y) * width + x];
        if (!b) ++count;
        b = 1;
      }
    }
  }
  return MakeGrid(width, height, resolution,
                  [&](int x, int y) { return blocked[static_cast<size_t>(y) * width + x] != 0; });
}

// An office-like map, 150 x 100 cells at 0.2 m: outer walls, a corridor 3 m
// wide along the middle, five rooms on each side with 1.2 m doors, a desk in
// some rooms. Every free cell is connected.
inline OccupancyGrid OfficeGrid() {
  constexpr int kW = 150;
  constexpr int kH = 100;
  return MakeGrid(kW, kH, 0.2, [](int x, int y) {
    if (x < 2 || y < 2 || x >= kW - 2 || y >= kH - 2) return true;  // outer walls, 0.4 m
    const bool corridor = y >= 43 && y < 58;
    if (corridor) return false;
    if (y == 42 || y == 41 || y == 58 || y == 59) {  // corridor walls with doors
      const int room = (x - 2) / 29;
      const int door_x = 2 + room * 29 + 12;
      return !(x >= door_x && x < door_x + 6);
    }
    if ((x - 2) % 29 == 0 || (x - 2) % 29 == 1) return true;  // room walls
    const int room = (x - 2) / 29;
    if (room % 2 == 0 && y > 15 && y < 25 && (x - 2) % 29 > 10 && (x - 2) % 29 < 20) return true;  // desk
    if (room % 2 == 1 && y > 75 && y < 85 && (x - 2) % 29 > 8 && (x - 2) % 29 < 14) return true;
    return false;
  });
}

// DESIGN.md's path rule: every cell free, consecutive cells the same or
// 8-adjacent, diagonal steps with both side cells free, ending at `source`,
// points at the cells' centres, length the polyline's.
inline ::testing::AssertionResult ObeysPathRule(const OccupancyGrid& grid, const GridPath& path,
                                                CellIndex start, CellIndex source) {
  if (path.cells.empty()) return ::testing::AssertionFailure() << "empty path";
  if (path.cells.front() != start) return ::testing::AssertionFailure() << "does not begin at the start";
  if (path.cells.back() != source) return ::testing::AssertionFailure() << "does not end at the source";
  if (path.points.size() != path.cells.size()) return ::testing::AssertionFailure() << "points != cells";
  double length = 0.0;
  for (size_t i = 0; i < path.cells.size(); ++i) {
    const Cell c = grid.CellOf(path.cells[i]);
    if (grid.IsBlocked(path.cells[i])) return ::testing::AssertionFailure() << "blocked cell at step " << i;
    if (!(path.points[i] == grid.CellCentre(path.cells[i])))
      return ::testing::AssertionFailure() << "point " << i << " is not the cell centre";
    if (i == 0) continue;
    const Cell p = grid.CellOf(path.cells[i - 1]);
    const int dx = c.x - p.x;
    const int dy = c.y - p.y;
    if (std::abs(dx) > 1 || std::abs(dy) > 1)
      return ::testing::AssertionFailure() << "step " << i << " is not 8-adjacent";
    if (dx != 0 && dy != 0 && (grid.IsBlocked(p.x + dx, p.y) || grid.IsBlocked(p.x, p.y + dy)))
      return ::testing::AssertionFailure() << "step " << i << " cuts a corner";
    length += Distance(path.points[i - 1], path.points[i]);
  }
  if (std::abs(length - path.length_m) > 1e-9 * (1.0 + length))
    return ::testing::AssertionFailure() << "length " << path.length_m << " != " << length;
  return ::testing::AssertionSuccess();
}

}  // namespace relayplan::testing

#endif  // RELAYPLAN_TESTS_UNIT_FMM_FMM_TEST_MAPS_H_
