// A provably valid lower bound on the mission time of any plan that serves
// the same goals with the same robots (DESIGN.md "Mission semantics" and
// "Lower bound"), built from straight-line distances (FMM distances
// overestimate diagonals, so a bound from them could exceed a valid plan's
// time). Any plan: not only plans on this relay tree, order or strategy.
//
//   LB = max( reach, serving, span )
//   reach   = max over served goals g of  d(g) / v + service_time_s
//   serving = ceil(C / M) · service_time_s
//   span    = (W / v + C · service_time_s) / M
//
// Counted: M, the robots whose start is 4-connected to the BS by free cells
// (the others take no part); the C distinct cells of the served goals (goals
// sharing a cell count once), each cell as its closed square; v =
// speed_mps. d(g): the straight-line distance from the nearest start of
// those M robots to the closed square of g's cell. W: the length of a
// minimum spanning tree of the graph whose vertices are a virtual root and
// the C cells, where the root–cell weight is the straight-line distance from
// the nearest start to the cell's square, and the cell–cell weight is the
// distance between the two closed squares. Not counted: relays (a valid plan
// may relay through any robot standing still, so no relay post is forced),
// FMM distances, obstacles.
//
// Proof. Let T be the mission time of a valid plan: every service ends by T,
// and a robot moves at most at speed v (a leg lasts at least its length / v).
// (reach) A served goal needs some robot standing in its cell for
// service_time_s; that robot travels at least d(g) from its start, so the
// service ends no earlier than d(g) / v + service_time_s.
// (serving) A robot stands in one cell at a time, so its services in
// different cells do not overlap; the C cells need C services of
// service_time_s among M robots, so some robot serves for at least
// ceil(C / M) · service_time_s.
// (span) Robot r stands still while it serves; with k_r the distinct cells it
// serves, its services cover at least k_r · service_time_s of [0, T], so it
// moves at most T − k_r · service_time_s and its path up to T is at most
// L_r = v (T − k_r · service_time_s) long. Every cell is served by some robot,
// so Σ_r k_r ≥ C and Σ_r L_r ≤ v (M T − C · service_time_s). List the cells
// robot r serves in the order it first stands in them, c_1 … c_k: its path
// runs from its start to a point of c_1's square, then to a point of c_2's
// square, …, so L_r is at least the weight of the chain root–c_1–c_2–…–c_k
// (root–c_1 at least d from the nearest start, c_i–c_{i+1} at least the
// distance between the squares). The union of these chains over all robots
// joins the root to every served cell: it is a connected spanning subgraph,
// whose weight is at least the minimum spanning tree's, W. (The virtual root
// stands for all starts joined at cost 0, so robots need not start at the
// BS; and the bound is free of Steiner points: the chains' vertices are the
// cells themselves.) Hence W ≤ v (M T − C · service_time_s), i.e. T ≥ span.
// Each of the three is a lower bound on T, so is their maximum.
//
// Complexity: O(C · M) for the root weights plus O(C²) for Prim's algorithm
// on the complete graph (10 000 goals: about 5·10⁷ cheap steps).
// Thread safety: pure functions.
#ifndef RELAYPLAN_CORE_MISSION_LOWER_BOUND_H_
#define RELAYPLAN_CORE_MISSION_LOWER_BOUND_H_

#include "absl/types/span.h"
#include "core/common/geometry.h"
#include "core/grid/occupancy_grid.h"
#include "core/mission/plan.h"
#include "core/relay/relay_tree.h"

namespace relayplan {

// The three terms above, seconds; bound_s() is LB.
struct LowerBoundTerms {
  double reach_s = 0.0;
  double serving_s = 0.0;
  double span_s = 0.0;
  double spanning_tree_m = 0.0;  // W, metres
  double bound_s() const;
};

// The terms for robots starting at `starts` (metres, only those that reach
// the BS) serving goals in `served_cells` (row-major indices on `grid`,
// repeats allowed). All zero when either is empty.
// Preconditions: every cell index is on `grid`; speed_mps > 0.
[[nodiscard]] LowerBoundTerms ComputeLowerBoundTerms(const OccupancyGrid& grid, absl::Span<const Point2> starts,
                                                     absl::Span<const CellIndex> served_cells,
                                                     const MissionOptions& options);

// The same for a plan: plan.robots (start positions, reaches_base_station)
// and plan.services (which goals are served, their cells from `tree`).
// Preconditions: `tree` and `plan` were made on `grid`; speed_mps > 0.
[[nodiscard]] LowerBoundTerms PlanLowerBoundTerms(const OccupancyGrid& grid, const RelayTree& tree, const Plan& plan,
                                                  const MissionOptions& options);

// LB of PlanLowerBoundTerms, seconds; 0 when nothing is served.
[[nodiscard]] double MissionLowerBound(const OccupancyGrid& grid, const RelayTree& tree, const Plan& plan,
                                       const MissionOptions& options);

// Straight-line distance (metres) from `point` to the closed square of `cell`.
[[nodiscard]] double DistanceToCell(const OccupancyGrid& grid, const Point2& point, CellIndex cell);

// Straight-line distance (metres) between the closed squares of two cells.
[[nodiscard]] double DistanceBetweenCells(const OccupancyGrid& grid, CellIndex a, CellIndex b);

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_MISSION_LOWER_BOUND_H_
