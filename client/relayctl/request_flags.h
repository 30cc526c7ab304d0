// The request fields that several relayctl subcommands read from their flags,
// with the contract's defaults. Every error is InvalidArgument naming the
// flag.
//
// Thread safety: free functions.
#ifndef RELAYPLAN_CLIENT_RELAYCTL_REQUEST_FLAGS_H_
#define RELAYPLAN_CLIENT_RELAYCTL_REQUEST_FLAGS_H_

#include <chrono>
#include <optional>
#include <string>

#include "absl/status/statusor.h"
#include "client/cli_flags.h"
#include "client/cli_inputs.h"
#include "google/protobuf/duration.pb.h"
#include "relayplan/v1/plan.pb.h"
#include "relayplan/v1/planner_service.pb.h"
#include "relayplan/v1/common.pb.h"
#include "relayplan/v1/relay_tree.pb.h"

namespace relayplan::client {

// --timeout-s T (0 < T <= 86400 s, rounded up to milliseconds); absent: none.
[[nodiscard]] absl::StatusOr<std::optional<std::chrono::milliseconds>> TimeoutFromFlags(const CliFlags& flags);

// The request's timeout field; unchanged when `timeout` is empty.
void SetTimeout(std::optional<std::chrono::milliseconds> timeout, google::protobuf::Duration* duration);

// --NAME V: 0 when absent (the server's default), otherwise V > 0 or
// (strictly_positive false) V >= 0.
[[nodiscard]] absl::StatusOr<double> OptionalNonNegative(const CliFlags& flags, const std::string& name,
                                                         bool strictly_positive);

// --tree FILE (required): the JSON of relay-tree --json (order, allocate).
[[nodiscard]] absl::StatusOr<relayplan::v1::RelayTree> TreeFromFlags(const CliFlags& flags);

// --execution pipelined|paper (default pipelined).
[[nodiscard]] absl::StatusOr<relayplan::v1::ExecutionMode> ExecutionFromFlags(const CliFlags& flags);

// --strategy S1..S8|C1..C9, or auto when `allow_auto` (plan; also its
// default). Without `allow_auto` the flag is required.
[[nodiscard]] absl::StatusOr<relayplan::v1::Strategy> StrategyFromFlags(const CliFlags& flags, bool allow_auto);

// --path-detail full|corners (default full): every cell centre of the plan's
// paths, or only their corners (the response's path_detail).
[[nodiscard]] absl::StatusOr<relayplan::v1::PathDetail> PathDetailFromFlags(const CliFlags& flags);

// --auto-team-sizes ladder|every (default ladder): the smaller teams AUTO
// also plans (PlanDeploymentRequest.auto_team_sizes).
[[nodiscard]] absl::StatusOr<relayplan::v1::AutoTeamSizes> AutoTeamSizesFromFlags(const CliFlags& flags);

// --speed-mps V, --service-time-s T, --execution and --path-detail (allocate
// and plan); 0 means the server's default.
struct ExecutionFields {
  double speed_mps = 0.0;
  double service_time_s = 0.0;
  relayplan::v1::ExecutionMode execution = relayplan::v1::EXECUTION_MODE_PIPELINED;
  relayplan::v1::PathDetail path_detail = relayplan::v1::PATH_DETAIL_FULL;
};
[[nodiscard]] absl::StatusOr<ExecutionFields> ExecutionFieldsFromFlags(const CliFlags& flags);

template <typename Request>
void SetExecutionFields(const ExecutionFields& fields, Request& request) {
  request.set_speed_mps(fields.speed_mps);
  request.set_service_time_s(fields.service_time_s);
  request.set_execution(fields.execution);
  request.set_path_detail(fields.path_detail);
}

// The request's map: the full grid; the client library replaces it by the
// digest and sends the grid only when the server asks.
template <typename Request>
void SetMap(const LoadedMap& map, Request& request) {
  *request.mutable_map() = map.map_ref;
}

}  // namespace relayplan::client

#endif  // RELAYPLAN_CLIENT_RELAYCTL_REQUEST_FLAGS_H_
