#include "client/local_planner.h"

#include <algorithm>
#include <chrono>
#include <optional>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/comm/line_of_sight_model.h"
#include "core/common/status_macros.h"
#include "core/common/stop_condition.h"
#include "core/fmm/field_cache.h"
#include "core/mission/executor.h"
#include "core/mission/plan_validator.h"
#include "core/order/cluster_order.h"
#include "core/planner/planner.h"
#include "core/relay/relay_tree_builder.h"
#include "proto/api/field_violations.h"
#include "proto/api/fleet_conversion.h"
#include "proto/api/grid_conversion.h"
#include "proto/api/order_conversion.h"
#include "proto/api/plan_conversion.h"
#include "proto/api/relay_tree_conversion.h"
#include "proto/api/strategy.h"

namespace relayplan::client {
namespace {

namespace v1 = relayplan::v1;
using Clock = std::chrono::steady_clock;

constexpr double kDefaultSpeedMps = 0.2;

double MillisecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// The request's budget: its timeout when set and positive.
absl::StatusOr<StopCondition> StopFor(const google::protobuf::Duration& timeout, bool has_timeout,
                                      api::ViolationCollector& violations) {
  if (!has_timeout) return StopCondition();
  if (timeout.seconds() < 0 || timeout.nanos() < 0) {
    violations.Add("timeout", "must not be negative");
    return StopCondition();
  }
  const auto budget = std::chrono::seconds(timeout.seconds()) + std::chrono::nanoseconds(timeout.nanos());
  if (budget == std::chrono::nanoseconds::zero()) return StopCondition();
  return StopCondition::WithTimeout(budget);
}

// Records one stage into the response metrics with the cache traffic.
class Stage {
 public:
  Stage(std::string name, FieldCache& cache, v1::Metrics& metrics,
        const std::function<void(const std::string&)>& on_stage)
      : name_(std::move(name)), cache_(cache), metrics_(metrics), start_(Clock::now()), before_(cache.stats()) {
    if (on_stage) on_stage(name_);
  }
  ~Stage() {
    const FieldCacheStats after = cache_.stats();
    const StageTiming timing{name_, MillisecondsSince(start_), after.hits - before_.hits,
                             after.misses - before_.misses};
    api::AppendTimings({&timing, 1}, metrics_);
  }

