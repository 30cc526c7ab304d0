#include "core/mission/plan_validator.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/common/parallel_for.h"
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

// The distance of `p` from the line through `a` and `b` (a != b).
double OffLine(const Point2& p, const Point2& a, const Point2& b) {
  const double ux = b.x - a.x, uy = b.y - a.y;
  return std::abs(ux * (p.y - a.y) - uy * (p.x - a.x)) / std::hypot(ux, uy);
}

// One step of a leg from `from` to `to`, whose cells (WorldToCell) are `a`
// and `b`: the same or 8-adjacent free cells, a diagonal step only with both
// side cells free; or, for a path thinned to its corners (plan.h
// KeepPathCorners), a straight run of such steps: the two cells on one row,
// column or diagonal, both points on the line through their centres, every
// cell of the run free, and each diagonal step's side cells free. Either way
// the segment touches no blocked cell. `name()` names the step; it is only
// called for a violation (a plan has ~10^5 steps).
template <typename Name>
absl::Status CheckStep(const OccupancyGrid& grid, const Point2& from, const Point2& to, const std::optional<Cell>& a,
                       const std::optional<Cell>& b, const Name& name) {
  if (!a || !b) return Violation(name() + " leaves the map");
  if (grid.IsBlocked(a->x, a->y) || grid.IsBlocked(b->x, b->y)) return Violation(name() + " enters a blocked cell");
  const int dx = b->x - a->x;
  const int dy = b->y - a->y;
  const int run = std::max(std::abs(dx), std::abs(dy));
  if (run > 1) {
    if (dx != 0 && dy != 0 && std::abs(dx) != std::abs(dy)) {
      return Violation(name() + " jumps between cells that are not adjacent nor on one row, column or diagonal");
    }
    const Point2 start = grid.CellCentre(*a);
    const Point2 end = grid.CellCentre(*b);
    const double tolerance = 1e-3 * grid.resolution();
    if (OffLine(from, start, end) > tolerance || OffLine(to, start, end) > tolerance) {
      return Violation(name() + " runs over several cells off the line through their centres");
    }
  }
  const int sx = (dx > 0) - (dx < 0);
  const int sy = (dy > 0) - (dy < 0);
  for (int k = 0; k < run; ++k) {
    const int x = a->x + k * sx;
    const int y = a->y + k * sy;
    if (grid.IsBlocked(x + sx, y + sy)) return Violation(name() + " runs through a blocked cell");
    if (sx != 0 && sy != 0 && (grid.IsBlocked(x + sx, y) || grid.IsBlocked(x, y + sy))) {
      return Violation(name() + " cuts the corner of a blocked cell");
    }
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
    // Named only for a violation.
    const auto segment_name = [&name, i] { return absl::StrCat(name, " segment ", i); };
    if (s.path.empty()) return Violation(segment_name() + " has no points");
    if (std::abs(s.start_s - time) > TimeTolerance(time)) {
      return Violation(absl::StrCat(segment_name(), " starts at ", s.start_s, " s, the previous ended at ", time, " s"));
    }
    if (s.end_s < s.start_s - TimeTolerance(s.start_s)) return Violation(segment_name() + " ends before it starts");
    if (!Near(s.path.front(), position)) return Violation(segment_name() + " does not start where the robot is");
    if (s.is_leg) {
      if (s.path.size() < 2) return Violation(segment_name() + " is a leg with fewer than two points");
      std::optional<Cell> from = grid.WorldToCell(s.path[0]);
      for (size_t k = 1; k < s.path.size(); ++k) {
        const std::optional<Cell> to = grid.WorldToCell(s.path[k]);
        const auto step_name = [&segment_name, k] { return absl::StrCat(segment_name(), " step ", k); };
        if (absl::Status step = CheckStep(grid, s.path[k - 1], s.path[k], from, to, step_name); !step.ok()) {
          return step;
        }
        from = to;
      }
      const double length = Length(s.path);
      if (s.end_s - s.start_s <
          length / options.speed_mps - TimeTolerance(s.end_s) - DistanceTolerance(length) / options.speed_mps) {
        return Violation(absl::StrCat(segment_name(), " covers ", length, " m in ", s.end_s - s.start_s,
                                      " s, faster than the speed allows"));
      }
      distance += length;
    } else {
      if (s.path.size() != 1) return Violation(segment_name() + " is a stay with more than one point");
      const std::optional<Cell> cell = grid.WorldToCell(s.path[0]);
      if (!cell || grid.IsBlocked(cell->x, cell->y)) return Violation(segment_name() + " stays off the free cells");
    }
    time = s.end_s;
    position = s.path.back();
  }
  if (std::abs(distance - robot.distance_m) > DistanceTolerance(distance)) {
    return Violation(absl::StrCat(name, " reports ", robot.distance_m, " m travelled, its legs sum to ", distance));
  }
  return absl::OkStatus();
}

