// The whole pipeline on DESIGN.md's default scenario (issue 5 targets):
// cold (fresh field cache), warm (the same map and goals planned before with
// another strategy), AUTO, the cluster cost matrix on both cores, and the
// large scenario. Counters: mission time, stage milliseconds.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "benchmark/benchmark.h"
#include "core/fmm/field_cache.h"
#include "core/grid/map_loader.h"
#include "core/grid/scenarios.h"
#include "core/planner/planner.h"
#include "core/relay/relay_tree_builder.h"
#include "tests/benchmark/large_scenario_crop.h"
#include "core/comm/line_of_sight_model.h"
#include "core/common/parallel_for.h"
#include "core/travel/travel_table.h"
#include "core/fmm/fast_marching.h"
#include "core/fmm/path_descent.h"

namespace relayplan {
namespace {

bool Smoke() { return std::getenv("RELAYPLAN_BENCHMARK_SMOKE") != nullptr; }

PlanRequest DefaultRequest(int goals, int robots, std::optional<Strategy> strategy) {
  const Point2 bs = DefaultBaseStation("centre").value();
  PlanRequest request;
  request.base_station = bs;
  const std::vector<Point2> positions = RandomReachableGoals(DefaultMap(), bs, goals, 1);
  for (size_t i = 0; i < positions.size(); ++i) request.goals.push_back({absl::StrCat("g", i), positions[i]});
  for (int r = 0; r < robots; ++r) request.robots.push_back({absl::StrCat("r", r), bs});
  request.strategy = strategy;
  return request;
}

void Report(benchmark::State& state, const PlanResult& result) {
  state.counters["mission_s"] = result.plan.mission_time_s;
  state.counters["lower_bound_s"] = result.plan.lower_bound_s;
  state.counters["clusters"] = static_cast<double>(result.tree.clusters.size());
  for (const StageTiming& t : result.timings) {
    state.counters[t.stage + "_ms"] = t.milliseconds;
    state.counters[t.stage + "_fields"] = static_cast<double>(t.cache_misses);
  }
}

void Plan(benchmark::State& state, const OccupancyGrid& grid, const PlanRequest& request, FieldCache& cache,
          PlanResult* result) {
  auto planned = PlanDeployment(grid, request, cache);
  if (!planned.ok()) {
    state.SkipWithError(std::string(planned.status().message()).c_str());
    return;
  }
  *result = *std::move(planned);
}

void BM_PipelineCold(benchmark::State& state) {
  const PlanRequest request = DefaultRequest(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)),
                                             Strategy::kC1RelayLevelLowestChains);
  PlanResult result;
  for (auto _ : state) {
    FieldCache cache;
    Plan(state, DefaultMap(), request, cache, &result);
  }
  Report(state, result);
}
BENCHMARK(BM_PipelineCold)->Args({500, 50})->Args({200, 20})->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_PipelineWarm(benchmark::State& state) {
  PlanRequest request = DefaultRequest(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)),
                                       Strategy::kS1ClusterDistance);
  FieldCache cache;
  PlanResult result;
  Plan(state, DefaultMap(), request, cache, &result);
  request.strategy = Strategy::kC1RelayLevelLowestChains;
  for (auto _ : state) Plan(state, DefaultMap(), request, cache, &result);
  Report(state, result);
}
BENCHMARK(BM_PipelineWarm)->Args({500, 50})->Args({200, 20})->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_AutoCold(benchmark::State& state) {
  const PlanRequest request =
      DefaultRequest(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), std::nullopt);
  PlanResult result;
  for (auto _ : state) {
    FieldCache cache;
    Plan(state, DefaultMap(), request, cache, &result);
  }
  Report(state, result);
  state.counters["strategy"] = static_cast<double>(result.strategy);
}
BENCHMARK(BM_AutoCold)->Args({500, 50})->Args({200, 20})->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ClusterCostMatrix(benchmark::State& state) {
  const PlanRequest request = DefaultRequest(500, 50, Strategy::kC1RelayLevelLowestChains);
  const LineOfSightModel model = LineOfSightModel::Create(10.0).value();
  const int threads = static_cast<int>(state.range(0));
  FieldCache tree_cache;
  const RelayTree tree =
      BuildRelayTree(DefaultMap(), RelayTreeRequest{request.base_station, request.goals}, model, tree_cache).value();
  for (auto _ : state) {
    FieldCache cache;
    auto costs = ComputeClusterCosts(DefaultMap(), tree, cache, threads);
    benchmark::DoNotOptimize(costs);
  }
  state.counters["clusters"] = static_cast<double>(tree.clusters.size());
}
BENCHMARK(BM_ClusterCostMatrix)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

double CpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec) * 1e-6;
}

// The floor the travel table is measured against: one breadth-first pass
// (4-neighbour hop counts over the free cells) from each anchor, on the
// table's two threads: wall milliseconds and process CPU seconds of the
// passes. Each thread reuses its arrays from pass to pass (reset, not
// reallocated; their pages touched before the clock starts), as the table's
// marches reuse theirs: a pass on fresh pages costs up to 2.5 x as much on
// this VM (page faults), which made the floor vary 14.5-38 ms an anchor with
// what the process had allocated before.
struct BreadthFirstFloor {
  double wall_ms = 0.0;
  double cpu_s = 0.0;
};
BreadthFirstFloor MeasureBreadthFirstFloor(const OccupancyGrid& grid, absl::Span<const CellIndex> sources,
                                           int threads) {
  struct Arrays {
    std::vector<int32_t> hops;
    std::vector<CellIndex> queue;
  };
  std::mutex arrays_mutex;
  std::vector<Arrays> idle;
  const auto cells = static_cast<size_t>(grid.cell_count());
  for (int t = 0; t < threads; ++t) {
    idle.push_back({std::vector<int32_t>(cells, -1), std::vector<CellIndex>(cells, 0)});
    idle.back().queue.clear();
  }
  ThreadPool pool(threads - 1);
  const double cpu_before = CpuSeconds();
  const auto start = std::chrono::steady_clock::now();
  (void)ParallelFor(&pool, static_cast<int>(sources.size()), threads, [&](int i) -> absl::Status {
    const int w = grid.width();
    const int h = grid.height();
    Arrays arrays;
    {
      std::lock_guard<std::mutex> lock(arrays_mutex);
      arrays = std::move(idle.back());
      idle.pop_back();
    }
    std::vector<int32_t>& hops = arrays.hops;
    std::vector<CellIndex>& queue = arrays.queue;
    std::fill(hops.begin(), hops.end(), -1);
    queue.clear();
    hops[static_cast<size_t>(sources[i])] = 0;
    queue.push_back(sources[i]);
    const std::vector<uint8_t>& blocked = grid.blocked_mask();
    for (size_t head = 0; head < queue.size(); ++head) {
      const CellIndex c = queue[head];
      const int x = c % w;
      const int y = c / w;
      const int32_t next = hops[static_cast<size_t>(c)] + 1;
      const auto visit = [&](CellIndex n) {
        if (blocked[static_cast<size_t>(n)] == 0 && hops[static_cast<size_t>(n)] < 0) {
          hops[static_cast<size_t>(n)] = next;
          queue.push_back(n);
        }
      };
      if (x > 0) visit(c - 1);
      if (x + 1 < w) visit(c + 1);
      if (y > 0) visit(c - w);
      if (y + 1 < h) visit(c + w);
    }
    benchmark::DoNotOptimize(hops.data());
    std::lock_guard<std::mutex> lock(arrays_mutex);
    idle.push_back(std::move(arrays));
    return absl::OkStatus();
  });
  return {std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count(),
          CpuSeconds() - cpu_before};
}

// The travel table of the large grid (2000 goals, range 10 m; smoke: a 300 x
// 300 crop with 50 goals) on one thread, CPU time, with the same number of
// breadth-first passes measured in the same run: `table_over_bfs` is the
// issue's ratio without the second thread's noise. Arg: 0 the whole table,
// 1 only the marches (values, no descent trees), 2 only the descent trees of
// marched fields (the marches are done before the timed loop; first 8 anchors),
// 3 the whole table on two threads (CPU seconds of both, against one thread's
// breadth-first passes: what the second thread costs beyond the work).
struct LargeTableInputs {
  OccupancyGrid grid;
  RelayTree tree;
};
const LargeTableInputs& LargeTable() {
  static const LargeTableInputs* inputs = [] {
    OccupancyGrid grid = Smoke() ? benchmarking::LargeScenarioCrop(300) : MakeLargeScenarioGrid(1);
    const Point2 bs = NearestFreeToCentre(grid);
    RelayTreeRequest request{bs, {}};
    const std::vector<Point2> positions = RandomReachableGoals(grid, bs, Smoke() ? 50 : 2000, 1);
    for (size_t i = 0; i < positions.size(); ++i) request.goals.push_back({absl::StrCat("g", i), positions[i]});
    FieldCache cache;
    RelayTree tree = BuildRelayTree(grid, request, LineOfSightModel::Create(10.0).value(), cache).value();
    return new LargeTableInputs{std::move(grid), std::move(tree)};
  }();
  return *inputs;
}

