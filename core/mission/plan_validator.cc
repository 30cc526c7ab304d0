#include "core/mission/plan_validator.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/grid/scenarios.h"

namespace relayplan {
namespace {

// 1 µs, or 1e-9 of the times compared where they exceed 1000 s: sums of
// thousands of legs lose more than a microsecond once times are large.
double TimeTolerance(double magnitude) { return 1e-6 + 1e-9 * std::abs(magnitude); }

double DistanceTolerance(double magnitude) { return 1e-6 * std::abs(magnitude) + 1e-3; }

bool Near(const Point2& a, const Point2& b) {
  return Distance(a, b) <= DistanceTolerance(std::max(std::hypot(a.x, a.y), std::hypot(b.x, b.y)));
}

absl::Status Violation(const std::string& what) { return absl::FailedPreconditionError(what); }

double Length(const std::vector<Point2>& points) {
  double length = 0.0;
  for (size_t i = 1; i < points.size(); ++i) length += Distance(points[i - 1], points[i]);
  return length;
}

// Free cells 4-connected to `start` (1) or not (0), from the grid's own
// breadth-first search, which the construction code does not use.
std::vector<uint8_t> ConnectedToCell(const OccupancyGrid& grid, CellIndex start) {
  std::vector<uint8_t> reachable(grid.cell_count(), 0);
  for (CellIndex c : ReachableFreeCells(grid, grid.CellCentre(start))) reachable[c] = 1;
  return reachable;
}

absl::Status CheckStep(const OccupancyGrid& grid, const Point2& from, const Point2& to, const std::string& name) {
  const std::optional<Cell> a = grid.WorldToCell(from);
  const std::optional<Cell> b = grid.WorldToCell(to);
  if (!a || !b) return Violation(name + " leaves the map");
  if (grid.IsBlocked(a->x, a->y) || grid.IsBlocked(b->x, b->y)) return Violation(name + " enters a blocked cell");
  const int dx = b->x - a->x;
  const int dy = b->y - a->y;
  if (std::abs(dx) > 1 || std::abs(dy) > 1) return Violation(name + " jumps between cells that are not adjacent");
  if (dx != 0 && dy != 0 && (grid.IsBlocked(a->x + dx, a->y) || grid.IsBlocked(a->x, a->y + dy))) {
    return Violation(name + " cuts the corner of a blocked cell");
  }
  return absl::OkStatus();
}

// A robot's position over time, assuming constant speed along each leg.
class Timeline {
 public:
  Timeline(const RobotPlan& plan) : plan_(plan) {}

  Point2 At(double t) const {
    Point2 position = plan_.start;
    for (const Segment& s : plan_.segments) {
      if (t < s.start_s) break;
      if (!s.is_leg || t >= s.end_s) {
        position = s.path.back();
        continue;
      }
      const double fraction = s.end_s > s.start_s ? (t - s.start_s) / (s.end_s - s.start_s) : 1.0;
      return AlongPath(s.path, fraction * Length(s.path));
    }
    return position;
  }

  // True when the robot stays at `p` throughout [a, b].
  bool StillAt(const Point2& p, double a, double b) const {
    if (!Near(At(a), p) || !Near(At(b), p)) return false;
    for (const Segment& s : plan_.segments) {
      if (s.end_s <= a + TimeTolerance(a) || s.start_s >= b - TimeTolerance(b)) continue;
      for (const Point2& q : s.path)
        if (!Near(q, p)) return false;
    }
    return true;
  }

 private:
  static Point2 AlongPath(const std::vector<Point2>& path, double distance) {
    for (size_t i = 1; i < path.size(); ++i) {
      const double step = Distance(path[i - 1], path[i]);
      if (distance <= step && step > 0) {
        const double f = distance / step;
        return Point2{path[i - 1].x + f * (path[i].x - path[i - 1].x), path[i - 1].y + f * (path[i].y - path[i - 1].y)};
      }
      distance -= step;
    }
    return path.back();
  }

