#include "core/mission/lower_bound.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <vector>

namespace relayplan {
namespace {

// Squared gap, in cells, between the closed squares of cells at x (or y)
// coordinates a and b along one axis.
int64_t SquaredGap(int a, int b) {
  const int64_t gap = std::max<int64_t>(std::abs(int64_t{a} - b) - 1, 0);
  return gap * gap;
}

}  // namespace

double LowerBoundTerms::bound_s() const { return std::max({reach_s, serving_s, span_s}); }

namespace {

// A point in the grid's frame (metres from the origin along the cell axes).
struct GridFramePoint {
  double x;
  double y;
};

GridFramePoint InGridFrame(const OccupancyGrid& grid, const Point2& point) {
  const double yaw = grid.origin().yaw;
  const double dx = point.x - grid.origin().x;
  const double dy = point.y - grid.origin().y;
  return {std::cos(yaw) * dx + std::sin(yaw) * dy, -std::sin(yaw) * dx + std::cos(yaw) * dy};
}

double DistanceToCellInGridFrame(const OccupancyGrid& grid, const GridFramePoint& g, const Cell& c) {
  const double r = grid.resolution();
  const double ex = std::max({c.x * r - g.x, 0.0, g.x - (c.x + 1) * r});
  const double ey = std::max({c.y * r - g.y, 0.0, g.y - (c.y + 1) * r});
  return std::hypot(ex, ey);
}

}  // namespace

double DistanceToCell(const OccupancyGrid& grid, const Point2& point, CellIndex cell) {
  return DistanceToCellInGridFrame(grid, InGridFrame(grid, point), grid.CellOf(cell));
}

double DistanceBetweenCells(const OccupancyGrid& grid, CellIndex a, CellIndex b) {
  const Cell p = grid.CellOf(a);
  const Cell q = grid.CellOf(b);
  return grid.resolution() * std::sqrt(static_cast<double>(SquaredGap(p.x, q.x) + SquaredGap(p.y, q.y)));
}

LowerBoundTerms ComputeLowerBoundTerms(const OccupancyGrid& grid, absl::Span<const Point2> starts,
                                       absl::Span<const CellIndex> served_cells, const MissionOptions& options) {
  LowerBoundTerms terms;
  if (starts.empty() || served_cells.empty()) return terms;
  std::vector<CellIndex> cells(served_cells.begin(), served_cells.end());
  std::sort(cells.begin(), cells.end());
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  const auto count = static_cast<int64_t>(cells.size());
  const auto robots = static_cast<int64_t>(starts.size());
  const double v = options.speed_mps;
  const double service = options.service_time_s;

  // Prim's algorithm from the virtual root: `key` holds each cell's lightest
  // edge to the tree so far (squared metres), the cells not yet in the tree
  // kept in [0, left) of the arrays.
  std::vector<int> xs(cells.size());
  std::vector<int> ys(cells.size());
  std::vector<double> key(cells.size());
  double farthest = 0.0;
  std::vector<GridFramePoint> framed;  // the starts, turned into the grid's frame once
  framed.reserve(starts.size());
  for (const Point2& start : starts) framed.push_back(InGridFrame(grid, start));
  for (size_t i = 0; i < cells.size(); ++i) {
    const Cell c = grid.CellOf(cells[i]);
    xs[i] = c.x;
    ys[i] = c.y;
    double nearest = std::numeric_limits<double>::infinity();
    for (const GridFramePoint& start : framed) nearest = std::min(nearest, DistanceToCellInGridFrame(grid, start, c));
    farthest = std::max(farthest, nearest);
    key[i] = nearest * nearest;
  }
  const double squared_cell = grid.resolution() * grid.resolution();
  double length = 0.0;
  for (size_t left = cells.size(); left > 0; --left) {
    const size_t pick = static_cast<size_t>(std::min_element(key.begin(), key.begin() + left) - key.begin());
    length += std::sqrt(key[pick]);
    const size_t last = left - 1;
    std::swap(xs[pick], xs[last]);
    std::swap(ys[pick], ys[last]);
    std::swap(key[pick], key[last]);
    const int px = xs[last];
    const int py = ys[last];
    for (size_t j = 0; j < last; ++j) {
      const double d = static_cast<double>(SquaredGap(px, xs[j]) + SquaredGap(py, ys[j])) * squared_cell;
      key[j] = std::min(key[j], d);
    }
  }
  terms.spanning_tree_m = length;
  terms.reach_s = farthest / v + service;
  terms.serving_s = static_cast<double>((count + robots - 1) / robots) * service;
  terms.span_s = (length / v + static_cast<double>(count) * service) / static_cast<double>(robots);
  return terms;
}

LowerBoundTerms PlanLowerBoundTerms(const OccupancyGrid& grid, const RelayTree& tree, const Plan& plan,
                                    const MissionOptions& options) {
  std::vector<Point2> starts;
  for (const RobotPlan& robot : plan.robots)
    if (robot.reaches_base_station) starts.push_back(robot.start);
  std::vector<CellIndex> cells;
  cells.reserve(plan.services.size());
  for (const Service& service : plan.services) cells.push_back(tree.goal_cells[service.goal]);
  return ComputeLowerBoundTerms(grid, starts, cells, options);
}

double MissionLowerBound(const OccupancyGrid& grid, const RelayTree& tree, const Plan& plan,
                         const MissionOptions& options) {
  return PlanLowerBoundTerms(grid, tree, plan, options).bound_s();
}

}  // namespace relayplan
