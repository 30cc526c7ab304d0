// Map loading and scenario generation; reports cells/s.
#include <string>
#include <vector>

#include "benchmark/benchmark.h"
#include "core/grid/map_loader.h"
#include "core/grid/office_map.h"
#include "core/grid/scenarios.h"
#include "tests/testing/paths.h"

namespace relayplan {
namespace {

const char* const kMaps[] = {"nav2_warehouse/warehouse.yaml", "willow_garage/willow-2010-02-18-0.10.yaml",
                             "uos_avz/avz.yaml", "movingai/room-64-64-16.map"};

void BM_LoadMapFile(benchmark::State& state) {
  const std::string path = relayplan::testing::SharedMapsDir() + "/" + kMaps[state.range(0)];
  state.SetLabel(kMaps[state.range(0)]);
  int64_t cells = 0;
  for (auto _ : state) {
    absl::StatusOr<OccupancyMessage> message = LoadMapFile(path);
    if (!message.ok()) {
      state.SkipWithError(std::string(message.status().message()).c_str());
      return;
    }
    cells = static_cast<int64_t>(message->data.size());
    benchmark::DoNotOptimize(message->data.data());
  }
  state.counters["cells/s"] = benchmark::Counter(static_cast<double>(cells), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_LoadMapFile)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

void BM_LoadAndBuildGrid(benchmark::State& state) {
  const std::string path = relayplan::testing::SharedMapsDir() + "/" + kMaps[0];
  for (auto _ : state) {
    absl::StatusOr<OccupancyMessage> message = LoadMapFile(path);
    absl::StatusOr<OccupancyGrid> grid = OccupancyGrid::Create(*std::move(message));
    benchmark::DoNotOptimize(grid->free_cells());
  }
}
BENCHMARK(BM_LoadAndBuildGrid)->Unit(benchmark::kMillisecond);

void BM_GenerateOfficeMap(benchmark::State& state) {
  for (auto _ : state) {
    OfficeMap map = GenerateOfficeMap();
    benchmark::DoNotOptimize(map.message.data.data());
  }
  state.counters["cells/s"] = benchmark::Counter(kDefaultMapWidth * kDefaultMapHeight,
                                                 benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_GenerateOfficeMap)->Unit(benchmark::kMillisecond);

void BM_MakeLargeScenarioGrid(benchmark::State& state) {
  for (auto _ : state) {
    OccupancyGrid grid = MakeLargeScenarioGrid(1);
    benchmark::DoNotOptimize(grid.free_cells());
  }
  state.counters["cells/s"] = benchmark::Counter(2000.0 * 2000.0, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_MakeLargeScenarioGrid)->Unit(benchmark::kMillisecond);

void BM_ReachableFreeCells(benchmark::State& state) {
  const OccupancyGrid& grid = DefaultMap();
  const Point2 bs = *DefaultBaseStation("centre");
  for (auto _ : state) {
    std::vector<CellIndex> cells = ReachableFreeCells(grid, bs);
    benchmark::DoNotOptimize(cells.data());
  }
  state.counters["cells/s"] = benchmark::Counter(grid.cell_count(), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_ReachableFreeCells)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace relayplan

