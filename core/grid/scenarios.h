// The generated maps every test, benchmark and demo shares (DESIGN.md "The
// default scenario"), and the random goal generator.
//
// - The default map: an embedded, deterministic office map of the paper's
//   size, 229 x 328 cells at 0.2 m (45.8 x 65.6 m), rooms of 4–10 m along two or three corridors
//   2–3 m wide, doors 1–1.6 m, walls 0.2–0.4 m, a few furniture blocks,
//   10–15 % blocked, every free cell 4-connected to every other. Origin (0, 0, 0).
//   Two named base stations: "centre" (in the central corridor) and "extreme"
//   (at one end).
// - The large scenario: 2000 x 2000 cells at 0.05 m with 20 % random
//   rectangular obstacles (seed 1); BS at the free cell nearest the centre.
//
// Thread safety: all functions are pure; DefaultMap() builds once and is safe
// to call from several threads.
#ifndef RELAYPLAN_CORE_GRID_SCENARIOS_H_
#define RELAYPLAN_CORE_GRID_SCENARIOS_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/common/geometry.h"
#include "core/grid/occupancy_grid.h"

namespace relayplan {

inline constexpr int kDefaultMapWidth = 229;
inline constexpr int kDefaultMapHeight = 328;
inline constexpr double kDefaultMapResolution = 0.2;

// The embedded default map (built on first use, then shared).
const OccupancyGrid& DefaultMap();

// A named BS of the default map ("centre" or "extreme"), metres, at a free
// cell centre. InvalidArgument for any other name.
[[nodiscard]] absl::StatusOr<Point2> DefaultBaseStation(const std::string& name);

// The large scenario's grid for `seed` (DESIGN.md uses seed 1).
[[nodiscard]] OccupancyGrid MakeLargeScenarioGrid(uint32_t seed = 1);
// The free cell centre nearest the grid's centre (ties: smaller cell index).
[[nodiscard]] Point2 NearestFreeToCentre(const OccupancyGrid& grid);
// The same within the largest 4-connected free component (ties between
// components of equal size: the one holding the smaller cell index). SLAM
// maps can have a small pocket at their centre (uos_avz does), which would
// put every goal in BS range. The grid centre cell when no cell is free.
// O(cells).
[[nodiscard]] Point2 NearestFreeToCentreOfLargestComponent(const OccupancyGrid& grid);

// The free cells 4-connected to `from` (row-major indices, ascending).
// Empty when `from` is outside the map or blocked.
[[nodiscard]] std::vector<CellIndex> ReachableFreeCells(const OccupancyGrid& grid, const Point2& from);

// `count` goal positions (cell centres, metres) drawn uniformly with
// replacement over the free cells reachable from `base_station`, with a
// deterministic generator (std::mt19937_64 seeded with `seed`). Empty when no
// cell is reachable.
[[nodiscard]] std::vector<Point2> RandomReachableGoals(const OccupancyGrid& grid, const Point2& base_station,
                                                       int count, uint64_t seed);

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_GRID_SCENARIOS_H_
