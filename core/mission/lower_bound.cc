#include "core/mission/lower_bound.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace relayplan {

double DistanceToCell(const OccupancyGrid& grid, const Point2& point, CellIndex cell) {
  const double yaw = grid.origin().yaw;
  const double dx = point.x - grid.origin().x;
  const double dy = point.y - grid.origin().y;
  const double gx = std::cos(yaw) * dx + std::sin(yaw) * dy;
  const double gy = -std::sin(yaw) * dx + std::cos(yaw) * dy;
  const Cell c = grid.CellOf(cell);
  const double r = grid.resolution();
  const double ex = std::max({c.x * r - gx, 0.0, gx - (c.x + 1) * r});
  const double ey = std::max({c.y * r - gy, 0.0, gy - (c.y + 1) * r});
  return std::hypot(ex, ey);
}

double MissionLowerBound(const OccupancyGrid& grid, const RelayTree& tree, const Plan& plan,
                         const MissionOptions& options) {
  std::vector<Point2> starts;
  for (const RobotPlan& robot : plan.robots)
    if (robot.reaches_base_station) starts.push_back(robot.start);
  if (starts.empty() || plan.services.empty()) return 0.0;
  double reach = 0.0;
  std::vector<CellIndex> cells;
  for (const Service& service : plan.services) {
    const CellIndex cell = tree.goal_cells[service.goal];
    cells.push_back(cell);
    double nearest = std::numeric_limits<double>::infinity();
    for (const Point2& start : starts) nearest = std::min(nearest, DistanceToCell(grid, start, cell));
    reach = std::max(reach, nearest / options.speed_mps + options.service_time_s);
  }
  std::sort(cells.begin(), cells.end());
  const auto distinct = static_cast<int64_t>(std::unique(cells.begin(), cells.end()) - cells.begin());
  const auto robots = static_cast<int64_t>(starts.size());
  const double serving = static_cast<double>((distinct + robots - 1) / robots) * options.service_time_s;
  return std::max(reach, serving);
}

}  // namespace relayplan
