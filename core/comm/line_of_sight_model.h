// LineOfSightModel: the default communication model (DESIGN.md "Line of
// sight").
//
// Model. Cells a and b are linked iff
//   1. both are inside the grid and free;
//   2. the Euclidean distance between their centres is at most range_m; and
//   3. the closed straight segment between the two centres touches no blocked
//      cell, where "touches" means it meets the cell's CLOSED square. A segment
//      through the corner point of a blocked cell is blocked; so is one running
//      along a blocked cell's edge. For example the diagonal from (0, 0) to
//      (1, 1) passes through the corner the four cells share, so it is blocked
//      when (1, 0) or (0, 1) is.
// A free cell is linked to itself. The rule is symmetric by construction.
//
// Range policy. With cell deltas (dx, dy) and R = range_m / resolution (cells),
// the pair is in range iff dx² + dy² <= floor((R · (1 + 1e-9))²), integers
// compared exactly. The 1e-9 relative slack (nanometres at any sensible range)
// only absorbs the rounding of range_m / resolution: 10 m at 0.2 m is exactly
// 50 cells, so a cell 50 cells away in a straight line IS linked and one at
// sqrt(50² + 1) cells is not.
//
// Exactness. Everything after the range threshold is integer arithmetic on
// doubled coordinates (cell centres at odd coordinates, cell edges at even
// ones), so there is no rounding anywhere: Linked and LinkedCells agree
// exactly, and the unit tests check both against an independent brute-force
// segment-versus-closed-square test on random grids.
//
// Complexity, with r = range in cells:
//   - Linked: O(max(|dx|, |dy|)), a column walk over the cells the segment
//     touches (at most three per column).
//   - LinkedCells: an exact shadow-casting sweep, octant by octant, keeping the
//     still-visible directions as intervals of rational slopes; it reads only
//     the visible cells and the blocked cells bounding them, O(visible cells +
//     r · visible intervals) time, no allocation beyond two small interval
//     vectors (and `out`'s growth). Blocked cells are looked for eight at a
//     time along the mask's rows (the four octants whose columns run along
//     grid rows; the other four step by the width). About 10 µs (CPU) at
//     r = 50 on the default map, against about 0.3-0.6 ms for one Linked()
//     call per candidate cell.
//
// Thread safety: immutable; all const members are safe from several threads.
#ifndef RELAYPLAN_CORE_COMM_LINE_OF_SIGHT_MODEL_H_
#define RELAYPLAN_CORE_COMM_LINE_OF_SIGHT_MODEL_H_

#include <cstdint>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "core/comm/communication_model.h"
#include "core/grid/occupancy_grid.h"

namespace relayplan {

class LineOfSightModel final : public CommunicationModel {
 public:
  // InvalidArgument ("range_m ...") when range_m is not finite or negative.
  // A range of 0 links each free cell to itself only.
  [[nodiscard]] static absl::StatusOr<LineOfSightModel> Create(double range_m);

  [[nodiscard]] std::string_view name() const override { return "line_of_sight"; }
  [[nodiscard]] double range_m() const override { return range_m_; }

  [[nodiscard]] bool Linked(const OccupancyGrid& grid, CellIndex a, CellIndex b) const override;
  void LinkedCells(const OccupancyGrid& grid, CellIndex centre, std::vector<CellIndex>* out) const override;
  // The same sweep; each stretch of consecutive visible cells of one octant
  // column is one run (horizontal in four octants, vertical in the other
  // four): about 7 cells per run for a 10 m area on the default map, 32 on
  // the large scenario.
  void LinkedRuns(const OccupancyGrid& grid, CellIndex centre, std::vector<CellRun>* out) const override;

  // The range threshold on grid cells of `resolution_m` (see "Range policy"):
  // the largest squared cell distance dx² + dy² that is in range. At most
  // kMaxRangeCells².
  [[nodiscard]] int64_t MaxSquaredCellDistance(double resolution_m) const;

  // Ranges longer than this many cells are treated as this many (far more
  // than any grid's diagonal: OccupancyGrid holds at most 2^28 cells).
  static constexpr int64_t kMaxRangeCells = int64_t{1} << 29;

 private:
  explicit LineOfSightModel(double range_m) : range_m_(range_m) {}

  double range_m_;
};

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_COMM_LINE_OF_SIGHT_MODEL_H_
