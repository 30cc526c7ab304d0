// Growth with grid size in the benchmarks: the top-left side x side cells of
// the large scenario's grid (same obstacle density and resolution).
#ifndef RELAYPLAN_TESTS_BENCHMARK_LARGE_SCENARIO_CROP_H_
#define RELAYPLAN_TESTS_BENCHMARK_LARGE_SCENARIO_CROP_H_

#include <utility>

#include "core/grid/occupancy_grid.h"
#include "core/grid/scenarios.h"

namespace relayplan::benchmarking {

// Precondition: 1 <= side <= 2000.
inline OccupancyGrid LargeScenarioCrop(int side) {
  static const OccupancyGrid large = MakeLargeScenarioGrid(1);
  OccupancyMessage message;
  message.width = side;
  message.height = side;
  message.resolution = large.resolution();
  message.data.resize(static_cast<size_t>(side) * side);
  for (int y = 0; y < side; ++y) {
    for (int x = 0; x < side; ++x) {
      message.data[static_cast<size_t>(y) * side + x] = large.IsBlocked(large.Index(x, y)) ? 100 : 0;
    }
  }
  return OccupancyGrid::Create(std::move(message)).value();
}

}  // namespace relayplan::benchmarking

#endif  // RELAYPLAN_TESTS_BENCHMARK_LARGE_SCENARIO_CROP_H_
