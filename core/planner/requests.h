// The values the Pipeline (pipeline.h) takes and returns: one request and one
// result per operation, in core's units (metres, seconds). Plain values,
// header-only, so that a caller converting them (proto/api) needs no more of
// the planner than this.
//
// Thread safety: plain values.
#ifndef RELAYPLAN_CORE_PLANNER_REQUESTS_H_
#define RELAYPLAN_CORE_PLANNER_REQUESTS_H_

#include <optional>
#include <string>
#include <vector>

#include "core/common/geometry.h"
#include "core/common/stage_timing.h"
#include "core/mission/plan.h"
#include "core/order/cluster_costs.h"
#include "core/order/cluster_order.h"
#include "core/order/strategy.h"
#include "core/relay/relay_tree.h"

namespace relayplan {

struct TreeRequest {
  Point2 base_station;      // metres, finite, on a free cell
  std::vector<Goal> goals;  // ids unique and non-empty
  double range_m = 10.0;    // metres; at least one cell diagonal
};

struct TreeResult {
  RelayTree tree;
  std::vector<StageTiming> timings;
};

struct OrderRequest {
  RelayTree tree;  // as ComputeRelayTree (or an earlier OrderClusters) made it
  std::vector<Robot> robots;
  Strategy strategy = Strategy::kS1ClusterDistance;
};

struct AllocateRequest {
  RelayTree tree;      // as OrderClusters returned it
  ClusterOrder order;  // as OrderClusters returned it for that tree and team
  std::vector<Robot> robots;
  MissionOptions mission;
};

// The smaller teams AUTO plans besides the whole team (pipeline.h).
enum class AutoTeamSizes {
  kLadder,  // 1, 2, 5, 10, 20, 50, … below the team
  kEvery,   // every size below the team
};

struct PlanRequest {
  Point2 base_station;
  std::vector<Goal> goals;
  std::vector<Robot> robots;
  // nullopt: AUTO.
  std::optional<Strategy> strategy;
  double range_m = 10.0;
  MissionOptions mission;
  // AUTO only.
  AutoTeamSizes auto_team_sizes = AutoTeamSizes::kLadder;
};

// What one strategy produced inside AUTO.
struct StrategyOutcome {
  Strategy strategy = Strategy::kS1ClusterDistance;
  bool ok = false;
  double mission_time_s = 0.0;
  std::string error;  // when !ok
  ExecutionMode execution = ExecutionMode::kPipelined;
};

// The tree a team can serve and its costs (the common part of the results).
struct TeamTree {
  // Clusters too big for the team removed, the rest renumbered, then the
  // fewest-hop clusters for the removed clusters' goals the team can reach
  // (core/relay/fewest_hop_clusters.h) appended.
  RelayTree tree;
  std::vector<int> removed_clusters;  // ids of the clusters removed, in the tree given
  int fewest_hop_clusters = 0;        // clusters appended for their goals
  int usable_robots = 0;              // robots that reach the BS
  ClusterCosts costs;                 // of `tree`
};

struct OrderResult {
  TeamTree team;
  ClusterOrder order;
  std::vector<StageTiming> timings;
};

struct AllocateResult {
  TeamTree team;
  Plan plan;
  std::vector<StageTiming> timings;
};

struct PlanResult {
  // As planned: team-too-small clusters removed, fewest-hop clusters
  // appended (TeamTree::tree).
  RelayTree tree;
  std::vector<int> removed_clusters;  // ids in the tree as built
  ClusterCosts costs;                 // of `tree`
  ClusterOrder order;                 // the chosen strategy's
  Plan plan;
  Strategy strategy = Strategy::kS1ClusterDistance;  // chosen (AUTO) or requested
  ExecutionMode execution = ExecutionMode::kPipelined;  // the plan's mode (AUTO: chosen)
  bool automatic = false;
  // AUTO: 0 when the whole team's plan won; otherwise the smaller team
  // (1, 2, 5, 10, 20, 50, … robots, the first usable ones) whose plan won,
  // the other robots staying at their start; `tree`, `removed_clusters`,
  // `costs` and `order` are then that team's (its own pruning and fewest-hop
  // clusters), `runners_up` the whole team's.
  int robots_used = 0;
  // AUTO: the other (strategy, mode) pairs, best first (failed ones last).
  // With mission.execution PIPELINED, AUTO tries every strategy in both modes
  // (ties: the earlier strategy, then PIPELINED); with PAPER only in PAPER.
  std::vector<StrategyOutcome> runners_up;
  std::vector<StageTiming> timings;
};

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_PLANNER_REQUESTS_H_
