#include "proto/api/plan_conversion.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>

#include "absl/strings/str_cat.h"
#include "proto/api/field_violations.h"
#include "proto/api/grid_conversion.h"
#include "proto/api/relay_tree_conversion.h"
#include "proto/api/strategy.h"

namespace relayplan::api {
namespace {

int32_t SaturatingInt32(int64_t value) {
  return static_cast<int32_t>(std::clamp<int64_t>(value, 0, std::numeric_limits<int32_t>::max()));
}

// A plan has ~10^5 path points: each is set in place in its message (no
// temporary message copied in), and the repeated fields are reserved.
void SetPoint(const Point2& point, relayplan::v1::Point2* out) {
  out->set_x(point.x);
  out->set_y(point.y);
}

void AddPath(absl::Span<const Point2> path, google::protobuf::RepeatedPtrField<relayplan::v1::Point2>* out) {
  out->Reserve(out->size() + static_cast<int>(path.size()));
  for (const Point2& point : path) SetPoint(point, out->Add());
}

void SegmentToProto(const Segment& segment, relayplan::v1::Segment* out) {
  if (segment.is_leg) {
    relayplan::v1::Leg* leg = out->mutable_leg();
    AddPath(segment.path, leg->mutable_path());
    leg->set_start_s(segment.start_s);
    leg->set_end_s(segment.end_s);
  } else {
    relayplan::v1::Stay* stay = out->mutable_stay();
    if (!segment.path.empty()) SetPoint(segment.path.front(), stay->mutable_position());
    stay->set_from_s(segment.start_s);
    stay->set_to_s(segment.end_s);
  }
  out->set_role(ToProto(segment.role));
  out->set_cluster(segment.cluster);
}

}  // namespace

relayplan::v1::ExecutionMode ToProto(ExecutionMode mode) {
  switch (mode) {
    case ExecutionMode::kPipelined: return relayplan::v1::EXECUTION_MODE_PIPELINED;
    case ExecutionMode::kPaper: return relayplan::v1::EXECUTION_MODE_PAPER;
  }
  return relayplan::v1::EXECUTION_MODE_UNSPECIFIED;
}

std::optional<ExecutionMode> FromProto(relayplan::v1::ExecutionMode mode) {
  switch (mode) {
    case relayplan::v1::EXECUTION_MODE_UNSPECIFIED:
    case relayplan::v1::EXECUTION_MODE_PIPELINED: return ExecutionMode::kPipelined;
    case relayplan::v1::EXECUTION_MODE_PAPER: return ExecutionMode::kPaper;
    default: return std::nullopt;
  }
}

relayplan::v1::TaskKind ToProto(TaskKind kind) {
  switch (kind) {
    case TaskKind::kGo: return relayplan::v1::TASK_KIND_GO;
    case TaskKind::kHold: return relayplan::v1::TASK_KIND_HOLD;
    case TaskKind::kServe: return relayplan::v1::TASK_KIND_SERVE;
  }
  return relayplan::v1::TASK_KIND_UNSPECIFIED;
}

std::optional<TaskKind> FromProto(relayplan::v1::TaskKind kind) {
  switch (kind) {
    case relayplan::v1::TASK_KIND_GO: return TaskKind::kGo;
    case relayplan::v1::TASK_KIND_HOLD: return TaskKind::kHold;
    case relayplan::v1::TASK_KIND_SERVE: return TaskKind::kServe;
    default: return std::nullopt;
  }
}

relayplan::v1::Role ToProto(RobotRole role) {
  switch (role) {
    case RobotRole::kIdle: return relayplan::v1::ROLE_IDLE;
    case RobotRole::kRelay: return relayplan::v1::ROLE_RELAY;
    case RobotRole::kPrimary: return relayplan::v1::ROLE_PRIMARY;
  }
  return relayplan::v1::ROLE_UNSPECIFIED;
}

std::optional<RobotRole> FromProto(relayplan::v1::Role role) {
  switch (role) {
    case relayplan::v1::ROLE_IDLE: return RobotRole::kIdle;
    case relayplan::v1::ROLE_RELAY: return RobotRole::kRelay;
    case relayplan::v1::ROLE_PRIMARY: return RobotRole::kPrimary;
    default: return std::nullopt;
  }
}

relayplan::v1::RobotExclusionReason ToProto(RobotExclusion exclusion) {
  switch (exclusion) {
    case RobotExclusion::kNone:
      return relayplan::v1::ROBOT_EXCLUSION_REASON_UNSPECIFIED;
    case RobotExclusion::kOutsideMap:
      return relayplan::v1::ROBOT_EXCLUSION_REASON_OUTSIDE_MAP;
    case RobotExclusion::kBlockedCell:
      return relayplan::v1::ROBOT_EXCLUSION_REASON_BLOCKED_CELL;
    case RobotExclusion::kUnreachable:
      return relayplan::v1::ROBOT_EXCLUSION_REASON_UNREACHABLE;
  }
  return relayplan::v1::ROBOT_EXCLUSION_REASON_UNSPECIFIED;
}

relayplan::v1::Plan ToProto(const Plan& plan, const RelayTree& tree, Strategy strategy) {
  relayplan::v1::Plan out;
  ToProto(plan, tree, strategy, out);
  return out;
}

void ToProto(const Plan& plan, const RelayTree& tree, Strategy strategy, relayplan::v1::Plan& out) {
  out.Clear();
  out.set_map_digest(plan.map_digest);
  out.set_strategy(ToProto(strategy));
  const auto goal_id = [&tree](int goal) -> std::string {
    return goal >= 0 && goal < static_cast<int>(tree.goals.size()) ? tree.goals[goal].id : std::string();
  };
  const auto robot_id = [&plan](int robot) -> std::string {
    return robot >= 0 && robot < static_cast<int>(plan.robots.size()) ? plan.robots[robot].id : std::string();
  };
  out.mutable_robots()->Reserve(static_cast<int>(plan.robots.size()));
  for (const RobotPlan& robot : plan.robots) {
    relayplan::v1::RobotSchedule* schedule = out.add_robots();
    schedule->set_robot_id(robot.id);
    SetPoint(robot.start, schedule->mutable_start_position());
    schedule->set_reaches_base_station(robot.reaches_base_station);
    schedule->set_distance_m(robot.distance_m);
    bool worked = false;
    schedule->mutable_segments()->Reserve(static_cast<int>(robot.segments.size()));
    for (const Segment& segment : robot.segments) {
      SegmentToProto(segment, schedule->add_segments());
      worked = worked || segment.role != RobotRole::kIdle;
    }
    if (!robot.reaches_base_station || robot.exclusion != RobotExclusion::kNone) {
      relayplan::v1::ExcludedRobot* excluded = out.add_excluded_robots();
      excluded->set_robot_id(robot.id);
      excluded->set_reason(ToProto(robot.exclusion == RobotExclusion::kNone ? RobotExclusion::kUnreachable
                                                                            : robot.exclusion));
    } else if (!worked) {
      out.add_idle_robot_ids(robot.id);
    }
  }
  out.mutable_services()->Reserve(static_cast<int>(plan.services.size()));
  for (const Service& service : plan.services) {
    relayplan::v1::GoalService* wire = out.add_services();
    wire->set_goal_index(service.goal);
    wire->set_goal_id(goal_id(service.goal));
    wire->set_cluster(service.cluster);
    wire->set_robot_index(service.robot);
    wire->set_robot_id(robot_id(service.robot));
    wire->set_start_s(service.start_s);
    wire->set_end_s(service.end_s);
    wire->set_task_index(service.task);
    for (const ChainLink& link : service.chain) {
      relayplan::v1::ChainLink* wire_link = wire->add_chain();
      wire_link->set_robot_index(link.robot);
      wire_link->set_robot_id(robot_id(link.robot));
      SetPoint(link.position, wire_link->mutable_position());
    }
  }
  for (const UnservedGoal& unserved : plan.unserved) {
    relayplan::v1::UnservedGoal* wire = out.add_unserved();
    wire->set_goal_index(unserved.goal);
    wire->set_goal_id(goal_id(unserved.goal));
    wire->set_reason(ToProto(unserved.reason));
  }
  out.mutable_tasks()->Reserve(static_cast<int>(plan.tasks.size()));
  for (const Task& task : plan.tasks) {
    relayplan::v1::Task* wire = out.add_tasks();
    wire->set_id(task.id);
    wire->set_robot_index(task.robot);
    wire->set_robot_id(robot_id(task.robot));
    wire->set_kind(ToProto(task.kind));
    wire->set_start_s(task.start_s);
    wire->set_end_s(task.end_s);
    wire->mutable_depends_on()->Add(task.depends_on.begin(), task.depends_on.end());
    if (task.kind == TaskKind::kGo) {
      AddPath(task.path, wire->mutable_path());
    } else {
      SetPoint(task.position, wire->mutable_position());
    }
    if (task.kind == TaskKind::kServe) {
      wire->set_goal_index(task.goal);
      wire->set_goal_id(goal_id(task.goal));
    }
    wire->set_role(ToProto(task.role));
    wire->set_cluster(task.cluster);
  }
  out.set_execution(ToProto(plan.execution));
  out.set_mission_time_s(plan.mission_time_s);
  out.set_lower_bound_s(plan.lower_bound_s);
  out.set_relays_used(plan.relays_used);
  out.set_relay_posts_filled(plan.relay_posts_filled);
  out.set_total_distance_m(plan.total_distance_m);
}

absl::StatusOr<Plan> FromProto(const relayplan::v1::Plan& plan) {
  ViolationCollector violations;
  Plan out;
  out.map_digest = plan.map_digest();
  const int robots = plan.robots_size();
  const auto check_robot = [&](int robot, const std::string& field) {
    if (robot < 0 || robot >= robots) {
      violations.Add(field, absl::StrCat("is ", robot, "; the plan has ", robots, " robots"));
    }
  };
  for (int r = 0; r < robots; ++r) {
    const relayplan::v1::RobotSchedule& schedule = plan.robots(r);
    const std::string robot_path = FieldPath("plan.robots", static_cast<size_t>(r));
    RobotPlan robot;
    robot.id = schedule.robot_id();
    robot.start = FromProto(schedule.start_position());
    robot.reaches_base_station = schedule.reaches_base_station();
    robot.distance_m = schedule.distance_m();
    for (int s = 0; s < schedule.segments_size(); ++s) {
      const relayplan::v1::Segment& wire = schedule.segments(s);
      const std::string segment_path = FieldPath(FieldPath(robot_path, "segments"), static_cast<size_t>(s));
      Segment segment;
      if (wire.has_leg()) {
        segment.is_leg = true;
        for (const relayplan::v1::Point2& point : wire.leg().path()) segment.path.push_back(FromProto(point));
        segment.start_s = wire.leg().start_s();
        segment.end_s = wire.leg().end_s();
      } else if (wire.has_stay()) {
        segment.path.push_back(FromProto(wire.stay().position()));
        segment.start_s = wire.stay().from_s();
        segment.end_s = wire.stay().to_s();
      } else {
        violations.Add(segment_path, "must be a leg or a stay");
      }
      const std::optional<RobotRole> role = FromProto(wire.role());
      if (!role.has_value()) violations.Add(FieldPath(segment_path, "role"), "must be RELAY, PRIMARY or IDLE");
      segment.role = role.value_or(RobotRole::kIdle);
      segment.cluster = wire.cluster();
      robot.segments.push_back(std::move(segment));
    }
    out.robots.push_back(std::move(robot));
  }
  for (int i = 0; i < plan.services_size(); ++i) {
    const relayplan::v1::GoalService& wire = plan.services(i);
    const std::string service_path = FieldPath("plan.services", static_cast<size_t>(i));
    Service service;
    service.goal = wire.goal_index();
    service.cluster = wire.cluster();
    service.robot = wire.robot_index();
    check_robot(service.robot, FieldPath(service_path, "robot_index"));
    service.start_s = wire.start_s();
    service.end_s = wire.end_s();
    service.task = wire.task_index();
    for (int c = 0; c < wire.chain_size(); ++c) {
      const int robot = wire.chain(c).robot_index();
      check_robot(robot,
                  FieldPath(FieldPath(FieldPath(service_path, "chain"), static_cast<size_t>(c)), "robot_index"));
      service.chain.push_back(ChainLink{robot, FromProto(wire.chain(c).position())});
    }
    out.services.push_back(std::move(service));
  }
  for (int i = 0; i < plan.unserved_size(); ++i) {
    const std::optional<UnservedReason> reason = FromProto(plan.unserved(i).reason());
    if (!reason.has_value()) {
      violations.Add(FieldPath(FieldPath("plan.unserved", static_cast<size_t>(i)), "reason"), "is unknown");
    }
    out.unserved.push_back(UnservedGoal{plan.unserved(i).goal_index(), reason.value_or(UnservedReason::kNotCoverable)});
  }
  for (int i = 0; i < plan.tasks_size(); ++i) {
    const relayplan::v1::Task& wire = plan.tasks(i);
    const std::string task_path = FieldPath("plan.tasks", static_cast<size_t>(i));
    Task task;
    task.id = wire.id();
    if (task.id != i) violations.Add(FieldPath(task_path, "id"), absl::StrCat("is ", task.id, "; must be its index ", i));
    task.robot = wire.robot_index();
    check_robot(task.robot, FieldPath(task_path, "robot_index"));
    const std::optional<TaskKind> kind = FromProto(wire.kind());
    if (!kind.has_value()) violations.Add(FieldPath(task_path, "kind"), "must be GO, HOLD or SERVE");
    task.kind = kind.value_or(TaskKind::kGo);
    task.start_s = wire.start_s();
    task.end_s = wire.end_s();
    for (int k = 0; k < wire.depends_on_size(); ++k) {
      const int d = wire.depends_on(k);
      if (d < 0 || d >= plan.tasks_size() || d == i) {
        violations.Add(FieldPath(FieldPath(task_path, "depends_on"), static_cast<size_t>(k)),
                       absl::StrCat("is ", d, ", which is no other task of the plan"));
      }
      task.depends_on.push_back(d);
    }
    for (const relayplan::v1::Point2& point : wire.path()) task.path.push_back(FromProto(point));
    if (task.kind == TaskKind::kGo) {
      if (task.path.size() < 2) violations.Add(FieldPath(task_path, "path"), "a GO needs at least two points");
      if (!task.path.empty()) task.position = task.path.back();
    } else {
      task.position = FromProto(wire.position());
    }
    task.goal = task.kind == TaskKind::kServe ? wire.goal_index() : -1;
    const std::optional<RobotRole> role = FromProto(wire.role());
    task.role = role.value_or(RobotRole::kIdle);
    task.cluster = wire.cluster();
    out.tasks.push_back(std::move(task));
  }
  const std::optional<ExecutionMode> execution = FromProto(plan.execution());
  if (!execution.has_value()) violations.Add("plan.execution", "must be PIPELINED or PAPER");
  out.execution = execution.value_or(ExecutionMode::kPipelined);
  out.mission_time_s = plan.mission_time_s();
  out.lower_bound_s = plan.lower_bound_s();
  out.relays_used = plan.relays_used();
  out.relay_posts_filled = plan.relay_posts_filled();
  out.total_distance_m = plan.total_distance_m();
  if (!violations.empty()) return violations.ToStatus();
  return out;
}

relayplan::v1::StrategyOutcome ToProto(const StrategyOutcome& outcome) {
  relayplan::v1::StrategyOutcome out;
  out.set_strategy(ToProto(outcome.strategy));
  out.set_ok(outcome.ok);
  out.set_mission_time_s(outcome.mission_time_s);
  out.set_error(outcome.error);
  out.set_execution(ToProto(outcome.execution));
  return out;
}

void AppendTimings(absl::Span<const StageTiming> timings, relayplan::v1::Metrics& metrics) {
  int64_t hits = metrics.cache_hits();
  int64_t misses = metrics.cache_misses();
  for (const StageTiming& timing : timings) {
    relayplan::v1::StageTiming* wire = metrics.add_stages();
    wire->set_stage(timing.stage);
    wire->set_duration_ms(timing.milliseconds);
    wire->set_cache_hits(SaturatingInt32(timing.cache_hits));
    wire->set_cache_misses(SaturatingInt32(timing.cache_misses));
    hits += timing.cache_hits;
    misses += timing.cache_misses;
  }
  metrics.set_cache_hits(SaturatingInt32(hits));
  metrics.set_cache_misses(SaturatingInt32(misses));
}

}  // namespace relayplan::api
