// ValidateRelayTree: an independent check of a relay tree against its grid
// and communication model, written apart from the construction code (it uses
// only CommunicationModel::Linked and the grid's breadth-first search,
// ReachableFreeCells, where the builder reads FMM distances).
//
// It checks: the tree was made for this grid (digest, blocking rule) and
// model (range); the BS position snaps to the recorded BS cell, which is free;
// every GridPosition is consistent (index, cell, centre); cluster ids are
// their indices and only the first cluster may stand at the BS; every chain
// link (BS → first relay → … → last relay → x_mc, or BS → x_mc without
// relays) is linked; every relay position and x_mc is a free cell 4-connected
// to the BS; every goal is in exactly one cluster or listed unserved once;
// every served goal stands on a reachable free cell and is linked to its
// cluster's x_mc (to the BS in the base-station cluster); every unserved
// goal's reason is true (outside the map, blocked, unreachable, and for "not
// coverable" no reachable free cell within range is linked to it;
// "team too small" is accepted as the planner's decision).
//
// Returns OK, or FailedPrecondition naming the first violation, with the
// offending field of the tree attached as an InputField (core names, e.g.
// {"clusters", 3, "chain[1]"}; core/common/bad_input.h). Cost: one BFS
// over the grid plus O(range²) links per "not coverable" goal.
// Thread safety: pure function.
#ifndef RELAYPLAN_CORE_RELAY_RELAY_TREE_VALIDATOR_H_
#define RELAYPLAN_CORE_RELAY_RELAY_TREE_VALIDATOR_H_

#include "absl/status/status.h"
#include "core/comm/communication_model.h"
#include "core/grid/occupancy_grid.h"
#include "core/relay/relay_tree.h"

namespace relayplan {

[[nodiscard]] absl::Status ValidateRelayTree(const OccupancyGrid& grid, const RelayTree& tree,
                                             const CommunicationModel& model);

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_RELAY_RELAY_TREE_VALIDATOR_H_
