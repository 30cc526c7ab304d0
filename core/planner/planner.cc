#include "core/planner/planner.h"

#include <algorithm>
#include <atomic>
#include <optional>
#include <utility>

#include "absl/strings/str_cat.h"
#include "core/comm/line_of_sight_model.h"
#include "core/common/parallel_for.h"
#include "core/common/status_macros.h"
#include "core/mission/executor.h"
#include "core/mission/plan_validator.h"
#include "core/relay/relay_tree_builder.h"

namespace relayplan {
namespace {

using Clock = std::chrono::steady_clock;

// Records a stage's wall time and cache traffic into `timings`.
class StageTimer {
 public:
  StageTimer(std::string stage, FieldCache& cache, std::vector<StageTiming>* timings)
      : stage_(std::move(stage)), cache_(cache), timings_(timings), start_(Clock::now()), before_(cache.stats()) {}
  ~StageTimer() {
    const FieldCacheStats after = cache_.stats();
    timings_->push_back(StageTiming{stage_,
                                    std::chrono::duration<double, std::milli>(Clock::now() - start_).count(),
                                    after.hits - before_.hits, after.misses - before_.misses});
  }

 private:
  std::string stage_;
  FieldCache& cache_;
  std::vector<StageTiming>* timings_;
  Clock::time_point start_;
  FieldCacheStats before_;
};

TravelTableOptions TableOptions(const PlanRequest& request) {
  TravelTableOptions options;
  options.threads = request.threads;
  options.max_bytes = request.memory_budget_bytes;
  return options;
}

struct StrategyRun {
  absl::Status status = absl::UnknownError("not run");
  ClusterOrder order;
  Plan plan;
  // AUTO in PIPELINED mode: the same order executed in PAPER mode too.
  std::optional<Plan> paper_plan;
};

// Runs one strategy in request.mission.execution's mode; with `both_modes`,
// also in PAPER mode (from the same execution).
StrategyRun RunStrategy(const OccupancyGrid& grid, const CommunicationModel& model, const RelayTree& tree,
                        const ClusterCosts& costs, const TravelTable& table, const PlanRequest& request,
                        Strategy strategy, int usable, FieldCache& cache, const StopCondition& stop,
                        bool both_modes) {
  StrategyRun run;
  OrderOptions options;
  options.strategy = strategy;
  options.robots = usable;
  options.expected_map_digest = grid.digest();
  options.tour.stop = &stop;
  options.tour.time_budget = request.tour_budget;
  auto order = OrderClusters(tree, costs, options);
  if (!order.ok()) {
    run.status = order.status();
    return run;
  }
  run.order = *std::move(order);
  const auto validate = [&](const Plan& plan) {
    const absl::Status valid = ValidatePlan(grid, model, tree, request.robots, request.mission, plan);
    return valid.ok() ? absl::OkStatus()
                      : absl::InternalError(absl::StrCat("the ", ExecutionModeName(plan.execution), " plan of ",
                                                         std::string(StrategyShortName(strategy)),
                                                         " failed validation: ", valid.message()));
  };
  if (both_modes) {
    auto plans = ExecuteMissionBothModes(grid, tree, request.robots, run.order, costs.distance, request.mission,
                                         cache, stop, &table);
    if (!plans.ok()) {
      run.status = plans.status();
      return run;
    }
    run.plan = *std::move(plans->pipelined);
    run.paper_plan = std::move(plans->paper);
    run.status = validate(run.plan);
    if (run.status.ok()) run.status = validate(*run.paper_plan);
    return run;
  }
  auto plan =
      ExecuteMission(grid, tree, request.robots, run.order, costs.distance, request.mission, cache, stop, &table);
  if (!plan.ok()) {
    run.status = plan.status();
    return run;
  }
  run.plan = *std::move(plan);
  run.status = validate(run.plan);
  return run;
}

}  // namespace

absl::StatusOr<ClusterCosts> ClusterCostsFromTravelTable(const RelayTree& tree, const TravelTable& table) {
  if (!table.Fits(tree)) return absl::InvalidArgumentError("travel table: it was made for another tree");
  const int k = static_cast<int>(tree.clusters.size());
  std::vector<CellIndex> vertices{tree.base_station_cell.index};
  for (const Cluster& cluster : tree.clusters) vertices.push_back(cluster.x_mc.index);
  Eigen::MatrixXd distance = Eigen::MatrixXd::Zero(k + 1, k + 1);
  for (int v = 0; v <= k; ++v) {
    for (int w = v + 1; w <= k; ++w) {
      distance(v, w) = table.Distance(vertices[v], vertices[w]);
      distance(w, v) = distance(v, w);
    }
  }
  std::vector<std::vector<double>> goal_distances(k);
  for (int c = 0; c < k; ++c) {
    for (const int g : tree.clusters[c].goals) {
      goal_distances[c].push_back(table.Distance(vertices[c + 1], tree.goal_cells[g]));
    }
  }
  return MakeClusterCosts(std::move(distance), goal_distances);
}

absl::StatusOr<ClusterCosts> ComputeClusterCosts(const OccupancyGrid& grid, const RelayTree& tree,
                                                 FieldCache& cache, int threads, const StopCondition& stop) {
  RELAYPLAN_ASSIGN_OR_RETURN(const TravelTable table, ComputeTravelTable(grid, tree, cache, threads, stop));
  return ClusterCostsFromTravelTable(tree, table);
}

absl::StatusOr<PlanResult> PlanFromTree(const OccupancyGrid& grid, RelayTree tree, ClusterCosts costs,
                                        const PlanRequest& request, FieldCache& cache, const StopCondition& stop,
                                        const TravelTable* table) {
  RELAYPLAN_RETURN_IF_ERROR(ValidateMissionInput(grid, request.robots, request.mission));
  RELAYPLAN_ASSIGN_OR_RETURN(const LineOfSightModel model, LineOfSightModel::Create(request.range_m));
  if (request.tour_budget <= std::chrono::nanoseconds::zero()) {
    return absl::InvalidArgumentError("timeout: the tour budget must be positive");
  }
  const std::vector<bool> reaching = RobotsReachingBaseStation(grid, tree, request.robots);
  const int usable = static_cast<int>(std::count(reaching.begin(), reaching.end(), true));

  PlanResult result;
  result.tree = std::move(tree);
  result.costs = std::move(costs);
  if (result.tree.clusters.empty() || usable == 0) {
    // Nothing to order: every goal is unserved (or there were none to serve).
    result.plan.map_digest = grid.digest();
    result.plan.unserved = result.tree.unserved;
    for (size_t r = 0; r < request.robots.size(); ++r) {
      result.plan.robots.push_back(RobotPlan{request.robots[r].id, request.robots[r].start, reaching[r], {}, 0.0});
    }
    result.strategy = request.strategy.value_or(Strategy::kS1ClusterDistance);
    result.automatic = !request.strategy.has_value();
    result.execution = request.mission.execution;
    result.plan.execution = request.mission.execution;
    result.order.map_digest = grid.digest();
    result.order.strategy = result.strategy;
    return result;
  }

  std::optional<TravelTable> own_table;
  if (table == nullptr) {
    StageTimer timer("travel_table", cache, &result.timings);
    RELAYPLAN_ASSIGN_OR_RETURN(own_table, ComputeTravelTable(grid, result.tree, cache, TableOptions(request), stop));
    table = &*own_table;
  }
  if (request.strategy) {
    StrategyRun run;
    {
      StageTimer timer("order_and_execute", cache, &result.timings);
      run = RunStrategy(grid, model, result.tree, result.costs, *table, request, *request.strategy, usable, cache,
                        stop, /*both_modes=*/false);
    }
    RELAYPLAN_RETURN_IF_ERROR(run.status);
    result.strategy = *request.strategy;
    result.execution = request.mission.execution;
    result.order = std::move(run.order);
    result.plan = std::move(run.plan);
    return result;
  }

  const std::vector<Strategy>& strategies = AllStrategies();
  const bool both_modes = request.mission.execution == ExecutionMode::kPipelined;
  std::vector<StrategyRun> runs(strategies.size());
  {
    StageTimer timer("auto", cache, &result.timings);
    (void)ParallelFor(static_cast<int>(strategies.size()), request.threads, [&](int i) -> absl::Status {
      runs[i] =
          RunStrategy(grid, model, result.tree, result.costs, *table, request, strategies[i], usable, cache, stop,
                      both_modes);
      return absl::OkStatus();
    });
  }
  // Candidates: each strategy's plan in the requested mode and, in
  // PIPELINED mode, its PAPER plan too; the shortest mission wins (ties: the
  // earlier strategy, then PIPELINED).
  struct Candidate {
    int run;
    Plan* plan;
  };
  std::vector<Candidate> candidates;
  for (size_t i = 0; i < runs.size(); ++i) {
    if (runs[i].status.code() == absl::StatusCode::kInternal) return runs[i].status;
    if (!runs[i].status.ok()) continue;
    candidates.push_back({static_cast<int>(i), &runs[i].plan});
    if (runs[i].paper_plan) candidates.push_back({static_cast<int>(i), &*runs[i].paper_plan});
  }
  int best = -1;
  for (size_t k = 0; k < candidates.size(); ++k) {
    if (best < 0 || candidates[k].plan->mission_time_s < candidates[best].plan->mission_time_s) {
      best = static_cast<int>(k);
    }
  }
  if (best < 0) {
    if (stop.ShouldStop()) return stop.Status();
    return runs.front().status;
  }
  const int best_run = candidates[best].run;
  result.automatic = true;
  result.strategy = strategies[best_run];
  result.execution = candidates[best].plan->execution;
  for (size_t k = 0; k < candidates.size(); ++k) {
    if (static_cast<int>(k) == best) continue;
    StrategyOutcome outcome;
    outcome.strategy = strategies[candidates[k].run];
    outcome.execution = candidates[k].plan->execution;
    outcome.ok = true;
    outcome.mission_time_s = candidates[k].plan->mission_time_s;
    result.runners_up.push_back(std::move(outcome));
  }
  for (size_t i = 0; i < runs.size(); ++i) {
    if (runs[i].status.ok()) continue;
    StrategyOutcome outcome;
    outcome.strategy = strategies[i];
    outcome.execution = request.mission.execution;
    outcome.error = std::string(runs[i].status.message());
    result.runners_up.push_back(std::move(outcome));
  }
  std::stable_sort(result.runners_up.begin(), result.runners_up.end(),
                   [](const StrategyOutcome& a, const StrategyOutcome& b) {
                     if (a.ok != b.ok) return a.ok;
                     return a.ok && a.mission_time_s < b.mission_time_s;
                   });
  result.plan = std::move(*candidates[best].plan);
  result.order = std::move(runs[best_run].order);
  return result;
}

absl::StatusOr<PlanResult> PlanDeployment(const OccupancyGrid& grid, const PlanRequest& request, FieldCache& cache,
                                          const StopCondition& stop) {
  RELAYPLAN_ASSIGN_OR_RETURN(const LineOfSightModel model, LineOfSightModel::Create(request.range_m));
  RELAYPLAN_RETURN_IF_ERROR(ValidateMissionInput(grid, request.robots, request.mission));
  std::vector<StageTiming> timings;
  RelayTree tree;
  {
    StageTimer timer("relay_tree", cache, &timings);
    RELAYPLAN_ASSIGN_OR_RETURN(
        tree, BuildRelayTree(grid, RelayTreeRequest{request.base_station, request.goals}, model, cache, stop));
  }
  const std::vector<bool> reaching = RobotsReachingBaseStation(grid, tree, request.robots);
  const int usable = static_cast<int>(std::count(reaching.begin(), reaching.end(), true));
  tree = PruneClustersForTeam(tree, usable);
  ClusterCosts costs;
  TravelTable table;
  {
    StageTimer timer("cluster_costs", cache, &timings);
    RELAYPLAN_ASSIGN_OR_RETURN(table, ComputeTravelTable(grid, tree, cache, TableOptions(request), stop));
    RELAYPLAN_ASSIGN_OR_RETURN(costs, ClusterCostsFromTravelTable(tree, table));
  }
  RELAYPLAN_ASSIGN_OR_RETURN(PlanResult result,
                             PlanFromTree(grid, std::move(tree), std::move(costs), request, cache, stop, &table));
  timings.insert(timings.end(), result.timings.begin(), result.timings.end());
  result.timings = std::move(timings);
  return result;
}

}  // namespace relayplan
