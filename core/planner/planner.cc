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
};

StrategyRun RunStrategy(const OccupancyGrid& grid, const CommunicationModel& model, const RelayTree& tree,
                        const ClusterCosts& costs, const TravelTable& table, const PlanRequest& request,
                        Strategy strategy, int usable, FieldCache& cache, const StopCondition& stop) {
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
  auto plan =
      ExecuteMission(grid, tree, request.robots, run.order, costs.distance, request.mission, cache, stop, &table);
  if (!plan.ok()) {
    run.status = plan.status();
    return run;
  }
  run.plan = *std::move(plan);
  const absl::Status valid = ValidatePlan(grid, model, tree, request.robots, request.mission, run.plan);
  run.status = valid.ok() ? absl::OkStatus()
                          : absl::InternalError(absl::StrCat("the plan of ", std::string(StrategyShortName(strategy)),
                                                             " failed validation: ", valid.message()));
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
                        stop);
    }
    RELAYPLAN_RETURN_IF_ERROR(run.status);
    result.strategy = *request.strategy;
    result.order = std::move(run.order);
    result.plan = std::move(run.plan);
    return result;
  }

  const std::vector<Strategy>& strategies = AllStrategies();
  std::vector<StrategyRun> runs(strategies.size());
  {
    StageTimer timer("auto", cache, &result.timings);
    (void)ParallelFor(static_cast<int>(strategies.size()), request.threads, [&](int i) -> absl::Status {
      runs[i] =
          RunStrategy(grid, model, result.tree, result.costs, *table, request, strategies[i], usable, cache, stop);
      return absl::OkStatus();
    });
  }
  int best = -1;
  for (size_t i = 0; i < runs.size(); ++i) {
    if (runs[i].status.code() == absl::StatusCode::kInternal) return runs[i].status;
    if (!runs[i].status.ok()) continue;
    if (best < 0 || runs[i].plan.mission_time_s < runs[best].plan.mission_time_s) best = static_cast<int>(i);
  }
  if (best < 0) {
    if (stop.ShouldStop()) return stop.Status();
    return runs.front().status;
  }
  result.automatic = true;
  result.strategy = strategies[best];
  for (size_t i = 0; i < runs.size(); ++i) {
    if (static_cast<int>(i) == best) continue;
    StrategyOutcome outcome;
    outcome.strategy = strategies[i];
    outcome.ok = runs[i].status.ok();
    outcome.mission_time_s = outcome.ok ? runs[i].plan.mission_time_s : 0.0;
    if (!outcome.ok) outcome.error = std::string(runs[i].status.message());
    result.runners_up.push_back(std::move(outcome));
  }
  std::stable_sort(result.runners_up.begin(), result.runners_up.end(),
                   [](const StrategyOutcome& a, const StrategyOutcome& b) {
                     if (a.ok != b.ok) return a.ok;
                     return a.ok && a.mission_time_s < b.mission_time_s;
                   });
  result.order = std::move(runs[best].order);
  result.plan = std::move(runs[best].plan);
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
