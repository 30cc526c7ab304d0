#include "server/request_validation.h"

#include <cmath>
#include <cstdint>
#include <string>
#include <utility>

#include "absl/container/flat_hash_set.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/common/status_macros.h"
#include "proto/api/grid_conversion.h"
#include "proto/api/order_conversion.h"
#include "proto/api/plan_conversion.h"
#include "proto/api/relay_tree_conversion.h"
#include "proto/api/strategy.h"
#include "proto/grid_digest.h"
#include "proto/status_details.h"
#include "server/call_budget.h"

namespace relayplan::server {
namespace {

using api::FieldPath;
using api::ViolationCollector;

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
  const int64_t cells = product > static_cast<uint64_t>(INT64_MAX) ? INT64_MAX : static_cast<int64_t>(product);
  return CheckLimit("map.grid", "max_cells", cells, limits.max_cells);
}

PendingMap ResolveMap(const relayplan::v1::MapRef& map, bool present, MapCache& cache, ViolationCollector& violations) {
  PendingMap pending;
  if (!present || map.map_case() == relayplan::v1::MapRef::MAP_NOT_SET) {
    violations.Add("map", "is required: a grid, or the digest of a grid sent before");
    return pending;
  }
  if (map.has_grid()) {
    const std::string digest = ComputeGridDigest(map.grid());
    if (auto cached = cache.Find(digest)) {
      pending.grid = std::move(cached);
      pending.cache_hit = true;
      return pending;
    }
    std::optional<OccupancyMessage> message = api::FromProto(map.grid(), "map.grid", violations);
    if (!message.has_value()) return pending;
    absl::StatusOr<OccupancyGrid> grid = OccupancyGrid::Create(std::move(*message));
    if (!grid.ok()) {
      violations.Add("map.grid", std::string(grid.status().message()));
      return pending;
    }
    pending.grid = cache.Insert(std::move(*grid));
    return pending;
  }
  if (!IsWellFormedDigest(map.digest())) {
    violations.Add("map.digest", "must be 64 lowercase hex digits (the SHA-256 grid digest)");
    return pending;
  }
  if (auto cached = cache.Find(map.digest())) {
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
    resolved.grid = std::make_shared<const OccupancyGrid>(pending.grid->WithBlockingRule(BlockingRule::kUnknownIsFree));
  } else {
    resolved.grid = pending.grid;
  }
  return resolved;
}

// A finite number >= 0; 0 becomes `fallback`.
double NonNegativeOrDefault(double value, double fallback, std::string_view path, std::string_view unit,
                            ViolationCollector& violations) {
  if (!std::isfinite(value) || value < 0.0) {
    violations.Add(std::string(path), absl::StrCat("must be a finite number of ", absl::string_view(unit.data(), unit.size()),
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
    violations.Add(std::string(path), absl::StrCat("must be ", fallback != 0.0 ? "0 (the default) or " : "",
                                                   "within [", minimum, ", ", maximum, "] ",
                                                   absl::string_view(unit.data(), unit.size()), ", got ", value));
    return fallback;
  }
  return value;
}

void CheckBaseStation(const Point2& base_station, const OccupancyGrid& grid, ViolationCollector& violations) {
  const std::optional<Cell> cell = grid.WorldToCell(base_station);
  if (!cell.has_value()) {
    violations.Add("base_station", absl::StrFormat("(%g, %g) m is outside the %d x %d map", base_station.x,
                                                   base_station.y, grid.width(), grid.height()));
    return;
  }
  if (grid.IsBlocked(cell->x, cell->y)) {
    violations.Add("base_station", absl::StrFormat("(%g, %g) m lies on the blocked cell (%d, %d)", base_station.x,
                                                   base_station.y, cell->x, cell->y));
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
      violations.Add("strategy",
                     "STRATEGY_AUTO needs the mission executor, so only PlanDeployment takes it; choose S1..S8 or "
                     "C1..C9");
    }
    return std::nullopt;
  }
  return api::FromProto(strategy);
}

std::optional<RelayTree> CheckTree(const relayplan::v1::RelayTree& tree, bool present, ViolationCollector& violations) {
  if (!present) {
    violations.Add("tree", "is required: the tree ComputeRelayTree returned");
    return std::nullopt;
  }
  return api::FromProto(tree, "tree", violations);
}

}  // namespace

absl::StatusOr<ComputeRelayTreeCall> ValidateRequest(const relayplan::v1::ComputeRelayTreeRequest& request,
                                                     const RequestLimits& limits, MapCache& cache) {
  RELAYPLAN_RETURN_IF_ERROR(CheckLimit("goals", "max_goals", request.goals_size(), limits.max_goals));
  RELAYPLAN_RETURN_IF_ERROR(CheckMapLimits(request.map(), limits));

  ViolationCollector violations;
  ComputeRelayTreeCall call;
  const PendingMap pending = ResolveMap(request.map(), request.has_map(), cache, violations);
  if (auto bs = api::FromProto(request.base_station(), request.has_base_station(), "base_station", violations)) {
    call.request.base_station = *bs;
  }
  if (request.goals_size() == 0) violations.Add("goals", "at least one goal is required");
  if (auto goals = api::FromProto(request.goals(), "goals", violations)) call.request.goals = std::move(*goals);
  call.request.range_m =
      NonNegativeOrDefault(request.comm_range_m(), kDefaultCommRangeM, "comm_range_m", "metres", violations);
  call.timeout = TimeoutFromProto(request.timeout(), request.has_timeout(), "timeout", violations);
  call.validate_only = request.validate_only();
  RELAYPLAN_RETURN_IF_ERROR(violations.ToStatus());

  RELAYPLAN_ASSIGN_OR_RETURN(call.map, FinishMap(pending, request.map()));
  CheckBaseStation(call.request.base_station, *call.map.grid, violations);
  RELAYPLAN_RETURN_IF_ERROR(violations.ToStatus());
  return call;
}

absl::StatusOr<OrderClustersCall> ValidateRequest(const relayplan::v1::OrderClustersRequest& request,
                                                  const RequestLimits& limits, MapCache& cache) {
  RELAYPLAN_RETURN_IF_ERROR(CheckLimit("robots", "max_robots", request.robots_size(), limits.max_robots));
  RELAYPLAN_RETURN_IF_ERROR(CheckLimit("tree.goals", "max_goals", request.tree().goals_size(), limits.max_goals));
  RELAYPLAN_RETURN_IF_ERROR(CheckMapLimits(request.map(), limits));

  ViolationCollector violations;
  OrderClustersCall call;
  const PendingMap pending = ResolveMap(request.map(), request.has_map(), cache, violations);
  std::optional<RelayTree> tree = CheckTree(request.tree(), request.has_tree(), violations);
  if (request.robots_size() == 0) violations.Add("robots", "at least one robot is required");
  if (auto robots = api::FromProto(request.robots(), "robots", violations)) call.request.robots = std::move(*robots);
  if (auto strategy = CheckStrategy(request.strategy(), /*auto_allowed=*/false, violations)) {
    call.request.strategy = *strategy;
  }
  call.timeout = TimeoutFromProto(request.timeout(), request.has_timeout(), "timeout", violations);
  call.validate_only = request.validate_only();
  RELAYPLAN_RETURN_IF_ERROR(violations.ToStatus());

  RELAYPLAN_ASSIGN_OR_RETURN(call.map, FinishMap(pending, request.map()));
  call.request.tree = std::move(*tree);
  api::CheckTreeFitsGrid(call.request.tree, *call.map.grid, "tree", violations);
  RELAYPLAN_RETURN_IF_ERROR(violations.ToStatus());
  return call;
}

absl::StatusOr<AllocateCall> ValidateRequest(const relayplan::v1::AllocateRequest& request,
                                             const RequestLimits& limits, MapCache& cache) {
  RELAYPLAN_RETURN_IF_ERROR(CheckLimit("robots", "max_robots", request.robots_size(), limits.max_robots));
  RELAYPLAN_RETURN_IF_ERROR(CheckLimit("tree.goals", "max_goals", request.tree().goals_size(), limits.max_goals));
  RELAYPLAN_RETURN_IF_ERROR(CheckMapLimits(request.map(), limits));

  ViolationCollector violations;
  AllocateCall call;
  const PendingMap pending = ResolveMap(request.map(), request.has_map(), cache, violations);
  std::optional<RelayTree> tree = CheckTree(request.tree(), request.has_tree(), violations);
  if (!request.has_order()) violations.Add("order", "is required: the order OrderClusters returned for this tree");
  if (request.robots_size() == 0) violations.Add("robots", "at least one robot is required");
  if (auto robots = api::FromProto(request.robots(), "robots", violations)) call.request.robots = std::move(*robots);
  call.request.mission.speed_mps = InRangeOrDefault(request.speed_mps(), kDefaultSpeedMps, kMinSpeedMps, kMaxSpeedMps,
                                            "speed_mps", "metres per second", violations);
  call.request.mission.service_time_s =
      InRangeOrDefault(request.service_time_s(), kDefaultServiceTimeS, 0.0, kMaxServiceTimeS, "service_time_s", "seconds",
                       violations);
  if (const std::optional<ExecutionMode> execution = api::FromProto(request.execution())) {
    call.request.mission.execution = *execution;
  } else {
    violations.Add("execution", "must be EXECUTION_MODE_PIPELINED, EXECUTION_MODE_PAPER or unspecified (PIPELINED)");
  }
  call.timeout = TimeoutFromProto(request.timeout(), request.has_timeout(), "timeout", violations);
  call.validate_only = request.validate_only();
  std::optional<ClusterOrder> order;
  if (request.has_order()) order = api::FromProto(request.order(), "order", violations);
  if (tree.has_value() && request.has_order()) api::CheckOrderFitsTree(request.order(), *tree, "order", violations);
  RELAYPLAN_RETURN_IF_ERROR(violations.ToStatus());

  RELAYPLAN_ASSIGN_OR_RETURN(call.map, FinishMap(pending, request.map()));
  call.request.tree = std::move(*tree);
  call.request.order = *std::move(order);
  api::CheckTreeFitsGrid(call.request.tree, *call.map.grid, "tree", violations);
  RELAYPLAN_RETURN_IF_ERROR(violations.ToStatus());
  return call;
}

absl::StatusOr<PlanDeploymentCall> ValidateRequest(const relayplan::v1::PlanDeploymentRequest& request,
                                                   const RequestLimits& limits, MapCache& cache) {
  RELAYPLAN_RETURN_IF_ERROR(CheckLimit("goals", "max_goals", request.goals_size(), limits.max_goals));
  RELAYPLAN_RETURN_IF_ERROR(CheckLimit("robots", "max_robots", request.robots_size(), limits.max_robots));
  RELAYPLAN_RETURN_IF_ERROR(CheckMapLimits(request.map(), limits));

  ViolationCollector violations;
  PlanDeploymentCall call;
  const PendingMap pending = ResolveMap(request.map(), request.has_map(), cache, violations);
  if (auto bs = api::FromProto(request.base_station(), request.has_base_station(), "base_station", violations)) {
    call.request.base_station = *bs;
  }
  if (request.goals_size() == 0) violations.Add("goals", "at least one goal is required");
  if (auto goals = api::FromProto(request.goals(), "goals", violations)) call.request.goals = std::move(*goals);
  if (request.robots_size() == 0) violations.Add("robots", "at least one robot is required");
  if (auto robots = api::FromProto(request.robots(), "robots", violations)) call.request.robots = std::move(*robots);
  call.request.strategy = CheckStrategy(request.strategy(), /*auto_allowed=*/true, violations);
  call.request.range_m =
      NonNegativeOrDefault(request.comm_range_m(), kDefaultCommRangeM, "comm_range_m", "metres", violations);
  call.request.mission.speed_mps = InRangeOrDefault(request.speed_mps(), kDefaultSpeedMps, kMinSpeedMps, kMaxSpeedMps,
                                            "speed_mps", "metres per second", violations);
  call.request.mission.service_time_s =
      InRangeOrDefault(request.service_time_s(), kDefaultServiceTimeS, 0.0, kMaxServiceTimeS, "service_time_s", "seconds",
                       violations);
  if (const std::optional<ExecutionMode> execution = api::FromProto(request.execution())) {
    call.request.mission.execution = *execution;
  } else {
    violations.Add("execution", "must be EXECUTION_MODE_PIPELINED, EXECUTION_MODE_PAPER or unspecified (PIPELINED)");
  }
  call.timeout = TimeoutFromProto(request.timeout(), request.has_timeout(), "timeout", violations);
  call.validate_only = request.validate_only();
  RELAYPLAN_RETURN_IF_ERROR(violations.ToStatus());

  RELAYPLAN_ASSIGN_OR_RETURN(call.map, FinishMap(pending, request.map()));
  CheckBaseStation(call.request.base_station, *call.map.grid, violations);
  RELAYPLAN_RETURN_IF_ERROR(violations.ToStatus());
  return call;
}

}  // namespace relayplan::server
