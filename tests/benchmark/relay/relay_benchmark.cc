// Relay-tree construction (issue targets: default scenario, BS centre, range
// 10 m, uniform random reachable goals; fields computed inside each iteration
// with a cold cache). Counters: clusters, relays (robots the clusters need,
// summed), relays per served goal, relay posts (distinct cells of chains and
// x_mc), shared posts (posts on two or more clusters' chain or x_mc) and
// their share of the posts.
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/strings/str_cat.h"
#include "benchmark/benchmark.h"
#include "core/comm/line_of_sight_model.h"
#include "core/fmm/field_cache.h"
#include "core/grid/map_loader.h"
#include "core/grid/scenarios.h"
#include "core/relay/relay_tree_builder.h"
#include "tests/benchmark/large_scenario_crop.h"

namespace relayplan {
namespace {

bool Smoke() { return std::getenv("RELAYPLAN_BENCHMARK_SMOKE") != nullptr; }

std::vector<Goal> MakeGoals(const std::vector<Point2>& positions) {
  std::vector<Goal> goals;
  goals.reserve(positions.size());
  for (size_t i = 0; i < positions.size(); ++i) goals.push_back({absl::StrCat("g", i), positions[i]});
  return goals;
}

void ReportTree(benchmark::State& state, const RelayTree& tree) {
  int relays = 0;
  int served = 0;
  absl::flat_hash_map<CellIndex, int> clusters_on_post;
  for (const Cluster& c : tree.clusters) {
    relays += c.relays_required();
    served += static_cast<int>(c.goals.size());
    if (c.at_base_station) continue;
    for (const GridPosition& p : c.chain) ++clusters_on_post[p.index];
    ++clusters_on_post[c.x_mc.index];
  }
  int shared = 0;
  for (const auto& [post, clusters] : clusters_on_post) shared += clusters > 1 ? 1 : 0;
  const auto posts = static_cast<double>(clusters_on_post.size());
  state.counters["clusters"] = static_cast<double>(tree.clusters.size());
  state.counters["relays"] = relays;
  state.counters["relays_per_served_goal"] = served > 0 ? static_cast<double>(relays) / served : 0.0;
  state.counters["clusters_per_goal"] = static_cast<double>(tree.clusters.size()) / tree.goals.size();
  state.counters["relay_posts"] = posts;
  state.counters["shared_posts"] = shared;
  state.counters["shared_post_share"] = posts > 0 ? shared / posts : 0.0;
}

void RunCold(benchmark::State& state, const OccupancyGrid& grid, const Point2& bs, int goal_count) {
  const RelayTreeRequest request{bs, MakeGoals(RandomReachableGoals(grid, bs, goal_count, 1))};
  const LineOfSightModel model = LineOfSightModel::Create(10.0).value();
  RelayTree tree;
  ThreadPool pool(1);  // as the pipeline's default 2 threads (a helper for large grids)
  for (auto _ : state) {
    FieldCache cache;
    auto built = BuildRelayTree(grid, request, model, cache, StopCondition(), &pool);
    if (!built.ok()) {
      state.SkipWithError(std::string(built.status().message()).c_str());
      return;
    }
    tree = *std::move(built);
    benchmark::DoNotOptimize(tree);
  }
  ReportTree(state, tree);
}

void BM_RelayTreeDefaultCentre(benchmark::State& state) {
  RunCold(state, DefaultMap(), DefaultBaseStation("centre").value(), static_cast<int>(state.range(0)));
}
BENCHMARK(BM_RelayTreeDefaultCentre)->Arg(100)->Arg(200)->Arg(500)->Unit(benchmark::kMillisecond);

void BM_RelayTreeDefaultExtreme(benchmark::State& state) {
  RunCold(state, DefaultMap(), DefaultBaseStation("extreme").value(), static_cast<int>(state.range(0)));
}
BENCHMARK(BM_RelayTreeDefaultExtreme)->Arg(100)->Arg(200)->Arg(500)->Unit(benchmark::kMillisecond);

void BM_RelayTreeLarge(benchmark::State& state) {
  static const OccupancyGrid grid = MakeLargeScenarioGrid(1);
  const int goals = Smoke() ? 50 : static_cast<int>(state.range(0));
  RunCold(state, grid, NearestFreeToCentre(grid), goals);
}
BENCHMARK(BM_RelayTreeLarge)->Arg(500)->Arg(1000)->Arg(2000)->Arg(5000)->Unit(benchmark::kMillisecond)->Iterations(1);

using benchmarking::LargeScenarioCrop;

void BM_RelayTreeGridSide(benchmark::State& state) {
  const int side = Smoke() ? 250 : static_cast<int>(state.range(0));
  const OccupancyGrid grid = LargeScenarioCrop(side);
  RunCold(state, grid, NearestFreeToCentre(grid), Smoke() ? 50 : 1000);
}
BENCHMARK(BM_RelayTreeGridSide)->Arg(500)->Arg(1000)->Arg(1414)->Arg(2000)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_RelayTreeSharedMap(benchmark::State& state, const std::string& relative) {
  const char* source = std::getenv("RELAYPLAN_SOURCE_DIR");
  const std::string path = std::string(source ? source : ".") + "/../shared/maps/" + relative;
  auto message = LoadMapFile(path);
  if (!message.ok()) {
    state.SkipWithError(std::string(message.status().message()).c_str());
    return;
  }
  const OccupancyGrid grid = OccupancyGrid::Create(*std::move(message)).value();
  RunCold(state, grid, NearestFreeToCentreOfLargestComponent(grid), 200);
}
BENCHMARK_CAPTURE(BM_RelayTreeSharedMap, willow, std::string("willow_garage/willow-2010-02-18-0.10.yaml"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RelayTreeSharedMap, avz, std::string("uos_avz/avz.yaml"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RelayTreeSharedMap, warehouse, std::string("nav2_warehouse/warehouse.yaml"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RelayTreeSharedMap, room64, std::string("movingai/room-64-64-16.map"))
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace relayplan