void BM_TravelTableLarge(benchmark::State& state) {
  const LargeTableInputs& in = LargeTable();
  const std::vector<CellIndex> anchors = TravelTable::AnchorsOf(in.tree);
  const std::vector<CellIndex> points = TravelTable::PointsOf(in.tree);
  const auto domain = SpeedGrid::Uniform(in.grid);
  const int part = static_cast<int>(state.range(0));
  const size_t sample = std::min<size_t>(anchors.size(), 8);
  std::vector<FastMarcher> marched;
  if (part == 2) {
    for (size_t a = 0; a < sample; ++a) {
      marched.push_back(FastMarcher::Create(domain, {anchors[a]}).value());
      (void)marched.back().EnsureFrozen(points);
    }
  }
  std::vector<int32_t> scratch(static_cast<size_t>(in.grid.cell_count()), 0);
  double cpu_s = 0.0;
  int64_t tree_cells = 0;
  for (auto _ : state) {
    const double before = CpuSeconds();
    if (part == 0 || part == 3) {
      FieldCache cache;
      auto table = ComputeTravelTable(in.grid, in.tree, cache, part == 0 ? 1 : 2);
      benchmark::DoNotOptimize(table);
    } else if (part == 1) {
      for (size_t a = 0; a < sample; ++a) {
        auto march = FastMarcher::Create(domain, {anchors[a]});
        benchmark::DoNotOptimize(march->EnsureFrozen(points));
      }
    } else {
      tree_cells = 0;
      for (const FastMarcher& march : marched) {
        auto tree = DescentTree::Build(march, points, &scratch);
        tree_cells += tree->tree_cells();
      }
    }
    cpu_s = CpuSeconds() - before;
  }
  const size_t passes = part == 0 || part == 3 ? anchors.size() : sample;
  // One pass per source on the calling thread: the floor of one march.
  const double bfs_s = MeasureBreadthFirstFloor(in.grid, absl::MakeConstSpan(anchors).first(passes), 1).cpu_s;
  state.counters["anchors"] = static_cast<double>(anchors.size());
  state.counters["points"] = static_cast<double>(points.size());
  state.counters["cpu_ms_per_anchor"] = cpu_s * 1e3 / static_cast<double>(passes);
  state.counters["bfs_ms_per_anchor"] = bfs_s * 1e3 / static_cast<double>(passes);
  state.counters["table_over_bfs"] = cpu_s / bfs_s;
  if (part == 2) state.counters["tree_cells_per_anchor"] = static_cast<double>(tree_cells) / passes;
}
BENCHMARK(BM_TravelTableLarge)->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond)->Iterations(1);

// The large scenario on a grid (a crop of the large grid, or all of it).
// Counters: plan CPU seconds `cpu_s` and, for growth across maps, the plan
// CPU per cell of the grid and per free cell reachable from the BS.
void LargeScenario(benchmark::State& state, const OccupancyGrid& grid, int goals, int robots, const Point2& bs) {
  PlanRequest request;
  request.base_station = bs;
  const std::vector<Point2> positions = RandomReachableGoals(grid, bs, goals, 1);
  for (size_t i = 0; i < positions.size(); ++i) request.goals.push_back({absl::StrCat("g", i), positions[i]});
  for (int r = 0; r < robots; ++r) request.robots.push_back({absl::StrCat("r", r), bs});
  request.strategy = Strategy::kC1RelayLevelLowestChains;
  PlanResult result;
  double cpu_s = 0.0;
  for (auto _ : state) {
    FieldCache cache;  // the default bound, as the server uses
    const double cpu_before = CpuSeconds();
    Plan(state, grid, request, cache, &result);
    cpu_s = CpuSeconds() - cpu_before;
  }
  Report(state, result);
  state.counters["cpu_s"] = cpu_s;
  const auto reachable = static_cast<double>(ReachableFreeCells(grid, bs).size());
  state.counters["cells"] = static_cast<double>(grid.cell_count());
  state.counters["reachable_cells"] = reachable;
  state.counters["cpu_us_per_cell"] = cpu_s * 1e6 / static_cast<double>(grid.cell_count());
  state.counters["cpu_us_per_reachable_cell"] = cpu_s * 1e6 / reachable;
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  state.counters["peak_rss_mib"] = static_cast<double>(usage.ru_maxrss) / 1024.0;
  const std::vector<CellIndex> anchors = TravelTable::AnchorsOf(result.tree);
  const double bfs_ms = MeasureBreadthFirstFloor(grid, anchors, PipelineOptions().threads).wall_ms;
  state.counters["bfs_floor_ms"] = bfs_ms;
  for (const StageTiming& t : result.timings) {
    if (t.stage == "cluster_costs") state.counters["table_over_bfs"] = t.milliseconds / bfs_ms;
  }
}

