#include "core/mission/task_graph.h"

#include <algorithm>
#include <string>
#include <utility>

#include "absl/strings/str_cat.h"
#include "core/fmm/path_descent.h"

namespace relayplan {

namespace {

double GoLength(absl::Span<const Task> tasks, size_t i, absl::Span<const double> go_lengths) {
  return go_lengths.size() == tasks.size() ? go_lengths[i] : PathLength(tasks[i].path);
}

}  // namespace

std::vector<double> NominalDurations(absl::Span<const Task> tasks, const MissionOptions& options,
                                     absl::Span<const double> go_lengths) {
  std::vector<double> durations(tasks.size(), 0.0);
  for (size_t i = 0; i < tasks.size(); ++i) {
    if (tasks[i].kind == TaskKind::kGo) durations[i] = GoLength(tasks, i, go_lengths) / options.speed_mps;
    if (tasks[i].kind == TaskKind::kServe) durations[i] = options.service_time_s;
  }
  return durations;
}

absl::StatusOr<std::vector<TaskTimes>> EarliestStartSchedule(absl::Span<const Task> tasks, int robot_count,
                                                             absl::Span<const double> durations) {
  const int n = static_cast<int>(tasks.size());
  if (static_cast<int>(durations.size()) != n) {
    return absl::FailedPreconditionError("the task graph has a duration count unlike its task count");
  }
  // Edges: each robot's previous task, and each dependency.
  std::vector<int> previous(n, -1);
  std::vector<int> last_of_robot(std::max(robot_count, 0), -1);
  std::vector<int> pending(n, 0);
  std::vector<std::vector<int>> successors(n);
  for (int i = 0; i < n; ++i) {
    const Task& task = tasks[i];
    if (task.id != i) return absl::FailedPreconditionError(absl::StrCat("task ", i, " has id ", task.id));
    if (task.robot < 0 || task.robot >= robot_count) {
      return absl::FailedPreconditionError(absl::StrCat("task ", i, " names no robot"));
    }
    previous[i] = last_of_robot[task.robot];
    last_of_robot[task.robot] = i;
    if (previous[i] >= 0) {
      successors[previous[i]].push_back(i);
      ++pending[i];
    }
    for (const int d : task.depends_on) {
      if (d < 0 || d >= n || d == i) {
        return absl::FailedPreconditionError(absl::StrCat("task ", i, " depends on ", d, ", which is no other task"));
      }
      successors[d].push_back(i);
      ++pending[i];
    }
  }
  std::vector<TaskTimes> times(n);
  std::vector<int> ready;
  for (int i = 0; i < n; ++i)
    if (pending[i] == 0) ready.push_back(i);
  int done = 0;
  while (!ready.empty()) {
    const int i = ready.back();
    ready.pop_back();
    ++done;
    const Task& task = tasks[i];
    double start = previous[i] >= 0 ? times[previous[i]].end_s : 0.0;
    double end = 0.0;
    if (task.kind == TaskKind::kHold) {
      end = start;
      for (const int d : task.depends_on) end = std::max(end, times[d].end_s);
    } else {
      for (const int d : task.depends_on) start = std::max(start, times[d].end_s);
      end = start + durations[i];
    }
    times[i] = TaskTimes{start, end};
    for (const int s : successors[i])
      if (--pending[s] == 0) ready.push_back(s);
  }
  if (done != n) {
    for (int i = 0; i < n; ++i) {
      if (pending[i] > 0) return absl::FailedPreconditionError(absl::StrCat("the task graph has a cycle through task ", i));
    }
  }
  return times;
}

absl::Status DeriveScheduleFromTasks(Plan& plan, absl::Span<const double> go_lengths) {
  const int robot_count = static_cast<int>(plan.robots.size());
  std::vector<int> serve_of_task(plan.tasks.size(), -1);
  for (size_t s = 0; s < plan.services.size(); ++s) {
    Service& service = plan.services[s];
    if (service.task < 0 || service.task >= static_cast<int>(plan.tasks.size()) ||
        plan.tasks[service.task].kind != TaskKind::kServe) {
      return absl::FailedPreconditionError(absl::StrCat("service of goal ", service.goal, " names no SERVE task"));
    }
    service.start_s = plan.tasks[service.task].start_s;
    service.end_s = plan.tasks[service.task].end_s;
  }
  std::sort(plan.services.begin(), plan.services.end(), [](const Service& a, const Service& b) {
    return a.start_s != b.start_s ? a.start_s < b.start_s : a.goal < b.goal;
  });
  plan.mission_time_s = 0.0;
  for (const Service& s : plan.services) plan.mission_time_s = std::max(plan.mission_time_s, s.end_s);

  std::vector<std::vector<const Task*>> of_robot(robot_count);
  for (const Task& task : plan.tasks) {
    if (task.robot < 0 || task.robot >= robot_count) {
      return absl::FailedPreconditionError(absl::StrCat("task ", task.id, " names no robot"));
    }
    of_robot[task.robot].push_back(&task);
  }
  plan.relays_used = 0;
  for (const std::vector<const Task*>& tasks : of_robot) {
    if (std::any_of(tasks.begin(), tasks.end(), [](const Task* task) { return task->kind == TaskKind::kHold; })) {
      ++plan.relays_used;
    }
  }
  plan.total_distance_m = 0.0;
  for (int r = 0; r < robot_count; ++r) {
    RobotPlan& robot = plan.robots[r];
    robot.segments.clear();
    robot.distance_m = 0.0;
    if (!robot.reaches_base_station) continue;
    double time = 0.0;
    Point2 position = robot.start;
    auto stay = [&](double from, double to, RobotRole role, int cluster) {
      if (!(to > from)) return;
      if (!robot.segments.empty()) {
        Segment& last = robot.segments.back();
        if (!last.is_leg && last.role == role && last.cluster == cluster && last.path[0] == position &&
            last.end_s == from) {
          last.end_s = to;
          return;
        }
      }
      Segment segment;
      segment.path = {position};
      segment.start_s = from;
      segment.end_s = to;
      segment.role = role;
      segment.cluster = cluster;
      robot.segments.push_back(std::move(segment));
    };
    for (const Task* task : of_robot[r]) {
      if (task->kind == TaskKind::kServe) {
        stay(time, task->start_s, RobotRole::kPrimary, task->cluster);
      } else {
        stay(time, task->start_s, RobotRole::kIdle, -1);
      }
      switch (task->kind) {
        case TaskKind::kGo: {
          Segment leg;
          leg.is_leg = true;
          leg.path = task->path;
          leg.start_s = task->start_s;
          leg.end_s = task->end_s;
          leg.role = task->role;
          leg.cluster = task->cluster;
          const double length = GoLength(plan.tasks, static_cast<size_t>(task - plan.tasks.data()), go_lengths);
          robot.distance_m += length;
          robot.segments.push_back(std::move(leg));
          position = task->path.back();
          break;
        }
        case TaskKind::kHold:
          stay(task->start_s, task->end_s, RobotRole::kRelay, task->cluster);
          break;
        case TaskKind::kServe:
          stay(task->start_s, task->end_s, RobotRole::kPrimary, task->cluster);
          break;
      }
      time = std::max(time, task->end_s);
    }
    stay(time, plan.mission_time_s, RobotRole::kIdle, -1);
    plan.total_distance_m += robot.distance_m;
  }
  return absl::OkStatus();
}

}  // namespace relayplan
