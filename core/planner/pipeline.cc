#include "core/planner/pipeline.h"

#include <algorithm>
#include <mutex>
#include <utility>

#include "absl/strings/str_cat.h"
#include "core/comm/line_of_sight_model.h"
#include "core/common/bad_input.h"
#include "core/common/parallel_for.h"
#include "core/common/status_macros.h"
#include "core/mission/executor.h"
#include "core/mission/plan_validator.h"
#include "core/order/sequence_search.h"
#include "core/relay/fewest_hop_clusters.h"
#include "core/relay/relay_tree_builder.h"
#include "core/relay/relay_tree_validator.h"
#include "core/team/team_admission.h"

namespace relayplan {

struct Pipeline::Admitted {
  TeamTree team;
  TeamAdmission admission;
  std::vector<Robot> placed;  // the robots the executor plans for
  TravelTable table;          // of team.tree; empty when it has no clusters
};

namespace {

// A tree handed back by a client, checked before any stage trusts it: bad
// input naming the first violation's field under "tree".
absl::Status CheckClientTree(const OccupancyGrid& grid, const RelayTree& tree) {
  absl::StatusOr<LineOfSightModel> model = LineOfSightModel::Create(tree.range_m);
  if (!model.ok()) return BadInput({"tree", -1, "range_m"}, std::string(model.status().message()));
  const absl::Status valid = ValidateRelayTree(grid, tree, *model);
  if (valid.ok()) return valid;
  InputField where = GetInputField(valid).value_or(InputField{});
  where.entity = where.entity.empty() ? "tree" : absl::StrCat("tree.", where.entity);
  return BadInput(std::move(where), absl::StrCat("does not hold on this map: ", valid.message()));
}

// The order, executed plan and verdict of one strategy on an admitted team.
// Inside AUTO, once a run's plans are offered to the team's best (see
// AutoBest), plan and paper_plan keep only their execution mode and mission
// time (SummaryOf): a team's other plans are not held while it is planned.
struct StrategyRun {
  absl::Status status = absl::UnknownError("not run");
  ClusterOrder order;
  Plan plan;
  // AUTO in PIPELINED mode: the same order executed in PAPER mode too.
  std::optional<Plan> paper_plan;
};

Plan SummaryOf(const Plan& plan) {
  Plan summary;
  summary.execution = plan.execution;
  summary.mission_time_s = plan.mission_time_s;
  return summary;
}

StrategyOutcome SucceededOutcome(Strategy strategy, const Plan& plan) {
  StrategyOutcome outcome;
  outcome.strategy = strategy;
  outcome.execution = plan.execution;
  outcome.ok = true;
  outcome.mission_time_s = plan.mission_time_s;
  return outcome;
}

// The shortest of the plans offered so far (ties: the smaller candidate
// index, i.e. the earlier candidate in AUTO's order), kept whole; the others
// are dropped as they are offered. Thread-safe.
class AutoBest {
 public:
  // Offers the plans of a successful run, candidate indices `index` (its plan)
  // and `index` + 1 (its PAPER plan), then leaves the run holding summaries.
  void Offer(int index, Strategy strategy, StrategyRun& run) {
    std::lock_guard<std::mutex> lock(mutex_);
    OfferLocked(index, strategy, run.order, run.plan);
    if (run.paper_plan) OfferLocked(index + 1, strategy, run.order, *run.paper_plan);
    run.plan = SummaryOf(run.plan);
    if (run.paper_plan) run.paper_plan = SummaryOf(*run.paper_plan);
  }
  bool empty() const { return index_ < 0; }
  double mission_time_s() const { return plan_.mission_time_s; }
  Strategy strategy() const { return strategy_; }
  Plan& plan() { return plan_; }
  ClusterOrder& order() { return order_; }

