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
// "team too small" is accepted as the planner's decision). Chains are placed
// outward from the BS, each position the farthest linked one from the one
// before it, so the validator also checks what holds whatever the path: no
// position of BS, relays, x_mc is linked to one two or more places further
// on (a chain with a relay to spare is refused). ValidateChainPlacement
// checks the placement rule itself against the Voronoi paths.
//
// Returns OK, or FailedPrecondition naming the first violation, with the
// offending field of the tree attached as an InputField where known (core
// names, e.g. {"clusters", 3, "chain[1]"}; core/common/bad_input.h). Cost: one BFS
// over the grid plus O(range²) links per "not coverable" goal and O(n²)
// links per chain of n relays.
// Thread safety: pure functions (ValidateChainPlacement calls `voronoi_path`
// from the calling thread only).
#ifndef RELAYPLAN_CORE_RELAY_RELAY_TREE_VALIDATOR_H_
#define RELAYPLAN_CORE_RELAY_RELAY_TREE_VALIDATOR_H_

#include <functional>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/comm/communication_model.h"
#include "core/grid/occupancy_grid.h"
#include "core/relay/relay_tree.h"

namespace relayplan {

[[nodiscard]] absl::Status ValidateRelayTree(const OccupancyGrid& grid, const RelayTree& tree,
                                             const CommunicationModel& model);

// The Voronoi path from a cell to the BS, cells from `from` (first) to the BS
// cell (last); e.g. VoronoiPath() on the field cache.
using VoronoiPathFunction = std::function<absl::StatusOr<std::vector<CellIndex>>(CellIndex from)>;

// Checks DESIGN.md's chain rule on every cluster that needs relays, given its
// Voronoi path (`voronoi_path(x_mc)`): the path joins x_mc to the BS through
// 8-adjacent free cells; the relays lie on it in order BS -> x_mc; and, with
// the BS as the position before the first relay, each relay and x_mc is
// linked to the position before it while no path point farther toward x_mc
// than that relay is (so x_mc is linked to the last relay only). Does not
// repeat ValidateRelayTree's checks. Returns OK, FailedPrecondition naming the
// cluster and the first violation, or the status `voronoi_path` returns.
// Cost: O(path length) links per relay.
[[nodiscard]] absl::Status ValidateChainPlacement(const OccupancyGrid& grid, const RelayTree& tree,
                                                  const CommunicationModel& model,
                                                  const VoronoiPathFunction& voronoi_path);

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_RELAY_RELAY_TREE_VALIDATOR_H_
