// Planner: the server's single way into the planning core. Each method takes
// validated core values and a StopCondition and returns core results; the
// handlers convert on either side (validate -> FromProto -> Planner -> ToProto
// -> ToGrpcStatus). No algorithm code lives here, only the calls.
//
// Stage status (this build):
//   ComputeRelayTree  core/relay's BuildRelayTree with the line-of-sight model
//                     and the server's one FieldCache (--cache_bytes).
//   OrderClusters, Allocate, PlanDeployment
//                     UNIMPLEMENTED until core/order, core/allocate,
//                     core/mission and core/planner land.
//
// Thread safety: all member functions are thread-safe (the core's caches
// are).
#ifndef RELAYPLAN_SERVER_PLANNER_ADAPTER_H_
#define RELAYPLAN_SERVER_PLANNER_ADAPTER_H_

#include <cstdint>
#include <memory>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/common/geometry.h"
#include "core/common/stop_condition.h"
#include "core/grid/occupancy_grid.h"
#include "core/relay/relay_tree.h"
#include "proto/api/fleet_conversion.h"
#include "server/server_metrics.h"

namespace relayplan {
class FieldCache;
}  // namespace relayplan

namespace relayplan::server {

struct PlannerOptions {
  // Bound on the core's field cache (--cache_bytes).
  int64_t field_cache_bytes = int64_t{512} << 20;
};

struct RelayTreeInputs {
  Point2 base_station;       // metres
  std::vector<Goal> goals;   // ids unique and non-empty
  double comm_range_m = 10;  // metres, > 0
};

class Planner {
 public:
  explicit Planner(PlannerOptions options);
  ~Planner();
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;

  // The relay tree of paper Sect. 4 on `grid` (with the request's blocking
  // rule). Codes: those of core's BuildRelayTree (InvalidArgument,
  // DeadlineExceeded, Cancelled, Internal).
  [[nodiscard]] absl::StatusOr<RelayTree> ComputeRelayTree(const OccupancyGrid& grid, const RelayTreeInputs& inputs,
                                                           const StopCondition& stop) const;

  // Unimplemented until the ordering, allocation and mission stages land;
  // their result types join these signatures then.
  [[nodiscard]] absl::Status OrderClusters(const OccupancyGrid& grid, const RelayTree& tree,
                                           const std::vector<api::RobotStart>& robots,
                                           const StopCondition& stop) const;
  [[nodiscard]] absl::Status Allocate(const OccupancyGrid& grid, const RelayTree& tree,
                                      const std::vector<api::RobotStart>& robots, const StopCondition& stop) const;
  [[nodiscard]] absl::Status PlanDeployment(const OccupancyGrid& grid, const RelayTreeInputs& inputs,
                                            const std::vector<api::RobotStart>& robots,
                                            const StopCondition& stop) const;

  // The field cache's figures, for the metrics.
  [[nodiscard]] FieldCacheStats field_cache_stats() const;

 private:
  PlannerOptions options_;
  std::unique_ptr<FieldCache> field_cache_;  // thread-safe
};

}  // namespace relayplan::server

#endif  // RELAYPLAN_SERVER_PLANNER_ADAPTER_H_
