// LineOfSightModel on the default map (229 x 328 at 0.2 m, BS "centre"):
//   - BM_LinkedCells/<range dm>: the coverage sweep of one goal, averaged over
//     1000 random reachable goals (seed 1); 100 dm = 10 m = 50 cells is the
//     target (30 µs or less per goal).
//   - BM_CoverageArea: the same plus the reachability filter the relay stage uses.
//   - BM_LinkedCellsByPairs: one Linked() call per candidate cell, for scale.
//   - BM_Linked: one Linked() call per pair, pairs of free cells within 10 m.
//   - BM_LinkedCellsLarge: the large scenario (2000 x 2000 at 0.05 m; 10 m = 200 cells).
//   - BM_LinkedRuns{Default,Large}: the same areas as runs (LinkedRuns, what
//     the relay stage counts with).
// Run with --benchmark_repetitions=9 --benchmark_report_aggregates_only=true
// for medians.
#include <cstdint>
#include <random>
#include <vector>

#include "benchmark/benchmark.h"
#include "core/comm/communication_model.h"
#include "core/comm/line_of_sight_model.h"
#include "core/grid/occupancy_grid.h"
#include "core/grid/scenarios.h"

namespace relayplan {
namespace {

constexpr int kGoals = 1000;

std::vector<CellIndex> GoalCells(const OccupancyGrid& grid, const Point2& base_station, uint64_t seed) {
  std::vector<CellIndex> cells;
  for (const Point2& goal : RandomReachableGoals(grid, base_station, kGoals, seed)) {
    cells.push_back(grid.Index(*grid.WorldToCell(goal)));
  }
  return cells;
}

const std::vector<CellIndex>& DefaultGoals() {
  static const std::vector<CellIndex> goals = GoalCells(DefaultMap(), *DefaultBaseStation("centre"), 1);
  return goals;
}

void BM_LinkedCells(benchmark::State& state) {
  const OccupancyGrid& grid = DefaultMap();
  const std::vector<CellIndex>& goals = DefaultGoals();
  const LineOfSightModel model = *LineOfSightModel::Create(static_cast<double>(state.range(0)) / 10.0);
  std::vector<CellIndex> cells;
  size_t next = 0;
  int64_t linked = 0;
  for (auto _ : state) {
    model.LinkedCells(grid, goals[next], &cells);
    benchmark::DoNotOptimize(cells.data());
    linked += static_cast<int64_t>(cells.size());
    next = next + 1 == goals.size() ? 0 : next + 1;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["linked_cells"] = benchmark::Counter(static_cast<double>(linked) / state.iterations());
}
BENCHMARK(BM_LinkedCells)->Arg(50)->Arg(100)->Arg(200)->Unit(benchmark::kMicrosecond);

void BM_CoverageArea(benchmark::State& state) {
  const OccupancyGrid& grid = DefaultMap();
  const std::vector<CellIndex>& goals = DefaultGoals();
  std::vector<uint8_t> reachable(grid.cell_count(), 0);
  for (const CellIndex cell : ReachableFreeCells(grid, *DefaultBaseStation("centre"))) reachable[cell] = 1;
  const LineOfSightModel model = *LineOfSightModel::Create(10.0);
  std::vector<CellIndex> cells;
  size_t next = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(CoverageArea(model, grid, goals[next], reachable, &cells).ok());
    benchmark::DoNotOptimize(cells.data());
    next = next + 1 == goals.size() ? 0 : next + 1;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_CoverageArea)->Unit(benchmark::kMicrosecond);

void BM_LinkedCellsByPairs(benchmark::State& state) {
  const OccupancyGrid& grid = DefaultMap();
  const std::vector<CellIndex>& goals = DefaultGoals();
  const LineOfSightModel model = *LineOfSightModel::Create(10.0);
  std::vector<CellIndex> cells;
  size_t next = 0;
  for (auto _ : state) {
    LinkedCellsByPairs(model, grid, goals[next], &cells);
    benchmark::DoNotOptimize(cells.data());
    next = next + 1 == goals.size() ? 0 : next + 1;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_LinkedCellsByPairs)->Unit(benchmark::kMicrosecond);

void BM_Linked(benchmark::State& state) {
  const OccupancyGrid& grid = DefaultMap();
  const std::vector<CellIndex>& goals = DefaultGoals();
  const LineOfSightModel model = *LineOfSightModel::Create(10.0);
  // Pairs: a goal and a free cell drawn uniformly from the 101 x 101 square
  // around it, kept when within 10 m (50 cells).
  std::mt19937_64 rng(2);
  std::uniform_int_distribution<int> offset(-50, 50);
  std::vector<std::pair<CellIndex, CellIndex>> pairs;
  while (pairs.size() < 4096) {
    const Cell a = grid.CellOf(goals[pairs.size() % goals.size()]);
    const Cell b{a.x + offset(rng), a.y + offset(rng)};
    const int dx = b.x - a.x, dy = b.y - a.y;
    if (!grid.InBounds(b.x, b.y) || grid.IsBlocked(b.x, b.y) || dx * dx + dy * dy > 2500) continue;
    pairs.emplace_back(grid.Index(a), grid.Index(b));
  }
  size_t next = 0;
  int64_t linked = 0;
  for (auto _ : state) {
    const bool result = model.Linked(grid, pairs[next].first, pairs[next].second);
    benchmark::DoNotOptimize(result);
    linked += result ? 1 : 0;
    next = (next + 1) & (pairs.size() - 1);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["linked_fraction"] = benchmark::Counter(static_cast<double>(linked) / state.iterations());
}
BENCHMARK(BM_Linked)->Unit(benchmark::kNanosecond);

void BM_LinkedCellsLarge(benchmark::State& state) {
  static const OccupancyGrid grid = MakeLargeScenarioGrid(1);
  static const std::vector<CellIndex> goals = GoalCells(grid, NearestFreeToCentre(grid), 1);
  const LineOfSightModel model = *LineOfSightModel::Create(10.0);
  std::vector<CellIndex> cells;
  size_t next = 0;
  int64_t linked = 0;
  for (auto _ : state) {
    model.LinkedCells(grid, goals[next], &cells);
    benchmark::DoNotOptimize(cells.data());
    linked += static_cast<int64_t>(cells.size());
    next = next + 1 == goals.size() ? 0 : next + 1;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["linked_cells"] = benchmark::Counter(static_cast<double>(linked) / state.iterations());
}
BENCHMARK(BM_LinkedCellsLarge)->Unit(benchmark::kMicrosecond);

void RunLinkedRuns(benchmark::State& state, const OccupancyGrid& grid, const std::vector<CellIndex>& goals) {
  const LineOfSightModel model = *LineOfSightModel::Create(10.0);
  std::vector<CellRun> runs;
  size_t next = 0;
  int64_t count = 0;
  for (auto _ : state) {
    model.LinkedRuns(grid, goals[next], &runs);
    benchmark::DoNotOptimize(runs.data());
    count += static_cast<int64_t>(runs.size());
    next = next + 1 == goals.size() ? 0 : next + 1;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["runs"] = benchmark::Counter(static_cast<double>(count) / state.iterations());
}

void BM_LinkedRunsDefault(benchmark::State& state) { RunLinkedRuns(state, DefaultMap(), DefaultGoals()); }
BENCHMARK(BM_LinkedRunsDefault)->Unit(benchmark::kMicrosecond);

void BM_LinkedRunsLarge(benchmark::State& state) {
  static const OccupancyGrid grid = MakeLargeScenarioGrid(1);
  static const std::vector<CellIndex> goals = GoalCells(grid, NearestFreeToCentre(grid), 1);
  RunLinkedRuns(state, grid, goals);
}
BENCHMARK(BM_LinkedRunsLarge)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace relayplan

