// Communication models: which pairs of grid cells can hold a radio link, and
// the coverage area of a cell (every free cell linked to it).
//
// A model answers for cell centres on one OccupancyGrid. Links are only
// between free, in-map cells; a model is symmetric (Linked(a, b) ==
// Linked(b, a)) and no two cells whose centres are farther apart than
// range_m() are linked. The default model is LineOfSightModel
// (line_of_sight_model.h, DESIGN.md "Line of sight"); others (e.g. a
// multi-wall path-loss model) implement the same interface.
//
// Units: range in metres; cells by row-major CellIndex (OccupancyGrid::Index).
//
// Thread safety: implementations are immutable after construction and every
// const member function is safe to call from several threads at once.
#ifndef RELAYPLAN_CORE_COMM_COMMUNICATION_MODEL_H_
#define RELAYPLAN_CORE_COMM_COMMUNICATION_MODEL_H_

#include <cstdint>
#include <string_view>
#include <vector>

#include "absl/status/status.h"
#include "absl/types/span.h"
#include "core/common/geometry.h"
#include "core/grid/occupancy_grid.h"

namespace relayplan {

// `length` cells starting at `first` and stepping along a grid row (+1) or,
// when `vertical`, along a column (+width): first, first + step, …
struct CellRun {
  CellIndex first = 0;
  int32_t length = 0;  // cells, >= 1
  bool vertical = false;

  friend bool operator==(const CellRun&, const CellRun&) = default;
};

// The index step of a run on `grid`: 1, or grid.width() when vertical.
inline CellIndex RunStep(const OccupancyGrid& grid, const CellRun& run) {
  return run.vertical ? grid.width() : 1;
}

class CommunicationModel {
 public:
  virtual ~CommunicationModel() = default;

  // A short stable name for logs and metrics, e.g. "line_of_sight".
  [[nodiscard]] virtual std::string_view name() const = 0;

  // The largest centre-to-centre distance of any link, metres.
  [[nodiscard]] virtual double range_m() const = 0;

  // True iff cells `a` and `b` of `grid` are linked. False when either index
  // is outside the grid or either cell is blocked. A free cell is linked to
  // itself.
  [[nodiscard]] virtual bool Linked(const OccupancyGrid& grid, CellIndex a, CellIndex b) const = 0;

  // Replaces `*out` with every cell b such that Linked(grid, centre, b): free
  // cells only, `centre` itself included when it is free, each once, in an
  // unspecified but deterministic order. Empty when `centre` is outside the
  // grid or blocked. `out` keeps its capacity, so callers that reuse one
  // vector do not allocate.
  virtual void LinkedCells(const OccupancyGrid& grid, CellIndex centre,
                           std::vector<CellIndex>* out) const = 0;

  // The same cells as LinkedCells, as disjoint runs (each linked cell in
  // exactly one run, every cell of a run linked), in an unspecified but
  // deterministic order. Replaces `*out`, keeping its capacity. The default
  // makes one run per LinkedCells cell; a model whose sweep meets cells in
  // rows or columns (LineOfSightModel) returns far fewer, longer runs, which
  // is what makes per-cell work over a coverage area cheap (and storable).
  virtual void LinkedRuns(const OccupancyGrid& grid, CellIndex centre, std::vector<CellRun>* out) const;

  // Linked() for two positions in metres (map frame), each snapped to the cell
  // that contains it; false when either is outside the map.
  [[nodiscard]] bool LinkedAt(const OccupancyGrid& grid, const Point2& a, const Point2& b) const;
};

// The coverage area of `goal` (DESIGN.md "Line of sight"): every cell linked
// to `goal` under `model` whose entry of `reachable` is non-zero (the relay
// stage passes the free cells 4-connected to the BS). Replaces `*out`, in the
// order LinkedCells gives. InvalidArgument when reachable.size() is not
// grid.cell_count(); an out-of-grid or blocked goal gives an empty area and OK.
[[nodiscard]] absl::Status CoverageArea(const CommunicationModel& model, const OccupancyGrid& grid,
                                        CellIndex goal, absl::Span<const uint8_t> reachable,
                                        std::vector<CellIndex>* out);

// A generic LinkedCells: calls model.Linked(grid, centre, b) for every cell b
// within range_m() of `centre` (O(range² / resolution²) calls, row-major
// order). For models without a faster sweep, and as a reference in tests.
void LinkedCellsByPairs(const CommunicationModel& model, const OccupancyGrid& grid, CellIndex centre,
                        std::vector<CellIndex>* out);

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_COMM_COMMUNICATION_MODEL_H_
