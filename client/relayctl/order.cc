// relayctl order: the cluster visit order (paper Sect. 5.2).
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

absl::Status RunOrder(const CliFlags& flags) {
  RELAYPLAN_ASSIGN_OR_RETURN(const LoadedMap map, LoadMapFromFlags(flags));
  RELAYPLAN_ASSIGN_OR_RETURN(v1::RelayTree tree, TreeFromFlags(flags));
  RELAYPLAN_ASSIGN_OR_RETURN(std::vector<v1::Robot> robots, RobotsFromFlags(flags, tree.base_station()));
  RELAYPLAN_ASSIGN_OR_RETURN(const v1::Strategy strategy, StrategyFromFlags(flags, /*allow_auto=*/false));

  v1::OrderClustersRequest request;
  *request.mutable_tree() = std::move(tree);
  for (v1::Robot& robot : robots) *request.add_robots() = std::move(robot);
  request.set_strategy(strategy);
  RELAYPLAN_ASSIGN_OR_RETURN(const v1::OrderClustersResponse response,
                             CallBackend(flags, "order", map, request, &DeploymentPlannerClient::OrderClusters));
  return PrintResponse(flags, response, Summarise(response));
}

}  // namespace

Command OrderCommand() {
  return {{"order"},
          Union({kMapFlags, kRemoteFlags, kRobotFlags}, {"tree", "strategy"}),
          "relayctl order (map flags) --tree TREE.json (--robots N | --robots-at FILE.csv)\n"
          "  --strategy S1..S8|C1..C9 [--json] [--local | --server HOST:PORT] [--timeout-s T]\n"
          "  the cluster visit order (paper Sect. 5.2); TREE.json is relay-tree --json output\n",
          RunOrder};
}

}  // namespace relayplan::client
