#include "core/comm/communication_model.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "absl/strings/str_cat.h"

namespace relayplan {

bool CommunicationModel::LinkedAt(const OccupancyGrid& grid, const Point2& a, const Point2& b) const {
  const std::optional<Cell> cell_a = grid.WorldToCell(a);
  const std::optional<Cell> cell_b = grid.WorldToCell(b);
  if (!cell_a.has_value() || !cell_b.has_value()) return false;
  return Linked(grid, grid.Index(*cell_a), grid.Index(*cell_b));
}

absl::Status CoverageArea(const CommunicationModel& model, const OccupancyGrid& grid, CellIndex goal,
                          absl::Span<const uint8_t> reachable, std::vector<CellIndex>* out) {
  if (reachable.size() != static_cast<size_t>(grid.cell_count())) {
    out->clear();
    return absl::InvalidArgumentError(absl::StrCat("reachable mask has ", reachable.size(),
                                                   " entries, the grid has ", grid.cell_count(), " cells"));
  }
  model.LinkedCells(grid, goal, out);
  out->erase(std::remove_if(out->begin(), out->end(), [&](CellIndex cell) { return reachable[cell] == 0; }),
             out->end());
  return absl::OkStatus();
}

void CommunicationModel::LinkedRuns(const OccupancyGrid& grid, CellIndex centre, std::vector<CellRun>* out) const {
  std::vector<CellIndex> cells;
  LinkedCells(grid, centre, &cells);
  out->clear();
  out->reserve(cells.size());
  for (const CellIndex cell : cells) out->push_back(CellRun{cell, 1, false});
}

void LinkedCellsByPairs(const CommunicationModel& model, const OccupancyGrid& grid, CellIndex centre,
                        std::vector<CellIndex>* out) {
  out->clear();
  if (centre < 0 || centre >= grid.cell_count() || grid.IsBlocked(centre)) return;
  const Cell c = grid.CellOf(centre);
  const double cells = model.range_m() / grid.resolution();
  // One cell of margin on top of the range: Linked() decides the boundary.
  const int reach =
      static_cast<int>(std::min<double>(std::ceil(cells) + 1.0, std::max(grid.width(), grid.height())));
  const int x0 = std::max(0, c.x - reach);
  const int x1 = std::min(grid.width() - 1, c.x + reach);
  const int y0 = std::max(0, c.y - reach);
  const int y1 = std::min(grid.height() - 1, c.y + reach);
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const CellIndex b = grid.Index(x, y);
      if (model.Linked(grid, centre, b)) out->push_back(b);
    }
  }
}

}  // namespace relayplan
