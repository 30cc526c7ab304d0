// Fast Marching, reference heap FMM and obstacle distance on the default map
// (229 x 328, BS "centre") and the large scenario (2000 x 2000). Counters:
// cells/s over all map cells. With RELAYPLAN_BENCHMARK_SMOKE set, the large
// cases run on a 500 x 500 crop so the smoke run stays quick.
// BM_FastMarching_DefaultMap, BM_FastMarching_DefaultMapClearance and
// BM_ClearanceDomain_DefaultMap time what `relayctl field` does once (the
// uncached solve, and the clearance domain it is built on); they replace the
// former `relayctl field --repeat K`.
#include <cstdlib>
#include <memory>
#include <vector>

#include "benchmark/benchmark.h"
#include "core/fmm/fast_marching.h"
#include "core/fmm/path_descent.h"
#include "core/fmm/field_cache.h"
#include "core/fmm/obstacle_distance.h"
#include "core/grid/scenarios.h"

namespace relayplan {
namespace {

bool Smoke() { return std::getenv("RELAYPLAN_BENCHMARK_SMOKE") != nullptr; }

CellIndex CellAt(const OccupancyGrid& grid, const Point2& p) { return grid.Index(*grid.WorldToCell(p)); }

CellIndex DefaultSource() {
  return CellAt(DefaultMap(), *DefaultBaseStation("centre"));
}

const OccupancyGrid& LargeGrid() {
  static const OccupancyGrid* grid = [] {
    OccupancyGrid full = MakeLargeScenarioGrid(1);
    if (!Smoke()) return new OccupancyGrid(std::move(full));
    OccupancyMessage crop;
    crop.width = 500;
    crop.height = 500;
    crop.resolution = full.resolution();
    for (int y = 750; y < 1250; ++y) {
      for (int x = 750; x < 1250; ++x) crop.data.push_back(full.message().data[full.Index(x, y)]);
    }
    return new OccupancyGrid(*OccupancyGrid::Create(std::move(crop)));
  }();
  return *grid;
}

CellIndex LargeSource() { return CellAt(LargeGrid(), NearestFreeToCentre(LargeGrid())); }

void SetCells(benchmark::State& state, const OccupancyGrid& grid) {
  state.counters["cells/s"] =
      benchmark::Counter(static_cast<double>(grid.cell_count()), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_FastMarching_DefaultMap(benchmark::State& state) {
  const OccupancyGrid& grid = DefaultMap();
  const CellIndex source = DefaultSource();
  const auto domain = SpeedGrid::Uniform(grid);
  for (auto _ : state) {
    auto m = FastMarcher::Create(domain, {source});
    benchmark::DoNotOptimize(m->Complete());
    benchmark::DoNotOptimize(m->Value(0));
  }
  SetCells(state, grid);
}
BENCHMARK(BM_FastMarching_DefaultMap)->Unit(benchmark::kMillisecond);

void BM_FastMarching_DefaultMapClearance(benchmark::State& state) {
  const OccupancyGrid& grid = DefaultMap();
  const CellIndex source = DefaultSource();
  const auto domain = *SpeedGrid::WithSpeed(grid, *ClearanceSpeed(grid));
  for (auto _ : state) {
    auto m = FastMarcher::Create(domain, {source});
    benchmark::DoNotOptimize(m->Complete());
  }
  SetCells(state, grid);
}
BENCHMARK(BM_FastMarching_DefaultMapClearance)->Unit(benchmark::kMillisecond);

void BM_ReferenceHeapFastMarching_DefaultMap(benchmark::State& state) {
  const OccupancyGrid& grid = DefaultMap();
  const CellIndex source = DefaultSource();
  for (auto _ : state) benchmark::DoNotOptimize(ReferenceFastMarching(grid, {source}));
  SetCells(state, grid);
}
BENCHMARK(BM_ReferenceHeapFastMarching_DefaultMap)->Unit(benchmark::kMillisecond);

void BM_FastMarching_LargeScenario(benchmark::State& state) {
  const OccupancyGrid& grid = LargeGrid();
  const CellIndex source = LargeSource();
  const auto domain = SpeedGrid::Uniform(grid);
  for (auto _ : state) {
    auto m = FastMarcher::Create(domain, {source});
    benchmark::DoNotOptimize(m->Complete());
  }
  SetCells(state, grid);
}
BENCHMARK(BM_FastMarching_LargeScenario)->Unit(benchmark::kMillisecond);

// The descent map of one complete field (what the travel table keeps per
// anchor instead of the field).
void BM_DescentMap_LargeScenario(benchmark::State& state) {
  const OccupancyGrid& grid = LargeGrid();
  auto m = FastMarcher::Create(SpeedGrid::Uniform(grid), {LargeSource()});
  if (!m.ok() || !m->Complete().ok()) {
    state.SkipWithError("march failed");
    return;
  }
  for (auto _ : state) benchmark::DoNotOptimize(DescentMap::Build(*m));
  SetCells(state, grid);
}
BENCHMARK(BM_DescentMap_LargeScenario)->Unit(benchmark::kMillisecond);

void BM_ReferenceHeapFastMarching_LargeScenario(benchmark::State& state) {
  const OccupancyGrid& grid = LargeGrid();
  const CellIndex source = LargeSource();
  for (auto _ : state) benchmark::DoNotOptimize(ReferenceFastMarching(grid, {source}));
  SetCells(state, grid);
}
BENCHMARK(BM_ReferenceHeapFastMarching_LargeScenario)->Unit(benchmark::kMillisecond);

void BM_ObstacleDistance_DefaultMap(benchmark::State& state) {
  const OccupancyGrid& grid = DefaultMap();
  for (auto _ : state) benchmark::DoNotOptimize(ObstacleDistance(grid));
  SetCells(state, grid);
}
BENCHMARK(BM_ObstacleDistance_DefaultMap)->Unit(benchmark::kMillisecond);

// The domain of `relayctl field --clearance`: obstacle distance, clearance
// speed and the speed grid over it.
void BM_ClearanceDomain_DefaultMap(benchmark::State& state) {
  const OccupancyGrid& grid = DefaultMap();
  for (auto _ : state) benchmark::DoNotOptimize(*SpeedGrid::WithSpeed(grid, *ClearanceSpeed(grid)));
  SetCells(state, grid);
}
BENCHMARK(BM_ClearanceDomain_DefaultMap)->Unit(benchmark::kMillisecond);

// A cached partial field answering one nearby goal (the allocation stage's
// pattern): create + march until the target is frozen.
void BM_PartialField_DefaultMapNearbyTarget(benchmark::State& state) {
  const OccupancyGrid& grid = DefaultMap();
  const CellIndex source = DefaultSource();
  const Cell s = grid.CellOf(source);
  CellIndex target = grid.Index(s.x + 15, s.y);
  while (grid.IsBlocked(target)) ++target;
  const auto domain = SpeedGrid::Uniform(grid);
  for (auto _ : state) {
    auto m = FastMarcher::Create(domain, {source});
    benchmark::DoNotOptimize(m->EnsureFrozen({target}));
  }
}
BENCHMARK(BM_PartialField_DefaultMapNearbyTarget)->Unit(benchmark::kMicrosecond);

void BM_VoronoiPath_DefaultMapCached(benchmark::State& state) {
  const OccupancyGrid& grid = DefaultMap();
  const CellIndex source = DefaultSource();
  FieldCache cache;
  const CellIndex target = grid.Index(grid.width() / 4, grid.height() / 5);
  CellIndex t = target;
  while (grid.IsBlocked(t)) ++t;
  for (auto _ : state) benchmark::DoNotOptimize(VoronoiPath(cache, grid, source, t));
}
BENCHMARK(BM_VoronoiPath_DefaultMapCached)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace relayplan

