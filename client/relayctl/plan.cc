// relayctl plan: the whole pipeline (Algorithm 1) in one call.
#include <optional>
#include <string>

#include "client/cli_inputs.h"
#include "client/cli_output.h"
#include "client/progress.h"
#include "client/relayctl/backend.h"
#include "client/relayctl/command.h"
#include "client/relayctl/outputs.h"
#include "client/relayctl/request_flags.h"
#include "client/vda5050_out.h"
#include "core/common/status_macros.h"

namespace relayplan::client {
namespace {

namespace v1 = relayplan::v1;

absl::Status RunPlan(const CliFlags& flags) {
  if (flags.Has("vda5050-map-id") && !flags.Has("vda5050-out")) {
    return absl::InvalidArgumentError("--vda5050-map-id: only with --vda5050-out");
  }
  RELAYPLAN_ASSIGN_OR_RETURN(const LoadedMap map, LoadMapFromFlags(flags));
  RELAYPLAN_ASSIGN_OR_RETURN(v1::Point2 bs, BaseStationFromFlags(flags, map));
  RELAYPLAN_ASSIGN_OR_RETURN(std::vector<v1::Goal> goals, GoalsFromFlags(flags, map, bs));
  RELAYPLAN_ASSIGN_OR_RETURN(std::vector<v1::Robot> robots, RobotsFromFlags(flags, bs));
  RELAYPLAN_ASSIGN_OR_RETURN(const v1::Strategy strategy, StrategyFromFlags(flags, /*allow_auto=*/true));
  RELAYPLAN_ASSIGN_OR_RETURN(const double range, OptionalNonNegative(flags, "range-m", /*strictly_positive=*/true));
  RELAYPLAN_ASSIGN_OR_RETURN(const ExecutionFields execution, ExecutionFieldsFromFlags(flags));

  v1::PlanDeploymentRequest request;
  *request.mutable_base_station() = std::move(bs);
  for (v1::Goal& goal : goals) *request.add_goals() = std::move(goal);
  for (v1::Robot& robot : robots) *request.add_robots() = std::move(robot);
  request.set_strategy(strategy);
  request.set_comm_range_m(range);
  SetExecutionFields(execution, request);
  RELAYPLAN_ASSIGN_OR_RETURN(const v1::AutoTeamSizes team_sizes, AutoTeamSizesFromFlags(flags));
  request.set_auto_team_sizes(team_sizes);
  const std::optional<std::string> vda5050_out = flags.String("vda5050-out");
  if (vda5050_out.has_value()) {
    request.mutable_vda5050()->set_include_orders(true);
    request.mutable_vda5050()->set_map_id(flags.String("vda5050-map-id").value_or(""));
  }
  RELAYPLAN_ASSIGN_OR_RETURN(const v1::PlanDeploymentResponse response,
                             CallBackend(flags, "plan", map, request, &DeploymentPlannerClient::PlanDeployment));
  RELAYPLAN_RETURN_IF_ERROR(WritePlanFiles(flags, map, response.tree(), response.plan()));
  if (vda5050_out.has_value()) RELAYPLAN_RETURN_IF_ERROR(WriteVda5050Orders(*vda5050_out, response));
  return PrintResponse(flags, response, Summarise(response));
}

}  // namespace

Command PlanCommand() {
  return {{"plan"},
          Union({kMapFlags, kRemoteFlags, kGoalFlags, kRobotFlags},
                {"bs", "strategy", "range-m", "speed-mps", "service-time-s", "execution", "path-detail", "auto-team-sizes",
                 "svg", "png", "html", "vda5050-out", "vda5050-map-id"}),
          "relayctl plan (map flags) --bs ... (goals) (robots) [--strategy S1..S8|C1..C9|LS|auto] [--range-m R]\n"
          "  [--speed-mps V] [--service-time-s T] [--execution pipelined|paper] [--path-detail full|corners]\n"
          "  [--auto-team-sizes ladder|every] [--json] [--svg FILE] [--png FILE] [--html FILE]\n"
          "  [--vda5050-out DIR [--vda5050-map-id ID]] [--local | --server HOST:PORT]\n"
          "  the whole pipeline (Algorithm 1) in one call; the default strategy is auto, the default execution\n"
          "  pipelined (auto then tries every strategy in both modes; paper: only in the paper's mode); auto also\n"
          "  plans the first M robots for M = 1, 2, 5, 10, 20, ... below the team (every: each M below it)\n",
          RunPlan};
}

}  // namespace relayplan::client
