#include "server/planner_adapter.h"

#include "core/comm/line_of_sight_model.h"
#include "core/common/status_macros.h"
#include "core/fmm/field_cache.h"
#include "core/relay/relay_tree_builder.h"
#include "proto/status_details.h"

namespace relayplan::server {
namespace {

absl::Status StageNotBuilt(std::string_view rpc, std::string_view stage) {
  return ErrorWithInfo(absl::StatusCode::kUnimplemented,
                       std::string(rpc) + " is not available in this build: the " + std::string(stage) +
                           " stage of the planning core is not linked into the server yet",
                       error_reason::kNotImplemented, {{"stage", std::string(stage)}});
}

}  // namespace

Planner::Planner(PlannerOptions options)
    : options_(options), field_cache_(std::make_unique<FieldCache>(FieldCacheOptions{options.field_cache_bytes})) {}

Planner::~Planner() = default;

absl::StatusOr<RelayTree> Planner::ComputeRelayTree(const OccupancyGrid& grid, const RelayTreeInputs& inputs,
                                                    const StopCondition& stop) const {
  RELAYPLAN_ASSIGN_OR_RETURN(LineOfSightModel model, LineOfSightModel::Create(inputs.comm_range_m));
  return BuildRelayTree(grid, RelayTreeRequest{inputs.base_station, inputs.goals}, model, *field_cache_, stop);
}

absl::Status Planner::OrderClusters(const OccupancyGrid&, const RelayTree&, const std::vector<api::RobotStart>&,
                                    const StopCondition&) const {
  return StageNotBuilt("OrderClusters", "order");
}

absl::Status Planner::Allocate(const OccupancyGrid&, const RelayTree&, const std::vector<api::RobotStart>&,
                               const StopCondition&) const {
  return StageNotBuilt("Allocate", "allocate");
}

absl::Status Planner::PlanDeployment(const OccupancyGrid&, const RelayTreeInputs&,
                                     const std::vector<api::RobotStart>&, const StopCondition&) const {
  return StageNotBuilt("PlanDeployment", "planner");
}

FieldCacheStats Planner::field_cache_stats() const {
  const relayplan::FieldCacheStats stats = field_cache_->stats();
  return FieldCacheStats{stats.hits, stats.misses, stats.bytes};
}

}  // namespace relayplan::server
