// Request validation and map resolution for every RPC: turns a request into
// validated core values, or the one error DESIGN.md's "Service" assigns.
//
// Order of checks, each stage stopping the request:
//   1. limits (goals, robots, grid cells): INVALID_ARGUMENT + LIMIT_EXCEEDED;
//   2. every field problem at once: INVALID_ARGUMENT + BadRequest (field
//      paths such as "map.grid.data", "goals[3].position.x", "timeout");
//   3. a digest this replica does not hold: FAILED_PRECONDITION +
//      MAP_NOT_CACHED (metadata "digest");
//   4. checks against the grid (the base station inside the map and free;
//      a tree or order taken back made for this map): INVALID_ARGUMENT +
//      BadRequest.
// A grid sent in full is cached under its digest as soon as it is valid.
//
// Thread safety: free functions; the MapCache is thread-safe.
#ifndef RELAYPLAN_SERVER_REQUEST_VALIDATION_H_
#define RELAYPLAN_SERVER_REQUEST_VALIDATION_H_

#include <chrono>
#include <memory>
#include <optional>
#include <vector>

#include "absl/status/statusor.h"
#include "core/grid/occupancy_grid.h"
#include "core/mission/plan.h"
#include "core/order/cluster_order.h"
#include "core/order/strategy.h"
#include "core/relay/relay_tree.h"
#include "proto/api/fleet_conversion.h"
#include "proto/api/request_defaults.h"
#include "relayplan/v1/planner_service.pb.h"
#include "server/map_cache.h"
#include "core/planner/pipeline.h"
#include "server/request_limits.h"

namespace relayplan::server {

using api::kDefaultCommRangeM;
using api::kDefaultServiceTimeS;
using api::kDefaultSpeedMps;
// The documented ranges of speed_mps and service_time_s (INVALID_ARGUMENT
// outside; 0 still means the default speed). They keep every mission time
// far below where a plan's times lose the precision its validator needs
// (issue 15, fault 1): 1 mm/s .. 100 m/s, and at most 10^6 s (11.6 days) per
// service.
inline constexpr double kMinSpeedMps = 1e-3;
inline constexpr double kMaxSpeedMps = 100.0;
inline constexpr double kMaxServiceTimeS = 1e6;

struct ResolvedMap {
  // The grid with the request's blocking rule.
  std::shared_ptr<const OccupancyGrid> grid;
  // True when the digest (sent or computed) was found in the map cache.
  bool cache_hit = false;
};

struct ComputeRelayTreeCall {
  ResolvedMap map;
  TreeRequest request;  // range_m defaulted
  std::optional<std::chrono::nanoseconds> timeout;
  bool validate_only = false;
};

struct OrderClustersCall {
  ResolvedMap map;
  // The tree as the client sent it (the Pipeline runs the tree validator).
  OrderRequest request;
  std::optional<std::chrono::nanoseconds> timeout;
  bool validate_only = false;
};

struct AllocateCall {
  ResolvedMap map;
  // request.order is structurally checked, and made for the tree (digest, BS,
  // range); whether it covers the (pruned) tree's clusters is the executor's
  // check. mission.speed_mps defaulted.
  AllocateRequest request;
  std::optional<std::chrono::nanoseconds> timeout;
  bool validate_only = false;
};

struct PlanDeploymentCall {
  ResolvedMap map;
  // strategy nullopt: AUTO (also for UNSPECIFIED); range and speed defaulted.
  PlanRequest request;
  std::optional<std::chrono::nanoseconds> timeout;
  bool validate_only = false;
};

[[nodiscard]] absl::StatusOr<ComputeRelayTreeCall> ValidateRequest(const relayplan::v1::ComputeRelayTreeRequest& request,
                                                                   const RequestLimits& limits, MapCache& cache);
[[nodiscard]] absl::StatusOr<OrderClustersCall> ValidateRequest(const relayplan::v1::OrderClustersRequest& request,
                                                                const RequestLimits& limits, MapCache& cache);
[[nodiscard]] absl::StatusOr<AllocateCall> ValidateRequest(const relayplan::v1::AllocateRequest& request,
                                                           const RequestLimits& limits, MapCache& cache);
[[nodiscard]] absl::StatusOr<PlanDeploymentCall> ValidateRequest(const relayplan::v1::PlanDeploymentRequest& request,
                                                                 const RequestLimits& limits, MapCache& cache);

}  // namespace relayplan::server

#endif  // RELAYPLAN_SERVER_REQUEST_VALIDATION_H_
