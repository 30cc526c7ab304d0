// A provably valid lower bound on the mission time of any plan that serves
// the same goals with the same robots (DESIGN.md "Mission semantics"), built
// from straight-line distances (FMM distances overestimate diagonals, so a
// bound from them could exceed a valid plan's time).
//
//   LB = max( max over served goals g of  d(g) / v + service_time_s,
//             ceil(C / M) · service_time_s )
//
// d(g): the straight-line distance from the nearest start position of a
// robot that reaches the BS to the closed square of g's cell; M: the robots
// that reach the BS; C: the distinct cells of the served goals.
//
// Proof. (1) A served goal needs some robot standing in its cell for
// service_time_s; robots move at most at speed v along paths no shorter than
// the straight segment from where they start, so that robot cannot be in the
// cell before d(g) / v, and the service ends no earlier than d(g) / v +
// service_time_s. (2) A robot stands in one cell at a time, so its services in
// different cells do not overlap; the C cells need C services of
// service_time_s shared among M robots, so some robot spends at least
// ceil(C / M) · service_time_s serving. Mission time is the end of the last
// service, at least either quantity.
#ifndef RELAYPLAN_CORE_MISSION_LOWER_BOUND_H_
#define RELAYPLAN_CORE_MISSION_LOWER_BOUND_H_

#include "core/grid/occupancy_grid.h"
#include "core/mission/plan.h"
#include "core/relay/relay_tree.h"

namespace relayplan {

// Seconds. Uses plan.robots (start positions, reaches_base_station) and
// plan.services (which goals are served); 0 when nothing is served.
// Preconditions: `tree` and `plan` were made on `grid`; speed_mps > 0.
[[nodiscard]] double MissionLowerBound(const OccupancyGrid& grid, const RelayTree& tree, const Plan& plan,
                                       const MissionOptions& options);

// Straight-line distance (metres) from `point` to the closed square of `cell`.
[[nodiscard]] double DistanceToCell(const OccupancyGrid& grid, const Point2& point, CellIndex cell);

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_MISSION_LOWER_BOUND_H_
