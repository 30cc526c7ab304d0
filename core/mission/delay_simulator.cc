#include "core/mission/delay_simulator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"
#include "core/mission/plan_validator.h"
#include "core/mission/task_graph.h"

namespace relayplan {
namespace {

constexpr double kTolerance = 1e-6;

bool Near(const Point2& a, const Point2& b) { return Distance(a, b) <= 1e-3; }

// Where each robot stands still, from its realised tasks: between the end of
// a GO (or time 0) and the start of its next GO.
struct Stand {
  Point2 position;
  double from_s = 0.0;
  double to_s = 0.0;
};

std::vector<std::vector<Stand>> Stands(const Plan& plan) {
  std::vector<std::vector<Stand>> stands(plan.robots.size());
  std::vector<Point2> position(plan.robots.size());
  std::vector<double> since(plan.robots.size(), 0.0);
  for (size_t r = 0; r < plan.robots.size(); ++r) position[r] = plan.robots[r].start;
  for (const Task& task : plan.tasks) {
    if (task.kind != TaskKind::kGo) continue;
    stands[task.robot].push_back({position[task.robot], since[task.robot], task.start_s});
    position[task.robot] = task.path.back();
    since[task.robot] = task.end_s;
  }
  for (size_t r = 0; r < plan.robots.size(); ++r) {
    stands[r].push_back({position[r], since[r], std::numeric_limits<double>::infinity()});
  }
  return stands;
}

int BrokenServices(const Plan& plan) {
  const std::vector<std::vector<Stand>> stands = Stands(plan);
  int broken = 0;
  for (const Service& service : plan.services) {
    for (const ChainLink& link : service.chain) {
      const bool standing = std::any_of(stands[link.robot].begin(), stands[link.robot].end(), [&](const Stand& s) {
        return Near(s.position, link.position) && s.from_s <= service.start_s + kTolerance &&
               s.to_s >= service.end_s - kTolerance;
      });
      if (!standing) {
        ++broken;
        break;
      }
    }
  }
  return broken;
}

}  // namespace

absl::StatusOr<DelayOutcome> SimulateDelays(const OccupancyGrid& grid, const CommunicationModel& model,
                                            const RelayTree& tree, absl::Span<const Robot> robots,
                                            const MissionOptions& options, const Plan& plan,
                                            const DelayOptions& delay) {
  if (!std::isfinite(delay.delay) || delay.delay < 0.0) {
    return absl::InvalidArgumentError(absl::StrCat("delay: must be a finite number >= 0, got ", delay.delay));
  }
  if (delay.stop_robot < -1 || delay.stop_robot >= static_cast<int>(plan.robots.size())) {
    return absl::InvalidArgumentError(absl::StrCat("stop_robot: ", delay.stop_robot, " is not a robot of the plan"));
  }
  if (!std::isfinite(delay.stop_at_s) || delay.stop_at_s < 0.0) {
    return absl::InvalidArgumentError("stop_at_s: must be a finite number of seconds >= 0");
  }
  if (!std::isfinite(delay.stop_for_s) || delay.stop_for_s < 0.0) {
    return absl::InvalidArgumentError("stop_for_s: must be a finite number of seconds >= 0");
  }
  const int robot_count = static_cast<int>(plan.robots.size());
  const int n = static_cast<int>(plan.tasks.size());
  std::vector<double> durations = NominalDurations(plan.tasks, options);
  std::mt19937_64 random(delay.seed);
  std::uniform_real_distribution<double> factor(1.0, 1.0 + delay.delay);
  for (int i = 0; i < n; ++i) {
    if (plan.tasks[i].kind == TaskKind::kGo) durations[i] *= delay.delay > 0.0 ? factor(random) : 1.0;
  }

  // By the graph. The stop lengthens the stopping robot's GO in progress at
  // stop_at_s (a change that moves only later tasks).
  RELAYPLAN_ASSIGN_OR_RETURN(std::vector<TaskTimes> times, EarliestStartSchedule(plan.tasks, robot_count, durations));
  int stopped_go = -1;
  if (delay.stop_robot >= 0 && delay.stop_for_s > 0.0) {
    for (int i = 0; i < n; ++i) {
      const Task& task = plan.tasks[i];
      if (task.robot == delay.stop_robot && task.kind == TaskKind::kGo && times[i].end_s > delay.stop_at_s) {
        stopped_go = i;
        break;
      }
    }
  }
  std::vector<double> graph_durations = durations;
  if (stopped_go >= 0) {
    graph_durations[stopped_go] += delay.stop_for_s;
    RELAYPLAN_ASSIGN_OR_RETURN(times, EarliestStartSchedule(plan.tasks, robot_count, graph_durations));
  }
  DelayOutcome outcome;
  outcome.services = static_cast<int>(plan.services.size());
  outcome.nominal_mission_s = plan.mission_time_s;
  outcome.by_graph = plan;
  for (int i = 0; i < n; ++i) {
    outcome.by_graph.tasks[i].start_s = times[i].start_s;
    outcome.by_graph.tasks[i].end_s = times[i].end_s;
  }
  RELAYPLAN_RETURN_IF_ERROR(DeriveScheduleFromTasks(outcome.by_graph));

  // By the time stamps: each robot on its own.
  outcome.by_timestamps = plan;
  std::vector<double> free_at(robot_count, 0.0);
  int stopped_timestamp_go = -1;
  for (int i = 0; i < n; ++i) {
    Task& task = outcome.by_timestamps.tasks[i];
    const double start = std::max(plan.tasks[i].start_s, free_at[task.robot]);
    double end = 0.0;
    switch (task.kind) {
      case TaskKind::kGo: {
        double duration = durations[i];
        if (delay.stop_robot == task.robot && delay.stop_for_s > 0.0 && stopped_timestamp_go < 0 &&
            start + duration > delay.stop_at_s) {
          stopped_timestamp_go = i;
          duration += delay.stop_for_s;
        }
        end = start + duration;
        break;
      }
      case TaskKind::kHold:
        task.start_s = free_at[task.robot];
        end = std::max(plan.tasks[i].end_s, task.start_s);
        break;
      case TaskKind::kServe:
        end = start + durations[i];
        break;
    }
    if (task.kind != TaskKind::kHold) task.start_s = start;
    task.end_s = end;
    free_at[task.robot] = end;
  }
  RELAYPLAN_RETURN_IF_ERROR(DeriveScheduleFromTasks(outcome.by_timestamps));

  outcome.broken_by_graph = BrokenServices(outcome.by_graph);
  outcome.broken_by_timestamps = BrokenServices(outcome.by_timestamps);
  outcome.graph_mission_s = outcome.by_graph.mission_time_s;
  outcome.timestamp_mission_s = outcome.by_timestamps.mission_time_s;
  PlanValidationOptions realised;
  realised.nominal_schedule = false;
  outcome.graph_validation = ValidatePlan(grid, model, tree, robots, options, outcome.by_graph, realised);
  return outcome;
}

}  // namespace relayplan
