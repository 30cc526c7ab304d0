#include "proto/api/request_conversion.h"

#include <cmath>
#include <cstdint>
#include <string>
#include <utility>

#include "absl/container/flat_hash_set.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/common/status_macros.h"
#include "proto/api/fleet_conversion.h"
#include "proto/api/grid_conversion.h"
#include "proto/api/order_conversion.h"
#include "proto/api/plan_conversion.h"
#include "proto/api/relay_tree_conversion.h"
#include "proto/api/strategy.h"
#include "proto/api/vda5050_orders.h"
#include "proto/grid_digest.h"
#include "proto/status_details.h"

namespace relayplan::api {
namespace {

// The map as far as it can be resolved before the other fields are known.
struct PendingMap {
  std::shared_ptr<const OccupancyGrid> grid;  // default blocking rule; null when unresolved
  bool cache_hit = false;
  std::string missing_digest;  // a well-formed digest not in the cache
};

absl::Status CheckMapLimits(const relayplan::v1::MapRef& map, const RequestLimits& limits) {
  if (!map.has_grid()) return absl::OkStatus();
  // uint32 x uint32 fits uint64; saturate into the int64 the limit takes.
  const uint64_t product = uint64_t{map.grid().width()} * map.grid().height();
  const int64_t cells =
      product > static_cast<uint64_t>(INT64_MAX) ? INT64_MAX : static_cast<int64_t>(product);
  return CheckLimit("map.grid", "max_cells", cells, limits.max_cells);
}

PendingMap ResolveMap(const relayplan::v1::MapRef& map, bool present, MapResolver& maps,
                      ViolationCollector& violations) {
  PendingMap pending;
  if (!present || map.map_case() == relayplan::v1::MapRef::MAP_NOT_SET) {
    violations.Add("map", "is required: a grid, or the digest of a grid sent before");
    return pending;
  }
  if (map.has_grid()) {
    const std::string digest = ComputeGridDigest(map.grid());
    if (auto cached = maps.Find(digest)) {
      pending.grid = std::move(cached);
      pending.cache_hit = true;
      return pending;
    }
    std::optional<OccupancyMessage> message = FromProto(map.grid(), "map.grid", violations);
    if (!message.has_value()) return pending;
    // Hashed once: the digest of the lookup above is the grid's.
    absl::StatusOr<OccupancyGrid> grid = OccupancyGrid::CreateWithDigest(std::move(*message), digest);
    if (!grid.ok()) {
      violations.Add("map.grid", std::string(grid.status().message()));
      return pending;
    }
    pending.grid = maps.Insert(std::move(*grid));
    return pending;
  }
  if (!IsWellFormedDigest(map.digest())) {
    violations.Add("map.digest", "must be 64 lowercase hex digits (the SHA-256 grid digest)");
    return pending;
  }
  if (auto cached = maps.Find(map.digest())) {
    pending.grid = std::move(cached);
    pending.cache_hit = true;
  } else {
    pending.missing_digest = map.digest();
  }
  return pending;
}

// Step 3: MAP_NOT_CACHED, or the grid with the request's blocking rule.
absl::StatusOr<ResolvedMap> FinishMap(const PendingMap& pending, const relayplan::v1::MapRef& map) {
  if (!pending.missing_digest.empty()) {
    return ErrorWithInfo(absl::StatusCode::kFailedPrecondition,
                         absl::StrCat("map ", pending.missing_digest,
                                      " is not cached on this replica; send the grid itself (map.grid) once"),
                         error_reason::kMapNotCached, {{"digest", pending.missing_digest}});
  }
  if (pending.grid == nullptr) return absl::InternalError("map left unresolved without a violation");
  ResolvedMap resolved;
  resolved.cache_hit = pending.cache_hit;
  if (map.unknown_is_free()) {
    resolved.grid =
        std::make_shared<const OccupancyGrid>(pending.grid->WithBlockingRule(BlockingRule::kUnknownIsFree));
  } else {
    resolved.grid = pending.grid;
  }
  return resolved;
}

// A finite number >= 0; 0 becomes `fallback`.
double NonNegativeOrDefault(double value, double fallback, std::string_view path, std::string_view unit,
                            ViolationCollector& violations) {
  if (!std::isfinite(value) || value < 0.0) {
    violations.Add(std::string(path),
                   absl::StrCat("must be a finite number of ", absl::string_view(unit.data(), unit.size()),
                                " >= 0, got ", value));
    return fallback;
  }
  return value == 0.0 ? fallback : value;
}

// 0 gives `fallback`; otherwise `value` must be finite and within
// [minimum, maximum] (in `unit`).
double InRangeOrDefault(double value, double fallback, double minimum, double maximum, std::string_view path,
                        std::string_view unit, ViolationCollector& violations) {
  if (value == 0.0 && fallback != 0.0) return fallback;
  if (!std::isfinite(value) || value < minimum || value > maximum) {
    violations.Add(
        std::string(path),
        absl::StrCat("must be ", fallback != 0.0 ? "0 (the default) or " : "", "within [", minimum, ", ",
                     maximum, "] ", absl::string_view(unit.data(), unit.size()), ", got ", value));
    return fallback;
  }
  return value;
}

// speed_mps, service_time_s and execution of an AllocateRequest or a
// PlanDeploymentRequest, defaulted.
template <typename Request>
MissionOptions MissionOptionsFromProto(const Request& request, ViolationCollector& violations) {
  MissionOptions mission;
  mission.speed_mps = InRangeOrDefault(request.speed_mps(), kDefaultSpeedMps, kMinSpeedMps, kMaxSpeedMps,
                                       "speed_mps", "metres per second", violations);
  mission.service_time_s = InRangeOrDefault(request.service_time_s(), kDefaultServiceTimeS, 0.0,
                                            kMaxServiceTimeS, "service_time_s", "seconds", violations);
  if (const std::optional<ExecutionMode> execution = FromProto(request.execution())) {
    mission.execution = *execution;
  } else {
    violations.Add("execution",
                   "must be EXECUTION_MODE_PIPELINED, EXECUTION_MODE_PAPER or unspecified (PIPELINED)");
  }
  return mission;
}

// path_detail of an AllocateRequest or a PlanDeploymentRequest.
template <typename Request>
PathDetail PathDetailFromProto(const Request& request, ViolationCollector& violations) {
  switch (request.path_detail()) {
    case relayplan::v1::PATH_DETAIL_UNSPECIFIED:
    case relayplan::v1::PATH_DETAIL_FULL: return PathDetail::kFull;
    case relayplan::v1::PATH_DETAIL_CORNERS: return PathDetail::kCorners;
    default:
      violations.Add("path_detail", "must be PATH_DETAIL_FULL, PATH_DETAIL_CORNERS or unspecified (FULL)");
      return PathDetail::kFull;
  }
}

AutoTeamSizes AutoTeamSizesFromProto(const relayplan::v1::PlanDeploymentRequest& request,
                                     ViolationCollector& violations) {
  switch (request.auto_team_sizes()) {
    case relayplan::v1::AUTO_TEAM_SIZES_UNSPECIFIED:
    case relayplan::v1::AUTO_TEAM_SIZES_LADDER: return AutoTeamSizes::kLadder;
    case relayplan::v1::AUTO_TEAM_SIZES_EVERY: return AutoTeamSizes::kEvery;
    default:
      violations.Add("auto_team_sizes",
                     "must be AUTO_TEAM_SIZES_LADDER, AUTO_TEAM_SIZES_EVERY or unspecified (LADDER)");
      return AutoTeamSizes::kLadder;
  }
}

// The limits of an OrderClusters or Allocate request: robots, the tree's
// goals, the grid's cells.
template <typename Request>
absl::Status CheckTakenBackTreeLimits(const Request& request, const RequestLimits& limits) {
  RELAYPLAN_RETURN_IF_ERROR(CheckLimit("robots", "max_robots", request.robots_size(), limits.max_robots));
  RELAYPLAN_RETURN_IF_ERROR(
      CheckLimit("tree.goals", "max_goals", request.tree().goals_size(), limits.max_goals));
  return CheckMapLimits(request.map(), limits);
}

// base_station and goals (at least one) of a ComputeRelayTree or
// PlanDeployment request.
template <typename Request, typename CoreRequest>
void ReadBaseStationAndGoals(const Request& request, CoreRequest& core, ViolationCollector& violations) {
  if (auto bs = FromProto(request.base_station(), request.has_base_station(), "base_station", violations)) {
    core.base_station = *bs;
  }
  if (request.goals_size() == 0) violations.Add("goals", "at least one goal is required");
  if (auto goals = FromProto(request.goals(), "goals", violations)) core.goals = std::move(*goals);
}

// robots (at least one) of any request but ComputeRelayTree's.
template <typename Request, typename CoreRequest>
void ReadRobots(const Request& request, CoreRequest& core, ViolationCollector& violations) {
  if (request.robots_size() == 0) violations.Add("robots", "at least one robot is required");
  if (auto robots = FromProto(request.robots(), "robots", violations)) core.robots = std::move(*robots);
}

// timeout and validate_only, which every request has.
template <typename Request, typename CallType>
void ReadBudget(const Request& request, CallType& call, ViolationCollector& violations) {
  call.timeout = TimeoutFromProto(request.timeout(), request.has_timeout(), "timeout", violations);
  call.validate_only = request.validate_only();
}

void CheckBaseStation(const Point2& base_station, const OccupancyGrid& grid, ViolationCollector& violations) {
  const std::optional<Cell> cell = grid.WorldToCell(base_station);
  if (!cell.has_value()) {
    violations.Add("base_station", absl::StrFormat("(%g, %g) m is outside the %d x %d map", base_station.x,
                                                   base_station.y, grid.width(), grid.height()));
    return;
  }
  if (grid.IsBlocked(cell->x, cell->y)) {
    violations.Add("base_station", absl::StrFormat("(%g, %g) m lies on the blocked cell (%d, %d)",
                                                   base_station.x, base_station.y, cell->x, cell->y));
  }
}

// nullopt for AUTO (and UNSPECIFIED when AUTO is allowed) or a violation.
std::optional<Strategy> CheckStrategy(relayplan::v1::Strategy strategy, bool auto_allowed,
                                      ViolationCollector& violations) {
  if (!relayplan::v1::Strategy_IsValid(strategy)) {
    violations.Add("strategy", absl::StrCat("unknown value ", static_cast<int>(strategy)));
    return std::nullopt;
  }
  if (strategy == relayplan::v1::STRATEGY_UNSPECIFIED) {
    if (!auto_allowed) violations.Add("strategy", "is required: one of S1..S8 or C1..C9");
    return std::nullopt;
  }
  if (strategy == relayplan::v1::STRATEGY_AUTO) {
    if (!auto_allowed) {
      violations.Add(
          "strategy",
          "STRATEGY_AUTO needs the mission executor, so only PlanDeployment takes it; choose S1..S8 or "
          "C1..C9");
    }
    return std::nullopt;
  }
  if (strategy == relayplan::v1::STRATEGY_LS_LOCAL_SEARCH && !auto_allowed) {
    violations.Add("strategy",
                   "STRATEGY_LS_LOCAL_SEARCH simulates the mission with the executor, so only PlanDeployment takes "
                   "it; choose S1..S8 or C1..C9");
    return std::nullopt;
  }
  return FromProto(strategy);
}

std::optional<RelayTree> CheckTree(const relayplan::v1::RelayTree& tree, bool present,
                                   ViolationCollector& violations) {
  if (!present) {
    violations.Add("tree", "is required: the tree ComputeRelayTree returned");
    return std::nullopt;
  }
  return FromProto(tree, "tree", violations);
}

}  // namespace

void HeldGrids::Hold(std::shared_ptr<const OccupancyGrid> grid) {
  if (grid == nullptr) return;
  std::string digest = grid->digest();
  grids_.insert_or_assign(std::move(digest), std::move(grid));
}

std::shared_ptr<const OccupancyGrid> HeldGrids::Find(std::string_view digest) {
  const auto it = grids_.find(absl::string_view(digest.data(), digest.size()));
  return it == grids_.end() ? nullptr : it->second;
}

std::shared_ptr<const OccupancyGrid> HeldGrids::Insert(OccupancyGrid grid) {
  if (auto held = Find(grid.digest())) return held;
  auto shared = std::make_shared<const OccupancyGrid>(std::move(grid));
  Hold(shared);
  return shared;
}

std::optional<std::chrono::nanoseconds> TimeoutFromProto(const google::protobuf::Duration& timeout,
                                                         bool present, std::string_view path,
                                                         ViolationCollector& violations) {
  if (!present) return std::nullopt;
  const int64_t seconds = timeout.seconds();
  const int32_t nanos = timeout.nanos();
  if (nanos <= -1000000000 || nanos >= 1000000000 || (seconds > 0 && nanos < 0) ||
      (seconds < 0 && nanos > 0) || seconds > 315576000000 || seconds < -315576000000) {
    violations.Add(std::string(path),
                   absl::StrCat("is not a valid duration (seconds ", seconds, ", nanos ", nanos, ")"));
    return std::nullopt;
  }
  if (seconds < 0 || nanos < 0) {
    violations.Add(std::string(path), "must not be negative");
    return std::nullopt;
  }
  if (seconds == 0 && nanos == 0) return std::nullopt;
  // Beyond ~292 years nanoseconds overflow; such a budget is no budget.
  if (seconds > int64_t{9000000000}) return std::nullopt;
  return std::chrono::seconds(seconds) + std::chrono::nanoseconds(nanos);
}

absl::StatusOr<ComputeRelayTreeCall> FromProto(const relayplan::v1::ComputeRelayTreeRequest& request,
                                               MapResolver& maps, const RequestLimits& limits) {
  RELAYPLAN_RETURN_IF_ERROR(CheckLimit("goals", "max_goals", request.goals_size(), limits.max_goals));
  RELAYPLAN_RETURN_IF_ERROR(CheckMapLimits(request.map(), limits));

  ViolationCollector violations;
  ComputeRelayTreeCall call;
  const PendingMap pending = ResolveMap(request.map(), request.has_map(), maps, violations);
  ReadBaseStationAndGoals(request, call.request, violations);
  call.request.range_m =
      NonNegativeOrDefault(request.comm_range_m(), kDefaultCommRangeM, "comm_range_m", "metres", violations);
  ReadBudget(request, call, violations);
  RELAYPLAN_RETURN_IF_ERROR(violations.ToStatus());

  RELAYPLAN_ASSIGN_OR_RETURN(call.map, FinishMap(pending, request.map()));
  CheckBaseStation(call.request.base_station, *call.map.grid, violations);
  RELAYPLAN_RETURN_IF_ERROR(violations.ToStatus());
  return call;
}

absl::StatusOr<OrderClustersCall> FromProto(const relayplan::v1::OrderClustersRequest& request,
                                            MapResolver& maps, const RequestLimits& limits) {
  RELAYPLAN_RETURN_IF_ERROR(CheckTakenBackTreeLimits(request, limits));

  ViolationCollector violations;
  OrderClustersCall call;
  const PendingMap pending = ResolveMap(request.map(), request.has_map(), maps, violations);
  std::optional<RelayTree> tree = CheckTree(request.tree(), request.has_tree(), violations);
  ReadRobots(request, call.request, violations);
  if (auto strategy = CheckStrategy(request.strategy(), /*auto_allowed=*/false, violations)) {
    call.request.strategy = *strategy;
  }
  ReadBudget(request, call, violations);
  RELAYPLAN_RETURN_IF_ERROR(violations.ToStatus());

  RELAYPLAN_ASSIGN_OR_RETURN(call.map, FinishMap(pending, request.map()));
  call.request.tree = std::move(*tree);
  CheckTreeFitsGrid(call.request.tree, *call.map.grid, "tree", violations);
  RELAYPLAN_RETURN_IF_ERROR(violations.ToStatus());
  return call;
}

absl::StatusOr<AllocateCall> FromProto(const relayplan::v1::AllocateRequest& request, MapResolver& maps,
                                       const RequestLimits& limits) {
  RELAYPLAN_RETURN_IF_ERROR(CheckTakenBackTreeLimits(request, limits));

  ViolationCollector violations;
  AllocateCall call;
  const PendingMap pending = ResolveMap(request.map(), request.has_map(), maps, violations);
  std::optional<RelayTree> tree = CheckTree(request.tree(), request.has_tree(), violations);
  if (!request.has_order())
    violations.Add("order", "is required: the order OrderClusters returned for this tree");
  ReadRobots(request, call.request, violations);
  call.request.mission = MissionOptionsFromProto(request, violations);
  call.path_detail = PathDetailFromProto(request, violations);
  ReadBudget(request, call, violations);
  std::optional<ClusterOrder> order;
  if (request.has_order()) order = FromProto(request.order(), "order", violations);
  if (tree.has_value() && request.has_order())
    CheckOrderFitsTree(request.order(), *tree, "order", violations);
  RELAYPLAN_RETURN_IF_ERROR(violations.ToStatus());

  RELAYPLAN_ASSIGN_OR_RETURN(call.map, FinishMap(pending, request.map()));
  call.request.tree = std::move(*tree);
  call.request.order = *std::move(order);
  CheckTreeFitsGrid(call.request.tree, *call.map.grid, "tree", violations);
  RELAYPLAN_RETURN_IF_ERROR(violations.ToStatus());
  return call;
}

absl::StatusOr<PlanDeploymentCall> FromProto(const relayplan::v1::PlanDeploymentRequest& request,
                                             MapResolver& maps, const RequestLimits& limits) {
  RELAYPLAN_RETURN_IF_ERROR(CheckLimit("goals", "max_goals", request.goals_size(), limits.max_goals));
  RELAYPLAN_RETURN_IF_ERROR(CheckLimit("robots", "max_robots", request.robots_size(), limits.max_robots));
  RELAYPLAN_RETURN_IF_ERROR(CheckMapLimits(request.map(), limits));

  ViolationCollector violations;
  PlanDeploymentCall call;
  const PendingMap pending = ResolveMap(request.map(), request.has_map(), maps, violations);
  ReadBaseStationAndGoals(request, call.request, violations);
  ReadRobots(request, call.request, violations);
  call.request.strategy = CheckStrategy(request.strategy(), /*auto_allowed=*/true, violations);
  call.request.range_m =
      NonNegativeOrDefault(request.comm_range_m(), kDefaultCommRangeM, "comm_range_m", "metres", violations);
  call.request.mission = MissionOptionsFromProto(request, violations);
  call.request.auto_team_sizes = AutoTeamSizesFromProto(request, violations);
  call.path_detail = PathDetailFromProto(request, violations);
  ReadBudget(request, call, violations);
  CheckVda5050Options(request.vda5050(), violations);
  RELAYPLAN_RETURN_IF_ERROR(violations.ToStatus());

  RELAYPLAN_ASSIGN_OR_RETURN(call.map, FinishMap(pending, request.map()));
  CheckBaseStation(call.request.base_station, *call.map.grid, violations);
  RELAYPLAN_RETURN_IF_ERROR(violations.ToStatus());
  return call;
}

}  // namespace relayplan::api