 private:
  void OfferLocked(int index, Strategy strategy, const ClusterOrder& order, Plan& plan) {
    if (index_ >= 0 && (plan.mission_time_s > plan_.mission_time_s ||
                        (plan.mission_time_s == plan_.mission_time_s && index > index_))) {
      return;
    }
    index_ = index;
    strategy_ = strategy;
    order_ = order;
    plan_ = std::move(plan);
    plan = SummaryOf(plan_);
  }
  std::mutex mutex_;
  int index_ = -1;
  Strategy strategy_ = Strategy::kS1ClusterDistance;
  ClusterOrder order_;
  Plan plan_;
};

absl::Status ValidateWholeTeamPlan(const OccupancyGrid& grid, const RelayTree& tree,
                                   const std::vector<Robot>& robots, const MissionOptions& mission,
                                   const Plan& plan, std::string_view what, ThreadPool* pool) {
  RELAYPLAN_ASSIGN_OR_RETURN(const LineOfSightModel model, LineOfSightModel::Create(tree.range_m));
  const absl::Status valid =
      ValidatePlan(grid, model, tree, robots, mission, plan, PlanValidationOptions(), pool);
  if (valid.ok()) return valid;
  return absl::InternalError(absl::StrCat("the plan of ", std::string(what), " failed validation (a bug): ", valid.message()));
}

// A plan with nothing to do: every goal of `tree` unserved.
Plan EmptyPlan(const OccupancyGrid& grid, const RelayTree& tree, const std::vector<Robot>& robots,
               const TeamAdmission& admission) {
  Plan plan;
  plan.map_digest = grid.digest();
  plan.unserved = tree.unserved;
  return PlanForWholeTeam(std::move(plan), robots, admission);
}

// AUTO's smaller teams: the sizes 1, 2, 5, 10, 20, 50, … below `usable`
// that still fit every cluster of `tree` (so they serve the same goals).
std::vector<int> SmallerTeams(int usable, const RelayTree& tree) {
  int needed = 1;
  for (const Cluster& cluster : tree.clusters) needed = std::max(needed, cluster.relays_required() + 1);
  std::vector<int> sizes;
  for (int64_t decade = 1; decade < usable; decade *= 10) {
    for (const int64_t step : {1, 2, 5}) {
      const int64_t size = step * decade;
      if (size >= needed && size < usable) sizes.push_back(static_cast<int>(size));
    }
  }
  std::reverse(sizes.begin(), sizes.end());
  return sizes;
}

// Whether two team trees have the same clusters (x_mc, chain, goals) and
// unserved goals: then a plan for one is a plan for the other.
bool SameClusters(const RelayTree& a, const RelayTree& b) {
  const auto cell = [](const GridPosition& p) { return p.index; };
  if (a.clusters.size() != b.clusters.size() || a.unserved.size() != b.unserved.size()) return false;
  for (size_t c = 0; c < a.clusters.size(); ++c) {
    const Cluster& x = a.clusters[c];
    const Cluster& y = b.clusters[c];
    if (x.at_base_station != y.at_base_station || cell(x.x_mc) != cell(y.x_mc) || x.goals != y.goals ||
        x.chain.size() != y.chain.size()) {
      return false;
    }
    for (size_t k = 0; k < x.chain.size(); ++k) {
      if (cell(x.chain[k]) != cell(y.chain[k])) return false;
    }
  }
  for (size_t u = 0; u < a.unserved.size(); ++u) {
    if (a.unserved[u].goal != b.unserved[u].goal || a.unserved[u].reason != b.unserved[u].reason) return false;
  }
  return true;
}

// Goals in a cluster of `tree`: what any plan on it serves.
size_t ClusteredGoals(const RelayTree& tree) {
  size_t goals = 0;
  for (const Cluster& cluster : tree.clusters) goals += cluster.goals.size();
  return goals;
}

ClusterOrder EmptyOrder(const OccupancyGrid& grid, Strategy strategy) {
  ClusterOrder order;
  order.map_digest = grid.digest();
  order.strategy = strategy;
  order.proven_optimal = true;
  return order;
}

}  // namespace

Pipeline::Pipeline(PipelineOptions options)
    : options_(options),
      pool_(std::make_unique<ThreadPool>(std::max(0, options.threads - 1))),
      own_cache_(std::make_unique<FieldCache>(FieldCacheOptions{options.field_cache_bytes})),
      cache_(own_cache_.get()) {}

Pipeline::Pipeline(FieldCache& cache, PipelineOptions options)
    : options_(options), pool_(std::make_unique<ThreadPool>(std::max(0, options.threads - 1))), cache_(&cache) {}

Pipeline::~Pipeline() = default;

CacheCounts Pipeline::Counts() const {
  const FieldCacheStats stats = cache_->stats();
  return CacheCounts{stats.hits, stats.misses};
}

absl::StatusOr<TreeResult> Pipeline::ComputeRelayTree(const OccupancyGrid& grid, const TreeRequest& request,
                                                      const StopCondition& stop) const {
  RELAYPLAN_ASSIGN_OR_RETURN(const LineOfSightModel model, LineOfSightModel::Create(request.range_m));
  TreeResult result;
  {
    StageTimer timer(kStageRelayTree, [this] { return Counts(); }, &result.timings);
    RELAYPLAN_ASSIGN_OR_RETURN(result.tree, BuildRelayTree(grid, RelayTreeRequest{request.base_station, request.goals},
                                                           model, *cache_, stop, pool_.get()));
  }
  return result;
}

absl::StatusOr<Pipeline::Admitted> Pipeline::AdmitTeamTree(const OccupancyGrid& grid, const RelayTree& tree,
                                                           const std::vector<Robot>& robots, int team_cap,
                                                           std::vector<StageTiming>& timings,
                                                           const StopCondition& stop) const {
  Admitted admitted;
  admitted.admission = AdmitTeam(grid, tree, robots);
  admitted.placed = PlacedRobots(robots, admitted.admission);
  return TeamTreeFor(grid, tree, std::move(admitted), team_cap, timings, stop);
}

absl::StatusOr<Pipeline::Admitted> Pipeline::TeamTreeFor(const OccupancyGrid& grid, const RelayTree& tree,
                                                         Admitted admitted, int team_cap,
                                                         std::vector<StageTiming>& timings,
                                                         const StopCondition& stop) const {
  admitted.team.usable_robots =
      team_cap > 0 ? std::min(team_cap, admitted.admission.usable) : admitted.admission.usable;
  PrunedTree pruned = PruneClustersForTeam(tree, admitted.team.usable_robots);
  admitted.team.tree = std::move(pruned.tree);
  admitted.team.removed_clusters = std::move(pruned.removed_clusters);
  if (options_.fewest_hop_clusters && !admitted.team.removed_clusters.empty()) {
    // Goals of the removed clusters that the team can still reach get
    // fewest-hop clusters of their own (core/relay/fewest_hop_clusters.h).
    StageTimer timer(kStageFewestHopClusters, [this] { return Counts(); }, &timings);
    RELAYPLAN_ASSIGN_OR_RETURN(const LineOfSightModel model, LineOfSightModel::Create(tree.range_m));
    RELAYPLAN_ASSIGN_OR_RETURN(std::shared_ptr<Field> bs_field,
                               cache_->GetCompleteField(grid, tree.base_station_cell.index, SpeedKind::kUniform, stop));
    RELAYPLAN_ASSIGN_OR_RETURN(const std::vector<float> bs_distance, bs_field->Values(stop));
    RELAYPLAN_ASSIGN_OR_RETURN(admitted.team.fewest_hop_clusters,
                               AddFewestHopClusters(grid, model, bs_distance, admitted.team.usable_robots,
                                                    admitted.team.tree, stop, kDefaultHopSearchEffort,
                                                    cache_->Companion<HopTreeMemo>().get()));
  }
  return admitted;
}

absl::Status Pipeline::CostTeamTree(const OccupancyGrid& grid, Admitted& admitted, std::vector<StageTiming>& timings,
                                    const StopCondition& stop) const {
  if (admitted.team.tree.clusters.empty()) return absl::OkStatus();
  StageTimer timer(kStageClusterCosts, [this] { return Counts(); }, &timings);
  RELAYPLAN_ASSIGN_OR_RETURN(admitted.table,
                             ComputeTravelTable(grid, admitted.team.tree, *cache_, TableOptions(), stop));
  RELAYPLAN_ASSIGN_OR_RETURN(admitted.team.costs, ClusterCostsFromTravelTable(admitted.team.tree, admitted.table));
  return absl::OkStatus();
}

absl::StatusOr<Pipeline::Admitted> Pipeline::AdmitAndCost(const OccupancyGrid& grid, const RelayTree& tree,
                                                          const std::vector<Robot>& robots,
                                                          std::vector<StageTiming>& timings,
                                                          const StopCondition& stop) const {
  RELAYPLAN_ASSIGN_OR_RETURN(Admitted admitted, AdmitTeamTree(grid, tree, robots, /*team_cap=*/0, timings, stop));
  RELAYPLAN_RETURN_IF_ERROR(CostTeamTree(grid, admitted, timings, stop));
  return admitted;
}

absl::StatusOr<OrderResult> Pipeline::OrderClusters(const OccupancyGrid& grid, const OrderRequest& request,
                                                    const StopCondition& stop) const {
  RELAYPLAN_RETURN_IF_ERROR(ValidateTeamInput(request.robots, MissionOptions{}));
  RELAYPLAN_RETURN_IF_ERROR(CheckClientTree(grid, request.tree));
  OrderResult result;
  RELAYPLAN_ASSIGN_OR_RETURN(Admitted admitted, AdmitAndCost(grid, request.tree, request.robots, result.timings, stop));
  result.team = std::move(admitted.team);
  if (result.team.tree.clusters.empty()) {
    result.order = EmptyOrder(grid, request.strategy);
    return result;
  }
  OrderOptions options;
  options.strategy = request.strategy;
  options.robots = result.team.usable_robots;
  options.tour.time_budget = options_.tour_budget;
  options.tour.stop = &stop;
  options.expected_map_digest = grid.digest();
  {
    StageTimer timer(kStageOrder, [this] { return Counts(); }, &result.timings);
    RELAYPLAN_ASSIGN_OR_RETURN(result.order, relayplan::OrderClusters(result.team.tree, result.team.costs, options));
  }
  if (stop.ShouldStop()) return stop.Status();
  return result;
}

absl::StatusOr<AllocateResult> Pipeline::Allocate(const OccupancyGrid& grid, const AllocateRequest& request,
                                                  const StopCondition& stop) const {
  RELAYPLAN_RETURN_IF_ERROR(ValidateTeamInput(request.robots, request.mission));
  RELAYPLAN_RETURN_IF_ERROR(CheckClientTree(grid, request.tree));
  AllocateResult result;
  RELAYPLAN_ASSIGN_OR_RETURN(Admitted admitted, AdmitAndCost(grid, request.tree, request.robots, result.timings, stop));
  result.team = std::move(admitted.team);
  if (result.team.tree.clusters.empty()) {
    result.plan = EmptyPlan(grid, result.team.tree, request.robots, admitted.admission);
    result.plan.execution = request.mission.execution;
    return result;
  }
  RELAYPLAN_RETURN_IF_ERROR(CheckOrderCoversTree(request.order, result.team.tree));
  Plan plan;
  {
    StageTimer timer(kStageExecute, [this] { return Counts(); }, &result.timings);
    RELAYPLAN_ASSIGN_OR_RETURN(plan, ExecuteMission(grid, result.team.tree, admitted.placed, request.order,
                                                    result.team.costs.distance, request.mission, *cache_, stop,
                                                    &admitted.table, pool_.get()));
  }
  result.plan = PlanForWholeTeam(std::move(plan), request.robots, admitted.admission);
  {
    StageTimer timer(kStageValidatePlan, [this] { return Counts(); }, &result.timings);
    RELAYPLAN_RETURN_IF_ERROR(ValidateWholeTeamPlan(grid, result.team.tree, request.robots, request.mission,
                                                    result.plan, StrategyShortName(request.order.strategy),
                                                    pool_.get()));
  }
  return result;
}

absl::StatusOr<PlanResult> Pipeline::PlanFromTree(const OccupancyGrid& grid, RelayTree tree, ClusterCosts costs,
                                                  const PlanRequest& request, const StopCondition& stop,
                                                  const TravelTable* table) const {
  std::vector<int> smaller = SmallerTeams(AdmitTeam(grid, tree, request.robots).usable, tree);
  return PlanOnTree(grid, std::move(tree), std::move(costs), request, stop, table, /*team_cap=*/0, smaller);
}

absl::StatusOr<PlanResult> Pipeline::PlanOnTree(const OccupancyGrid& grid, RelayTree tree, ClusterCosts costs,
                                                const PlanRequest& request, const StopCondition& stop,
                                                const TravelTable* table, int team_cap,
                                                const std::vector<int>& smaller_teams) const {
  RELAYPLAN_RETURN_IF_ERROR(ValidateTeamInput(request.robots, request.mission));
  if (options_.tour_budget <= std::chrono::nanoseconds::zero()) {
    return BadInput({"", -1, "timeout"}, "the tour budget must be positive");
  }
  if (options_.local_search_evaluations < 1) {
    return absl::InvalidArgumentError("local_search_evaluations: must be >= 1");
  }
  const TeamAdmission admission = AdmitTeam(grid, tree, request.robots);
  const std::vector<Robot> placed = PlacedRobots(request.robots, admission);
  // The team this call plans for: run_strategy's `team` for it (0: every
  // usable robot).
  const int usable = team_cap > 0 ? std::min(team_cap, admission.usable) : admission.usable;
  const int whole_team = usable < admission.usable ? usable : 0;

  PlanResult result;
  result.tree = std::move(tree);
  result.costs = std::move(costs);
  result.strategy = request.strategy.value_or(Strategy::kS1ClusterDistance);
  result.automatic = !request.strategy.has_value();
  result.robots_used = whole_team;
  if (result.tree.clusters.empty() || usable == 0) {
    result.plan = EmptyPlan(grid, result.tree, request.robots, admission);
    result.plan.execution = request.mission.execution;
    result.execution = request.mission.execution;
    result.order = EmptyOrder(grid, result.strategy);
    return result;
  }

  std::optional<TravelTable> own_table;
  if (table == nullptr) {
    StageTimer timer(kStageClusterCosts, [this] { return Counts(); }, &result.timings);
    RELAYPLAN_ASSIGN_OR_RETURN(own_table, ComputeTravelTable(grid, result.tree, *cache_, TableOptions(), stop));
    table = &*own_table;
  }
  // One strategy on the admitted team: order, execute, restate for the whole
  // team, validate. `timings` null inside AUTO (its stage is timed whole).
  // `team` > 0: only the first `team` usable robots take part (AUTO's
  // smaller teams).
  // `mode`: the request's unless given.
  auto run_strategy = [&](Strategy strategy, std::vector<StageTiming>* timings, bool both_modes, int team,
                          std::optional<ExecutionMode> mode = std::nullopt) {
    StrategyRun run;
    std::vector<StageTiming> ignored;
    std::vector<StageTiming>* into = timings != nullptr ? timings : &ignored;
    MissionOptions mission = request.mission;
    if (team > 0) mission.robots_used = team;
    if (mode) mission.execution = *mode;
    OrderOptions options;
    options.strategy = strategy;
    options.robots = team > 0 ? team : admission.usable;
    options.expected_map_digest = grid.digest();
    options.tour.stop = &stop;
    options.tour.time_budget = options_.tour_budget;
    {
      StageTimer timer(kStageOrder, timings != nullptr ? std::function<CacheCounts()>([this] { return Counts(); })
                                                       : std::function<CacheCounts()>(),
                       into);
      absl::StatusOr<ClusterOrder> order = relayplan::OrderClusters(result.tree, result.costs, options);
      if (!order.ok()) {
        run.status = order.status();
        return run;
      }
      run.order = *std::move(order);
    }
    {
      StageTimer timer(kStageExecute, timings != nullptr ? std::function<CacheCounts()>([this] { return Counts(); })
                                                         : std::function<CacheCounts()>(),
                       into);
      if (both_modes) {
        absl::StatusOr<MissionPlans> plans =
            ExecuteMissionBothModes(grid, result.tree, placed, run.order, result.costs.distance, mission, *cache_,
                                    stop, table);
        if (!plans.ok()) {
          run.status = plans.status();
          return run;
        }
        run.plan = PlanForWholeTeam(*std::move(plans->pipelined), request.robots, admission);
        run.paper_plan = PlanForWholeTeam(*std::move(plans->paper), request.robots, admission);
      } else {
        // One strategy alone (timings given): its two PIPELINED simulations
        // share the pool; inside AUTO the pool runs the strategies.
        absl::StatusOr<Plan> plan = ExecuteMission(grid, result.tree, placed, run.order, result.costs.distance,
                                                   mission, *cache_, stop, table,
                                                   timings != nullptr ? pool_.get() : nullptr);
        if (!plan.ok()) {
          run.status = plan.status();
          return run;
        }
        run.plan = PlanForWholeTeam(*std::move(plan), request.robots, admission);
      }
    }
    StageTimer timer(kStageValidatePlan, std::function<CacheCounts()>(), into);
    const std::string what = absl::StrCat(std::string(StrategyShortName(strategy)), " (", ExecutionModeName(run.plan.execution),
                                          ")");
    run.status = ValidateWholeTeamPlan(grid, result.tree, request.robots, request.mission, run.plan, what,
                                       pool_.get());
    if (run.status.ok() && run.paper_plan) {
      run.status = ValidateWholeTeamPlan(grid, result.tree, request.robots, request.mission, *run.paper_plan,
                                         absl::StrCat(std::string(StrategyShortName(strategy)), " (paper)"),
                                         pool_.get());
    }
    return run;
  };

  // LS for `team` (0: every usable robot) in `mode`: S1..S8 executed (or
  // taken from `done`, AUTO's runs of this team, which hold them in `mode`),
  // the shortest mission's order (ties: the earlier strategy) improved by
  // ImproveSequence with the executed mission time as the cost, then
  // executed and validated once more. Deterministic: the effort limit
  // (options_.local_search_evaluations) stops it, `stop` only as a cap.
  auto local_search = [&](int team, ExecutionMode mode, absl::Span<const StrategyRun> done) {
    const std::vector<Strategy> starts = {Strategy::kS1ClusterDistance,    Strategy::kS2RequiredRelays,
                                          Strategy::kS3DistanceXRelays,    Strategy::kS4DistanceXPrimaries,
                                          Strategy::kS5DistanceXMeanCost,  Strategy::kS6DistanceXWorstCost,
                                          Strategy::kS7DistanceXPrimariesXMeanCost,
                                          Strategy::kS8DistanceXPrimariesXWorstCost};
    std::vector<StrategyRun> own_runs;
    std::vector<const StrategyRun*> start_runs(starts.size(), nullptr);
    std::vector<const Plan*> start_plans(starts.size(), nullptr);
    if (done.empty()) {
      own_runs.resize(starts.size());
      (void)ParallelFor(pool_.get(), static_cast<int>(starts.size()), options_.threads, [&](int k) -> absl::Status {
        own_runs[k] = run_strategy(starts[k], nullptr, /*both_modes=*/false, team, mode);
        return absl::OkStatus();
      });
      for (size_t k = 0; k < starts.size(); ++k) start_runs[k] = &own_runs[k];
    } else {
      const std::vector<Strategy>& all = AllStrategies();
      for (size_t k = 0; k < starts.size(); ++k) {
        start_runs[k] = &done[std::find(all.begin(), all.end(), starts[k]) - all.begin()];
      }
    }
    for (size_t k = 0; k < starts.size(); ++k) {
      const StrategyRun& run = *start_runs[k];
      if (!run.status.ok()) continue;
      start_plans[k] = run.plan.execution == mode ? &run.plan : run.paper_plan ? &*run.paper_plan : nullptr;
    }
    int best = -1;
    for (size_t k = 0; k < starts.size(); ++k) {
      if (start_runs[k]->status.code() == absl::StatusCode::kInternal) return *start_runs[k];
      if (start_plans[k] == nullptr) continue;
      if (best < 0 || start_plans[k]->mission_time_s < start_plans[best]->mission_time_s) best = static_cast<int>(k);
    }
    if (best < 0) return *start_runs.front();
    MissionOptions mission = request.mission;
    if (team > 0) mission.robots_used = team;
    mission.execution = mode;
    ClusterOrder order = start_runs[best]->order;
    order.strategy = Strategy::kLSLocalSearch;
    order.proven_optimal = false;
    order.tour_cost = 0.0;
    auto execute = [&](const std::vector<int>& sequence) -> absl::StatusOr<Plan> {
      ClusterOrder candidate = order;
      candidate.sequence = sequence;
      return ExecuteMission(grid, result.tree, placed, candidate, result.costs.distance, mission, *cache_, stop, table);
    };
    SequenceSearchOptions search;
    search.max_evaluations = options_.local_search_evaluations;
    search.stop = &stop;
    StrategyRun run;
    absl::StatusOr<SequenceSearchResult> found = ImproveSequence(
        order.sequence,
        [&](const std::vector<int>& sequence) -> absl::StatusOr<double> {
          RELAYPLAN_ASSIGN_OR_RETURN(const Plan plan, execute(sequence));
          return plan.mission_time_s;
        },
        search);
    if (!found.ok()) {
      run.status = found.status();
      return run;
    }
    order.sequence = found->sequence;
    order.tour_solver = absl::StrCat("local search from ", std::string(StrategyShortName(starts[best])), ": ", found->evaluations,
                                     " executions, ", found->improvements, " moves taken",
                                     found->local_optimum ? ", a local optimum" : "");
    absl::StatusOr<Plan> plan = execute(order.sequence);
    if (!plan.ok()) {
      run.status = plan.status();
      return run;
    }
    run.order = std::move(order);
    run.plan = PlanForWholeTeam(*std::move(plan), request.robots, admission);
    run.status =
        ValidateWholeTeamPlan(grid, result.tree, request.robots, request.mission, run.plan,
                              absl::StrCat("LS (", ExecutionModeName(run.plan.execution), ")"), pool_.get());
    return run;
  };

  if (request.strategy && NeedsExecutor(*request.strategy)) {
    StrategyRun run;
    {
      StageTimer timer(kStageLocalSearch, [this] { return Counts(); }, &result.timings);
      run = local_search(whole_team, request.mission.execution, {});
    }
    RELAYPLAN_RETURN_IF_ERROR(run.status);
    result.order = std::move(run.order);
    result.plan = std::move(run.plan);
    result.execution = result.plan.execution;
    return result;
  }

  if (request.strategy) {
    StrategyRun run = run_strategy(*request.strategy, &result.timings, /*both_modes=*/false, whole_team);
    RELAYPLAN_RETURN_IF_ERROR(run.status);
    result.order = std::move(run.order);
    result.plan = std::move(run.plan);
    result.execution = result.plan.execution;
    return result;
  }

  const std::vector<Strategy>& strategies = AllStrategies();
  const int strategy_count = static_cast<int>(strategies.size());
  const bool both_modes = request.mission.execution == ExecutionMode::kPipelined;
  // The modes AUTO tries: the request's and, for PIPELINED, PAPER too (so a
  // PIPELINED AUTO is never worse than a PAPER one).
  std::vector<ExecutionMode> modes = {request.mission.execution};
  if (both_modes) modes.push_back(ExecutionMode::kPaper);
  // This call's team first, then `smaller_teams` (on this tree).
  std::vector<int> teams = {whole_team};
  for (const int size : smaller_teams) {
    if (size < usable) teams.push_back(size);
  }
  // Team by team, holding only the shortest plan so far (AutoBest: a run's
  // plans are offered as it finishes, the others dropped): every
  // strategy on the pool, then, with options_.auto_local_search, LS in each
  // mode (as a request for LS in that mode would run it; the modes side by
  // side on the pool). Candidates, in
  // this order: each strategy's plan in the requested mode and, in PIPELINED
  // mode, its PAPER plan too, then LS's in each mode; the shortest mission
  // wins (ties: the larger team, the earlier strategy, then PIPELINED, LS
  // last). A smaller team's plan is a plan of the whole team whose other
  // robots stay at their start, so AUTO is never worse than AUTO with any of
  // those smaller teams (whose own AUTO tries the same smaller sizes).
  struct Chosen {
    Plan plan;
    ClusterOrder order;
    Strategy strategy = Strategy::kS1ClusterDistance;
    int team = -1;  // index into teams; -1: none yet
  };
  Chosen chosen;
  std::vector<StrategyOutcome> whole_team_outcomes;  // teams[0]'s plans, in candidate order
  absl::Status first_failure;
  {
    StageTimer timer(kStageAuto, [this] { return Counts(); }, &result.timings);
    for (size_t t = 0; t < teams.size(); ++t) {
      // Candidate indices: 2i (strategy i's plan), 2i + 1 (its PAPER plan),
      // then 2 x strategy_count + m for LS in modes[m].
      AutoBest team_best;
      std::vector<StrategyRun> runs(strategies.size());
      (void)ParallelFor(pool_.get(), strategy_count, options_.threads, [&](int i) -> absl::Status {
        runs[i] = run_strategy(strategies[i], nullptr, both_modes, teams[t]);
        if (runs[i].status.ok()) team_best.Offer(2 * i, strategies[i], runs[i]);
        return absl::OkStatus();
      });
      std::vector<StrategyRun> ls_runs(options_.auto_local_search ? modes.size() : 0);
      (void)ParallelFor(pool_.get(), static_cast<int>(ls_runs.size()), options_.threads, [&](int m) -> absl::Status {
        ls_runs[m] = local_search(teams[t], modes[m], runs);
        if (ls_runs[m].status.ok()) team_best.Offer(2 * strategy_count + m, Strategy::kLSLocalSearch, ls_runs[m]);
        return absl::OkStatus();
      });
      for (int i = 0; i < strategy_count; ++i) {
        const StrategyRun& run = runs[i];
        if (run.status.code() == absl::StatusCode::kInternal) return run.status;
        if (t != 0) continue;
        if (!run.status.ok()) {
          StrategyOutcome outcome;
          outcome.strategy = strategies[i];
          outcome.execution = request.mission.execution;
          outcome.error = std::string(run.status.message());
          whole_team_outcomes.push_back(std::move(outcome));
          if (first_failure.ok()) first_failure = run.status;
          continue;
        }
        whole_team_outcomes.push_back(SucceededOutcome(strategies[i], run.plan));
        if (run.paper_plan) whole_team_outcomes.push_back(SucceededOutcome(strategies[i], *run.paper_plan));
      }
      for (size_t m = 0; m < ls_runs.size(); ++m) {
        const StrategyRun& run = ls_runs[m];
        if (run.status.code() == absl::StatusCode::kInternal) return run.status;
        if (t != 0) continue;
        if (run.status.ok()) {
          whole_team_outcomes.push_back(SucceededOutcome(Strategy::kLSLocalSearch, run.plan));
        } else {
          StrategyOutcome outcome;
          outcome.strategy = Strategy::kLSLocalSearch;
          outcome.execution = modes[m];
          outcome.error = std::string(run.status.message());
          whole_team_outcomes.push_back(std::move(outcome));
        }
      }
      if (!team_best.empty() && (chosen.team < 0 || team_best.mission_time_s() < chosen.plan.mission_time_s)) {
        chosen.plan = std::move(team_best.plan());
        chosen.order = std::move(team_best.order());
        chosen.strategy = team_best.strategy();
        chosen.team = static_cast<int>(t);
      }
      if (stop.ShouldStop()) break;
    }
  }
  if (chosen.team < 0) {
    if (stop.ShouldStop()) return stop.Status();
    return first_failure.ok() ? absl::InternalError("AUTO: no strategy ran") : first_failure;
  }
  result.strategy = chosen.strategy;
  result.execution = chosen.plan.execution;
  result.robots_used = teams[chosen.team];
  // Runners-up: this team's other (strategy, mode) pairs, failures last.
  for (StrategyOutcome& outcome : whole_team_outcomes) {
    if (outcome.ok && outcome.strategy == result.strategy && outcome.execution == result.execution) continue;
    result.runners_up.push_back(std::move(outcome));
  }
  std::stable_sort(result.runners_up.begin(), result.runners_up.end(),
                   [](const StrategyOutcome& a, const StrategyOutcome& b) {
                     if (a.ok != b.ok) return a.ok;
                     return a.ok && a.mission_time_s < b.mission_time_s;
                   });
  result.order = std::move(chosen.order);
  result.plan = std::move(chosen.plan);
  return result;
}

absl::StatusOr<PlanResult> Pipeline::PlanDeployment(const OccupancyGrid& grid, const PlanRequest& request,
                                                    const StopCondition& stop) const {
  RELAYPLAN_ASSIGN_OR_RETURN(const LineOfSightModel model, LineOfSightModel::Create(request.range_m));
  RELAYPLAN_RETURN_IF_ERROR(ValidateTeamInput(request.robots, request.mission));
  std::vector<StageTiming> timings;
  RelayTree tree;
  {
    StageTimer timer(kStageRelayTree, [this] { return Counts(); }, &timings);
    RELAYPLAN_ASSIGN_OR_RETURN(
        tree, BuildRelayTree(grid, RelayTreeRequest{request.base_station, request.goals}, model, *cache_, stop,
                             pool_.get()));
  }
  RELAYPLAN_ASSIGN_OR_RETURN(Admitted admitted,
                             AdmitTeamTree(grid, tree, request.robots, /*team_cap=*/0, timings, stop));
  // AUTO's teams (SmallerTeams): the whole team and each smaller ladder size,
  // each on the tree a request with that many robots would plan on. Sizes
  // with the same tree are planned together on its travel table (a group);
  // a group whose tree serves fewer goals than the best plan so far cannot
  // win and is skipped before its table is made.
  struct Group {
    Admitted admitted;
    std::vector<int> smaller;  // further sizes on this group's tree
  };
  std::vector<Group> groups;
  groups.push_back({std::move(admitted), {}});
  // The smaller teams' own trees, tables and plans: reported within "auto".
  std::vector<StageTiming> smaller_timings;
  if (!request.strategy.has_value()) {
    const int usable = groups.front().admitted.team.usable_robots;
    std::vector<int> sizes;
    if (request.auto_team_sizes == AutoTeamSizes::kEvery) {
      for (int size = usable - 1; size >= 1; --size) sizes.push_back(size);
    } else {
      sizes = SmallerTeams(usable, RelayTree{});
    }
    for (const int size : sizes) {
      // The whole team's admission (it does not depend on the size).
      Admitted admitted_size;
      admitted_size.admission = groups.front().admitted.admission;
      admitted_size.placed = groups.front().admitted.placed;
      RELAYPLAN_ASSIGN_OR_RETURN(Admitted smaller,
                                 TeamTreeFor(grid, tree, std::move(admitted_size), size, smaller_timings, stop));
      if (SameClusters(smaller.team.tree, groups.back().admitted.team.tree)) {
        groups.back().smaller.push_back(size);
      } else {
        groups.push_back({std::move(smaller), {}});
      }
    }
  }
  std::optional<PlanResult> best;
  for (size_t g = 0; g < groups.size(); ++g) {
    Group& group = groups[g];
    if (best && ClusteredGoals(group.admitted.team.tree) < best->plan.services.size()) continue;
    std::vector<StageTiming> group_timings;
    RELAYPLAN_RETURN_IF_ERROR(CostTeamTree(grid, group.admitted, group_timings, stop));
    const bool has_table = !group.admitted.team.tree.clusters.empty();
    absl::StatusOr<PlanResult> planned =
        PlanOnTree(grid, std::move(group.admitted.team.tree), std::move(group.admitted.team.costs), request, stop,
                   has_table ? &group.admitted.table : nullptr, g == 0 ? 0 : group.admitted.team.usable_robots,
                   group.smaller);
    if (!planned.ok()) {
      // A smaller team's group that ran out of time leaves the best so far.
      if (best && (absl::IsDeadlineExceeded(planned.status()) || absl::IsCancelled(planned.status()))) break;
      return planned.status();
    }
    group.admitted.table = TravelTable();  // only one group's table is held at a time
    planned->removed_clusters = std::move(group.admitted.team.removed_clusters);
    std::vector<StageTiming>& into = g == 0 ? timings : smaller_timings;
    into.insert(into.end(), group_timings.begin(), group_timings.end());
    into.insert(into.end(), planned->timings.begin(), planned->timings.end());
    if (!best) {
      best = *std::move(planned);
      continue;
    }
    const size_t served = planned->plan.services.size();
    if (served > best->plan.services.size() ||
        (served == best->plan.services.size() && planned->plan.mission_time_s < best->plan.mission_time_s)) {
      // The whole team's runners-up stay: they are what the caller could run
      // with every robot.
      planned->runners_up = std::move(best->runners_up);
      best = *std::move(planned);
    }
  }
  if (!smaller_timings.empty()) {
    auto auto_stage = std::find_if(timings.begin(), timings.end(),
                                   [](const StageTiming& t) { return t.stage == kStageAuto; });
    if (auto_stage == timings.end()) auto_stage = timings.insert(timings.end(), StageTiming{kStageAuto});
    for (const StageTiming& t : smaller_timings) {
      auto_stage->milliseconds += t.milliseconds;
      auto_stage->cache_hits += t.cache_hits;
      auto_stage->cache_misses += t.cache_misses;
    }
  }
  best->timings = std::move(timings);
  return *std::move(best);
}

}  // namespace relayplan