  const RobotPlan& plan_;
};

absl::Status CheckSchedule(const OccupancyGrid& grid, const RobotPlan& robot, const MissionOptions& options,
                           const std::string& name) {
  double time = 0.0;
  Point2 position = robot.start;
  double distance = 0.0;
  for (size_t i = 0; i < robot.segments.size(); ++i) {
    const Segment& s = robot.segments[i];
    const std::string segment = absl::StrCat(name, " segment ", i);
    if (s.path.empty()) return Violation(segment + " has no points");
    if (std::abs(s.start_s - time) > TimeTolerance(time)) {
      return Violation(absl::StrCat(segment, " starts at ", s.start_s, " s, the previous ended at ", time, " s"));
    }
    if (s.end_s < s.start_s - TimeTolerance(s.start_s)) return Violation(segment + " ends before it starts");
    if (!Near(s.path.front(), position)) return Violation(segment + " does not start where the robot is");
    if (s.is_leg) {
      if (s.path.size() < 2) return Violation(segment + " is a leg with fewer than two points");
      for (size_t k = 1; k < s.path.size(); ++k) {
        if (absl::Status step = CheckStep(grid, s.path[k - 1], s.path[k], absl::StrCat(segment, " step ", k));
            !step.ok()) {
          return step;
        }
      }
      const double length = Length(s.path);
      if (s.end_s - s.start_s <
          length / options.speed_mps - TimeTolerance(s.end_s) - DistanceTolerance(length) / options.speed_mps) {
        return Violation(absl::StrCat(segment, " covers ", length, " m in ", s.end_s - s.start_s,
                                      " s, faster than the speed allows"));
      }
      distance += length;
    } else {
      if (s.path.size() != 1) return Violation(segment + " is a stay with more than one point");
      const std::optional<Cell> cell = grid.WorldToCell(s.path[0]);
      if (!cell || grid.IsBlocked(cell->x, cell->y)) return Violation(segment + " stays off the free cells");
    }
    time = s.end_s;
    position = s.path.back();
  }
  if (std::abs(distance - robot.distance_m) > DistanceTolerance(distance)) {
    return Violation(absl::StrCat(name, " reports ", robot.distance_m, " m travelled, its legs sum to ", distance));
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status ValidatePlan(const OccupancyGrid& grid, const CommunicationModel& model, const RelayTree& tree,
                          absl::Span<const Robot> robots, const MissionOptions& options, const Plan& plan) {
  if (plan.map_digest != grid.digest()) return Violation("the plan was made for another map");
  if (plan.robots.size() != robots.size()) return Violation("the plan has a schedule count unlike the team");
  const std::optional<Cell> bs_cell = grid.WorldToCell(tree.base_station);
  if (!bs_cell) return Violation("the BS is outside the map");
  const CellIndex bs = grid.Index(*bs_cell);
  const std::vector<uint8_t> reachable = ConnectedToCell(grid, bs);

  double total_distance = 0.0;
  std::vector<Timeline> timelines;
  for (size_t r = 0; r < robots.size(); ++r) {
    const RobotPlan& robot = plan.robots[r];
    const std::string name = absl::StrCat("robot ", r, " (", robots[r].id, ")");
    if (robot.id != robots[r].id || !Near(robot.start, robots[r].start)) {
      return Violation(name + " has another id or start than requested");
    }
    const std::optional<Cell> start = grid.WorldToCell(robot.start);
    const bool reaches = start && reachable[grid.Index(*start)] != 0;
    if (reaches != robot.reaches_base_station) return Violation(name + " has a wrong reaches_base_station flag");
    if (!reaches && !robot.segments.empty()) return Violation(name + " cannot reach the BS but moves");
    if (absl::Status s = CheckSchedule(grid, robot, options, name); !s.ok()) return s;
    total_distance += robot.distance_m;
    timelines.emplace_back(robot);
  }

  std::vector<int> seen(tree.goals.size(), 0);
  double last_end = 0.0;
  for (size_t i = 0; i < plan.services.size(); ++i) {
    const Service& service = plan.services[i];
    const std::string name = absl::StrCat("service ", i, " (goal ", service.goal, ")");
    if (service.goal < 0 || service.goal >= static_cast<int>(tree.goals.size())) return Violation(name + " names no goal");
    if (service.robot < 0 || service.robot >= static_cast<int>(robots.size())) return Violation(name + " names no robot");
    ++seen[service.goal];
    if (service.end_s - service.start_s < options.service_time_s - TimeTolerance(service.end_s)) {
      return Violation(name + " is shorter than the service time");
    }
    last_end = std::max(last_end, service.end_s);
    const std::optional<Cell> goal_cell = grid.WorldToCell(tree.goals[service.goal].position);
    if (!goal_cell) return Violation(name + " serves a goal outside the map");
    const Point2 visitor = timelines[service.robot].At(service.start_s);
    const std::optional<Cell> visitor_cell = grid.WorldToCell(visitor);
    if (!visitor_cell || !(*visitor_cell == *goal_cell)) return Violation(name + ": the visitor is not on the goal's cell");
    if (!timelines[service.robot].StillAt(visitor, service.start_s, service.end_s)) {
      return Violation(name + ": the visitor moves during the service");
    }
    CellIndex previous = bs;
    for (size_t k = 0; k < service.chain.size(); ++k) {
      const ChainLink& link = service.chain[k];
      const std::string hop = absl::StrCat(name, " chain link ", k);
      if (link.robot < 0 || link.robot >= static_cast<int>(robots.size())) return Violation(hop + " names no robot");
      if (!timelines[link.robot].StillAt(link.position, service.start_s, service.end_s)) {
        return Violation(hop + ": the robot is not standing still on its position throughout the service");
      }
      const std::optional<Cell> cell = grid.WorldToCell(link.position);
      if (!cell) return Violation(hop + " is outside the map");
      if (!model.Linked(grid, previous, grid.Index(*cell))) return Violation(hop + " is not linked to the hop before it");
      previous = grid.Index(*cell);
    }
    if (!model.Linked(grid, previous, grid.Index(*goal_cell))) {
      return Violation(name + ": the goal is not linked to the last hop of its chain");
    }
  }
  for (const UnservedGoal& unserved : plan.unserved) {
    if (unserved.goal < 0 || unserved.goal >= static_cast<int>(tree.goals.size())) {
      return Violation(absl::StrCat("unserved goal ", unserved.goal, " does not exist"));
    }
    ++seen[unserved.goal];
  }
  for (size_t g = 0; g < seen.size(); ++g) {
    if (seen[g] != 1) return Violation(absl::StrCat("goal ", g, " is served or listed unserved ", seen[g], " times"));
  }
  if (std::abs(plan.mission_time_s - last_end) > TimeTolerance(last_end)) {
    return Violation(absl::StrCat("mission_time_s is ", plan.mission_time_s, ", the last service ends at ", last_end));
  }
  if (plan.lower_bound_s > plan.mission_time_s + TimeTolerance(plan.mission_time_s)) {
    return Violation("the lower bound exceeds the mission time");
  }
  if (std::abs(plan.total_distance_m - total_distance) > DistanceTolerance(total_distance)) {
    return Violation("total_distance_m is not the sum of the robots' distances");
  }
  return absl::OkStatus();
}

}  // namespace relayplan
