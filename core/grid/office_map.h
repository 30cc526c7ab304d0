// The generator behind DefaultMap() (scenarios.h), exposed so that tests and
// benchmarks can rebuild it and see its named base-station cells.
//
// Layout of the 229 x 328 map (x = column, y = row, 0.2 m cells): a 2-cell
// outer wall; two vertical corridors A (left) and B (right), 14 cells
// (2.8 m) wide, running the full height; one horizontal central corridor C,
// 14 cells wide, across the full width through the map centre. Four bands of
// rooms (outside A, between A and the spine wall, between the spine wall and
// B, outside B) are cut above and below C into rooms of 20–50 cells (4–10 m)
// by partition walls 1–2 cells thick; every room has a door of 5–8 cells
// (1–1.6 m) onto its corridor, rooms next to C also one onto C, and some
// rooms a door to their neighbour. Rooms hold 2–4 furniture blocks of 3–10 x 3–6
// cells kept 3 cells clear of the walls. Finally every free cell not
// 4-connected to the centre base station is filled, so all free cells are
// mutually reachable. Everything comes from std::mt19937_64 with a fixed seed
// and an exact integer mapping of its output, so the map (and its digest) is
// the same on every platform.
#ifndef RELAYPLAN_CORE_GRID_OFFICE_MAP_H_
#define RELAYPLAN_CORE_GRID_OFFICE_MAP_H_

#include "core/common/geometry.h"
#include "core/grid/occupancy_grid.h"

namespace relayplan {

struct OfficeMap {
  OccupancyMessage message;  // values 0 and 100 only, origin (0, 0, 0)
  Cell centre_base_station;  // in corridor C, next to the map centre
  Cell extreme_base_station; // at the bottom end of corridor A
};

// Builds the default office map (deterministic; well under a millisecond).
[[nodiscard]] OfficeMap GenerateOfficeMap();

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_GRID_OFFICE_MAP_H_
