// The value types of the relay tree (paper Sect. 4, DESIGN.md "Relay tree"):
// what ComputeRelayTree returns and what the ordering and allocation stages
// take. Construction lives in relay_tree_builder.h, checking in
// relay_tree_validator.h.
//
// Conventions:
// - Positions are metres in the map frame (cell centres); every position also
//   carries its row-major cell index on the grid the tree was made for.
// - Cluster ids are their index in `RelayTree::clusters`. Cluster 0 is the
//   base-station cluster (goals linked directly to the BS) when any goal is; it
//   stands at the BS, has no chain and needs no relays. Every other cluster k
//   has an `x_mc` (the cell of maximum connectivity, picked in order k), a
//   chain of relay cells ordered BS -> x_mc (x_mc excluded), and needs
//   chain.size() + 1 relay robots.
#ifndef RELAYPLAN_CORE_RELAY_RELAY_TREE_H_
#define RELAYPLAN_CORE_RELAY_RELAY_TREE_H_

#include <cstdint>
#include <string>
#include <vector>

#include "core/common/geometry.h"
#include "core/grid/occupancy_grid.h"

namespace relayplan {

// A primary goal as the caller gave it.
struct Goal {
  std::string id;
  Point2 position;  // metres
};

// Why a goal is not part of the plan.
enum class UnservedReason : uint8_t {
  kOutsideMap = 1,     // the position is not inside the grid
  kBlockedCell = 2,    // the position's cell is blocked
  kUnreachable = 3,    // the cell is free but not connected to the BS
  kNotCoverable = 4,   // no free cell reachable from the BS is linked to it
  kTeamTooSmall = 5,   // its cluster needs more robots than can reach the BS
};

const char* UnservedReasonName(UnservedReason reason);

// A grid cell used as a position: index, cell and centre.
struct GridPosition {
  CellIndex index = 0;
  Cell cell;
  Point2 position;  // metres, the cell centre
  friend bool operator==(const GridPosition&, const GridPosition&) = default;
};

// The GridPosition of a cell of `grid`.
inline GridPosition GridPositionOf(const OccupancyGrid& grid, CellIndex index) {
  return GridPosition{index, grid.CellOf(index), grid.CellCentre(index)};
}

struct Cluster {
  int id = 0;
  bool at_base_station = false;   // cluster 0 when present
  GridPosition x_mc;              // the BS cell for the base-station cluster
  std::vector<GridPosition> chain;  // BS -> x_mc, x_mc excluded
  std::vector<int> goals;         // indices into RelayTree::goals, ascending
  // Robots that must stand as relays: chain.size() + 1, or 0 at the BS.
  int relays_required() const { return at_base_station ? 0 : static_cast<int>(chain.size()) + 1; }
};

struct UnservedGoal {
  int goal = 0;  // index into RelayTree::goals
  UnservedReason reason = UnservedReason::kNotCoverable;
};

struct RelayTree {
  std::string map_digest;  // of the grid it was made for
  BlockingRule blocking_rule = BlockingRule::kUnknownIsBlocked;
  Point2 base_station;     // metres, as requested
  GridPosition base_station_cell;
  double range_m = 0.0;    // d_gamma of the communication model
  std::vector<Goal> goals;  // as requested, in request order
  // Per goal: its cell (index -1 when outside the map).
  std::vector<CellIndex> goal_cells;
  std::vector<Cluster> clusters;
  std::vector<UnservedGoal> unserved;  // ascending by goal index
};

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_RELAY_RELAY_TREE_H_
