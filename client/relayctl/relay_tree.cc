// relayctl relay-tree: clusters, x_mc and relay chains (paper Sect. 4).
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

absl::Status RunRelayTree(const CliFlags& flags) {
  RELAYPLAN_ASSIGN_OR_RETURN(const LoadedMap map, LoadMapFromFlags(flags));
  RELAYPLAN_ASSIGN_OR_RETURN(v1::Point2 bs, BaseStationFromFlags(flags, map));
  RELAYPLAN_ASSIGN_OR_RETURN(std::vector<v1::Goal> goals, GoalsFromFlags(flags, map, bs));
  RELAYPLAN_ASSIGN_OR_RETURN(const double range, OptionalNonNegative(flags, "range-m", /*strictly_positive=*/true));

  v1::ComputeRelayTreeRequest request;
  *request.mutable_base_station() = std::move(bs);
  for (v1::Goal& goal : goals) *request.add_goals() = std::move(goal);
  request.set_comm_range_m(range);
  RELAYPLAN_ASSIGN_OR_RETURN(
      const v1::ComputeRelayTreeResponse response,
      CallBackend(flags, "relay-tree", map, request, &DeploymentPlannerClient::ComputeRelayTree));
  RELAYPLAN_RETURN_IF_ERROR(WritePictures(flags, map, [&](Scene& scene) { AddRelayTree(scene, response.tree()); }));
  return PrintResponse(flags, response, Summarise(response));
}

}  // namespace

Command RelayTreeCommand() {
  return {{"relay-tree"},
          Union({kMapFlags, kRemoteFlags, kGoalFlags}, {"bs", "range-m", "svg", "png"}),
          "relayctl relay-tree (map flags) --bs X,Y|centre|extreme (--goals FILE.csv | --random-goals N [--seed S])\n"
          "  [--range-m R] [--json] [--svg FILE] [--png FILE] [--local | --server HOST:PORT] [--timeout-s T]\n"
          "  clusters, x_mc and relay chains (paper Sect. 4)\n",
          RunRelayTree};
}

}  // namespace relayplan::client
