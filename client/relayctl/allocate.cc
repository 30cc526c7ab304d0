// relayctl allocate: assigns robots and executes the order into a time-stamped
// plan (paper Sect. 5.1).
#include "client/cli_inputs.h"
#include "client/cli_output.h"
#include "client/progress.h"
#include "client/relayctl/backend.h"
#include "client/relayctl/command.h"
#include "client/relayctl/outputs.h"
#include "client/relayctl/request_flags.h"
#include "core/common/status_macros.h"

namespace relayplan::client {
namespace {

namespace v1 = relayplan::v1;

absl::Status RunAllocate(const CliFlags& flags) {
  RELAYPLAN_ASSIGN_OR_RETURN(const LoadedMap map, LoadMapFromFlags(flags));
  RELAYPLAN_ASSIGN_OR_RETURN(const v1::RelayTree tree, TreeFromFlags(flags));
  const std::optional<std::string> order_path = flags.String("order");
  if (!order_path.has_value()) return absl::InvalidArgumentError("--order: required (the JSON of order --json)");
  RELAYPLAN_ASSIGN_OR_RETURN(v1::ClusterOrder order, ReadOrderJson(*order_path));
  RELAYPLAN_ASSIGN_OR_RETURN(std::vector<v1::Robot> robots, RobotsFromFlags(flags, tree.base_station()));
  RELAYPLAN_ASSIGN_OR_RETURN(const ExecutionFields execution, ExecutionFieldsFromFlags(flags));

  v1::AllocateRequest request;
  *request.mutable_tree() = tree;
  *request.mutable_order() = std::move(order);
  for (v1::Robot& robot : robots) *request.add_robots() = std::move(robot);
  SetExecutionFields(execution, request);
  RELAYPLAN_ASSIGN_OR_RETURN(const v1::AllocateResponse response,
                             CallBackend(flags, "allocate", map, request, &DeploymentPlannerClient::Allocate));
  RELAYPLAN_RETURN_IF_ERROR(WritePlanFiles(flags, map, tree, response.plan()));
  return PrintResponse(flags, response, Summarise(response, tree.goals_size()));
}

}  // namespace

Command AllocateCommand() {
  return {{"allocate"},
          Union({kMapFlags, kRemoteFlags, kRobotFlags},
                {"tree", "order", "speed-mps", "service-time-s", "execution", "path-detail", "svg", "png", "html"}),
          "relayctl allocate (map flags) --tree TREE.json --order ORDER.json (--robots N | --robots-at FILE.csv)\n"
          "  [--speed-mps V] [--service-time-s T] [--execution pipelined|paper] [--path-detail full|corners]\n"
          "  [--json] [--svg FILE] [--png FILE] [--html FILE] [--local | --server HOST:PORT]\n"
          "  assigns robots and executes the order into a time-stamped plan (paper Sect. 5.1)\n",
          RunAllocate};
}

}  // namespace relayplan::client
