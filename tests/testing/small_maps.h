// Hand-built maps and teams of the planner tests (1 m cells unless said):
// an open field, a one-cell corridor between two walls, a T of corridors,
// cell centres, and a team standing at one point. Header-only (core values
// only: the tests that include it link relayplan::grid and relayplan::plan).
#ifndef RELAYPLAN_TESTS_TESTING_SMALL_MAPS_H_
#define RELAYPLAN_TESTS_TESTING_SMALL_MAPS_H_

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/common/geometry.h"
#include "core/grid/occupancy_grid.h"
#include "core/mission/plan.h"

namespace relayplan::testing {

// A width x height grid, every cell `fill`.
inline OccupancyGrid UniformGrid(int width, int height, int8_t fill = 0, double resolution = 1.0) {
  OccupancyMessage message;
  message.width = width;
  message.height = height;
  message.resolution = resolution;
  message.data.assign(static_cast<size_t>(width) * height, fill);
  return OccupancyGrid::Create(std::move(message)).value();
}

// Every cell free.
inline OccupancyGrid OpenField(int width, int height, double resolution = 1.0) {
  return UniformGrid(width, height, 0, resolution);
}

// A one-cell corridor `length` metres long (row 1) between two walls (rows 0
// and 2).
inline OccupancyGrid Corridor(int length) {
  OccupancyMessage message;
  message.width = length;
  message.height = 3;
  message.resolution = 1.0;
  message.data.assign(static_cast<size_t>(length) * 3, 100);
  for (int x = 0; x < length; ++x) message.data[length + x] = 0;
  return OccupancyGrid::Create(std::move(message)).value();
}

// A T of one-cell corridors: the trunk along row 20 from x = 0 (the BS) to
// x = 30, the cross-bar along column 30 from y = 0 to y = 42.
inline OccupancyGrid Tee() {
  OccupancyMessage message;
  message.width = 32;
  message.height = 44;
  message.resolution = 1.0;
  message.data.assign(static_cast<size_t>(32) * 44, 100);
  for (int x = 0; x <= 30; ++x) message.data[20 * 32 + x] = 0;
  for (int y = 0; y <= 42; ++y) message.data[y * 32 + 30] = 0;
  return OccupancyGrid::Create(std::move(message)).value();
}

// The centre of cell (x, y).
inline Point2 At(const OccupancyGrid& grid, int x, int y) { return grid.CellCentre(Cell{x, y}); }

// `count` robots "r0", "r1", ... all starting at `start`.
inline std::vector<Robot> Team(int count, Point2 start) {
  std::vector<Robot> robots;
  for (int i = 0; i < count; ++i) robots.push_back({absl::StrCat("r", i), start});
  return robots;
}

}  // namespace relayplan::testing

#endif  // RELAYPLAN_TESTS_TESTING_SMALL_MAPS_H_
