// The obstacle-distance field and the Fast-Marching-Square speed.
//
// ObstacleDistance is an EXACT Euclidean distance transform (Felzenszwalb &
// Huttenlocher, "Distance Transforms of Sampled Functions", 2012): for every
// cell, the Euclidean distance in METRES from its centre to the centre of the
// nearest blocked cell. The outside of the map counts as blocked: the map is
// treated as surrounded by a ring of blocked cells (x = -1, x = width,
// y = -1, y = height), so a free cell on the border is one cell (resolution
// metres) from an obstacle. Blocked cells have distance 0; every free cell has
// at least `resolution`. Separable: a vertical pass, then a lower envelope of
// parabolas per row; O(width * height) time, exact up to float32 rounding of
// the final sqrt(integer) * resolution. The vertical pass works in the
// output buffer (cell counts are exact in float up to 2^24 rows), so the
// only width * height allocation is the result.
//
// The Fast-Marching-Square speed (Garrido et al.; DESIGN.md "Relay tree": the
// Voronoi path is the descent of the field computed with F = distance to
// obstacles) is F = obstacle distance in metres, optionally saturated:
// F = min(distance, saturate_at_m). Blocked cells have F = 0.
//
// Thread safety: pure functions.
#ifndef RELAYPLAN_CORE_FMM_OBSTACLE_DISTANCE_H_
#define RELAYPLAN_CORE_FMM_OBSTACLE_DISTANCE_H_

#include <limits>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "core/grid/occupancy_grid.h"

namespace relayplan {

// Row-major width*height distances in metres (see the file comment).
[[nodiscard]] std::vector<float> ObstacleDistance(const OccupancyGrid& grid);

// F = min(obstacle_distance_m, saturate_at_m) per cell (metres), 0 where the
// distance is 0. InvalidArgument when saturate_at_m is NaN or <= 0, or a
// distance is negative or NaN. O(cells).
[[nodiscard]] absl::StatusOr<std::vector<float>> ClearanceSpeed(
    absl::Span<const float> obstacle_distance_m,
    double saturate_at_m = std::numeric_limits<double>::infinity());

// The same from the grid (computes ObstacleDistance first).
[[nodiscard]] absl::StatusOr<std::vector<float>> ClearanceSpeed(
    const OccupancyGrid& grid, double saturate_at_m = std::numeric_limits<double>::infinity());

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_FMM_OBSTACLE_DISTANCE_H_