void BM_LargeScenario(benchmark::State& state) {
  static const OccupancyGrid grid = MakeLargeScenarioGrid(1);
  LargeScenario(state, grid, Smoke() ? 50 : static_cast<int>(state.range(0)),
                Smoke() ? 20 : static_cast<int>(state.range(1)), NearestFreeToCentre(grid));
}
BENCHMARK(BM_LargeScenario)
    ->Args({1000, 50})
    ->Args({2000, 100})
    ->Args({5000, 200})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

// Growth with grid side: square crops (side state.range(0)) of the large
// grid's top-left corner, 1000 goals and 50 robots.
void BM_LargeScenarioCrop(benchmark::State& state) {
  const int side = Smoke() ? 300 : static_cast<int>(state.range(0));
  const OccupancyGrid crop = benchmarking::LargeScenarioCrop(side);
  LargeScenario(state, crop, Smoke() ? 50 : 1000, Smoke() ? 20 : 50, NearestFreeToCentre(crop));
}
BENCHMARK(BM_LargeScenarioCrop)
    ->Arg(500)
    ->Arg(1000)
    ->Arg(1414)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

// The held-out kinds of maps (issue 16), planned as BM_LargeScenario/1000/50
// (1000 goals, 50 robots, C1; BS at the free cell nearest the centre of the
// largest free component): the real 5 cm SLAM map uos_avz
// (../shared/maps, RELAYPLAN_SOURCE_DIR as in relay_benchmark) and an
// office floor plan of 4.8 M cells: the embedded office map with each cell
// made 8 x 8 cells of 5 cm (1832 x 2624 cells, a 92 x 131 m floor, walls
// and doors 8 cells thick). Compare cpu_us_per_cell with the large scenario's.
OccupancyGrid ScaledOfficeMap(int factor) {
  const OccupancyGrid& office = DefaultMap();
  OccupancyMessage message;
  message.width = office.width() * factor;
  message.height = office.height() * factor;
  message.resolution = 0.05;
  message.data.resize(static_cast<size_t>(message.width) * message.height);
  for (int y = 0; y < message.height; ++y) {
    for (int x = 0; x < message.width; ++x) {
      const bool blocked = office.IsBlocked(office.Index(x / factor, y / factor));
      message.data[static_cast<size_t>(y) * message.width + x] = blocked ? 100 : 0;
    }
  }
  return OccupancyGrid::Create(std::move(message)).value();
}

void BM_HeldOutMap(benchmark::State& state, const std::string& kind) {
  std::optional<OccupancyGrid> grid;
  if (kind == "office") {
    grid.emplace(ScaledOfficeMap(Smoke() ? 1 : 8));
  } else {
    const char* source = std::getenv("RELAYPLAN_SOURCE_DIR");
    auto message = LoadMapFile(std::string(source ? source : ".") + "/../shared/maps/" + kind);
    if (!message.ok()) {
      state.SkipWithError(std::string(message.status().message()).c_str());
      return;
    }
    grid.emplace(OccupancyGrid::Create(*std::move(message)).value());
  }
  LargeScenario(state, *grid, Smoke() ? 50 : 1000, Smoke() ? 20 : 50, NearestFreeToCentreOfLargestComponent(*grid));
}
BENCHMARK_CAPTURE(BM_HeldOutMap, avz, std::string("uos_avz/avz.yaml"))
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_HeldOutMap, office_5cm, std::string("office"))
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

}  // namespace
}  // namespace relayplan