// The task graph against itself, the segments and the services (DESIGN.md
// "Plans are task graphs").
absl::Status CheckTaskGraph(const OccupancyGrid& grid, const RelayTree& tree, absl::Span<const Robot> robots,
                            const MissionOptions& options, const Plan& plan, const std::vector<Timeline>& timelines,
                            const PlanValidationOptions& check) {
  const int n = static_cast<int>(plan.tasks.size());
  const int robot_count = static_cast<int>(robots.size());
  std::vector<int> previous(n, -1);
  std::vector<int> last(robot_count, -1);
  std::vector<Point2> position(robot_count);
  for (int r = 0; r < robot_count; ++r) position[r] = plan.robots[r].start;
  std::vector<std::vector<int>> legs_of(robot_count);  // segment indices of legs
  for (int r = 0; r < robot_count; ++r) {
    for (size_t k = 0; k < plan.robots[r].segments.size(); ++k)
      if (plan.robots[r].segments[k].is_leg) legs_of[r].push_back(static_cast<int>(k));
  }
  std::vector<size_t> next_leg(robot_count, 0);
  for (int i = 0; i < n; ++i) {
    const Task& task = plan.tasks[i];
    const auto name = [i] { return absl::StrCat("task ", i); };  // named only for a violation
    if (task.id != i) return Violation(absl::StrCat(name(), " has id ", task.id));
    if (task.robot < 0 || task.robot >= robot_count) return Violation(name() + " names no robot");
    if (!plan.robots[task.robot].reaches_base_station) return Violation(name() + " belongs to a robot that cannot reach the BS");
    if (!(task.end_s >= task.start_s - TimeTolerance(task.end_s))) return Violation(name() + " ends before it starts");
    for (const int d : task.depends_on) {
      if (d < 0 || d >= n || d == i) return Violation(absl::StrCat(name(), " depends on ", d, ", which is no other task"));
    }
    const Point2 here = position[task.robot];
    switch (task.kind) {
      case TaskKind::kGo: {
        if (task.path.size() < 2) return Violation(name() + " is a GO with fewer than two points");
        if (!Near(task.path.front(), here)) return Violation(name() + " does not start where its robot is");
        // Its leg: the robot's next leg, with the same path and times.
        const RobotPlan& robot = plan.robots[task.robot];
        if (next_leg[task.robot] >= legs_of[task.robot].size()) return Violation(name() + " has no leg in the schedule");
        const Segment& leg = robot.segments[legs_of[task.robot][next_leg[task.robot]++]];
        if (leg.path != task.path || std::abs(leg.start_s - task.start_s) > TimeTolerance(task.end_s) ||
            std::abs(leg.end_s - task.end_s) > TimeTolerance(task.end_s)) {
          return Violation(name() + " differs from its robot's leg in the schedule");
        }
        position[task.robot] = task.path.back();
        break;
      }
      case TaskKind::kHold:
      case TaskKind::kServe: {
        if (!Near(task.position, here)) return Violation(name() + " does not stand where its robot is");
        const std::optional<Cell> cell = grid.WorldToCell(task.position);
        if (!cell || grid.IsBlocked(cell->x, cell->y)) return Violation(name() + " stands off the free cells");
        if (!timelines[task.robot].StillAt(task.position, task.start_s, task.end_s)) {
          return Violation(name() + ": the schedule does not stand still on its position throughout");
        }
        if (task.kind == TaskKind::kServe) {
          if (task.goal < 0 || task.goal >= static_cast<int>(tree.goals.size())) return Violation(name() + " names no goal");
        }
        break;
      }
    }
    previous[i] = last[task.robot];
    last[task.robot] = i;
  }
  for (int r = 0; r < robot_count; ++r) {
    if (next_leg[r] != legs_of[r].size()) {
      return Violation(absl::StrCat("robot ", r, " has legs that are no GO task"));
    }
  }

  // Time stamps: the earliest-start schedule (nominal) or one that respects
  // every dependency (realised), checked in a topological order.
  std::vector<int> pending(n, 0);
  std::vector<std::vector<int>> successors(n);
  for (int i = 0; i < n; ++i) {
    if (previous[i] >= 0) {
      successors[previous[i]].push_back(i);
      ++pending[i];
    }
    for (const int d : plan.tasks[i].depends_on) {
      successors[d].push_back(i);
      ++pending[i];
    }
  }
  std::vector<int> ready;
  for (int i = 0; i < n; ++i)
    if (pending[i] == 0) ready.push_back(i);
  int visited = 0;
  while (!ready.empty()) {
    const int i = ready.back();
    ready.pop_back();
    ++visited;
    const Task& task = plan.tasks[i];
    const auto name = [i, &task] { return absl::StrCat("task ", i, " (", TaskKindName(task.kind), ")"); };
    const double after_previous = previous[i] >= 0 ? plan.tasks[previous[i]].end_s : 0.0;
    double after_dependencies = 0.0;
    for (const int d : task.depends_on) after_dependencies = std::max(after_dependencies, plan.tasks[d].end_s);
    const double earliest_start =
        task.kind == TaskKind::kHold ? after_previous : std::max(after_previous, after_dependencies);
    double nominal = 0.0;
    if (task.kind == TaskKind::kGo) nominal = Length(task.path) / options.speed_mps;
    if (task.kind == TaskKind::kServe) nominal = options.service_time_s;
    const double earliest_end = task.kind == TaskKind::kHold ? std::max(task.start_s, after_dependencies)
                                                             : task.start_s + nominal;
    if (check.nominal_schedule) {
      if (std::abs(task.start_s - earliest_start) > TimeTolerance(task.end_s)) {
        return Violation(absl::StrCat(name(), " starts at ", task.start_s, " s, its earliest start is ", earliest_start,
                                      " s"));
      }
      if (std::abs(task.end_s - earliest_end) > TimeTolerance(task.end_s) + DistanceTolerance(nominal)) {
        return Violation(absl::StrCat(name(), " ends at ", task.end_s, " s, its nominal end is ", earliest_end, " s"));
      }
    } else {
      if (task.start_s < earliest_start - TimeTolerance(task.end_s)) {
        return Violation(absl::StrCat(name(), " starts at ", task.start_s, " s, before its predecessors end (",
                                      earliest_start, " s)"));
      }
      if (task.end_s < earliest_end - TimeTolerance(task.end_s) - DistanceTolerance(nominal)) {
        return Violation(absl::StrCat(name(), " ends at ", task.end_s, " s, before ", earliest_end, " s"));
      }
    }
    for (const int s : successors[i])
      if (--pending[s] == 0) ready.push_back(s);
  }
  if (visited != n) return Violation("the task graph has a cycle");

  // Services and their SERVE tasks; chains and their HOLDs.
  std::vector<int> service_of_task(n, -1);
  for (size_t k = 0; k < plan.services.size(); ++k) {
    const Service& service = plan.services[k];
    const auto name = [k, &service] { return absl::StrCat("service ", k, " (goal ", service.goal, ")"); };
    if (service.task < 0 || service.task >= n || plan.tasks[service.task].kind != TaskKind::kServe) {
      return Violation(name() + " names no SERVE task");
    }
    if (service_of_task[service.task] >= 0) return Violation(name() + " shares its SERVE task with another service");
    service_of_task[service.task] = static_cast<int>(k);
    const Task& serve = plan.tasks[service.task];
    if (serve.robot != service.robot || serve.goal != service.goal ||
        std::abs(serve.start_s - service.start_s) > TimeTolerance(serve.end_s) ||
        std::abs(serve.end_s - service.end_s) > TimeTolerance(serve.end_s)) {
      return Violation(name() + " differs from its SERVE task");
    }
    const auto depends = [](const Task& task, int id) {
      return std::find(task.depends_on.begin(), task.depends_on.end(), id) != task.depends_on.end();
    };
    if (previous[service.task] >= 0 && !depends(serve, previous[service.task])) {
      return Violation(name() + ": its SERVE does not depend on its visitor's arrival");
    }
    for (size_t h = 0; h < service.chain.size(); ++h) {
      const ChainLink& link = service.chain[h];
      if (link.robot < 0 || link.robot >= robot_count) return Violation(absl::StrCat(name(), " chain link ", h, " names no robot"));
      int hold = -1;
      for (int i = last[link.robot]; i >= 0; i = previous[i]) {
        const Task& task = plan.tasks[i];
        if (task.kind == TaskKind::kHold && Near(task.position, link.position) && depends(task, service.task)) {
          hold = i;
          break;
        }
      }
      if (hold < 0) {
        return Violation(absl::StrCat(name(), " chain link ", h, ": no HOLD of robot ", link.robot,
                                      " at its post depends on the SERVE"));
      }
      if (previous[hold] >= 0 && !depends(serve, previous[hold])) {
        return Violation(absl::StrCat(name(), " chain link ", h, ": the SERVE does not depend on robot ", link.robot,
                                      "'s arrival at its post"));
      }
    }
  }
  for (int i = 0; i < n; ++i) {
    if (plan.tasks[i].kind == TaskKind::kServe && service_of_task[i] < 0) {
      return Violation(absl::StrCat("task ", i, " is a SERVE of no service"));
    }
  }
  return absl::OkStatus();
}

