// relayctl --local: the four RPCs of relayplan.v1.DeploymentPlanner run
// in-process on the planning core, taking and returning the same wire
// messages as the server, so that `--local --json` prints what a server
// would (apart from timings). Requests go through the api library's
// validating FromProto (same defaults, same field paths), then the core
// stages, then ToProto:
//   ComputeRelayTree  BuildRelayTree (line of sight at comm_range_m, 0 -> 10 m)
//   OrderClusters     prune the clusters the team cannot serve, cluster
//                     costs from the field cache, OrderClusters; the response
//                     carries the pruned tree its indices refer to
//   Allocate          the same pruning and costs, ExecuteMission of the given
//                     order, ValidatePlan
//   PlanDeployment    core/planner's PlanDeployment (AUTO when unspecified)
// One FieldCache is shared by the calls of a LocalPlanner (as a server's).
// Budgets: the request's `timeout` when set, otherwise none.
//
// Status codes: InvalidArgument (a BadRequest-style message naming the field
// path) for bad requests, DeadlineExceeded when the timeout passes, Internal
// when a plan fails validation.
// Thread safety: not thread-safe (relayctl runs one call at a time).
#ifndef RELAYPLAN_CLIENT_LOCAL_PLANNER_H_
#define RELAYPLAN_CLIENT_LOCAL_PLANNER_H_

#include <functional>
#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "core/grid/occupancy_grid.h"
#include "relayplan/v1/planner_service.pb.h"

namespace relayplan {
class FieldCache;
}  // namespace relayplan

namespace relayplan::client {

class LocalPlanner {
 public:
  // `on_stage` (may be empty) hears each stage's name as it starts.
  explicit LocalPlanner(std::function<void(const std::string&)> on_stage = {});
  ~LocalPlanner();
  LocalPlanner(const LocalPlanner&) = delete;
  LocalPlanner& operator=(const LocalPlanner&) = delete;

  // `grid` is the map of request.map (relayctl loads it once); the request's
  // map field is not read again.
  [[nodiscard]] absl::StatusOr<relayplan::v1::ComputeRelayTreeResponse> ComputeRelayTree(
      const OccupancyGrid& grid, const relayplan::v1::ComputeRelayTreeRequest& request);
  [[nodiscard]] absl::StatusOr<relayplan::v1::OrderClustersResponse> OrderClusters(
      const OccupancyGrid& grid, const relayplan::v1::OrderClustersRequest& request);
  [[nodiscard]] absl::StatusOr<relayplan::v1::AllocateResponse> Allocate(
      const OccupancyGrid& grid, const relayplan::v1::AllocateRequest& request);
  [[nodiscard]] absl::StatusOr<relayplan::v1::PlanDeploymentResponse> PlanDeployment(
      const OccupancyGrid& grid, const relayplan::v1::PlanDeploymentRequest& request);

 private:
  std::function<void(const std::string&)> on_stage_;
  std::unique_ptr<FieldCache> cache_;
};

}  // namespace relayplan::client

#endif  // RELAYPLAN_CLIENT_LOCAL_PLANNER_H_
