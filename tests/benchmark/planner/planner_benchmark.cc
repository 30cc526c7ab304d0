// The whole pipeline on DESIGN.md's default scenario (issue 5 targets):
// cold (fresh field cache), warm (the same map and goals planned before with
// another strategy), AUTO, the cluster cost matrix on both cores, and the
// large scenario. Counters: mission time, stage milliseconds.
#include <sys/resource.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "benchmark/benchmark.h"
#include "core/fmm/field_cache.h"
#include "core/grid/scenarios.h"
#include "core/planner/planner.h"
#include "core/relay/relay_tree_builder.h"
#include "core/comm/line_of_sight_model.h"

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

void BM_LargeScenario(benchmark::State& state) {
  static const OccupancyGrid grid = MakeLargeScenarioGrid(1);
  const Point2 bs = NearestFreeToCentre(grid);
  const int goals = Smoke() ? 50 : static_cast<int>(state.range(0));
  const int robots = Smoke() ? 20 : static_cast<int>(state.range(1));
  PlanRequest request;
  request.base_station = bs;
  const std::vector<Point2> positions = RandomReachableGoals(grid, bs, goals, 1);
  for (size_t i = 0; i < positions.size(); ++i) request.goals.push_back({absl::StrCat("g", i), positions[i]});
  for (int r = 0; r < robots; ++r) request.robots.push_back({absl::StrCat("r", r), bs});
  request.strategy = Strategy::kC1RelayLevelLowestChains;
  PlanResult result;
  for (auto _ : state) {
    FieldCache cache;  // the default bound, as the server uses
    Plan(state, grid, request, cache, &result);
  }
  Report(state, result);
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  state.counters["peak_rss_mib"] = static_cast<double>(usage.ru_maxrss) / 1024.0;
}
BENCHMARK(BM_LargeScenario)
    ->Args({1000, 50})
    ->Args({2000, 100})
    ->Args({5000, 200})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

}  // namespace
}  // namespace relayplan