 private:
  std::string name_;
  FieldCache& cache_;
  v1::Metrics& metrics_;
  Clock::time_point start_;
  FieldCacheStats before_;
};

void AddValidateStage(v1::Metrics& metrics, Clock::time_point start) {
  v1::StageTiming* timing = metrics.add_stages();
  timing->set_stage("validate");
  timing->set_duration_ms(MillisecondsSince(start));
}

double RangeOrDefault(double range_m, const std::string& path, api::ViolationCollector& violations) {
  if (!std::isfinite(range_m) || range_m < 0.0) {
    violations.Add(path, "must be finite and >= 0 metres (0 means the default 10 m)");
    return kDefaultCommRangeM;
  }
  return range_m == 0.0 ? kDefaultCommRangeM : range_m;
}

// The tree a robot team can serve, and which of the caller's clusters were
// removed (PruneClustersForTeam's rule).
struct PrunedTree {
  RelayTree tree;
  std::vector<int> removed;
  int usable_robots = 0;
};

PrunedTree PruneForTeam(const OccupancyGrid& grid, const RelayTree& tree, const std::vector<Robot>& robots) {
  const std::vector<bool> reaching = RobotsReachingBaseStation(grid, tree, robots);
  PrunedTree pruned;
  pruned.usable_robots = static_cast<int>(std::count(reaching.begin(), reaching.end(), true));
  for (const Cluster& cluster : tree.clusters) {
    if (cluster.relays_required() + 1 > pruned.usable_robots) pruned.removed.push_back(cluster.id);
  }
  pruned.tree = PruneClustersForTeam(tree, pruned.usable_robots);
  return pruned;
}

// As the server: a team that reaches nothing is bad input.
absl::Status CheckTeamServes(const PrunedTree& pruned) {
  if (pruned.usable_robots == 0) {
    return absl::InvalidArgumentError(
        "robots: none of the robots can reach the base station (their start cells are not connected to it)");
  }
  if (pruned.tree.clusters.empty()) {
    return absl::InvalidArgumentError(absl::StrCat("robots: the ", pruned.usable_robots,
                                                   " robots that reach the base station cannot serve any cluster"));
  }
  return absl::OkStatus();
}

// The request's tree (as ComputeRelayTree returned it), checked against the
// map; nullopt with violations recorded when absent or unfit.
std::optional<RelayTree> ReadTree(bool present, const v1::RelayTree& message, const OccupancyGrid& grid,
                                  api::ViolationCollector& violations) {
  if (!present) {
    violations.Add("tree", "is required (as ComputeRelayTree returned it)");
    return std::nullopt;
  }
  std::optional<RelayTree> tree = api::FromProto(message, "tree", violations);
  if (tree.has_value()) api::CheckTreeFitsGrid(*tree, grid, "tree", violations);
  return tree;
}

}  // namespace

LocalPlanner::LocalPlanner(std::function<void(const std::string&)> on_stage)
    : on_stage_(std::move(on_stage)), cache_(std::make_unique<FieldCache>()) {}

LocalPlanner::~LocalPlanner() = default;

absl::StatusOr<v1::ComputeRelayTreeResponse> LocalPlanner::ComputeRelayTree(
    const OccupancyGrid& grid, const v1::ComputeRelayTreeRequest& request) {
  const Clock::time_point start = Clock::now();
  if (on_stage_) on_stage_("validate");
  api::ViolationCollector violations;
  const std::optional<Point2> bs =
      api::FromProto(request.base_station(), request.has_base_station(), "base_station", violations);
  const std::optional<std::vector<Goal>> goals = api::FromProto(request.goals(), "goals", violations);
  const double range_m = RangeOrDefault(request.comm_range_m(), "comm_range_m", violations);
  RELAYPLAN_ASSIGN_OR_RETURN(const StopCondition stop, StopFor(request.timeout(), request.has_timeout(), violations));
  RELAYPLAN_RETURN_IF_ERROR(violations.ToStatus());
  RELAYPLAN_ASSIGN_OR_RETURN(const LineOfSightModel model, LineOfSightModel::Create(range_m));
  const RelayTreeRequest core_request{*bs, *goals};
  RELAYPLAN_RETURN_IF_ERROR(ValidateRelayTreeRequest(grid, core_request, model));

  v1::ComputeRelayTreeResponse response;
  v1::Metrics& metrics = *response.mutable_metrics();
  AddValidateStage(metrics, start);
  if (!request.validate_only()) {
    RelayTree tree;
    {
      Stage stage("relay_tree", *cache_, metrics, on_stage_);
      RELAYPLAN_ASSIGN_OR_RETURN(tree, BuildRelayTree(grid, core_request, model, *cache_, stop));
    }
    *response.mutable_tree() = api::ToProto(tree);
  }
  metrics.set_total_ms(MillisecondsSince(start));
  return response;
}

absl::StatusOr<v1::OrderClustersResponse> LocalPlanner::OrderClusters(const OccupancyGrid& grid,
                                                                      const v1::OrderClustersRequest& request) {
  const Clock::time_point start = Clock::now();
  if (on_stage_) on_stage_("validate");
  api::ViolationCollector violations;
  const std::optional<RelayTree> tree = ReadTree(request.has_tree(), request.tree(), grid, violations);
  const std::optional<std::vector<Robot>> robots = api::FromProto(request.robots(), "robots", violations);
  if (request.robots_size() == 0) violations.Add("robots", "at least one robot is required");
  const std::optional<Strategy> strategy = api::FromProto(request.strategy());
  if (!strategy.has_value()) {
    violations.Add("strategy", request.strategy() == v1::STRATEGY_AUTO
                                   ? "STRATEGY_AUTO needs the executor: only PlanDeployment takes it"
                                   : "must be one of S1..S8 or C1..C9");
  }
  RELAYPLAN_ASSIGN_OR_RETURN(const StopCondition stop, StopFor(request.timeout(), request.has_timeout(), violations));
  RELAYPLAN_RETURN_IF_ERROR(violations.ToStatus());
  RELAYPLAN_RETURN_IF_ERROR(ValidateMissionInput(grid, *robots, MissionOptions{}));

  v1::OrderClustersResponse response;
  v1::Metrics& metrics = *response.mutable_metrics();
  AddValidateStage(metrics, start);
  if (!request.validate_only()) {
    PrunedTree pruned = PruneForTeam(grid, *tree, *robots);
    RELAYPLAN_RETURN_IF_ERROR(CheckTeamServes(pruned));
    ClusterCosts costs;
    {
      Stage stage("cluster_costs", *cache_, metrics, on_stage_);
      RELAYPLAN_ASSIGN_OR_RETURN(costs, ComputeClusterCosts(grid, pruned.tree, *cache_, 2, stop));
    }
    ClusterOrder order;
    {
      Stage stage("order", *cache_, metrics, on_stage_);
      OrderOptions options;
      options.strategy = *strategy;
      options.robots = pruned.usable_robots;
      options.expected_map_digest = grid.digest();
      options.tour.stop = &stop;
      options.tour.time_budget = kDefaultTourBudget;
      RELAYPLAN_ASSIGN_OR_RETURN(order, relayplan::OrderClusters(pruned.tree, costs, options));
    }
    *response.mutable_order() = api::ToProto(order, pruned.tree, costs.distance, pruned.removed);
    *response.mutable_tree() = api::ToProto(pruned.tree);
  }
  metrics.set_total_ms(MillisecondsSince(start));
  return response;
}

absl::StatusOr<v1::AllocateResponse> LocalPlanner::Allocate(const OccupancyGrid& grid,
                                                            const v1::AllocateRequest& request) {
  const Clock::time_point start = Clock::now();
  if (on_stage_) on_stage_("validate");
  api::ViolationCollector violations;
  const std::optional<RelayTree> tree = ReadTree(request.has_tree(), request.tree(), grid, violations);
  std::optional<ClusterOrder> order;
  if (!request.has_order()) {
    violations.Add("order", "is required (as OrderClusters returned it)");
  } else {
    order = api::FromProto(request.order(), "order", violations);
    if (order.has_value() && tree.has_value()) api::CheckOrderFitsTree(request.order(), *tree, "order", violations);
  }
  const std::optional<std::vector<Robot>> robots = api::FromProto(request.robots(), "robots", violations);
  if (request.robots_size() == 0) violations.Add("robots", "at least one robot is required");
  MissionOptions mission;
  if (!std::isfinite(request.speed_mps()) || request.speed_mps() < 0.0) {
    violations.Add("speed_mps", "must be finite and >= 0 (0 means the default 0.2 m/s)");
  } else {
    mission.speed_mps = request.speed_mps() == 0.0 ? kDefaultSpeedMps : request.speed_mps();
  }
  if (!std::isfinite(request.service_time_s()) || request.service_time_s() < 0.0) {
    violations.Add("service_time_s", "must be finite and >= 0 seconds");
  } else {
    mission.service_time_s = request.service_time_s();
  }
  if (const std::optional<ExecutionMode> execution = api::FromProto(request.execution())) {
    mission.execution = *execution;
  } else {
    violations.Add("execution", "must be EXECUTION_MODE_PIPELINED, EXECUTION_MODE_PAPER or unspecified (PIPELINED)");
  }
  RELAYPLAN_ASSIGN_OR_RETURN(const StopCondition stop, StopFor(request.timeout(), request.has_timeout(), violations));
  RELAYPLAN_RETURN_IF_ERROR(violations.ToStatus());
  RELAYPLAN_RETURN_IF_ERROR(ValidateMissionInput(grid, *robots, mission));

  v1::AllocateResponse response;
  v1::Metrics& metrics = *response.mutable_metrics();
  AddValidateStage(metrics, start);
  if (!request.validate_only()) {
    PrunedTree pruned = PruneForTeam(grid, *tree, *robots);
    RELAYPLAN_RETURN_IF_ERROR(CheckTeamServes(pruned));
    ClusterCosts costs;
    TravelTable table;
    {
      Stage stage("cluster_costs", *cache_, metrics, on_stage_);
      RELAYPLAN_ASSIGN_OR_RETURN(table, ComputeTravelTable(grid, pruned.tree, *cache_, 2, stop));
      RELAYPLAN_ASSIGN_OR_RETURN(costs, ClusterCostsFromTravelTable(pruned.tree, table));
    }
    Plan plan;
    {
      Stage stage("execute", *cache_, metrics, on_stage_);
      RELAYPLAN_ASSIGN_OR_RETURN(
          plan, ExecuteMission(grid, pruned.tree, *robots, *order, costs.distance, mission, *cache_, stop, &table));
    }
    {
      Stage stage("validate_plan", *cache_, metrics, on_stage_);
      RELAYPLAN_ASSIGN_OR_RETURN(const LineOfSightModel model, LineOfSightModel::Create(pruned.tree.range_m));
      const absl::Status valid = ValidatePlan(grid, model, pruned.tree, *robots, mission, plan);
      if (!valid.ok()) return absl::InternalError(absl::StrCat("the plan failed validation: ", valid.message()));
    }
    *response.mutable_plan() = api::ToProto(plan, pruned.tree, order->strategy);
  }
  metrics.set_total_ms(MillisecondsSince(start));
  return response;
}

absl::StatusOr<v1::PlanDeploymentResponse> LocalPlanner::PlanDeployment(const OccupancyGrid& grid,
                                                                        const v1::PlanDeploymentRequest& request) {
  const Clock::time_point start = Clock::now();
  if (on_stage_) on_stage_("validate");
  api::ViolationCollector violations;
  const std::optional<Point2> bs =
      api::FromProto(request.base_station(), request.has_base_station(), "base_station", violations);
  const std::optional<std::vector<Goal>> goals = api::FromProto(request.goals(), "goals", violations);
  const std::optional<std::vector<Robot>> robots = api::FromProto(request.robots(), "robots", violations);
  if (request.robots_size() == 0) violations.Add("robots", "at least one robot is required");
  PlanRequest plan_request;
  plan_request.range_m = RangeOrDefault(request.comm_range_m(), "comm_range_m", violations);
  if (request.strategy() != v1::STRATEGY_UNSPECIFIED && request.strategy() != v1::STRATEGY_AUTO) {
    plan_request.strategy = api::FromProto(request.strategy());
    if (!plan_request.strategy.has_value()) violations.Add("strategy", "must be AUTO, S1..S8 or C1..C9");
  }
  if (!std::isfinite(request.speed_mps()) || request.speed_mps() < 0.0) {
    violations.Add("speed_mps", "must be finite and >= 0 (0 means the default 0.2 m/s)");
  } else {
    plan_request.mission.speed_mps = request.speed_mps() == 0.0 ? kDefaultSpeedMps : request.speed_mps();
  }
  if (!std::isfinite(request.service_time_s()) || request.service_time_s() < 0.0) {
    violations.Add("service_time_s", "must be finite and >= 0 seconds");
  } else {
    plan_request.mission.service_time_s = request.service_time_s();
  }
  if (const std::optional<ExecutionMode> execution = api::FromProto(request.execution())) {
    plan_request.mission.execution = *execution;
  } else {
    violations.Add("execution", "must be EXECUTION_MODE_PIPELINED, EXECUTION_MODE_PAPER or unspecified (PIPELINED)");
  }
  RELAYPLAN_ASSIGN_OR_RETURN(const StopCondition stop, StopFor(request.timeout(), request.has_timeout(), violations));
  RELAYPLAN_RETURN_IF_ERROR(violations.ToStatus());
  plan_request.base_station = *bs;
  plan_request.goals = *goals;
  plan_request.robots = *robots;
  plan_request.threads = 2;
  {
    RELAYPLAN_ASSIGN_OR_RETURN(const LineOfSightModel model, LineOfSightModel::Create(plan_request.range_m));
    RELAYPLAN_RETURN_IF_ERROR(ValidateRelayTreeRequest(grid, RelayTreeRequest{*bs, *goals}, model));
    RELAYPLAN_RETURN_IF_ERROR(ValidateMissionInput(grid, plan_request.robots, plan_request.mission));
  }

  v1::PlanDeploymentResponse response;
  v1::Metrics& metrics = *response.mutable_metrics();
  AddValidateStage(metrics, start);
  if (!request.validate_only()) {
    if (on_stage_) {
      on_stage_(plan_request.strategy.has_value()
                    ? "relay_tree, cluster_costs, order_and_execute"
                    : "relay_tree, cluster_costs, auto (17 strategies on 2 threads)");
    }
    RELAYPLAN_ASSIGN_OR_RETURN(PlanResult result, relayplan::PlanDeployment(grid, plan_request, *cache_, stop));
    api::AppendTimings(result.timings, metrics);
    // The facade prunes inside; it does not say which clusters it removed
    // (their goals are unserved TEAM_TOO_SMALL in the tree).
    const std::vector<int> removed;
    *response.mutable_tree() = api::ToProto(result.tree);
    *response.mutable_order() = api::ToProto(result.order, result.tree, result.costs.distance, removed);
    *response.mutable_plan() = api::ToProto(result.plan, result.tree, result.strategy);
    response.set_chosen_strategy(api::ToProto(result.strategy));
    response.set_chosen_execution(api::ToProto(result.execution));
    response.set_automatic(result.automatic);
    for (const StrategyOutcome& outcome : result.runners_up) *response.add_runners_up() = api::ToProto(outcome);
  }
  metrics.set_total_ms(MillisecondsSince(start));
  return response;
}

}  // namespace relayplan::client
