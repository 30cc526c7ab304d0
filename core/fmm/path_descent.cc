#include "core/fmm/path_descent.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"

namespace relayplan {

namespace {

// Fills the centres and the length of a path's cells.
void FinishPath(const OccupancyGrid& grid, GridPath& path) {
  path.points.reserve(path.cells.size());
  for (const CellIndex i : path.cells) path.points.push_back(grid.CellCentre(i));
  path.length_m = PathLength(path.points);
}

}  // namespace

double PathLength(absl::Span<const Point2> points) {
  double length = 0.0;
  for (size_t i = 1; i < points.size(); ++i) length += Distance(points[i - 1], points[i]);
  return length;
}

absl::StatusOr<GridPath> DescendPath(const OccupancyGrid& grid, const FastMarcher& field, CellIndex start) {
  const SpeedGrid& domain = field.domain();
  if (domain.width() != grid.width() || domain.height() != grid.height()) {
    return absl::InvalidArgumentError(absl::StrCat("the field is ", domain.width(), " x ", domain.height(),
                                                   ", the map ", grid.width(), " x ", grid.height()));
  }
  if (start < 0 || start >= grid.cell_count()) {
    return absl::InvalidArgumentError(
        absl::StrCat("start cell index ", start, " is outside the ", grid.width(), " x ", grid.height(), " map"));
  }
  const Cell start_cell = grid.CellOf(start);
  if (!field.IsFrozen(start)) {
    return absl::FailedPreconditionError(absl::StrCat("start cell (", start_cell.x, ", ", start_cell.y,
                                                      ") is not frozen yet in the partial field"));
  }
  float value = field.Value(start);
  if (!(value < kInfiniteDistance)) {
    return absl::NotFoundError(absl::StrCat("start cell (", start_cell.x, ", ", start_cell.y,
                                            ") is blocked or not connected to the field's source"));
  }

  const auto passable = [&](int x, int y) { return grid.InBounds(x, y) && domain.IsPassable(grid.Index(x, y)); };
  using descent_internal::kSteps;
  using descent_internal::Step;

  GridPath path;
  Cell c = start_cell;
  path.cells.push_back(start);
  const int64_t max_steps = int64_t{grid.cell_count()} + 1;
  while (value > 0.0f) {
    if (static_cast<int64_t>(path.cells.size()) > max_steps) {
      return absl::InternalError("the descent did not reach the source");
    }
    float best_slope = 0.0f;
    Cell best = c;
    float best_value = value;
    for (const Step& s : kSteps) {
      const int nx = c.x + s.dx;
      const int ny = c.y + s.dy;
      if (!passable(nx, ny)) continue;
      if (s.dx != 0 && s.dy != 0 && (!passable(c.x + s.dx, c.y) || !passable(c.x, c.y + s.dy))) continue;
      const float v = field.Value(grid.Index(nx, ny));
      if (!(v < value)) continue;
      const float slope = (value - v) / s.length;
      if (slope > best_slope) {
        best_slope = slope;
        best = Cell{nx, ny};
        best_value = v;
      }
    }
    if (best == c) return absl::InternalError("the descent found no lower neighbour before the source");
    c = best;
    value = best_value;
    path.cells.push_back(grid.Index(c));
  }
  FinishPath(grid, path);
  return path;
}

absl::StatusOr<GridPath> DescentMap::DescendFrom(const OccupancyGrid& grid, CellIndex start) const {
  using namespace descent_internal;
  if (grid.width() != width_ || grid.height() != height_) {
    return absl::InvalidArgumentError(
        absl::StrCat("the descent map is ", width_, " x ", height_, ", the map ", grid.width(), " x ", grid.height()));
  }
  if (start < 0 || start >= grid.cell_count()) {
    return absl::InvalidArgumentError(
        absl::StrCat("start cell index ", start, " is outside the ", grid.width(), " x ", grid.height(), " map"));
  }
  uint8_t code = Code(start);
  Cell c = grid.CellOf(start);
  if (code == kUncoveredCode) {
    return absl::NotFoundError(absl::StrCat("start cell (", c.x, ", ", c.y,
                                            ") is blocked, not connected to the source or not covered"));
  }
  GridPath path;
  path.cells.push_back(start);
  const int64_t max_steps = int64_t{grid.cell_count()} + 1;
  while (code != kSourceCode) {
    if (code > 8 || static_cast<int64_t>(path.cells.size()) > max_steps) {
      return absl::InternalError("the descent map's steps do not reach the source");
    }
    const Step& step = kSteps[code - 1];
    c = Cell{c.x + step.dx, c.y + step.dy};
    const CellIndex next = grid.Index(c);
    path.cells.push_back(next);
    code = Code(next);
  }
  FinishPath(grid, path);
  return path;
}

int64_t DescentTree::bytes() const {
  return static_cast<int64_t>(starts_.capacity() * sizeof(CellIndex) + locations_.capacity() * sizeof(Location) +
                              segments_.capacity() * sizeof(Segment) + codes_.capacity());
}

absl::StatusOr<GridPath> DescentTree::DescendFrom(const OccupancyGrid& grid, CellIndex start) const {
  using namespace descent_internal;
  if (grid.width() != width_ || grid.height() != height_) {
    return absl::InvalidArgumentError(
        absl::StrCat("the descent tree is ", width_, " x ", height_, ", the map ", grid.width(), " x ", grid.height()));
  }
  if (start < 0 || start >= grid.cell_count()) {
    return absl::InvalidArgumentError(
        absl::StrCat("start cell index ", start, " is outside the ", grid.width(), " x ", grid.height(), " map"));
  }
  const auto it = std::lower_bound(starts_.begin(), starts_.end(), start);
  const Cell start_cell = grid.CellOf(start);
  if (it == starts_.end() || *it != start || locations_[static_cast<size_t>(it - starts_.begin())].segment < 0) {
    return absl::NotFoundError(absl::StrCat("start cell (", start_cell.x, ", ", start_cell.y,
                                            ") is not a start of the tree, or blocked or not connected to the source"));
  }
  Location at = locations_[static_cast<size_t>(it - starts_.begin())];
  GridPath path;
  path.cells.push_back(start);
  Cell c = start_cell;
  const int64_t max_steps = int64_t{grid.cell_count()} + 1;
  while (true) {
    const Segment& segment = segments_[static_cast<size_t>(at.segment)];
    for (int64_t k = at.offset; k < segment.steps; ++k) {
      const uint8_t code = Code(segment.first_code + k);
      if (code == kSourceCode || code > 8) return absl::InternalError("the descent tree's steps are broken");
      const Step& step = kSteps[code - 1];
      c = Cell{c.x + step.dx, c.y + step.dy};
      path.cells.push_back(grid.Index(c));
    }
    if (segment.next_segment < 0) break;
    if (static_cast<int64_t>(path.cells.size()) > max_steps) {
      return absl::InternalError("the descent tree's steps do not reach the source");
    }
    at = Location{segment.next_segment, segment.next_offset};
  }
  FinishPath(grid, path);
  return path;
}

}  // namespace relayplan
