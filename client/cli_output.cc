#include "client/cli_output.h"

#include <map>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "proto/api/strategy.h"

namespace relayplan::client {
namespace {

namespace v1 = relayplan::v1;

constexpr int kMaxClusterLines = 8;

std::string StrategyText(v1::Strategy strategy) {
  const std::string_view name = api::StrategyShortName(strategy);
  return name.empty() ? std::string("unspecified") : std::string(name);
}

std::string ReasonName(v1::UnservedReason reason) {
  std::string name = v1::UnservedReason_Name(reason);
  constexpr std::string_view kPrefix = "UNSERVED_REASON_";
  if (name.rfind(kPrefix, 0) == 0) name = name.substr(kPrefix.size());
  for (char& c : name) c = c == '_' ? ' ' : static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return name;
}

std::string UnservedText(const google::protobuf::RepeatedPtrField<v1::UnservedGoal>& unserved) {
  if (unserved.empty()) return "0 unserved";
  std::map<std::string, int> by_reason;
  for (const v1::UnservedGoal& goal : unserved) ++by_reason[ReasonName(goal.reason())];
  std::string text = absl::StrCat(unserved.size(), " unserved (");
  bool first = true;
  for (const auto& [reason, count] : by_reason) {
    absl::StrAppend(&text, first ? "" : ", ", count, " ", reason);
    first = false;
  }
  return text + ")";
}

}  // namespace

std::string SummariseMetrics(const v1::Metrics& metrics) {
  std::string text = "timings:";
  for (int i = 0; i < metrics.stages_size(); ++i) {
    const v1::StageTiming& stage = metrics.stages(i);
    absl::StrAppendFormat(&text, "%s %s %.1f ms", i == 0 ? "" : ",", stage.stage(), stage.duration_ms());
    if (stage.cache_hits() + stage.cache_misses() > 0) {
      absl::StrAppendFormat(&text, " (cache %d hit%s, %d miss%s)", stage.cache_hits(),
                            stage.cache_hits() == 1 ? "" : "s", stage.cache_misses(),
                            stage.cache_misses() == 1 ? "" : "es");
    }
  }
  absl::StrAppendFormat(&text, "; total %.1f ms\n", metrics.total_ms());
  return text;
}

std::string SummariseTree(const v1::RelayTree& tree) {
  int relays = 0;
  int relay_clusters = 0;
  bool bs_cluster = false;
  for (const v1::Cluster& cluster : tree.clusters()) {
    relays += cluster.relays_required();
    if (cluster.at_base_station()) {
      bs_cluster = true;
    } else {
      ++relay_clusters;
    }
  }
  std::string text = absl::StrFormat(
      "relay tree: %d goals, %d clusters (%s%d with chains), %d relay robots, %s\n", tree.goals_size(),
      tree.clusters_size(), bs_cluster ? "1 at the BS, " : "", relay_clusters, relays, UnservedText(tree.unserved()));
  absl::StrAppendFormat(&text, "  BS (%.2f, %.2f) m, range %.1f m, map %s\n", tree.base_station().x(),
                        tree.base_station().y(), tree.comm_range_m(), tree.map_digest());
  for (int k = 0; k < tree.clusters_size() && k < kMaxClusterLines; ++k) {
    const v1::Cluster& cluster = tree.clusters(k);
    if (cluster.at_base_station()) {
      absl::StrAppendFormat(&text, "  cluster %d at the BS: %d goals\n", cluster.id(), cluster.goal_indices_size());
    } else {
      absl::StrAppendFormat(&text, "  cluster %d: %d goals, x_mc (%.2f, %.2f), %d relay robots\n", cluster.id(),
                            cluster.goal_indices_size(), cluster.x_mc().position().x(),
                            cluster.x_mc().position().y(), cluster.relays_required());
    }
  }
  if (tree.clusters_size() > kMaxClusterLines) {
    absl::StrAppendFormat(&text, "  ... %d more clusters (--json lists all)\n", tree.clusters_size() - kMaxClusterLines);
  }
  return text;
}

std::string SummariseOrder(const v1::ClusterOrder& order) {
  std::string text = absl::StrFormat("order: strategy %s, %d clusters", StrategyText(order.strategy()),
                                     order.sequence_size());
  if (order.graph_size() > 0) {
    int levels = 0;
    for (const v1::ClusterGraphNode& node : order.graph()) levels = std::max(levels, node.level());
    absl::StrAppendFormat(&text, ", cluster graph of %d levels", levels);
  }
  absl::StrAppendFormat(&text, "%s, solved in %.2f ms", order.proven_optimal() ? ", proven optimal" : "",
                        order.solve_ms());
  if (!order.tour_solver().empty()) absl::StrAppendFormat(&text, " (%s)", order.tour_solver());
  text += "\n  sequence:";
  for (int i = 0; i < order.sequence_size(); ++i) {
    if (i == 24) {
      absl::StrAppendFormat(&text, " ... (%d more)", order.sequence_size() - i);
      break;
    }
    absl::StrAppend(&text, " ", order.sequence(i));
  }
  text += "\n";
  if (order.removed_clusters_size() > 0) {
    absl::StrAppendFormat(&text, "  removed (team too small): %d clusters\n", order.removed_clusters_size());
  }
  return text;
}

const char* ExecutionText(v1::ExecutionMode mode) {
  return mode == v1::EXECUTION_MODE_PAPER ? "paper" : "pipelined";
}

std::string SummarisePlan(const v1::Plan& plan, int goals) {
  const double ratio = plan.lower_bound_s() > 0 ? plan.mission_time_s() / plan.lower_bound_s() : 0.0;
  std::string text = absl::StrFormat(
      "plan: strategy %s, mission time %.1f s (lower bound %.1f s, ratio %.2f)\n", StrategyText(plan.strategy()),
      plan.mission_time_s(), plan.lower_bound_s(), ratio);
  text +=
      "  bound: no valid plan is shorter; it counts the straight-line trip to the farthest served goal and the "
      "straight-line tree joining the starts and every served goal, split among the robots, with service times "
      "(not relays, not walls)\n";
  absl::StrAppendFormat(&text, "  goals: %d served of %d, %s\n", plan.services_size(), goals,
                        UnservedText(plan.unserved()));
  absl::StrAppendFormat(&text,
                        "  robots: %d (%d excluded, %d idle, %d stood as relays), relay posts filled %d, "
                        "distance %.1f m\n",
                        plan.robots_size(), plan.excluded_robots_size(), plan.idle_robot_ids_size(),
                        plan.relays_used(), plan.relay_posts_filled(), plan.total_distance_m());
  absl::StrAppendFormat(&text, "  execution: %s, %d tasks\n", ExecutionText(plan.execution()), plan.tasks_size());
  return text;
}

std::string Summarise(const v1::ComputeRelayTreeResponse& response) {
  return SummariseTree(response.tree()) + SummariseMetrics(response.metrics());
}

std::string Summarise(const v1::OrderClustersResponse& response) {
  return SummariseOrder(response.order()) + SummariseMetrics(response.metrics());
}

std::string Summarise(const v1::AllocateResponse& response, int goals) {
  return SummarisePlan(response.plan(), goals) + SummariseMetrics(response.metrics());
}

std::string Summarise(const v1::PlanDeploymentResponse& response) {
  std::string text = SummarisePlan(response.plan(), response.tree().goals_size());
  if (response.automatic()) {
    absl::StrAppendFormat(&text, "  auto: chose %s %s of %d plans", StrategyText(response.chosen_strategy()),
                          ExecutionText(response.chosen_execution()), response.runners_up_size() + 1);
    int shown = 0;
    for (const v1::StrategyOutcome& outcome : response.runners_up()) {
      if (!outcome.ok() || shown == 3) break;
      absl::StrAppendFormat(&text, "%s %s %s %.1f s", shown == 0 ? "; next:" : ",", StrategyText(outcome.strategy()),
                            ExecutionText(outcome.execution()), outcome.mission_time_s());
      ++shown;
    }
    text += "\n";
    if (response.robots_used() > 0) {
      absl::StrAppendFormat(&text, "  auto: the first %d robots' plan won (the others stay at their start)\n",
                            response.robots_used());
    }
  }
  int relays = 0;
  for (const v1::Cluster& cluster : response.tree().clusters()) relays += cluster.relays_required();
  absl::StrAppendFormat(&text, "  tree: %d clusters, %d relay robots needed; order %s\n",
                        response.tree().clusters_size(), relays, StrategyText(response.order().strategy()));
  return text + SummariseMetrics(response.metrics());
}

}  // namespace relayplan::client
