#include "server/planner_adapter.h"

#include <algorithm>
#include <string>
#include <utility>

#include "absl/strings/str_cat.h"
#include "core/comm/line_of_sight_model.h"
#include "core/common/status_macros.h"
#include "core/fmm/field_cache.h"
#include "core/mission/executor.h"
#include "core/mission/plan_validator.h"
#include "core/relay/relay_tree_builder.h"

namespace relayplan::server {
namespace {

using Clock = std::chrono::steady_clock;

// Wall time and field-cache traffic of one stage. The cache is shared by
// concurrent calls, so under load the counts include their lookups too.
class StageClock {
 public:
  StageClock(std::string stage, const FieldCache& cache)
      : stage_(std::move(stage)), cache_(cache), start_(Clock::now()), before_(cache.stats()) {}

  void Finish(std::vector<StageTiming>& timings) const {
    const relayplan::FieldCacheStats after = cache_.stats();
    timings.push_back(StageTiming{stage_, std::chrono::duration<double, std::milli>(Clock::now() - start_).count(),
                                  after.hits - before_.hits, after.misses - before_.misses});
  }

 private:
  std::string stage_;
  const FieldCache& cache_;
  Clock::time_point start_;
  relayplan::FieldCacheStats before_;
};

}  // namespace

Planner::Planner(PlannerOptions options)
    : options_(options), field_cache_(std::make_unique<FieldCache>(FieldCacheOptions{options.field_cache_bytes})) {}

Planner::~Planner() = default;

absl::StatusOr<RelayTree> Planner::ComputeRelayTree(const OccupancyGrid& grid, const RelayTreeInputs& inputs,
                                                    const StopCondition& stop) const {
  RELAYPLAN_ASSIGN_OR_RETURN(LineOfSightModel model, LineOfSightModel::Create(inputs.comm_range_m));
  return BuildRelayTree(grid, RelayTreeRequest{inputs.base_station, inputs.goals}, model, *field_cache_, stop);
}

absl::StatusOr<PrunedTree> Planner::PruneAndCost(const OccupancyGrid& grid, const RelayTree& tree,
                                                 const std::vector<Robot>& robots, const MissionOptions& mission,
                                                 const StopCondition& stop) const {
  RELAYPLAN_RETURN_IF_ERROR(ValidateMissionInput(grid, robots, mission));
  const std::vector<bool> reaching = RobotsReachingBaseStation(grid, tree, robots);
  const int usable = static_cast<int>(std::count(reaching.begin(), reaching.end(), true));
  if (usable == 0) {
    return absl::InvalidArgumentError(
        "robots: none of the robots can reach the base station (their start cells are not connected to it)");
  }
  PrunedTree pruned;
  pruned.usable_robots = usable;
  for (const Cluster& cluster : tree.clusters) {
    if (cluster.relays_required() + 1 > usable) pruned.removed_clusters.push_back(cluster.id);
  }
  pruned.tree = PruneClustersForTeam(tree, usable);
  if (pruned.tree.clusters.empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat("robots: the ", usable, " robots that reach the base station cannot serve any cluster"));
  }
  const StageClock clock("cluster_costs", *field_cache_);
  RELAYPLAN_ASSIGN_OR_RETURN(pruned.table, ComputeTravelTable(grid, pruned.tree, *field_cache_,
                                                              TableOptions(), stop));
  RELAYPLAN_ASSIGN_OR_RETURN(pruned.costs, ClusterCostsFromTravelTable(pruned.tree, pruned.table));
  clock.Finish(pruned.timings);
  return pruned;
}

absl::StatusOr<OrderOutcome> Planner::OrderClusters(const OccupancyGrid& grid, const RelayTree& tree,
                                                    const std::vector<Robot>& robots, Strategy strategy,
                                                    const StopCondition& stop) const {
  OrderOutcome outcome;
  RELAYPLAN_ASSIGN_OR_RETURN(outcome.pruned, PruneAndCost(grid, tree, robots, MissionOptions{}, stop));
  OrderOptions options;
  options.strategy = strategy;
  options.robots = outcome.pruned.usable_robots;
  options.tour.time_budget = options_.tour_budget;
  options.tour.stop = &stop;
  options.expected_map_digest = grid.digest();
  const StageClock clock("order", *field_cache_);
  RELAYPLAN_ASSIGN_OR_RETURN(outcome.order,
                             relayplan::OrderClusters(outcome.pruned.tree, outcome.pruned.costs, options));
  clock.Finish(outcome.pruned.timings);
  if (stop.ShouldStop()) return stop.Status();
  return outcome;
}

absl::StatusOr<AllocateOutcome> Planner::Allocate(const OccupancyGrid& grid, const RelayTree& tree,
                                                  const ClusterOrder& order, const std::vector<Robot>& robots,
                                                  const MissionOptions& mission, const StopCondition& stop) const {
  AllocateOutcome outcome;
  RELAYPLAN_ASSIGN_OR_RETURN(outcome.pruned, PruneAndCost(grid, tree, robots, mission, stop));
  {
    const StageClock clock("execute", *field_cache_);
    RELAYPLAN_ASSIGN_OR_RETURN(outcome.plan, ExecuteMission(grid, outcome.pruned.tree, robots, order,
                                                            outcome.pruned.costs.distance, mission, *field_cache_,
                                                            stop, &outcome.pruned.table));
    clock.Finish(outcome.pruned.timings);
  }
  const StageClock clock("validate_plan", *field_cache_);
  RELAYPLAN_ASSIGN_OR_RETURN(const LineOfSightModel model, LineOfSightModel::Create(tree.range_m));
  if (absl::Status valid = ValidatePlan(grid, model, outcome.pruned.tree, robots, mission, outcome.plan);
      !valid.ok()) {
    return absl::InternalError(absl::StrCat("the plan failed validation (a bug): ", valid.message()));
  }
  clock.Finish(outcome.pruned.timings);
  return outcome;
}

absl::StatusOr<PlanResult> Planner::PlanDeployment(const OccupancyGrid& grid, const RelayTreeInputs& inputs,
                                                   const std::vector<Robot>& robots, std::optional<Strategy> strategy,
                                                   const MissionOptions& mission, const StopCondition& stop) const {
  PlanRequest request;
  request.base_station = inputs.base_station;
  request.goals = inputs.goals;
  request.robots = robots;
  request.strategy = strategy;
  request.range_m = inputs.comm_range_m;
  request.mission = mission;
  request.tour_budget = options_.tour_budget;
  request.threads = options_.threads_per_request;
  request.memory_budget_bytes = options_.request_memory_bytes;
  return relayplan::PlanDeployment(grid, request, *field_cache_, stop);
}

FieldCacheStats Planner::field_cache_stats() const {
  const relayplan::FieldCacheStats stats = field_cache_->stats();
  return FieldCacheStats{stats.hits, stats.misses, stats.bytes};
}

}  // namespace relayplan::server
