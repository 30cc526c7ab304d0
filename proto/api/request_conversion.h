// The request-level conversion of every RPC: a relayplan.v1 request becomes
// validated core values (core/planner/requests.h) with the
// defaults of request_defaults.h applied, or the one error DESIGN.md's
// "Service" assigns. The server resolves maps through its cache, a client
// that plans in-process through the grids it holds (HeldGrids).
//
// Order of checks, each stage stopping the request:
//   1. limits (goals, robots, grid cells): INVALID_ARGUMENT + LIMIT_EXCEEDED;
//   2. every field problem at once: INVALID_ARGUMENT + BadRequest (field
//      paths such as "map.grid.data", "goals[3].position.x", "timeout");
//   3. a digest the resolver does not hold: FAILED_PRECONDITION +
//      MAP_NOT_CACHED (metadata "digest");
//   4. checks against the grid (the base station inside the map and free;
//      a tree or order taken back made for this map): INVALID_ARGUMENT +
//      BadRequest.
// A grid sent in full is handed to the resolver (MapResolver::Insert) as soon
// as it is valid.
//
// Thread safety: free functions; as thread-safe as the resolver passed
// (the server's MapCache is; HeldGrids is not).
#ifndef RELAYPLAN_PROTO_API_REQUEST_CONVERSION_H_
#define RELAYPLAN_PROTO_API_REQUEST_CONVERSION_H_

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/status/statusor.h"
#include "core/grid/occupancy_grid.h"
#include "core/planner/requests.h"
#include "google/protobuf/duration.pb.h"
#include "proto/api/field_violations.h"
#include "proto/api/request_defaults.h"
#include "proto/api/request_limits.h"
#include "relayplan/v1/planner_service.pb.h"

namespace relayplan::api {

// The documented ranges of speed_mps and service_time_s (INVALID_ARGUMENT
// outside; 0 still means the default speed). They keep every mission time
// far below where a plan's times lose the precision its validator needs
// (issue 15, fault 1): 1 mm/s .. 100 m/s, and at most 10^6 s (11.6 days) per
// service.
inline constexpr double kMinSpeedMps = 1e-3;
inline constexpr double kMaxSpeedMps = 100.0;
inline constexpr double kMaxServiceTimeS = 1e6;

// Where a request's map comes from: a digest is looked up, a grid sent in
// full is handed over to be held (and found by its digest later).
class MapResolver {
 public:
  virtual ~MapResolver() = default;
  // The grid with this digest (64 lowercase hex digits), or null when not held.
  [[nodiscard]] virtual std::shared_ptr<const OccupancyGrid> Find(std::string_view digest) = 0;
  // Holds `grid` under its digest if it can and returns the grid to use (an
  // equal grid already held may be returned instead).
  virtual std::shared_ptr<const OccupancyGrid> Insert(OccupancyGrid grid) = 0;
};

// A MapResolver over the grids a caller loaded itself (a CLI, a test), kept
// for the resolver's lifetime without a bound. Not thread-safe.
class HeldGrids final : public MapResolver {
 public:
  HeldGrids() = default;
  explicit HeldGrids(std::shared_ptr<const OccupancyGrid> grid) { Hold(std::move(grid)); }
  void Hold(std::shared_ptr<const OccupancyGrid> grid);
  [[nodiscard]] std::shared_ptr<const OccupancyGrid> Find(std::string_view digest) override;
  std::shared_ptr<const OccupancyGrid> Insert(OccupancyGrid grid) override;
  [[nodiscard]] size_t size() const { return grids_.size(); }

 private:
  absl::flat_hash_map<std::string, std::shared_ptr<const OccupancyGrid>> grids_;
};

struct ResolvedMap {
  // The grid with the request's blocking rule.
  std::shared_ptr<const OccupancyGrid> grid;
  // True when the digest (sent or computed) was found by the resolver.
  bool cache_hit = false;
};

// A request converted: its map, the core request, and the call's budget.
template <typename CoreRequest>
struct Call {
  ResolvedMap map;
  CoreRequest request;
  std::optional<std::chrono::nanoseconds> timeout;  // nullopt: none beyond the gRPC deadline
  bool validate_only = false;
  // Allocate and PlanDeployment (path_detail, UNSPECIFIED: FULL): how much of
  // each path the response's plan carries (KeepPathCorners for kCorners,
  // applied by the caller after planning); kFull for the other RPCs.
  PathDetail path_detail = PathDetail::kFull;
};

// request.range_m defaulted.
using ComputeRelayTreeCall = Call<TreeRequest>;
// request.tree as the client sent it (the Pipeline runs the tree validator).
using OrderClustersCall = Call<OrderRequest>;
// request.order is structurally checked, and made for the tree (digest, BS,
// range); whether it covers the (pruned) tree's clusters is the Pipeline's
// check. request.mission defaulted.
using AllocateCall = Call<AllocateRequest>;
// request.strategy nullopt: AUTO (also for UNSPECIFIED); range and mission
// defaulted.
using PlanDeploymentCall = Call<PlanRequest>;

[[nodiscard]] absl::StatusOr<ComputeRelayTreeCall> FromProto(
    const relayplan::v1::ComputeRelayTreeRequest& request, MapResolver& maps,
    const RequestLimits& limits = {});
[[nodiscard]] absl::StatusOr<OrderClustersCall> FromProto(const relayplan::v1::OrderClustersRequest& request,
                                                          MapResolver& maps,
                                                          const RequestLimits& limits = {});
[[nodiscard]] absl::StatusOr<AllocateCall> FromProto(const relayplan::v1::AllocateRequest& request,
                                                     MapResolver& maps, const RequestLimits& limits = {});
[[nodiscard]] absl::StatusOr<PlanDeploymentCall> FromProto(
    const relayplan::v1::PlanDeploymentRequest& request, MapResolver& maps, const RequestLimits& limits = {});

// A request's `timeout`: nullopt when unset or zero; a violation at `path`
// when negative or malformed (nanos outside ±999999999 or of the other sign).
[[nodiscard]] std::optional<std::chrono::nanoseconds> TimeoutFromProto(
    const google::protobuf::Duration& timeout, bool present, std::string_view path,
    ViolationCollector& violations);

}  // namespace relayplan::api

#endif  // RELAYPLAN_PROTO_API_REQUEST_CONVERSION_H_
