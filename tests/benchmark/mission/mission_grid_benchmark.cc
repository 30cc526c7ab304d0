// Mission figures over the paper's evaluation grid (Sect. 6) on the embedded
// map: BS centre and extreme, 100 / 200 / 500 goals (uniform over reachable
// free cells), 5 / 10 / 20 / 50 robots starting at the BS, range 10 m,
// 0.2 m/s, seeds 1..S (S = RELAYPLAN_GRID_SEEDS, default 3; the smoke run
// plans one seed of the 100-goal, 10-robot instances only). Each benchmark plans every seed once
// per iteration; its counters are means over the seeds:
//   mission_s          mission time
//   bound_s            the plan's lower bound (lower_bound.h)
//   mission_per_bound  mission time / lower bound
//   mission_per_reach_bound  mission time / the bound without its span term
//                      (max(reach, serving), the bound until 2026-12)
//   span_share         instances where the span term is the bound
//   served_share       served goals / goals
//   tree_relays_per_served_goal  relay robots the planned clusters need, per served goal
//   relay_posts_filled_per_served_goal  relay posts filled over the mission (Plan::relay_posts_filled), per served goal
// The time is the planning time of all seeds (fields included, cold cache).
// BM_LowerBoundTerms times the bound alone.
#include <algorithm>
#include <cstdlib>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "benchmark/benchmark.h"
#include "core/fmm/field_cache.h"
#include "core/grid/scenarios.h"
#include "core/mission/lower_bound.h"
#include "core/planner/planner.h"

namespace relayplan {
namespace {

bool Smoke() { return std::getenv("RELAYPLAN_BENCHMARK_SMOKE") != nullptr; }

int Seeds() {
  if (Smoke()) return 1;
  const char* seeds = std::getenv("RELAYPLAN_GRID_SEEDS");
  return seeds != nullptr ? std::max(1, std::atoi(seeds)) : 3;
}

PlanRequest GridRequest(const std::string& bs_name, int goals, int robots, int seed,
                        std::optional<Strategy> strategy) {
  const Point2 bs = DefaultBaseStation(bs_name).value();
  PlanRequest request;
  request.base_station = bs;
  const std::vector<Point2> positions = RandomReachableGoals(DefaultMap(), bs, goals, seed);
  for (size_t i = 0; i < positions.size(); ++i) request.goals.push_back({absl::StrCat("g", i), positions[i]});
  for (int r = 0; r < robots; ++r) request.robots.push_back({absl::StrCat("r", r), bs});
  request.strategy = strategy;
  return request;
}

struct Means {
  double mission_s = 0.0;
  double bound_s = 0.0;
  double mission_per_bound = 0.0;
  double mission_per_reach_bound = 0.0;
  double span_share = 0.0;
  double served_share = 0.0;
  double tree_relays_per_served_goal = 0.0;
  double relay_posts_filled_per_served_goal = 0.0;
};

void Add(const PlanResult& result, const PlanRequest& request, Means& sum) {
  const Plan& plan = result.plan;
  const auto served = static_cast<double>(plan.services.size());
  int tree_relays = 0;
  for (const Cluster& c : result.tree.clusters) tree_relays += c.relays_required();
  sum.mission_s += plan.mission_time_s;
  sum.bound_s += plan.lower_bound_s;
  sum.mission_per_bound += plan.lower_bound_s > 0 ? plan.mission_time_s / plan.lower_bound_s : 0.0;
  sum.served_share += served / static_cast<double>(request.goals.size());
  const LowerBoundTerms terms = PlanLowerBoundTerms(DefaultMap(), result.tree, plan, request.mission);
  const double reach_bound = std::max(terms.reach_s, terms.serving_s);
  sum.mission_per_reach_bound += reach_bound > 0 ? plan.mission_time_s / reach_bound : 0.0;
  sum.span_share += terms.span_s > reach_bound ? 1.0 : 0.0;
  sum.tree_relays_per_served_goal += served > 0 ? tree_relays / served : 0.0;
  sum.relay_posts_filled_per_served_goal += served > 0 ? plan.relay_posts_filled / served : 0.0;
}

void RunGrid(benchmark::State& state, std::optional<Strategy> strategy) {
  const std::string bs_name = state.range(0) == 0 ? "centre" : "extreme";
  const int goals = static_cast<int>(state.range(1));
  const int robots = static_cast<int>(state.range(2));
  const bool planned = !Smoke() || (goals == 100 && robots == 10);
  const int seeds = planned ? Seeds() : 0;
  std::vector<PlanRequest> requests;
  for (int seed = 1; seed <= seeds; ++seed) requests.push_back(GridRequest(bs_name, goals, robots, seed, strategy));
  Means sum;
  for (auto _ : state) {
    sum = Means();
    for (const PlanRequest& request : requests) {
      FieldCache cache;
      auto result = PlanDeployment(DefaultMap(), request, cache);
      if (!result.ok()) {
        state.SkipWithError(std::string(result.status().message()).c_str());
        return;
      }
      Add(*result, request, sum);
    }
  }
  const double n = std::max(seeds, 1);
  state.counters["mission_s"] = sum.mission_s / n;
  state.counters["bound_s"] = sum.bound_s / n;
  state.counters["mission_per_bound"] = sum.mission_per_bound / n;
  state.counters["mission_per_reach_bound"] = sum.mission_per_reach_bound / n;
  state.counters["span_share"] = sum.span_share / n;
  state.counters["served_share"] = sum.served_share / n;
  state.counters["tree_relays_per_served_goal"] = sum.tree_relays_per_served_goal / n;
  state.counters["relay_posts_filled_per_served_goal"] = sum.relay_posts_filled_per_served_goal / n;
}

void GridArgs(benchmark::internal::Benchmark* b) {
  b->ArgNames({"bs_extreme", "goals", "robots"});
  for (int bs : {0, 1})
    for (int goals : {100, 200, 500})
      for (int robots : {5, 10, 20, 50}) b->Args({bs, goals, robots});
  b->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
}

void BM_GridAuto(benchmark::State& state) { RunGrid(state, std::nullopt); }
BENCHMARK(BM_GridAuto)->Apply(GridArgs);

void BM_GridC1(benchmark::State& state) { RunGrid(state, Strategy::kC1RelayLevelLowestChains); }
BENCHMARK(BM_GridC1)->Apply(GridArgs);

// The bound's cost alone: the terms for goals at random reachable cells of
// the embedded map and 50 robots at the BS (Prim's O(C²) dominates).
void BM_LowerBoundTerms(benchmark::State& state) {
  const Point2 bs = DefaultBaseStation("centre").value();
  const int goals = Smoke() ? 100 : static_cast<int>(state.range(0));
  std::vector<CellIndex> cells;
  for (const Point2& p : RandomReachableGoals(DefaultMap(), bs, goals, 1)) {
    cells.push_back(DefaultMap().Index(*DefaultMap().WorldToCell(p)));
  }
  const std::vector<Point2> starts(50, bs);
  LowerBoundTerms terms;
  for (auto _ : state) {
    terms = ComputeLowerBoundTerms(DefaultMap(), starts, cells, MissionOptions());
    benchmark::DoNotOptimize(terms);
  }
  state.counters["span_s"] = terms.span_s;
  state.counters["reach_s"] = terms.reach_s;
}
BENCHMARK(BM_LowerBoundTerms)->Arg(500)->Arg(2000)->Arg(10000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace relayplan