// The services, every goal served or unserved once, and the plan's totals.
absl::Status CheckServices(const OccupancyGrid& grid, const CommunicationModel& model, const RelayTree& tree,
                           absl::Span<const Robot> robots, const MissionOptions& options, const Plan& plan,
                           const std::vector<Timeline>& timelines, CellIndex bs) {
  std::vector<int> seen(tree.goals.size(), 0);
  double last_end = 0.0;
  for (size_t i = 0; i < plan.services.size(); ++i) {
    const Service& service = plan.services[i];
    const auto name = [i, &service] { return absl::StrCat("service ", i, " (goal ", service.goal, ")"); };
    if (service.goal < 0 || service.goal >= static_cast<int>(tree.goals.size())) return Violation(name() + " names no goal");
    if (service.robot < 0 || service.robot >= static_cast<int>(robots.size())) return Violation(name() + " names no robot");
    ++seen[service.goal];
    if (service.end_s - service.start_s < options.service_time_s - TimeTolerance(service.end_s)) {
      return Violation(name() + " is shorter than the service time");
    }
    last_end = std::max(last_end, service.end_s);
    const std::optional<Cell> goal_cell = grid.WorldToCell(tree.goals[service.goal].position);
    if (!goal_cell) return Violation(name() + " serves a goal outside the map");
    const Point2 visitor = timelines[service.robot].At(service.start_s);
    const std::optional<Cell> visitor_cell = grid.WorldToCell(visitor);
    if (!visitor_cell || !(*visitor_cell == *goal_cell)) return Violation(name() + ": the visitor is not on the goal's cell");
    if (!timelines[service.robot].StillAt(visitor, service.start_s, service.end_s)) {
      return Violation(name() + ": the visitor moves during the service");
    }
    CellIndex previous = bs;
    for (size_t k = 0; k < service.chain.size(); ++k) {
      const ChainLink& link = service.chain[k];
      const auto hop = [&name, k] { return absl::StrCat(name(), " chain link ", k); };
      if (link.robot < 0 || link.robot >= static_cast<int>(robots.size())) return Violation(hop() + " names no robot");
      if (!timelines[link.robot].StillAt(link.position, service.start_s, service.end_s)) {
        return Violation(hop() + ": the robot is not standing still on its position throughout the service");
      }
      const std::optional<Cell> cell = grid.WorldToCell(link.position);
      if (!cell) return Violation(hop() + " is outside the map");
      if (!model.Linked(grid, previous, grid.Index(*cell))) return Violation(hop() + " is not linked to the hop before it");
      previous = grid.Index(*cell);
    }
    if (!model.Linked(grid, previous, grid.Index(*goal_cell))) {
      return Violation(name() + ": the goal is not linked to the last hop of its chain");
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
  double total_distance = 0.0;
  for (const RobotPlan& robot : plan.robots) total_distance += robot.distance_m;
  if (std::abs(plan.total_distance_m - total_distance) > DistanceTolerance(total_distance)) {
    return Violation("total_distance_m is not the sum of the robots' distances");
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status ValidatePlan(const OccupancyGrid& grid, const CommunicationModel& model, const RelayTree& tree,
                          absl::Span<const Robot> robots, const MissionOptions& options, const Plan& plan,
                          const PlanValidationOptions& check, ThreadPool* pool) {
  if (plan.map_digest != grid.digest()) return Violation("the plan was made for another map");
  if (plan.robots.size() != robots.size()) return Violation("the plan has a schedule count unlike the team");
  const std::optional<Cell> bs_cell = grid.WorldToCell(tree.base_station);
  if (!bs_cell) return Violation("the BS is outside the map");
  const CellIndex bs = grid.Index(*bs_cell);
  std::vector<Timeline> timelines;
  timelines.reserve(robots.size());
  for (const RobotPlan& robot : plan.robots) timelines.emplace_back(robot);
  const auto robot_name = [&robots](size_t r) { return absl::StrCat("robot ", r, " (", robots[r].id, ")"); };

  // Four independent parts, on up to two threads: the BS's connected cells,
  // the schedules, the task graph and the services. The graph and the
  // services read the schedules' points, so they run only when every segment
  // has one (otherwise a schedule's check fails first anyway). The first
  // violation is reported in the order of one thread: robot by robot, then
  // the graph, then the services.
  bool every_segment_has_a_point = true;
  for (const RobotPlan& robot : plan.robots) {
    for (const Segment& segment : robot.segments) every_segment_has_a_point &= !segment.path.empty();
  }
  std::vector<uint8_t> reachable;
  std::vector<absl::Status> schedules(robots.size());
  absl::Status graph;
  absl::Status services;
  (void)ParallelFor(pool, every_segment_has_a_point ? 4 : 2, 2, [&](int part) -> absl::Status {
    switch (part) {
      case 0:
        reachable = ConnectedToCell(grid, bs);
        break;
      case 1:
        for (size_t r = 0; r < robots.size(); ++r) {
          schedules[r] = CheckSchedule(grid, plan.robots[r], options, robot_name(r));
        }
        break;
      case 2:
        graph = CheckTaskGraph(grid, tree, robots, options, plan, timelines, check);
        break;
      default:
        services = CheckServices(grid, model, tree, robots, options, plan, timelines, bs);
    }
    return absl::OkStatus();
  });
  for (size_t r = 0; r < robots.size(); ++r) {
    const RobotPlan& robot = plan.robots[r];
    if (robot.id != robots[r].id || !Near(robot.start, robots[r].start)) {
      return Violation(robot_name(r) + " has another id or start than requested");
    }
    const std::optional<Cell> start = grid.WorldToCell(robot.start);
    const bool reaches = start && reachable[grid.Index(*start)] != 0;
    if (reaches != robot.reaches_base_station)
      return Violation(robot_name(r) + " has a wrong reaches_base_station flag");
    if (!reaches && !robot.segments.empty())
      return Violation(robot_name(r) + " cannot reach the BS but moves");
    if (!schedules[r].ok()) return schedules[r];
  }
  if (!graph.ok()) return graph;
  return services;
}

}  // namespace relayplan
