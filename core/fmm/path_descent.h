// Descent of a Fast Marching field to its source: the paths robots drive
// (DESIGN.md "Motion").
//
// Algorithm: discrete steepest descent over the 8 neighbours. From the start
// cell, step to the neighbour with the largest slope (T(c) − T(n)) / |c − n|
// among those with a strictly smaller value, where a diagonal step is allowed
// only when both cells beside it are passable (no corner cutting). Ties go to
// the first neighbour in the order W, E, S, N, SW, SE, NW, NE. The
// 4-neighbour upwind scheme gives every reached cell other than a source a
// 4-neighbour with a strictly smaller value, so the descent always moves,
// strictly decreases T, and ends at a source cell (T = 0) in at most
// (reached cells) steps.
//
// The result obeys DESIGN.md's path rule: consecutive points are cell centres
// (metres, map frame) of the same or 8-adjacent free cells, a diagonal step has
// both side cells free, and the last point is the source cell's centre.
//
// Complexity: O(path cells). Thread safety: pure given a FastMarcher not being
// marched concurrently.
#ifndef RELAYPLAN_CORE_FMM_PATH_DESCENT_H_
#define RELAYPLAN_CORE_FMM_PATH_DESCENT_H_

#include <vector>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "core/common/geometry.h"
#include "core/fmm/fast_marching.h"
#include "core/grid/occupancy_grid.h"

namespace relayplan {

struct GridPath {
  std::vector<CellIndex> cells;  // start first, the source last
  std::vector<Point2> points;    // the cells' centres, metres
  double length_m = 0.0;         // polyline length, metres
};

// Descends `field` from `start` to the field's source (see the file comment).
// Status codes:
// - InvalidArgument: `start` is outside the map, or the field was made for a
//   grid of another size;
// - FailedPrecondition: `start` is not frozen yet in a partial field (call
//   field.EnsureFrozen({start}) first);
// - NotFound: `start` is blocked or not connected to the source (its value is
//   +infinity);
// - Internal: the descent did not reach the source (a broken invariant).
[[nodiscard]] absl::StatusOr<GridPath> DescendPath(const OccupancyGrid& grid, const FastMarcher& field,
                                                   CellIndex start);

// Length of a polyline, metres (0 for fewer than two points).
[[nodiscard]] double PathLength(absl::Span<const Point2> points);

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_FMM_PATH_DESCENT_H_
