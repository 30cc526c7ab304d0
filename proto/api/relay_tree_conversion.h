// FromProto/ToProto between relayplan.v1.RelayTree and core's RelayTree
// (core/relay/relay_tree.h), and the check that a tree taken back from a
// client fits the request's map (DESIGN.md "Service": results carry the
// digest, the BS and the range so that the server checks them).
//
// Thread safety: free functions on values.
#ifndef RELAYPLAN_PROTO_API_RELAY_TREE_CONVERSION_H_
#define RELAYPLAN_PROTO_API_RELAY_TREE_CONVERSION_H_

#include <optional>
#include <string_view>

#include "absl/status/statusor.h"
#include "core/grid/occupancy_grid.h"
#include "core/relay/relay_tree.h"
#include "proto/api/field_violations.h"
#include "relayplan/v1/relay_tree.pb.h"

namespace relayplan::api {

[[nodiscard]] relayplan::v1::UnservedReason ToProto(UnservedReason reason);
// nullopt for UNSERVED_REASON_UNSPECIFIED and unknown values.
[[nodiscard]] std::optional<UnservedReason> FromProto(relayplan::v1::UnservedReason reason);

[[nodiscard]] relayplan::v1::GridPosition ToProto(const GridPosition& position);
[[nodiscard]] GridPosition FromProto(const relayplan::v1::GridPosition& position);

// The wire tree; fills the output-only fields (relays_required, goal_id).
[[nodiscard]] relayplan::v1::RelayTree ToProto(const RelayTree& tree);

// The structure of a tree taken back: map_digest well formed, base_station
// finite, comm_range_m finite and > 0, goals valid (as for requests),
// goal_cell_indices one per goal (>= -1), cluster k with id k, only cluster 0
// at the BS, goal indices in range and ascending, every goal in exactly one
// cluster or listed unserved (with a reason), unserved ascending. Output-only
// fields are ignored. Whether it fits a grid is CheckTreeFitsGrid's job.
[[nodiscard]] std::optional<RelayTree> FromProto(const relayplan::v1::RelayTree& tree, std::string_view path,
                                                 ViolationCollector& violations);
[[nodiscard]] absl::StatusOr<RelayTree> FromProto(const relayplan::v1::RelayTree& tree);

// Violations when `tree` was not made for `grid` (its digest and blocking
// rule) or names cells outside it, or cell indices that do not match their
// cells.
void CheckTreeFitsGrid(const RelayTree& tree, const OccupancyGrid& grid, std::string_view path,
                       ViolationCollector& violations);

}  // namespace relayplan::api

#endif  // RELAYPLAN_PROTO_API_RELAY_TREE_CONVERSION_H_
